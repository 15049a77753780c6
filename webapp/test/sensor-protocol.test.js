import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, existsSync } from 'node:fs';
import { spawn } from 'node:child_process';
import readline from 'node:readline';
import { fileURLToPath } from 'node:url';
import {
  LineAssembler, parseResponse, requestLine, chunkRequest, measurementFromReading, SensorClient,
  ProtocolError, sensorMeasures, sensorChannels, unitsAgree, sessionMismatch, NUS_SERVICE, NUS_RX,
  NUS_TX, MAX_RESPONSE_LINE_BYTES,
} from '../lib/sensor-protocol.js';
import { VARIABLES } from '../lib/validate.js';
import { FakeClock, settle } from './fake-clock.js';

const docPath = fileURLToPath(new URL('../../docs/sensor-protocol.md', import.meta.url));

/** The transcripts of docs/sensor-protocol.md: [{flags, lines: [{dir, text}]}]. */
function transcripts() {
  const doc = readFileSync(docPath, 'utf8');
  const out = [];
  const re = /<!-- transcript: bionic-sensor-sim([^>]*)-->\s*```text\n([\s\S]*?)```/g;
  let m;
  while ((m = re.exec(doc)) !== null) {
    const lines = m[2].split('\n').filter((l) => l.startsWith('>') || l.startsWith('<'))
      .map((l) => ({ dir: l[0], text: l.slice(2) }));
    out.push({ flags: m[1].trim(), lines });
  }
  return out;
}

/** Splits a string into pieces of `size` characters (notifications at MTU size + 3). */
function chunks(text, size) {
  const out = [];
  for (let i = 0; i < text.length; i += size) out.push(text.slice(i, i + size));
  return out;
}

test('the UUIDs are the Nordic UART Service in lower case', () => {
  for (const u of [NUS_SERVICE, NUS_RX, NUS_TX]) assert.equal(u, u.toLowerCase());
  assert.equal(NUS_SERVICE, '6e400001-b5a3-f393-e0a9-e50e24dcca9e');
  assert.equal(NUS_RX, '6e400002-b5a3-f393-e0a9-e50e24dcca9e');
  assert.equal(NUS_TX, '6e400003-b5a3-f393-e0a9-e50e24dcca9e');
});

test('every response line of the protocol document parses, whatever the notification size', () => {
  const all = transcripts();
  assert.ok(all.length >= 6, `found ${all.length} transcripts in docs/sensor-protocol.md`);
  let responses = 0;
  for (const t of all) {
    if (t.flags.includes('--mtu')) continue;  // notification mode, tested below
    const stream = t.lines.filter((l) => l.dir === '<').map((l) => `${l.text}\n`).join('');
    for (const size of [1, 7, 20, 182, 244, stream.length]) {
      const a = new LineAssembler();
      const lines = chunks(stream, size).flatMap((c) => a.push(new TextEncoder().encode(c)));
      const expected = t.lines.filter((l) => l.dir === '<').map((l) => l.text);
      assert.deepEqual(lines, expected, `${t.flags} at ${size}-byte notifications`);
      for (const line of lines) {
        const r = parseResponse(line);
        assert.equal(typeof r.ok, 'boolean');
      }
    }
    responses += t.lines.filter((l) => l.dir === '<').length;
  }
  assert.ok(responses >= 15, `${responses}`);
});

test('the MTU-23 transcript reassembles into one pong', () => {
  const t = transcripts().find((x) => x.flags.includes('--mtu 23'));
  assert.ok(t, 'the document has a notification-mode transcript');
  const a = new LineAssembler();
  const lines = t.lines.filter((l) => l.dir === '<').flatMap((l) => {
    const payload = JSON.parse(l.text);
    assert.ok(payload.length <= 20, 'a notification at MTU 23 carries at most 20 bytes');
    return a.push(payload);
  });
  assert.equal(lines.length, 1);
  assert.deepEqual(parseResponse(lines[0]), { ok: true, type: 'pong', id: 'p1', protocol: 1, firmware: '0.1.0', uptime_ms: 0 });
});

test('the document\'s readings become the session variable and a Sensor message', () => {
  const read = transcripts().find((x) => x.flags.includes('--raw-counts 2650'));
  const line = read.lines.find((l) => l.dir === '<' && l.text.includes('"id":"r1"')).text;
  const r = parseResponse(line);
  assert.deepEqual(measurementFromReading(r, 'vwc'), {
    value: 0.332,
    sensor: { sensorId: 'METER-TER12-T12-00000001', vwcM3m3: 0.332, temperatureC: 22.3, ecUsCm: 120 },
  });
  assert.equal(measurementFromReading(r, 'temperature').value, 22.3);
  assert.equal(measurementFromReading(r, 'ec').value, 120);
  assert.throws(() => measurementFromReading(r, 'ph'), (e) => e.code === 'no_channel');
  assert.ok(sensorMeasures('vwc') && !sensorMeasures('ph') && !sensorMeasures('toString'));
});

test('invalid channels are refused with the reason, valid ones pass through', () => {
  const bad = transcripts().find((x) => x.flags.includes('--raw-counts 1700'));
  const r = parseResponse(bad.lines.find((l) => l.dir === '<' && l.text.includes('"id":"e1"')).text);
  assert.throws(() => measurementFromReading(r, 'vwc'), (e) => e.code === 'channel_out_of_range' && /calibrated range/.test(e.message));
  assert.throws(() => measurementFromReading(r, 'temperature'), (e) => e.code === 'channel_sensor_error');
  const ec = measurementFromReading(r, 'ec');
  assert.deepEqual(ec, { value: 250, sensor: { sensorId: 'METER-TER12-T12-00000001', ecUsCm: 250 } }, 'null channels are left out');

  const errorValue = transcripts().find((x) => x.flags.includes('--fault error-value'));
  const e2 = parseResponse(errorValue.lines.find((l) => l.dir === '<').text);
  assert.throws(() => measurementFromReading(e2, 'vwc'), (e) => e.code === 'channel_sensor_error');

  const absent = transcripts().find((x) => x.flags.includes('--fault absent'));
  const a1 = parseResponse(absent.lines.find((l) => l.dir === '<').text);
  assert.throws(() => measurementFromReading(a1, 'vwc'), (e) => e.code === 'sensor_absent' && /plugged/.test(e.message));
});

// The examples of the sensor profiles (docs/sensor-protocol.md), byte for byte.
const TEROS_INFO = '{"ok":true,"type":"info","id":"i1","address":"0","sdi12_version":"1.3","vendor":"METER","model":"TER12","model_version":"412","serial":"T12-00000001","sensor_id":"METER-TER12-T12-00000001","profile":"teros12","channels":[{"name":"vwc","unit":"m3/m3","min":0.000,"max":0.700},{"name":"temperature","unit":"degC","min":-40.0,"max":60.0},{"name":"ec","unit":"uS/cm","min":0,"max":20000}]}';
const TEROS_READING = '{"ok":true,"type":"reading","id":"r1","seq":1,"sensor_id":"METER-TER12-T12-00000001","address":"0","vwc_m3m3":0.332,"temperature_c":22.3,"ec_us_cm":120,"channels":{"vwc":0.332,"temperature":22.3,"ec":120},"status":{"vwc":"ok","temperature":"ok","ec":"ok"},"raw":{"counts":2650.00,"temperature_c":22.3,"ec_us_cm":120},"calibration":"mineral","crc":true,"retries":0,"duration_ms":377}';
const PH_INFO = '{"ok":true,"type":"info","id":"i1","address":"0","sdi12_version":"1.4","vendor":"BIONIC","model":"PH01","model_version":"100","serial":"PH-00000001","sensor_id":"BIONIC-PH01-PH-00000001","profile":"soil-ph","channels":[{"name":"ph","unit":"pH","min":2.00,"max":12.00},{"name":"temperature","unit":"degC","min":-20.0,"max":60.0}]}';
const PH_READING = '{"ok":true,"type":"reading","id":"r3","seq":1,"sensor_id":"BIONIC-PH01-PH-00000001","address":"0","channels":{"ph":6.52,"temperature":18.4},"status":{"ph":"ok","temperature":"ok"},"raw":{"ph":6.52,"temperature_c":18.4},"crc":true,"retries":0,"duration_ms":377}';
const PH_OUT_OF_RANGE = '{"ok":true,"type":"reading","id":"r4","seq":2,"sensor_id":"BIONIC-PH01-PH-00000001","address":"0","channels":{"ph":null,"temperature":18.4},"status":{"ph":"out_of_range","temperature":"ok"},"raw":{"ph":13.50,"temperature_c":18.4},"crc":true,"retries":0,"duration_ms":377}';
// Firmware older than the profiles: the same INFO and READ without them.
const OLD_INFO = '{"ok":true,"type":"info","id":"i1","address":"0","sdi12_version":"1.3","vendor":"METER","model":"TER12","model_version":"412","serial":"T12-00000001","sensor_id":"METER-TER12-T12-00000001"}';
const OLD_READING = '{"ok":true,"type":"reading","id":"r1","seq":1,"sensor_id":"METER-TER12-T12-00000001","address":"0","vwc_m3m3":0.332,"temperature_c":22.3,"ec_us_cm":120,"status":{"vwc":"ok","temperature":"ok","ec":"ok"},"raw":{"counts":2650.00,"temperature_c":22.3,"ec_us_cm":120},"calibration":"mineral","crc":true,"retries":0,"duration_ms":377}';
const TEROS_CHANNELS = [
  { name: 'vwc', unit: 'm3/m3', min: 0, max: 0.7 },
  { name: 'temperature', unit: 'degC', min: -40, max: 60 },
  { name: 'ec', unit: 'uS/cm', min: 0, max: 20000 },
];

test('the TEROS-12 profile: channels from INFO, values from READ\'s channels', () => {
  const info = parseResponse(TEROS_INFO);
  const r = parseResponse(TEROS_READING);
  assert.deepEqual(sensorChannels(info), TEROS_CHANNELS);
  const sensor = { sensorId: 'METER-TER12-T12-00000001', vwcM3m3: 0.332, temperatureC: 22.3, ecUsCm: 120 };
  // The dashboard's presets store °C and µS/cm: they are the sensor's degC and uS/cm.
  for (const [variable, value] of [['vwc', 0.332], ['temperature', 22.3], ['ec', 120]]) {
    assert.deepEqual(measurementFromReading(r, variable, info, { unit: VARIABLES[variable].unit }), { value, sensor }, variable);
    assert.deepEqual(measurementFromReading(r, variable), { value, sensor }, `${variable} without INFO`);
  }
  assert.throws(() => measurementFromReading(r, 'ph', info), (e) => e.code === 'no_channel'
    && e.message === 'The sensor reports vwc, temperature, ec; this session records ph: type the values.');
  // READ's channels win over the legacy fields.
  const changed = { ...r, vwc_m3m3: 0.1 };
  assert.equal(measurementFromReading(changed, 'vwc', info).value, 0.332);
});

test('the soil-ph profile: pH and temperature, the temperature kept as temperatureC', () => {
  const info = parseResponse(PH_INFO);
  const r = parseResponse(PH_READING);
  assert.deepEqual(sensorChannels(info), [
    { name: 'ph', unit: 'pH', min: 2, max: 12 },
    { name: 'temperature', unit: 'degC', min: -20, max: 60 },
  ]);
  assert.ok(sensorMeasures('ph', info) && sensorMeasures('temperature', info));
  assert.ok(!sensorMeasures('vwc', info) && !sensorMeasures('ec', info));
  const sensor = { sensorId: 'BIONIC-PH01-PH-00000001', temperatureC: 18.4 };
  assert.deepEqual(measurementFromReading(r, 'ph', info, { unit: VARIABLES.ph.unit }), { value: 6.52, sensor });
  assert.deepEqual(measurementFromReading(r, 'ph'), { value: 6.52, sensor }, 'without INFO, by the reading');
  assert.deepEqual(measurementFromReading(r, 'temperature', info, { unit: '°C' }), { value: 18.4, sensor });
  assert.throws(() => measurementFromReading(r, 'vwc', info), (e) => e.code === 'no_channel'
    && e.message === 'The sensor reports ph, temperature; this session records vwc: type the values.');
  assert.throws(() => measurementFromReading(r, 'vwc'), (e) => e.code === 'no_channel', 'the reading has no vwc either');
  assert.equal(sessionMismatch('ph', info, { unit: 'pH' }), null);
});

test('a channel named like a TEROS-12 one but in another unit is not recorded as it', () => {
  const info = parseResponse(PH_INFO);
  info.channels = [info.channels[0], { name: 'temperature', unit: 'degF', min: -4, max: 140 }];
  const r = { ...parseResponse(PH_READING), channels: { ph: 6.52, temperature: 65.1 } };
  assert.deepEqual(measurementFromReading(r, 'ph', info, { unit: 'pH' }), {
    value: 6.52, sensor: { sensorId: 'BIONIC-PH01-PH-00000001' },
  });
  assert.equal(measurementFromReading(r, 'temperature', info, { unit: 'degF' }).value, 65.1);
});

test('a pH outside the probe\'s range is refused with the raw value; the temperature still passes', () => {
  const info = parseResponse(PH_INFO);
  const r = parseResponse(PH_OUT_OF_RANGE);
  assert.throws(() => measurementFromReading(r, 'ph', info, { unit: 'pH' }), (e) => e.code === 'channel_out_of_range'
    && /^The sensor's ph is outside its calibrated range/.test(e.message) && /"ph":13\.5/.test(e.message));
  assert.throws(() => measurementFromReading(r, 'ph'), (e) => e.code === 'channel_out_of_range');
  assert.deepEqual(measurementFromReading(r, 'temperature', info), {
    value: 18.4, sensor: { sensorId: 'BIONIC-PH01-PH-00000001', temperatureC: 18.4 },
  });
  const error = { ...r, channels: { ph: null, temperature: null }, status: { ph: 'sensor_error', temperature: 'sensor_error' } };
  assert.throws(() => measurementFromReading(error, 'ph', info), (e) => e.code === 'channel_sensor_error' && /error value for ph/.test(e.message));
  assert.throws(() => measurementFromReading(error, 'temperature', info), (e) => e.code === 'channel_sensor_error' && /for temperature/.test(e.message));
  const missing = { ...r, channels: { temperature: 18.4 }, status: { temperature: 'ok' } };
  assert.throws(() => measurementFromReading(missing, 'ph', info), (e) => e.code === 'channel_missing' && e.message === 'The reading has no ph.');
});

test('firmware older than the profiles: the TEROS-12\'s three channels, from the legacy fields', () => {
  const info = parseResponse(OLD_INFO);
  const r = parseResponse(OLD_READING);
  for (const i of [info, undefined, null, parseResponse('{"ok":false,"type":"error","code":"sensor_absent"}')]) {
    assert.deepEqual(sensorChannels(i), TEROS_CHANNELS);
  }
  assert.ok(sensorMeasures('vwc', info) && sensorMeasures('ec') && !sensorMeasures('ph', info));
  const sensor = { sensorId: 'METER-TER12-T12-00000001', vwcM3m3: 0.332, temperatureC: 22.3, ecUsCm: 120 };
  for (const i of [info, undefined, null]) {
    assert.deepEqual(measurementFromReading(r, 'vwc', i, { unit: 'm3/m3' }), { value: 0.332, sensor });
    assert.deepEqual(measurementFromReading(r, 'ec', i, { unit: 'µS/cm' }), { value: 120, sensor: { ...sensor } });
  }
  assert.throws(() => measurementFromReading(r, 'ph', info), (e) => e.code === 'no_channel');
  assert.throws(() => measurementFromReading(r, 'ph'), (e) => e.code === 'no_channel' && /does not measure 'ph'/.test(e.message));
  // The new firmware's readings also work with an INFO of the old (a sensor updated meanwhile).
  assert.equal(measurementFromReading(parseResponse(TEROS_READING), 'temperature', info).value, 22.3);
  const cold = { ...r, temperature_c: null, status: { ...r.status, temperature: 'out_of_range' } };
  assert.throws(() => measurementFromReading(cold, 'temperature', info), (e) => e.code === 'channel_out_of_range' && /sensor's temperature/.test(e.message));
  assert.throws(() => measurementFromReading({ ...r, vwc_m3m3: null, status: {} }, 'vwc', info), (e) => e.code === 'channel_missing'
    && e.message === 'The reading has no water content.');
});

test('invalid channel entries in INFO are dropped, duplicates ignored', () => {
  const info = (channels) => ({ ok: true, type: 'info', sensor_id: 'X', channels });
  const ok = { name: 'ph', unit: 'pH', min: 2, max: 12 };
  const channels = sensorChannels(info([
    null, 'ph', 7, [],
    { name: 'PH', unit: 'pH', min: 2, max: 12 },          // upper case
    { name: '1ph', unit: 'pH', min: 2, max: 12 },         // starts with a digit
    { name: 'a'.repeat(33), unit: 'pH', min: 2, max: 12 },
    { name: 'no-dash', unit: 'pH', min: 2, max: 12 },
    { unit: 'pH', min: 2, max: 12 },
    { name: 'long_unit', unit: 'x'.repeat(17), min: 0, max: 1 },
    { name: 'no_unit', min: 0, max: 1 },
    { name: 'number_unit', unit: 5, min: 0, max: 1 },
    { name: 'equal', unit: 'x', min: 1, max: 1 },
    { name: 'reversed', unit: 'x', min: 2, max: 1 },
    { name: 'text', unit: 'x', min: '0', max: '1' },
    { name: 'nan', unit: 'x', min: NaN, max: 1 },
    { name: 'infinite', unit: 'x', min: 0, max: Infinity },
    ok,
    { name: 'ph', unit: 'mol/L', min: 0, max: 1 },       // a second ph: the first counts
    { name: 'a'.repeat(32), unit: 'x'.repeat(16), min: -1, max: 1, extra: true },
  ]));
  assert.deepEqual(channels, [ok, { name: 'a'.repeat(32), unit: 'x'.repeat(16), min: -1, max: 1 }]);
  // Not an array: the firmware is read as an older one.
  assert.deepEqual(sensorChannels(info({ ph: ok })), TEROS_CHANNELS);
  assert.deepEqual(sensorChannels(info('ph')), TEROS_CHANNELS);
  // An array of nothing valid: nothing the app can read, not the TEROS-12's channels.
  assert.deepEqual(sensorChannels(info([{ name: 'Bad' }])), []);
  assert.equal(sessionMismatch('vwc', info([])).message, 'The sensor reports no channel; this session records vwc: type the values.');
  // The list returned is a copy: changing it changes nothing for the next caller.
  sensorChannels(undefined)[0].unit = 'changed';
  assert.equal(sensorChannels(undefined)[0].unit, 'm3/m3');
});

test('variable names like __proto__ and toString are no channel', () => {
  const phInfo = parseResponse(PH_INFO);
  const phReading = parseResponse(PH_READING);
  const old = parseResponse(OLD_READING);
  for (const name of ['__proto__', 'toString', 'constructor', 'hasOwnProperty', 'valueOf', '']) {
    for (const i of [phInfo, parseResponse(OLD_INFO), undefined]) assert.ok(!sensorMeasures(name, i), `${name}`);
    for (const [r, i] of [[phReading, phInfo], [phReading, undefined], [old, undefined], [old, parseResponse(OLD_INFO)]]) {
      assert.throws(() => measurementFromReading(r, name, i), (e) => e.code === 'no_channel', name);
    }
  }
  // Keys of that name in the JSON itself are own properties: still no channel.
  const sly = parseResponse('{"ok":true,"type":"reading","sensor_id":"X","channels":{"__proto__":5,"toString":6},"status":{"__proto__":"ok"}}');
  assert.throws(() => measurementFromReading(sly, '__proto__'), (e) => e.code === 'no_channel');
  assert.throws(() => measurementFromReading(sly, 'toString'), (e) => e.code === 'no_channel');
  const slyInfo = parseResponse('{"ok":true,"type":"info","channels":[{"name":"__proto__","unit":"x","min":0,"max":1},{"name":"constructor","unit":"x","min":0,"max":1}]}');
  assert.deepEqual(sensorChannels(slyInfo).map((c) => c.name), ['constructor']);
  // A channel may be called "constructor"; a reading without it is missing, not a function.
  assert.throws(() => measurementFromReading(parseResponse('{"ok":true,"type":"reading","channels":{},"status":{}}'), 'constructor', slyInfo),
    (e) => e.code === 'channel_missing');
  assert.equal(measurementFromReading(parseResponse('{"ok":true,"type":"reading","channels":{"constructor":0.5}}'), 'constructor', slyInfo).value, 0.5);
});

test('units agree after canonicalisation, and an empty session unit agrees with any', () => {
  const agree = [
    ['', 'pH'], [undefined, 'degC'], ['  ', 'uS/cm'],
    ['°C', 'degC'], ['° C', 'degC'], ['deg C', 'degC'], ['℃', 'degC'], ['DEGC', 'degC'],
    ['µS/cm', 'uS/cm'], ['μS/cm', 'uS/cm'], ['uS / cm', 'uS/cm'],
    ['m3/m3', 'm3/m3'], ['m³/m³', 'm3/m3'], ['m³/m³', 'm³/m³'], ['cm²', 'cm2'],
    ['pH', 'ph'], ['PH', 'pH'], [' pH ', 'pH'], ['ｐＨ', 'pH'],
  ];
  for (const [s, c] of agree) assert.ok(unitsAgree(s, c), `${s} ≈ ${c}`);
  const differ = [['mol/L', 'pH'], ['degF', 'degC'], ['%', 'm3/m3'], ['mS/cm', 'uS/cm'], ['K', 'degC'], ['pH', '']];
  for (const [s, c] of differ) assert.ok(!unitsAgree(s, c), `${s} ≠ ${c}`);
  // Every preset of the dashboard is in the unit of the sensor that reports it.
  for (const [info, names] of [[TEROS_INFO, ['vwc', 'temperature', 'ec']], [PH_INFO, ['ph', 'temperature']]]) {
    for (const c of sensorChannels(parseResponse(info)).filter((x) => names.includes(x.name))) {
      assert.ok(unitsAgree(VARIABLES[c.name].unit, c.unit), `${c.name}: ${VARIABLES[c.name].unit} and ${c.unit}`);
    }
  }
});

test('a session in another unit than the sensor\'s is refused, naming both', () => {
  const info = parseResponse(PH_INFO);
  const r = parseResponse(PH_READING);
  const message = 'The sensor reports ph in pH; this session records ph in mol/L: type the values, or make a session in the sensor\'s unit.';
  assert.throws(() => measurementFromReading(r, 'ph', info, { unit: 'mol/L' }), (e) => e instanceof ProtocolError
    && e.code === 'unit_mismatch' && e.message === message);
  assert.equal(sessionMismatch('ph', info, { unit: 'mol/L' }).message, message);
  assert.equal(sessionMismatch('temperature', info, { unit: 'degF' }).code, 'unit_mismatch');
  // Without a unit, or without INFO, the unit is not checked.
  assert.equal(measurementFromReading(r, 'ph', info).value, 6.52);
  assert.equal(measurementFromReading(r, 'ph', undefined, { unit: 'mol/L' }).value, 6.52);
  assert.equal(measurementFromReading(r, 'ph', info, { unit: '' }).value, 6.52);
  // The error of a failed READ comes first: it says what to do about the sensor.
  assert.throws(() => measurementFromReading({ ok: false, type: 'error', code: 'sensor_absent' }, 'ph', info, { unit: 'mol/L' }),
    (e) => e.code === 'sensor_absent');
});

test('request lines follow the grammar', () => {
  assert.equal(requestLine('READ', 'r1'), 'READ r1\n');
  assert.equal(requestLine('ping'), 'PING\n');
  assert.throws(() => requestLine('FOO'), ProtocolError);
  assert.throws(() => requestLine('READ', 'bad!id'), ProtocolError);
  assert.throws(() => requestLine('READ', 'x'.repeat(17)), ProtocolError);
  const pieces = chunkRequest('READ r123456789012345\n', 20);
  assert.deepEqual(pieces.map((p) => p.length), [20, 2]);
});

test('the assembler drops an over-long line whole and recovers at the next LF', () => {
  let overflows = 0;
  const a = new LineAssembler({ onOverflow: () => { overflows += 1; } });
  const long = 'x'.repeat(MAX_RESPONSE_LINE_BYTES + 100);
  assert.deepEqual(chunks(long, 20).flatMap((c) => a.push(c)), []);
  assert.deepEqual(a.push('yyy\n{"ok":true,"type":"pong"}\n'), ['{"ok":true,"type":"pong"}']);
  assert.equal(overflows, 1);
  assert.equal(a.droppedLines, 1);
  const exact = 'z'.repeat(MAX_RESPONSE_LINE_BYTES - 1);
  assert.deepEqual(a.push(`${exact}\n`), [exact], 'a 512-byte line (with its LF) is allowed');
});

test('responses that are not protocol JSON are errors', () => {
  for (const bad of ['', 'hello', '[1,2]', 'null', '{"ok":1,"type":"pong"}', '{"ok":true}']) {
    assert.throws(() => parseResponse(bad), ProtocolError, bad);
  }
});

// A fake sensor link that answers each request line with a scripted response, chunked.
function fakeLink(answer, size = 20) {
  const writes = [];
  let client = null;
  let pending = '';
  const link = {
    writes,
    attach(c) { client = c; },
    write: async (bytes) => {
      writes.push(bytes);
      pending += new TextDecoder().decode(bytes);
      let lf;
      while ((lf = pending.indexOf('\n')) >= 0) {
        const line = pending.slice(0, lf);
        pending = pending.slice(lf + 1);
        const response = answer(line);
        if (response !== null) queueMicrotask(() => chunks(`${response}\n`, size).forEach((c) => client.onNotification(new TextEncoder().encode(c))));
      }
    },
  };
  return link;
}

test('SensorClient matches responses by id and ignores stale ones', async () => {
  const link = fakeLink((line) => {
    const [, id] = line.split(' ');
    return `{"ok":true,"type":"pong","id":"old"}\n{"ok":true,"type":"pong","id":"${id}","protocol":1}`;
  });
  const client = new SensorClient({ write: link.write });
  link.attach(client);
  const r1 = await client.request('PING');
  const r2 = await client.request('PING');
  assert.equal(r1.id, 'r1');
  assert.equal(r2.id, 'r2');
  assert.ok(link.writes.every((w) => w.length <= 20));
});

test('SensorClient times out after 10 s, and a disconnect fails the request at once', async () => {
  const clock = new FakeClock();
  const silent = fakeLink(() => null);
  const client = new SensorClient({ write: silent.write, setTimer: clock.setTimer, clearTimer: clock.clearTimer });
  silent.attach(client);
  const p = client.request('READ');
  let error = null;
  p.catch((e) => { error = e; });
  await clock.advance(9999);
  assert.equal(error, null);
  await clock.advance(1);
  assert.equal(error.code, 'timeout');

  const q = client.request('READ');
  await settle();
  client.onDisconnect();
  await assert.rejects(q, (e) => e.code === 'disconnected');
});

test('SensorClient fails a request whose write fails', async () => {
  const client = new SensorClient({ write: async () => { throw new Error('GATT operation failed'); } });
  await assert.rejects(client.request('READ'), (e) => e.code === 'disconnected' && /GATT/.test(e.message));
});

// The firmware's own implementation, when the build provides it (ctest sets the path).
const simPath = process.env.BIONIC_SENSOR_SIM ?? '';
const simSkip = !simPath || !existsSync(simPath) ? 'BIONIC_SENSOR_SIM not set' : false;

/** Runs `body(client, counts)` against bionic-sensor-sim in notification mode (MTU 23). */
async function withSim(args, body) {
  const sim = spawn(simPath, ['--mtu', '23', ...args]);
  const out = readline.createInterface({ input: sim.stdout });
  const client = new SensorClient({ write: async (bytes) => { sim.stdin.write(Buffer.from(bytes)); } });
  const counts = { notifications: 0 };
  out.on('line', (l) => {
    const payload = JSON.parse(l);
    assert.ok(payload.length <= 20);
    counts.notifications += 1;
    client.onNotification(new TextEncoder().encode(payload));
  });
  try {
    await body(client, counts);
  } finally {
    sim.stdin.end();
    await new Promise((r) => sim.on('close', r));
  }
}

test('SensorClient against bionic-sensor-sim in notification mode (MTU 23)', { skip: simSkip }, async () => {
  await withSim(['--seed', '7', '--raw-counts', '2650', '--temperature-c', '22.3', '--ec-us-cm', '120'], async (client, counts) => {
    const pong = await client.request('PING');
    assert.equal(pong.type, 'pong');
    assert.equal(pong.protocol, 1);
    const info = await client.request('INFO');
    assert.equal(info.sensor_id, 'METER-TER12-T12-00000001');
    const reading = await client.request('READ');
    assert.equal(reading.id, 'r3');
    assert.deepEqual(measurementFromReading(reading, 'vwc').value, 0.332);
    assert.equal(measurementFromReading(reading, 'vwc', info, { unit: VARIABLES.vwc.unit }).value, 0.332);
    assert.ok(counts.notifications > 10, 'responses came in many notifications');
  });
});

test('SensorClient against bionic-sensor-sim with the soil-ph profile', { skip: simSkip }, async () => {
  await withSim(['--profile', 'soil-ph', '--seed', '7'], async (client) => {
    assert.equal((await client.request('PING')).protocol, 1);
    const info = await client.request('INFO');
    assert.equal(info.profile, 'soil-ph');
    assert.ok(sensorMeasures('ph', info) && sensorMeasures('temperature', info) && !sensorMeasures('vwc', info));
    const reading = await client.request('READ');
    const { value, sensor } = measurementFromReading(reading, 'ph', info, { unit: VARIABLES.ph.unit });
    assert.equal(typeof value, 'number');
    assert.ok(value >= 2 && value <= 12, `pH ${value}`);
    assert.equal(value, reading.channels.ph);
    assert.equal(sensor.sensorId, info.sensor_id);
    assert.equal(sensor.temperatureC, reading.channels.temperature);
    assert.throws(() => measurementFromReading(reading, 'vwc', info), (e) => e.code === 'no_channel');
  });
});

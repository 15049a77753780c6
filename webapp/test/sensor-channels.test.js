// The sensor profiles of docs/sensor-protocol.md: the channels a sensor reports (INFO), its
// values (READ), firmware older than the profiles, and a session's variable and unit checked
// against them. The protocol's lines, ids and timeouts are sensor-protocol.test.js's.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  parseResponse,
  measurementFromReading,
  ProtocolError,
  sensorMeasures,
  sensorChannels,
  unitsAgree,
  sessionMismatch,
} from '../lib/sensor-protocol.js';
import { VARIABLES } from '../lib/validate.js';

// The examples of the sensor profiles (docs/sensor-protocol.md), byte for byte.
const TEROS_INFO =
  '{"ok":true,"type":"info","id":"i1","address":"0","sdi12_version":"1.3","vendor":"METER","model":"TER12","model_version":"412","serial":"T12-00000001","sensor_id":"METER-TER12-T12-00000001","profile":"teros12","channels":[{"name":"vwc","unit":"m3/m3","min":0.000,"max":0.700},{"name":"temperature","unit":"degC","min":-40.0,"max":60.0},{"name":"ec","unit":"uS/cm","min":0,"max":20000}]}';
const TEROS_READING =
  '{"ok":true,"type":"reading","id":"r1","seq":1,"sensor_id":"METER-TER12-T12-00000001","address":"0","vwc_m3m3":0.332,"temperature_c":22.3,"ec_us_cm":120,"channels":{"vwc":0.332,"temperature":22.3,"ec":120},"status":{"vwc":"ok","temperature":"ok","ec":"ok"},"raw":{"counts":2650.00,"temperature_c":22.3,"ec_us_cm":120},"calibration":"mineral","crc":true,"retries":0,"duration_ms":377}';
const PH_INFO =
  '{"ok":true,"type":"info","id":"i1","address":"0","sdi12_version":"1.4","vendor":"BIONIC","model":"PH01","model_version":"100","serial":"PH-00000001","sensor_id":"BIONIC-PH01-PH-00000001","profile":"soil-ph","channels":[{"name":"ph","unit":"pH","min":2.00,"max":12.00},{"name":"temperature","unit":"degC","min":-20.0,"max":60.0}]}';
const PH_READING =
  '{"ok":true,"type":"reading","id":"r3","seq":1,"sensor_id":"BIONIC-PH01-PH-00000001","address":"0","channels":{"ph":6.52,"temperature":18.4},"status":{"ph":"ok","temperature":"ok"},"raw":{"ph":6.52,"temperature_c":18.4},"crc":true,"retries":0,"duration_ms":377}';
const PH_OUT_OF_RANGE =
  '{"ok":true,"type":"reading","id":"r4","seq":2,"sensor_id":"BIONIC-PH01-PH-00000001","address":"0","channels":{"ph":null,"temperature":18.4},"status":{"ph":"out_of_range","temperature":"ok"},"raw":{"ph":13.50,"temperature_c":18.4},"crc":true,"retries":0,"duration_ms":377}';
// Firmware older than the profiles: the same INFO and READ without them.
const OLD_INFO =
  '{"ok":true,"type":"info","id":"i1","address":"0","sdi12_version":"1.3","vendor":"METER","model":"TER12","model_version":"412","serial":"T12-00000001","sensor_id":"METER-TER12-T12-00000001"}';
const OLD_READING =
  '{"ok":true,"type":"reading","id":"r1","seq":1,"sensor_id":"METER-TER12-T12-00000001","address":"0","vwc_m3m3":0.332,"temperature_c":22.3,"ec_us_cm":120,"status":{"vwc":"ok","temperature":"ok","ec":"ok"},"raw":{"counts":2650.00,"temperature_c":22.3,"ec_us_cm":120},"calibration":"mineral","crc":true,"retries":0,"duration_ms":377}';
const TEROS_CHANNELS = [
  { name: 'vwc', unit: 'm3/m3', min: 0, max: 0.7 },
  { name: 'temperature', unit: 'degC', min: -40, max: 60 },
  { name: 'ec', unit: 'uS/cm', min: 0, max: 20000 },
];

test("the TEROS-12 profile: channels from INFO, values from READ's channels", () => {
  const info = parseResponse(TEROS_INFO);
  const r = parseResponse(TEROS_READING);
  assert.deepEqual(sensorChannels(info), TEROS_CHANNELS);
  const sensor = {
    sensorId: 'METER-TER12-T12-00000001',
    vwcM3m3: 0.332,
    temperatureC: 22.3,
    ecUsCm: 120,
  };
  // The dashboard's presets store °C and µS/cm: they are the sensor's degC and uS/cm.
  for (const [variable, value] of [
    ['vwc', 0.332],
    ['temperature', 22.3],
    ['ec', 120],
  ]) {
    assert.deepEqual(
      measurementFromReading(r, variable, info, { unit: VARIABLES[variable].unit }),
      { value, sensor },
      variable,
    );
    assert.deepEqual(
      measurementFromReading(r, variable),
      { value, sensor },
      `${variable} without INFO`,
    );
  }
  assert.throws(
    () => measurementFromReading(r, 'ph', info),
    (e) =>
      e.code === 'no_channel' &&
      e.message ===
        'The sensor reports vwc, temperature, ec; this session records ph: type the values.',
  );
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
  assert.deepEqual(measurementFromReading(r, 'ph', info, { unit: VARIABLES.ph.unit }), {
    value: 6.52,
    sensor,
  });
  assert.deepEqual(
    measurementFromReading(r, 'ph'),
    { value: 6.52, sensor },
    'without INFO, by the reading',
  );
  assert.deepEqual(measurementFromReading(r, 'temperature', info, { unit: '°C' }), {
    value: 18.4,
    sensor,
  });
  assert.throws(
    () => measurementFromReading(r, 'vwc', info),
    (e) =>
      e.code === 'no_channel' &&
      e.message ===
        'The sensor reports ph, temperature; this session records vwc: type the values.',
  );
  assert.throws(
    () => measurementFromReading(r, 'vwc'),
    (e) => e.code === 'no_channel',
    'the reading has no vwc either',
  );
  assert.equal(sessionMismatch('ph', info, { unit: 'pH' }), null);
});

test('a channel named like a TEROS-12 one but in another unit is not recorded as it', () => {
  const info = parseResponse(PH_INFO);
  info.channels = [info.channels[0], { name: 'temperature', unit: 'degF', min: -4, max: 140 }];
  const r = { ...parseResponse(PH_READING), channels: { ph: 6.52, temperature: 65.1 } };
  assert.deepEqual(measurementFromReading(r, 'ph', info, { unit: 'pH' }), {
    value: 6.52,
    sensor: { sensorId: 'BIONIC-PH01-PH-00000001' },
  });
  assert.equal(measurementFromReading(r, 'temperature', info, { unit: 'degF' }).value, 65.1);
});

test("a pH outside the probe's range is refused with the raw value; the temperature still passes", () => {
  const info = parseResponse(PH_INFO);
  const r = parseResponse(PH_OUT_OF_RANGE);
  assert.throws(
    () => measurementFromReading(r, 'ph', info, { unit: 'pH' }),
    (e) =>
      e.code === 'channel_out_of_range' &&
      /^The sensor's ph is outside its calibrated range/.test(e.message) &&
      /"ph":13\.5/.test(e.message),
  );
  assert.throws(
    () => measurementFromReading(r, 'ph'),
    (e) => e.code === 'channel_out_of_range',
  );
  assert.deepEqual(measurementFromReading(r, 'temperature', info), {
    value: 18.4,
    sensor: { sensorId: 'BIONIC-PH01-PH-00000001', temperatureC: 18.4 },
  });
  const error = {
    ...r,
    channels: { ph: null, temperature: null },
    status: { ph: 'sensor_error', temperature: 'sensor_error' },
  };
  assert.throws(
    () => measurementFromReading(error, 'ph', info),
    (e) => e.code === 'channel_sensor_error' && /error value for ph/.test(e.message),
  );
  assert.throws(
    () => measurementFromReading(error, 'temperature', info),
    (e) => e.code === 'channel_sensor_error' && /for temperature/.test(e.message),
  );
  const missing = { ...r, channels: { temperature: 18.4 }, status: { temperature: 'ok' } };
  assert.throws(
    () => measurementFromReading(missing, 'ph', info),
    (e) => e.code === 'channel_missing' && e.message === 'The reading has no ph.',
  );
});

test("firmware older than the profiles: the TEROS-12's three channels, from the legacy fields", () => {
  const info = parseResponse(OLD_INFO);
  const r = parseResponse(OLD_READING);
  for (const i of [
    info,
    undefined,
    null,
    parseResponse('{"ok":false,"type":"error","code":"sensor_absent"}'),
  ]) {
    assert.deepEqual(sensorChannels(i), TEROS_CHANNELS);
  }
  assert.ok(sensorMeasures('vwc', info) && sensorMeasures('ec') && !sensorMeasures('ph', info));
  const sensor = {
    sensorId: 'METER-TER12-T12-00000001',
    vwcM3m3: 0.332,
    temperatureC: 22.3,
    ecUsCm: 120,
  };
  for (const i of [info, undefined, null]) {
    assert.deepEqual(measurementFromReading(r, 'vwc', i, { unit: 'm3/m3' }), {
      value: 0.332,
      sensor,
    });
    assert.deepEqual(measurementFromReading(r, 'ec', i, { unit: 'µS/cm' }), {
      value: 120,
      sensor: { ...sensor },
    });
  }
  assert.throws(
    () => measurementFromReading(r, 'ph', info),
    (e) => e.code === 'no_channel',
  );
  assert.throws(
    () => measurementFromReading(r, 'ph'),
    (e) => e.code === 'no_channel' && /does not measure 'ph'/.test(e.message),
  );
  // The new firmware's readings also work with an INFO of the old (a sensor updated meanwhile).
  assert.equal(
    measurementFromReading(parseResponse(TEROS_READING), 'temperature', info).value,
    22.3,
  );
  const cold = { ...r, temperature_c: null, status: { ...r.status, temperature: 'out_of_range' } };
  assert.throws(
    () => measurementFromReading(cold, 'temperature', info),
    (e) => e.code === 'channel_out_of_range' && /sensor's temperature/.test(e.message),
  );
  assert.throws(
    () => measurementFromReading({ ...r, vwc_m3m3: null, status: {} }, 'vwc', info),
    (e) => e.code === 'channel_missing' && e.message === 'The reading has no water content.',
  );
});

test('invalid channel entries in INFO are dropped, duplicates ignored', () => {
  const info = (channels) => ({ ok: true, type: 'info', sensor_id: 'X', channels });
  const ok = { name: 'ph', unit: 'pH', min: 2, max: 12 };
  const channels = sensorChannels(
    info([
      null,
      'ph',
      7,
      [],
      { name: 'PH', unit: 'pH', min: 2, max: 12 }, // upper case
      { name: '1ph', unit: 'pH', min: 2, max: 12 }, // starts with a digit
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
      { name: 'ph', unit: 'mol/L', min: 0, max: 1 }, // a second ph: the first counts
      { name: 'a'.repeat(32), unit: 'x'.repeat(16), min: -1, max: 1, extra: true },
    ]),
  );
  assert.deepEqual(channels, [ok, { name: 'a'.repeat(32), unit: 'x'.repeat(16), min: -1, max: 1 }]);
  // Not an array: the firmware is read as an older one.
  assert.deepEqual(sensorChannels(info({ ph: ok })), TEROS_CHANNELS);
  assert.deepEqual(sensorChannels(info('ph')), TEROS_CHANNELS);
  // An array of nothing valid: nothing the app can read, not the TEROS-12's channels.
  assert.deepEqual(sensorChannels(info([{ name: 'Bad' }])), []);
  assert.equal(
    sessionMismatch('vwc', info([])).message,
    'The sensor reports no channel; this session records vwc: type the values.',
  );
  // The list returned is a copy: changing it changes nothing for the next caller.
  sensorChannels(undefined)[0].unit = 'changed';
  assert.equal(sensorChannels(undefined)[0].unit, 'm3/m3');
});

test('variable names like __proto__ and toString are no channel', () => {
  const phInfo = parseResponse(PH_INFO);
  const phReading = parseResponse(PH_READING);
  const old = parseResponse(OLD_READING);
  for (const name of ['__proto__', 'toString', 'constructor', 'hasOwnProperty', 'valueOf', '']) {
    for (const i of [phInfo, parseResponse(OLD_INFO), undefined])
      assert.ok(!sensorMeasures(name, i), `${name}`);
    for (const [r, i] of [
      [phReading, phInfo],
      [phReading, undefined],
      [old, undefined],
      [old, parseResponse(OLD_INFO)],
    ]) {
      assert.throws(
        () => measurementFromReading(r, name, i),
        (e) => e.code === 'no_channel',
        name,
      );
    }
  }
  // Keys of that name in the JSON itself are own properties: still no channel.
  const sly = parseResponse(
    '{"ok":true,"type":"reading","sensor_id":"X","channels":{"__proto__":5,"toString":6},"status":{"__proto__":"ok"}}',
  );
  assert.throws(
    () => measurementFromReading(sly, '__proto__'),
    (e) => e.code === 'no_channel',
  );
  assert.throws(
    () => measurementFromReading(sly, 'toString'),
    (e) => e.code === 'no_channel',
  );
  const slyInfo = parseResponse(
    '{"ok":true,"type":"info","channels":[{"name":"__proto__","unit":"x","min":0,"max":1},{"name":"constructor","unit":"x","min":0,"max":1}]}',
  );
  assert.deepEqual(
    sensorChannels(slyInfo).map((c) => c.name),
    ['constructor'],
  );
  // A channel may be called "constructor"; a reading without it is missing, not a function.
  assert.throws(
    () =>
      measurementFromReading(
        parseResponse('{"ok":true,"type":"reading","channels":{},"status":{}}'),
        'constructor',
        slyInfo,
      ),
    (e) => e.code === 'channel_missing',
  );
  assert.equal(
    measurementFromReading(
      parseResponse('{"ok":true,"type":"reading","channels":{"constructor":0.5}}'),
      'constructor',
      slyInfo,
    ).value,
    0.5,
  );
});

test('units agree after canonicalisation, and an empty session unit agrees with any', () => {
  const agree = [
    ['', 'pH'],
    [undefined, 'degC'],
    ['  ', 'uS/cm'],
    ['°C', 'degC'],
    ['° C', 'degC'],
    ['deg C', 'degC'],
    ['℃', 'degC'],
    ['DEGC', 'degC'],
    ['µS/cm', 'uS/cm'],
    ['μS/cm', 'uS/cm'],
    ['uS / cm', 'uS/cm'],
    ['m3/m3', 'm3/m3'],
    ['m³/m³', 'm3/m3'],
    ['m³/m³', 'm³/m³'],
    ['cm²', 'cm2'],
    ['pH', 'ph'],
    ['PH', 'pH'],
    [' pH ', 'pH'],
    ['ｐＨ', 'pH'],
  ];
  for (const [s, c] of agree) assert.ok(unitsAgree(s, c), `${s} ≈ ${c}`);
  const differ = [
    ['mol/L', 'pH'],
    ['degF', 'degC'],
    ['%', 'm3/m3'],
    ['mS/cm', 'uS/cm'],
    ['K', 'degC'],
    ['pH', ''],
  ];
  for (const [s, c] of differ) assert.ok(!unitsAgree(s, c), `${s} ≠ ${c}`);
  // Every preset of the dashboard is in the unit of the sensor that reports it.
  for (const [info, names] of [
    [TEROS_INFO, ['vwc', 'temperature', 'ec']],
    [PH_INFO, ['ph', 'temperature']],
  ]) {
    for (const c of sensorChannels(parseResponse(info)).filter((x) => names.includes(x.name))) {
      assert.ok(
        unitsAgree(VARIABLES[c.name].unit, c.unit),
        `${c.name}: ${VARIABLES[c.name].unit} and ${c.unit}`,
      );
    }
  }
});

test("a session in another unit than the sensor's is refused, naming both", () => {
  const info = parseResponse(PH_INFO);
  const r = parseResponse(PH_READING);
  const message =
    "The sensor reports ph in pH; this session records ph in mol/L: type the values, or make a session in the sensor's unit.";
  assert.throws(
    () => measurementFromReading(r, 'ph', info, { unit: 'mol/L' }),
    (e) => e instanceof ProtocolError && e.code === 'unit_mismatch' && e.message === message,
  );
  assert.equal(sessionMismatch('ph', info, { unit: 'mol/L' }).message, message);
  assert.equal(sessionMismatch('temperature', info, { unit: 'degF' }).code, 'unit_mismatch');
  // Without a unit, or without INFO, the unit is not checked.
  assert.equal(measurementFromReading(r, 'ph', info).value, 6.52);
  assert.equal(measurementFromReading(r, 'ph', undefined, { unit: 'mol/L' }).value, 6.52);
  assert.equal(measurementFromReading(r, 'ph', info, { unit: '' }).value, 6.52);
  // The error of a failed READ comes first: it says what to do about the sensor.
  assert.throws(
    () =>
      measurementFromReading({ ok: false, type: 'error', code: 'sensor_absent' }, 'ph', info, {
        unit: 'mol/L',
      }),
    (e) => e.code === 'sensor_absent',
  );
});

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, existsSync } from 'node:fs';
import { spawn } from 'node:child_process';
import readline from 'node:readline';
import { fileURLToPath } from 'node:url';
import {
  LineAssembler,
  parseResponse,
  requestLine,
  chunkRequest,
  measurementFromReading,
  SensorClient,
  ProtocolError,
  sensorMeasures,
  NUS_SERVICE,
  NUS_RX,
  NUS_TX,
  MAX_RESPONSE_LINE_BYTES,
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
    const lines = m[2]
      .split('\n')
      .filter((l) => l.startsWith('>') || l.startsWith('<'))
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
    if (t.flags.includes('--mtu')) continue; // notification mode, tested below
    const stream = t.lines
      .filter((l) => l.dir === '<')
      .map((l) => `${l.text}\n`)
      .join('');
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
  const lines = t.lines
    .filter((l) => l.dir === '<')
    .flatMap((l) => {
      const payload = JSON.parse(l.text);
      assert.ok(payload.length <= 20, 'a notification at MTU 23 carries at most 20 bytes');
      return a.push(payload);
    });
  assert.equal(lines.length, 1);
  assert.deepEqual(parseResponse(lines[0]), {
    ok: true,
    type: 'pong',
    id: 'p1',
    protocol: 1,
    firmware: '0.1.0',
    uptime_ms: 0,
  });
});

test("the document's readings become the session variable and a Sensor message", () => {
  const read = transcripts().find((x) => x.flags.includes('--raw-counts 2650'));
  const line = read.lines.find((l) => l.dir === '<' && l.text.includes('"id":"r1"')).text;
  const r = parseResponse(line);
  assert.deepEqual(measurementFromReading(r, 'vwc'), {
    value: 0.332,
    sensor: {
      sensorId: 'METER-TER12-T12-00000001',
      vwcM3m3: 0.332,
      temperatureC: 22.3,
      ecUsCm: 120,
    },
  });
  assert.equal(measurementFromReading(r, 'temperature').value, 22.3);
  assert.equal(measurementFromReading(r, 'ec').value, 120);
  assert.throws(
    () => measurementFromReading(r, 'ph'),
    (e) => e.code === 'no_channel',
  );
  assert.ok(sensorMeasures('vwc') && !sensorMeasures('ph') && !sensorMeasures('toString'));
});

test('invalid channels are refused with the reason, valid ones pass through', () => {
  const bad = transcripts().find((x) => x.flags.includes('--raw-counts 1700'));
  const r = parseResponse(
    bad.lines.find((l) => l.dir === '<' && l.text.includes('"id":"e1"')).text,
  );
  assert.throws(
    () => measurementFromReading(r, 'vwc'),
    (e) => e.code === 'channel_out_of_range' && /calibrated range/.test(e.message),
  );
  assert.throws(
    () => measurementFromReading(r, 'temperature'),
    (e) => e.code === 'channel_sensor_error',
  );
  const ec = measurementFromReading(r, 'ec');
  assert.deepEqual(
    ec,
    { value: 250, sensor: { sensorId: 'METER-TER12-T12-00000001', ecUsCm: 250 } },
    'null channels are left out',
  );

  const errorValue = transcripts().find((x) => x.flags.includes('--fault error-value'));
  const e2 = parseResponse(errorValue.lines.find((l) => l.dir === '<').text);
  assert.throws(
    () => measurementFromReading(e2, 'vwc'),
    (e) => e.code === 'channel_sensor_error',
  );

  const absent = transcripts().find((x) => x.flags.includes('--fault absent'));
  const a1 = parseResponse(absent.lines.find((l) => l.dir === '<').text);
  assert.throws(
    () => measurementFromReading(a1, 'vwc'),
    (e) => e.code === 'sensor_absent' && /plugged/.test(e.message),
  );
});

test('request lines follow the grammar', () => {
  assert.equal(requestLine('READ', 'r1'), 'READ r1\n');
  assert.equal(requestLine('ping'), 'PING\n');
  assert.throws(() => requestLine('FOO'), ProtocolError);
  assert.throws(() => requestLine('READ', 'bad!id'), ProtocolError);
  assert.throws(() => requestLine('READ', 'x'.repeat(17)), ProtocolError);
  const pieces = chunkRequest('READ r123456789012345\n', 20);
  assert.deepEqual(
    pieces.map((p) => p.length),
    [20, 2],
  );
});

test('the assembler drops an over-long line whole and recovers at the next LF', () => {
  let overflows = 0;
  const a = new LineAssembler({
    onOverflow: () => {
      overflows += 1;
    },
  });
  const long = 'x'.repeat(MAX_RESPONSE_LINE_BYTES + 100);
  assert.deepEqual(
    chunks(long, 20).flatMap((c) => a.push(c)),
    [],
  );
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
    attach(c) {
      client = c;
    },
    write: async (bytes) => {
      writes.push(bytes);
      pending += new TextDecoder().decode(bytes);
      let lf;
      while ((lf = pending.indexOf('\n')) >= 0) {
        const line = pending.slice(0, lf);
        pending = pending.slice(lf + 1);
        const response = answer(line);
        if (response !== null)
          queueMicrotask(() =>
            chunks(`${response}\n`, size).forEach((c) =>
              client.onNotification(new TextEncoder().encode(c)),
            ),
          );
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
  const client = new SensorClient({
    write: silent.write,
    setTimer: clock.setTimer,
    clearTimer: clock.clearTimer,
  });
  silent.attach(client);
  const p = client.request('READ');
  let error = null;
  p.catch((e) => {
    error = e;
  });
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
  const client = new SensorClient({
    write: async () => {
      throw new Error('GATT operation failed');
    },
  });
  await assert.rejects(
    client.request('READ'),
    (e) => e.code === 'disconnected' && /GATT/.test(e.message),
  );
});

// The firmware's own implementation, when the build provides it (ctest sets the path).
const simPath = process.env.BIONIC_SENSOR_SIM ?? '';
const simSkip = !simPath || !existsSync(simPath) ? 'BIONIC_SENSOR_SIM not set' : false;

/** Runs `body(client, counts)` against bionic-sensor-sim in notification mode (MTU 23). */
async function withSim(args, body) {
  const sim = spawn(simPath, ['--mtu', '23', ...args]);
  const out = readline.createInterface({ input: sim.stdout });
  const client = new SensorClient({
    write: async (bytes) => {
      sim.stdin.write(Buffer.from(bytes));
    },
  });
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

test(
  'SensorClient against bionic-sensor-sim in notification mode (MTU 23)',
  { skip: simSkip },
  async () => {
    await withSim(
      ['--seed', '7', '--raw-counts', '2650', '--temperature-c', '22.3', '--ec-us-cm', '120'],
      async (client, counts) => {
        const pong = await client.request('PING');
        assert.equal(pong.type, 'pong');
        assert.equal(pong.protocol, 1);
        const info = await client.request('INFO');
        assert.equal(info.sensor_id, 'METER-TER12-T12-00000001');
        const reading = await client.request('READ');
        assert.equal(reading.id, 'r3');
        assert.deepEqual(measurementFromReading(reading, 'vwc').value, 0.332);
        assert.equal(
          measurementFromReading(reading, 'vwc', info, { unit: VARIABLES.vwc.unit }).value,
          0.332,
        );
        assert.ok(counts.notifications > 10, 'responses came in many notifications');
      },
    );
  },
);

test(
  'SensorClient against bionic-sensor-sim with the soil-ph profile',
  { skip: simSkip },
  async () => {
    await withSim(['--profile', 'soil-ph', '--seed', '7'], async (client) => {
      assert.equal((await client.request('PING')).protocol, 1);
      const info = await client.request('INFO');
      assert.equal(info.profile, 'soil-ph');
      assert.ok(
        sensorMeasures('ph', info) &&
          sensorMeasures('temperature', info) &&
          !sensorMeasures('vwc', info),
      );
      const reading = await client.request('READ');
      const { value, sensor } = measurementFromReading(reading, 'ph', info, {
        unit: VARIABLES.ph.unit,
      });
      assert.equal(typeof value, 'number');
      assert.ok(value >= 2 && value <= 12, `pH ${value}`);
      assert.equal(value, reading.channels.ph);
      assert.equal(sensor.sensorId, info.sensor_id);
      assert.equal(sensor.temperatureC, reading.channels.temperature);
      assert.throws(
        () => measurementFromReading(reading, 'vwc', info),
        (e) => e.code === 'no_channel',
      );
    });
  },
);

import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  Outbox,
  classifyStatus,
  memoryStorage,
  webStorage,
  SENT_HISTORY,
  withSentTime,
} from '../lib/outbox.js';
import { FakeClock, settle } from './fake-clock.js';

// A scripted gateway: each call answers with the next entry ('net' = network failure).
function scriptedSend(script) {
  const calls = [];
  const send = async (item) => {
    calls.push({ readingId: item.readingId, body: item.body, url: item.url, token: item.token });
    const next = script.length > 0 ? script.shift() : 201;
    if (next === 'net') throw new TypeError('Failed to fetch');
    if (typeof next === 'object') return next;
    return {
      status: next,
      body: next === 200 ? { accepted: true, duplicate: true } : { accepted: true },
    };
  };
  return { send, calls };
}

function makeOutbox({
  script = [],
  storage = memoryStorage(),
  clock = new FakeClock(),
  ...rest
} = {}) {
  const gw = scriptedSend(script);
  const acks = [];
  const rejects = [];
  const outbox = new Outbox({
    storage,
    send: gw.send,
    now: clock.now,
    setTimer: clock.setTimer,
    clearTimer: clock.clearTimer,
    random: () => 0,
    onAck: (item, body) => acks.push([item.readingId, body]),
    onReject: (item) => rejects.push(item),
    ...rest,
  });
  return { outbox, gw, clock, acks, rejects, storage };
}

const reading = (n) => ({
  readingId: `a1-${String(n).padStart(6, '0')}-beef`,
  url: '/api/v1/sessions/s1/measurements',
  token: 'agent-token',
  body: {
    readingId: `a1-${String(n).padStart(6, '0')}-beef`,
    value: n / 10,
    fix: { latDeg: 1, lonDeg: 2, accuracyM: 3 },
  },
  summary: { value: n / 10 },
});

test('classifyStatus: 2xx ack; 408/425/429/5xx retry the outbox; no reading is refused for a reason a retry changes', () => {
  assert.equal(classifyStatus(201), 'ack');
  assert.equal(classifyStatus(200), 'ack');
  for (const s of [408, 425, 429, 500, 502, 503, 504, 0])
    assert.equal(classifyStatus(s), 'retry', String(s));
  assert.equal(
    classifyStatus(
      503,
      'readingId a1-000003-beef is being stored at this moment; send it again shortly',
    ),
    'retry',
  );
  // The gateway's words (gateway/validation.cpp, reading_admission.cpp, registry_readings.cpp)
  // for refusals of this one reading that a retry or a corrected clock changes: held.
  const held = [
    [
      422,
      "takenUnixMs is ahead of the laptop's clock by more than 10 minutes; check the phone's time",
    ],
    [422, 'takenUnixMs is more than 7 days old'],
    [400, "sentUnixMs is more than a year from the laptop's clock; set the phone's date"],
    [409, 'readingId a1-000003-beef is being stored at this moment; send it again shortly'],
    [422, 'this session holds the most readings it can (20000)'],
    [422, 'the gateway holds the most readings it can (400000)'],
  ];
  for (const [status, message] of held)
    assert.equal(classifyStatus(status, message), 'hold', `${status} ${message}`);
  // Refusals no retry can change: kept, marked refused, shown.
  const refused = [
    [400, 'malformed JSON: unexpected end of input'],
    [400, 'takenUnixMs is required (Unix milliseconds)'],
    [400, 'fix.latDeg must be a latitude between -90 and 90'],
    [400, 'source must be "ble" or "manual"'],
    [401, 'unknown token'],
    [403, 'this token belongs to another session'],
    [403, 'readings are posted with an agent token'],
    [404, "no agent 'a9'"],
    [409, 'readingId a1-000003-beef was sent before with other content'],
    [410, 'the session has ended'],
    [413, 'the body is larger than 16384 bytes'],
    [422, 'value must be between 0 and 0.7 m3/m3'],
    [422, "the position is outside the session's field"],
    [422, 'the position is in an obstacle cell'],
    [422, 'GPS accuracy 40.0 m is worse than this session allows (25.0 m); wait for a better fix'],
    [422, "sensor.vwcM3m3 is the sensor's error value -9999"],
    [422, ''],
  ];
  for (const [status, message] of refused)
    assert.equal(classifyStatus(status, message), 'reject', `${status} ${message}`);
});

test('a reading held for its clock waits with its own backoff while the next ones go; it is never dropped', async () => {
  const clockRefusal = {
    status: 422,
    body: {
      error:
        "takenUnixMs is ahead of the laptop's clock by more than 10 minutes; check the phone's time",
    },
  };
  const { outbox, gw, clock, rejects } = makeOutbox({
    script: [clockRefusal, 201, clockRefusal, clockRefusal, 201],
  });
  outbox.start();
  outbox.add(reading(1));
  outbox.add(reading(2));
  await settle();
  assert.deepEqual(
    gw.calls.map((c) => c.readingId),
    [1, 2].map((n) => reading(n).readingId),
    'the next reading is not held back',
  );
  let held = outbox.pending();
  assert.deepEqual(
    held.map((i) => i.readingId),
    [reading(1).readingId],
  );
  assert.match(held[0].lastError, /clock/, "the gateway's words are kept for the person");
  assert.equal(held[0].lastStatus, 422);
  assert.equal(rejects.length, 0);
  assert.equal(outbox.snapshot().failures, 0, 'the laptop answered: no outage backoff');
  await clock.advance(999);
  assert.equal(gw.calls.length, 2);
  await clock.advance(1);
  assert.equal(gw.calls.length, 3, 'tried again after its own 1 s');
  await clock.advance(2000);
  assert.equal(gw.calls.length, 4, 'then after 2 s');
  // "Send now" (or the link coming back) does not wait for the hold.
  await outbox.retryNow();
  await settle();
  assert.equal(gw.calls.length, 5);
  assert.equal(outbox.pending().length, 0, 'stored once the clock is right');
  assert.equal(outbox.snapshot().sent[0].readingId, reading(1).readingId);
  assert.ok(
    gw.calls
      .filter((c) => c.readingId === reading(1).readingId)
      .every((c) => c.body === gw.calls[0].body),
    'the same bytes each time',
  );
});

test('a held reading survives a reload and is sent by the new page', async () => {
  const storage = memoryStorage();
  const full = {
    status: 422,
    body: { error: 'this session holds the most readings it can (20000)' },
  };
  const first = makeOutbox({ storage, script: [full] });
  first.outbox.start();
  first.outbox.add(reading(1));
  await settle();
  first.outbox.stop();
  assert.equal(first.outbox.pending().length, 1);
  const second = makeOutbox({ storage, clock: first.clock, script: [201] });
  second.outbox.start();
  await settle();
  await first.clock.advance(1000);
  assert.equal(second.outbox.pending().length, 0);
  assert.equal(second.gw.calls.length, 1);
});

test('a reading is sent at once and leaves the outbox on 201', async () => {
  const { outbox, gw, acks } = makeOutbox();
  outbox.start();
  outbox.add(reading(1));
  await settle();
  assert.equal(gw.calls.length, 1);
  assert.deepEqual(JSON.parse(gw.calls[0].body), reading(1).body);
  assert.equal(gw.calls[0].token, 'agent-token');
  assert.equal(outbox.pending().length, 0);
  assert.equal(acks.length, 1);
  assert.equal(outbox.snapshot().sent[0].readingId, reading(1).readingId);
});

test('network failures back off exponentially and retry the same bytes under the same id', async () => {
  const { outbox, gw, clock } = makeOutbox({ script: ['net', 'net', 503, 'net', 201] });
  outbox.start();
  outbox.add(reading(1));
  await settle();
  assert.equal(gw.calls.length, 1);
  // With jitter 0, the delays are 1, 2, 4, 8 s.
  await clock.advance(999);
  assert.equal(gw.calls.length, 1, 'not before 1 s');
  await clock.advance(1);
  assert.equal(gw.calls.length, 2);
  await clock.advance(1999);
  assert.equal(gw.calls.length, 2, 'not before 2 s more');
  await clock.advance(1);
  assert.equal(gw.calls.length, 3);
  await clock.advance(4000);
  assert.equal(gw.calls.length, 4);
  await clock.advance(8000);
  assert.equal(gw.calls.length, 5);
  assert.equal(outbox.pending().length, 0);
  assert.ok(
    gw.calls.every((c) => c.readingId === reading(1).readingId && c.body === gw.calls[0].body),
  );
});

test('a 200 duplicate is an acknowledgement (the answer to an earlier try was lost)', async () => {
  const { outbox, gw, clock } = makeOutbox({ script: ['net', 200] });
  outbox.start();
  outbox.add(reading(1));
  await clock.advance(1000);
  assert.equal(gw.calls.length, 2);
  assert.equal(outbox.pending().length, 0);
  assert.equal(outbox.snapshot().sent[0].duplicate, true);
});

test('the backoff is capped and a long outage does not overflow it', async () => {
  const script = Array(40).fill('net');
  const { outbox, gw, clock } = makeOutbox({ script });
  outbox.start();
  outbox.add(reading(1));
  await clock.advance(30 * 60 * 1000);
  // 1+2+4+8+16 = 31 s, then every 30 s: about 5 + (1800−31)/30 ≈ 63 tries.
  assert.ok(gw.calls.length >= 40, `${gw.calls.length}`);
  const s = outbox.snapshot();
  assert.ok(s.retryAtMs - clock.now() <= 30000, 'capped at 30 s');
});

test('a refusal no retry can change is permanent: kept, shown, never resent; the queue moves on', async () => {
  const { outbox, gw, clock, rejects } = makeOutbox({
    script: [
      { status: 422, body: { error: 'fix.accuracyM 40 is worse than the session allows (25 m)' } },
      201,
    ],
  });
  outbox.start();
  outbox.add(reading(1));
  outbox.add(reading(2));
  await settle();
  assert.equal(gw.calls.length, 2);
  assert.equal(outbox.pending().length, 0);
  const rejected = outbox.rejected();
  assert.equal(rejected.length, 1);
  assert.equal(rejected[0].readingId, reading(1).readingId);
  assert.equal(rejected[0].lastStatus, 422);
  assert.match(rejected[0].lastError, /accuracyM 40/);
  assert.equal(rejects.length, 1);
  await clock.advance(10 * 60 * 1000);
  assert.equal(gw.calls.length, 2, 'a rejected reading is not retried');
  assert.equal(outbox.dismiss(reading(1).readingId), true);
  assert.equal(outbox.rejected().length, 0);
});

test('429 is retried, honouring Retry-After when longer than the backoff', async () => {
  const { outbox, gw, clock } = makeOutbox({
    script: [{ status: 429, body: { error: 'slow down' }, retryAfterS: 5 }, 201],
  });
  outbox.start();
  outbox.add(reading(1));
  await settle();
  await clock.advance(4999);
  assert.equal(gw.calls.length, 1);
  await clock.advance(1);
  assert.equal(gw.calls.length, 2);
  assert.equal(outbox.pending().length, 0);
});

test('readings leave in the order taken; a failing head holds the others back', async () => {
  const { outbox, gw, clock } = makeOutbox({ script: ['net', 201, 201, 201] });
  outbox.start();
  outbox.add(reading(1));
  outbox.add(reading(2));
  outbox.add(reading(3));
  await settle();
  assert.deepEqual(
    gw.calls.map((c) => c.readingId),
    [reading(1).readingId],
  );
  await clock.advance(1000);
  assert.deepEqual(
    gw.calls.map((c) => c.readingId),
    [1, 1, 2, 3].map((n) => reading(n).readingId),
  );
});

test('the outbox survives a reload: a new Outbox on the same storage sends what was left', async () => {
  const storage = memoryStorage();
  const first = makeOutbox({ script: ['net', 'net', 'net'], storage });
  first.outbox.start();
  first.outbox.add(reading(1));
  first.outbox.add(reading(2));
  await settle();
  first.outbox.stop(); // the page goes away
  assert.equal(first.gw.calls.length, 1);

  const second = makeOutbox({ script: [201, 201], storage });
  assert.equal(second.outbox.pending().length, 2);
  second.outbox.start();
  await second.clock.advance(60000);
  assert.deepEqual(
    second.gw.calls.map((c) => c.readingId),
    [reading(1).readingId, reading(2).readingId],
  );
  assert.equal(second.gw.calls[0].body, first.gw.calls[0].body, 'the same bytes after the reload');
  assert.equal(second.outbox.pending().length, 0);
});

test('retryNow skips the backoff wait', async () => {
  const { outbox, gw } = makeOutbox({ script: ['net', 'net', 'net', 201] });
  outbox.start();
  outbox.add(reading(1));
  await settle();
  await outbox.retryNow();
  await settle();
  assert.equal(gw.calls.length, 2);
  await outbox.retryNow();
  await settle();
  await outbox.retryNow();
  await settle();
  assert.equal(gw.calls.length, 4);
  assert.equal(outbox.pending().length, 0);
});

test('adding an id twice keeps the first copy', () => {
  const { outbox } = makeOutbox();
  assert.equal(outbox.add(reading(1)), true);
  assert.equal(outbox.add({ ...reading(1), body: { other: true } }), false);
  assert.equal(outbox.pending().length, 1);
  assert.deepEqual(JSON.parse(outbox.pending()[0].body), reading(1).body);
});

test("two pages on one storage see each other's readings", () => {
  const storage = memoryStorage();
  const a = makeOutbox({ storage });
  const b = makeOutbox({ storage });
  a.outbox.add(reading(1));
  b.outbox.add(reading(2));
  assert.deepEqual(
    a.outbox.pending().map((i) => i.readingId),
    [reading(1).readingId, reading(2).readingId],
  );
});

test('the sent history is bounded', async () => {
  const { outbox } = makeOutbox();
  outbox.start();
  for (let n = 1; n <= SENT_HISTORY + 5; n++) outbox.add(reading(n));
  await settle();
  const s = outbox.snapshot();
  assert.equal(s.items.length, 0);
  assert.equal(s.sent.length, SENT_HISTORY);
  assert.equal(s.sent[0].readingId, reading(SENT_HISTORY + 5).readingId, 'newest first');
});

test('webStorage persists JSON under one key; a storage failure keeps the reading in memory', () => {
  const backing = new Map();
  const ls = {
    getItem: (k) => (backing.has(k) ? backing.get(k) : null),
    setItem: (k, v) => backing.set(k, v),
  };
  const storage = webStorage('bionic.outbox', ls);
  const { outbox } = makeOutbox({ storage });
  outbox.add(reading(1));
  assert.equal(JSON.parse(backing.get('bionic.outbox')).items[0].readingId, reading(1).readingId);

  const errors = [];
  const full = {
    load: () => null,
    save: () => {
      throw new Error('QuotaExceededError');
    },
  };
  const broken = makeOutbox({ storage: full, onError: (e) => errors.push(e.message) });
  broken.outbox.add(reading(2));
  assert.deepEqual(errors, ['QuotaExceededError']);
  assert.equal(broken.outbox.pending().length, 1);
});

test('each attempt says when it was sent, so the gateway can correct a wrong phone clock', () => {
  const body = JSON.stringify({ readingId: 'r-1', takenUnixMs: '1765760000000', value: 0.3 });
  const sent = JSON.parse(withSentTime(body, 1765763600123.7));
  assert.equal(sent.sentUnixMs, '1765763600123');
  assert.equal(sent.takenUnixMs, '1765760000000');
  assert.equal(sent.readingId, 'r-1');
  // A later attempt says its own time; the stored body is not changed.
  assert.equal(JSON.parse(withSentTime(body, 1765763700000)).sentUnixMs, '1765763700000');
  assert.equal(JSON.parse(body).sentUnixMs, undefined);
  // What is not a JSON object goes out as it is.
  assert.equal(withSentTime('not json', 1), 'not json');
  assert.equal(withSentTime('[1,2]', 1), '[1,2]');
});

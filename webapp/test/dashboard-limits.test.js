import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  NEAR_LIMIT_SHARE,
  sessionLimitWarning,
  gatewayLimitWarnings,
} from '../lib/dashboard-limits.js';
import { session } from '../lib/proto.js';

const en = { locales: 'en-US' };
const limit = (name, used, max) => ({ name, ...(used ? { used } : {}), ...(max ? { max } : {}) });

test('the warning starts at nine tenths of a bound', () => {
  assert.equal(NEAR_LIMIT_SHARE, 0.9);
});

test('a session below nine tenths of its readings: no warning', () => {
  assert.equal(sessionLimitWarning({ readings: 17999, readingsMax: 20000 }, en), '');
  assert.equal(sessionLimitWarning({ readings: 0, readingsMax: 20000 }, en), '');
  assert.equal(sessionLimitWarning({ readingsMax: 20000 }, en), '', 'readings omitted: none');
  assert.equal(sessionLimitWarning({ readings: 8, readingsMax: 10 }, en), '');
});

test('a session at and above nine tenths of its readings: how many, and what to do', () => {
  assert.equal(
    sessionLimitWarning({ readings: 18000, readingsMax: 20000 }, en),
    'This session holds 18,000 of the 20,000 readings it can hold; readings beyond that are refused. End it and start a new session to go on.',
  );
  assert.match(
    sessionLimitWarning({ readings: 19999, readingsMax: 20000 }, en),
    /^This session holds 19,999 of the 20,000 readings/,
  );
  assert.match(
    sessionLimitWarning({ readings: 9, readingsMax: 10 }, en),
    /holds 9 of the 10 readings/,
    'exactly nine tenths of a small bound',
  );
  assert.match(sessionLimitWarning({ readings: 27, readingsMax: 30 }, en), /holds 27 of the 30/);
});

test('a full session says it is full', () => {
  const full =
    'This session is full: it holds 20,000 readings, the most it can; new readings are refused.';
  assert.equal(sessionLimitWarning({ readings: 20000, readingsMax: 20000 }, en), full);
  assert.equal(
    sessionLimitWarning({ readings: 20000, readingsMax: '20000' }, en),
    full,
    'a uint32 sent as a string',
  );
  assert.match(
    sessionLimitWarning({ readings: 20001, readingsMax: 20000 }, en),
    /^This session is full: it holds 20,001 readings/,
  );
});

test('a session whose bound is not said, no session, or an ended one: no warning', () => {
  assert.equal(
    sessionLimitWarning({ readings: 20000 }, en),
    '',
    'readingsMax omitted (proto3 JSON: 0)',
  );
  assert.equal(sessionLimitWarning({ readings: 20000, readingsMax: 0 }, en), '');
  assert.equal(
    sessionLimitWarning(session({ sessionId: 's-1', readings: 20000 }), en),
    '',
    'through proto.session',
  );
  assert.equal(sessionLimitWarning(null, en), '');
  assert.equal(sessionLimitWarning(undefined), '');
  assert.equal(
    sessionLimitWarning({ readings: 20000, readingsMax: 20000, endedUnixMs: '1765760000000' }, en),
    '',
    'ended: it takes none anyway',
  );
  assert.match(
    sessionLimitWarning(session({ sessionId: 's-1', readings: 19000, readingsMax: 20000 }), en),
    /19,000 of the 20,000/,
  );
});

test('the counts are grouped in the language asked for', () => {
  assert.match(
    sessionLimitWarning({ readings: 18000, readingsMax: 20000 }, { locales: 'de-DE' }),
    /holds 18\.000 of the 20\.000 readings/,
  );
  assert.deepEqual(
    gatewayLimitWarnings({ limits: [limit('readings', 380000, 400000)] }, { locales: 'de-DE' }),
    ['380.000 of 400.000 readings in the gateway: new readings will soon be refused.'],
  );
  assert.equal(
    typeof sessionLimitWarning({ readings: 18000, readingsMax: 20000 }),
    'string',
    "the browser's language by default",
  );
});

test("the gateway's bounds nearing their max: one sentence each, in the gateway's order", () => {
  const health = {
    status: 'ok',
    limits: [
      limit('sessions', 58, 64),
      limit('agents', 12, 2048),
      limit('readings', 360000, 400000),
      limit('krigingMemoryMb', 3700, 4096),
      limit('eventStreams', 470, 512),
      limit('agents', 1900, 2048),
    ],
  };
  assert.deepEqual(gatewayLimitWarnings(health, en), [
    '58 of 64 sessions running: new sessions will soon be refused.',
    '360,000 of 400,000 readings in the gateway: new readings will soon be refused.',
    "3,700 of 4,096 MiB of the kriging service's memory budget are committed to the sessions it keeps: a new session, or a large grid, will soon be refused.",
    '470 of 512 live event streams: new event streams will soon be refused.',
    '1,900 of 2,048 people joined: new joins will soon be refused.',
  ]);
});

test('below nine tenths, exactly nine tenths and just under the max', () => {
  assert.deepEqual(
    gatewayLimitWarnings({ limits: [limit('sessions', 57, 64)] }, en),
    [],
    '57 of 64 is below 0.9',
  );
  assert.deepEqual(gatewayLimitWarnings({ limits: [limit('sessions', 9, 10)] }, en), [
    '9 of 10 sessions running: new sessions will soon be refused.',
  ]);
  assert.deepEqual(gatewayLimitWarnings({ limits: [limit('sessions', 63, 64)] }, en), [
    '63 of 64 sessions running: new sessions will soon be refused.',
  ]);
});

test('a bound reached is not repeated: the gateway lists it among its problems', () => {
  const health = {
    status: 'degraded',
    problems: ['sessions: the limit of 64 is reached; more are refused'],
    limits: [
      limit('sessions', 64, 64),
      limit('readings', 400001, 400000),
      limit('krigingMemoryMb', 4000, 4096),
    ],
  };
  assert.deepEqual(gatewayLimitWarnings(health, en), [
    "4,000 of 4,096 MiB of the kriging service's memory budget are committed to the sessions it keeps: a new session, or a large grid, will soon be refused.",
  ]);
});

test('used omitted (0), max omitted (no bound), no limits or no answer: no warning', () => {
  assert.deepEqual(
    gatewayLimitWarnings({ limits: [{ name: 'krigingMemoryMb', max: 4096 }] }, en),
    [],
  );
  assert.deepEqual(
    gatewayLimitWarnings({ limits: [{ name: 'sessions', used: 5 }] }, en),
    [],
    'max 0: not bounded',
  );
  assert.deepEqual(gatewayLimitWarnings({ limits: [{ name: 'sessions' }] }, en), []);
  assert.deepEqual(gatewayLimitWarnings({ status: 'ok' }, en), []);
  assert.deepEqual(gatewayLimitWarnings(null, en), []);
  assert.deepEqual(gatewayLimitWarnings(undefined), []);
  assert.deepEqual(
    gatewayLimitWarnings({ limits: [{ name: 'sessions', used: '60', max: '64' }] }, en),
    ['60 of 64 sessions running: new sessions will soon be refused.'],
    'numbers sent as strings',
  );
});

test('a bound of an unknown name is said by its name', () => {
  assert.deepEqual(gatewayLimitWarnings({ limits: [limit('gpuSlots', 15, 16)] }, en), [
    '15 of 16 gpuSlots: more will soon be refused.',
  ]);
  assert.deepEqual(
    gatewayLimitWarnings({ limits: [limit('toString', 15, 16)] }, en),
    ['15 of 16 toString: more will soon be refused.'],
    'not an Object property',
  );
  assert.deepEqual(
    gatewayLimitWarnings({ limits: [{ used: 15, max: 16 }] }, en),
    [],
    'no name: nothing to say',
  );
});

test('the fullest session and the connections have words of their own; a bound said elsewhere can be left out', () => {
  // Each bound with the sentence it gets.
  const said = [
    [
      limit('readingsInOneSession', 19000, 20000),
      '19,000 of 20,000 readings in the fullest session: its new readings will soon be refused.',
    ],
    [
      limit('connectionsHttps', 1000, 1024),
      '1,000 of 1,024 HTTPS connections open: new phone connections will soon be refused.',
    ],
    [
      limit('connections', 250, 256),
      '250 of 256 connections open: new connections will soon be refused.',
    ],
  ];
  const health = { limits: said.map(([bound]) => bound) };
  assert.deepEqual(
    gatewayLimitWarnings(health, en),
    said.map(([, sentence]) => sentence),
  );
  assert.equal(gatewayLimitWarnings(health, { ...en, omit: ['readingsInOneSession'] }).length, 2);
});

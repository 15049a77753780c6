import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  PhoneStore,
  initialState,
  reportedFix,
  gateOf,
  hereCell,
  readingPath,
  joinLinkChange,
  tokenRefusedText,
  TRACK_MAX_POINTS,
  TAKEN_MAX,
  SESSION_ENDED_NOTICE,
} from '../lib/phone-state.js';
import { fromLocal } from '../lib/geo.js';
import { mapStale } from '../lib/api.js';
import { grid, origin } from './newark-field.js';

const at = (e, n, accuracyM = 5) => ({ ...fromLocal(origin, { eastM: e, northM: n }), accuracyM });
const session = {
  sessionId: 's1',
  name: 'Plot',
  unit: 'm3/m3',
  maxGpsAccuracyM: 25,
  grid,
  obstacles: [],
  endedUnixMs: 0,
};
const agent = { agentId: 'a1', agentToken: 'tok', displayName: 'Ana', joinToken: 'jt' };

/** A store with a recorder of every notification: [transition, state, previous]. */
function recorded(store = new PhoneStore()) {
  const calls = [];
  store.subscribe((s, prev, name) => calls.push([name, s, prev]));
  return { store, calls };
}

/** A store on the field screen of session s1 as agent a1. */
function onField(extra = {}) {
  const store = new PhoneStore();
  store.opened({ sessionId: 's1', joinToken: 'jt' });
  store.joined(agent);
  store.fieldOpened({ session, ...extra });
  return recorded(store);
}

test('the state is frozen and replaced, never changed in place', () => {
  const { store } = onField();
  const before = store.state;
  assert.ok(Object.isFrozen(before));
  assert.throws(() => {
    before.link = 'live';
  }, TypeError);
  store.linkChanged('live');
  assert.notEqual(store.state, before);
  assert.equal(before.link, 'connecting', 'the previous state is untouched');
  assert.equal(store.state.link, 'live');
});

test('subscribers hear each change once with the transition name and the previous state; no-ops are silent', () => {
  const { store, calls } = onField();
  const s0 = store.state;
  assert.equal(store.linkChanged('live'), true);
  assert.equal(store.linkChanged('live'), false, 'the same verdict again is no change');
  assert.equal(calls.length, 1);
  const [name, s, prev] = calls[0];
  assert.equal(name, 'linkChanged');
  assert.equal(s, store.state);
  assert.equal(prev, s0);
  const second = [];
  const unsubscribe = store.subscribe((st, p, n) => second.push(n));
  store.linkChanged('offline');
  unsubscribe();
  store.linkChanged('live');
  assert.deepEqual(second, ['linkChanged'], 'an unsubscribed function hears nothing more');
  assert.deepEqual(
    calls.map((c) => c[0]),
    ['linkChanged', 'linkChanged', 'linkChanged'],
  );
});

test('opened and joined: a remembered agent brings its join token; a malformed agent is refused', () => {
  const { store, calls } = recorded();
  assert.throws(() => store.joined(agent), /no session/, 'joining needs a session');
  store.opened({ sessionId: 's1' });
  assert.equal(store.state.joinToken, '');
  assert.throws(() => store.joined({ agentId: 'a1' }), TypeError);
  assert.throws(() => store.joined({ agentId: '', agentToken: 'x' }), TypeError);
  assert.throws(() => store.opened({ sessionId: 7 }), TypeError);
  assert.equal(store.state.agent, null, 'nothing changed by the refused calls');
  store.joined(agent);
  assert.deepEqual(store.state.agent, agent);
  assert.ok(Object.isFrozen(store.state.agent));
  assert.equal(store.state.joinToken, 'jt', 'the stored join token is kept for a rejoin');
  store.forgotten();
  assert.equal(store.state.agent, null);
  assert.deepEqual(
    calls.map((c) => c[0]),
    ['opened', 'joined', 'forgotten'],
  );
});

test('fieldOpened needs an agent, keeps at most the track limit of valid points, and an ended session is ended without a notice', () => {
  const store = new PhoneStore();
  store.opened({ sessionId: 's1' });
  assert.throws(() => store.fieldOpened({ session }), /not joined/);
  store.joined(agent);
  const track = [...Array(TRACK_MAX_POINTS + 5)].map((_, i) => ({
    latDeg: 40 + i * 1e-4,
    lonDeg: -74,
    t: i,
  }));
  track.push({ latDeg: 'x', lonDeg: null });
  const lastReading = { goalSeq: 2, cell: { col: 1, row: 1 }, readingId: 'a1-3' };
  store.fieldOpened({ session: { ...session, endedUnixMs: 5 }, track, lastReading });
  assert.equal(store.state.track.length, TRACK_MAX_POINTS);
  assert.equal(store.state.track[0].t, 5, 'the oldest points go first');
  assert.deepEqual(store.state.lastReading, lastReading);
  assert.equal(store.state.ended, true);
  assert.equal(store.state.notice, '');
});

test('sessionUpdated takes the session; an ending says so once and is never undone; another session is ignored', () => {
  const { store, calls } = onField();
  const renamed = { ...session, name: 'Plot B' };
  assert.equal(store.sessionUpdated(renamed), true);
  assert.equal(store.state.session, renamed);
  assert.equal(store.sessionUpdated({ ...session, sessionId: 'other' }), false);
  assert.equal(store.sessionUpdated(null), false);
  assert.equal(store.state.session, renamed);
  store.sessionUpdated({ ...session, endedUnixMs: 99 });
  assert.equal(store.state.ended, true);
  assert.equal(store.state.notice, SESSION_ENDED_NOTICE);
  store.noticed('something else');
  assert.equal(store.sessionEnded('again'), false, 'the end is said once');
  assert.equal(store.state.notice, 'something else');
  store.sessionUpdated({ ...session, endedUnixMs: 0 });
  assert.equal(store.state.ended, true, 'a stale session does not reopen it');
  assert.deepEqual(
    calls.map((c) => c[0]),
    ['sessionUpdated', 'sessionUpdated', 'sessionEnded', 'noticed', 'sessionUpdated'],
  );
});

test("sessionEnded with the gateway's message", () => {
  const { store } = onField();
  assert.equal(store.sessionEnded('Session s1 has ended'), true);
  assert.equal(store.state.notice, 'Session s1 has ended');
  assert.equal(store.state.noticeIsError, false);
});

test('positionFixed sets the fix, clears the GPS error and extends the track only after a metre', () => {
  const { store, calls } = onField();
  store.positionFailed('No GPS position');
  assert.equal(store.state.geoError, 'No GPS position');
  store.positionFixed({ ...at(50, 50), atMs: 10 }, 1000);
  assert.equal(store.state.geoError, '');
  assert.equal(store.state.fix.atMs, 10);
  assert.equal(store.state.track.length, 1);
  assert.equal(store.state.track[0].t, 1000);
  store.positionFixed(at(50.5, 50), 2000);
  assert.equal(store.state.track.length, 1, 'half a metre is GPS noise');
  assert.equal(store.state.fix.latDeg, at(50.5, 50).latDeg, 'but the fix is the newest');
  store.positionFixed(at(52, 50), 3000);
  assert.equal(store.state.track.length, 2);
  assert.equal(store.positionFixed({ latDeg: NaN, lonDeg: 1, accuracyM: 3 }), false);
  assert.equal(store.positionFixed(null), false);
  assert.equal(store.state.track.length, 2);
  store.positionFailed('Still waiting');
  assert.notEqual(store.state.fix, null, 'a failure keeps the last fix');
  assert.deepEqual(
    calls.map((c) => c[0]),
    ['positionFailed', 'positionFixed', 'positionFixed', 'positionFixed', 'positionFailed'],
  );
});

test('the track keeps its newest TRACK_MAX_POINTS points', () => {
  const { store } = onField();
  for (let i = 0; i <= TRACK_MAX_POINTS; i++) store.positionFixed(at(0, i * 1.01), i);
  assert.equal(store.state.track.length, TRACK_MAX_POINTS);
  assert.equal(store.state.track[0].t, 1);
  assert.equal(store.state.track.at(-1).t, TRACK_MAX_POINTS);
});

test('compass: the plan, the heading, and a refusal that matters only without a heading', () => {
  const { store } = onField();
  store.compassPlanned({ available: true, note: 'tap anywhere to allow the compass' });
  assert.equal(store.state.compass, 'waiting');
  store.compassAnswered({ granted: false, reason: 'compass refused' });
  assert.equal(store.state.compassNote, 'compass refused');
  assert.equal(store.state.compass, 'refused', 'until the page is loaded again');
  store.compassAnswered({ granted: true });
  assert.equal(store.state.compassNote, '');
  assert.equal(store.state.compass, 'waiting');
  assert.equal(store.headingChanged(NaN), false);
  store.headingChanged(123.4, 'calibrate');
  assert.deepEqual([store.state.heading, store.state.compassNote], [123.4, 'calibrate']);
  assert.equal(
    store.compassAnswered({ granted: false, reason: 'refused' }),
    false,
    'a heading is there: nothing to say',
  );
  assert.equal(store.state.compassNote, 'calibrate');
  store.compassPlanned({ available: false });
  assert.equal(store.state.compass, 'none');
});

test('goalReceived keeps the newest goal by seq', () => {
  const { store, calls } = onField();
  const g2 = { seq: 2, waypoint: { col: 1, row: 1 } };
  assert.equal(store.goalReceived(g2), true);
  assert.equal(store.goalReceived({ seq: 1, waypoint: { col: 5, row: 5 } }), false, 'older');
  assert.equal(store.goalReceived({ seq: 2, waypoint: { col: 5, row: 5 } }), false, 'as old');
  assert.equal(store.goalReceived(null), false);
  assert.equal(store.state.goal, g2);
  const g3 = { seq: 3, waypoint: { col: 2, row: 2 } };
  store.goalReceived(g3);
  assert.equal(store.state.goal, g3);
  assert.equal(calls.length, 2);
});

test('maps: announced, stale until fetched, an older fetch ignored', () => {
  const { store } = onField();
  assert.equal(mapStale(store.state), false, 'nothing announced');
  store.mapAnnounced({ version: 3 });
  assert.equal(mapStale(store.state), true);
  store.mapReceived({ version: 3 });
  assert.equal(mapStale(store.state), false);
  assert.equal(store.mapReceived({ version: 2 }), false);
  assert.equal(store.mapReceived(null), false);
  assert.equal(store.state.map.version, 3);
  store.mapAnnounced({ version: 4 });
  assert.equal(mapStale(store.state), true);
});

test('agents, in-field, layer, wake lock and sensor: plain facts; unknown values refused or ignored', () => {
  const { store } = onField();
  store.agentsListed([{ agentId: 'a2' }]);
  assert.equal(store.state.agents.length, 1);
  assert.equal(store.agentsListed('nope'), false);
  store.inFieldReported(undefined);
  assert.equal(store.state.inField, false);
  store.inFieldReported(true);
  assert.equal(store.state.inField, true);
  assert.equal(store.layerChosen('variance'), true);
  assert.equal(store.layerChosen('rainbow'), false);
  assert.equal(store.state.layer, 'variance');
  store.wakeLockChanged('screen kept on');
  assert.equal(store.state.wakeLockNote, 'screen kept on');
  store.sensorChanged('connected', 'TEROS-1');
  assert.deepEqual([store.state.sensorStatus, store.state.sensorDetail], ['connected', 'TEROS-1']);
  assert.throws(() => store.sensorChanged('melted'), RangeError);
  assert.throws(() => store.linkChanged('maybe'), RangeError);
  assert.equal(store.state.link, 'connecting');
});

test('a reading queued becomes the last reading and the notice speaks of it until it is acknowledged', () => {
  const { store } = onField();
  assert.throws(() => store.readingQueued({ readingId: '' }), TypeError);
  store.readingQueued({
    readingId: 'a1-1',
    goalSeq: 4,
    cell: { col: 2, row: 3, inside: true },
    notice: 'saved; sending…',
  });
  assert.deepEqual(store.state.lastReading, {
    goalSeq: 4,
    cell: { col: 2, row: 3 },
    readingId: 'a1-1',
  });
  assert.equal(store.state.notice, 'saved; sending…');
  assert.equal(
    store.readingAcknowledged('a1-0', 'other reached'),
    false,
    'another reading: the notice stays',
  );
  assert.equal(store.readingAcknowledged('a1-1', 'reached the laptop ✓'), true);
  assert.equal(store.state.notice, 'reached the laptop ✓');
  assert.equal(store.readingAcknowledged('a1-1', 'again'), false, 'said once');
  store.readingQueued({ readingId: 'a1-2', notice: 'saved' });
  store.noticed('A reading was refused', true);
  assert.equal(
    store.readingAcknowledged('a1-2', 'reached'),
    false,
    'a newer notice is not replaced',
  );
  assert.equal(store.state.noticeIsError, true);
  const fresh = new PhoneStore();
  fresh.opened({ sessionId: 's1' });
  assert.throws(() => fresh.readingQueued({ readingId: 'x-1' }), /not joined/);
});

test('the cells of the readings taken: kept across a reload, a refused one forgotten, bounded', () => {
  const { store } = onField({
    taken: [{ readingId: 'a1-1', col: 1, row: 1 }, { col: 'x', row: 2 }, null],
  });
  assert.deepEqual(
    store.state.taken,
    [{ readingId: 'a1-1', col: 1, row: 1 }],
    'what was stored, valid cells only',
  );
  store.readingQueued({ readingId: 'a1-2', goalSeq: 1, cell: { col: 2, row: 1, inside: true } });
  store.readingQueued({ readingId: 'a1-3', goalSeq: 1, cell: null });
  assert.deepEqual(
    store.state.taken.map((t) => t.readingId),
    ['a1-1', 'a1-2'],
    'a reading off the grid has no cell',
  );
  assert.equal(store.readingRefused('a1-2'), true);
  assert.deepEqual(
    store.state.taken.map((t) => t.readingId),
    ['a1-1'],
  );
  assert.equal(store.readingRefused('a1-9'), false, 'not one of them: nothing changes');
  const many = Array.from({ length: TAKEN_MAX + 5 }, (_, i) => ({
    readingId: `r${i}`,
    col: i % 15,
    row: 0,
  }));
  const { store: full } = onField({ taken: many });
  assert.equal(full.state.taken.length, TAKEN_MAX);
  assert.equal(full.state.taken[0].readingId, 'r5', 'the newest kept');
});

test('Get Reading: the sensor when one is chosen, the typed value otherwise, and a word when a reload forgot the sensor', () => {
  const { store } = onField();
  assert.equal(readingPath(store.state, { sensorChosen: true }), 'sensor');
  assert.equal(readingPath(store.state), 'manual', 'no sensor ever: the box to type the value');
  store.sensorChanged('forgotten', 'METER-TER12-7: connect it again');
  assert.equal(readingPath(store.state), 'reconnect');
  assert.equal(readingPath(store.state, { sensorChosen: true }), 'sensor');
  store.sensorChanged('connected', 'METER-TER12-7');
  assert.equal(readingPath(store.state, { sensorChosen: true }), 'sensor');
  store.sensorChanged('disconnected', 'METER-TER12-7');
  assert.equal(
    readingPath(store.state),
    'manual',
    'chosen, then left: Get Reading reconnects (the sensor is chosen)',
  );
});

test('a join link opened in the same tab: another session or a new token opens it, the same link or none does nothing', () => {
  const shown = { sessionId: 's-old', joinToken: 'jt-old', joined: true };
  assert.deepEqual(
    joinLinkChange(shown, '#s=s-new&t=jt-new'),
    { action: 'open', sessionId: 's-new', joinToken: 'jt-new' },
    'the newest link of a laptop started afresh',
  );
  assert.equal(
    joinLinkChange(shown, '#s=s-old&t=jt-old').action,
    'ignore',
    'the link already open',
  );
  assert.equal(
    joinLinkChange(shown, '#s=s-old&t=jt-rotated').action,
    'ignore',
    "joined: the phone's own token stands",
  );
  assert.equal(
    joinLinkChange({ ...shown, joined: false }, '#s=s-old&t=jt-rotated').action,
    'open',
    'not joined: the new token is the way in',
  );
  assert.equal(
    joinLinkChange({ ...shown, joined: false }, '#s=s-old').action,
    'ignore',
    'no token: nothing new',
  );
  assert.equal(joinLinkChange(shown, '').action, 'ignore', 'Leave clears the fragment');
  assert.equal(joinLinkChange(shown, '#laptop=abc').action, 'ignore', 'not a join link');
  assert.equal(
    joinLinkChange({ sessionId: '', joinToken: '', joined: false }, '#s=s1&t=jt').action,
    'open',
    'the welcome screen',
  );
  assert.equal(joinLinkChange(null, '#s=s1&t=jt').action, 'open');
});

test('a refused token says the laptop restarted or the link is old, and what to do', () => {
  const join = tokenRefusedText('join', 401, 'unknown token');
  assert.match(join, /^The laptop does not know this join link \(unknown token\)/);
  assert.match(join, /restarted with new data, or the link is old/);
  assert.match(join, /Open the newest join link from the laptop, or scan its QR code again\.$/);
  assert.match(
    tokenRefusedText('agent', 403, 'this token belongs to another session'),
    /^The laptop does not know this phone \(this token belongs to another session\)/,
  );
  assert.match(tokenRefusedText('agent', 401), /^The laptop does not know this phone \(401\): /);
});

test('one sensor read at a time', () => {
  const { store } = onField();
  assert.equal(store.sensorReadStarted(), true);
  assert.equal(store.state.busy, true);
  assert.equal(store.state.notice, 'Reading the sensor…');
  assert.equal(store.sensorReadStarted(), false, 'refused while busy');
  store.sensorReadFinished();
  assert.equal(store.state.busy, false);
  assert.equal(store.sensorReadStarted(), true);
});

test('selectors: the posted fix, the gate and the cell here', () => {
  const { store } = onField();
  assert.equal(reportedFix(store.state), null);
  assert.equal(gateOf(store.state).code, 'no_fix');
  assert.equal(hereCell(store.state), null);
  store.positionFixed(at(55, 35));
  assert.equal(reportedFix(store.state).headingDeg, undefined, 'no heading without a compass');
  store.headingChanged(359.96);
  assert.equal(reportedFix(store.state).headingDeg, 0, 'to 0.1°, 360 is 0');
  assert.equal(gateOf(store.state).ok, true);
  const c = hereCell(store.state);
  assert.deepEqual([c.col, c.row, c.inside], [5, 3, true]);
  assert.deepEqual(
    Object.keys(initialState()).sort(),
    Object.keys(store.state).sort(),
    'no transition adds a field',
  );
});

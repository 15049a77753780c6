import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  DashboardStore,
  initialDashboardState,
  sessionToken,
  startRuleText,
  nextCellOf,
  progressBadge,
} from '../lib/dashboard-state.js';
import * as proto from '../lib/proto.js';
import { StateCell } from '../lib/state-cell.js';
import { mapStale } from '../lib/api.js';

const listed = [
  { sessionId: 's1', joinUrl: 'https://10.0.0.2:8443/app/#s=s1&t=from-url' },
  { sessionId: 's2', joinUrl: '' },
];
const reading = (index) => ({ index, readingId: `r${index}`, agentId: 'a1' });

function following(sid = 's1') {
  const store = new DashboardStore();
  store.sessionsListed(listed);
  store.sessionOpened(sid);
  const names = [];
  store.subscribe((s, prev, name) => names.push(name));
  return { store, names };
}

test('StateCell replaces a frozen value, tells subscribers, and is silent when nothing changes', () => {
  const cell = new StateCell({ a: 1, b: [] });
  const seen = [];
  const off = cell.subscribe((v, prev, name) => seen.push([name, v.a, prev.a]));
  assert.ok(Object.isFrozen(cell.value));
  const before = cell.value;
  assert.equal(cell.change('same', { a: 1, b: before.b }), false);
  assert.equal(cell.value, before);
  assert.equal(cell.change('set', { a: 2 }), true);
  assert.equal(before.a, 1);
  off();
  cell.change('later', { a: 3 });
  assert.deepEqual(seen, [['set', 2, 1]]);
  assert.equal(cell.value.a, 3);
});

test('sessionOpened starts afresh with the join token from the creation, one learned, or the join URL', () => {
  const store = new DashboardStore(initialDashboardState('admin'));
  assert.throws(() => store.sessionOpened(''), TypeError);
  store.sessionsListed(listed);
  store.sessionOpened('s1');
  assert.deepEqual([store.state.joinUrl, store.state.token], [listed[0].joinUrl, 'from-url']);
  store.agentsListed([{ agentId: 'a1' }]);
  store.readingArrived(reading(1));
  store.agentToggled('a1');
  store.mapAnnounced({ version: 2 });
  store.sessionCreated('s2', 'learned');
  store.sessionOpened('s2');
  const s = store.state;
  assert.deepEqual([s.sessionId, s.token, s.joinUrl], ['s2', 'learned', '']);
  assert.deepEqual(
    [s.agents.length, s.readings.size, s.lastIndex, s.selected, s.summary, s.map],
    [0, 0, 0, '', null, null],
  );
  store.sessionOpened('s3', { joinUrl: 'https://x/app/#s=s3&t=u', joinToken: 'created' });
  assert.deepEqual(
    [store.state.token, store.state.joinUrl],
    ['created', 'https://x/app/#s=s3&t=u'],
  );
  assert.equal(sessionToken(store.state), 'admin', 'the admin token first');
  assert.equal(sessionToken({ adminToken: '', token: 'created' }), 'created');
  assert.throws(() => store.sessionCreated('', 'x'), TypeError);
});

test('readings: the next index is added, a gap is reported and not filled, a known one ignored', () => {
  const { store, names } = following();
  assert.equal(store.readingArrived(reading(1)), 'added');
  assert.equal(store.readingArrived(reading(3)), 'gap');
  assert.equal(store.readingArrived(reading(1)), 'known');
  assert.deepEqual([...store.state.readings.keys()], [1]);
  assert.equal(store.state.lastIndex, 1);
  const before = store.state.readings;
  store.readingsListed('s1', { readings: [reading(2), reading(3)], nextAfter: 3 });
  assert.deepEqual([...store.state.readings.keys()], [1, 2, 3]);
  assert.equal(before.size, 1, 'the previous Map is not changed in place');
  assert.equal(store.state.lastIndex, 3);
  store.readingsListed('s1', { readings: [], nextAfter: 7 });
  assert.equal(
    store.state.lastIndex,
    7,
    "the list's nextAfter moves past gaps the gateway skipped",
  );
  assert.equal(
    store.readingsListed('s2', { readings: [reading(8)], nextAfter: 8 }),
    false,
    'a late page of another session',
  );
  assert.equal(store.state.lastIndex, 7);
  assert.deepEqual(names, ['readingArrived', 'readingsListed', 'readingsListed']);
});

test('session, map, link, layer and the person shown', () => {
  const { store } = following();
  assert.equal(store.sessionUpdated({ sessionId: 's2' }), false, 'another session');
  store.sessionUpdated({ sessionId: 's1', joinUrl: '' });
  assert.equal(store.state.joinUrl, listed[0].joinUrl, 'an empty join URL keeps the known one');
  store.sessionUpdated({ sessionId: 's1', joinUrl: 'https://new/app/#s=s1&t=n' });
  assert.equal(store.state.joinUrl, 'https://new/app/#s=s1&t=n');
  store.mapAnnounced({ version: 5 });
  assert.equal(mapStale(store.state), true);
  assert.equal(store.mapReceived('s2', { version: 5 }), false, 'a map of another session');
  store.mapReceived('s1', { version: 5 });
  assert.equal(mapStale(store.state), false);
  assert.equal(store.mapReceived('s1', { version: 4 }), false, 'older');
  assert.throws(() => store.linkChanged('up'), RangeError);
  store.linkChanged('live');
  assert.equal(store.state.link, 'live');
  assert.equal(store.layerChosen('nonsense'), false);
  store.layerChosen('variance');
  assert.equal(store.state.layer, 'variance');
  store.agentToggled('a2');
  assert.equal(store.state.selected, 'a2');
  store.agentToggled('a2');
  assert.equal(store.state.selected, '', 'a second click hides it');
});

test('the create form is offered once; the admin token is trimmed; the field file kept', () => {
  const store = new DashboardStore();
  assert.equal(store.createOffered(), true);
  assert.equal(store.createOffered(), false);
  store.adminTokenSet('  tok  ');
  assert.equal(store.state.adminToken, 'tok');
  store.fieldFileRead('{"type":"FeatureCollection"}');
  assert.equal(store.state.fieldText, '{"type":"FeatureCollection"}');
  assert.equal(store.sessionsListed(null), false);
  assert.equal(store.agentsListed(undefined), false);
});

test('the session list and description name the start rule only when set', () => {
  assert.equal(startRuleText(proto.session({ sessionId: 's1' })), '');
  assert.equal(startRuleText(null), '');
  assert.equal(startRuleText(proto.session({ start: 'ring', startTeamSize: 4 })), 'start: ring');
  assert.equal(
    startRuleText(proto.session({ start: 'ring', startTeamSize: 4 }), { people: true }),
    'start: ring, spots for 4',
  );
  assert.equal(
    startRuleText(proto.session({ start: 'ring:15', startTeamSize: 6 }), { people: true }),
    'start: ring:15, spots for 6',
  );
  assert.equal(
    startRuleText(proto.session({ start: 'centre' }), { people: true }),
    'start: centre',
    'no team size sent',
  );
  assert.equal(
    startRuleText(proto.session({ start: 'users', startTeamSize: 4 }), { people: true }),
    "start: users' choice",
    "users' choice lays out no spots",
  );
});

test('the people table: next cell, "start spot" beside a start spot, nothing for the gone', () => {
  const spot = proto.goal({ seq: '1', waypoint: { col: 7, row: 3 }, startSpot: true });
  assert.deepEqual(nextCellOf(spot), { text: '7, 3', startSpot: true });
  assert.deepEqual(nextCellOf(proto.goal({ seq: '2', waypoint: { col: 8, row: 3 } })), {
    text: '8, 3',
    startSpot: false,
  });
  assert.deepEqual(
    nextCellOf(spot, { gone: true }),
    { text: '–', startSpot: false },
    'gone, or the session ended',
  );
  assert.deepEqual(nextCellOf(null), { text: '–', startSpot: false });
  assert.deepEqual(nextCellOf({ ...spot, finished: true }), { text: 'done', startSpot: false });
});

test('the progress badge says "ended" once the session has ended, whatever the stream', () => {
  assert.deepEqual(progressBadge('live', { endedUnixMs: 0 }), { text: 'live', kind: 'ok' });
  assert.deepEqual(progressBadge('offline', { endedUnixMs: 0 }), { text: 'offline', kind: 'bad' });
  assert.deepEqual(progressBadge('connecting', null), { text: 'connecting', kind: 'warn' });
  assert.deepEqual(progressBadge('live', { endedUnixMs: 1765760000000 }), {
    text: 'ended',
    kind: '',
  });
});

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { ReadingLog } from '../lib/reading-log.js';
import { DashboardStore } from '../lib/dashboard-state.js';
import {
  rowSync,
  mapScene,
  sameScene,
  phoneStatus,
  PHONE_OFFLINE_MS,
} from '../lib/dashboard-redraw.js';
import { createView } from '../dashboard/view.js';
import * as proto from '../lib/proto.js';
import { FakeElement, fakeDocument } from './fake-dom.js';

const NOW = 1_765_760_000_000;
const grid = {
  originLatDeg: 40.7636,
  originLonDeg: -74.1721,
  cellSizeM: 10,
  widthCells: 15,
  heightCells: 15,
};
const fix = { latDeg: 40.7637, lonDeg: -74.172, accuracyM: 4 };
const reading = (index, agentId = 'a1') =>
  proto.reading({
    index: String(index),
    readingId: `r${index}`,
    agentId,
    takenUnixMs: String(NOW - 1000),
    fix,
    value: 0.3,
    source: 'manual',
  });
const agent = (id, name, { seen = NOW - 2000, lat = fix.latDeg, readings = 0 } = {}) =>
  proto.agentInfo({
    agentId: id,
    displayName: name,
    lastSeenUnixMs: String(seen),
    active: true,
    readings,
    fix: { ...fix, latDeg: lat },
  });

function following() {
  const store = new DashboardStore();
  store.sessionsListed([{ sessionId: 's1', joinUrl: '' }]);
  store.sessionOpened('s1');
  store.sessionUpdated(
    proto.session({
      sessionId: 's1',
      name: 'Meadow',
      variable: 'vwc',
      valueMin: 0,
      valueMax: 0.7,
      gridDefined: true,
      grid,
      strategy: 'swarm',
    }),
  );
  store.agentsListed([agent('a1', 'Ada'), agent('a2', 'Bo')]);
  return store;
}

/** The view on a fake page, with its map painter counted instead of drawn and a settable clock. */
function viewed() {
  const doc = fakeDocument();
  const clock = { ms: NOW };
  const scenes = [];
  const view = createView({
    byId: doc.byId,
    createElement: doc.createElement,
    drawMap: (scene) => scenes.push(scene),
    now: () => clock.ms,
  });
  const rows = (id) => doc.byId(id).tBodies[0].children;
  return { view, doc, clock, scenes, rows };
}

test('a reading is added to the log without a copy; the logs before it do not change', () => {
  const empty = new ReadingLog();
  const one = empty.with([reading(1)]);
  const three = one.with([reading(2), reading(3)]);
  assert.equal(three.shares(one), true, 'the same storage: nothing was copied');
  assert.deepEqual([empty.size, one.size, three.size], [0, 1, 3]);
  assert.deepEqual([...one.keys()], [1]);
  assert.equal(one.get(2), undefined, 'an older log does not see what came after it');
  assert.equal(one.has(1), true);
  assert.deepEqual(
    three.newest(2).map((r) => r.index),
    [3, 2],
  );
  assert.equal(three.with([]), three);
  // Growing an older log again, or a reading known again: a copy, and the others are kept.
  const branch = one.with([proto.reading({ index: '2', readingId: 'other' })]);
  assert.equal(branch.shares(one), false);
  assert.deepEqual([branch.get(2).readingId, three.get(2).readingId], ['other', 'r2']);
  const again = three.with([reading(2), reading(4)]);
  assert.deepEqual([...again.keys()], [1, 2, 3, 4]);
  assert.equal(again.get(2).readingId, 'r2');
  assert.deepEqual([...three.keys()], [1, 2, 3]);
});

test('the store adds each new reading to the same storage, and a listed page too', () => {
  const store = following();
  store.readingArrived(reading(1));
  const first = store.state.readings;
  for (let i = 2; i <= 1000; i++) assert.equal(store.readingArrived(reading(i)), 'added');
  store.readingsListed('s1', { readings: [reading(1001), reading(1002)], nextAfter: 1002 });
  assert.equal(
    store.state.readings.shares(first),
    true,
    'a thousand readings later, nothing was copied',
  );
  assert.deepEqual([store.state.readings.size, first.size], [1002, 1]);
  store.sessionOpened('s1');
  assert.equal(store.state.readings.shares(first), false, 'a session opened afresh starts its own');
});

test('rowSync builds only the rows that are new or changed, and keeps the others in place', () => {
  const body = new FakeElement('tbody');
  const built = [];
  const sync = rowSync((row) => {
    built.push(row.id);
    const tr = new FakeElement('tr');
    tr.dataset.id = row.id;
    return tr;
  });
  const ids = () => body.children.map((tr) => tr.dataset.id);
  const rows = (...specs) => specs.map(([id, text]) => ({ id, key: [text] }));
  assert.equal(sync(body, rows(['b', 'B'], ['a', 'A'])), 2);
  const [b, a] = body.children;
  assert.equal(sync(body, rows(['b', 'B'], ['a', 'A'])), 0, 'the same rows again: nothing built');
  assert.deepEqual(body.children, [b, a]);
  assert.equal(
    sync(body, rows(['c', 'C'], ['b', 'B'], ['a', 'A'])),
    1,
    'a new row on top: only it is built',
  );
  assert.deepEqual(ids(), ['c', 'b', 'a']);
  assert.equal(body.children[1], b);
  assert.equal(
    sync(body, rows(['c', 'C'], ['b', 'B2'])),
    1,
    'a changed row is built again, a row that left is removed',
  );
  assert.deepEqual(ids(), ['c', 'b']);
  assert.notEqual(body.children[1], b);
  assert.equal(
    sync(body, rows(['b', 'B2'], ['c', 'C'])),
    0,
    'rows change places without being built',
  );
  assert.deepEqual(ids(), ['b', 'c']);
  assert.deepEqual(built, ['b', 'a', 'c', 'b']);
});

test('the view draws the same state once: no row built and no repaint the second time', () => {
  const store = following();
  for (let i = 1; i <= 3; i++) store.readingArrived(reading(i));
  const { view, scenes, rows } = viewed();
  view.render(store.state);
  assert.deepEqual([rows('agents').length, rows('readings').length], [2, 3]);
  assert.deepEqual(view.drawn, { rows: 5, paints: 1 });
  view.render(store.state);
  assert.deepEqual(
    view.drawn,
    { rows: 5, paints: 1 },
    'the state again (the one-second redraw): nothing drawn',
  );
  store.linkChanged('live');
  view.render(store.state);
  assert.deepEqual(
    view.drawn,
    { rows: 5, paints: 1 },
    'the link is not on the map or in the tables',
  );
  assert.equal(scenes.length, 1);
  assert.equal(scenes[0].readings.size, 3);
});

test('a new reading builds one row and repaints the map once; the table keeps the newest 500', () => {
  const store = following();
  for (let i = 1; i <= 600; i++) store.readingArrived(reading(i));
  const { view, rows } = viewed();
  view.render(store.state);
  assert.equal(rows('readings').length, 500);
  const before = { ...view.drawn };
  store.readingArrived(reading(601));
  view.render(store.state);
  assert.deepEqual(view.drawn, { rows: before.rows + 1, paints: before.paints + 1 });
  const shown = rows('readings');
  assert.deepEqual(
    [shown.length, shown[0].dataset.readingId, shown.at(-1).dataset.readingId],
    [500, 'r601', 'r102'],
  );
});

test('the map is repainted for a new map, a person moved, the layer or the person chosen, not for the clock', () => {
  const store = following();
  const { view, clock, scenes } = viewed();
  view.render(store.state);
  assert.equal(view.drawn.paints, 1);
  // The same people again in a new `agents` event, seen a moment later: the map shows nothing new.
  store.agentsListed([
    agent('a1', 'Ada', { seen: NOW - 1000 }),
    agent('a2', 'Bo', { seen: NOW - 1000 }),
  ]);
  clock.ms += 1000;
  view.render(store.state);
  assert.equal(view.drawn.paints, 1, 'nothing on the map changed');
  store.agentsListed([
    agent('a1', 'Ada', { seen: NOW, lat: fix.latDeg + 0.0001 }),
    agent('a2', 'Bo', { seen: NOW - 1000 }),
  ]);
  view.render(store.state);
  assert.equal(view.drawn.paints, 2, 'a person moved');
  store.mapAnnounced({ version: 2 });
  view.render(store.state);
  assert.equal(view.drawn.paints, 2, 'announced is not received');
  store.mapReceived(
    's1',
    proto.map({ version: '2', widthCells: 15, heightCells: 15, estimate: [], variance: [] }),
  );
  view.render(store.state);
  store.layerChosen('variance');
  view.render(store.state);
  store.agentToggled('a2');
  view.render(store.state);
  assert.equal(view.drawn.paints, 5);
  assert.deepEqual(
    [scenes.at(-1).layer, scenes.at(-1).agents.map((a) => a.self)],
    ['variance', [false, true]],
  );
  for (let s = 0; s < 5; s++) {
    clock.ms += 1000;
    view.render(store.state);
  }
  assert.equal(view.drawn.paints, 5, 'five seconds with nothing new: no repaint');
});

test("a person's row is built again when what it shows changed: last seen, the link, the selection", () => {
  const store = following();
  const { view, clock, rows } = viewed();
  view.render(store.state);
  const built = view.drawn.rows;
  const [ada, bo] = rows('agents');
  assert.equal(ada.children[2].text, '2 s ago');
  clock.ms += 1000;
  view.render(store.state);
  assert.equal(view.drawn.rows, built + 2, 'both rows say "last seen" a second later');
  assert.equal(rows('agents')[0].children[2].text, '3 s ago');
  store.agentToggled('a2');
  view.render(store.state);
  assert.equal(view.drawn.rows, built + 3, 'only the row chosen');
  assert.equal(rows('agents')[1].className, ' selected');
  clock.ms += PHONE_OFFLINE_MS;
  view.render(store.state);
  assert.deepEqual(
    rows('agents').map((tr) => tr.dataset.link),
    ['offline', 'offline'],
  );
  assert.notEqual(rows('agents')[0], ada);
  assert.notEqual(rows('agents')[1], bo);
});

test("map scenes compare by what is drawn; a phone's status", () => {
  const store = following();
  const a = mapScene(store.state);
  store.agentsListed(store.state.agents.map((x) => ({ ...x })));
  assert.equal(sameScene(a, mapScene(store.state)), true, 'new objects for the same people');
  store.readingArrived(reading(1));
  assert.equal(sameScene(a, mapScene(store.state)), false);
  assert.equal(mapScene({ ...store.state, session: null }), null);
  const seen = { lastSeenUnixMs: NOW - 5000, active: true };
  assert.equal(phoneStatus(seen, false, false, NOW).code, 'live');
  assert.equal(phoneStatus(seen, false, false, NOW + PHONE_OFFLINE_MS).code, 'offline');
  assert.equal(phoneStatus(seen, true, false, NOW).code, 'ended');
  assert.equal(phoneStatus({ ...seen, active: false }, false, true, NOW).gone, true);
});

import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  measuredCells,
  otherPeople,
  inMyRegion,
  routeOf,
  offlineTarget,
  offlineWalk,
} from '../lib/walk-offline.js';
import { PhoneStore } from '../lib/phone-state.js';
import { fieldPrompt } from '../lib/policy.js';
import { cellCentre, fromLocal, normaliseGrid } from '../lib/geo.js';

const grid = normaliseGrid({
  originLatDeg: 52.2297,
  originLonDeg: 21.0122,
  cellSizeM: 10,
  widthCells: 8,
  heightCells: 6,
});
const origin = { latDeg: grid.originLatDeg, lonDeg: grid.originLonDeg };
const centre = (c) => ({ ...cellCentre(grid, c), accuracyM: 4 });
const key = (c) => `${c.col},${c.row}`;
const pond = [
  { col: 3, row: 2 },
  { col: 4, row: 2 },
  { col: 3, row: 3 },
  { col: 4, row: 3 },
];

/** Follows offlineTarget from `from` for `steps` readings; → the cells read, in order. */
function walkOn({
  goal = null,
  from,
  steps,
  measured = [],
  others = [],
  agentId = 'a1',
  obstacles = pond,
  variance = null,
}) {
  const done = [...measured];
  const path = [];
  let here = from;
  for (let i = 0; i < steps; i++) {
    const t = offlineTarget({
      grid,
      obstacles,
      goal,
      measured: done,
      from: here,
      agentId,
      others,
      variance,
    });
    if (!t) break;
    path.push(t.cell);
    done.push(t.cell);
    here = t.cell;
  }
  return path;
}

test("measured cells: the phone's own readings, waiting or sent, in this session and inside the field", () => {
  const item = (state, c, sessionId = 's1') => ({ state, summary: { sessionId, ...centre(c) } });
  const cells = measuredCells({
    grid,
    sessionId: 's1',
    taken: [
      { readingId: 'r1', col: 0, row: 0 },
      { readingId: 'r2', col: 0, row: 0 },
    ],
    items: [
      item('pending', { col: 1, row: 0 }),
      item('rejected', { col: 2, row: 0 }),
      item('pending', { col: 5, row: 5 }, 's2'),
    ],
    sent: [
      item('sent', { col: 0, row: 1 }),
      { summary: { sessionId: 's1', ...fromLocal(origin, { eastM: -15, northM: 5 }) } },
      { summary: null },
    ],
  });
  assert.deepEqual(
    cells.map(key).sort(),
    ['0,0', '0,1', '1,0'],
    "each once; not the refused one, another session's or one off the grid",
  );
  assert.deepEqual(
    measuredCells({ grid: null, sessionId: 's1', taken: [{ col: 1, row: 1 }] }),
    [{ col: 1, row: 1 }],
    'without a grid: what the store kept',
  );
});

test('the route in walking order: the waypoint first, each cell once; a finished goal has none', () => {
  const goal = {
    seq: 3,
    waypoint: { col: 2, row: 1 },
    route: [
      { col: 2, row: 1 },
      { col: 3, row: 1 },
      { col: 2, row: 1 },
      { col: 4, row: 1 },
    ],
  };
  assert.deepEqual(routeOf(goal).map(key), ['2,1', '3,1', '4,1']);
  assert.deepEqual(
    routeOf({ ...goal, route: [{ col: 3, row: 1 }] }).map(key),
    ['2,1', '3,1'],
    'a route without its waypoint',
  );
  assert.deepEqual(routeOf({ ...goal, finished: true }), []);
  assert.deepEqual(routeOf(null), []);
});

test("the trial's walk: after a reading elsewhere the arrow never goes back to a cell already measured", () => {
  // Today's fieldPrompt pointed back at the waypoint after every reading elsewhere: W, next, W,
  // next… — 9 readings in 2 cells. The walk takes the waypoint once, then on.
  const goal = {
    seq: 7,
    waypoint: { col: 2, row: 1 },
    route: [
      { col: 2, row: 1 },
      { col: 2, row: 2 },
      { col: 2, row: 3 },
    ],
  };
  const path = walkOn({ goal, from: { col: 1, row: 1 }, measured: [{ col: 1, row: 1 }], steps: 9 });
  assert.equal(path.length, 9);
  assert.deepEqual(
    path.slice(0, 3).map(key),
    ['2,1', '2,2', '2,3'],
    'first the rest of the route, waypoint first',
  );
  const seen = new Set(['1,1']);
  for (const c of path) {
    assert.ok(!seen.has(key(c)), `cell ${key(c)} was measured already: ${path.map(key).join(' ')}`);
    assert.ok(!pond.some((o) => key(o) === key(c)), `cell ${key(c)} is an obstacle`);
    seen.add(key(c));
  }
  // Then the nearest new cell each time: one step from the last reading while one is free.
  for (let i = 3; i < path.length; i++) {
    const d = Math.hypot(path[i].col - path[i - 1].col, path[i].row - path[i - 1].row);
    assert.ok(
      d <= Math.SQRT2 + 1e-9,
      `step ${i} jumps ${d.toFixed(2)} cells: ${path.map(key).join(' ')}`,
    );
  }
});

test('the route goes on after its last measured cell, skipping measured and obstacle cells', () => {
  const route = [
    { col: 0, row: 2 },
    { col: 1, row: 2 },
    { col: 2, row: 2 },
    { col: 3, row: 2 },
    { col: 5, row: 2 },
    { col: 6, row: 2 },
  ];
  const goal = { seq: 2, waypoint: route[0], route };
  const from = { col: 2, row: 2 };
  // 2,2 measured (the furthest along): not back to 0,2 or 1,2; 3,2 is in the pond.
  assert.deepEqual(
    offlineTarget({ grid, obstacles: pond, goal, measured: [{ col: 2, row: 2 }], from }),
    { cell: { col: 5, row: 2 }, why: 'route' },
  );
  assert.deepEqual(
    offlineTarget({
      grid,
      obstacles: pond,
      goal,
      measured: [
        { col: 2, row: 2 },
        { col: 5, row: 2 },
        { col: 6, row: 2 },
      ],
      from: { col: 6, row: 2 },
    }).why,
    'region',
    'the route is done: the nearest new cell',
  );
  // A route off the grid (a stale goal) is no target.
  assert.equal(
    offlineTarget({
      grid,
      goal: { seq: 1, waypoint: { col: 9, row: 9 }, route: [] },
      measured: [],
      from: null,
    }),
    null,
  );
});

test('the whole field is walked once, without ever going back, when nobody else is about', () => {
  const path = walkOn({ from: { col: 0, row: 0 }, measured: [{ col: 0, row: 0 }], steps: 100 });
  const free = grid.widthCells * grid.heightCells - pond.length - 1;
  assert.equal(path.length, free, 'every free cell, then nothing');
  assert.equal(new Set(path.map(key)).size, free, 'no cell twice');
  assert.equal(
    offlineTarget({
      grid,
      obstacles: pond,
      measured: [...path, { col: 0, row: 0 }],
      from: path.at(-1),
    }),
    null,
    'all measured: wait',
  );
});

test('my part of the field: nearer to me than to the others last heard, a tie to the lower id', () => {
  const others = [{ agentId: 'a2', cell: { col: 7, row: 0 } }];
  assert.equal(inMyRegion({ col: 3, row: 0 }, { col: 0, row: 0 }, 'a1', others), true);
  assert.equal(inMyRegion({ col: 4, row: 0 }, { col: 0, row: 0 }, 'a1', others), false);
  assert.equal(
    inMyRegion({ col: 5, row: 5 }, { col: 3, row: 5 }, 'a1', [
      { agentId: 'a2', cell: { col: 7, row: 5 } },
    ]),
    true,
    'tie: a1 < a2',
  );
  assert.equal(
    inMyRegion({ col: 5, row: 5 }, { col: 3, row: 5 }, 'a3', [
      { agentId: 'a2', cell: { col: 7, row: 5 } },
    ]),
    false,
    'tie: a2 < a3',
  );
  assert.equal(
    inMyRegion({ col: 5, row: 5 }, { col: 0, row: 0 }, 'a1', []),
    true,
    'alone: the whole field',
  );

  // Walking offline, every cell is in my part; when it is all measured, the arrow stops rather
  // than leading into the other person's part.
  const path = walkOn({
    from: { col: 0, row: 0 },
    measured: [{ col: 0, row: 0 }],
    others,
    steps: 100,
  });
  assert.ok(path.length > 0);
  // Each target is in my part as seen from the cell of the reading before it.
  let from = { col: 0, row: 0 };
  for (const c of path) {
    assert.ok(inMyRegion(c, from, 'a1', others), `${key(c)} is nearer to a2 than to ${key(from)}`);
    from = c;
  }
  assert.ok(!path.some((c) => key(c) === '7,0'), "never the other person's own cell");
  const free = grid.widthCells * grid.heightCells - pond.length - 1;
  assert.ok(
    path.length < free,
    `the other person's part is left to them (${path.length} of ${free})`,
  );
  assert.equal(new Set(path.map(key)).size, path.length, 'no cell twice');
});

test('two phones offline together each walk their own part: no cell is measured twice', () => {
  // Each knows the other's position from before the drop, and both start there.
  const starts = { a1: { col: 0, row: 0 }, a2: { col: 7, row: 5 } };
  const paths = {};
  for (const [me, them] of [
    ['a1', 'a2'],
    ['a2', 'a1'],
  ]) {
    paths[me] = walkOn({
      from: starts[me],
      measured: [starts[me]],
      agentId: me,
      others: [{ agentId: them, cell: starts[them] }],
      steps: 5,
    });
  }
  assert.equal(paths.a1.length, 5);
  assert.equal(paths.a2.length, 5);
  const a1 = new Set(paths.a1.map(key));
  for (const c of paths.a2) assert.ok(!a1.has(key(c)), `both walk to ${key(c)}`);
});

test('equally near cells: the more uncertain one in the last map first', () => {
  const variance = new Float64Array(grid.widthCells * grid.heightCells).fill(0.01);
  variance[1 * grid.widthCells + 2] = 0.05; // cell 2,1
  const t = offlineTarget({
    grid,
    obstacles: [],
    measured: [{ col: 2, row: 2 }],
    from: { col: 2, row: 2 },
    variance,
  });
  assert.deepEqual(t, { cell: { col: 2, row: 1 }, why: 'region' });
  const plain = offlineTarget({
    grid,
    obstacles: [],
    measured: [{ col: 2, row: 2 }],
    from: { col: 2, row: 2 },
  });
  assert.deepEqual(plain.cell, { col: 2, row: 1 }, 'without a map: the south one first');
  assert.equal(offlineTarget({ grid: null, measured: [], from: { col: 0, row: 0 } }), null);
});

test('the other people: active ones but me, by their cell or the cell of their fix', () => {
  const agents = [
    { agentId: 'a1', active: true, cell: { col: 1, row: 1 } },
    { agentId: 'a2', active: true, cell: { col: 5, row: 4 } },
    { agentId: 'a3', active: false, cell: { col: 2, row: 2 } },
    { agentId: 'a4', active: true, cell: null, fix: fromLocal(origin, { eastM: -12, northM: 25 }) },
    { agentId: 'a5', active: true, cell: null, fix: null },
  ];
  assert.deepEqual(otherPeople(agents, 'a1', grid), [
    { agentId: 'a2', cell: { col: 5, row: 4 } },
    { agentId: 'a4', cell: { col: -2, row: 2 } },
  ]);
});

test("the phone's own state: a walk of readings through the store never leads back, also across a reload", () => {
  const session = { sessionId: 's1', maxGpsAccuracyM: 25, grid, obstacles: pond, endedUnixMs: 0 };
  const agent = { agentId: 'a1', agentToken: 't', displayName: 'Carla' };
  const open = (taken = [], lastReading = null) => {
    const store = new PhoneStore();
    store.opened({ sessionId: 's1', joinToken: 'j' });
    store.joined(agent);
    store.fieldOpened({ session, taken, lastReading });
    return store;
  };
  let store = open();
  const goal = {
    seq: 5,
    finished: false,
    waypoint: { col: 1, row: 0 },
    route: [
      { col: 1, row: 0 },
      { col: 2, row: 0 },
    ],
  };
  store.goalReceived(goal);
  store.linkChanged('offline');
  const outbox = { items: [], sent: [] };
  store.positionFixed(centre({ col: 0, row: 0 }));
  const cells = [];
  for (let n = 1; n <= 12; n++) {
    const walk = offlineWalk(store.state, outbox);
    const prompt = fieldPrompt({
      goal: store.state.goal,
      here: { inside: true, ...walk.target?.cell },
      link: 'offline',
      lastReading: store.state.lastReading,
      gate: { ok: true },
      waiting: walk.waiting,
      walk: walk.target?.cell ?? null,
    });
    // The person follows the arrow (or, the first time, the planner's waypoint) and reads there.
    const cell = prompt.target ?? (n === 1 ? store.state.goal.waypoint : null);
    assert.ok(cell, `reading ${n}: somewhere to go (${prompt.text})`);
    assert.equal(prompt.state, 'go', `reading ${n}: "${prompt.text}" in the cell`);
    cells.push(cell);
    store.positionFixed(centre(cell));
    const readingId = `a1-${n}`;
    store.readingQueued({ readingId, goalSeq: goal.seq, cell: { ...cell, inside: true } });
    outbox.items.push({
      readingId,
      state: 'pending',
      summary: { sessionId: 's1', ...centre(cell) },
    });
    if (n === 6) {
      // The page is loaded again (still offline): the goal is not known yet, the cells are.
      store = open(store.state.taken, store.state.lastReading);
      store.linkChanged('offline');
      store.positionFixed(centre(cell));
    }
    const after = offlineWalk(store.state, outbox);
    assert.equal(after.waiting, n);
    const text = fieldPrompt({
      goal: store.state.goal,
      here: { inside: true, ...cell },
      link: 'offline',
      lastReading: store.state.lastReading,
      gate: { ok: true },
      waiting: after.waiting,
      walk: after.target?.cell ?? null,
    }).text;
    assert.match(text, new RegExp(`^${n} reading${n === 1 ? ' waits' : 's wait'} for the laptop`));
  }
  assert.deepEqual(cells.slice(0, 2).map(key), ['1,0', '2,0'], 'the route first');
  assert.equal(
    new Set(cells.map(key)).size,
    cells.length,
    `no cell twice: ${cells.map(key).join(' ')}`,
  );
  assert.ok(!cells.some((c) => pond.some((o) => key(o) === key(c))), 'never the pond');

  // A reading refused for good measured nothing: its cell may be walked to again.
  store.readingRefused('a1-12');
  outbox.items.at(-1).state = 'rejected';
  const measured = offlineWalk(store.state, outbox).measured.map(key);
  assert.ok(!measured.includes(key(cells.at(-1))), "the refused reading's cell is free again");
  assert.ok(measured.includes(key(cells[0])), 'the others stay measured');
});

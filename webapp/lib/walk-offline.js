// @ts-check
// Where the arrow leads while the laptop cannot be reached: first on along the rest of the
// last route, then to the nearest cell not yet measured in this person's own part of the field.
// Never back to a cell this phone has measured, never into an obstacle.
//
// Online the planner chooses every target and knows every reading. Offline the phone is on its
// own: pointing back at the planner's waypoint after a reading elsewhere sent people to and fro
// between two cells. So the rules here use only what the phone knew when the link went (the last
// goal, the last list of people, the grid and its obstacles, the last map) and what it measured
// itself, which it always knows.
//
// "Its own part" is a Voronoi partition by grid distance: the cells nearer to this person than
// to any other active person, from the positions last heard. Phones that lost the laptop together
// each compute it from the same positions, so they do not walk to the same cells. A tie goes to
// the lower agent id, the same answer on every phone.

import { cellOf, sameCell } from './geo.js';

const key = (c) => `${c.col},${c.row}`;
const finite = (x) => typeof x === 'number' && Number.isFinite(x);
const isCell = (c) => Boolean(c) && Number.isInteger(c.col) && Number.isInteger(c.row);
const inGrid = (grid, c) =>
  c.col >= 0 && c.row >= 0 && c.col < grid.widthCells && c.row < grid.heightCells;
const distance2 = (a, b) => (a.col - b.col) ** 2 + (a.row - b.row) ** 2;

/**
 * The cells this phone has measured in this session, each once: those of the readings it took
 * (`taken`, kept by the store across reloads) and those of the readings in the outbox, waiting
 * or sent (the outbox's `items` and `sent`; a refused reading measured nothing).
 */
export function measuredCells({ grid, sessionId, taken = [], items = [], sent = [] }) {
  const cells = new Map();
  const add = (c) => {
    if (isCell(c)) cells.set(key(c), { col: c.col, row: c.row });
  };
  for (const t of taken) add(t);
  if (grid) {
    for (const x of [...items.filter((i) => i.state !== 'rejected'), ...sent]) {
      const s = x?.summary;
      if (!s || s.sessionId !== sessionId || !finite(s.latDeg) || !finite(s.lonDeg)) continue;
      const c = cellOf(grid, s);
      if (c.inside) add(c);
    }
  }
  return [...cells.values()];
}

/**
 * The other people who still take part, as {agentId, cell}: their last cell, or the cell of
 * their last fix (off the grid too: they still pull their neighbours' cells to them).
 */
export function otherPeople(agents, myAgentId, grid) {
  const out = [];
  for (const a of agents ?? []) {
    if (!a?.active || a.agentId === myAgentId) continue;
    const c = isCell(a.cell) ? a.cell : a.fix && grid ? cellOf(grid, a.fix) : null;
    if (c) out.push({ agentId: a.agentId, cell: { col: c.col, row: c.row } });
  }
  return out;
}

/**
 * Whether `cell` is in my part of the field: nearer to `me` than to every other person; a tie
 * goes to the lower agent id.
 */
export function inMyRegion(cell, me, myAgentId, others) {
  const mine = distance2(cell, me);
  return others.every((o) => {
    const theirs = distance2(cell, o.cell);
    return mine < theirs || (mine === theirs && String(myAgentId) < String(o.agentId));
  });
}

/** The goal's cells in walking order: the waypoint, then the route, each once. */
export function routeOf(goal) {
  if (!goal || goal.finished) return [];
  const out = [];
  for (const c of [goal.waypoint, ...(goal.route ?? [])]) {
    if (isCell(c) && !out.some((o) => sameCell(o, c))) out.push({ col: c.col, row: c.row });
  }
  return out;
}

/**
 * The cell to walk to now → {cell, why: 'route'|'region'} or null (nothing new is left).
 *
 * 1. The rest of the last route: the cells after the last one measured, in order, skipping
 *    measured and obstacle cells.
 * 2. Then the nearest cell of my part of the field that is neither measured nor an obstacle,
 *    measured from `from` (the cell of the last reading: the arrow holds still while the person
 *    walks). Equally near cells: the more uncertain in the last map first, then south, then west.
 *
 * @param {object} o
 * @param {object} o.grid the session's grid
 * @param {Array<{col,row}>} [o.obstacles]
 * @param {object|null} [o.goal] the last goal (proto.goal)
 * @param {Array<{col,row}>} [o.measured] measuredCells()
 * @param {{col,row}|null} [o.from] where the person is, as a cell
 * @param {string} [o.agentId] this phone's agent
 * @param {Array<{agentId, cell}>} [o.others] otherPeople()
 * @param {Float64Array|number[]|null} [o.variance] the last map's variance, row-major
 */
export function offlineTarget({
  grid,
  obstacles = [],
  goal = null,
  measured = [],
  from = null,
  agentId = '',
  others = [],
  variance = null,
}) {
  if (!grid) return null;
  const done = new Set(measured.map(key));
  const blocked = new Set(obstacles.map(key));
  const open = (c) => inGrid(grid, c) && !done.has(key(c)) && !blocked.has(key(c));

  const route = routeOf(goal);
  let last = -1;
  route.forEach((c, i) => {
    if (done.has(key(c))) last = i;
  });
  const next = route.slice(last + 1).find(open);
  if (next) return { cell: next, why: 'route' };

  if (!isCell(from)) return null;
  const uncertainty = (c) => {
    const v = variance?.[c.row * grid.widthCells + c.col];
    return finite(v) ? v : -Infinity;
  };
  let best = null;
  let bestD = Infinity;
  let bestU = -Infinity;
  // Rows from the south, columns from the west: the first of equals is the south-west one.
  for (let row = 0; row < grid.heightCells; row++) {
    for (let col = 0; col < grid.widthCells; col++) {
      const c = { col, row };
      if (!open(c) || !inMyRegion(c, from, agentId, others)) continue;
      const d = distance2(c, from);
      if (d > bestD) continue;
      const u = uncertainty(c);
      if (d < bestD || u > bestU) {
        best = c;
        bestD = d;
        bestU = u;
      }
    }
  }
  return best ? { cell: best, why: 'region' } : null;
}

/**
 * The offline walk from the phone's state and the outbox's snapshot → {target, measured,
 * waiting}: `target` as offlineTarget() (null when nothing new is left, or without a grid),
 * `waiting` the readings still to be sent.
 */
export function offlineWalk(state, snap = { items: [], sent: [] }) {
  const grid = state.session?.grid ?? null;
  const items = snap.items ?? [];
  const waiting = items.filter((i) => i.state === 'pending').length;
  const measured = measuredCells({
    grid,
    sessionId: state.sessionId,
    taken: state.taken ?? [],
    items,
    sent: snap.sent ?? [],
  });
  if (!grid) return { target: null, measured, waiting };
  const here = state.fix ? cellOf(grid, state.fix) : null;
  const from = state.lastReading?.cell ?? (here?.inside ? { col: here.col, row: here.row } : null);
  const myId = state.agent?.agentId ?? '';
  const map =
    state.map &&
    state.map.widthCells === grid.widthCells &&
    state.map.heightCells === grid.heightCells
      ? state.map
      : null;
  const target = offlineTarget({
    grid,
    obstacles: state.session.obstacles ?? [],
    goal: state.goal,
    measured,
    from,
    agentId: myId,
    others: otherPeople(state.agents, myId, grid),
    variance: map?.variance ?? null,
  });
  return { target, measured, waiting };
}

// @ts-check
// What the dashboard's session panel shows, worked out from the store's state without the DOM,
// and how little of it must be drawn again: the page redraws once per burst of changes and once
// a second ("last seen" and the link age with the clock), while a session has hundreds of
// readings in its table and thousands of dots on its map. A table row is built again only when
// what it shows changed, and the map is repainted only when what it shows changed: a new map, a
// reading, a person moved, the layer or the person chosen; never for the clock alone.

import { gridMetres } from './geo.js';
import { agentColour } from './map-view.js';
import { DEFAULT_STATE_POLICY } from './policy.js';
import { nextCellOf, sdScaleOf } from './dashboard-state.js';
import { formatTime } from './format.js';

// A phone posts its position at least every 10 s (policy.js): one that has not been heard for
// 2.5 of those is offline on the dashboard; after the gateway's minute it is gone.
export const PHONE_OFFLINE_MS = 2.5 * DEFAULT_STATE_POLICY.maxIntervalMs;

/**
 * "12 s ago", "3 min ago", else the time of day; "never" for 0.
 * @param {number} ms when, Unix milliseconds
 * @param {number} now
 */
export function ago(ms, now) {
  if (!ms) return 'never';
  const s = Math.max(0, Math.round((now - ms) / 1000));
  if (s < 60) return `${s} s ago`;
  if (s < 3600) return `${Math.floor(s / 60)} min ago`;
  return formatTime(ms);
}

/**
 * @param {{col: number, row: number} | null | undefined} c
 */
export function cellText(c) {
  return c ? `${c.col}, ${c.row}` : '';
}

/**
 * @typedef {{code: string, text: string, kind: string, gone: boolean}} PhoneStatus
 */

/**
 * A phone's link as the dashboard sees it: from when it was last heard (positions come at
 * least every 10 s), and the gateway's verdict that it left (silent a minute, when the planner
 * drops it too). While the gateway refuses the page's key the page hears nothing, which says
 * nothing of the phones.
 * @param {{lastSeenUnixMs?: number, active?: boolean}} a a proto.js agent
 * @param {boolean} ended the session ended
 * @param {boolean} [keyRefused]
 * @param {number} [now]
 * @returns {PhoneStatus}
 */
export function phoneStatus(a, ended, keyRefused = false, now = Date.now()) {
  const age = a.lastSeenUnixMs ? now - a.lastSeenUnixMs : Infinity;
  if (ended) return { code: 'ended', text: 'ended', kind: '', gone: true };
  if (keyRefused) return { code: 'unknown', text: 'not known', kind: '', gone: !a.active };
  if (!a.lastSeenUnixMs) return { code: 'never', text: 'never seen', kind: 'warn', gone: true };
  if (!a.active) return { code: 'gone', text: 'gone', kind: '', gone: true };
  if (age <= PHONE_OFFLINE_MS) return { code: 'live', text: 'live', kind: 'ok', gone: false };
  const offline = ago(a.lastSeenUnixMs, now).replace(' ago', '');
  return { code: 'offline', text: `offline ${offline}`, kind: 'bad', gone: false };
}

/**
 * A row of a table: `id` names it among the table's rows, `key` is what it shows (compared
 * item by item with Object.is: the row is built again when one differs).
 * @typedef {{id: string, key: readonly unknown[]}} Row
 */

/**
 * A person's row in the people table, as what it shows.
 * @typedef {object} AgentRow
 * @property {string} id the agent id
 * @property {readonly unknown[]} key
 * @property {string} name
 * @property {string} colour the person's colour on the map
 * @property {PhoneStatus} link
 * @property {string} seen
 * @property {string} accuracy
 * @property {string} cell
 * @property {string} readings
 * @property {{text: string, startSpot: boolean}} next
 * @property {string} className
 */

/**
 * The people table's rows for the state, at `now`.
 * @param {any} st the dashboard's state (dashboard-state.js)
 * @param {number} now
 * @returns {AgentRow[]}
 */
export function agentRows(st, now) {
  const ids = st.agents.map((/** @type {{agentId: string}} */ a) => a.agentId);
  const ended = Boolean(st.session?.endedUnixMs);
  return st.agents.map((/** @type {any} */ a) => {
    const link = phoneStatus(a, ended, st.keyRefused, now);
    const shown = {
      id: a.agentId,
      name: a.displayName,
      colour: agentColour(a.agentId, ids),
      link,
      seen: ago(a.lastSeenUnixMs, now),
      accuracy: a.fix ? `${a.fix.accuracyM.toFixed(1)} m` : '–',
      cell: a.fix ? (a.cell ? cellText(a.cell) : 'outside') : '',
      readings: String(a.readings),
      next: nextCellOf(a.goal, { gone: link.gone || ended }),
      className: `${link.gone ? 'inactive' : ''}${st.selected === a.agentId ? ' selected' : ''}`,
    };
    return { ...shown, key: [JSON.stringify(shown)] };
  });
}

/**
 * A reading's row in the readings table.
 * @typedef {{id: string, key: readonly unknown[], reading: any, name: string}} ReadingRow
 */

/**
 * The readings table's rows: the `shown` readings of the highest indices, the newest first,
 * each with the name of the person who took it. A reading never changes once known, so its row
 * is what it was unless the person's name did.
 * @param {any} st the dashboard's state
 * @param {number} shown
 * @returns {ReadingRow[]}
 */
export function readingRows(st, shown) {
  /** @type {Map<string, string>} */
  const names = new Map(st.agents.map((/** @type {any} */ a) => [a.agentId, a.displayName]));
  return st.readings.newest(shown).map((/** @type {any} */ r) => {
    const name = names.get(r.agentId) ?? r.agentId;
    return { id: String(r.index), key: [r, name], reading: r, name };
  });
}

/**
 * The part of a table body that rowSync uses: the DOM's tbody has it.
 * @typedef {object} RowParent
 * @property {ArrayLike<RowElement>} children
 * @property {(node: RowElement, before: RowElement | null) => unknown} insertBefore
 */

/**
 * @typedef {{remove(): void}} RowElement
 */

/**
 * A table body kept equal to the rows given, building only the rows that are new or whose key
 * changed (build(row) → the row's element); rows that stay are kept, moved only when their
 * place changed, and rows that left are removed. → sync(body, rows), which returns how many
 * rows it built. One sync per table body: it remembers what it drew there.
 * @template {Row} R
 * @template {RowElement} E
 * @param {(row: R) => E} build
 * @returns {(body: RowParent, rows: readonly R[]) => number}
 */
export function rowSync(build) {
  /** @type {Map<string, {key: readonly unknown[], element: E}>} */
  let drawn = new Map();
  return (body, rows) => {
    /** @type {Map<string, {key: readonly unknown[], element: E}>} */
    const next = new Map();
    /** @type {E[]} */
    const elements = [];
    let built = 0;
    for (const row of rows) {
      const old = next.has(row.id) ? undefined : drawn.get(row.id);
      const shown =
        old && sameItems(old.key, row.key) ? old : { key: row.key, element: build(row) };
      if (shown !== old) built += 1;
      if (!next.has(row.id)) next.set(row.id, shown);
      elements.push(shown.element);
    }
    /** @type {Set<RowElement>} */
    const kept = new Set(elements);
    for (const element of Array.from(body.children)) if (!kept.has(element)) element.remove();
    elements.forEach((element, i) => {
      const here = body.children[i] ?? null;
      if (here !== element) body.insertBefore(element, here);
    });
    drawn = next;
    return built;
  };
}

/**
 * @param {readonly unknown[]} a
 * @param {readonly unknown[]} b
 */
function sameItems(a, b) {
  return a.length === b.length && a.every((x, i) => Object.is(x, b[i]));
}

/**
 * What the map shows, for the map painter: the state's parts it is drawn from, and the people
 * and goals as they are drawn (compared by value, since each `agents` event brings new objects
 * for the same people).
 * @typedef {object} MapScene
 * @property {any} session
 * @property {any} map
 * @property {'estimate' | 'variance'} layer
 * @property {number} sdScale
 * @property {any} readings the state's ReadingLog
 * @property {Array<object>} agents
 * @property {Array<object>} goals
 * @property {string} people the agents and goals as text, to compare
 */

/**
 * The map's scene for the state (null while no session is shown).
 * @param {any} st
 * @returns {MapScene | null}
 */
export function mapScene(st) {
  const s = st.session;
  if (!s) return null;
  const ids = st.agents.map((/** @type {any} */ a) => a.agentId);
  const ended = Boolean(s.endedUnixMs);
  const toM = (/** @type {any} */ p) => (s.grid ? gridMetres(s.grid, p) : null);
  const agents = st.agents
    .filter((/** @type {any} */ a) => a.fix)
    .map((/** @type {any} */ a) => ({
      ...toM(a.fix),
      label: a.displayName,
      colour: agentColour(a.agentId, ids),
      self: a.agentId === st.selected,
      gone: phoneStatus(a, ended).gone,
    }));
  // People who are gone (or a session that ended) have no goal to show.
  const goals = ended
    ? []
    : st.agents
        .filter((/** @type {any} */ a) => a.goal && !a.goal.finished && !phoneStatus(a, false).gone)
        .map((/** @type {any} */ a) => ({
          colour: agentColour(a.agentId, ids),
          waypoint: a.goal.waypoint,
          goal: a.goal.goal,
          route: a.goal.route,
          selected: a.agentId === st.selected,
        }));
  return {
    session: s,
    map: st.map,
    layer: st.layer,
    sdScale: sdScaleOf(st),
    readings: st.readings,
    agents,
    goals,
    people: JSON.stringify([agents, goals]),
  };
}

/**
 * Whether two scenes draw the same map.
 * @param {MapScene | null} a
 * @param {MapScene | null} b
 */
export function sameScene(a, b) {
  if (!a || !b) return a === b;
  return (
    a.session === b.session &&
    a.map === b.map &&
    a.layer === b.layer &&
    a.sdScale === b.sdScale &&
    a.readings === b.readings &&
    a.people === b.people
  );
}

/**
 * → paint(st): calls draw(scene) when the state's map scene is not the one drawn last (and
 * returns true), else does nothing (false).
 * @param {(scene: MapScene) => void} draw
 */
export function mapPainter(draw) {
  /** @type {MapScene | null} */
  let drawn = null;
  return (/** @type {any} */ st) => {
    const scene = mapScene(st);
    if (!scene || sameScene(scene, drawn)) return false;
    drawn = scene;
    draw(scene);
    return true;
  };
}

/**
 * The readings of a scene as the map draws them: metres on the grid plane, for those with a fix.
 * @param {MapScene} scene
 */
export function readingPoints(scene) {
  const grid = scene.session.grid;
  const out = [];
  for (const r of scene.readings.values()) if (r.fix) out.push(gridMetres(grid, r.fix));
  return out;
}

// @ts-check
// The live map on the phone: the kriged layer, obstacles, this phone's track and readings, the
// other people and their next cells, and this phone's goal and route (lib/map-draw.js draws).

import { gridMetres } from '../lib/geo.js';
import {
  agentColour,
  legendElements,
  minEstimateSpan,
  showLegend,
  uncertaintyScale,
} from '../lib/map-view.js';
import { drawField } from '../lib/map-draw.js';

const $ = (id) => document.getElementById(id);
// One uncertainty scale per session (map-view.js uncertaintyScale), so that a map of few
// readings looks more uncertain than a later one instead of each filling the colour range.
const sdScales = new Map();

/** `walkCell`: offline, the cell the arrow leads to (walk-offline.js), shown instead of the goal. */
export function renderMap(s, snap, walkCell = null) {
  const session = s.session;
  const canvas = /** @type {HTMLCanvasElement} */ ($('map'));
  if (!session?.grid) {
    $('map-caption').textContent = 'The map appears once the field is placed.';
    return;
  }
  const grid = session.grid;
  const toM = (p) => gridMetres(grid, p);
  const me = s.agent.agentId;
  const ids = s.agents.map((a) => a.agentId);
  const agents = s.agents
    .filter((a) => a.fix && a.agentId !== me)
    .map((a) => ({
      ...toM(a.fix),
      label: a.displayName,
      colour: agentColour(a.agentId, ids),
      self: false,
      gone: !a.active,
    }));
  if (s.fix) agents.push({ ...toM(s.fix), label: 'me', colour: agentColour(me, ids), self: true });
  // Others' next cells; people who are gone get no goals and show none.
  const goals = s.agents
    .filter((a) => a.goal && a.active && !a.goal.finished && a.agentId !== me)
    .map((a) => ({ colour: agentColour(a.agentId, ids), waypoint: a.goal.waypoint }));
  if (walkCell && !s.ended) {
    goals.push({ colour: '#d62020', waypoint: walkCell, selected: true });
  } else if (s.goal && !s.goal.finished && !s.ended) {
    goals.push({
      colour: '#d62020',
      waypoint: s.goal.waypoint,
      goal: s.goal.goal,
      route: [s.goal.waypoint, ...s.goal.route],
      selected: true,
    });
  }
  const span = session.valueMax - session.valueMin;
  const sdScale = uncertaintyScale(sdScales.get(s.sessionId) ?? 0, s.map, {
    obstacles: session.obstacles ?? [],
    maxSd: span > 0 ? span : Infinity,
  });
  sdScales.set(s.sessionId, sdScale);
  const mine = [...snap.sent.map((x) => x.summary), ...snap.items.map((x) => x.summary)]
    .filter((x) => x && x.sessionId === s.sessionId && typeof x.latDeg === 'number')
    .map(toM);
  drawField(canvas.getContext('2d'), {
    grid,
    map: s.map,
    layer: s.layer,
    minSpan: minEstimateSpan(session),
    sdScale,
    obstacles: session.obstacles,
    track: s.track.map(toM),
    readings: mine,
    agents,
    goals,
  });
  showLegend(legendElements($, canvas), s.map, s.layer, session, { sdScale });
}

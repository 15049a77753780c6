// @ts-check
// The dashboard drawn from the store's state: the header's health pill, the banners of a
// refused key and of bounds nearly reached, and the session panel — the session's description
// and exports, the QR code, the progress figures, the people table, the readings table and the
// map. The ended sessions' list is ended.js's.

import { sessionPath } from '../lib/api.js';
import { legendElements, minEstimateSpan, showLegend } from '../lib/map-view.js';
import { drawField } from '../lib/map-draw.js';
import { unmappedFigure, variogramText } from '../lib/progress.js';
import { sessionToken, startRuleText, progressBadge } from '../lib/dashboard-state.js';
import { headerStatus, healthWarning, KEY_REFUSED_TEXT } from '../lib/dashboard-key.js';
import { sessionLimitWarning, gatewayLimitWarnings } from '../lib/dashboard-limits.js';
import { formatTime, formatValue, unitText } from '../lib/format.js';
import {
  agentRows,
  readingRows,
  rowSync,
  mapPainter,
  readingPoints,
  cellText,
} from '../lib/dashboard-redraw.js';

/** @typedef {import('../lib/dashboard-redraw.js').AgentRow} AgentRow */
/** @typedef {import('../lib/dashboard-redraw.js').ReadingRow} ReadingRow */
/** @typedef {import('../lib/dashboard-redraw.js').MapScene} MapScene */

// The readings table shows the newest; the export has them all.
const READINGS_SHOWN = 500;

/**
 * How the view reaches the page: an element by id, and a new element (the page's document by
 * default; the unit tests give their own, to count what is built).
 * @typedef {object} Dom
 * @property {(id: string) => any} $
 * @property {(tag: string) => any} make
 */

/**
 * @param {Dom} dom
 * @param {any} st
 * @param {any} s the session
 */
function renderSession({ $ }, st, s) {
  $('s-name').textContent = s.name || s.sessionId;
  $('s-desc').textContent =
    `${s.sessionId} · ${s.variable}${s.unit ? ` (${unitText(s.unit)})` : ''} from ${s.valueMin} to ${s.valueMax} · strategy ${s.strategy}${s.start ? ` · ${startRuleText(s, { people: true })}` : ''} · GPS ±${s.maxGpsAccuracyM} m or better${s.readingBudget ? ` · ${s.readingBudget} readings each` : ''}`;
  $('s-grid').textContent = s.grid
    ? `Grid ${s.grid.widthCells} × ${s.grid.heightCells} cells of ${s.grid.cellSizeM} m; south-west corner ${s.grid.originLatDeg.toFixed(6)}, ${s.grid.originLonDeg.toFixed(6)}`
    : "The grid is placed on the first phone's first GPS fix.";
  const token = sessionToken(st);
  const tokenQuery = token ? `?token=${encodeURIComponent(token)}` : '';
  $('export-csv').href = `${sessionPath(s.sessionId, 'export.csv')}${tokenQuery}`;
  $('export-geojson').href = `${sessionPath(s.sessionId, 'export.geojson')}${tokenQuery}`;
  $('export-geojson').download = ''; // the gateway names the file after the session and date
  $('export-csv').download = '';
  // In the map's CRS, which exists once the grid is placed.
  $('export-gpkg').href = `${sessionPath(s.sessionId, 'export.gpkg')}${tokenQuery}`;
  $('export-gpkg').hidden = !s.grid;
  $('export-tif').href = `${sessionPath(s.sessionId, 'export.tif')}${tokenQuery}`;
  $('export-tif').hidden = !st.map;
  const ended = Boolean(s.endedUnixMs);
  $('s-state').hidden = !ended;
  $('s-state').textContent = ended
    ? `Ended at ${formatTime(s.endedUnixMs)}: no more goals or joins`
    : '';
  $('s-state').className = 'pill warn';
  $('btn-end').hidden = ended;
  if (ended) $('end-confirm').hidden = true;
  $('qr-box').hidden = ended;
  const qrSrc = `${sessionPath(s.sessionId, 'qr.svg')}${st.adminToken ? `?token=${encodeURIComponent(st.adminToken)}` : ''}`;
  if ($('qr').getAttribute('src') !== qrSrc) $('qr').src = qrSrc;
  $('join-url').textContent = st.joinUrl;
  $('join-url').href = st.joinUrl || '#';
}

/**
 * @param {Dom} dom
 * @param {any} st
 * @param {any} s the session
 */
function renderProgress({ $ }, st, s) {
  const badge = progressBadge(st.link, s, { keyRefused: st.keyRefused });
  $('link').textContent = badge.text;
  $('link').className = `pill ${badge.kind}`;
  const sum = st.summary;
  $('p-readings').textContent = String(Math.max(st.lastIndex, s.readings));
  $('p-version').textContent = sum ? String(sum.version) : '–';
  $('p-cells').textContent = sum ? String(sum.cellsSampled) : '–';
  const unmapped = unmappedFigure(sum);
  $('p-unmapped').textContent = unmapped.value;
  $('p-explain').textContent = unmapped.explain;
  $('p-variogram').textContent = variogramText(sum);
  $('p-agents').textContent = String(st.agents.length);
}

/**
 * A table row of these cells: text, or an element to put in.
 * @param {Dom} dom
 * @param {Array<string | object>} cells
 * @param {string} [className]
 */
function row({ make }, cells, className = '') {
  const tr = make('tr');
  if (className) tr.className = className;
  for (const c of cells) {
    const td = make('td');
    if (typeof c === 'string') td.textContent = c;
    else td.append(c);
    tr.append(td);
  }
  return tr;
}

/**
 * A person's row of the people table.
 * @param {Dom} dom
 * @param {AgentRow} a
 */
function agentRow(dom, a) {
  const { make } = dom;
  const swatch = make('span');
  swatch.className = 'swatch';
  swatch.style.background = a.colour;
  const name = make('span');
  name.append(swatch, a.name);
  const linkCell = make('span');
  linkCell.className = `pill ${a.link.kind}`;
  linkCell.textContent = a.link.text;
  const next = make('span');
  next.textContent = a.next.text;
  if (a.next.startSpot) {
    const tag = make('span');
    tag.className = 'pill start-spot';
    tag.textContent = 'start spot';
    next.append(' ', tag);
  }
  const tr = row(dom, [name, linkCell, a.seen, a.accuracy, a.cell, a.readings, next], a.className);
  tr.dataset.agentId = a.id;
  tr.dataset.link = a.link.code;
  return tr;
}

/**
 * A reading's row of the readings table.
 * @param {Dom} dom
 * @param {ReadingRow} shown
 */
function readingRow(dom, { reading: r, name }) {
  const tr = row(dom, [
    String(r.index),
    formatTime(r.takenUnixMs),
    name,
    cellText(r.cell),
    formatValue(r.value),
    r.source,
    r.sensor?.sensorId ?? '',
    r.fix ? `${r.fix.accuracyM.toFixed(1)} m` : '',
  ]);
  tr.dataset.readingId = r.readingId;
  return tr;
}

/**
 * Paints the map of a scene (dashboard-redraw.js mapScene) on the page's canvas, with its
 * legend; a session without a grid yet only says when the map comes.
 * @param {Dom} dom
 * @param {MapScene} scene
 */
function paintMap({ $ }, scene) {
  const s = scene.session;
  if (!s.grid) {
    $('map-caption').textContent = 'The map appears once the grid is placed.';
    return;
  }
  const canvas = $('map');
  const { map, layer, sdScale, agents, goals } = scene;
  drawField(canvas.getContext('2d'), {
    grid: s.grid,
    map,
    layer,
    minSpan: minEstimateSpan(s),
    sdScale,
    obstacles: s.obstacles,
    readings: readingPoints(scene),
    agents,
    goals,
  });
  showLegend(legendElements($, canvas), map, layer, s, { sdScale });
}

/**
 * The header's health pill and the banner of a refused key: one verdict, not two.
 * @param {Dom} dom
 * @param {any} st
 */
function renderHeader({ $ }, st) {
  const h = headerStatus(st.health, { keyRefused: st.keyRefused });
  $('health').textContent = h.text;
  $('health').className = `pill ${h.kind}`;
  $('health-detail').textContent = h.detail;
  $('key-refused').hidden = !st.keyRefused;
  $('key-refused').textContent = st.keyRefused ? KEY_REFUSED_TEXT : '';
  const warning = healthWarning(st.health);
  $('health-warning').hidden = !warning;
  $('health-warning').textContent = warning ? `Phones may not reach the laptop: ${warning}` : '';
}

/**
 * The banner of bounds nearly reached: the followed session's readings (counted as the
 * progress figure counts them) and the gateway's own bounds. The fullest session's readings
 * are not said twice when the session's own warning is shown.
 * @param {Dom} dom
 * @param {any} st
 */
function renderLimits({ $ }, st) {
  const s = st.session;
  const own = s ? sessionLimitWarning({ ...s, readings: Math.max(st.lastIndex, s.readings) }) : '';
  const text = [
    own,
    ...gatewayLimitWarnings(st.health, { omit: own ? ['readingsInOneSession'] : [] }),
  ]
    .filter(Boolean)
    .join(' ');
  $('limit-warning').hidden = !text;
  $('limit-warning').textContent = text;
}

/**
 * What the view built, for the unit tests: table rows built, and map paints.
 * @typedef {{rows: number, paints: number}} Drawn
 */

/**
 * The view of the page: → {render(state), drawn}. render draws the page from the state (the
 * session panel only while a session is followed); the tables and the map keep what they
 * showed and draw again only what changed. `drawn` counts what was built.
 * @param {object} [o]
 * @param {(id: string) => any} [o.byId] the page's element of an id
 * @param {(tag: string) => any} [o.createElement]
 * @param {(scene: MapScene) => void} [o.drawMap] paints the map; by default on the page's canvas
 * @param {() => number} [o.now] the clock, for "last seen"
 */
export function createView({
  byId = (id) => document.getElementById(id),
  createElement = (tag) => document.createElement(tag),
  drawMap,
  now = () => Date.now(),
} = {}) {
  /** @type {Dom} */
  const dom = { $: byId, make: createElement };
  /** @type {Drawn} */
  const drawn = { rows: 0, paints: 0 };
  const syncAgents = rowSync((/** @type {AgentRow} */ a) => agentRow(dom, a));
  const syncReadings = rowSync((/** @type {ReadingRow} */ r) => readingRow(dom, r));
  const paint = mapPainter((scene) => {
    drawn.paints += 1;
    (drawMap ?? ((x) => paintMap(dom, x)))(scene);
  });

  /** @param {any} st */
  function render(st) {
    renderHeader(dom, st);
    renderLimits(dom, st);
    byId('session').hidden = !st.sessionId;
    const s = st.session;
    if (!s) return;
    renderSession(dom, st, s);
    renderProgress(dom, st, s);
    drawn.rows += syncAgents(byId('agents').tBodies[0], agentRows(st, now()));
    drawn.rows += syncReadings(byId('readings').tBodies[0], readingRows(st, READINGS_SHOWN));
    paint(st);
  }

  return { render, drawn };
}

// The dashboard drawn from the store's state: the header's health pill, the banners of a
// refused key and of bounds nearly reached, and the session panel — the session's description
// and exports, the QR code, the progress figures, the people table, the readings table and the
// map. The ended sessions' list is ended.js's.

import { sessionPath } from '../lib/api.js';
import { gridMetres } from '../lib/geo.js';
import { drawField, agentColour, minEstimateSpan, showLegend } from '../lib/map-view.js';
import { unmappedFigure, variogramText } from '../lib/progress.js';
import { DEFAULT_STATE_POLICY } from '../lib/policy.js';
import { sessionToken, startRuleText, nextCellOf, progressBadge, sdScaleOf } from '../lib/dashboard-state.js';
import { headerStatus, healthWarning, KEY_REFUSED_TEXT } from '../lib/dashboard-key.js';
import { sessionLimitWarning, gatewayLimitWarnings } from '../lib/dashboard-limits.js';
import { formatTime, formatValue, unitText } from '../lib/format.js';

const $ = (id) => document.getElementById(id);
// The readings table shows the newest; the export has them all.
const READINGS_SHOWN = 500;
// A phone posts its position at least every 10 s (policy.js): one that has not been heard for
// 2.5 of those is offline on the dashboard; after the gateway's minute it is gone.
const PHONE_OFFLINE_MS = 2.5 * DEFAULT_STATE_POLICY.maxIntervalMs;

function ago(ms) {
  if (!ms) return 'never';
  const s = Math.max(0, Math.round((Date.now() - ms) / 1000));
  if (s < 60) return `${s} s ago`;
  if (s < 3600) return `${Math.floor(s / 60)} min ago`;
  return formatTime(ms);
}

function cellText(c) {
  return c ? `${c.col}, ${c.row}` : '';
}

function row(cells, className = '') {
  const tr = document.createElement('tr');
  if (className) tr.className = className;
  for (const c of cells) {
    const td = document.createElement('td');
    if (c instanceof Node) td.append(c); else td.textContent = c;
    tr.append(td);
  }
  return tr;
}

/**
 * A phone's link as the dashboard sees it: from when it was last heard (positions come at
 * least every 10 s), and the gateway's verdict that it left (silent a minute, when the planner
 * drops it too). While the gateway refuses the page's key the page hears nothing, which says
 * nothing of the phones.
 */
function phoneStatus(a, ended, keyRefused = false) {
  const age = a.lastSeenUnixMs ? Date.now() - a.lastSeenUnixMs : Infinity;
  if (ended) return { code: 'ended', text: 'ended', kind: '', gone: true };
  if (keyRefused) return { code: 'unknown', text: 'not known', kind: '', gone: !a.active };
  if (!a.lastSeenUnixMs) return { code: 'never', text: 'never seen', kind: 'warn', gone: true };
  if (!a.active) return { code: 'gone', text: 'gone', kind: '', gone: true };
  if (age <= PHONE_OFFLINE_MS) return { code: 'live', text: 'live', kind: 'ok', gone: false };
  return { code: 'offline', text: `offline ${ago(a.lastSeenUnixMs).replace(' ago', '')}`, kind: 'bad', gone: false };
}

function renderSession(st, s) {
  $('s-name').textContent = s.name || s.sessionId;
  $('s-desc').textContent = `${s.sessionId} · ${s.variable}${s.unit ? ` (${unitText(s.unit)})` : ''} from ${s.valueMin} to ${s.valueMax} · strategy ${s.strategy}${s.start ? ` · ${startRuleText(s, { people: true })}` : ''} · GPS ±${s.maxGpsAccuracyM} m or better${s.readingBudget ? ` · ${s.readingBudget} readings each` : ''}`;
  $('s-grid').textContent = s.grid
    ? `Grid ${s.grid.widthCells} × ${s.grid.heightCells} cells of ${s.grid.cellSizeM} m; south-west corner ${s.grid.originLatDeg.toFixed(6)}, ${s.grid.originLonDeg.toFixed(6)}`
    : 'The grid is placed on the first phone\'s first GPS fix.';
  const token = sessionToken(st);
  const tokenQuery = token ? `?token=${encodeURIComponent(token)}` : '';
  $('export-csv').href = `${sessionPath(s.sessionId, 'export.csv')}${tokenQuery}`;
  $('export-geojson').href = `${sessionPath(s.sessionId, 'export.geojson')}${tokenQuery}`;
  $('export-geojson').download = '';  // the gateway names the file after the session and date
  $('export-csv').download = '';
  $('export-tif').href = `${sessionPath(s.sessionId, 'export.tif')}${tokenQuery}`;
  $('export-tif').hidden = !st.map;
  const ended = Boolean(s.endedUnixMs);
  $('s-state').hidden = !ended;
  $('s-state').textContent = ended ? `Ended at ${formatTime(s.endedUnixMs)}: no more goals or joins` : '';
  $('s-state').className = 'pill warn';
  $('btn-end').hidden = ended;
  if (ended) $('end-confirm').hidden = true;
  $('qr-box').hidden = ended;
  const qrSrc = `${sessionPath(s.sessionId, 'qr.svg')}${st.adminToken ? `?token=${encodeURIComponent(st.adminToken)}` : ''}`;
  if ($('qr').getAttribute('src') !== qrSrc) $('qr').src = qrSrc;
  $('join-url').textContent = st.joinUrl;
  $('join-url').href = st.joinUrl || '#';
}

function renderProgress(st, s) {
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

function renderTables(st, s, ids) {
  $('agents').tBodies[0].replaceChildren(...st.agents.map((a) => {
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = agentColour(a.agentId, ids);
    const name = document.createElement('span');
    name.append(swatch, a.displayName);
    const status = phoneStatus(a, Boolean(s.endedUnixMs), st.keyRefused);
    const linkCell = document.createElement('span');
    linkCell.className = `pill ${status.kind}`;
    linkCell.textContent = status.text;
    const goal = nextCellOf(a.goal, { gone: status.gone || Boolean(s.endedUnixMs) });
    const next = document.createElement('span');
    next.textContent = goal.text;
    if (goal.startSpot) {
      const tag = document.createElement('span');
      tag.className = 'pill start-spot';
      tag.textContent = 'start spot';
      next.append(' ', tag);
    }
    const tr = row([name, linkCell, ago(a.lastSeenUnixMs), a.fix ? `${a.fix.accuracyM.toFixed(1)} m` : '–',
      a.fix ? (a.cell ? cellText(a.cell) : 'outside') : '', String(a.readings), next],
    `${status.gone ? 'inactive' : ''}${st.selected === a.agentId ? ' selected' : ''}`);
    tr.dataset.agentId = a.agentId;
    tr.dataset.link = status.code;
    return tr;
  }));

  const names = new Map(st.agents.map((a) => [a.agentId, a.displayName]));
  const newest = [...st.readings.values()].sort((a, b) => b.index - a.index).slice(0, READINGS_SHOWN);
  $('readings').tBodies[0].replaceChildren(...newest.map((r) => {
    const tr = row([String(r.index), formatTime(r.takenUnixMs), names.get(r.agentId) ?? r.agentId,
      cellText(r.cell), formatValue(r.value), r.source, r.sensor?.sensorId ?? '', r.fix ? `${r.fix.accuracyM.toFixed(1)} m` : '']);
    tr.dataset.readingId = r.readingId;
    return tr;
  }));
}

function renderMap(st, s, ids) {
  if (!s.grid) {
    $('map-caption').textContent = 'The map appears once the grid is placed.';
    return;
  }
  const toM = (p) => gridMetres(s.grid, p);
  const ended = Boolean(s.endedUnixMs);
  const agents = st.agents.filter((a) => a.fix).map((a) => ({
    ...toM(a.fix), label: a.displayName, colour: agentColour(a.agentId, ids), self: a.agentId === st.selected,
    gone: phoneStatus(a, ended).gone,
  }));
  // People who are gone (or a session that ended) have no goal to show.
  const goals = ended ? [] : st.agents.filter((a) => a.goal && !a.goal.finished && !phoneStatus(a, false).gone).map((a) => ({
    colour: agentColour(a.agentId, ids), waypoint: a.goal.waypoint, goal: a.goal.goal, route: a.goal.route,
    selected: a.agentId === st.selected,
  }));
  const readings = [...st.readings.values()].filter((r) => r.fix).map((r) => toM(r.fix));
  const canvas = $('map');
  const sdScale = sdScaleOf(st);
  drawField(canvas.getContext('2d'), { grid: s.grid, map: st.map, layer: st.layer, minSpan: minEstimateSpan(s), sdScale, obstacles: s.obstacles, readings, agents, goals });
  showLegend({ canvas, bar: $('legend-bar'), lo: $('legend-lo'), hi: $('legend-hi'), caption: $('map-caption') }, st.map, st.layer, s, { sdScale });
}

/** The header's health pill and the banner of a refused key: one verdict, not two. */
function renderHeader(st) {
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
 */
function renderLimits(st) {
  const s = st.session;
  const own = s ? sessionLimitWarning({ ...s, readings: Math.max(st.lastIndex, s.readings) }) : '';
  const text = [own, ...gatewayLimitWarnings(st.health, { omit: own ? ['readingsInOneSession'] : [] })].filter(Boolean).join(' ');
  $('limit-warning').hidden = !text;
  $('limit-warning').textContent = text;
}

/** Draws the page from the state (the session panel only while a session is followed). */
export function render(st) {
  renderHeader(st);
  renderLimits(st);
  $('session').hidden = !st.sessionId;
  const s = st.session;
  if (!s) return;
  const ids = st.agents.map((a) => a.agentId);
  renderSession(st, s);
  renderProgress(st, s);
  renderTables(st, s, ids);
  renderMap(st, s, ids);
}

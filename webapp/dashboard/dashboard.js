// The laptop dashboard: create a session, show its QR code and the certificate fingerprint,
// follow the people, the readings and the map live, export.
//
// It runs from http://127.0.0.1:8080, opened through the link `bionic up` prints: the link's
// fragment holds that start's laptop key, which the gateway's loopback listener asks for (any
// process or page on the laptop reaches loopback; only the one who started it has the key).
// Session-scoped reads still carry the session's join token when the dashboard knows it (from
// the creation answer, or the join URL the session list gives the laptop), so the same page
// also works from another machine with the admin token.

import { Api, sessionPath, fetchNewestMap } from '../lib/api.js';
import { EventStream } from '../lib/events.js';
import * as proto from '../lib/proto.js';
import { gridMetres } from '../lib/geo.js';
import { buildCreateSessionRequest, formatFingerprint, parseJoinFragment, VARIABLES } from '../lib/validate.js';
import { drawField, legendGradient, legendLabels, agentColour, minEstimateSpan } from '../lib/map-view.js';
import { LinkMonitor } from '../lib/link-status.js';
import { unmappedFigure, variogramText } from '../lib/progress.js';
import { DEFAULT_STATE_POLICY } from '../lib/policy.js';

const $ = (id) => document.getElementById(id);
const KEY_ADMIN = 'bionic.dashboard.adminToken';
// The readings table shows the newest; the export has them all.
const READINGS_SHOWN = 500;
const HEALTH_POLL_MS = 5000;
const AGENTS_REFRESH_MS = 500;
// A phone posts its position at least every 10 s (policy.js): one that has not been heard for
// 2.5 of those is offline on the dashboard; after the gateway's two minutes it is gone.
const PHONE_OFFLINE_MS = 2.5 * DEFAULT_STATE_POLICY.maxIntervalMs;

// The key is kept for this tab and taken out of the address bar (and so out of a bookmark or a
// shared screen); the fragment is never sent to the server.
const fragment = new URLSearchParams(location.hash.slice(1));
if (fragment.has('laptop')) {
  sessionStorage.setItem(KEY_ADMIN, fragment.get('laptop'));
  fragment.delete('laptop');
  const rest = fragment.toString();
  history.replaceState(null, '', `${location.pathname}${location.search}${rest ? `#${rest}` : ''}`);
}

const state = {
  adminToken: sessionStorage.getItem(KEY_ADMIN) ?? '',
  sessions: [],
  sessionId: '',
  session: null,
  token: '',
  joinUrl: '',
  summary: null,
  map: null,
  mapFetching: false,
  agents: [],
  readings: new Map(),  // index → reading
  lastIndex: 0,
  fetchingReadings: false,
  layer: 'estimate',
  link: 'connecting',
  offeredCreate: false,
  selected: '',           // the person whose goal and route the map shows
  fieldText: '',          // the chosen field shape file's text
};
let link = new LinkMonitor();
const joinTokens = new Map();  // sessionId → join token learned this page's lifetime
let stream = null;

const adminApi = () => new Api({ token: state.adminToken });
// Prefer the admin token (valid for everything); else the join token of the session.
const sessionApi = () => new Api({ token: state.adminToken || state.token });

// ---------------------------------------------------------------------------------------------
// Gateway health and certificate

async function pollHealth() {
  try {
    const h = await new Api().get('/healthz');
    const pill = $('health');
    pill.textContent = `gateway ${h.status ?? '?'}`;
    pill.className = `pill ${h.status === 'ok' ? 'ok' : 'warn'}`;
    const problems = (h.problems ?? []).join('; ');
    $('health-detail').textContent = [
      h.version ? `v${h.version}` : '',
      `up ${proto.num(h.uptimeS)} s`,
      proto.num(h.journalPending) ? `${proto.num(h.journalPending)} readings not yet recorded` : '',
      problems,
    ].filter(Boolean).join(' · ');
    const fp = formatFingerprint(h.certificateSha256);
    $('fingerprint').textContent = fp
      || 'The gateway did not report its certificate fingerprint. Read it from the gateway\'s start-up output before the phones accept the certificate.';
    $('fingerprint').dataset.present = fp ? 'yes' : 'no';
  } catch {
    $('health').textContent = 'gateway unreachable';
    $('health').className = 'pill bad';
    $('health-detail').textContent = 'Is `bionic up` still running?';
  }
}

// ---------------------------------------------------------------------------------------------
// Sessions

async function loadSessions() {
  const r = await adminApi().request('GET', '/api/v1/sessions').catch(() => null);
  if (!r) {
    $('sessions-error').textContent = 'The gateway does not answer.';
    return;
  }
  if (r.status === 401 || r.status === 403) {
    $('admin-box').hidden = false;
    $('sessions-error').textContent = r.body.error ?? 'Not allowed.';
    return;
  }
  $('sessions-error').textContent = r.status === 200 ? '' : (r.body.error ?? `HTTP ${r.status}`);
  state.sessions = (r.body.sessions ?? []).map(proto.session);
  const select = $('session-select');
  select.replaceChildren(...state.sessions.map((s) => {
    const o = document.createElement('option');
    o.value = s.sessionId;
    o.textContent = `${s.name || s.sessionId} · ${s.readings} readings · ${new Date(s.createdUnixMs).toLocaleString()}${s.endedUnixMs ? ' · ended' : ''}`;
    return o;
  }));
  const wanted = new URLSearchParams(location.hash.slice(1)).get('session');
  const pick = state.sessionId || wanted || state.sessions[0]?.sessionId || '';
  if (pick && state.sessions.some((s) => s.sessionId === pick)) {
    select.value = pick;
    if (pick !== state.sessionId) openSession(pick);
  } else if (state.sessions.length === 0 && !state.offeredCreate) {
    // Only once: the list is refreshed every few seconds and must not steal the focus.
    state.offeredCreate = true;
    showCreate(true);
  }
}

$('session-select').addEventListener('change', (e) => openSession(e.target.value));
$('btn-new').addEventListener('click', () => showCreate(true));
$('btn-cancel').addEventListener('click', () => showCreate(false));
$('btn-admin').addEventListener('click', () => {
  state.adminToken = $('admin-token').value.trim();
  sessionStorage.setItem(KEY_ADMIN, state.adminToken);
  $('admin-box').hidden = true;
  loadSessions();
});

// ---------------------------------------------------------------------------------------------
// Creating a session

const form = $('create');

function applyVariableDefaults() {
  const v = form.elements.variable.value;
  $('custom-variable-label').hidden = v !== 'custom';
  const d = VARIABLES[v];
  if (d) {
    form.elements.unit.value = d.unit;
    form.elements.valueMin.value = String(d.valueMin);
    form.elements.valueMax.value = String(d.valueMax);
  }
}

function applyPlacement() {
  const placement = form.elements.placement.value;
  for (const input of $('origin-fields').querySelectorAll('input')) input.disabled = placement !== 'fixed';
  $('field-file').disabled = placement !== 'shape';
  // A shape gives the grid's size; only the cell size is asked.
  form.elements.widthCells.disabled = placement === 'shape';
  form.elements.heightCells.disabled = placement === 'shape';
}

$('field-file').addEventListener('change', async () => {
  const file = $('field-file').files[0];
  state.fieldText = file ? await file.text() : '';
  $('field-summary').textContent = file
    ? `${file.name}: ${Math.round(file.size / 102.4) / 10} KB. The gateway checks the polygons when you create the session.`
    : 'Choose a GeoJSON or KML file.';
});

function showCreate(visible) {
  form.hidden = !visible;
  if (visible) {
    if (!form.elements.name.value) form.elements.name.value = `Session ${new Date().toLocaleString()}`;
    if (!form.elements.unit.value) applyVariableDefaults();
    applyPlacement();
    form.elements.name.focus();
  }
}

form.elements.variable.addEventListener('change', applyVariableDefaults);
for (const r of form.querySelectorAll('input[name=placement]')) r.addEventListener('change', applyPlacement);

form.addEventListener('submit', async (event) => {
  event.preventDefault();
  const values = Object.fromEntries(new FormData(form).entries());
  if (values.variable === 'custom') values.variable = values.customVariable ?? '';
  values.fieldGeojson = state.fieldText;
  const { request, errors } = buildCreateSessionRequest(values);
  for (const input of form.querySelectorAll('input')) input.classList.toggle('invalid', Boolean(errors[input.name]));
  if (errors.variable) form.elements.customVariable?.classList.add('invalid');
  $('field-file').classList.toggle('invalid', Boolean(errors.fieldFile));
  if (!request) {
    $('create-error').textContent = Object.values(errors).join(' ');
    return;
  }
  $('create-error').textContent = '';
  $('btn-create').disabled = true;
  try {
    const r = await adminApi().post('/api/v1/sessions', request);
    const s = proto.session(r.session);
    joinTokens.set(s.sessionId, r.joinToken);
    state.sessionId = '';
    showCreate(false);
    form.elements.name.value = '';
    await openSession(s.sessionId, { joinUrl: r.joinUrl, joinToken: r.joinToken });
    await loadSessions();
  } catch (error) {
    $('create-error').textContent = error.status ? `The gateway refused: ${error.message}` : 'The gateway does not answer.';
  } finally {
    $('btn-create').disabled = false;
  }
});

// ---------------------------------------------------------------------------------------------
// One session, live

async function openSession(sessionId, created = null) {
  if (stream) stream.stop();
  Object.assign(state, {
    sessionId, session: null, summary: null, map: null, agents: [], readings: new Map(), lastIndex: 0, selected: '',
  });
  link = new LinkMonitor();
  $('end-confirm').hidden = true;
  $('end-error').textContent = '';
  history.replaceState(null, '', `#session=${encodeURIComponent(sessionId)}`);
  const listed = state.sessions.find((s) => s.sessionId === sessionId);
  state.joinUrl = created?.joinUrl ?? listed?.joinUrl ?? '';
  state.token = created?.joinToken ?? joinTokens.get(sessionId) ?? parseJoinFragment(new URL(state.joinUrl || 'http://x/').hash).joinToken;
  $('session').hidden = false;
  $('session-select').value = sessionId;

  await refreshSession();
  const token = state.adminToken || state.token;
  stream = new EventStream({
    url: `${sessionPath(sessionId, 'events')}${token ? `?token=${encodeURIComponent(token)}` : ''}`,
    events: ['session', 'map', 'agents', 'reading', 'heartbeat'],
    onEvent,
    onStatus: (status) => {
      link.stream(status === 'open');
      state.link = link.status();
      // A fresh connection may have missed readings: catch up from the last index.
      if (status === 'open') {
        fetchReadings();
        refreshAgents();
      }
      render();
    },
  });
  stream.start();
  fetchMap();
  render();
}

async function refreshSession() {
  try {
    state.session = proto.session(await sessionApi().get(sessionPath(state.sessionId)));
    if (state.session.joinUrl) state.joinUrl = state.session.joinUrl;
  } catch (error) {
    $('s-desc').textContent = `Could not load the session: ${error.message}`;
  }
}

async function refreshAgents() {
  try {
    state.agents = proto.agentList(await sessionApi().get(sessionPath(state.sessionId, 'agents')));
    render();
  } catch {
    // the next `agents` event brings them
  }
}

function onEvent(type, data) {
  link.heartbeat(type === 'heartbeat' ? Number(data.intervalMs) : undefined);
  state.link = link.status();
  if (type === 'session') state.session = proto.session(data);
  else if (type === 'agents') state.agents = proto.agentList(data);
  else if (type === 'map') {
    state.summary = proto.mapSummary(data);
    if (!state.map || state.map.version < state.summary.version) fetchMap();
  } else if (type === 'reading') {
    const r = proto.reading(data);
    if (r.index === state.lastIndex + 1) {
      state.readings.set(r.index, r);
      state.lastIndex = r.index;
    } else if (r.index > state.lastIndex) {
      fetchReadings();  // a gap: fetch the list rather than guess
    }
    // `agents` events are rate-limited, so the one after a reading may never come: fetch the
    // list (readings per person, last seen) a moment later, once per burst of readings.
    refreshAgentsSoon();
  }
  render();
}

let agentsTimer = null;
function refreshAgentsSoon() {
  if (agentsTimer !== null) return;
  agentsTimer = setTimeout(() => {
    agentsTimer = null;
    refreshAgents();
  }, AGENTS_REFRESH_MS);
}

async function fetchReadings() {
  if (state.fetchingReadings) return;
  state.fetchingReadings = true;
  try {
    for (;;) {
      const list = proto.readingList(await sessionApi().get(`${sessionPath(state.sessionId, 'readings')}?after=${state.lastIndex}&limit=1000`));
      for (const r of list.readings) state.readings.set(r.index, r);
      const maxIndex = list.readings.reduce((m, r) => Math.max(m, r.index), state.lastIndex);
      state.lastIndex = Math.max(maxIndex, list.nextAfter || 0);
      if (list.readings.length < 1000) break;
    }
  } catch {
    // the stream's next reconnection tries again
  } finally {
    state.fetchingReadings = false;
    render();
  }
}

async function fetchMap() {
  if (state.mapFetching) return;
  state.mapFetching = true;
  try {
    const map = await fetchNewestMap(sessionApi(), state.sessionId,
      () => state.summary?.version ?? -Infinity);
    if (map) state.map = map;
  } catch {
    // keep the map shown
  } finally {
    state.mapFetching = false;
    render();
  }
}

for (const radio of document.querySelectorAll('input[name=layer]')) {
  radio.addEventListener('change', () => { state.layer = radio.value; render(); });
}

// Ending: asked once more in place (no browser dialog), then POST …/end.
$('btn-end').addEventListener('click', () => { $('end-confirm').hidden = false; });
$('btn-end-no').addEventListener('click', () => { $('end-confirm').hidden = true; });
$('btn-end-yes').addEventListener('click', async () => {
  $('btn-end-yes').disabled = true;
  try {
    const r = await adminApi().post(`${sessionPath(state.sessionId)}/end`, {});
    state.session = proto.session(r.session);
    $('end-confirm').hidden = true;
    $('end-error').textContent = '';
    loadSessions();
  } catch (error) {
    $('end-error').textContent = error.status ? `The gateway refused: ${error.message}` : 'The gateway does not answer.';
  } finally {
    $('btn-end-yes').disabled = false;
    render();
  }
});

$('agents').tBodies[0].addEventListener('click', (event) => {
  const tr = event.target.closest('tr');
  if (!tr) return;
  state.selected = state.selected === tr.dataset.agentId ? '' : tr.dataset.agentId;
  render();
});

// ---------------------------------------------------------------------------------------------
// Drawing

function ago(ms) {
  if (!ms) return 'never';
  const s = Math.max(0, Math.round((Date.now() - ms) / 1000));
  if (s < 60) return `${s} s ago`;
  if (s < 3600) return `${Math.floor(s / 60)} min ago`;
  return new Date(ms).toLocaleTimeString();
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

function render() {
  const s = state.session;
  if (!s) return;
  $('s-name').textContent = s.name || s.sessionId;
  $('s-desc').textContent = `${s.sessionId} · ${s.variable}${s.unit ? ` (${s.unit})` : ''} from ${s.valueMin} to ${s.valueMax} · strategy ${s.strategy} · GPS ±${s.maxGpsAccuracyM} m or better${s.readingBudget ? ` · ${s.readingBudget} readings each` : ''}`;
  $('s-grid').textContent = s.grid
    ? `Grid ${s.grid.widthCells} × ${s.grid.heightCells} cells of ${s.grid.cellSizeM} m; south-west corner ${s.grid.originLatDeg.toFixed(6)}, ${s.grid.originLonDeg.toFixed(6)}`
    : 'The grid is placed on the first phone\'s first GPS fix.';
  const tokenQuery = state.adminToken || state.token ? `?token=${encodeURIComponent(state.adminToken || state.token)}` : '';
  $('export-csv').href = `${sessionPath(s.sessionId, 'export.csv')}${tokenQuery}`;
  $('export-geojson').href = `${sessionPath(s.sessionId, 'export.geojson')}${tokenQuery}`;
  $('export-geojson').download = '';  // the gateway names the file after the session and date
  $('export-csv').download = '';
  $('export-tif').href = `${sessionPath(s.sessionId, 'export.tif')}${tokenQuery}`;
  $('export-tif').hidden = !state.map;
  const ended = Boolean(s.endedUnixMs);
  $('s-state').hidden = !ended;
  $('s-state').textContent = ended ? `Ended at ${new Date(s.endedUnixMs).toLocaleTimeString()}: no more goals or joins` : '';
  $('s-state').className = 'pill warn';
  $('btn-end').hidden = ended;
  if (ended) $('end-confirm').hidden = true;
  $('qr-box').hidden = ended;
  const qrSrc = `${sessionPath(s.sessionId, 'qr.svg')}${state.adminToken ? `?token=${encodeURIComponent(state.adminToken)}` : ''}`;
  if ($('qr').getAttribute('src') !== qrSrc) $('qr').src = qrSrc;
  $('join-url').textContent = state.joinUrl;
  $('join-url').href = state.joinUrl || '#';

  state.link = link.status();
  $('link').textContent = state.link;
  $('link').className = `pill ${state.link === 'live' ? 'ok' : state.link === 'offline' ? 'bad' : 'warn'}`;
  const sum = state.summary;
  $('p-readings').textContent = String(Math.max(state.lastIndex, s.readings));
  $('p-version').textContent = sum ? String(sum.version) : '–';
  $('p-cells').textContent = sum ? String(sum.cellsSampled) : '–';
  const unmapped = unmappedFigure(sum);
  $('p-unmapped').textContent = unmapped.value;
  $('p-explain').textContent = unmapped.explain;
  $('p-variogram').textContent = variogramText(sum);
  $('p-agents').textContent = String(state.agents.length);

  const ids = state.agents.map((a) => a.agentId);
  $('agents').tBodies[0].replaceChildren(...state.agents.map((a) => {
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = agentColour(a.agentId, ids);
    const name = document.createElement('span');
    name.append(swatch, a.displayName);
    const status = phoneStatus(a, Boolean(s.endedUnixMs));
    const linkCell = document.createElement('span');
    linkCell.className = `pill ${status.kind}`;
    linkCell.textContent = status.text;
    const next = status.gone || s.endedUnixMs ? '–' : a.goal ? (a.goal.finished ? 'done' : cellText(a.goal.waypoint)) : '–';
    const tr = row([name, linkCell, ago(a.lastSeenUnixMs), a.fix ? `${a.fix.accuracyM.toFixed(1)} m` : '–',
      cellText(a.fix ? a.cell : null), String(a.readings), next],
    `${status.gone ? 'inactive' : ''}${state.selected === a.agentId ? ' selected' : ''}`);
    tr.dataset.agentId = a.agentId;
    tr.dataset.link = status.code;
    return tr;
  }));

  const names = new Map(state.agents.map((a) => [a.agentId, a.displayName]));
  const newest = [...state.readings.values()].sort((a, b) => b.index - a.index).slice(0, READINGS_SHOWN);
  $('readings').tBodies[0].replaceChildren(...newest.map((r) => {
    const tr = row([String(r.index), new Date(r.takenUnixMs).toLocaleTimeString(), names.get(r.agentId) ?? r.agentId,
      cellText(r.cell), `${r.value}`, r.source, r.sensor?.sensorId ?? '', r.fix ? `${r.fix.accuracyM.toFixed(1)} m` : '']);
    tr.dataset.readingId = r.readingId;
    return tr;
  }));

  renderMap(ids);
}

/**
 * A phone's link as the dashboard sees it: from when it was last heard (positions come at
 * least every 10 s), and the gateway's verdict that it left (silent two minutes).
 */
function phoneStatus(a, ended) {
  const age = a.lastSeenUnixMs ? Date.now() - a.lastSeenUnixMs : Infinity;
  if (ended) return { code: 'ended', text: 'ended', kind: '', gone: true };
  if (!a.lastSeenUnixMs) return { code: 'never', text: 'never seen', kind: 'warn', gone: true };
  if (!a.active) return { code: 'gone', text: 'gone', kind: '', gone: true };
  if (age <= PHONE_OFFLINE_MS) return { code: 'live', text: 'live', kind: 'ok', gone: false };
  return { code: 'offline', text: `offline ${ago(a.lastSeenUnixMs).replace(' ago', '')}`, kind: 'bad', gone: false };
}

function renderMap(ids) {
  const s = state.session;
  if (!s.grid) {
    $('map-caption').textContent = 'The map appears once the grid is placed.';
    return;
  }
  const toM = (p) => gridMetres(s.grid, p);
  const ended = Boolean(s.endedUnixMs);
  const agents = state.agents.filter((a) => a.fix).map((a) => ({
    ...toM(a.fix), label: a.displayName, colour: agentColour(a.agentId, ids), self: a.agentId === state.selected,
    gone: phoneStatus(a, ended).gone,
  }));
  // People who are gone (or a session that ended) have no goal to show.
  const goals = ended ? [] : state.agents.filter((a) => a.goal && !a.goal.finished && !phoneStatus(a, false).gone).map((a) => ({
    colour: agentColour(a.agentId, ids), waypoint: a.goal.waypoint, goal: a.goal.goal, route: a.goal.route,
    selected: a.agentId === state.selected,
  }));
  const readings = [...state.readings.values()].filter((r) => r.fix).map((r) => toM(r.fix));
  const canvas = $('map');
  drawField(canvas.getContext('2d'), { grid: s.grid, map: state.map, layer: state.layer, minSpan: minEstimateSpan(s), obstacles: s.obstacles, readings, agents, goals });
  canvas.dataset.mapVersion = String(state.map?.version ?? 0);
  $('legend-bar').style.background = legendGradient(state.layer);
  const legend = legendLabels(state.map, state.layer, minEstimateSpan(s), s.variable, s.unit);
  $('legend-lo').textContent = legend.lo;
  $('legend-hi').textContent = legend.hi;
  $('map-caption').textContent = legend.caption;
}

// Keep "last seen" current between events.
setInterval(() => { if (state.session) render(); }, 1000);
setInterval(() => {
  pollHealth();
  loadSessions();  // reading counts in the list, sessions created elsewhere
}, HEALTH_POLL_MS);
pollHealth();
loadSessions();

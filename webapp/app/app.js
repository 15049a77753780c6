// The phone page: join, GPS, compass, arrow, readings (Bluetooth or by hand), outbox, live
// map. The logic with rules worth testing lives in ../lib/ (unit-tested in Node); this file
// wires it to the browser's APIs and the DOM.

import { Api, sessionPath, fetchNewestMap } from '../lib/api.js';
import { cellOf, cellCentre, distanceAndBearing, arrowAngleDeg, gridMetres, sameCell } from '../lib/geo.js';
import { headingFromEvent, compassPlan } from '../lib/compass.js';
import { Outbox, webStorage, memoryStorage } from '../lib/outbox.js';
import { EventStream } from '../lib/events.js';
import { readingGate, StatePolicy, fieldPrompt, nextRouteCell } from '../lib/policy.js';
import { LinkMonitor } from '../lib/link-status.js';
import * as proto from '../lib/proto.js';
import { displayNameError, parseManualValue, makeReadingId, parseJoinFragment } from '../lib/validate.js';
import { measurementFromReading, sensorMeasures, adviceFor } from '../lib/sensor-protocol.js';
import { drawField, legendGradient, legendLabels, agentColour, minEstimateSpan } from '../lib/map-view.js';
import { WakeLockKeeper } from '../lib/wake-lock.js';
import { unmappedFigure } from '../lib/progress.js';
import { BleSensor, bluetoothAvailable } from './ble.js';

const $ = (id) => document.getElementById(id);

// localStorage keys. The agent is kept per session so that the QR link of another session
// joins anew, while a reload of this one rejoins as the same agent.
const KEY_AGENT = (sid) => `bionic.agent.${sid}`;
const KEY_LAST_SESSION = 'bionic.lastSession';
const KEY_LAST_NAME = 'bionic.lastName';
const KEY_SEQ = (sid, aid) => `bionic.seq.${sid}.${aid}`;
const KEY_TRACK = (sid, aid) => `bionic.track.${sid}.${aid}`;
const KEY_OUTBOX = 'bionic.outbox';
// The newest reading taken and the goal current then: no second prompt in that cell until the
// planner answers, also across a reload.
const KEY_LAST_READING = (sid, aid) => `bionic.lastReading.${sid}.${aid}`;
// The last session seen, so a reload while the gateway is busy (503) still knows the grid and
// the accuracy limit, and readings can be taken into the outbox.
const KEY_SESSION = (sid) => `bionic.session.${sid}`;
// A map announced as newer than what /map returns is fetched again, but only a few times:
// the next `map` event fetches anyway.
const MAP_FETCH_TRIES = 3;

// The track is for the person's own orientation on the map; 2000 points at one per metre
// moved is 2 km of walking, more than a session, and about 60 KB of storage.
const TRACK_MAX_POINTS = 2000;
const TRACK_MIN_STEP_M = 1;
const AGENTS_POLL_MS = 5000;
const STATE_TICK_MS = 1000;

const storage = (() => {
  try {
    const k = 'bionic.probe';
    localStorage.setItem(k, '1');
    localStorage.removeItem(k);
    return localStorage;
  } catch {
    return null;  // private mode with storage disabled: the page works, reloads forget
  }
})();
const load = (key, dflt = null) => {
  try {
    const t = storage?.getItem(key);
    return t === null || t === undefined ? dflt : JSON.parse(t);
  } catch {
    return dflt;
  }
};
const save = (key, value) => {
  try {
    storage?.setItem(key, JSON.stringify(value));
  } catch {
    // storage full: the track and counters are a convenience; the outbox reports its own errors
  }
};

const state = {
  sessionId: '',
  joinToken: '',
  agent: null,            // {agentId, agentToken, displayName}
  api: null,
  session: null,          // proto.session()
  fix: null,              // {latDeg, lonDeg, accuracyM, atMs}
  geoError: '',
  heading: null,
  compass: 'none',
  compassNote: '',
  goal: null,
  inField: null,
  summary: null,          // proto.mapSummary()
  map: null,              // proto.map()
  mapFetching: false,
  agents: [],
  track: [],
  layer: 'estimate',
  link: 'connecting',     // LinkMonitor's verdict: 'live' | 'offline' | 'connecting'
  reachable: true,
  lastReading: null,      // {goalSeq, cell, readingId} of the newest reading taken here
  ended: false,           // the session has ended (the laptop said so)
  busy: false,
  sensorStatus: 'none',
  sensorDetail: '',
  wakeLockNote: '',
  notice: '',
  noticeIsError: false,
  noticeReadingId: '',    // the reading the notice talks about, to say when it is sent
};

let outbox = null;
let stream = null;
const link = new LinkMonitor();
let sensor = null;
const statePolicy = new StatePolicy();
let statePosting = false;
const wakeLock = new WakeLockKeeper({
  navigator,
  document,
  onChange: (note) => {
    state.wakeLockNote = note;
    render();
  },
});

// ---------------------------------------------------------------------------------------------
// Start-up

function show(id) {
  for (const s of ['insecure', 'welcome', 'join', 'field']) $(s).hidden = s !== id;
}

async function boot() {
  if (!window.isSecureContext) {
    $('insecure-url').textContent = location.href;
    show('insecure');
    return;
  }
  const fragment = parseJoinFragment(location.hash);
  state.sessionId = fragment.sessionId || load(KEY_LAST_SESSION, '') || '';
  state.joinToken = fragment.joinToken;
  if (!state.sessionId) {
    show('welcome');
    return;
  }
  const stored = load(KEY_AGENT(state.sessionId));
  if (stored?.agentId && stored?.agentToken) {
    state.agent = stored;
    if (!state.joinToken) state.joinToken = stored.joinToken ?? '';
    await startSession();
    return;
  }
  if (!state.joinToken) {
    $('welcome-text').textContent = 'This phone has not joined this session. Scan the QR code on the laptop again.';
    show('welcome');
    return;
  }
  showJoin();
}

async function showJoin() {
  show('join');
  $('join-session').textContent = state.sessionId;
  $('join-name').value = load(KEY_LAST_NAME, '') ?? '';
  try {
    const s = proto.session(await new Api({ token: state.joinToken }).get(sessionPath(state.sessionId)));
    $('join-session').textContent = s.name || state.sessionId;
    if (s.endedUnixMs) {
      // An old QR code: say so before anyone types a name.
      $('join-error').textContent = `This session ended at ${new Date(s.endedUnixMs).toLocaleTimeString()}. Ask for the QR code of the current one.`;
      $('join-button').disabled = true;
    }
  } catch (error) {
    if (error.status === 401 || error.status === 403 || error.status === 404) {
      $('join-error').textContent = `This link does not open a session (${error.message}). Scan the QR code again.`;
    }
  }
}

$('join').addEventListener('submit', async (event) => {
  event.preventDefault();
  const name = $('join-name').value.trim();
  const problem = displayNameError(name);
  $('join-error').textContent = problem ?? '';
  if (problem) return;
  $('join-button').disabled = true;
  try {
    const api = new Api({ token: state.joinToken });
    const r = await api.post(sessionPath(state.sessionId, 'agents'), { displayName: name });
    state.agent = { agentId: r.agentId, agentToken: r.agentToken, displayName: name, joinToken: state.joinToken };
    save(KEY_AGENT(state.sessionId), state.agent);
    save(KEY_LAST_NAME, name);
    state.session = proto.session(r.session);
    await startSession();
  } catch (error) {
    $('join-error').textContent = error.status
      ? `The laptop refused: ${error.message}`
      : 'The laptop does not answer. Check that this phone is on the field network.';
  } finally {
    $('join-button').disabled = false;
  }
});

async function startSession() {
  save(KEY_LAST_SESSION, state.sessionId);
  state.api = new Api({ token: state.agent.agentToken });
  try {
    state.session = proto.session(await state.api.get(sessionPath(state.sessionId)));
  } catch (error) {
    if (error.status === 401 || error.status === 403) {
      // The gateway no longer knows this agent (a new data directory): join again.
      storage?.removeItem(KEY_AGENT(state.sessionId));
      state.agent = null;
      if (state.joinToken) {
        showJoin();
        $('join-error').textContent = 'The laptop no longer knows this phone; join again.';
      } else {
        show('welcome');
        $('welcome-text').textContent = 'The laptop no longer knows this phone. Scan the QR code again.';
      }
      return;
    }
    if (error.status === 404) {
      show('welcome');
      $('welcome-text').textContent = `Session ${state.sessionId} does not exist on this laptop.`;
      return;
    }
    // No answer: carry on with what was stored; readings queue in the outbox.
    state.reachable = false;
    state.session = state.session ?? load(KEY_SESSION(state.sessionId));
  }
  if (state.session) save(KEY_SESSION(state.sessionId), state.session);
  show('field');
  state.track = load(KEY_TRACK(state.sessionId, state.agent.agentId), []) ?? [];
  $('me-name').textContent = state.agent.displayName ?? '';
  $('me-agent').textContent = state.agent.agentId;
  $('me-session').textContent = state.session?.name ? `${state.session.name} (${state.sessionId})` : state.sessionId;
  state.lastReading = load(KEY_LAST_READING(state.sessionId, state.agent.agentId), null);
  if (state.session?.endedUnixMs) state.ended = true;

  startOutbox();
  startGps();
  startCompass();
  startStream();
  wakeLock.start();
  setupSensorButton();
  setInterval(stateTick, STATE_TICK_MS);
  // A missed heartbeat is news by itself: nothing else would happen to say it.
  setInterval(updateLink, STATE_TICK_MS);
  setInterval(pollAgents, AGENTS_POLL_MS);
  fetchGoal();
  fetchMap();
  pollAgents();
  render();
}

// ---------------------------------------------------------------------------------------------
// Position, compass, screen

function startGps() {
  if (!('geolocation' in navigator)) {
    state.geoError = 'This browser has no GPS access.';
    return;
  }
  navigator.geolocation.watchPosition((pos) => {
    state.fix = {
      latDeg: pos.coords.latitude,
      lonDeg: pos.coords.longitude,
      accuracyM: pos.coords.accuracy,
      atMs: pos.timestamp || Date.now(),
    };
    state.geoError = '';
    addTrackPoint(state.fix);
    stateTick();
    render();
  }, (error) => {
    state.geoError = error.code === 1
      ? 'Location access was refused: allow it for this site in the browser settings, then reload.'
      : error.code === 2
        ? 'No GPS position: go outside, and check that location is on.'
        : 'Still waiting for a GPS position…';
    render();
  }, { enableHighAccuracy: true, maximumAge: 0, timeout: 30000 });
}

function addTrackPoint(fix) {
  const last = state.track.at(-1);
  if (last && distanceAndBearing(last, fix).distanceM < TRACK_MIN_STEP_M) return;
  state.track.push({ latDeg: fix.latDeg, lonDeg: fix.lonDeg, t: Date.now() });
  if (state.track.length > TRACK_MAX_POINTS) state.track.splice(0, state.track.length - TRACK_MAX_POINTS);
  save(KEY_TRACK(state.sessionId, state.agent.agentId), state.track);
}

function onOrientation(event) {
  const h = headingFromEvent(event);
  if (h === null) return;
  state.heading = h;
  // iOS reports the compass's accuracy in degrees (−1: uncalibrated).
  const acc = event.webkitCompassAccuracy;
  state.compassNote = typeof acc === 'number' && (acc < 0 || acc > 25)
    ? 'calibrate: move the phone in a figure of eight'
    : '';
  renderArrowSoon();
}

function startCompass() {
  const plan = compassPlan(window);
  state.compass = plan.events.length ? 'waiting' : 'none';
  for (const type of plan.events) window.addEventListener(type, onOrientation);
  if (!plan.needsPermission) return;
  state.compassNote = 'tap anywhere to allow the compass';
  // iOS (and recent Chrome) grant orientation data only from a user gesture: the first tap asks.
  const ask = async () => {
    try {
      const answer = await DeviceOrientationEvent.requestPermission();
      if (answer === 'granted') state.compassNote = '';
      else if (state.heading === null) state.compassNote = 'compass refused: the arrow shows north-up';
    } catch (error) {
      if (state.heading === null) state.compassNote = `compass unavailable (${error.message})`;
    }
    render();
  };
  document.addEventListener('click', ask, { once: true, capture: true });
}

document.addEventListener('visibilitychange', () => {
  if (document.visibilityState !== 'visible' || !state.agent) return;
  stream?.nudge();
  stateTick();
});
window.addEventListener('online', () => {
  stream?.nudge();
  outbox?.retryNow();
});

// ---------------------------------------------------------------------------------------------
// Talking to the gateway

function currentFix() {
  if (!state.fix) return null;
  const f = { latDeg: state.fix.latDeg, lonDeg: state.fix.lonDeg, accuracyM: state.fix.accuracyM };
  // A phone lying still may send no orientation events: the last heading stands.
  if (state.heading !== null) f.headingDeg = Math.round(state.heading * 10) % 3600 / 10;
  return f;
}

// Every answer (or its absence) is evidence about the link: LinkMonitor decides what the chip
// says. Back from an outage, the outbox is sent now instead of at the end of its backoff.
function setReachable(reachable) {
  if (reachable) link.success(); else link.failure();
  updateLink();
}

function updateLink() {
  const was = state.link;
  state.link = link.status();
  state.reachable = state.link !== 'offline';
  if (state.link === 'live' && was === 'offline') outbox?.retryNow();
  if (state.link !== was) renderSoon();
}

async function stateTick() {
  const fix = currentFix();
  const now = Date.now();
  if (!state.agent || state.ended || statePosting || !statePolicy.due(now, fix)) return;
  statePolicy.posted(now, fix);
  statePosting = true;
  try {
    const r = await state.api.request('POST', sessionPath(state.sessionId, 'agents', state.agent.agentId, 'state'),
      { body: { fix, stampUnixMs: String(now) } });
    if (r.status === 410) {
      sessionEnded(r.body.error);
    } else if (r.status === 200) {
      setReachable(true);
      if (r.body.session) updateSession(proto.session(r.body.session));
      if (r.body.goal) updateGoal(proto.goal(r.body.goal));
      state.inField = Boolean(r.body.inField);
    } else if (r.status === 401 || r.status === 403) {
      setReachable(true);
      notify(`The laptop refused this phone's position: ${r.body.error ?? r.status}`, true);
    } else {
      setReachable(r.status < 500);
    }
  } catch {
    setReachable(false);
  } finally {
    statePosting = false;
    render();
  }
}

// The stream dropped and the browser is reconnecting: is the laptop gone, or only the stream?
// Asking now shows "Offline" at once instead of at the next position update.
let probing = false;
async function probeGateway() {
  if (probing) return;
  probing = true;
  try {
    const r = await new Api({ timeoutMs: 5000 }).request('GET', '/healthz');
    setReachable(r.status < 500);
  } catch {
    setReachable(false);
  } finally {
    probing = false;
  }
  renderSoon();
}

function updateSession(s) {
  if (!s) return;
  state.session = s;
  save(KEY_SESSION(state.sessionId), s);
  if (s.endedUnixMs) sessionEnded();
}

// The laptop ended the session: no more goals, no more readings; what waits in the outbox
// was taken before the end and is still sent.
function sessionEnded(message) {
  if (!state.ended) notify(message || 'The laptop ended this session. Readings taken before the end are kept.');
  state.ended = true;
  renderSoon();
}

function updateGoal(g) {
  const before = state.goal;
  state.goal = proto.newerGoal(state.goal, g);
  if (state.goal !== before) renderSoon();
}

async function fetchGoal() {
  try {
    const r = await state.api.request('GET', sessionPath(state.sessionId, 'agents', state.agent.agentId, 'goal'));
    setReachable(r.status < 500);
    if (r.status === 200) updateGoal(proto.goal(r.body));
  } catch {
    setReachable(false);
    // the event stream delivers it when the gateway is back
  }
}

async function fetchMap() {
  if (state.mapFetching) return;
  state.mapFetching = true;
  try {
    const map = await fetchNewestMap(state.api, state.sessionId,
      () => state.summary?.version ?? -Infinity, MAP_FETCH_TRIES);
    if (map) state.map = map;
  } catch {
    // keep the last map
  } finally {
    state.mapFetching = false;
    renderSoon();
  }
}

async function pollAgents() {
  if (document.visibilityState !== 'visible' || !state.api) return;
  try {
    const r = await state.api.request('GET', sessionPath(state.sessionId, 'agents'));
    if (r.status === 200) {
      state.agents = proto.agentList(r.body);
      renderSoon();
    }
  } catch {
    // offline; the map keeps the last positions
  }
}

function startStream() {
  const url = `${sessionPath(state.sessionId, 'events')}?token=${encodeURIComponent(state.agent.agentToken)}`;
  stream = new EventStream({
    url,
    events: ['session', 'goal', 'map', 'heartbeat'],
    onEvent: (type, data) => {
      link.heartbeat(type === 'heartbeat' ? Number(data.intervalMs) : undefined);
      updateLink();
      if (type === 'session') updateSession(proto.session(data));
      else if (type === 'goal') updateGoal(proto.goal(data));
      else if (type === 'map') {
        state.summary = proto.mapSummary(data);
        if (!state.map || state.map.version < state.summary.version) fetchMap();
      }
      renderSoon();
    },
    onStatus: (status) => {
      link.stream(status === 'open');
      updateLink();
      if (status === 'retrying') setReachable(false);
      // Each failed reconnection (every 2 s while the browser retries) asks whether the laptop
      // answers at all: a gateway shutting down closes the stream before it stops listening.
      else if (status === 'connecting') probeGateway();
      renderSoon();
    },
  });
  stream.start();
}

function startOutbox() {
  let store = webStorage(KEY_OUTBOX);
  if (!storage) {
    store = memoryStorage();
    notify('This browser does not let the page store data: readings are lost if the page is closed before they are sent.', true);
  }
  outbox = new Outbox({
    storage: store,
    send: async (item) => {
      try {
        const r = await new Api({ token: item.token }).request('POST', item.url, { bodyText: item.body });
        setReachable(r.status < 500);
        return r;
      } catch (error) {
        setReachable(false);  // no answer at all: say "Offline" now, not at the next heartbeat
        throw error;
      }
    },
    onChange: () => renderSoon(),
    onAck: (item, body) => {
      setReachable(true);
      if (state.noticeReadingId === item.readingId) notify(`Reading ${formatValue(item.summary.value)} reached the laptop ✓`);
      if (body.goal && item.url.includes(`/${encodeURIComponent(state.sessionId)}/`)) updateGoal(proto.goal(body.goal));
    },
    onReject: (item) => notify(`A reading was refused: ${item.lastError}`, true),
    onError: (error) => notify(`Could not store the outbox: ${error.message}`, true),
  });
  outbox.start();
}

// ---------------------------------------------------------------------------------------------
// Readings

function nextSeq() {
  const key = KEY_SEQ(state.sessionId, state.agent.agentId);
  const seq = (Number(load(key, 0)) || 0) + 1;
  save(key, seq);
  return seq;
}

function queueReading({ value, source, sensorMsg, fix, takenUnixMs }) {
  const readingId = makeReadingId(state.agent.agentId, nextSeq());
  const body = { readingId, takenUnixMs: String(takenUnixMs), fix, value, source };
  if (sensorMsg) body.sensor = sensorMsg;
  notify(state.link === 'offline'
    ? `Reading ${formatValue(value)} saved — waiting for the laptop`
    : `Reading ${formatValue(value)} saved; sending…`);
  state.noticeReadingId = readingId;
  const here = state.session?.grid ? cellOf(state.session.grid, fix) : null;
  state.lastReading = { goalSeq: state.goal?.seq ?? 0, cell: here?.inside ? { col: here.col, row: here.row } : null, readingId };
  save(KEY_LAST_READING(state.sessionId, state.agent.agentId), state.lastReading);
  outbox.add({
    readingId,
    url: sessionPath(state.sessionId, 'measurements'),
    token: state.agent.agentToken,
    body,
    summary: { value, source, takenUnixMs, latDeg: fix.latDeg, lonDeg: fix.lonDeg, sessionId: state.sessionId },
  });
}

function formatValue(v) {
  const unit = state.session?.unit ?? '';
  const digits = Math.abs(v) < 10 ? 3 : 1;
  return `${v.toFixed(digits)}${unit ? ` ${unit}` : ''}`;
}

function gate() {
  return readingGate({ session: state.session, fix: state.fix });
}

$('btn-read').addEventListener('click', async () => {
  const g = gate();
  if (!g.ok || state.busy) return;
  if (!sensor?.connected && !sensor?.device) {
    openManual();
    return;
  }
  const fix = currentFix();
  const takenUnixMs = Date.now();
  state.busy = true;
  notify('Reading the sensor…');
  render();
  try {
    const response = await sensor.read();
    const { value, sensor: sensorMsg } = measurementFromReading(response, state.session.variable);
    if (value < state.session.valueMin || value > state.session.valueMax) {
      notify(`The sensor read ${formatValue(value)}, outside this session's range ${state.session.valueMin}–${state.session.valueMax}. Check the sensor or type the value.`, true);
      return;
    }
    queueReading({ value, source: 'ble', sensorMsg, fix, takenUnixMs });
  } catch (error) {
    notify(`${error.message || adviceFor(error.code)}`, true);
  } finally {
    state.busy = false;
    render();
  }
});

let manualFix = null;
let manualTakenMs = 0;

function openManual() {
  const g = gate();
  if (!g.ok) {
    notify(g.message, true);
    return;
  }
  manualFix = currentFix();
  manualTakenMs = Date.now();
  const s = state.session;
  $('manual-label').textContent = `${s.variable || 'Value'}${s.unit ? ` (${s.unit})` : ''}, from ${s.valueMin} to ${s.valueMax}`;
  $('manual-value').value = '';
  $('manual-error').textContent = '';
  $('manual').showModal();
  $('manual-value').focus();
}

$('btn-manual').addEventListener('click', openManual);
$('manual-cancel').addEventListener('click', () => $('manual').close());
$('manual-form').addEventListener('submit', (event) => {
  event.preventDefault();
  const parsed = parseManualValue($('manual-value').value, state.session);
  if (parsed.error) {
    $('manual-error').textContent = parsed.error;
    return;
  }
  $('manual').close();
  queueReading({ value: parsed.value, source: 'manual', sensorMsg: null, fix: manualFix, takenUnixMs: manualTakenMs });
});

function setupSensorButton() {
  const button = $('btn-sensor');
  if (!bluetoothAvailable()) {
    button.disabled = true;
    button.textContent = 'No Bluetooth';
    state.sensorDetail = 'this browser has no Web Bluetooth (iOS never has): type the values';
    return;
  }
  sensor = new BleSensor({
    onStatus: (status, detail) => {
      state.sensorStatus = status;
      state.sensorDetail = detail ?? '';
      render();
    },
  });
  button.addEventListener('click', async () => {
    if (state.sensorStatus === 'connecting') return;
    try {
      await sensor.choose();
      if (state.session && !sensorMeasures(state.session.variable)) {
        notify(`The sensor does not measure '${state.session.variable}': type the values for this session.`, true);
      } else {
        notify('Sensor connected: Get Reading now reads it.');
      }
    } catch (error) {
      if (error.name === 'NotFoundError') notify('No sensor chosen.');
      else notify(`Sensor: ${error.message}`, true);
    }
  });
}

$('btn-retry').addEventListener('click', () => outbox?.retryNow());
$('btn-leave').addEventListener('click', () => {
  if (!confirm('Leave this session on this phone? Readings not yet sent are still sent.')) return;
  storage?.removeItem(KEY_AGENT(state.sessionId));
  storage?.removeItem(KEY_LAST_SESSION);
  location.hash = '';
  location.reload();
});
for (const radio of document.querySelectorAll('input[name=layer]')) {
  radio.addEventListener('change', () => { state.layer = radio.value; render(); });
}

function notify(text, isError = false) {
  state.noticeReadingId = '';
  state.notice = text;
  state.noticeIsError = isError;
  renderSoon();
}

// ---------------------------------------------------------------------------------------------
// Drawing

let arrowQueued = false;
function renderArrowSoon() {
  if (arrowQueued) return;
  arrowQueued = true;
  requestAnimationFrame(() => {
    arrowQueued = false;
    if (state.agent && !$('field').hidden) renderArrow();
  });
}

let renderQueued = false;
function renderSoon() {
  if (renderQueued) return;
  renderQueued = true;
  requestAnimationFrame(() => {
    renderQueued = false;
    render();
  });
}

function setChip(id, text, kind) {
  const el = $(id);
  el.textContent = text;
  el.className = `chip${kind ? ` ${kind}` : ''}`;
}

function cellPosition(cell) {
  return state.session?.grid ? cellCentre(state.session.grid, cell) : null;
}

/** What the headline says and where the arrow points (policy.js fieldPrompt). */
function currentPrompt() {
  const s = state.session;
  const here = state.fix && s?.grid ? cellOf(s.grid, state.fix) : null;
  return fieldPrompt({
    goal: state.goal,
    here,
    link: state.link,
    lastReading: state.lastReading,
    gate: gate(),
    geoError: state.geoError,
    hasFix: Boolean(state.fix),
    ended: state.ended,
  });
}

/** The part that follows the compass, cheap enough for every orientation event. */
function renderArrow() {
  const fix = state.fix;
  if (state.heading !== null) setChip('st-compass', `Compass ${Math.round(state.heading) % 360}°`, state.compassNote ? 'warn' : 'ok');
  else setChip('st-compass', state.compass === 'none' ? 'No compass' : 'Compass …', 'warn');

  const p = currentPrompt();
  const prompt = $('prompt');
  const kind = { go: 'go', done: 'done', ended: 'done', blocked: 'bad', saved: 'saved', 'saved-offline': 'saved' }[p.state] ?? '';
  prompt.className = `prompt${kind ? ` ${kind}` : ''}`;
  prompt.textContent = p.text;
  prompt.dataset.state = p.state;

  const targetCell = p.arrow === 'waypoint' ? state.goal.waypoint : p.arrow === 'next' ? nextRouteCell(state.goal) : null;
  const target = p.arrow === 'waypoint' && state.goal.waypointPos ? state.goal.waypointPos : targetCell ? cellPosition(targetCell) : null;
  const arrow = $('arrow');
  if (target && fix) {
    const { distanceM, bearingDeg } = distanceAndBearing(fix, target);
    const heading = state.heading;
    const angle = arrowAngleDeg(bearingDeg, heading);
    $('arrow-shape').setAttribute('transform', `rotate(${angle.toFixed(1)})`);
    arrow.removeAttribute('hidden');  // an SVG element has no .hidden property
    arrow.classList.toggle('north-up', heading === null);
    arrow.dataset.angle = angle.toFixed(1);
    arrow.dataset.bearing = bearingDeg.toFixed(1);
    arrow.dataset.distance = distanceM.toFixed(1);
    $('distance').textContent = `${distanceM < 10 ? distanceM.toFixed(1) : Math.round(distanceM)} m`;
    $('target').textContent = `to cell ${targetCell.col}, ${targetCell.row}` +
      (heading === null ? ' · no compass: the arrow is north-up' : '') +
      (state.compassNote ? ` · ${state.compassNote}` : '');
  } else {
    // No arrow at all where there is nowhere to walk: the headline says what to do.
    arrow.setAttribute('hidden', '');
    delete arrow.dataset.angle;
    delete arrow.dataset.bearing;
    delete arrow.dataset.distance;
    $('distance').textContent = '';
    $('target').textContent = p.state === 'go' && state.goal
      ? `cell ${state.goal.waypoint.col}, ${state.goal.waypoint.row}: push the sensor into the soil, then Get Reading`
      : state.compassNote;
  }
}

function renderLink() {
  const text = { live: 'Live', offline: 'Offline', connecting: 'Connecting' }[state.link];
  setChip('st-link', text, state.link === 'live' ? 'ok' : state.link === 'offline' ? 'bad' : 'warn');
}

function render() {
  if (!state.agent || $('field').hidden) return;
  const s = state.session;
  const fix = state.fix;
  const g = gate();

  // Status chips
  if (state.geoError && !fix) setChip('st-gps', 'GPS: none', 'bad');
  else if (!fix) setChip('st-gps', 'GPS …', 'warn');
  else {
    const kind = s && fix.accuracyM > s.maxGpsAccuracyM ? 'bad' : 'ok';
    setChip('st-gps', `GPS ±${Math.round(fix.accuracyM)} m`, kind);
  }
  renderLink();
  const snap = outbox.snapshot();
  const pending = snap.items.filter((i) => i.state === 'pending');
  const rejected = snap.items.filter((i) => i.state === 'rejected');
  setChip('st-outbox', `Outbox ${pending.length}${rejected.length ? ` · ${rejected.length} refused` : ''}`,
    rejected.length ? 'bad' : pending.length ? 'warn' : 'ok');
  $('offline-note').hidden = !(state.link === 'offline' && pending.length > 0);

  renderArrow();

  // Reading gate
  const readButton = $('btn-read');
  readButton.disabled = !g.ok || state.busy || state.ended;
  readButton.textContent = state.busy ? 'Reading…' : 'Get Reading';
  $('btn-manual').disabled = !g.ok || state.ended;
  // When the reason is already the headline, it is not repeated below the arrow.
  const headline = $('prompt').dataset.state;
  $('gate').textContent = g.ok || headline === 'blocked' || state.ended ? '' : (state.geoError && !fix ? state.geoError : g.message);
  $('gate').dataset.code = g.code;
  const notice = $('notice');
  notice.textContent = state.notice;
  notice.className = `notice${state.noticeIsError ? ' error' : ''}`;

  const sensorButton = $('btn-sensor');
  if (sensor) {
    sensorButton.textContent = { connected: 'Sensor ✓', connecting: 'Connecting…', error: 'Sensor !', disconnected: 'Sensor' }[state.sensorStatus] ?? 'Sensor';
    sensorButton.classList.toggle('connected', state.sensorStatus === 'connected');
  }
  $('me-sensor').textContent = state.sensorDetail || (state.sensorStatus === 'none' ? 'none' : state.sensorStatus);
  $('me-wakelock').textContent = state.wakeLockNote;

  renderMetrics(snap);
  renderOutbox(snap);
  renderMap(snap);
}

function renderMetrics(snap) {
  const sum = state.summary;
  $('m-mine').textContent = String(snap.sent.filter((x) => x.summary?.sessionId === state.sessionId).length);
  $('m-count').textContent = sum ? String(sum.measurementCount) : '–';
  $('m-version').textContent = sum ? String(sum.version) : '–';
  $('m-cells').textContent = sum ? String(sum.cellsSampled) : '–';
  const unmapped = unmappedFigure(sum);
  $('m-unmapped').textContent = unmapped.value;
  $('m-explain').textContent = unmapped.explain;
}

function describeTime(ms) {
  return new Date(ms).toLocaleTimeString([], { hour: '2-digit', minute: '2-digit', second: '2-digit' });
}

function renderOutbox(snap) {
  const list = $('outbox-list');
  list.replaceChildren();
  const pending = snap.items.filter((i) => i.state === 'pending');
  $('outbox-summary').textContent = pending.length === 0
    ? 'Every reading has reached the laptop.'
    : `${pending.length} waiting to be sent${snap.retryAtMs > Date.now() ? `; next try at ${describeTime(snap.retryAtMs)}` : ''}.`;
  $('btn-retry').hidden = pending.length === 0;
  for (const item of snap.items) {
    const li = document.createElement('li');
    li.className = item.state;
    li.dataset.readingId = item.readingId;
    const v = item.summary?.value;
    li.textContent = `${describeTime(item.summary?.takenUnixMs ?? item.addedMs)} · ${typeof v === 'number' ? formatValue(v) : ''} · ${item.summary?.source ?? ''}`;
    if (item.state === 'rejected') {
      const why = document.createElement('div');
      why.textContent = `Refused (${item.lastStatus}): ${item.lastError}`;
      const dismiss = document.createElement('button');
      dismiss.className = 'small-button';
      dismiss.type = 'button';
      dismiss.textContent = 'Dismiss';
      dismiss.addEventListener('click', () => outbox.dismiss(item.readingId));
      li.append(why, dismiss);
    } else if (item.attempts > 0) {
      const why = document.createElement('div');
      why.className = 'small';
      why.textContent = `${item.attempts} tries; last: ${item.lastError}`;
      li.append(why);
    }
    list.append(li);
  }
  for (const sent of snap.sent.slice(0, 10)) {
    const li = document.createElement('li');
    li.className = 'sent';
    const v = sent.summary?.value;
    li.textContent = `${describeTime(sent.summary?.takenUnixMs ?? sent.ackMs)} · ${typeof v === 'number' ? formatValue(v) : ''} · sent ✓`;
    list.append(li);
  }
}

function renderMap(snap) {
  const s = state.session;
  const canvas = $('map');
  if (!s?.grid) {
    $('map-caption').textContent = 'The map appears once the field is placed.';
    return;
  }
  const grid = s.grid;
  const toM = (p) => gridMetres(grid, p);
  const ids = state.agents.map((a) => a.agentId);
  const agents = state.agents.filter((a) => a.fix && a.agentId !== state.agent.agentId).map((a) => ({
    ...toM(a.fix), label: a.displayName, colour: agentColour(a.agentId, ids), self: false, gone: !a.active,
  }));
  if (state.fix) agents.push({ ...toM(state.fix), label: 'me', colour: agentColour(state.agent.agentId, ids), self: true });
  // Others' next cells; people who are gone get no goals and show none.
  const goals = state.agents.filter((a) => a.goal && a.active && !a.goal.finished && a.agentId !== state.agent.agentId)
    .map((a) => ({ colour: agentColour(a.agentId, ids), waypoint: a.goal.waypoint }));
  if (state.goal && !state.goal.finished && !state.ended) {
    goals.push({ colour: '#d62020', waypoint: state.goal.waypoint, goal: state.goal.goal, route: [state.goal.waypoint, ...state.goal.route], selected: true });
  }
  const mine = [...snap.sent.map((x) => x.summary), ...snap.items.map((x) => x.summary)]
    .filter((x) => x && x.sessionId === state.sessionId && typeof x.latDeg === 'number').map(toM);
  drawField(canvas.getContext('2d'), {
    grid,
    map: state.map,
    layer: state.layer,
    minSpan: minEstimateSpan(s),
    obstacles: s.obstacles,
    track: state.track.map(toM),
    readings: mine,
    agents,
    goals,
  });
  canvas.dataset.mapVersion = String(state.map?.version ?? 0);
  $('legend-bar').style.background = legendGradient(state.layer);
  const legend = legendLabels(state.map, state.layer, minEstimateSpan(s), s.variable, s.unit);
  $('legend-lo').textContent = legend.lo;
  $('legend-hi').textContent = legend.hi;
  $('map-caption').textContent = legend.caption;
}

boot();

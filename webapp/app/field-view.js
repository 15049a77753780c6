// @ts-check
// The field screen: the status chips, the headline and the arrow, the reading buttons, the
// notice and the "me" panel, redrawn from the store's state (once per animation frame however
// many transitions there were; the arrow alone on each compass event). The outbox list and the
// map are drawn by outbox-view.js and map-panel.js.

import { distanceAndBearing, arrowAngleDeg, cellCentre } from '../lib/geo.js';
import { fieldPrompt } from '../lib/policy.js';
import { unmappedFigure } from '../lib/progress.js';
import { gateOf, hereCell } from '../lib/phone-state.js';
import { compassText } from '../lib/compass.js';
import { offlineWalk } from '../lib/walk-offline.js';
import { formatCount, formatMetres } from '../lib/walk-text.js';
import { renderOutbox } from './outbox-view.js';
import { renderMap } from './map-panel.js';

const $ = (id) => document.getElementById(id);

function setChip(id, text, kind) {
  const el = $(id);
  el.textContent = text;
  el.className = `chip${kind ? ` ${kind}` : ''}`;
}

// Offline, where the arrow leads (walk-offline.js) and how many readings wait. It depends on the
// outbox, the goal, the people and the fix, never on the heading: it is worked out on each full
// render (every change but a compass event, and every change of the outbox), and the arrow's
// renders on compass events use the last one.
let walk = { target: null, waiting: 0 };

function updateWalk(s, snap) {
  walk =
    s.link === 'offline' && !s.ended
      ? offlineWalk(s, snap)
      : { target: null, waiting: snap.items.filter((i) => i.state === 'pending').length };
}

/** What the headline says and where the arrow points (policy.js fieldPrompt). */
function currentPrompt(s) {
  return fieldPrompt({
    waiting: walk.waiting,
    walk: walk.target?.cell ?? null,
    goal: s.goal,
    here: hereCell(s),
    link: s.link,
    lastReading: s.lastReading,
    gate: gateOf(s),
    geoError: s.geoError,
    hasFix: Boolean(s.fix),
    ended: s.ended,
  });
}

/** The part that follows the compass, cheap enough for every orientation event; → the prompt. */
function renderArrow(s) {
  const fix = s.fix;
  if (s.heading !== null)
    setChip(
      'st-compass',
      `Compass ${formatCount(Math.round(s.heading) % 360)}°`,
      s.compassNote ? 'warn' : 'ok',
    );
  else setChip('st-compass', s.compass === 'waiting' ? 'Compass …' : 'No compass', 'warn');

  const p = currentPrompt(s);
  const prompt = $('prompt');
  const kind =
    {
      go: 'go',
      done: 'done',
      ended: 'done',
      blocked: 'bad',
      saved: 'saved',
      'saved-offline': 'saved',
    }[p.state] ?? '';
  prompt.className = `prompt${kind ? ` ${kind}` : ''}`;
  prompt.textContent = p.text;
  prompt.dataset.state = p.state;

  const targetCell =
    p.arrow === 'waypoint' ? s.goal.waypoint : p.arrow === 'walk' ? p.target : null;
  const compassLine = compassText({ heading: s.heading, compass: s.compass, note: s.compassNote });
  const target =
    p.arrow === 'waypoint' && s.goal.waypointPos
      ? s.goal.waypointPos
      : targetCell && s.session?.grid
        ? cellCentre(s.session.grid, targetCell)
        : null;
  const arrow = $('arrow');
  if (target && fix) {
    const { distanceM, bearingDeg } = distanceAndBearing(fix, target);
    const heading = s.heading;
    const angle = arrowAngleDeg(bearingDeg, heading);
    $('arrow-shape').setAttribute('transform', `rotate(${angle.toFixed(1)})`);
    arrow.removeAttribute('hidden'); // an SVG element has no .hidden property
    arrow.classList.toggle('north-up', heading === null);
    arrow.dataset.angle = angle.toFixed(1);
    arrow.dataset.bearing = bearingDeg.toFixed(1);
    arrow.dataset.distance = distanceM.toFixed(1);
    arrow.dataset.col = String(targetCell.col);
    arrow.dataset.row = String(targetCell.row);
    $('distance').textContent = formatMetres(distanceM);
    $('target').textContent =
      `to cell ${targetCell.col}, ${targetCell.row}${compassLine ? ` · ${compassLine}` : ''}`;
  } else {
    // No arrow at all where there is nowhere to walk: the headline says what to do.
    arrow.setAttribute('hidden', '');
    delete arrow.dataset.angle;
    delete arrow.dataset.bearing;
    delete arrow.dataset.distance;
    delete arrow.dataset.col;
    delete arrow.dataset.row;
    $('distance').textContent = '';
    const there = p.state === 'go' ? (p.target ?? s.goal?.waypoint) : null;
    $('target').textContent = there
      ? `cell ${there.col}, ${there.row}: push the sensor into the soil, then Get Reading`
      : s.compass === 'refused' && s.heading === null
        ? compassLine
        : s.compassNote;
  }
  return p;
}

function renderMetrics(s, snap) {
  const sum = s.summary;
  $('m-mine').textContent = formatCount(
    snap.sent.filter((x) => x.summary?.sessionId === s.sessionId).length,
  );
  $('m-count').textContent = sum ? formatCount(sum.measurementCount) : '–';
  $('m-version').textContent = sum ? formatCount(sum.version) : '–';
  $('m-cells').textContent = sum ? formatCount(sum.cellsSampled) : '–';
  const unmapped = unmappedFigure(sum);
  $('m-unmapped').textContent = unmapped.value;
  $('m-explain').textContent = unmapped.explain;
}

function render(s, outbox, hasSensor) {
  const fix = s.fix;
  const g = gateOf(s);

  if (s.geoError && !fix) setChip('st-gps', 'GPS: none', 'bad');
  else if (!fix) setChip('st-gps', 'GPS …', 'warn');
  else
    setChip(
      'st-gps',
      `GPS ±${formatCount(Math.round(fix.accuracyM))} m`,
      s.session && fix.accuracyM > s.session.maxGpsAccuracyM ? 'bad' : 'ok',
    );
  setChip(
    'st-link',
    { live: 'Live', offline: 'Offline', connecting: 'Connecting' }[s.link],
    s.link === 'live' ? 'ok' : s.link === 'offline' ? 'bad' : 'warn',
  );
  const snap = outbox.snapshot();
  const pending = snap.items.filter((i) => i.state === 'pending');
  const rejected = snap.items.filter((i) => i.state === 'rejected');
  setChip(
    'st-outbox',
    `Outbox ${formatCount(pending.length)}${rejected.length ? ` · ${formatCount(rejected.length)} refused` : ''}`,
    rejected.length ? 'bad' : pending.length ? 'warn' : 'ok',
  );
  $('offline-note').hidden = !(s.link === 'offline' && pending.length > 0);

  updateWalk(s, snap);
  const shown = renderArrow(s);

  const readButton = /** @type {HTMLButtonElement} */ ($('btn-read'));
  readButton.disabled = !g.ok || s.busy || s.ended;
  readButton.textContent = s.busy ? 'Reading…' : 'Get Reading';
  /** @type {HTMLButtonElement} */ ($('btn-manual')).disabled = !g.ok || s.ended;
  // When the reason is already the headline, it is not repeated below the arrow.
  const headline = $('prompt').dataset.state;
  $('gate').textContent =
    g.ok || headline === 'blocked' || s.ended ? '' : s.geoError && !fix ? s.geoError : g.message;
  $('gate').dataset.code = g.code;
  const notice = $('notice');
  notice.textContent = s.notice;
  notice.className = `notice${s.noticeIsError ? ' error' : ''}`;

  const sensorButton = $('btn-sensor');
  if (hasSensor) {
    sensorButton.textContent =
      {
        connected: 'Sensor ✓',
        connecting: 'Connecting…',
        error: 'Sensor !',
        disconnected: 'Sensor',
        forgotten: 'Reconnect',
      }[s.sensorStatus] ?? 'Sensor';
    sensorButton.classList.toggle('connected', s.sensorStatus === 'connected');
  }
  $('me-sensor').textContent =
    s.sensorDetail || (s.sensorStatus === 'none' ? 'none' : s.sensorStatus);
  $('me-wakelock').textContent = s.wakeLockNote;

  renderMetrics(s, snap);
  renderOutbox(s, snap, outbox);
  renderMap(s, snap, shown.target ?? null);
}

/**
 * Draws the field screen whenever the store changes or the outbox says so; returns
 * `renderSoon` for the outbox's onChange.
 */
export function startFieldView(store, { outbox, hasSensor }) {
  const visible = () => store.state.agent && !$('field').hidden;
  let queued = false;
  let arrowQueued = false;
  const renderSoon = () => {
    if (queued) return;
    queued = true;
    requestAnimationFrame(() => {
      queued = false;
      if (visible()) render(store.state, outbox, hasSensor);
    });
  };
  const renderArrowSoon = () => {
    if (arrowQueued || queued) return;
    arrowQueued = true;
    requestAnimationFrame(() => {
      arrowQueued = false;
      if (visible()) renderArrow(store.state);
    });
  };
  store.subscribe((s, prev, transition) => {
    if (transition === 'headingChanged') renderArrowSoon();
    else renderSoon();
  });
  /** @type {NodeListOf<HTMLInputElement>} */
  const layers = document.querySelectorAll('input[name=layer]');
  for (const radio of layers) {
    radio.addEventListener('change', () => store.layerChosen(radio.value));
  }
  renderSoon();
  return renderSoon;
}

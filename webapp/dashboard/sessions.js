// The session list (the header's choice: active sessions first, then the newest ended ones),
// the admin token box and the form that creates a session, with the grid a field file will
// give and the strategies the gateway offers. Opening one to follow it live is live.js's
// `open`, passed in; a key typed in the box goes to `useKey` (dashboard.js), which reconnects
// everything with it.

import { Api } from '../lib/api.js';
import * as proto from '../lib/proto.js';
import { buildCreateSessionRequest, VARIABLES, isStartRule } from '../lib/validate.js';
import { formatCount, formatDateTime } from '../lib/format.js';
import { isKeyRefused } from '../lib/dashboard-key.js';
import { sessionGroups, sessionToOpen, sessionOptionText } from '../lib/dashboard-sessions.js';
import { fieldGridPreview } from '../lib/dashboard-field.js';
import { STRATEGIES_PATH, parseStrategyList, strategyNames, strategyOptions } from '../lib/dashboard-strategies.js';

const $ = (id) => document.getElementById(id);
export const KEY_ADMIN = 'bionic.dashboard.adminToken';

export function startSessions(store, { open, useKey }) {
  const adminApi = () => new Api({ token: store.state.adminToken });
  const form = $('create');
  let listShown = '';
  let strategies = null;  // the parsed GET /api/v1/strategies, once it answered
  let loadingStrategies = false;

  /**
   * The strategy list, fetched until it once arrives (at start, and again when the form is
   * shown after a failure). Without it the select keeps its one empty option: the gateway then
   * chooses, and checks any name, so a failure here needs no message of its own.
   */
  async function loadStrategies() {
    if (strategies || loadingStrategies) return;
    loadingStrategies = true;
    try {
      strategies = parseStrategyList(await new Api().get(STRATEGIES_PATH));
    } catch {
      strategies = null;
    } finally {
      loadingStrategies = false;
    }
    showStrategies();
  }

  function showStrategies() {
    const select = form.elements.strategy;
    const options = strategyOptions(strategies, { current: select.value });
    select.replaceChildren(...options.map(({ value, text, selected }) =>
      Object.assign(document.createElement('option'), { value, textContent: text })));
    select.value = options.find((o) => o.selected)?.value ?? '';
  }

  async function loadSessions() {
    const r = await adminApi().request('GET', '/api/v1/sessions').catch(() => null);
    if (!r) {
      $('sessions-error').textContent = 'The gateway does not answer.';
      return;
    }
    if (r.status === 401 || r.status === 403) {
      $('admin-box').hidden = false;
      // A key the restarted gateway does not know has its own banner, which says what to do.
      if (isKeyRefused(r.status, r.body)) store.laptopKeyRefused();
      $('sessions-error').textContent = store.state.keyRefused ? '' : (r.body.error ?? 'Not allowed.');
      return;
    }
    $('sessions-error').textContent = r.status === 200 ? '' : (r.body.error ?? `HTTP ${r.status}`);
    if (r.status !== 200) return;
    store.sessionsListed((r.body.sessions ?? []).map(proto.session));
    showList();
    const { sessions, sessionId } = store.state;
    const wanted = new URLSearchParams(location.hash.slice(1)).get('session') ?? '';
    const pick = sessionId && sessions.some((s) => s.sessionId === sessionId) ? sessionId : sessionToOpen(sessions, wanted);
    if (pick) {
      $('session-select').value = pick;
      if (pick !== sessionId) open(pick);
    } else if (sessions.length === 0 && store.createOffered()) {
      // Only once: the list is refreshed every few seconds and must not steal the focus.
      showCreate(true);
    }
  }

  /** The header's list, rebuilt only when it changed (it is fetched every few seconds). */
  function showList() {
    const { sessions, sessionId } = store.state;
    const groups = sessionGroups(sessions, { keep: sessionId });
    const option = (s) => Object.assign(document.createElement('option'), { value: s.sessionId, textContent: sessionOptionText(s) });
    const parts = [];
    if (groups.active.length) parts.push(['Active', groups.active.map(option)]);
    if (groups.ended.length) {
      const more = groups.hidden
        ? [Object.assign(document.createElement('option'), { disabled: true, textContent: `${groups.hidden} older: see Ended sessions below` })]
        : [];
      parts.push(['Ended', [...groups.ended.map(option), ...more]]);
    }
    const key = parts.map(([label, options]) => `${label}:${options.map((o) => `${o.value}=${o.textContent}`).join('|')}`).join('/');
    const select = $('session-select');
    if (key !== listShown) {
      listShown = key;
      select.replaceChildren(...parts.map(([label, options]) => {
        const group = document.createElement('optgroup');
        group.label = label;
        group.append(...options);
        return group;
      }));
    }
    if (sessionId) select.value = sessionId;
  }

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
    // A shape gives the grid's size; only the cell size is asked. The boxes then show the size
    // the file gives, and what was typed in them comes back when the shape is not used.
    for (const name of ['widthCells', 'heightCells']) {
      const input = form.elements[name];
      if (placement === 'shape' && !input.disabled) input.dataset.typed = input.value;
      if (placement !== 'shape' && input.disabled && input.dataset.typed !== undefined) input.value = input.dataset.typed;
      input.disabled = placement === 'shape';
    }
    showFieldPreview();
  }

  /** The grid the chosen field file gives with the cell size typed (the gateway's rule). */
  function showFieldPreview() {
    if (form.elements.placement.value !== 'shape') return;
    const text = store.state.fieldText;
    const cell = Number(String(form.elements.cellSizeM.value).trim().replace(',', '.'));
    const name = $('field-file').files[0]?.name ?? 'The file';
    const preview = fieldGridPreview(text, cell);
    form.elements.widthCells.value = preview.error ? '' : String(preview.widthCells);
    form.elements.heightCells.value = preview.error ? '' : String(preview.heightCells);
    $('field-summary').textContent = !text ? 'Choose a GeoJSON or KML file.'
      : preview.error ? `${name}: no size shown (${preview.error}); the gateway checks the file when you create the session.`
        : `${name}: the boundary spans ${formatCount(Math.round(preview.eastM))} m × ${formatCount(Math.round(preview.northM))} m, so ${preview.widthCells} × ${preview.heightCells} cells of ${formatCount(cell)} m. The gateway checks the polygons when you create the session.`;
  }

  // The number of people is asked only for a start rule, which lays out spots for them.
  function applyStart() {
    const rule = isStartRule(form.elements.start.value);
    $('start-team-label').hidden = !rule;
    form.elements.startTeamSize.disabled = !rule;
  }

  function showCreate(visible) {
    form.hidden = !visible;
    if (visible) {
      if (!form.elements.name.value) form.elements.name.value = `Session ${formatDateTime(Date.now())}`;
      if (!form.elements.unit.value) applyVariableDefaults();
      applyPlacement();
      applyStart();
      loadStrategies();
      form.elements.name.focus();
    }
  }

  $('session-select').addEventListener('change', (e) => open(e.target.value));
  $('btn-new').addEventListener('click', () => showCreate(true));
  $('btn-cancel').addEventListener('click', () => showCreate(false));
  $('btn-admin').addEventListener('click', () => useKey($('admin-token').value));
  $('field-file').addEventListener('change', async () => {
    const file = $('field-file').files[0];
    store.fieldFileRead(file ? await file.text() : '');
    showFieldPreview();
  });
  form.elements.cellSizeM.addEventListener('input', showFieldPreview);
  form.elements.variable.addEventListener('change', applyVariableDefaults);
  form.elements.start.addEventListener('change', applyStart);
  for (const r of form.querySelectorAll('input[name=placement]')) r.addEventListener('change', applyPlacement);
  loadStrategies();

  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    const values = Object.fromEntries(new FormData(form).entries());
    if (values.variable === 'custom') values.variable = values.customVariable ?? '';
    values.fieldGeojson = store.state.fieldText;
    const { request, errors } = buildCreateSessionRequest(values, { strategies: strategyNames(strategies) });
    for (const input of form.querySelectorAll('input, select')) input.classList.toggle('invalid', Boolean(errors[input.name]));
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
      store.sessionCreated(s.sessionId, r.joinToken);
      showCreate(false);
      form.elements.name.value = '';
      await open(s.sessionId, { joinUrl: r.joinUrl, joinToken: r.joinToken });
      await loadSessions();
    } catch (error) {
      $('create-error').textContent = error.status ? `The gateway refused: ${error.message}` : 'The gateway does not answer.';
    } finally {
      $('btn-create').disabled = false;
    }
  });

  return { loadSessions };
}

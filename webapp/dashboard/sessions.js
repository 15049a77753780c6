// @ts-check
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
import {
  STRATEGIES_PATH,
  parseStrategyList,
  strategyNames,
  strategyOptions,
} from '../lib/dashboard-strategies.js';

const $ = (id) => document.getElementById(id);
/** An input of the page (index.html has one with this id). @param {string} id */
const inputById = (id) => /** @type {HTMLInputElement} */ ($(id));
export const KEY_ADMIN = 'bionic.dashboard.adminToken';

/**
 * The create form's controls by name (index.html).
 * @typedef {object} CreateControls
 * @property {HTMLInputElement} name
 * @property {HTMLSelectElement} variable
 * @property {HTMLInputElement} customVariable
 * @property {HTMLInputElement} unit
 * @property {HTMLInputElement} valueMin
 * @property {HTMLInputElement} valueMax
 * @property {HTMLInputElement} cellSizeM
 * @property {HTMLInputElement} widthCells
 * @property {HTMLInputElement} heightCells
 * @property {HTMLSelectElement} strategy
 * @property {HTMLSelectElement} start
 * @property {HTMLInputElement} startTeamSize
 * @property {RadioNodeList} placement
 */

/** @typedef {HTMLFormElement & {elements: HTMLFormControlsCollection & CreateControls}} CreateForm */

/**
 * The session list in the header and the create form. `open(sessionId, created?)` follows a
 * session (live.js); `useKey(key)` takes a key typed in the admin box (dashboard.js).
 * @param {import('../lib/dashboard-state.js').DashboardStore} store
 * @param {{open: (sessionId: string, created?: {joinUrl: string, joinToken: string}) => unknown,
 *   useKey: (key: string) => void}} o
 */
export function startSessions(store, { open, useKey }) {
  const adminApi = () => new Api({ token: store.state.adminToken });
  const select = /** @type {HTMLSelectElement} */ ($('session-select'));
  let listShown = '';
  const create = startCreate(store, { open, loadSessions: () => loadSessions() });

  async function loadSessions() {
    const api = adminApi();
    const r = await api.request('GET', '/api/v1/sessions').catch(() => null);
    if (!r) {
      $('sessions-error').textContent = 'The gateway does not answer.';
      return;
    }
    if (r.status === 401 || r.status === 403) {
      $('admin-box').hidden = false;
      // A key the restarted gateway does not know has its own banner, which says what to do.
      if (isKeyRefused(r.status, r.body)) store.laptopKeyRefused(api.token);
      $('sessions-error').textContent = store.state.keyRefused
        ? ''
        : (r.body.error ?? 'Not allowed.');
      return;
    }
    $('sessions-error').textContent = r.status === 200 ? '' : (r.body.error ?? `HTTP ${r.status}`);
    if (r.status !== 200) return;
    store.sessionsListed((r.body.sessions ?? []).map(proto.session));
    showList();
    const { sessions, sessionId } = store.state;
    const wanted = new URLSearchParams(location.hash.slice(1)).get('session') ?? '';
    const pick =
      sessionId && sessions.some((s) => s.sessionId === sessionId)
        ? sessionId
        : sessionToOpen(sessions, wanted);
    if (pick) {
      select.value = pick;
      if (pick !== sessionId) open(pick);
    } else if (sessions.length === 0 && store.createOffered()) {
      // Only once: the list is refreshed every few seconds and must not steal the focus.
      create.show(true);
    }
  }

  /** The header's list, rebuilt only when it changed (it is fetched every few seconds). */
  function showList() {
    const { sessions, sessionId } = store.state;
    const groups = sessionGroups(sessions, { keep: sessionId });
    const option = (s) =>
      Object.assign(document.createElement('option'), {
        value: s.sessionId,
        textContent: sessionOptionText(s),
      });
    /** @type {Array<[string, HTMLOptionElement[]]>} */
    const parts = [];
    if (groups.active.length) parts.push(['Active', groups.active.map(option)]);
    if (groups.ended.length) {
      const more = groups.hidden
        ? [
            Object.assign(document.createElement('option'), {
              disabled: true,
              textContent: `${groups.hidden} older: see Ended sessions below`,
            }),
          ]
        : [];
      parts.push(['Ended', [...groups.ended.map(option), ...more]]);
    }
    const key = parts
      .map(
        ([label, options]) =>
          `${label}:${options.map((o) => `${o.value}=${o.textContent}`).join('|')}`,
      )
      .join('/');
    if (key !== listShown) {
      listShown = key;
      select.replaceChildren(
        ...parts.map(([label, options]) => {
          const group = document.createElement('optgroup');
          group.label = label;
          group.append(...options);
          return group;
        }),
      );
    }
    if (sessionId) select.value = sessionId;
  }

  select.addEventListener('change', () => open(select.value));
  $('btn-admin').addEventListener('click', () => useKey(inputById('admin-token').value));
  return { loadSessions };
}

/**
 * The form that creates a session: shown by New session… (and once for an empty list), its
 * boxes following the variable, the placement and the start rule chosen, and its submission.
 * → {show(visible)}.
 * @param {import('../lib/dashboard-state.js').DashboardStore} store
 * @param {{open: (sessionId: string, created?: {joinUrl: string, joinToken: string}) => unknown,
 *   loadSessions: () => Promise<void>}} o
 */
function startCreate(store, { open, loadSessions }) {
  const form = /** @type {CreateForm} */ ($('create'));
  const strategies = strategyLoader(form);

  /** @param {boolean} visible */
  function show(visible) {
    form.hidden = !visible;
    if (visible) {
      if (!form.elements.name.value)
        form.elements.name.value = `Session ${formatDateTime(Date.now())}`;
      if (!form.elements.unit.value) applyVariableDefaults(form);
      applyPlacement(form, store);
      applyStart(form);
      strategies.load();
      form.elements.name.focus();
    }
  }

  $('btn-new').addEventListener('click', () => show(true));
  $('btn-cancel').addEventListener('click', () => show(false));
  $('field-file').addEventListener('change', async () => {
    const file = inputById('field-file').files[0];
    store.fieldFileRead(file ? await file.text() : '');
    showFieldPreview(form, store);
  });
  form.elements.cellSizeM.addEventListener('input', () => showFieldPreview(form, store));
  form.elements.variable.addEventListener('change', () => applyVariableDefaults(form));
  form.elements.start.addEventListener('change', () => applyStart(form));
  for (const r of form.querySelectorAll('input[name=placement]'))
    r.addEventListener('change', () => applyPlacement(form, store));
  strategies.load();
  form.addEventListener('submit', (event) => {
    event.preventDefault();
    return submitCreate(store, form, { open, loadSessions, show, strategyNames: strategies.names });
  });
  return { show };
}

/**
 * The strategy list, fetched until it once arrives (at start, and again when the form is
 * shown after a failure). Without it the select keeps its one empty option: the gateway then
 * chooses, and checks any name, so a failure here needs no message of its own.
 * → {load(), names()}: names() are those of the list, as validate.js checks them.
 * @param {CreateForm} form
 */
function strategyLoader(form) {
  /**
   * The parsed GET /api/v1/strategies, once it answered.
   * @type {ReturnType<typeof parseStrategyList> | null}
   */
  let strategies = null;
  let loading = false;

  async function load() {
    if (strategies || loading) return;
    loading = true;
    try {
      strategies = parseStrategyList(await new Api().get(STRATEGIES_PATH));
    } catch {
      strategies = null;
    } finally {
      loading = false;
    }
    const select = form.elements.strategy;
    const options = strategyOptions(strategies, { current: select.value });
    select.replaceChildren(
      ...options.map(({ value, text }) =>
        Object.assign(document.createElement('option'), { value, textContent: text }),
      ),
    );
    select.value = options.find((o) => o.selected)?.value ?? '';
  }

  return { load, names: () => strategyNames(strategies) };
}

/** @param {CreateForm} form */
function applyVariableDefaults(form) {
  const v = form.elements.variable.value;
  $('custom-variable-label').hidden = v !== 'custom';
  const d = VARIABLES[v];
  if (d) {
    form.elements.unit.value = d.unit;
    form.elements.valueMin.value = String(d.valueMin);
    form.elements.valueMax.value = String(d.valueMax);
  }
}

/**
 * @param {CreateForm} form
 * @param {import('../lib/dashboard-state.js').DashboardStore} store
 */
function applyPlacement(form, store) {
  const placement = form.elements.placement.value;
  for (const input of $('origin-fields').querySelectorAll('input'))
    input.disabled = placement !== 'fixed';
  inputById('field-file').disabled = placement !== 'shape';
  // A shape gives the grid's size; only the cell size is asked. The boxes then show the size
  // the file gives, and what was typed in them comes back when the shape is not used.
  for (const name of /** @type {const} */ (['widthCells', 'heightCells'])) {
    const input = form.elements[name];
    if (placement === 'shape' && !input.disabled) input.dataset.typed = input.value;
    if (placement !== 'shape' && input.disabled && input.dataset.typed !== undefined)
      input.value = input.dataset.typed;
    input.disabled = placement === 'shape';
  }
  showFieldPreview(form, store);
}

/**
 * The grid the chosen field file gives with the cell size typed (the gateway's rule).
 * @param {CreateForm} form
 * @param {import('../lib/dashboard-state.js').DashboardStore} store
 */
function showFieldPreview(form, store) {
  if (form.elements.placement.value !== 'shape') return;
  const text = store.state.fieldText;
  const cell = Number(String(form.elements.cellSizeM.value).trim().replace(',', '.'));
  const name = inputById('field-file').files[0]?.name ?? 'The file';
  const preview = fieldGridPreview(text, cell);
  form.elements.widthCells.value = preview.error ? '' : String(preview.widthCells);
  form.elements.heightCells.value = preview.error ? '' : String(preview.heightCells);
  $('field-summary').textContent = !text
    ? 'Choose a GeoJSON or KML file.'
    : preview.error
      ? `${name}: no size shown (${preview.error}); the gateway checks the file when you create the session.`
      : `${name}: the boundary spans ${formatCount(Math.round(preview.eastM))} m × ${formatCount(Math.round(preview.northM))} m, so ${preview.widthCells} × ${preview.heightCells} cells of ${formatCount(cell)} m. The gateway checks the polygons when you create the session.`;
}

/**
 * The number of people is asked only for a start rule, which lays out spots for them.
 * @param {CreateForm} form
 */
function applyStart(form) {
  const rule = isStartRule(form.elements.start.value);
  $('start-team-label').hidden = !rule;
  form.elements.startTeamSize.disabled = !rule;
}

/**
 * The form submitted: checked here first (each box at fault marked), then POST /sessions, and
 * the new session followed.
 * @param {import('../lib/dashboard-state.js').DashboardStore} store
 * @param {CreateForm} form
 * @param {{open: (sessionId: string, created?: {joinUrl: string, joinToken: string}) => unknown,
 *   loadSessions: () => Promise<void>, show: (visible: boolean) => void,
 *   strategyNames: () => string[]}} o
 */
async function submitCreate(store, form, { open, loadSessions, show, strategyNames }) {
  const values = Object.fromEntries(new FormData(form).entries());
  if (values.variable === 'custom') values.variable = values.customVariable ?? '';
  values.fieldGeojson = store.state.fieldText;
  const { request, errors } = buildCreateSessionRequest(values, { strategies: strategyNames() });
  /** @type {NodeListOf<HTMLInputElement | HTMLSelectElement>} */
  const boxes = form.querySelectorAll('input, select');
  for (const input of boxes) input.classList.toggle('invalid', Boolean(errors[input.name]));
  if (errors.variable) form.elements.customVariable?.classList.add('invalid');
  $('field-file').classList.toggle('invalid', Boolean(errors.fieldFile));
  if (!request) {
    $('create-error').textContent = Object.values(errors).join(' ');
    return;
  }
  const button = /** @type {HTMLButtonElement} */ ($('btn-create'));
  $('create-error').textContent = '';
  button.disabled = true;
  try {
    const r = await new Api({ token: store.state.adminToken }).post('/api/v1/sessions', request);
    const s = proto.session(r.session);
    store.sessionCreated(s.sessionId, r.joinToken);
    show(false);
    form.elements.name.value = '';
    await open(s.sessionId, { joinUrl: r.joinUrl, joinToken: r.joinToken });
    await loadSessions();
  } catch (error) {
    $('create-error').textContent = error.status
      ? `The gateway refused: ${error.message}`
      : 'The gateway does not answer.';
  } finally {
    button.disabled = false;
  }
}

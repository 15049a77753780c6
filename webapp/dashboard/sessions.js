// The session list, the admin token box and the form that creates a session. Opening one to
// follow it live is live.js's `open`, passed in.

import { Api } from '../lib/api.js';
import * as proto from '../lib/proto.js';
import { buildCreateSessionRequest, VARIABLES, isStartRule } from '../lib/validate.js';
import { startRuleText } from '../lib/dashboard-state.js';
import { formatDateTime } from '../lib/format.js';

const $ = (id) => document.getElementById(id);
export const KEY_ADMIN = 'bionic.dashboard.adminToken';

export function startSessions(store, { open }) {
  const adminApi = () => new Api({ token: store.state.adminToken });
  const form = $('create');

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
    store.sessionsListed((r.body.sessions ?? []).map(proto.session));
    const { sessions, sessionId } = store.state;
    const select = $('session-select');
    select.replaceChildren(...sessions.map((s) => {
      const o = document.createElement('option');
      o.value = s.sessionId;
      o.textContent = `${s.name || s.sessionId} · ${s.readings} readings · ${formatDateTime(s.createdUnixMs)}${s.start ? ` · ${startRuleText(s)}` : ''}${s.endedUnixMs ? ' · ended' : ''}`;
      return o;
    }));
    const wanted = new URLSearchParams(location.hash.slice(1)).get('session');
    const pick = sessionId || wanted || sessions[0]?.sessionId || '';
    if (pick && sessions.some((s) => s.sessionId === pick)) {
      select.value = pick;
      if (pick !== sessionId) open(pick);
    } else if (sessions.length === 0 && store.createOffered()) {
      // Only once: the list is refreshed every few seconds and must not steal the focus.
      showCreate(true);
    }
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
    // A shape gives the grid's size; only the cell size is asked.
    form.elements.widthCells.disabled = placement === 'shape';
    form.elements.heightCells.disabled = placement === 'shape';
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
      form.elements.name.focus();
    }
  }

  $('session-select').addEventListener('change', (e) => open(e.target.value));
  $('btn-new').addEventListener('click', () => showCreate(true));
  $('btn-cancel').addEventListener('click', () => showCreate(false));
  $('btn-admin').addEventListener('click', () => {
    store.adminTokenSet($('admin-token').value);
    sessionStorage.setItem(KEY_ADMIN, store.state.adminToken);
    $('admin-box').hidden = true;
    loadSessions();
  });
  $('field-file').addEventListener('change', async () => {
    const file = $('field-file').files[0];
    store.fieldFileRead(file ? await file.text() : '');
    $('field-summary').textContent = file
      ? `${file.name}: ${Math.round(file.size / 102.4) / 10} KB. The gateway checks the polygons when you create the session.`
      : 'Choose a GeoJSON or KML file.';
  });
  form.elements.variable.addEventListener('change', applyVariableDefaults);
  form.elements.start.addEventListener('change', applyStart);
  for (const r of form.querySelectorAll('input[name=placement]')) r.addEventListener('change', applyPlacement);

  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    const values = Object.fromEntries(new FormData(form).entries());
    if (values.variable === 'custom') values.variable = values.customVariable ?? '';
    values.fieldGeojson = store.state.fieldText;
    const { request, errors } = buildCreateSessionRequest(values);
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

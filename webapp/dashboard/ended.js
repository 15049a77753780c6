// @ts-check
// The ended sessions, in their own card under the session panel: name (a click follows it, to
// see its last map), when it was created and ended, its readings, its exports, and Delete…,
// which asks once more in place before DELETE …?confirm=<id>. Drawn from the store's state;
// the list is reloaded after each delete.

import {
  sessionGroups,
  endedRow,
  exportLinks,
  deletePath,
  deleteQuestion,
  deleteOutcome,
} from '../lib/dashboard-sessions.js';

const $ = (id) => document.getElementById(id);
/** The ended sessions' table body (index.html). */
const endedBody = () => /** @type {HTMLTableElement} */ ($('ended-list')).tBodies[0];

function cell(...content) {
  const td = document.createElement('td');
  td.append(...content);
  return td;
}

/**
 * The button of this action in a row or the table body, or null (also without `within`).
 * @param {ParentNode | undefined} within
 * @param {string} action
 * @returns {HTMLButtonElement | null}
 */
function buttonOf(within, action) {
  return within?.querySelector(`button[data-action="${action}"]`) ?? null;
}

function button(text, action, className = '') {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = text;
  b.dataset.action = action;
  if (className) b.className = className;
  return b;
}

function rows(st, s) {
  const r = endedRow(s);
  const tr = document.createElement('tr');
  tr.dataset.sessionId = s.sessionId;
  if (s.sessionId === st.sessionId) tr.className = 'selected';
  const name = button(r.name, 'open', 'linkish');
  name.title = 'Show this session';
  const exports = exportLinks(s, st.adminToken).map((l) => {
    const a = document.createElement('a');
    a.href = l.href;
    a.download = ''; // the gateway names the file after the session and date
    a.textContent = l.label;
    a.dataset.kind = l.kind;
    a.className = 'button small-button';
    return a;
  });
  const sending = st.deleting?.sessionId === s.sessionId && st.deleting.step === 'sending';
  const del = button(sending ? 'Deleting…' : 'Delete…', 'delete', 'danger small-button');
  del.disabled = Boolean(st.deleting);
  tr.append(
    cell(name),
    cell(r.created),
    cell(r.ended),
    cell(r.readings),
    cell(...exports),
    cell(del),
  );
  const out = [tr];
  if (st.deleting?.sessionId === s.sessionId) {
    const confirm = document.createElement('tr');
    confirm.className = 'confirm-row';
    confirm.dataset.sessionId = s.sessionId;
    const text = document.createElement('span');
    text.textContent = deleteQuestion(s);
    const yes = button('Delete for good', 'delete-yes', 'danger');
    const no = button('Keep it', 'delete-no');
    yes.disabled = sending;
    no.disabled = sending;
    const td = cell(text, ' ', yes, ' ', no);
    td.colSpan = 6;
    confirm.append(td);
    out.push(confirm);
  }
  if (st.deleteNote?.sessionId === s.sessionId && !st.deleteNote.ok) {
    const note = document.createElement('tr');
    note.dataset.sessionId = s.sessionId;
    const td = cell(st.deleteNote.text);
    td.colSpan = 6;
    td.className = 'error';
    note.append(td);
    out.push(note);
  }
  return out;
}

export function startEnded(store, { open, api, reload }) {
  let drawn = null;

  /**
   * Draws the card when what it shows changed: the list is fetched every few seconds, anew each
   * time, and redrawing a thousand rows for nothing would hold the page for a moment each time.
   */
  function render(st) {
    const groups = sessionGroups(st.sessions, { showAll: st.showAllEnded });
    const shown = groups.ended
      .map((s) => `${s.sessionId}\u0000${s.name}\u0000${s.readings}\u0000${s.endedUnixMs}`)
      .join('\u0001');
    const inputs = [
      shown,
      groups.endedTotal,
      st.showAllEnded,
      st.deleting,
      st.deleteNote,
      st.adminToken,
      st.sessionId,
    ];
    if (drawn && inputs.every((x, i) => x === drawn[i])) return;
    const active = document.activeElement;
    const focusedRow = active?.closest?.('#ended-list tbody')
      ? (active.closest('tr')?.dataset.sessionId ?? '')
      : null;
    drawn = inputs;
    $('ended').hidden = groups.endedTotal === 0 && !st.deleteNote;
    $('ended-count').textContent = groups.hidden
      ? `· the newest ${groups.ended.length} of ${groups.endedTotal}`
      : `· ${groups.endedTotal}`;
    $('btn-ended-all').hidden = groups.endedTotal <= groups.ended.length && !st.showAllEnded;
    $('btn-ended-all').textContent = st.showAllEnded
      ? 'Show only the newest'
      : `Show all ${groups.endedTotal}`;
    $('btn-ended-all').setAttribute('aria-expanded', String(st.showAllEnded));
    $('ended-note').textContent = st.deleteNote?.ok ? st.deleteNote.text : '';
    endedBody().replaceChildren(...groups.ended.flatMap((s) => rows(st, s)));
    // The confirmation takes the focus (a keyboard's Enter then keeps the session); afterwards
    // it goes back to that session's row, or to the card when the row is gone, rather than to
    // the page's top.
    const list = endedBody();
    if (st.deleting?.step === 'confirm') buttonOf(list, 'delete-no')?.focus();
    else if (focusedRow !== null) {
      const again = buttonOf(
        [...list.rows].find((tr) => tr.dataset.sessionId === focusedRow),
        'delete',
      );
      (again ?? $('ended-title')).focus();
    }
  }

  async function remove(sessionId) {
    if (!store.deleteSent(sessionId)) return;
    const s = store.state.sessions.find((x) => x.sessionId === sessionId);
    let r;
    try {
      r = await api().request('DELETE', deletePath(sessionId));
    } catch {
      r = { status: 0, body: {} };
    }
    store.deleteAnswered(sessionId, deleteOutcome(r.status, r.body, s?.name));
    await reload();
  }

  $('btn-ended-all').addEventListener('click', () => store.endedListToggled());
  endedBody().addEventListener('click', (event) => {
    const b = /** @type {Element} */ (event.target).closest('button');
    const id = b?.closest('tr')?.dataset.sessionId;
    if (!b || !id) return;
    if (b.dataset.action === 'open') open(id);
    else if (b.dataset.action === 'delete') store.deleteAsked(id);
    else if (b.dataset.action === 'delete-no') store.deleteCancelled();
    else if (b.dataset.action === 'delete-yes') remove(id);
  });
  $('ended-list').addEventListener('keydown', (event) => {
    if (event.key === 'Escape') store.deleteCancelled();
  });
  return { render };
}

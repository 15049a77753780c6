// @ts-check
// The laptop dashboard: create a session, show its QR code and the certificate fingerprint,
// follow the people, the readings and the map live, export, and keep the ended sessions (their
// exports, deleting them). This file only wires the parts: the state lives in one store
// (../lib/dashboard-state.js), changed through its transitions; health.js, sessions.js,
// live.js, ended.js and view.js each do one thing (webapp/README.md).
//
// It runs from http://127.0.0.1:8080, opened through the link `bionic up` prints: the link's
// fragment holds that start's laptop key, which the gateway's loopback listener asks for (any
// process or page on the laptop reaches loopback; only the one who started it has the key).
// Each `bionic up` makes a new key, so the newly printed link may be opened in a tab that is
// already open: only the fragment changes, the page is not loaded again, and `hashchange` is
// where the new key arrives. Session-scoped reads still carry the session's join token when
// the dashboard knows it (from the creation answer, or the join URL the session list gives the
// laptop), so the same page also works from another machine with the admin token.

import { Api } from '../lib/api.js';
import { DashboardStore, initialDashboardState } from '../lib/dashboard-state.js';
import { takeLaptopKey } from '../lib/dashboard-key.js';
import { pollHealth } from './health.js';
import { KEY_ADMIN, startSessions } from './sessions.js';
import { startLive } from './live.js';
import { startEnded } from './ended.js';
import { createView } from './view.js';

const HEALTH_POLL_MS = 5000;

/**
 * Takes a laptop key out of the address bar's fragment (the key must not stay in a bookmark
 * or on a shared screen; the fragment is never sent to the server). → {key, session} as
 * dashboard-key.js takeLaptopKey gives them.
 */
function keyFromAddress() {
  const found = takeLaptopKey(location.hash);
  if (found.key !== null || new URLSearchParams(location.hash.slice(1)).has('laptop')) {
    history.replaceState(null, '', `${location.pathname}${location.search}${found.rest}`);
  }
  return found;
}

const first = keyFromAddress();
if (first.key) sessionStorage.setItem(KEY_ADMIN, first.key);

const store = new DashboardStore(initialDashboardState(sessionStorage.getItem(KEY_ADMIN) ?? ''));
const view = createView();
let ended = null;
// One redraw per burst of transitions (an event and the fetches it starts), still in this task.
let queued = false;
store.subscribe(() => {
  if (queued) return;
  queued = true;
  queueMicrotask(() => {
    queued = false;
    view.render(store.state);
    ended.render(store.state);
  });
});

let sessions = null;
const live = startLive(store, { onEnded: () => sessions.loadSessions() });

/** A key opened or typed: kept for the tab, and everything fetched and followed again with it. */
function useKey(key, { typed = false } = {}) {
  const changed = typed ? store.adminTokenSet(key) : store.laptopKeyOpened(key);
  if (!changed) return;
  sessionStorage.setItem(KEY_ADMIN, store.state.adminToken);
  document.getElementById('admin-box').hidden = true;
  live.reconnect();
  sessions.loadSessions();
  pollHealth(store);
}

sessions = startSessions(store, { open: live.open, useKey: (key) => useKey(key, { typed: true }) });
ended = startEnded(store, {
  open: live.open,
  api: () => new Api({ token: store.state.adminToken }),
  reload: () => sessions.loadSessions(),
});

// The link `bionic up` printed last, opened in this tab: a new key (and perhaps a session).
window.addEventListener('hashchange', () => {
  const { key, session } = keyFromAddress();
  if (key) useKey(key);
  if (
    session &&
    session !== store.state.sessionId &&
    store.state.sessions.some((s) => s.sessionId === session)
  ) {
    live.open(session);
  }
});

// Keep "last seen" and the link current between events: the view draws again only the rows
// whose text changed, and leaves the map as it is unless something on it did.
setInterval(() => {
  live.updateLink();
  view.render(store.state);
}, 1000);
setInterval(() => {
  pollHealth(store);
  sessions.loadSessions(); // reading counts in the list, sessions created elsewhere
}, HEALTH_POLL_MS);
pollHealth(store);
sessions.loadSessions();
view.render(store.state);
ended.render(store.state);

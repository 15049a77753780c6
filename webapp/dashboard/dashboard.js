// The laptop dashboard: create a session, show its QR code and the certificate fingerprint,
// follow the people, the readings and the map live, export. This file only wires the parts:
// the state lives in one store (../lib/dashboard-state.js), changed through its transitions;
// health.js, sessions.js, live.js and view.js each do one thing (webapp/README.md).
//
// It runs from http://127.0.0.1:8080, opened through the link `bionic up` prints: the link's
// fragment holds that start's laptop key, which the gateway's loopback listener asks for (any
// process or page on the laptop reaches loopback; only the one who started it has the key).
// Session-scoped reads still carry the session's join token when the dashboard knows it (from
// the creation answer, or the join URL the session list gives the laptop), so the same page
// also works from another machine with the admin token.

import { DashboardStore, initialDashboardState } from '../lib/dashboard-state.js';
import { pollHealth } from './health.js';
import { KEY_ADMIN, startSessions } from './sessions.js';
import { startLive } from './live.js';
import { render } from './view.js';

const HEALTH_POLL_MS = 5000;

// The key is kept for this tab and taken out of the address bar (and so out of a bookmark or a
// shared screen); the fragment is never sent to the server.
const fragment = new URLSearchParams(location.hash.slice(1));
if (fragment.has('laptop')) {
  sessionStorage.setItem(KEY_ADMIN, fragment.get('laptop'));
  fragment.delete('laptop');
  const rest = fragment.toString();
  history.replaceState(null, '', `${location.pathname}${location.search}${rest ? `#${rest}` : ''}`);
}

const store = new DashboardStore(initialDashboardState(sessionStorage.getItem(KEY_ADMIN) ?? ''));
// One redraw per burst of transitions (an event and the fetches it starts), still in this task.
let queued = false;
store.subscribe(() => {
  if (queued) return;
  queued = true;
  queueMicrotask(() => {
    queued = false;
    render(store.state);
  });
});

let sessions = null;
const live = startLive(store, { onEnded: () => sessions.loadSessions() });
sessions = startSessions(store, { open: live.open });

// Keep "last seen" and the link current between events.
setInterval(() => {
  live.updateLink();
  render(store.state);
}, 1000);
setInterval(() => {
  pollHealth();
  sessions.loadSessions();  // reading counts in the list, sessions created elsewhere
}, HEALTH_POLL_MS);
pollHealth();
sessions.loadSessions();

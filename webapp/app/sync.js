// @ts-check
// Keeping up with the gateway: the position posts (StatePolicy: on change, ≤ 1/s, ≥ every
// 10 s), the goal, the newest map, the other agents and the event stream. Every answer goes
// into the store as a transition and into the link as evidence.

import { sessionPath, fetchNewestMap, mapStale } from '../lib/api.js';
import { EventStream } from '../lib/events.js';
import { StatePolicy } from '../lib/policy.js';
import * as proto from '../lib/proto.js';
import { reportedFix, tokenRefusedText } from '../lib/phone-state.js';

// A map announced as newer than what /map returns is fetched again, but only a few times:
// the next `map` event fetches anyway.
const MAP_FETCH_TRIES = 3;
const AGENTS_POLL_MS = 5000;
const STATE_TICK_MS = 1000;

export function startSync(store, { api, link }) {
  const { sessionId } = store.state;
  const agentPath = (...parts) =>
    sessionPath(sessionId, 'agents', store.state.agent.agentId, ...parts);
  const policy = new StatePolicy();
  let posting = false;
  let mapFetching = false;

  async function postState() {
    const s = store.state;
    const fix = reportedFix(s);
    const now = Date.now();
    if (!s.agent || s.ended || posting || !policy.due(now, fix)) return;
    policy.posted(now, fix);
    posting = true;
    try {
      const r = await api.request('POST', agentPath('state'), {
        body: { fix, stampUnixMs: String(now) },
      });
      if (r.status === 410) {
        store.sessionEnded(r.body.error);
      } else if (r.status === 200) {
        link.reachable(true);
        if (r.body.session) store.sessionUpdated(proto.session(r.body.session));
        if (r.body.goal) store.goalReceived(proto.goal(r.body.goal));
        store.inFieldReported(r.body.inField);
      } else if (r.status === 401 || r.status === 403) {
        link.reachable(true);
        store.noticed(tokenRefusedText('agent', r.status, r.body.error), true);
      } else {
        link.reachable(r.status < 500);
      }
    } catch {
      link.reachable(false);
    } finally {
      posting = false;
    }
  }

  async function fetchGoal() {
    try {
      const r = await api.request('GET', agentPath('goal'));
      link.reachable(r.status < 500);
      if (r.status === 200) store.goalReceived(proto.goal(r.body));
    } catch {
      link.reachable(false);
      // the event stream delivers it when the gateway is back
    }
  }

  async function fetchMap() {
    if (mapFetching) return;
    mapFetching = true;
    try {
      const map = await fetchNewestMap(
        api,
        sessionId,
        () => store.state.summary?.version ?? -Infinity,
        MAP_FETCH_TRIES,
      );
      store.mapReceived(map);
    } catch {
      // keep the last map
    } finally {
      mapFetching = false;
    }
  }

  async function pollAgents() {
    if (document.visibilityState !== 'visible') return;
    try {
      const r = await api.request('GET', sessionPath(sessionId, 'agents'));
      if (r.status === 200) store.agentsListed(proto.agentList(r.body));
    } catch {
      // offline; the map keeps the last positions
    }
  }

  const stream = new EventStream({
    url: `${sessionPath(sessionId, 'events')}?token=${encodeURIComponent(store.state.agent.agentToken)}`,
    events: ['session', 'goal', 'map', 'heartbeat'],
    onEvent: (type, data) => {
      link.event(type, data);
      if (type === 'session') store.sessionUpdated(proto.session(data));
      else if (type === 'goal') store.goalReceived(proto.goal(data));
      else if (type === 'map') {
        store.mapAnnounced(proto.mapSummary(data));
        if (mapStale(store.state)) fetchMap();
      }
    },
    onStatus: (status) => {
      link.streamOpen(status === 'open');
      if (status === 'retrying') link.reachable(false);
      // Each failed reconnection (every 2 s while the browser retries) asks whether the laptop
      // answers at all: a gateway shutting down closes the stream before it stops listening.
      else if (status === 'connecting') link.probe();
    },
  });
  stream.start();

  // A new fix is a reason to post at once (the policy decides whether it is news).
  store.subscribe((s, prev) => {
    if (s.fix !== prev.fix) postState();
  });
  setInterval(postState, STATE_TICK_MS);
  // A missed heartbeat is news by itself: nothing else would happen to say it.
  setInterval(link.update, STATE_TICK_MS);
  setInterval(pollAgents, AGENTS_POLL_MS);
  document.addEventListener('visibilitychange', () => {
    if (document.visibilityState !== 'visible') return;
    stream.nudge();
    postState();
  });
  window.addEventListener('online', () => stream.nudge());
  fetchGoal();
  fetchMap();
  pollAgents();
}

// @ts-check
// Following one session live: its event stream (session, map, agents, readings, heartbeats),
// the catch-up fetches after a gap or a reconnection, the map, ending the session, and the
// clicks that choose the layer or the person shown. Each answer is a transition of the store.
// A key the gateway refuses stops the stream (it would only be refused again, every 30 s);
// reconnect() follows the same session afresh with the key the page has now.

import { Api, sessionPath, fetchNewestMap, mapStale } from '../lib/api.js';
import { EventStream } from '../lib/events.js';
import { LinkMonitor } from '../lib/link-status.js';
import * as proto from '../lib/proto.js';
import { sessionToken } from '../lib/dashboard-state.js';
import { isKeyRefused } from '../lib/dashboard-key.js';

const $ = (id) => document.getElementById(id);
const AGENTS_REFRESH_MS = 500;
const READINGS_PAGE = 1000;

/** @typedef {import('../lib/dashboard-state.js').DashboardStore} DashboardStore */

/**
 * Follows one session at a time. `onEnded()` is called after the session was ended here.
 * → {open(sessionId, created?), reconnect(), updateLink()}.
 * @param {DashboardStore} store
 * @param {{onEnded: () => void}} o
 */
export function startLive(store, { onEnded }) {
  let link = new LinkMonitor();
  /** @type {EventStream | null} */
  let stream = null;
  const refused = (error) => refusedKey(store, error);
  const fetches = startFetches(store, refused);

  function onEvent(type, data) {
    link.heartbeat(type === 'heartbeat' ? Number(data.intervalMs) : undefined);
    store.linkChanged(link.status());
    if (type === 'session') store.sessionUpdated(proto.session(data));
    else if (type === 'agents') store.agentsListed(proto.agentList(data));
    else if (type === 'map') {
      store.mapAnnounced(proto.mapSummary(data));
      if (mapStale(store.state)) fetches.fetchMap();
    } else if (type === 'reading') {
      // A gap: fetch the list rather than guess.
      if (store.readingArrived(proto.reading(data)) === 'gap') fetches.fetchReadings();
      fetches.refreshAgentsSoon();
    }
  }

  /**
   * @param {string} sessionId
   * @param {{joinUrl: string, joinToken: string} | null} [created] the creation's answer
   */
  async function open(sessionId, created = null) {
    if (stream) stream.stop();
    store.sessionOpened(sessionId, created);
    link = new LinkMonitor();
    $('end-confirm').hidden = true;
    $('end-error').textContent = '';
    history.replaceState(null, '', `#session=${encodeURIComponent(sessionId)}`);
    $('session').hidden = false;
    /** @type {HTMLSelectElement} */ ($('session-select')).value = sessionId;

    await fetches.refreshSession();
    // Meanwhile another session was opened, or the key was refused: no stream for this one.
    if (store.state.sessionId !== sessionId || store.state.keyRefused) return;
    if (stream) stream.stop();
    const token = sessionToken(store.state);
    stream = new EventStream({
      url: `${sessionPath(sessionId, 'events')}${token ? `?token=${encodeURIComponent(token)}` : ''}`,
      events: ['session', 'map', 'agents', 'reading', 'heartbeat'],
      onEvent,
      onStatus: (status) => {
        link.stream(status === 'open');
        store.linkChanged(link.status());
        // A fresh connection may have missed readings: catch up from the last index.
        if (status === 'open') {
          fetches.fetchReadings();
          fetches.refreshAgents();
        }
        // The browser gave up on the stream: an EventSource does not tell why, a request does
        // (a gateway restarted with a new laptop key answers 401 "unknown token").
        if (status === 'retrying') fetches.refreshSession();
      },
    });
    stream.start();
    fetches.fetchMap();
  }

  /** Follows the session again from the start, with the page's key as it is now. */
  function reconnect() {
    const sid = store.state.sessionId;
    if (sid) return open(sid);
    return Promise.resolve();
  }

  // A refused key is refused again on every retry: stop until a new key comes (reconnect()).
  // A session that is followed no more (deleted) has nothing to stream.
  store.subscribe((st, prev) => {
    if (!stream || !((st.keyRefused && !prev.keyRefused) || (!st.sessionId && prev.sessionId)))
      return;
    const stopping = stream;
    stream = null;
    // After this transition has told everyone: stopping reports the stream's status, a change.
    queueMicrotask(() => stopping.stop());
  });

  wireControls(store, { refused, onEnded });

  /** The link as the monitor sees it now: a missed heartbeat is news without any event. */
  const updateLink = () => store.linkChanged(link.status());
  return { open, reconnect, updateLink };
}

/**
 * Whether a failed request was the gateway refusing the page's key (the store then says so).
 * @param {DashboardStore} store
 * @param {any} error an ApiError, or what a failed fetch threw
 */
function refusedKey(store, error) {
  if (!isKeyRefused(error?.status, { error: error?.message })) return false;
  store.laptopKeyRefused(error?.token);
  return true;
}

/**
 * The fetches of the session followed: the session, its people, the readings after the last
 * index known, the newest map; each an answer for the store, and at most one of each kind of
 * list or map on its way at a time.
 * @param {DashboardStore} store
 * @param {(error: any) => boolean} refused
 */
function startFetches(store, refused) {
  const sessionApi = () => new Api({ token: sessionToken(store.state) });
  /** @type {ReturnType<typeof setTimeout> | null} */
  let agentsTimer = null;
  let fetchingReadings = false;
  let mapFetching = false;

  async function refreshSession() {
    try {
      store.sessionUpdated(
        proto.session(await sessionApi().get(sessionPath(store.state.sessionId))),
      );
    } catch (error) {
      if (!refused(error)) $('s-desc').textContent = `Could not load the session: ${error.message}`;
    }
  }

  async function refreshAgents() {
    try {
      store.agentsListed(
        proto.agentList(await sessionApi().get(sessionPath(store.state.sessionId, 'agents'))),
      );
    } catch (error) {
      refused(error); // else the next `agents` event brings them
    }
  }

  // `agents` events are rate-limited, so the one after a reading may never come: fetch the list
  // (readings per person, last seen) a moment later, once per burst of readings.
  function refreshAgentsSoon() {
    if (agentsTimer !== null) return;
    agentsTimer = setTimeout(() => {
      agentsTimer = null;
      refreshAgents();
    }, AGENTS_REFRESH_MS);
  }

  async function fetchReadings() {
    if (fetchingReadings) return;
    fetchingReadings = true;
    const sid = store.state.sessionId;
    try {
      for (;;) {
        const list = proto.readingList(
          await sessionApi().get(
            `${sessionPath(sid, 'readings')}?after=${store.state.lastIndex}&limit=${READINGS_PAGE}`,
          ),
        );
        store.readingsListed(sid, list);
        if (sid !== store.state.sessionId || list.readings.length < READINGS_PAGE) break;
      }
    } catch (error) {
      refused(error); // else the stream's next reconnection tries again
    } finally {
      fetchingReadings = false;
    }
  }

  async function fetchMap() {
    if (mapFetching) return;
    mapFetching = true;
    const sid = store.state.sessionId;
    try {
      store.mapReceived(
        sid,
        await fetchNewestMap(sessionApi(), sid, () => store.state.summary?.version ?? -Infinity),
      );
    } catch {
      // keep the map shown
    } finally {
      mapFetching = false;
    }
  }

  return { refreshSession, refreshAgents, refreshAgentsSoon, fetchReadings, fetchMap };
}

/**
 * The session panel's controls: the layer shown, ending the session (asked once more in place,
 * no browser dialog, then POST …/end), and a click on a person's row.
 * @param {DashboardStore} store
 * @param {{refused: (error: any) => boolean, onEnded: () => void}} o
 */
function wireControls(store, { refused, onEnded }) {
  /** @type {NodeListOf<HTMLInputElement>} */
  const layers = document.querySelectorAll('input[name=layer]');
  for (const radio of layers) {
    radio.addEventListener('change', () => store.layerChosen(radio.value));
  }

  const yes = /** @type {HTMLButtonElement} */ ($('btn-end-yes'));
  $('btn-end').addEventListener('click', () => {
    $('end-confirm').hidden = false;
  });
  $('btn-end-no').addEventListener('click', () => {
    $('end-confirm').hidden = true;
  });
  yes.addEventListener('click', async () => {
    yes.disabled = true;
    try {
      const r = await new Api({ token: store.state.adminToken }).post(
        `${sessionPath(store.state.sessionId)}/end`,
        {},
      );
      store.sessionUpdated(proto.session(r.session));
      $('end-confirm').hidden = true;
      $('end-error').textContent = '';
      onEnded();
    } catch (error) {
      if (refused(error)) $('end-error').textContent = '';
      else
        $('end-error').textContent = error.status
          ? `The gateway refused: ${error.message}`
          : 'The gateway does not answer.';
    } finally {
      yes.disabled = false;
    }
  });

  /** @type {HTMLTableElement} */ ($('agents')).tBodies[0].addEventListener('click', (event) => {
    const tr = /** @type {Element} */ (event.target).closest('tr');
    if (tr) store.agentToggled(tr.dataset.agentId);
  });
}

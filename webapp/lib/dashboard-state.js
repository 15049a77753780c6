// @ts-check
// The dashboard's state, in one place, changed only through the named transitions below (the
// same design as phone-state.js: a frozen state replaced by each transition, subscribers told
// with (state, previous, transition name); a transition that changes nothing returns false and
// tells nobody; one called with what cannot be true throws).
//
// What the dashboard follows is one session at a time: sessionOpened starts afresh (no map,
// agents or readings of the previous one), and answers that arrive late for a session no longer
// open are ignored (readingsListed, sessionUpdated and mapReceived take the session id).
//
// Around it: the laptop key (a new link opened in the tab replaces it; the gateway refusing it
// is remembered, for the page to say so instead of "offline"), the gateway's health, and the
// list's ended sessions with the confirmation step of deleting one.

import { Store, commit } from './state-cell.js';
import { parseJoinFragment } from './validate.js';
import { uncertaintyScale } from './map-view.js';
import { KEY_REFUSED_BADGE } from './dashboard-key.js';
import { ReadingLog } from './reading-log.js';

export const LINK_STATES = Object.freeze(['connecting', 'live', 'offline']);
export const MAP_LAYERS = Object.freeze(['estimate', 'variance']);

export function initialDashboardState(adminToken = '') {
  return Object.freeze({
    adminToken,
    sessions: Object.freeze([]), // the gateway's list, proto.session() each
    joinTokens: Object.freeze({}), // sessionId → join token learned this page's lifetime
    offeredCreate: false, // the create form was offered once for an empty list
    fieldText: '', // the chosen field shape file's text
    sessionId: '', // the session followed
    session: null,
    token: '', // its join token, for session-scoped reads without an admin token
    joinUrl: '',
    summary: null,
    map: null,
    agents: Object.freeze([]),
    readings: new ReadingLog(), // index → reading (reading-log.js: grows without a copy)
    lastIndex: 0, // the newest reading index known without a gap
    layer: 'estimate',
    link: 'connecting',
    selected: '', // the person whose goal and route the map shows
    keyRefused: false, // the gateway answered "unknown token" to adminToken
    health: undefined, // the last /healthz answer; undefined before the first, null when none came
    showAllEnded: false, // the list shows every ended session, not only the newest
    deleting: null, // {sessionId, step: 'confirm' | 'sending'} while a delete is asked
    deleteNote: null, // {sessionId, ok, text}: how the last delete went
    uncertaintyScales: Object.freeze({}), // sessionId → the uncertainty scale kept (map-view.js)
  });
}

export class DashboardStore extends Store {
  constructor(state = initialDashboardState()) {
    super(state);
  }

  #apply(name, changes) {
    return commit(this, name, changes);
  }

  /** An admin token typed in (or '' to use the laptop key no more); it is not known to be refused. */
  adminTokenSet(token) {
    return this.#apply('adminTokenSet', {
      adminToken: String(token ?? '').trim(),
      keyRefused: false,
    });
  }

  /**
   * A dashboard link opened in this tab brought a laptop key. → true when it is another key than
   * the page's (the page then reconnects with it); the same key again changes nothing — a key
   * the gateway refused stays refused.
   */
  laptopKeyOpened(key) {
    const k = String(key ?? '').trim();
    if (!k || k === this.state.adminToken) return false;
    return this.#apply('laptopKeyOpened', { adminToken: k, keyRefused: false });
  }

  /**
   * The gateway answered the page's key with 401 "unknown token" (dashboard-key.js): it was
   * restarted with a new one. Without a key of its own the page was using a join token, and
   * that refusal is another matter. `key` is the one the refused request carried: the refusal of
   * a key the page no longer uses (a request sent before a new link was opened in the tab)
   * changes nothing. Without it, the page's key is taken to be the one refused.
   * @param {string} [key]
   */
  laptopKeyRefused(key) {
    if (!this.state.adminToken) return false;
    if (key !== undefined && key !== this.state.adminToken) return false;
    return this.#apply('laptopKeyRefused', { keyRefused: true });
  }

  /** The gateway's /healthz answer, or null when it did not answer. */
  healthReceived(health) {
    return this.#apply('healthReceived', { health: health ?? null });
  }

  /** The gateway's session list. */
  sessionsListed(sessions) {
    if (!Array.isArray(sessions)) return false;
    const { deleting } = this.state;
    // A session deleted elsewhere meanwhile has nothing left to confirm.
    const stillThere = !deleting || sessions.some((s) => s.sessionId === deleting.sessionId);
    return this.#apply('sessionsListed', {
      sessions: Object.freeze([...sessions]),
      deleting: stillThere ? deleting : null,
    });
  }

  /** "Show all" / "show the newest" of the ended sessions. */
  endedListToggled() {
    return this.#apply('endedListToggled', { showAllEnded: !this.state.showAllEnded });
  }

  /**
   * Delete… pressed for a session: asks for the confirmation first. Only an ended session in
   * the list may be deleted (the gateway refuses an active one); anything else is ignored.
   */
  deleteAsked(sessionId) {
    const s = this.state.sessions.find((x) => x.sessionId === sessionId);
    if (!s || !s.endedUnixMs || this.state.deleting?.step === 'sending') return false;
    return this.#apply('deleteAsked', {
      deleting: Object.freeze({ sessionId, step: 'confirm' }),
      deleteNote: null,
    });
  }

  /** The confirmation declined. */
  deleteCancelled() {
    if (this.state.deleting?.step !== 'confirm') return false;
    return this.#apply('deleteCancelled', { deleting: null });
  }

  /**
   * The confirmation given: the DELETE goes out. → false (send nothing) unless this session's
   * confirmation was the one asked, and not already sent (a double click).
   */
  deleteSent(sessionId) {
    const d = this.state.deleting;
    if (!d || d.sessionId !== sessionId || d.step !== 'confirm') return false;
    return this.#apply('deleteSent', { deleting: Object.freeze({ sessionId, step: 'sending' }) });
  }

  /**
   * The DELETE's answer as dashboard-sessions.js deleteOutcome() reads it, {ok, text}. When it
   * is gone (deleted, or unknown to the gateway already) it leaves the list, and the page stops
   * following it if it did; the list is then fetched again.
   */
  deleteAnswered(sessionId, outcome) {
    const d = this.state.deleting;
    if (!d || d.sessionId !== sessionId || d.step !== 'sending') return false;
    const changes = {
      deleting: null,
      deleteNote: Object.freeze({
        sessionId,
        ok: Boolean(outcome?.ok),
        text: String(outcome?.text ?? ''),
      }),
    };
    if (outcome?.ok) {
      changes.sessions = Object.freeze(
        this.state.sessions.filter((s) => s.sessionId !== sessionId),
      );
      const scales = { ...this.state.uncertaintyScales };
      delete scales[sessionId];
      changes.uncertaintyScales = Object.freeze(scales);
      if (this.state.sessionId === sessionId) Object.assign(changes, this.#closed());
    }
    return this.#apply('deleteAnswered', changes);
  }

  /** Following no session any more (its panel empties). */
  #closed() {
    return {
      sessionId: '',
      session: null,
      token: '',
      joinUrl: '',
      summary: null,
      map: null,
      agents: Object.freeze([]),
      readings: new ReadingLog(),
      lastIndex: 0,
      selected: '',
      link: 'connecting',
    };
  }

  /** The create form is offered for an empty list only once (the list refreshes every 5 s). */
  createOffered() {
    return this.#apply('createOffered', { offeredCreate: true });
  }

  /** The field shape file chosen in the create form, as text ('' when none). */
  fieldFileRead(text) {
    return this.#apply('fieldFileRead', { fieldText: String(text ?? '') });
  }

  /** A session was created here: its join token is known for the rest of the page's life. */
  sessionCreated(sessionId, joinToken) {
    if (typeof sessionId !== 'string' || !sessionId)
      throw new TypeError('sessionCreated: a session needs its id');
    return this.#apply('sessionCreated', {
      joinTokens: Object.freeze({ ...this.state.joinTokens, [sessionId]: joinToken ?? '' }),
    });
  }

  /**
   * Follow `sessionId` from now on, afresh. The join URL is the creation answer's or the list's;
   * the join token the creation answer's, one learned earlier, or the join URL's fragment.
   */
  sessionOpened(sessionId, created = null) {
    if (typeof sessionId !== 'string' || !sessionId)
      throw new TypeError('sessionOpened: a session needs its id');
    const listed = this.state.sessions.find((s) => s.sessionId === sessionId);
    const joinUrl = created?.joinUrl ?? listed?.joinUrl ?? '';
    const token =
      created?.joinToken ??
      this.state.joinTokens[sessionId] ??
      parseJoinFragment(new URL(joinUrl || 'http://x/').hash).joinToken;
    // Everything a followed session brings starts empty, as when none is followed.
    return this.#apply('sessionOpened', { ...this.#closed(), sessionId, joinUrl, token });
  }

  /** The session as the gateway told it; it may bring a newer join URL. */
  sessionUpdated(session) {
    if (!session || (session.sessionId && session.sessionId !== this.state.sessionId)) return false;
    return this.#apply('sessionUpdated', {
      session,
      joinUrl: session.joinUrl || this.state.joinUrl,
    });
  }

  agentsListed(agents) {
    if (!Array.isArray(agents)) return false;
    return this.#apply('agentsListed', { agents: Object.freeze([...agents]) });
  }

  /** A map version was announced; api.js mapStale(state) then says whether to fetch it. */
  mapAnnounced(summary) {
    if (!summary) return false;
    return this.#apply('mapAnnounced', { summary });
  }

  /** A map fetched for `sessionId`; one for another session or older than the shown is ignored. */
  mapReceived(sessionId, map) {
    if (
      !map ||
      sessionId !== this.state.sessionId ||
      (this.state.map && map.version < this.state.map.version)
    )
      return false;
    const { session, uncertaintyScales } = this.state;
    const span = session ? session.valueMax - session.valueMin : 0;
    const scale = uncertaintyScale(uncertaintyScales[sessionId] ?? 0, map, {
      obstacles: session?.obstacles ?? [],
      maxSd: span > 0 ? span : Infinity,
    });
    return this.#apply('mapReceived', {
      map,
      uncertaintyScales:
        scale === (uncertaintyScales[sessionId] ?? 0)
          ? uncertaintyScales
          : Object.freeze({ ...uncertaintyScales, [sessionId]: scale }),
    });
  }

  /**
   * A `reading` event. The next index is added → 'added'; one past a gap is not (the caller
   * fetches the list rather than guess) → 'gap'; one already known → 'known'.
   */
  readingArrived(reading) {
    const { lastIndex, readings } = this.state;
    if (reading.index === lastIndex + 1) {
      this.#apply('readingArrived', {
        readings: readings.with([reading]),
        lastIndex: reading.index,
      });
      return 'added';
    }
    return reading.index > lastIndex ? 'gap' : 'known';
  }

  /** A page of GET …/readings?after= for `sessionId`; late pages of another session are ignored. */
  readingsListed(sessionId, list) {
    if (sessionId !== this.state.sessionId) return false;
    const { lastIndex, readings } = this.state;
    const maxIndex = list.readings.reduce((m, r) => Math.max(m, r.index), lastIndex);
    return this.#apply('readingsListed', {
      readings: readings.with(list.readings),
      lastIndex: Math.max(maxIndex, list.nextAfter || 0),
    });
  }

  /** LinkMonitor's verdict on the session's event stream. */
  linkChanged(link) {
    if (!LINK_STATES.includes(link))
      throw new RangeError(`linkChanged: unknown link state '${link}'`);
    return this.#apply('linkChanged', { link });
  }

  layerChosen(layer) {
    if (!MAP_LAYERS.includes(layer)) return false;
    return this.#apply('layerChosen', { layer });
  }

  /** A click on a person's row: shows their goal and route, a second click hides it. */
  agentToggled(agentId) {
    return this.#apply('agentToggled', {
      selected: this.state.selected === agentId ? '' : String(agentId ?? ''),
    });
  }
}

/**
 * The uncertainty scale kept for the session followed (0 before its first kriged map): the same
 * colour is the same deviation in each of its maps, also after the page reconnects.
 */
export function sdScaleOf(state) {
  return state.uncertaintyScales[state.sessionId] ?? 0;
}

/** The token for session-scoped reads: the admin token (valid for everything), else the join token. */
export function sessionToken(state) {
  return state.adminToken || state.token;
}

/**
 * A session's start rule in a few words for the session list and its description, '' when the
 * planner gives the first goals: "start: ring", "start: users' choice"; with `people`, the team
 * a rule's spots are laid out for: "start: ring, spots for 4".
 */
export function startRuleText(session, { people = false } = {}) {
  const start = session?.start ?? '';
  if (!start) return '';
  if (start === 'users') return "start: users' choice";
  const team = people && session.startTeamSize > 0 ? `, spots for ${session.startTeamSize}` : '';
  return `start: ${start}${team}`;
}

/**
 * What the people table says of a person's goal → {text, startSpot}: '–' without one (or for a
 * person who is gone, in a session that ended), 'done' after their budget, else the next cell
 * "col, row"; `startSpot` when that goal is their start spot (the session's start rule).
 */
export function nextCellOf(goal, { gone = false } = {}) {
  if (gone || !goal) return { text: '–', startSpot: false };
  if (goal.finished) return { text: 'done', startSpot: false };
  return { text: `${goal.waypoint.col}, ${goal.waypoint.row}`, startSpot: Boolean(goal.startSpot) };
}

/**
 * The progress box's badge → {text, kind}: the event stream's link ('live', 'offline',
 * 'connecting'), or 'ended' once the session has ended (its stream may still be live, but
 * nothing more will come), or — while the gateway refuses the page's key — that a new key is
 * needed: the gateway is there, so "offline" would send people looking at the network.
 */
export function progressBadge(link, session, { keyRefused = false } = {}) {
  if (keyRefused) return { text: KEY_REFUSED_BADGE, kind: 'bad' };
  if (session?.endedUnixMs) return { text: 'ended', kind: '' };
  return { text: link, kind: link === 'live' ? 'ok' : link === 'offline' ? 'bad' : 'warn' };
}

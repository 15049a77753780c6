// @ts-check
// The phone page's state, in one place, changed only through the named transitions below.
//
// Design: a small store. `store.state` is a frozen object that is replaced, never changed, by
// each transition; the rest of the page only reads it (directly or through the selectors at the
// end of this file) or subscribes to it. A transition is a method named after what happened
// (joined, positionFixed, goalReceived, linkChanged, readingQueued, sessionEnded…): it decides
// what that event means for the state, so the rules live here and are unit-tested in Node
// (test/phone-state.test.js) instead of being spread over the page's modules.
//
// - A transition that changes nothing (a goal older than the current one, a second
//   sessionEnded, an unknown map layer, a fix without coordinates, the same link verdict
//   again) notifies nobody and returns false; one that changes the state returns true.
// - A transition called with what cannot be true (joined without an agent token, an unknown
//   link verdict, a reading queued before joining) is a bug in the caller: it throws.
// - Subscribers are called after each change with (state, previous state, transition name),
//   in the order they subscribed; the renderer redraws, the persistence saves what changed.
//
// Not here, on purpose: the outbox's queue (lib/outbox.js owns it, persists it and says when it
// changes), the link's evidence (lib/link-status.js decides; its verdict comes in through
// linkChanged) and in-flight guards private to one request (a post already running).

import { distanceAndBearing, cellOf } from './geo.js';
import { newerGoal } from './proto.js';
import { readingGate } from './policy.js';
import { Store, commit } from './state-cell.js';
import { parseJoinFragment } from './validate.js';

export const LINK_STATES = Object.freeze(['connecting', 'live', 'offline']);
export const MAP_LAYERS = Object.freeze(['estimate', 'variance']);
// 'forgotten': a sensor was connected before the page was loaded again; Web Bluetooth keeps no
// device across a reload, so it must be chosen again.
export const SENSOR_STATES = Object.freeze([
  'none',
  'connecting',
  'connected',
  'disconnected',
  'error',
  'forgotten',
]);

// The track is for the person's own orientation on the map; 2000 points at one per metre
// moved is 2 km of walking, more than a session, and about 60 KB of storage.
export const TRACK_MAX_POINTS = 2000;
export const TRACK_MIN_STEP_M = 1;
// The cells of this phone's readings, so that offline it never leads back to one; a phone takes
// a few hundred readings in a session, and the newest are the ones near it.
export const TAKEN_MAX = 5000;

export const SESSION_ENDED_NOTICE =
  'The laptop ended this session. Readings taken before the end are kept.';

export function initialState() {
  return Object.freeze({
    sessionId: '',
    joinToken: '',
    agent: null, // {agentId, agentToken, displayName, joinToken}
    session: null, // proto.session()
    ended: false, // the session has ended (the laptop said so); never undone
    fix: null, // {latDeg, lonDeg, accuracyM, atMs}
    geoError: '',
    track: Object.freeze([]), // [{latDeg, lonDeg, t}], the newest last
    heading: null, // degrees clockwise from true north, or null: no compass event yet
    compass: 'none', // 'none' (no orientation events) | 'waiting' (events expected) | 'refused' (permission refused)
    compassNote: '',
    goal: null, // proto.goal(), the newest by seq
    inField: null, // the gateway's word on the last position posted
    summary: null, // proto.mapSummary() of the newest map announced
    map: null, // proto.map(), the newest fetched
    agents: Object.freeze([]),
    layer: 'estimate',
    link: 'connecting', // LinkMonitor's verdict
    lastReading: null, // {goalSeq, cell, readingId} of the newest reading taken here
    taken: Object.freeze([]), // [{readingId, col, row}] of this phone's readings in the field, sent or waiting
    busy: false, // the sensor is being read
    sensorStatus: 'none',
    sensorDetail: '',
    wakeLockNote: '',
    notice: '',
    noticeIsError: false,
    noticeReadingId: '', // the reading the notice talks about, to say when it is sent
  });
}

const finite = (x) => typeof x === 'number' && Number.isFinite(x);

export class PhoneStore extends Store {
  constructor(state = initialState()) {
    super(state);
  }

  #apply(name, changes) {
    return commit(this, name, changes);
  }

  // --- joining -------------------------------------------------------------------------------

  /** The page was opened for a session (from the QR link's fragment, or the last one). */
  opened({ sessionId, joinToken = '' }) {
    if (typeof sessionId !== 'string' || typeof joinToken !== 'string')
      throw new TypeError('opened: sessionId and joinToken are strings');
    return this.#apply('opened', { sessionId, joinToken });
  }

  /** This phone is an agent of the session: just joined, or remembered from an earlier visit. */
  joined(agent) {
    if (
      !agent ||
      typeof agent.agentId !== 'string' ||
      !agent.agentId ||
      typeof agent.agentToken !== 'string' ||
      !agent.agentToken
    ) {
      throw new TypeError('joined: an agent needs an agentId and an agentToken');
    }
    if (!this.state.sessionId) throw new Error('joined: no session opened');
    const a = Object.freeze({ ...agent });
    const changes = { agent: a };
    // A remembered agent brings the join token it joined with, for a later rejoin.
    if (!this.state.joinToken && a.joinToken) changes.joinToken = a.joinToken;
    return this.#apply('joined', changes);
  }

  /** The gateway no longer knows this agent (or the person left): the phone must join again. */
  forgotten() {
    return this.#apply('forgotten', { agent: null });
  }

  /**
   * The field screen opens with the session as known now (fetched, or stored when the laptop
   * does not answer) and what this phone kept of its own: its track and last reading. A session
   * that had already ended is shown as ended without a notice: nothing happened just now.
   */
  fieldOpened({ session, track = [], lastReading = null, taken = [] }) {
    if (!this.state.agent) throw new Error('fieldOpened: not joined');
    const kept = Array.isArray(track)
      ? track.filter((p) => p && finite(p.latDeg) && finite(p.lonDeg)).slice(-TRACK_MAX_POINTS)
      : [];
    const cells = Array.isArray(taken)
      ? taken
          .filter((t) => t && Number.isInteger(t.col) && Number.isInteger(t.row))
          .slice(-TAKEN_MAX)
          .map((t) =>
            Object.freeze({ readingId: String(t.readingId ?? ''), col: t.col, row: t.row }),
          )
      : [];
    return this.#apply('fieldOpened', {
      session: session ?? this.state.session,
      track: Object.freeze(kept),
      lastReading: lastReading ?? null,
      taken: Object.freeze(cells),
      ended: this.state.ended || Boolean((session ?? this.state.session)?.endedUnixMs),
    });
  }

  /** The session as the gateway told it (a join, an event, an answer to a post). */
  sessionUpdated(session) {
    if (!session) return false;
    if (session.sessionId && this.state.sessionId && session.sessionId !== this.state.sessionId)
      return false;
    const changed = this.#apply('sessionUpdated', { session });
    const ended = session.endedUnixMs ? this.sessionEnded() : false;
    return changed || ended;
  }

  /**
   * The laptop ended the session: no more goals to walk to and no more readings; what waits in
   * the outbox was taken before the end and is still sent. Said once.
   */
  sessionEnded(message = '') {
    if (this.state.ended) return false;
    return this.#apply('sessionEnded', {
      ended: true,
      notice: message || SESSION_ENDED_NOTICE,
      noticeIsError: false,
      noticeReadingId: '',
    });
  }

  // --- position and compass ------------------------------------------------------------------

  /** A GPS fix; it also extends the track when the phone has moved at least a metre. */
  positionFixed(fix, nowMs = Date.now()) {
    if (!fix || !finite(fix.latDeg) || !finite(fix.lonDeg)) return false;
    const f = Object.freeze({
      latDeg: fix.latDeg,
      lonDeg: fix.lonDeg,
      accuracyM: fix.accuracyM,
      atMs: fix.atMs ?? nowMs,
    });
    const changes = { fix: f, geoError: '' };
    const track = this.state.track;
    const last = track.at(-1);
    if (!last || distanceAndBearing(last, f).distanceM >= TRACK_MIN_STEP_M) {
      const next = [...track, { latDeg: f.latDeg, lonDeg: f.lonDeg, t: nowMs }];
      changes.track = Object.freeze(
        next.length > TRACK_MAX_POINTS ? next.slice(next.length - TRACK_MAX_POINTS) : next,
      );
    }
    return this.#apply('positionFixed', changes);
  }

  /** The GPS failed or is still waiting; the last fix, if any, stands. */
  positionFailed(message) {
    return this.#apply('positionFailed', { geoError: String(message ?? '') });
  }

  /** What the browser offers: orientation events expected or not, and what to tell the person. */
  compassPlanned({ available, note = '' }) {
    return this.#apply('compassPlanned', {
      compass: available ? 'waiting' : 'none',
      compassNote: note,
    });
  }

  /**
   * The answer to the orientation permission; a refusal matters only while there is no heading,
   * and stands until the page is loaded again (compass.js compassText says so).
   */
  compassAnswered({ granted, reason = '' }) {
    if (granted) return this.#apply('compassAnswered', { compass: 'waiting', compassNote: '' });
    if (this.state.heading !== null) return false;
    return this.#apply('compassAnswered', { compass: 'refused', compassNote: reason });
  }

  /** A heading from an orientation event, with the calibration note ('' when it is fine). */
  headingChanged(headingDeg, note = '') {
    if (!finite(headingDeg)) return false;
    return this.#apply('headingChanged', { heading: headingDeg, compassNote: note });
  }

  // --- the gateway's news --------------------------------------------------------------------

  /** A goal from the planner; one older than (or as old as) the current one is ignored. */
  goalReceived(goal) {
    return this.#apply('goalReceived', { goal: newerGoal(this.state.goal, goal) });
  }

  /** The gateway's answer to a position post: inside the field or not. */
  inFieldReported(inField) {
    return this.#apply('inFieldReported', { inField: Boolean(inField) });
  }

  /** A map version was announced; api.js mapStale(state) then says whether to fetch it. */
  mapAnnounced(summary) {
    if (!summary) return false;
    return this.#apply('mapAnnounced', { summary });
  }

  /** A map was fetched; one older than the map shown is ignored. */
  mapReceived(map) {
    if (!map || (this.state.map && map.version < this.state.map.version)) return false;
    return this.#apply('mapReceived', { map });
  }

  /** The session's agents (positions, goals) as listed by the gateway. */
  agentsListed(agents) {
    if (!Array.isArray(agents)) return false;
    return this.#apply('agentsListed', { agents: Object.freeze([...agents]) });
  }

  /** LinkMonitor's verdict, 'connecting' | 'live' | 'offline'. */
  linkChanged(link) {
    if (!LINK_STATES.includes(link))
      throw new RangeError(`linkChanged: unknown link state '${link}'`);
    return this.#apply('linkChanged', { link });
  }

  // --- readings ------------------------------------------------------------------------------

  /**
   * A reading went into the outbox: it is the newest taken here (no second prompt in that cell
   * until the planner answers) and the notice speaks of it until another notice replaces it.
   */
  readingQueued({ readingId, goalSeq = 0, cell = null, notice }) {
    if (!this.state.agent) throw new Error('readingQueued: not joined');
    if (typeof readingId !== 'string' || !readingId)
      throw new TypeError('readingQueued: a reading needs its id');
    const lastReading = Object.freeze({
      goalSeq,
      cell: cell ? { col: cell.col, row: cell.row } : null,
      readingId,
    });
    const changes = {
      lastReading,
      notice: notice ?? '',
      noticeIsError: false,
      noticeReadingId: readingId,
    };
    if (cell && Number.isInteger(cell.col) && Number.isInteger(cell.row)) {
      const taken = [
        ...this.state.taken,
        Object.freeze({ readingId, col: cell.col, row: cell.row }),
      ];
      changes.taken = Object.freeze(taken.slice(-TAKEN_MAX));
    }
    return this.#apply('readingQueued', changes);
  }

  /**
   * The gateway refused a reading for good (the outbox keeps it, marked refused): it measured
   * nothing, so its cell counts as not measured again unless another reading was taken there.
   */
  readingRefused(readingId) {
    const taken = this.state.taken.filter((t) => t.readingId !== readingId);
    if (taken.length === this.state.taken.length) return false;
    return this.#apply('readingRefused', { taken: Object.freeze(taken) });
  }

  /** The gateway acknowledged a reading: the notice about it, if still shown, says so. */
  readingAcknowledged(readingId, text) {
    if (!readingId || this.state.noticeReadingId !== readingId) return false;
    return this.#apply('readingAcknowledged', {
      notice: text,
      noticeIsError: false,
      noticeReadingId: '',
    });
  }

  /** Get Reading asked the sensor; refused (false) while a read is already running. */
  sensorReadStarted() {
    if (this.state.busy) return false;
    return this.#apply('sensorReadStarted', {
      busy: true,
      notice: 'Reading the sensor…',
      noticeIsError: false,
      noticeReadingId: '',
    });
  }

  /** The sensor answered, failed or timed out. */
  sensorReadFinished() {
    return this.#apply('sensorReadFinished', { busy: false });
  }

  /** The Bluetooth sensor's connection: 'none' | 'connecting' | 'connected' | 'disconnected' | 'error' | 'forgotten'. */
  sensorChanged(status, detail = '') {
    if (!SENSOR_STATES.includes(status))
      throw new RangeError(`sensorChanged: unknown sensor state '${status}'`);
    return this.#apply('sensorChanged', { sensorStatus: status, sensorDetail: detail ?? '' });
  }

  // --- the screen ----------------------------------------------------------------------------

  /** The map layer chosen; an unknown one is ignored. */
  layerChosen(layer) {
    if (!MAP_LAYERS.includes(layer)) return false;
    return this.#apply('layerChosen', { layer });
  }

  /** What the wake lock keeper says about the screen. */
  wakeLockChanged(note) {
    return this.#apply('wakeLockChanged', { wakeLockNote: String(note ?? '') });
  }

  /** A message for the person (an error in red); it replaces the one shown. */
  noticed(text, isError = false) {
    return this.#apply('noticed', {
      notice: String(text ?? ''),
      noticeIsError: Boolean(isError),
      noticeReadingId: '',
    });
  }
}

// --- selectors: what the state means, for whoever reads it -----------------------------------

/** The fix as posted to the gateway, with the heading to 0.1° when there is one. */
export function reportedFix(state) {
  if (!state.fix) return null;
  const f = { latDeg: state.fix.latDeg, lonDeg: state.fix.lonDeg, accuracyM: state.fix.accuracyM };
  // A phone lying still may send no orientation events: the last heading stands.
  if (state.heading !== null) f.headingDeg = (Math.round(state.heading * 10) % 3600) / 10;
  return f;
}

/** Whether Get Reading is allowed now (policy.js readingGate). */
export function gateOf(state) {
  return readingGate({ session: state.session, fix: state.fix });
}

/** The cell of the current fix, or null without a fix or a grid. */
export function hereCell(state) {
  return state.fix && state.session?.grid ? cellOf(state.session.grid, state.fix) : null;
}

/**
 * What Get Reading does now → 'sensor' (read the connected or chosen sensor), 'reconnect' (a
 * sensor was in use before the page was loaded again and the browser forgot it: say so, with the
 * button to connect it at hand, beside the box to type the value) or 'manual' (no sensor: the box
 * to type the value).
 */
export function readingPath(state, { sensorChosen = false } = {}) {
  if (sensorChosen) return 'sensor';
  return state.sensorStatus === 'forgotten' ? 'reconnect' : 'manual';
}

/**
 * What a join link opened in this tab means → {action, sessionId, joinToken}: 'open' (load the
 * page for it: another session, or a new join token for a session this phone has not joined) or
 * 'ignore' (no join link, or the one already open). The page's start and every `hashchange` ask
 * it, so a new link opened in a tab that shows an ended session joins without a manual reload
 * (only the fragment changes, so the browser loads nothing by itself).
 *
 * @param {{sessionId: string, joinToken: string, joined: boolean}} current what the page shows
 * @param {string} hash location.hash
 */
export function joinLinkChange(current, hash) {
  const { sessionId, joinToken } = parseJoinFragment(hash);
  if (!sessionId) return { action: 'ignore', sessionId: '', joinToken: '' };
  const differs =
    sessionId !== (current?.sessionId ?? '') ||
    (joinToken !== '' && joinToken !== (current?.joinToken ?? '') && !current?.joined);
  return { action: differs ? 'open' : 'ignore', sessionId, joinToken };
}

/**
 * What to tell the person when the laptop refuses this phone's token (401 unknown, 403 another
 * session's): a laptop started afresh (a new data directory) knows none of the old links and
 * phones, and an old QR code's link was replaced. `kind` is 'join' (the link's token) or 'agent'
 * (this phone's own, remembered from the join).
 */
export function tokenRefusedText(kind, status, error = '') {
  const why = error ? ` (${error})` : status ? ` (${status})` : '';
  const what = kind === 'join' ? 'this join link' : 'this phone';
  return (
    `The laptop does not know ${what}${why}: it was restarted with new data, or the link is old. ` +
    'Open the newest join link from the laptop, or scan its QR code again.'
  );
}

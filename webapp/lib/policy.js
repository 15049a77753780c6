// @ts-check
// When the phone may take a reading, and when it posts its position.

import { cellOf, distanceAndBearing, sameCell } from './geo.js';
import { formatCount, formatNumber, waitingText } from './walk-text.js';

/**
 * Whether Get Reading is allowed now → {ok, code, message}. It refuses what the gateway
 * would refuse with 422 (docs/api.md, POST …/measurements), so a reading the person takes is
 * not bounced back minutes later from the outbox: no fix, a fix worse than the session's
 * maxGpsAccuracyM, no grid yet, a position off the grid or in an obstacle cell.
 */
export function readingGate({ session, fix }) {
  if (!session) return { ok: false, code: 'no_session', message: 'Join a session first.' };
  if (!fix) return { ok: false, code: 'no_fix', message: 'Waiting for a GPS fix…' };
  const limit = session.maxGpsAccuracyM;
  if (!(fix.accuracyM <= limit)) {
    return {
      ok: false,
      code: 'accuracy',
      message: `GPS accuracy is ±${formatCount(Math.round(fix.accuracyM))} m; this session needs ±${formatNumber(limit, 1)} m or better. Wait in the open until it improves.`,
    };
  }
  if (!session.grid) {
    return {
      ok: false,
      code: 'no_grid',
      message:
        "The field is not placed yet: it is centred on the first phone's position. Wait a moment.",
    };
  }
  const c = cellOf(session.grid, fix);
  if (!c.inside) {
    return {
      ok: false,
      code: 'outside',
      message: 'You are outside the field; walk back into it to take a reading.',
    };
  }
  if (session.obstacles.some((o) => sameCell(o, c))) {
    return {
      ok: false,
      code: 'obstacle',
      message: 'This cell is marked as an obstacle; readings here are refused.',
    };
  }
  return { ok: true, code: 'ok', message: '' };
}

function angleDiffDeg(a, b) {
  const d = Math.abs(a - b) % 360;
  return d > 180 ? 360 - d : d;
}

export const DEFAULT_STATE_POLICY = Object.freeze({
  // docs/api.md: at most once a second…
  minIntervalMs: 1000,
  // …and at least every 10 s, which tells the planner the agent is still taking part.
  maxIntervalMs: 10000,
  // Below this the fix only wanders with GPS noise; 1 m is a tenth of a typical cell.
  minMoveM: 1,
  minAccuracyChangeM: 2,
  // The dashboard shows where people face; small wobbles of the compass are not news.
  minHeadingChangeDeg: 15,
});

/** Decides when to post AgentState: on a change, rate-limited, and as a heartbeat. */
export class StatePolicy {
  constructor(options = {}) {
    this.options = { ...DEFAULT_STATE_POLICY, ...options };
    this.lastMs = -Infinity;
    this.lastFix = null;
  }

  /** True when a post is due at `nowMs` for the newest fix. */
  due(nowMs, fix) {
    if (!fix) return false;
    const elapsed = nowMs - this.lastMs;
    if (elapsed < this.options.minIntervalMs) return false;
    if (elapsed >= this.options.maxIntervalMs || !this.lastFix) return true;
    const last = this.lastFix;
    if (distanceAndBearing(last, fix).distanceM >= this.options.minMoveM) return true;
    if (Math.abs(last.accuracyM - fix.accuracyM) >= this.options.minAccuracyChangeM) return true;
    const hasHeading = (f) => typeof f.headingDeg === 'number';
    if (hasHeading(fix) !== hasHeading(last)) return true;
    if (
      hasHeading(fix) &&
      angleDiffDeg(fix.headingDeg, last.headingDeg) >= this.options.minHeadingChangeDeg
    )
      return true;
    return false;
  }

  /** Record a post attempt (successful or not: a failing gateway is not hammered). */
  posted(nowMs, fix) {
    this.lastMs = nowMs;
    this.lastFix = fix;
  }
}

/**
 * The headline of the phone and where its arrow points, from what the page knows → {state,
 * text, arrow, target?}: `arrow` is 'waypoint' (the planner's next cell), 'walk' (offline, the
 * cell `target` chosen by walk-offline.js) or null (no arrow at all).
 *
 * After a reading the page does not ask for another one until the planner answers with a newer
 * goal (`lastReading.goalSeq` is the goal that was current when it was taken): online the answer
 * is a moment away. Offline it may be minutes away, and the phone leads on by itself (`walk`,
 * walk-offline.js offlineWalk): on along the rest of the route, then to the nearest new cell of
 * the person's own part of the field, never back to a cell already measured. While the laptop
 * cannot be reached the headline says how many readings wait for it.
 *
 * A goal that is the person's start spot (`goal.startSpot`, a session with a start rule) says
 * so: "Walk to your start spot", then "You are at your start spot: take the first reading".
 *
 * @param {object} o
 * @param {object|null} o.goal normalised Goal (proto.js)
 * @param {{inside: boolean, col: number, row: number}|null} o.here the phone's cell
 * @param {'live'|'offline'|'connecting'} o.link
 * @param {{goalSeq: number, cell: {col, row}|null}|null} o.lastReading
 * @param {{ok: boolean, message: string}} o.gate readingGate()
 * @param {string} [o.geoError] why there is no GPS position
 * @param {boolean} [o.hasFix]
 * @param {boolean} [o.ended] the session has ended
 * @param {number} [o.waiting] readings in the outbox not yet sent
 * @param {{col, row}|null} [o.walk] offline, the next new cell (walk-offline.js offlineTarget)
 */
export function fieldPrompt({
  goal,
  here,
  link,
  lastReading,
  gate,
  geoError = '',
  hasFix = true,
  ended = false,
  waiting = 0,
  walk = null,
}) {
  if (ended) return { state: 'ended', text: 'This session has ended. Thank you!', arrow: null };
  if (goal?.finished)
    return { state: 'done', text: 'Your readings are done. Thank you!', arrow: null };
  if (!hasFix && geoError) return { state: 'blocked', text: geoError, arrow: null };
  const inCell = (c) => Boolean(here?.inside && c && sameCell(here, c));
  const offline = link === 'offline';
  const waits = offline ? waitingText(waiting) : '';
  const withWaits = (text) => (waits ? `${text} · ${waits}` : text);
  if (lastReading && (!goal || goal.seq <= lastReading.goalSeq)) {
    if (!offline) return { state: 'saved', text: 'Saved — next target coming', arrow: null };
    if (!walk) {
      return {
        state: 'saved-offline',
        text: `${waits || 'Saved'} — no new cell is left near you: wait for the laptop`,
        arrow: null,
      };
    }
    if (inCell(walk))
      return {
        state: 'go',
        text: withWaits('You are there: take the reading'),
        arrow: null,
        target: walk,
      };
    return {
      state: 'saved-offline',
      text: `${waits || 'Saved'} — walk on to a new cell`,
      arrow: 'walk',
      target: walk,
    };
  }
  if (!goal) {
    return gate.ok
      ? { state: 'first', text: withWaits('Take a first reading where you stand'), arrow: null }
      : { state: 'blocked', text: gate.message || 'Waiting for a GPS fix…', arrow: null };
  }
  // A start spot (the session's start rule) is the person's first goal: its waypoint is the spot.
  if (inCell(goal.waypoint)) {
    return goal.startSpot
      ? {
          state: 'go',
          text: withWaits('You are at your start spot: take the first reading'),
          arrow: null,
        }
      : { state: 'go', text: withWaits('You are there: take the reading'), arrow: null };
  }
  return goal.startSpot
    ? { state: 'walk', text: withWaits('Walk to your start spot'), arrow: 'waypoint' }
    : { state: 'walk', text: withWaits('Walk where the arrow points'), arrow: 'waypoint' };
}

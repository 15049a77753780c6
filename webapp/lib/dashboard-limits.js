// @ts-check
// What the dashboard says before a bound of the gateway is reached: the session followed
// nearing the most readings it can hold (`readingsMax`, beyond which each reading is refused
// with 422), and the gateway's own bounds (/healthz `limits`) nearing their max. A bound
// already reached is a problem the gateway lists itself, shown in the header: the warnings
// here are for the last tenth before it, while there is still time to act.

import { num } from './proto.js';
import { browserLocales, formatCount } from './format.js';

/** The share of a bound at which the dashboard starts to warn. */
export const NEAR_LIMIT_SHARE = 0.9;

/**
 * Whether `used` of `max` is near the bound: a known max (> 0) and at least
 * NEAR_LIMIT_SHARE of it used. `used / max` of two integers rounds to the same double as
 * 0.9 when it is exactly nine tenths, so 18 of 20 counts.
 */
function isNear(used, max) {
  return max > 0 && used / max >= NEAR_LIMIT_SHARE;
}

/**
 * The sentence for the followed session nearing or at the most readings it can hold; '' when
 * it is below NEAR_LIMIT_SHARE of it, its bound is unknown (readingsMax omitted or 0), or it
 * has ended (it takes no readings anyway).
 */
export function sessionLimitWarning(session, { locales = browserLocales() } = {}) {
  if (!session || num(session.endedUnixMs)) return '';
  const readings = num(session.readings);
  const max = num(session.readingsMax);
  if (!isNear(readings, max)) return '';
  const count = (n) => formatCount(n, locales);
  if (readings >= max) {
    return `This session is full: it holds ${count(readings)} readings, the most it can; new readings are refused.`;
  }
  return (
    `This session holds ${count(readings)} of the ${count(max)} readings it can hold; readings beyond that are refused. ` +
    'End it and start a new session to go on.'
  );
}

// Per bound's name: what is counted (after "used of max") and what comes once it is reached.
const LIMIT_WORDS = Object.freeze({
  sessions: { label: 'sessions running', then: 'new sessions will soon be refused' },
  agents: { label: 'people joined', then: 'new joins will soon be refused' },
  readings: { label: 'readings in the gateway', then: 'new readings will soon be refused' },
  readingsInOneSession: {
    label: 'readings in the fullest session',
    then: 'its new readings will soon be refused',
  },
  krigingMemoryMb: {
    label: "MiB of the kriging service's memory budget are committed to the sessions it keeps",
    then: 'a new session, or a large grid, will soon be refused',
  },
  eventStreams: { label: 'live event streams', then: 'new event streams will soon be refused' },
  connections: { label: 'connections open', then: 'new connections will soon be refused' },
  connectionsHttps: {
    label: 'HTTPS connections open',
    then: 'new phone connections will soon be refused',
  },
  connectionsLoopback: {
    label: 'loopback connections open',
    then: 'new connections from the laptop will soon be refused',
  },
});

/** One bound's words: the known ones', or its name and "more will soon be refused". */
function limitWords(name) {
  return Object.hasOwn(LIMIT_WORDS, name)
    ? LIMIT_WORDS[name]
    : { label: name, then: 'more will soon be refused' };
}

/**
 * A sentence for each of the gateway's bounds (/healthz `limits`, proto3 JSON: `used` omitted
 * when 0) with a max that is at least NEAR_LIMIT_SHARE used but not reached, in the order the
 * gateway lists them; [] when none or no answer. `omit` names bounds said elsewhere (the
 * fullest session's readings while the followed session's own warning is shown).
 */
export function gatewayLimitWarnings(health, { locales = browserLocales(), omit = [] } = {}) {
  const count = (n) => formatCount(n, locales);
  return (health?.limits ?? [])
    .map((l) => ({ name: String(l?.name ?? ''), used: num(l?.used), max: num(l?.max) }))
    .filter((l) => l.name && !omit.includes(l.name) && isNear(l.used, l.max) && l.used < l.max)
    .map((l) => {
      const words = limitWords(l.name);
      return `${count(l.used)} of ${count(l.max)} ${words.label}: ${words.then}.`;
    });
}

// @ts-check
// The dashboard's session list: the active sessions first, the ended ones in their own part,
// newest first, only the newest few of them unless all are asked for (a laboratory that runs a
// session a day has a thousand after a few years, and the list is redrawn every few seconds);
// and the words of deleting an ended one.

import { sessionPath } from './api.js';
import { browserLocales, formatCount, formatDateTime } from './format.js';
import { startRuleText } from './dashboard-state.js';

/** Ended sessions listed before "show all". */
export const ENDED_SHOWN = 20;

const endedAt = (s) => s.endedUnixMs || s.createdUnixMs;

/**
 * The sessions (proto.session() each) → {active, ended, endedTotal, hidden}: active ones
 * newest first; ended ones newest ended first, the newest `limit` of them unless `showAll`
 * (the one followed, `keep`, is kept in the list however old); `hidden` how many are left out.
 */
export function sessionGroups(sessions, { showAll = false, limit = ENDED_SHOWN, keep = '' } = {}) {
  const active = sessions
    .filter((s) => !s.endedUnixMs)
    .sort((a, b) => b.createdUnixMs - a.createdUnixMs);
  const all = sessions.filter((s) => s.endedUnixMs).sort((a, b) => endedAt(b) - endedAt(a));
  let ended = showAll ? all : all.slice(0, limit);
  if (!showAll && keep && !ended.some((s) => s.sessionId === keep)) {
    const kept = all.find((s) => s.sessionId === keep);
    if (kept) ended = [...ended, kept];
  }
  return { active, ended, endedTotal: all.length, hidden: all.length - ended.length };
}

/** The session to follow when none is: the one the link names, else the newest active, else the newest. */
export function sessionToOpen(sessions, wanted = '') {
  if (wanted && sessions.some((s) => s.sessionId === wanted)) return wanted;
  const { active, ended } = sessionGroups(sessions, { limit: 1 });
  return active[0]?.sessionId ?? ended[0]?.sessionId ?? '';
}

/** A session's line in the header's list. */
export function sessionOptionText(s, locales = browserLocales()) {
  return (
    `${s.name || s.sessionId} · ${formatCount(s.readings, locales)} readings · ${formatDateTime(s.createdUnixMs, locales)}` +
    `${s.start ? ` · ${startRuleText(s)}` : ''}${s.endedUnixMs ? ' · ended' : ''}`
  );
}

/** An ended session's row: {name, created, ended, readings} in the browser's language. */
export function endedRow(s, locales = browserLocales()) {
  return {
    name: s.name || s.sessionId,
    created: formatDateTime(s.createdUnixMs, locales),
    ended: formatDateTime(s.endedUnixMs, locales),
    readings: formatCount(s.readings, locales),
  };
}

/**
 * A session's export links, each {kind, label, href}: the readings as CSV and GeoJSON, and once
 * there are readings (the first one places the field) the readings as a GeoPackage and the latest
 * map as GeoTIFF, plain and cloud-optimised, all three in the map's CRS. `token` goes in the
 * query: a download link cannot send a header.
 */
export function exportLinks(s, token) {
  const query = (extra) => {
    const params = new URLSearchParams(extra);
    if (token) params.set('token', token);
    const text = params.toString();
    return text ? `?${text}` : '';
  };
  const link = (kind, label, file, extra = {}) => ({
    kind,
    label,
    href: `${sessionPath(s.sessionId, file)}${query(extra)}`,
  });
  const links = [link('csv', 'CSV', 'export.csv'), link('geojson', 'GeoJSON', 'export.geojson')];
  if (s.readings > 0)
    links.push(
      link('gpkg', 'GeoPackage', 'export.gpkg'),
      link('tif', 'GeoTIFF', 'export.tif'),
      link('cog', 'Cloud-optimised GeoTIFF', 'export.tif', { layout: 'cog' }),
    );
  return links;
}

/** DELETE's path: the id again in `confirm`, so that no request deletes a session by accident. */
export function deletePath(sessionId) {
  return `${sessionPath(sessionId)}?confirm=${encodeURIComponent(sessionId)}`;
}

/** The question asked before deleting. */
export function deleteQuestion(s) {
  const n = s.readings;
  return (
    `Delete "${s.name || s.sessionId}" and its ${n} reading${n === 1 ? '' : 's'} for good? ` +
    'Download the exports first if you still need them.'
  );
}

/**
 * The answer to DELETE → {ok, text}: 200 deleted; 409 while the session is active; 400 when the
 * confirmation is missing or wrong; 404 when the gateway does not know it (deleted already);
 * anything else with the gateway's reason. `status` 0: no answer came.
 */
export function deleteOutcome(status, body, name = '') {
  const what = name ? `"${name}"` : 'The session';
  const reason = body?.error ? `: ${body.error}` : '';
  if (status === 200 && body?.deleted) return { ok: true, text: `${what} was deleted.` };
  if (status === 0) return { ok: false, text: 'The gateway does not answer; nothing was deleted.' };
  if (status === 409)
    return { ok: false, text: `${what} is still active: end it before deleting it.` };
  if (status === 404) return { ok: true, text: `${what} is no longer on the gateway.` };
  if (status === 400)
    return { ok: false, text: `The gateway did not take the confirmation${reason}.` };
  return { ok: false, text: `The gateway refused${reason || ` (HTTP ${status})`}.` };
}

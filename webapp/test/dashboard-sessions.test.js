import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  sessionGroups,
  sessionToOpen,
  sessionOptionText,
  endedRow,
  exportLinks,
  deletePath,
  deleteQuestion,
  deleteOutcome,
  ENDED_SHOWN,
} from '../lib/dashboard-sessions.js';
import { DashboardStore, initialDashboardState, sdScaleOf } from '../lib/dashboard-state.js';
import * as proto from '../lib/proto.js';

const DAY = 86400000;
const T0 = Date.UTC(2026, 0, 1, 9, 30);
const session = (id, { created, ended = 0, readings = 0, name = id } = {}) =>
  proto.session({
    sessionId: id,
    name,
    createdUnixMs: String(created),
    endedUnixMs: ended ? String(ended) : undefined,
    active: !ended,
    readings,
  });
// A laboratory's few years: a session a day, all ended, and two running.
const thousand = Array.from({ length: 1000 }, (_, i) =>
  session(`e${i}`, { created: T0 + i * DAY, ended: T0 + i * DAY + 3600000, readings: i % 7 }),
);
const running = [
  session('a-old', { created: T0 + 5 * DAY }),
  session('a-new', { created: T0 + 2000 * DAY }),
];

test('active sessions first, then the newest ended ones; all of them on demand', () => {
  const g = sessionGroups([...thousand, ...running]);
  assert.deepEqual(
    g.active.map((s) => s.sessionId),
    ['a-new', 'a-old'],
  );
  assert.equal(g.ended.length, ENDED_SHOWN);
  assert.deepEqual(
    g.ended.slice(0, 3).map((s) => s.sessionId),
    ['e999', 'e998', 'e997'],
    'newest ended first',
  );
  assert.deepEqual([g.endedTotal, g.hidden], [1000, 980]);
  const all = sessionGroups(thousand, { showAll: true });
  assert.deepEqual([all.ended.length, all.hidden], [1000, 0]);
  // The one followed stays in the short list however old.
  const kept = sessionGroups(thousand, { keep: 'e3' });
  assert.equal(kept.ended.at(-1).sessionId, 'e3');
  assert.equal(kept.hidden, 979);
  assert.deepEqual(sessionGroups([]), { active: [], ended: [], endedTotal: 0, hidden: 0 });
});

test("the session opened by default: the link's, else the newest active, else the newest ended", () => {
  assert.equal(sessionToOpen([...thousand, ...running], 'e5'), 'e5');
  assert.equal(sessionToOpen([...thousand, ...running], 'gone'), 'a-new');
  assert.equal(sessionToOpen(thousand), 'e999');
  assert.equal(sessionToOpen([]), '');
});

test("ended rows and the list's lines in the browser's language", () => {
  const s = session('s-1', {
    created: Date.UTC(2026, 11, 23, 10, 0),
    ended: Date.UTC(2026, 11, 23, 12, 0),
    readings: 1234,
    name: 'Meadow',
  });
  const de = endedRow(s, 'de-DE');
  assert.equal(de.name, 'Meadow');
  assert.match(de.created, /^23\.12\.26, \d\d:\d\d$/);
  assert.match(de.ended, /^23\.12\.26, \d\d:\d\d$/);
  assert.equal(de.readings, '1.234');
  assert.equal(endedRow(s, 'en-US').readings, '1,234');
  assert.match(endedRow(s, 'en-US').created, /^12\/23\/26, /);
  assert.match(
    sessionOptionText(s, 'de-DE'),
    /^Meadow · 1.234 readings · 23\.12\.26, \d\d:\d\d · ended$/,
  );
});

test('exports carry the key in the query; a map only with readings', () => {
  const s = session('s 1', { created: T0, ended: T0 + 1, readings: 3 });
  assert.deepEqual(
    exportLinks(s, 'k&y').map((l) => l.href),
    [
      '/api/v1/sessions/s%201/export.csv?token=k%26y',
      '/api/v1/sessions/s%201/export.geojson?token=k%26y',
      '/api/v1/sessions/s%201/export.gpkg?token=k%26y',
      '/api/v1/sessions/s%201/export.tif?token=k%26y',
      '/api/v1/sessions/s%201/export.tif?layout=cog&token=k%26y',
    ],
  );
  assert.deepEqual(
    exportLinks({ ...s, readings: 0 }, '').map((l) => l.kind),
    ['csv', 'geojson'],
  );
  assert.equal(exportLinks(s, '')[0].href, '/api/v1/sessions/s%201/export.csv');
  assert.equal(exportLinks(s, '').at(-1).href, '/api/v1/sessions/s%201/export.tif?layout=cog');
  assert.equal(deletePath('s-8f3a9c'), '/api/v1/sessions/s-8f3a9c?confirm=s-8f3a9c');
  assert.match(
    deleteQuestion(session('x', { created: T0, ended: T0, readings: 1, name: 'Pond' })),
    /^Delete "Pond" and its 1 reading for good\?/,
  );
});

test('each answer to DELETE says what happened', () => {
  assert.deepEqual(deleteOutcome(200, { sessionId: 's', deleted: true }, 'Pond'), {
    ok: true,
    text: '"Pond" was deleted.',
  });
  assert.deepEqual(deleteOutcome(409, { error: 'end the session before deleting it' }, 'Pond'), {
    ok: false,
    text: '"Pond" is still active: end it before deleting it.',
  });
  assert.equal(
    deleteOutcome(404, { error: 'unknown session' }).ok,
    true,
    'gone already: off the list',
  );
  assert.match(
    deleteOutcome(400, { error: 'confirm must repeat the session id' }).text,
    /confirmation: confirm must repeat/,
  );
  assert.deepEqual(deleteOutcome(0, {}), {
    ok: false,
    text: 'The gateway does not answer; nothing was deleted.',
  });
  assert.equal(deleteOutcome(500, {}).text, 'The gateway refused (HTTP 500).');
  assert.equal(deleteOutcome(200, {}).ok, false, 'a 200 that does not say deleted');
});

function listed() {
  const store = new DashboardStore(initialDashboardState('key'));
  store.sessionsListed([
    session('a1', { created: T0 + 9 * DAY }),
    session('e1', { created: T0, ended: T0 + DAY, readings: 4 }),
    session('e2', { created: T0 + DAY, ended: T0 + 2 * DAY }),
  ]);
  const names = [];
  store.subscribe((s, prev, name) => names.push(name));
  return { store, names };
}

test('delete: asked, confirmed once, answered; only an ended session; the list loses it', () => {
  const { store, names } = listed();
  assert.equal(store.deleteAsked('a1'), false, 'an active session cannot be deleted');
  assert.equal(store.deleteAsked('nope'), false);
  assert.equal(store.deleteSent('e1'), false, 'nothing is sent without the confirmation');
  assert.equal(store.deleteAsked('e1'), true);
  assert.deepEqual(store.state.deleting, { sessionId: 'e1', step: 'confirm' });
  assert.equal(store.deleteCancelled(), true);
  assert.equal(store.state.deleting, null);
  assert.equal(store.deleteCancelled(), false);
  store.deleteAsked('e1');
  assert.equal(store.deleteSent('e2'), false, 'the confirmation was for another session');
  assert.equal(store.deleteSent('e1'), true);
  assert.equal(store.deleteSent('e1'), false, 'a double click sends once');
  assert.equal(store.deleteAsked('e2'), false, 'one delete at a time');
  assert.equal(store.deleteCancelled(), false, 'too late to cancel');
  assert.equal(
    store.deleteAnswered('e2', { ok: true, text: '' }),
    false,
    'an answer for another session',
  );
  store.deleteAnswered('e1', deleteOutcome(200, { sessionId: 'e1', deleted: true }, 'e1'));
  assert.equal(store.state.deleting, null);
  assert.deepEqual(
    store.state.sessions.map((s) => s.sessionId),
    ['a1', 'e2'],
  );
  assert.deepEqual(store.state.deleteNote, {
    sessionId: 'e1',
    ok: true,
    text: '"e1" was deleted.',
  });
  assert.deepEqual(names, [
    'deleteAsked',
    'deleteCancelled',
    'deleteAsked',
    'deleteSent',
    'deleteAnswered',
  ]);
});

test('a refused delete stays in the list with the reason; the one followed is closed when deleted', () => {
  const { store } = listed();
  store.deleteAsked('e2');
  store.deleteSent('e2');
  store.deleteAnswered('e2', deleteOutcome(409, {}, 'e2'));
  assert.equal(store.state.sessions.length, 3);
  assert.deepEqual([store.state.deleteNote.ok, store.state.deleteNote.sessionId], [false, 'e2']);
  // Asking again clears the last note.
  store.deleteAsked('e2');
  assert.equal(store.state.deleteNote, null);
  store.deleteCancelled();

  store.sessionOpened('e1');
  store.mapReceived(
    'e1',
    proto.map({
      version: '3',
      widthCells: 2,
      heightCells: 1,
      estimate: [0.1, 0.2],
      variance: [0.0004, 0.0001],
      variogram: { nugget: 0, psill: 0.0001 },
    }),
  );
  assert.ok(sdScaleOf(store.state) > 0);
  store.deleteAsked('e1');
  store.deleteSent('e1');
  store.deleteAnswered('e1', deleteOutcome(200, { deleted: true }));
  const s = store.state;
  assert.deepEqual(
    [s.sessionId, s.session, s.map, s.readings.size, s.agents.length],
    ['', null, null, 0, 0],
  );
  assert.equal(s.uncertaintyScales.e1, undefined);
  assert.equal(sdScaleOf(s), 0);
});

test('a session that leaves the list (deleted elsewhere) has nothing left to confirm; "show all" toggles', () => {
  const { store } = listed();
  store.deleteAsked('e2');
  store.sessionsListed(store.state.sessions.filter((s) => s.sessionId !== 'e2'));
  assert.equal(store.state.deleting, null);
  assert.equal(store.state.showAllEnded, false);
  store.endedListToggled();
  assert.equal(store.state.showAllEnded, true);
  store.endedListToggled();
  assert.equal(store.state.showAllEnded, false);
});

test('the uncertainty scale survives the session being opened again (a new key, a reconnection)', () => {
  const { store } = listed();
  store.sessionOpened('a1');
  store.sessionUpdated(session('a1', { created: T0 + 9 * DAY }));
  const map = (version, sd) =>
    proto.map({
      version: String(version),
      widthCells: 2,
      heightCells: 1,
      estimate: [0.1, 0.2],
      variance: sd.map((x) => x * x),
      variogram: { nugget: 0, psill: 0.0001 },
    });
  store.mapReceived('a1', map(5, [0.02, 0.01]));
  assert.ok(Math.abs(sdScaleOf(store.state) - 0.02) < 1e-12);
  store.sessionOpened('a1');
  store.mapReceived('a1', map(9, [0.005, 0.004]));
  assert.ok(
    Math.abs(sdScaleOf(store.state) - 0.02) < 1e-12,
    'kept, so the later map looks less uncertain',
  );
  store.sessionOpened('e1');
  assert.equal(sdScaleOf(store.state), 0, 'another session has its own');
});

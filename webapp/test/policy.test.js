import { test } from 'node:test';
import assert from 'node:assert/strict';
import { fieldPrompt, readingGate, StatePolicy } from '../lib/policy.js';
import { waitingText, formatCount, formatMetres, formatNumber } from '../lib/walk-text.js';
import { fromLocal } from '../lib/geo.js';
import { grid, origin } from './newark-field.js';

const session = { maxGpsAccuracyM: 25, grid, obstacles: [{ col: 3, row: 4 }] };
const at = (e, n, accuracyM = 5, extra = {}) => ({
  ...fromLocal(origin, { eastM: e, northM: n }),
  accuracyM,
  ...extra,
});
const ok = { ok: true, message: '' };
// Goal 4: to cell (2, 3), on a route of `cells` cells east along row 3 from there.
const goal4 = (cells) => ({
  seq: 4,
  finished: false,
  waypoint: { col: 2, row: 3 },
  route: Array.from({ length: cells }, (_, i) => ({ col: 2 + i, row: 3 })),
});

test('Get Reading needs a fix within the accuracy limit, on the grid, off obstacles', () => {
  assert.equal(readingGate({ session, fix: at(55, 55) }).ok, true);
  assert.equal(
    readingGate({ session, fix: at(55, 55, 25) }).ok,
    true,
    'the limit itself is allowed',
  );
  assert.equal(readingGate({ session: null, fix: at(55, 55) }).code, 'no_session');
  assert.equal(readingGate({ session, fix: null }).code, 'no_fix');
  const bad = readingGate({ session, fix: at(55, 55, 32.4) });
  assert.equal(bad.code, 'accuracy');
  assert.match(bad.message, /±32 m.*±25 m/);
  assert.equal(readingGate({ session, fix: at(55, 55, NaN) }).code, 'accuracy');
  assert.equal(
    readingGate({ session: { ...session, grid: null }, fix: at(55, 55) }).code,
    'no_grid',
  );
  assert.equal(readingGate({ session, fix: at(155, 55) }).code, 'outside');
  assert.equal(readingGate({ session, fix: at(35, 45) }).code, 'obstacle');
});

test('AgentState: at most once a second, on change, and at least every 10 s', () => {
  const p = new StatePolicy();
  const f0 = at(50, 50, 5, { headingDeg: 10 });
  assert.equal(p.due(0, null), false);
  assert.equal(p.due(0, f0), true, 'the first fix is posted');
  p.posted(0, f0);
  const moved = at(53, 50, 5, { headingDeg: 10 });
  assert.equal(p.due(999, moved), false, 'not twice within a second');
  assert.equal(p.due(1000, moved), true, 'moved 3 m');
  assert.equal(p.due(5000, at(50.4, 50, 5, { headingDeg: 10 })), false, 'GPS noise below 1 m');
  assert.equal(p.due(5000, at(50, 50, 8, { headingDeg: 10 })), true, 'accuracy changed by 3 m');
  assert.equal(p.due(5000, at(50, 50, 5, { headingDeg: 40 })), true, 'turned 30°');
  assert.equal(p.due(5000, at(50, 50, 5, { headingDeg: 355 })), true, 'turned 15° across north');
  assert.equal(p.due(5000, at(50, 50, 5, { headingDeg: 20 })), false, 'turned 10°');
  assert.equal(p.due(5000, at(50, 50, 5)), true, 'lost the compass');
  assert.equal(p.due(9999, f0), false);
  assert.equal(p.due(10000, f0), true, 'heartbeat after 10 s');
});

test('the there-state: no arrow in the target cell, no second prompt until a newer goal', () => {
  const goal = goal4(3);
  const inWaypoint = { inside: true, col: 2, row: 3 };
  const base = { goal, here: inWaypoint, link: 'live', lastReading: null, gate: ok };
  assert.deepEqual(fieldPrompt(base), {
    state: 'go',
    text: 'You are there: take the reading',
    arrow: null,
  });
  assert.equal(fieldPrompt({ ...base, here: { inside: true, col: 0, row: 0 } }).arrow, 'waypoint');
  // A reading in the cell: saved, and no new "take the reading" while goal 4 stands.
  const read = { goalSeq: 4, cell: { col: 2, row: 3 } };
  assert.deepEqual(fieldPrompt({ ...base, lastReading: read }), {
    state: 'saved',
    text: 'Saved — next target coming',
    arrow: null,
  });
  // The planner's answer: a newer goal, even in the same cell, asks again.
  assert.equal(fieldPrompt({ ...base, goal: { ...goal, seq: 5 }, lastReading: read }).state, 'go');
});

test("offline after a reading: the arrow leads to the walk's new cell and the headline counts what waits", () => {
  const read = { goalSeq: 4, cell: { col: 2, row: 3 } };
  const base = {
    goal: goal4(2),
    here: { inside: true, col: 2, row: 3 },
    link: 'offline',
    lastReading: read,
    gate: ok,
  };
  assert.deepEqual(fieldPrompt({ ...base, waiting: 3, walk: { col: 3, row: 3 } }), {
    state: 'saved-offline',
    text: '3 readings wait for the laptop — walk on to a new cell',
    arrow: 'walk',
    target: { col: 3, row: 3 },
  });
  assert.equal(
    fieldPrompt({ ...base, waiting: 1, walk: { col: 3, row: 3 } }).text,
    '1 reading waits for the laptop — walk on to a new cell',
  );
  assert.equal(
    fieldPrompt({ ...base, waiting: 0, walk: { col: 3, row: 3 } }).text,
    'Saved — walk on to a new cell',
    'sent just before the link went: nothing waits',
  );
  // Standing in the new cell: take the reading there.
  assert.deepEqual(
    fieldPrompt({
      ...base,
      here: { inside: true, col: 3, row: 3 },
      waiting: 2,
      walk: { col: 3, row: 3 },
    }),
    {
      state: 'go',
      text: 'You are there: take the reading · 2 readings wait for the laptop',
      arrow: null,
      target: { col: 3, row: 3 },
    },
  );
  // Nothing new is left near the person: no arrow, wait.
  assert.deepEqual(fieldPrompt({ ...base, waiting: 2, walk: null }), {
    state: 'saved-offline',
    text: '2 readings wait for the laptop — no new cell is left near you: wait for the laptop',
    arrow: null,
  });
  // The walk never points at the waypoint just because the reading was taken elsewhere: it is
  // whatever cell walk-offline.js chose.
  const elsewhere = fieldPrompt({
    ...base,
    here: { inside: true, col: 0, row: 0 },
    lastReading: { goalSeq: 4, cell: { col: 0, row: 0 } },
    waiting: 1,
    walk: { col: 1, row: 0 },
  });
  assert.deepEqual([elsewhere.arrow, elsewhere.target], ['walk', { col: 1, row: 0 }]);
  // Online the count is not news (the outbox chip has it); offline the walk to the planner's
  // waypoint says it too.
  assert.equal(
    fieldPrompt({ ...base, link: 'live', waiting: 2 }).text,
    'Saved — next target coming',
  );
  assert.equal(
    fieldPrompt({ ...base, lastReading: null, here: { inside: true, col: 0, row: 0 }, waiting: 2 })
      .text,
    'Walk where the arrow points · 2 readings wait for the laptop',
  );
  assert.equal(
    fieldPrompt({
      ...base,
      lastReading: null,
      here: { inside: true, col: 0, row: 0 },
      link: 'live',
      waiting: 2,
    }).text,
    'Walk where the arrow points',
  );
});

test("the counts follow the browser's language", () => {
  assert.equal(waitingText(0), '');
  assert.equal(waitingText(1, 'en'), '1 reading waits for the laptop');
  assert.equal(waitingText(12, 'en'), '12 readings wait for the laptop');
  assert.equal(waitingText(1234, 'de'), '1.234 readings wait for the laptop');
  assert.equal(formatCount(1234, 'en'), '1,234');
  assert.equal(formatMetres(4.25, 'de'), '4,3 m');
  assert.equal(formatMetres(37.4, 'en'), '37 m');
  assert.equal(formatNumber(0.7, 3, 'fr'), '0,7');
  assert.equal(formatNumber(-40, 3, 'en'), '-40');
});

test('the headline says why nothing can be done: location refused, no goal yet, ended', () => {
  const denied =
    'Location access was refused: allow it for this site in the browser settings, then reload.';
  assert.deepEqual(
    fieldPrompt({
      goal: { seq: 1, waypoint: { col: 0, row: 0 }, route: [] },
      here: null,
      link: 'live',
      lastReading: null,
      gate: { ok: false, message: 'Waiting for a GPS fix…' },
      geoError: denied,
      hasFix: false,
    }),
    { state: 'blocked', text: denied, arrow: null },
  );
  const noGoal = { goal: null, here: null, link: 'live', lastReading: null };
  assert.equal(
    fieldPrompt({ ...noGoal, gate: { ok: true } }).text,
    'Take a first reading where you stand',
  );
  assert.equal(
    fieldPrompt({ ...noGoal, gate: { ok: false, message: 'You are outside the field' } }).text,
    'You are outside the field',
  );
  assert.equal(fieldPrompt({ ...noGoal, gate: { ok: true }, ended: true }).state, 'ended');
});

test('a start spot says so: walk to it, then take the first reading there', () => {
  const spot = {
    seq: 1,
    finished: false,
    startSpot: true,
    waypoint: { col: 7, row: 7 },
    goal: { col: 7, row: 7 },
    route: [{ col: 7, row: 7 }],
  };
  const base = {
    goal: spot,
    here: { inside: true, col: 2, row: 3 },
    link: 'live',
    lastReading: null,
    gate: ok,
  };
  assert.deepEqual(fieldPrompt(base), {
    state: 'walk',
    text: 'Walk to your start spot',
    arrow: 'waypoint',
  });
  assert.deepEqual(
    fieldPrompt({ ...base, here: null }),
    { state: 'walk', text: 'Walk to your start spot', arrow: 'waypoint' },
    'no cell yet',
  );
  assert.deepEqual(
    fieldPrompt({ ...base, here: { inside: false, col: 7, row: 7 } }).text,
    'Walk to your start spot',
    'off the grid is not in the cell',
  );
  assert.deepEqual(fieldPrompt({ ...base, here: { inside: true, col: 7, row: 7 } }), {
    state: 'go',
    text: 'You are at your start spot: take the first reading',
    arrow: null,
  });
  // The rest is as for any goal: saved after the reading, ended, done, refused location.
  const read = { goalSeq: 1, cell: { col: 7, row: 7 } };
  assert.deepEqual(
    fieldPrompt({ ...base, here: { inside: true, col: 7, row: 7 }, lastReading: read }),
    { state: 'saved', text: 'Saved — next target coming', arrow: null },
  );
  assert.equal(fieldPrompt({ ...base, ended: true }).state, 'ended');
  assert.equal(fieldPrompt({ ...base, goal: { ...spot, finished: true } }).state, 'done');
  assert.equal(fieldPrompt({ ...base, hasFix: false, geoError: 'No GPS' }).text, 'No GPS');
  // The next goal, not a start spot, is an ordinary one.
  const next = { ...spot, seq: 2, startSpot: false, waypoint: { col: 8, row: 7 } };
  assert.deepEqual(
    fieldPrompt({ ...base, goal: next, here: { inside: true, col: 7, row: 7 }, lastReading: read }),
    { state: 'walk', text: 'Walk where the arrow points', arrow: 'waypoint' },
  );
  assert.equal(
    fieldPrompt({ ...base, goal: next, here: { inside: true, col: 8, row: 7 }, lastReading: read })
      .text,
    'You are there: take the reading',
  );
});

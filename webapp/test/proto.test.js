import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  num,
  session,
  goal,
  newerGoal,
  mapSummary,
  agentList,
  agentInfo,
  readingList,
  map,
} from '../lib/proto.js';

test('num: proto3 JSON numbers, 64-bit strings, NaN, defaults', () => {
  assert.equal(num('1765760000000'), 1765760000000);
  assert.equal(num(undefined), 0);
  assert.equal(num(undefined, 25), 25);
  assert.ok(Number.isNaN(num('NaN')));
  assert.equal(num('Infinity'), Infinity);
  assert.equal(num('garbage', 7), 7);
});

test('a session with omitted defaults', () => {
  const s = session({ sessionId: 's-1', variable: 'vwc', valueMax: 0.7 });
  assert.equal(s.valueMin, 0);
  assert.equal(s.gridDefined, false);
  assert.equal(s.grid, null);
  assert.equal(s.maxGpsAccuracyM, 25, 'the API default');
  assert.equal(s.readingsMax, 0, 'omitted: not said');
  assert.equal(session({ readings: 7, readingsMax: 20000 }).readingsMax, 20000);
  const g = session({
    gridDefined: true,
    grid: { originLatDeg: 1, originLonDeg: 2, cellSizeM: 10, widthCells: 15, heightCells: 15 },
    obstacles: [{ col: 2 }],
  });
  assert.deepEqual(g.grid, {
    originLatDeg: 1,
    originLonDeg: 2,
    cellSizeM: 10,
    widthCells: 15,
    heightCells: 15,
  });
  assert.deepEqual(g.obstacles, [{ col: 2, row: 0 }]);
});

test('a session\'s start rule and team size: echoed when set, "" and 0 when omitted', () => {
  const none = session({ sessionId: 's-1' });
  assert.equal(none.start, '');
  assert.equal(none.startTeamSize, 0);
  const ring = session({ sessionId: 's-2', start: 'ring:15', startTeamSize: 6 });
  assert.equal(ring.start, 'ring:15');
  assert.equal(ring.startTeamSize, 6);
  assert.equal(
    session({ start: 'users', startTeamSize: '4' }).startTeamSize,
    4,
    'a uint32 sent as a string is a number',
  );
});

test('goals: cells default to 0, seq is a number, positions only when sent', () => {
  const a = goal({
    seq: '18',
    waypoint: { row: 7 },
    waypointLatDeg: 40.76,
    waypointLonDeg: -74.17,
    route: [{}, { col: 1 }],
  });
  assert.equal(a.seq, 18);
  assert.deepEqual(a.waypoint, { col: 0, row: 7 });
  assert.deepEqual(a.waypointPos, { latDeg: 40.76, lonDeg: -74.17 });
  assert.equal(a.goalPos, null);
  assert.deepEqual(a.route, [
    { col: 0, row: 0 },
    { col: 1, row: 0 },
  ]);
  const b = goal({ seq: '9' });
  assert.equal(newerGoal(a, b), a, 'an older goal arriving late does not replace a newer one');
  assert.equal(newerGoal(b, a), a);
  assert.equal(newerGoal(null, b), b);
  assert.equal(newerGoal(a, null), a);
});

test('goals: startSpot is a boolean, false when omitted', () => {
  assert.equal(goal({ seq: '1' }).startSpot, false);
  assert.equal(goal({ seq: '1', startSpot: true }).startSpot, true);
  assert.equal(goal({ seq: '2', startSpot: false }).startSpot, false);
  assert.equal(
    agentList({ agents: [{ agentId: 'a1', goal: { seq: '1', startSpot: true } }] })[0].goal
      .startSpot,
    true,
  );
});

test('map summaries, maps, agents and readings', () => {
  assert.deepEqual(
    mapSummary({ version: '41', cellsSampled: 12, meanVariance: 0.002 }).version,
    41,
  );
  assert.ok(Number.isNaN(mapSummary({}).meanVariance), 'no mean variance is not zero variance');
  assert.equal(mapSummary({}).neighbourhoodNmax, 0, 'absent: kriged from every reading');
  assert.equal(map({ widthCells: 1, heightCells: 1, neighbourhoodNmax: 64 }).neighbourhoodNmax, 64);
  const mm = map({ widthCells: 2, heightCells: 2, estimate: [1, 2, 3] });
  assert.equal(mm.estimate.length, 4);
  assert.ok(Number.isNaN(mm.estimate[3]));
  const agents = agentList({
    agents: [{ agentId: 'a1', lastSeenUnixMs: '5', fix: { latDeg: 1, lonDeg: 2, accuracyM: 3 } }],
  });
  assert.equal(agents[0].lastSeenUnixMs, 5);
  assert.equal(agents[0].readings, 0);
  assert.deepEqual(agentList({}), []);
  const r = readingList({
    readings: [{ readingId: 'x', index: '3', sensor: { sensorId: 'S', vwcM3m3: 0.2 } }],
    nextAfter: '3',
  });
  assert.equal(r.nextAfter, 3);
  assert.deepEqual(r.readings[0].sensor, {
    vwcM3m3: 0.2,
    temperatureC: null,
    ecUsCm: null,
    sensorId: 'S',
  });
});

test('a person outside the field has no cell, not (0, 0)', () => {
  const outside = agentInfo({ agentId: 'a1', fix: { latDeg: 40.7, lonDeg: -74.1, accuracyM: 4 } });
  assert.equal(outside.cell, null);
  assert.notEqual(outside.fix, null);
  const inside = agentInfo({ agentId: 'a2', cell: { col: 0, row: 3 } });
  assert.deepEqual(inside.cell, { col: 0, row: 3 });
});

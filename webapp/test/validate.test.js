import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import {
  displayNameError,
  parseManualValue,
  makeReadingId,
  isReadingId,
  parseJoinFragment,
  buildCreateSessionRequest,
  formatFingerprint,
  isStartRule,
  VARIABLES,
} from '../lib/validate.js';

test('display names: 1 to 32 printable characters', () => {
  assert.equal(displayNameError('Ana'), null);
  assert.equal(displayNameError('Zoë 🌱'), null);
  assert.equal(displayNameError('x'.repeat(32)), null);
  assert.match(displayNameError(''), /Enter a name/);
  assert.match(displayNameError('   '), /Enter a name/);
  assert.match(displayNameError('x'.repeat(33)), /longer than 32/);
  assert.match(displayNameError('a\u0007b'), /printed/);
  assert.equal(displayNameError('🌱'.repeat(32)), null, 'characters, not UTF-16 units');
});

const vwc = { valueMin: 0, valueMax: 0.7, unit: 'm3/m3' };

test('manual values: decimal point or comma, inside the session range', () => {
  assert.deepEqual(parseManualValue('0.284', vwc), { value: 0.284 });
  assert.deepEqual(parseManualValue(' 0,31 ', vwc), { value: 0.31 });
  assert.deepEqual(parseManualValue('.5', vwc), { value: 0.5 });
  assert.deepEqual(parseManualValue('0', vwc), { value: 0 });
  assert.deepEqual(parseManualValue('0.7', vwc), { value: 0.7 });
  assert.match(parseManualValue('', vwc).error, /Enter the value/);
  assert.match(parseManualValue('abc', vwc).error, /not a number/);
  assert.match(parseManualValue('0.3.1', vwc).error, /not a number/);
  assert.match(parseManualValue('Infinity', vwc).error, /not a number/);
  assert.match(parseManualValue('1e400', vwc).error, /not a finite number/);
  assert.match(parseManualValue('0.71', vwc).error, /between 0 and 0\.7 m3\/m3/);
  assert.match(parseManualValue('-0.01', vwc).error, /between/);
  assert.deepEqual(parseManualValue('-12.5', { valueMin: -40, valueMax: 60 }), { value: -12.5 });
});

test('reading ids are unique per agent and counter, and valid for the gateway', () => {
  const id = makeReadingId('a3', 17, () => 0.5);
  assert.equal(id, 'a3-000017-8000');
  assert.ok(isReadingId(id));
  assert.ok(isReadingId(makeReadingId('agent with spaces/?', 1234567, Math.random)));
  assert.notEqual(
    makeReadingId('a3', 17, () => 0.1),
    makeReadingId('a3', 17, () => 0.2),
  );
  assert.ok(!isReadingId(''));
  assert.ok(!isReadingId('a b'));
  assert.ok(!isReadingId('x'.repeat(129)));
});

test('the join fragment gives session and token', () => {
  assert.deepEqual(parseJoinFragment('#s=s-8f3a9c&t=5d1e00'), {
    sessionId: 's-8f3a9c',
    joinToken: '5d1e00',
  });
  assert.deepEqual(parseJoinFragment(''), { sessionId: '', joinToken: '' });
  assert.deepEqual(parseJoinFragment('#t=abc'), { sessionId: '', joinToken: 'abc' });
});

const form = {
  name: 'Branch Brook, morning',
  variable: 'vwc',
  unit: 'm3/m3',
  valueMin: '0',
  valueMax: '0.7',
  cellSizeM: '10',
  widthCells: '15',
  heightCells: '15',
  strategy: 'sbs',
  maxGpsAccuracyM: '25',
  placement: 'centre',
  readingBudget: '',
};

test('a centred session request is the one docs/api.md shows', () => {
  const { request, errors } = buildCreateSessionRequest(form);
  assert.deepEqual(errors, {});
  assert.deepEqual(request, {
    name: 'Branch Brook, morning',
    variable: 'vwc',
    unit: 'm3/m3',
    valueMin: 0,
    valueMax: 0.7,
    centreOnFirstAgent: true,
    cellSizeM: 10,
    widthCells: 15,
    heightCells: 15,
    strategy: 'sbs',
    maxGpsAccuracyM: 25,
  });
});

test('a fixed origin gives a grid; a budget is sent when set', () => {
  const { request } = buildCreateSessionRequest({
    ...form,
    placement: 'fixed',
    originLatDeg: '40.7636',
    originLonDeg: '-74.1721',
    readingBudget: '12',
  });
  assert.deepEqual(request.grid, {
    originLatDeg: 40.7636,
    originLonDeg: -74.1721,
    cellSizeM: 10,
    widthCells: 15,
    heightCells: 15,
  });
  assert.equal(request.centreOnFirstAgent, undefined);
  assert.equal(request.readingBudget, 12);
});

test('the form refuses what the gateway refuses, naming each field', () => {
  const cases = [
    [{ name: '' }, 'name'],
    [{ name: 'x'.repeat(65) }, 'name'],
    [{ valueMin: '1', valueMax: '1' }, 'valueMax'],
    [{ valueMin: 'a' }, 'valueMin'],
    [{ cellSizeM: '0.4' }, 'cellSizeM'],
    [{ cellSizeM: '1001' }, 'cellSizeM'],
    [{ widthCells: '1' }, 'widthCells'],
    [{ heightCells: '1001' }, 'heightCells'],
    [{ widthCells: '2.5' }, 'widthCells'],
    [{ maxGpsAccuracyM: '0' }, 'maxGpsAccuracyM'],
    [{ variable: 'soil moisture' }, 'variable'],
    [{ readingBudget: '-1' }, 'readingBudget'],
    [{ placement: 'fixed', originLatDeg: '91', originLonDeg: '0' }, 'originLatDeg'],
    [{ placement: 'fixed', originLatDeg: '0', originLonDeg: '' }, 'originLonDeg'],
  ];
  for (const [change, field] of cases) {
    const { request, errors } = buildCreateSessionRequest({ ...form, ...change });
    assert.equal(request, null, JSON.stringify(change));
    assert.deepEqual(Object.keys(errors), [field], JSON.stringify(change));
  }
  assert.deepEqual(
    buildCreateSessionRequest({ ...form, cellSizeM: '0.5', widthCells: '1000' }).errors,
    {},
  );
});

test('the pH preset: the whole pH scale, and a session the gateway takes', () => {
  assert.deepEqual(VARIABLES.ph, { unit: 'pH', valueMin: 0, valueMax: 14, label: 'Soil pH' });
  const ph = VARIABLES.ph;
  const { request, errors } = buildCreateSessionRequest({
    ...form,
    variable: 'ph',
    unit: ph.unit,
    valueMin: String(ph.valueMin),
    valueMax: String(ph.valueMax),
  });
  assert.deepEqual(errors, {});
  assert.deepEqual(
    [request.variable, request.unit, request.valueMin, request.valueMax],
    ['ph', 'pH', 0, 14],
  );
  assert.deepEqual(parseManualValue('6,5', ph), { value: 6.5 });
  assert.match(parseManualValue('14.5', ph).error, /between 0 and 14 pH/);
});

test('the dashboard offers every preset in its variable list, and "another"', () => {
  const html = readFileSync(new URL('../index.html', import.meta.url), 'utf8');
  const select = /<select name="variable">([\s\S]*?)<\/select>/.exec(html)[1];
  const offered = [...select.matchAll(/<option value="([^"]*)"/g)].map((m) => m[1]);
  assert.deepEqual(offered, [...Object.keys(VARIABLES), 'custom']);
  for (const [name, v] of Object.entries(VARIABLES)) {
    assert.ok(/^[a-z][a-z0-9_]{0,31}$/.test(name), `${name} is also a sensor channel name`);
    assert.ok(v.valueMin < v.valueMax && [...v.unit].length <= 16 && v.label, name);
  }
});

// As GET /api/v1/strategies may give them; the form knows no names of its own.
const strategies = ['sbs', 'ptp', 'spiral', 'wander', 'coverage', 'max-variance', 'external'];

test("with the gateway's list, a strategy it does not name is a form error listing its names", () => {
  const { request, errors } = buildCreateSessionRequest(
    { ...form, strategy: 'greedy' },
    { strategies },
  );
  assert.equal(request, null);
  assert.deepEqual(Object.keys(errors), ['strategy']);
  assert.match(errors.strategy, /sbs, ptp, spiral, wander, coverage, max-variance, external/);
  for (const name of strategies) {
    const r = buildCreateSessionRequest({ ...form, strategy: name }, { strategies });
    assert.deepEqual(r.errors, {}, name);
    assert.equal(r.request.strategy, name);
  }
  // A name that appeared in the gateway is taken without any change here.
  assert.equal(
    buildCreateSessionRequest({ ...form, strategy: 'newest' }, { strategies: ['newest'] }).request
      .strategy,
    'newest',
  );
  assert.match(
    buildCreateSessionRequest({ ...form, strategy: 'sbs' }, { strategies: ['newest'] }).errors
      .strategy,
    /one of newest\./,
  );
});

test('without the list (it could not be loaded) the strategy goes to the gateway to judge', () => {
  for (const options of [undefined, {}, { strategies: [] }, { strategies: null }]) {
    const { request, errors } = buildCreateSessionRequest({ ...form, strategy: 'greedy' }, options);
    assert.deepEqual(errors, {}, JSON.stringify(options));
    assert.equal(request.strategy, 'greedy');
  }
});

test('an empty strategy is left out, so the gateway chooses its default', () => {
  for (const strategy of ['', '  ', undefined]) {
    for (const options of [{ strategies }, {}]) {
      const { request, errors } = buildCreateSessionRequest({ ...form, strategy }, options);
      assert.deepEqual(errors, {});
      assert.equal('strategy' in request, false, JSON.stringify({ strategy, options }));
    }
  }
});

test('a start rule and its team size are sent only when set', () => {
  const plain = buildCreateSessionRequest({ ...form, start: '', startTeamSize: '4' }).request;
  assert.equal('start' in plain, false, 'none: the planner decides, as before');
  assert.equal('startTeamSize' in plain, false);
  assert.equal(
    'start' in buildCreateSessionRequest(form).request,
    false,
    'a form without the field',
  );
  const users = buildCreateSessionRequest({ ...form, start: 'users', startTeamSize: '9' }).request;
  assert.equal(users.start, 'users');
  assert.equal('startTeamSize' in users, false, "users' choice lays out no spots");
  const ring = buildCreateSessionRequest({ ...form, start: 'ring', startTeamSize: '6' });
  assert.deepEqual(ring.errors, {});
  assert.equal(ring.request.start, 'ring');
  assert.equal(ring.request.startTeamSize, 6);
  const dflt = buildCreateSessionRequest({ ...form, start: 'centre', startTeamSize: '' }).request;
  assert.equal(dflt.start, 'centre');
  assert.equal('startTeamSize' in dflt, false, "empty: the gateway's default of 4");
  assert.equal(
    buildCreateSessionRequest({ ...form, start: 'edges', startTeamSize: '1' }).request
      .startTeamSize,
    1,
  );
  assert.equal(
    buildCreateSessionRequest({ ...form, start: 'spread', startTeamSize: '256' }).request
      .startTeamSize,
    256,
  );
  assert.equal(
    buildCreateSessionRequest({ ...form, start: 'ring:15', startTeamSize: '4' }).request.start,
    'ring:15',
  );
});

test('the start refuses what the gateway refuses', () => {
  const cases = [
    [{ start: 'middle' }, 'start'],
    [{ start: 'file:starts.csv' }, 'start'],
    [{ start: 'ring:' }, 'start'],
    [{ start: 'ring:0' }, 'start'],
    [{ start: 'ring:-3' }, 'start'],
    [{ start: 'ring:x' }, 'start'],
    [{ start: 'Centre' }, 'start'],
    [{ start: 'ring', startTeamSize: '0' }, 'startTeamSize'],
    [{ start: 'random', startTeamSize: '257' }, 'startTeamSize'],
    [{ start: 'centre', startTeamSize: '2.5' }, 'startTeamSize'],
    [{ start: 'centre', startTeamSize: 'four' }, 'startTeamSize'],
  ];
  for (const [change, field] of cases) {
    const { request, errors } = buildCreateSessionRequest({ ...form, ...change });
    assert.equal(request, null, JSON.stringify(change));
    assert.deepEqual(Object.keys(errors), [field], JSON.stringify(change));
  }
  assert.deepEqual(
    buildCreateSessionRequest({ ...form, start: 'users', startTeamSize: '0' }).errors,
    {},
    'the team size is not asked without a rule',
  );
});

test('start rules: the five names and ring:R', () => {
  for (const rule of ['centre', 'edges', 'random', 'spread', 'ring', 'ring:15', 'ring:2.5'])
    assert.ok(isStartRule(rule), rule);
  for (const other of [
    '',
    'users',
    'ring:',
    'ring:0',
    'ring:1e6',
    'ring:15x',
    'file:a.csv',
    undefined,
  ])
    assert.ok(!isStartRule(other), String(other));
});

test('fingerprints are shown as byte pairs; anything but 32 bytes is treated as absent', () => {
  const hex = 'ab'.repeat(32);
  assert.equal(formatFingerprint(hex), Array(32).fill('AB').join(':'));
  assert.equal(formatFingerprint(Array(32).fill('ab').join(':')), Array(32).fill('AB').join(':'));
  assert.equal(formatFingerprint(undefined), '');
  assert.equal(formatFingerprint('abcd'), '');
});

import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  parseStrategyList,
  strategyNames,
  strategyOptions,
  SERVER_DEFAULT_TEXT,
} from '../lib/dashboard-strategies.js';

// An answer of GET /api/v1/strategies: false flags are left out, and the order is the gateway's.
const answer = {
  strategies: [
    {
      name: 'sbs',
      label: 'SBS',
      summary: "Score-Biased Search: the paper's algorithm",
      usesMap: true,
    },
    { name: 'ptp', label: 'PtP', summary: 'point to point', usesMap: true },
    {
      name: 'spiral',
      label: 'Spiral',
      summary: 'one person, an outward spiral from the centre',
      singleAgent: true,
    },
    { name: 'wander', label: 'Wander', summary: 'a random walk' },
    { name: 'coverage', label: 'Coverage', summary: 'every cell once' },
    { name: 'max-variance', label: 'Max variance', summary: 'where the map is least sure' },
    { name: 'external', label: 'External', summary: 'goals from another program', external: true },
  ],
  defaultStrategy: 'sbs',
};

test("the list keeps the gateway's order, with absent flags false", () => {
  const list = parseStrategyList(answer);
  assert.deepEqual(
    list.strategies.map((s) => s.name),
    ['sbs', 'ptp', 'spiral', 'wander', 'coverage', 'max-variance', 'external'],
  );
  assert.equal(list.defaultStrategy, 'sbs');
  assert.deepEqual(list.strategies[0], {
    name: 'sbs',
    label: 'SBS',
    summary: "Score-Biased Search: the paper's algorithm",
    usesMap: true,
    singleAgent: false,
    external: false,
  });
  assert.deepEqual(list.strategies[2], {
    name: 'spiral',
    label: 'Spiral',
    summary: 'one person, an outward spiral from the centre',
    usesMap: false,
    singleAgent: true,
    external: false,
  });
  assert.equal(list.strategies[6].external, true);
  assert.deepEqual(strategyNames(list), [
    'sbs',
    'ptp',
    'spiral',
    'wander',
    'coverage',
    'max-variance',
    'external',
  ]);
});

test('unknown names and fields are taken: the gateway decides what exists', () => {
  const list = parseStrategyList({
    strategies: [{ name: 'tomorrow', weight: 3 }],
    defaultStrategy: 'tomorrow',
    version: 2,
  });
  assert.deepEqual(list, {
    strategies: [
      {
        name: 'tomorrow',
        label: 'tomorrow',
        summary: '',
        usesMap: false,
        singleAgent: false,
        external: false,
      },
    ],
    defaultStrategy: 'tomorrow',
  });
  assert.equal(
    parseStrategyList({ strategies: [{ name: 'a' }] }).defaultStrategy,
    '',
    'no default named',
  );
});

test('an answer of another shape is refused whole', () => {
  const bad = [
    null,
    undefined,
    'sbs',
    42,
    [],
    {},
    { strategies: 'sbs' },
    { strategies: {} },
    { strategies: [] },
    { strategies: ['sbs'] },
    { strategies: [null] },
    { strategies: [{}] },
    { strategies: [{ name: '' }] },
    { strategies: [{ name: 7 }] },
    { strategies: [{ name: 'a' }, { name: 'a' }] },
    { strategies: [{ name: 'a', label: 3 }] },
    { strategies: [{ name: 'a', summary: {} }] },
    { strategies: [{ name: 'a', usesMap: 'yes' }] },
    { strategies: [{ name: 'a', external: 1 }] },
    { strategies: [{ name: 'a' }], defaultStrategy: 'b' },
    { strategies: [{ name: 'a' }], defaultStrategy: 1 },
    // The body api.js gives for an answer that was not JSON.
    { error: '<html>502 Bad Gateway</html>' },
  ];
  for (const json of bad)
    assert.throws(() => parseStrategyList(json), TypeError, JSON.stringify(json));
});

test('the options follow the list, each named with its summary, the default chosen', () => {
  const options = strategyOptions(parseStrategyList(answer));
  assert.deepEqual(
    options.map((o) => o.value),
    ['sbs', 'ptp', 'spiral', 'wander', 'coverage', 'max-variance', 'external'],
  );
  assert.equal(options[0].text, "sbs: Score-Biased Search: the paper's algorithm");
  assert.equal(options[2].text, 'spiral: one person, an outward spiral from the centre');
  assert.deepEqual(
    options.filter((o) => o.selected).map((o) => o.value),
    ['sbs'],
  );
  const other = strategyOptions(parseStrategyList({ ...answer, defaultStrategy: 'wander' }));
  assert.deepEqual(
    other.filter((o) => o.selected).map((o) => o.value),
    ['wander'],
  );
  assert.equal(
    strategyOptions(
      parseStrategyList({ strategies: [{ name: 'bare' }], defaultStrategy: 'bare' }),
    )[0].text,
    'bare',
    'no summary: the name alone',
  );
});

test('a choice already made stays when the list comes again', () => {
  const list = parseStrategyList(answer);
  assert.deepEqual(
    strategyOptions(list, { current: 'spiral' })
      .filter((o) => o.selected)
      .map((o) => o.value),
    ['spiral'],
  );
  assert.deepEqual(
    strategyOptions(list, { current: 'gone' })
      .filter((o) => o.selected)
      .map((o) => o.value),
    ['sbs'],
    'a name no longer offered gives way to the default',
  );
});

test('without a default, an empty option comes first so that no name is sent unasked', () => {
  const options = strategyOptions(parseStrategyList({ strategies: answer.strategies }));
  assert.deepEqual(options[0], { value: '', text: SERVER_DEFAULT_TEXT, selected: true });
  assert.deepEqual(
    options.slice(1).map((o) => o.value),
    strategyNames(parseStrategyList(answer)),
  );
  assert.ok(options.slice(1).every((o) => !o.selected));
});

test("with no list (it could not be loaded) only the gateway's default is offered", () => {
  for (const list of [null, undefined]) {
    assert.deepEqual(strategyOptions(list), [
      { value: '', text: SERVER_DEFAULT_TEXT, selected: true },
    ]);
    assert.deepEqual(strategyNames(list), []);
  }
});

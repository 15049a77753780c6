import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  takeLaptopKey,
  isKeyRefused,
  headerStatus,
  healthWarning,
  KEY_REFUSED_TEXT,
  KEY_REFUSED_BADGE,
} from '../lib/dashboard-key.js';
import { DashboardStore, initialDashboardState, progressBadge } from '../lib/dashboard-state.js';
import { Api } from '../lib/api.js';

test("the laptop key is taken out of a link's fragment, the rest kept", () => {
  assert.deepEqual(takeLaptopKey('#laptop=abc123'), { key: 'abc123', session: null, rest: '' });
  assert.deepEqual(takeLaptopKey('#laptop=abc&session=s-1'), {
    key: 'abc',
    session: 's-1',
    rest: '#session=s-1',
  });
  assert.deepEqual(takeLaptopKey('#session=s-2'), {
    key: null,
    session: 's-2',
    rest: '#session=s-2',
  });
  assert.deepEqual(takeLaptopKey(''), { key: null, session: null, rest: '' });
  assert.deepEqual(
    takeLaptopKey('#laptop='),
    { key: null, session: null, rest: '' },
    'an empty key is none',
  );
  assert.deepEqual(takeLaptopKey(undefined), { key: null, session: null, rest: '' });
});

test('only "unknown token" on a 401 is a refused key', () => {
  assert.equal(isKeyRefused(401, { error: 'unknown token' }), true);
  assert.equal(isKeyRefused(401, { error: 'Unknown token: it may have been revoked' }), true);
  assert.equal(
    isKeyRefused(401, { error: "the laptop's listener needs the laptop key: …" }),
    false,
    'no key sent',
  );
  assert.equal(isKeyRefused(403, { error: 'unknown token' }), false);
  assert.equal(isKeyRefused(401, {}), false);
  assert.equal(isKeyRefused(401, null), false);
});

test('a refused key: the store remembers it, a new key clears it, the same key again does not', () => {
  const store = new DashboardStore(initialDashboardState('old-key'));
  const names = [];
  store.subscribe((s, prev, name) => names.push(name));
  assert.equal(store.laptopKeyRefused(), true);
  assert.equal(store.state.keyRefused, true);
  assert.equal(store.laptopKeyRefused(), false, 'already known');
  assert.equal(store.laptopKeyOpened('old-key'), false, 'the same link again: still refused');
  assert.equal(store.state.keyRefused, true);
  assert.equal(store.laptopKeyOpened('  '), false);
  assert.equal(store.laptopKeyOpened(' new-key '), true);
  assert.deepEqual([store.state.adminToken, store.state.keyRefused], ['new-key', false]);
  store.laptopKeyRefused();
  store.adminTokenSet('typed');
  assert.deepEqual(
    [store.state.adminToken, store.state.keyRefused],
    ['typed', false],
    'a typed key is tried afresh',
  );
  assert.deepEqual(names, [
    'laptopKeyRefused',
    'laptopKeyOpened',
    'laptopKeyRefused',
    'adminTokenSet',
  ]);
  // Without a key of its own the page used a join token: that refusal is not a restart.
  const joinOnly = new DashboardStore(initialDashboardState(''));
  assert.equal(joinOnly.laptopKeyRefused(), false);
  assert.equal(joinOnly.state.keyRefused, false);
});

test('the header and the progress badge agree: a refused key is neither "ok" nor "offline"', () => {
  const health = { status: 'ok', version: '0.1.0', uptimeS: '42', journalPending: 0 };
  assert.deepEqual(headerStatus(undefined), { text: 'gateway …', kind: '', detail: '' });
  assert.equal(headerStatus(null).text, 'gateway unreachable');
  assert.deepEqual(headerStatus(health), {
    text: 'gateway ok',
    kind: 'ok',
    detail: 'v0.1.0 · up 42 s',
  });
  assert.deepEqual(
    headerStatus({ status: 'degraded', uptimeS: 3, journalPending: '2', problems: ['no planner'] }),
    {
      text: 'gateway degraded',
      kind: 'warn',
      detail: 'up 3 s · 2 readings not yet recorded · no planner',
    },
  );
  const refused = headerStatus(health, { keyRefused: true });
  assert.equal(refused.kind, 'bad');
  assert.match(refused.text, /restarted/);
  assert.doesNotMatch(refused.text, /\bok\b/);
  assert.match(
    refused.detail,
    /^new key needed: open the link `bionic up` printed last · v0\.1\.0/,
  );
  assert.equal(
    headerStatus(null, { keyRefused: true }).text,
    'gateway unreachable',
    'a gateway that is down is down',
  );
  assert.deepEqual(progressBadge('offline', { endedUnixMs: 0 }, { keyRefused: true }), {
    text: KEY_REFUSED_BADGE,
    kind: 'bad',
  });
  assert.deepEqual(progressBadge('offline', { endedUnixMs: 5 }, { keyRefused: true }), {
    text: KEY_REFUSED_BADGE,
    kind: 'bad',
  });
  assert.deepEqual(progressBadge('offline', null), { text: 'offline', kind: 'bad' });
  assert.match(KEY_REFUSED_TEXT, /restarted/);
  assert.match(KEY_REFUSED_TEXT, /`bionic up` printed last/);
  assert.doesNotMatch(KEY_REFUSED_TEXT, /unknown token|offline/);
});

test('health is kept as the gateway answered, null when it did not', () => {
  const store = new DashboardStore();
  assert.equal(store.state.health, undefined);
  store.healthReceived({ status: 'ok' });
  assert.equal(store.state.health.status, 'ok');
  store.healthReceived(null);
  assert.equal(store.state.health, null);
});

test('a warning of the gateway is shown beside an ok pill, not as a problem', () => {
  const health = { status: 'ok', problems: [], warnings: ["the join link names the laptop 'vm'"] };
  assert.equal(headerStatus(health).kind, 'ok');
  assert.equal(healthWarning(health), "the join link names the laptop 'vm'");
  assert.equal(healthWarning({ status: 'ok' }), '');
  assert.equal(healthWarning(null), '');
});

test('a refusal of the key the page used before a new link was opened does not refuse the new one', async () => {
  const store = new DashboardStore(initialDashboardState('old-key'));
  // A request sent with the old key is still on its way when the new link is opened.
  const answer = { status: 401, text: async () => '{"error": "unknown token"}', headers: null };
  const api = new Api({ token: 'old-key', fetch: async () => answer });
  const inFlight = api.get('/api/v1/sessions').catch((error) => error);
  assert.equal(store.laptopKeyOpened('new-key'), true);
  const error = await inFlight;
  assert.equal(error.token, 'old-key', 'the error says which key was refused');
  assert.equal(isKeyRefused(error.status, { error: error.message }), true);
  assert.equal(store.laptopKeyRefused(error.token), false);
  assert.equal(store.state.keyRefused, false, 'the new key is not taken for refused');
  assert.equal(store.laptopKeyRefused('new-key'), true, 'the new key refused in turn');
  assert.equal(store.state.keyRefused, true);
});

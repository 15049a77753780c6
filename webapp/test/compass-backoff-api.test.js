import { test } from 'node:test';
import assert from 'node:assert/strict';
import { headingFromEvent, compassPlan, compassText } from '../lib/compass.js';
import { Backoff } from '../lib/backoff.js';
import { Api, sessionPath } from '../lib/api.js';

test('heading: iOS webkitCompassHeading, Android absolute alpha, relative alpha refused', () => {
  assert.equal(
    headingFromEvent({ type: 'deviceorientation', webkitCompassHeading: 271, alpha: 12 }),
    271,
  );
  assert.equal(
    headingFromEvent({ type: 'deviceorientationabsolute', alpha: 90, absolute: true }),
    270,
  );
  assert.equal(headingFromEvent({ type: 'deviceorientationabsolute', alpha: 0 }), 0);
  assert.equal(headingFromEvent({ type: 'deviceorientation', alpha: 300, absolute: true }), 60);
  assert.equal(headingFromEvent({ type: 'deviceorientation', alpha: 300, absolute: false }), null);
  assert.equal(headingFromEvent({ type: 'deviceorientationabsolute', alpha: null }), null);
  assert.equal(
    headingFromEvent({ type: 'deviceorientation', webkitCompassHeading: -1 }),
    null,
    'iOS: -1 while uncalibrated',
  );
  assert.equal(headingFromEvent(null), null);
});

test('compass plan by browser', () => {
  function WithPermission() {}
  WithPermission.requestPermission = async () => 'granted';
  assert.deepEqual(
    compassPlan({ DeviceOrientationEvent: WithPermission, ondeviceorientation: null }),
    { events: ['deviceorientation'], needsPermission: true },
    'iOS Safari',
  );
  assert.deepEqual(
    compassPlan({
      DeviceOrientationEvent: WithPermission,
      ondeviceorientation: null,
      ondeviceorientationabsolute: null,
    }),
    { events: ['deviceorientationabsolute'], needsPermission: true },
    'recent Chrome',
  );
  assert.deepEqual(
    compassPlan({ DeviceOrientationEvent: function () {}, ondeviceorientationabsolute: null }),
    { events: ['deviceorientationabsolute'], needsPermission: false },
    'older Chrome on Android',
  );
  assert.deepEqual(
    compassPlan({ DeviceOrientationEvent: function () {}, ondeviceorientation: null }),
    { events: ['deviceorientation'], needsPermission: false },
    'Firefox',
  );
  assert.deepEqual(compassPlan({}), { events: [], needsPermission: false });
});

test('the compass line says why the arrow is north-up once, and that a reload asks again after a refusal', () => {
  const refused = compassText({ heading: null, compass: 'refused', note: 'compass refused' });
  assert.equal(
    refused,
    'compass refused: the arrow is north-up; reload the page to be asked again',
  );
  assert.equal(refused.match(/north-up/g).length, 1, 'said once');
  assert.equal(
    compassText({
      heading: null,
      compass: 'refused',
      note: 'compass unavailable (NotAllowedError)',
    }),
    'compass unavailable (NotAllowedError): the arrow is north-up; reload the page to be asked again',
  );
  assert.equal(
    compassText({ heading: null, compass: 'refused' }),
    'compass refused: the arrow is north-up; reload the page to be asked again',
  );
  assert.equal(
    compassText({ heading: null, compass: 'none', note: '' }),
    'no compass: the arrow is north-up',
  );
  assert.equal(
    compassText({ heading: null, compass: 'waiting', note: 'tap anywhere to allow the compass' }),
    'tap anywhere to allow the compass; until then the arrow is north-up',
  );
  assert.equal(
    compassText({ heading: null, compass: 'waiting' }),
    'no compass heading yet: the arrow is north-up',
  );
  assert.equal(
    compassText({ heading: 12, compass: 'refused', note: '' }),
    '',
    'a heading: nothing to say',
  );
  assert.equal(
    compassText({
      heading: 0,
      compass: 'waiting',
      note: 'calibrate: move the phone in a figure of eight',
    }),
    'calibrate: move the phone in a figure of eight',
  );
});

test('backoff doubles to its cap and jitter only shortens', () => {
  const b = new Backoff({ initialMs: 1000, factor: 2, maxMs: 30000, jitter: 0.2 }, () => 0);
  assert.deepEqual(
    [1, 2, 3, 4, 5, 6, 7].map(() => b.next()),
    [1000, 2000, 4000, 8000, 16000, 30000, 30000],
  );
  b.reset();
  assert.equal(b.next(), 1000);
  assert.equal(
    Backoff.delayFor(1, {}, () => 0.999),
    800,
  );
  assert.equal(
    Backoff.delayFor(5000, {}, () => 0),
    30000,
    'no overflow after thousands of failures',
  );
  assert.throws(() => new Backoff({ maxMs: 10, initialMs: 100 }), RangeError);
});

test('Api: bearer token, JSON body, errors as values, 2xx helpers', async () => {
  const calls = [];
  const fetch = async (url, init) => {
    calls.push({ url, init });
    const status = url.endsWith('/missing') ? 404 : 201;
    const text = status === 404 ? '{"error":"no such session"}' : '{"agentId":"a1"}';
    return { status, text: async () => text, headers: { get: () => null } };
  };
  const api = new Api({ fetch, token: 'join' });
  const r = await api.request('POST', sessionPath('s 1', 'agents'), {
    body: { displayName: 'Ana' },
  });
  assert.equal(calls[0].url, '/api/v1/sessions/s%201/agents');
  assert.equal(calls[0].init.headers.Authorization, 'Bearer join');
  assert.equal(calls[0].init.headers['Content-Type'], 'application/json');
  assert.equal(calls[0].init.body, '{"displayName":"Ana"}');
  assert.deepEqual(r, { status: 201, body: { agentId: 'a1' }, retryAfterS: undefined });
  await assert.rejects(
    api.get('/missing'),
    (e) => e.status === 404 && e.message === 'no such session',
  );
  await api.withToken('').request('GET', '/x');
  assert.equal(calls.at(-1).init.headers.Authorization, undefined);
});

test('Api: Retry-After is read as seconds; a body that is not JSON becomes the error text', async () => {
  const fetch = async () => ({
    status: 429,
    text: async () => 'slow down',
    headers: { get: (name) => (name === 'Retry-After' ? '3' : null) },
  });
  const r = await new Api({ fetch }).request('POST', '/x', { bodyText: '{"a":1}' });
  assert.deepEqual(r, { status: 429, body: { error: 'slow down' }, retryAfterS: 3 });
});

test('Api: a request that hangs is aborted after the timeout', async () => {
  const fetch = (url, init) =>
    new Promise((resolve, reject) => {
      init.signal.addEventListener('abort', () => reject(new Error('aborted')));
    });
  await assert.rejects(new Api({ fetch, timeoutMs: 20 }).request('GET', '/slow'), /aborted/);
});

test('fetchNewestMap: fetches again while older than announced, at most `tries` times', async () => {
  const { fetchNewestMap } = await import('../lib/api.js');
  const answers = [];
  const api = {
    calls: 0,
    async request(method, path) {
      this.calls += 1;
      assert.equal(method, 'GET');
      assert.equal(path, '/api/v1/sessions/s%201/map');
      const next = answers.shift();
      if (next instanceof Error) throw next;
      return next;
    },
  };
  const map = (version) => ({ status: 200, body: { version: String(version) } });

  answers.push(map(3), map(5));
  let newest = await fetchNewestMap(api, 's 1', () => 5);
  assert.equal(newest.version, 5);
  assert.equal(api.calls, 2);

  api.calls = 0;
  answers.push(map(1), map(1), map(1), map(9));
  newest = await fetchNewestMap(api, 's 1', () => 4, 3);
  assert.equal(newest.version, 1, 'gives up after three tries');
  assert.equal(api.calls, 3);
  answers.length = 0;

  answers.push({ status: 404, body: {} });
  assert.equal(await fetchNewestMap(api, 's 1', () => 0), null);
  answers.push(map(2), new Error('network down'));
  assert.equal((await fetchNewestMap(api, 's 1', () => 7)).version, 2, 'keeps what it had');
  answers.push(new Error('network down'));
  await assert.rejects(
    fetchNewestMap(api, 's 1', () => 7),
    /network down/,
  );
  answers.push(map(2));
  assert.equal(
    (await fetchNewestMap(api, 's 1', () => -Infinity)).version,
    2,
    'nothing announced: one fetch',
  );
});

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { EventStream, CONNECTING, OPEN, CLOSED } from '../lib/events.js';
import { FakeClock } from './fake-clock.js';

// An EventSource stand-in the test drives by hand.
function fakeEventSourceClass() {
  const made = [];
  class FakeEventSource {
    constructor(url) {
      this.url = url;
      this.readyState = CONNECTING;
      this.listeners = new Map();
      this.closed = false;
      made.push(this);
    }
    addEventListener(type, fn) {
      this.listeners.set(type, [...(this.listeners.get(type) ?? []), fn]);
    }
    close() {
      this.closed = true;
      this.readyState = CLOSED;
    }
    open() {
      this.readyState = OPEN;
      this.onopen?.();
    }
    emit(type, data, lastEventId = '') {
      for (const fn of this.listeners.get(type) ?? []) fn({ data, lastEventId });
    }
    fail(readyState) {
      this.readyState = readyState;
      this.onerror?.();
    }
  }
  return { FakeEventSource, made };
}

function makeStream() {
  const { FakeEventSource, made } = fakeEventSourceClass();
  const clock = new FakeClock();
  const events = [];
  const statuses = [];
  const stream = new EventStream({
    url: '/api/v1/sessions/s1/events?token=t',
    events: ['goal', 'map', 'session'],
    onEvent: (type, data, id) => events.push([type, data, id]),
    onStatus: (s, d) => statuses.push([s, d?.delayMs]),
    EventSource: FakeEventSource,
    random: () => 0,
    setTimer: clock.setTimer,
    clearTimer: clock.clearTimer,
  });
  return { stream, made, clock, events, statuses };
}

test('events are parsed and handed on with their id', () => {
  const { stream, made, events, statuses } = makeStream();
  stream.start();
  made[0].open();
  made[0].emit('goal', '{"seq":"18"}', '41');
  made[0].emit('map', 'not json');
  made[0].emit('agents', '{}'); // not subscribed
  assert.deepEqual(events, [['goal', { seq: '18' }, '41']]);
  assert.deepEqual(
    statuses.map((s) => s[0]),
    ['connecting', 'open'],
  );
});

test('while the browser reconnects by itself, no second EventSource is made', () => {
  const { stream, made, statuses } = makeStream();
  stream.start();
  made[0].open();
  made[0].fail(CONNECTING);
  assert.equal(made.length, 1);
  assert.equal(statuses.at(-1)[0], 'connecting');
});

test('after the browser gives up, a new stream opens with exponential backoff, reset on open', async () => {
  const { stream, made, clock, statuses } = makeStream();
  stream.start();
  made[0].fail(CLOSED);
  assert.deepEqual(statuses.at(-1), ['retrying', 1000]);
  await clock.advance(999);
  assert.equal(made.length, 1);
  await clock.advance(1);
  assert.equal(made.length, 2);
  made[1].fail(CLOSED);
  assert.deepEqual(statuses.at(-1), ['retrying', 2000]);
  await clock.advance(2000);
  made[2].fail(CLOSED);
  assert.deepEqual(statuses.at(-1), ['retrying', 4000]);
  await clock.advance(4000);
  made[3].open();
  made[3].fail(CLOSED);
  assert.deepEqual(statuses.at(-1), ['retrying', 1000], 'an open connection resets the backoff');
  assert.ok(made.slice(0, 3).every((s) => s.closed));
});

test('events of a replaced stream are ignored; stop closes everything', async () => {
  const { stream, made, clock, events } = makeStream();
  stream.start();
  made[0].open();
  stream.restart();
  assert.equal(made.length, 2);
  assert.ok(made[0].closed);
  made[0].emit('goal', '{"seq":"1"}');
  assert.deepEqual(events, []);
  made[1].fail(CLOSED);
  stream.stop();
  await clock.advance(60000);
  assert.equal(made.length, 2, 'no reconnect after stop');
});

test('nudge reopens a stream that is not open, and leaves an open one alone', () => {
  const { stream, made } = makeStream();
  stream.start();
  made[0].open();
  stream.nudge();
  assert.equal(made.length, 1);
  made[0].fail(CONNECTING);
  stream.nudge();
  assert.equal(made.length, 2);
});

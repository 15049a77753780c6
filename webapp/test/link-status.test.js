import { test } from 'node:test';
import assert from 'node:assert/strict';
import { LinkMonitor, MISSED_HEARTBEATS } from '../lib/link-status.js';

test('live only while heartbeats arrive and requests succeed; back at the first success', () => {
  let now = 0;
  const link = new LinkMonitor({ heartbeatMs: 5000, now: () => now });
  assert.equal(link.status(), 'connecting');
  link.stream(true);
  assert.equal(link.status(), 'live');
  // The network swallows packets: the stream stays "open", nothing arrives.
  now = 5000 * MISSED_HEARTBEATS;
  assert.equal(link.status(), 'live', 'at the edge of the window');
  now += 1;
  assert.equal(link.status(), 'offline', 'one window without a heartbeat');
  link.heartbeat(5000);
  assert.equal(link.status(), 'live', 'the first heartbeat brings it back');
  // A failed post says offline at once, even with a fresh heartbeat before it.
  now += 100;
  link.failure();
  assert.equal(link.status(), 'offline');
  now += 100;
  link.success();
  assert.equal(link.status(), 'live');
  // The stream closing is no proof of a dead laptop, but it is no evidence of a live one.
  link.stream(false);
  assert.equal(link.status(), 'offline');
});

test('the window follows the interval the gateway announces', () => {
  let now = 0;
  const link = new LinkMonitor({ now: () => now });
  link.stream(true);
  link.heartbeat(2000);
  assert.equal(link.windowMs(), 5000);
  now = 5001;
  assert.equal(link.status(), 'offline');
  link.heartbeat(Number.NaN); // an event without an interval keeps the last one
  assert.equal(link.windowMs(), 5000);
});

test('never live and failing from the start is offline, not connecting', () => {
  let now = 0;
  const link = new LinkMonitor({ heartbeatMs: 5000, now: () => now });
  link.failure();
  now = 1;
  assert.equal(link.status(), 'offline');
});

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { WakeLockKeeper, WAKE_LOCK_NOTES } from '../lib/wake-lock.js';

// A page whose visibility the test sets, and a Screen Wake Lock that the "system" can release.
function fakePage({ supported = true, refuse = null } = {}) {
  const listeners = {};
  const document = {
    visibilityState: 'visible',
    addEventListener(type, fn) {
      (listeners[type] ??= []).push(fn);
    },
    fire(type) {
      for (const fn of listeners[type] ?? []) fn({ type });
    },
  };
  const locks = [];
  const navigator = {};
  if (supported) {
    navigator.wakeLock = {
      requests: 0,
      async request(kind) {
        this.requests += 1;
        assert.equal(kind, 'screen');
        if (refuse) throw new Error(refuse);
        const handlers = [];
        const lock = {
          addEventListener(type, fn) {
            if (type === 'release') handlers.push(fn);
          },
          release() {
            for (const fn of handlers) fn();
          },
        };
        locks.push(lock);
        return lock;
      },
    };
  }
  return { document, navigator, locks };
}

const settle = () => new Promise((resolve) => setImmediate(resolve));

test('wake lock: held at start, released when hidden, asked for again when visible', async () => {
  const page = fakePage();
  const notes = [];
  const keeper = new WakeLockKeeper({ ...page, onChange: (n) => notes.push(n) });
  await keeper.start();
  assert.equal(page.navigator.wakeLock.requests, 1);
  assert.equal(keeper.note, WAKE_LOCK_NOTES.kept);

  // The phone sleeps: the system releases the lock and the page is hidden.
  page.document.visibilityState = 'hidden';
  page.locks[0].release();
  page.document.fire('visibilitychange');
  await settle();
  assert.equal(keeper.note, WAKE_LOCK_NOTES.released);
  assert.equal(page.navigator.wakeLock.requests, 1, 'no request while hidden');

  page.document.visibilityState = 'visible';
  page.document.fire('visibilitychange');
  await settle();
  assert.equal(page.navigator.wakeLock.requests, 2);
  assert.equal(keeper.note, WAKE_LOCK_NOTES.kept);
  assert.deepEqual(notes, [WAKE_LOCK_NOTES.kept, WAKE_LOCK_NOTES.released, WAKE_LOCK_NOTES.kept]);
});

test('wake lock: a tap and a visibility change at once make one lock, and a held lock is kept', async () => {
  const page = fakePage();
  const keeper = new WakeLockKeeper(page);
  await keeper.start();
  page.locks[0].release();
  page.document.fire('visibilitychange');
  page.document.fire('click');
  await settle();
  assert.equal(page.navigator.wakeLock.requests, 2);
  page.document.fire('click');
  await settle();
  assert.equal(page.navigator.wakeLock.requests, 2, 'a tap while locked asks for nothing');
  assert.equal(keeper.note, WAKE_LOCK_NOTES.kept);
});

test('wake lock: refused until a tap, and a browser without the API says so', async () => {
  const page = fakePage({ refuse: 'NotAllowedError: needs a gesture' });
  const keeper = new WakeLockKeeper(page);
  await keeper.start();
  assert.equal(keeper.note, 'may turn off (NotAllowedError: needs a gesture)');
  page.document.fire('click');
  await settle();
  assert.equal(page.navigator.wakeLock.requests, 2, 'a tap tries again');

  const old = fakePage({ supported: false });
  const plain = new WakeLockKeeper(old);
  await plain.start();
  assert.equal(plain.note, WAKE_LOCK_NOTES.unsupported);
});

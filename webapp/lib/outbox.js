// @ts-check
// The phone's outbox: every reading stays in persistent storage until the gateway has
// acknowledged it, so a reading survives a dead network, a stopped laptop and a page reload.
//
// Rules (docs/api.md, POST …/measurements):
//  - the gateway acknowledges with 201 (new) or 200 (`duplicate: true`, already stored): the
//    item leaves the outbox;
//  - a retry sends the very same bytes under the same readingId, so a reading whose answer was
//    lost is stored once (the gateway answers the retry 200-duplicate);
//  - network failures, 5xx, 408, 425 and 429 say nothing about the reading: the outbox waits
//    with exponential backoff and tries again, oldest reading first, so readings arrive in the
//    order taken;
//  - a refusal of this one reading that a retry or a corrected clock may change (it is being
//    stored at this moment; its time is too far from the laptop's clock; the session or the
//    gateway is full until the laptop makes room) holds only that reading: it stays waiting, with
//    the gateway's words, and is tried again with its own backoff while the others go on;
//  - any other 4xx is a refusal no retry can change (malformed, outside the field, accuracy or
//    value out of range, an id reused with other content, a token the laptop does not know or
//    revoked, taken after the session ended…): the item is kept, marked rejected with the
//    gateway's message, and never sent again; the person sees it and can dismiss it.
//    A reading is never dropped by the outbox itself.
//
// Storage is read before and written after every change rather than cached, so two tabs of
// the same agent work on one list instead of overwriting each other's.

import { Backoff, DEFAULT_BACKOFF } from './backoff.js';

export const OUTBOX_VERSION = 1;
// Acknowledged readings kept for the "sent" list on the phone; they are not needed for
// correctness (the gateway has them), only to show the person what left.
export const SENT_HISTORY = 50;

// The gateway's words (gateway/validation.cpp, reading_admission.cpp, registry_readings.cpp)
// for refusals of one reading that may change: the phone's clock (sentUnixMs is sent anew with
// each attempt, so a corrected clock changes the answer), the reading being stored by an
// earlier attempt at this moment, and a session or gateway holding the most readings it can.
const HOLD_MESSAGES = [
  /clock/i, // "…ahead of the laptop's clock…", "…from the laptop's clock; set the phone's date"
  /phone's (time|date)/i,
  /takenUnixMs is more than \d+ days old/i,
  /being stored at this moment/i, // "…; send it again shortly"
  /send it again/i,
  /holds the most readings it can/i,
];
const HOLD_STATUSES = new Set([400, 409, 422]);

/**
 * What to do after an answer → 'ack' (stored), 'retry' (wait, then try the outbox again: the
 * laptop is busy, away or limits the rate), 'hold' (this reading waits and is tried again; the
 * others go on) or 'reject' (no retry can change it). `message` is the gateway's `error`.
 */
export function classifyStatus(status, message = '') {
  if (status >= 200 && status < 300) return 'ack';
  if (status === 408 || status === 425 || status === 429 || status >= 500 || status < 200)
    return 'retry';
  if (HOLD_STATUSES.has(status) && HOLD_MESSAGES.some((re) => re.test(String(message ?? ''))))
    return 'hold';
  if (status >= 400) return 'reject';
  return 'retry'; // a 3xx: not an answer about the reading
}

function emptyState() {
  return { version: OUTBOX_VERSION, items: [], sent: [], failures: 0, retryAtMs: 0 };
}

/**
 * A queued reading's body as it is sent now: with `sentUnixMs`, the phone's clock at this
 * attempt, from which the gateway learns how far the phone's clock is off and keeps the
 * reading's time on the laptop's clock (a phone whose clock is wrong loses nothing). A body that
 * is not a JSON object is sent as it is.
 */
export function withSentTime(bodyText, nowMs) {
  let body;
  try {
    body = JSON.parse(bodyText);
  } catch {
    return bodyText;
  }
  if (body === null || typeof body !== 'object' || Array.isArray(body)) return bodyText;
  return JSON.stringify({ ...body, sentUnixMs: String(Math.trunc(nowMs)) });
}

/** Storage adapter over Web Storage (localStorage), under one key. */
export function webStorage(key, storage = globalThis.localStorage) {
  return {
    load() {
      const text = storage.getItem(key);
      return text === null ? null : JSON.parse(text);
    },
    save(state) {
      storage.setItem(key, JSON.stringify(state));
    },
  };
}

/** Storage adapter in memory, for tests and for browsers with storage disabled. */
export function memoryStorage(initial = null) {
  let text = initial === null ? null : JSON.stringify(initial);
  return {
    load: () => (text === null ? null : JSON.parse(text)),
    save: (state) => {
      text = JSON.stringify(state);
    },
  };
}

export class Outbox {
  /**
   * @param {object} o
   * @param {{load(): object|null, save(state: object): void}} o.storage
   * @param {(item: object) => Promise<{status: number, body?: object, retryAfterS?: number}>} o.send
   *   throws on a network failure
   * @param {() => number} [o.now] clock, milliseconds
   * @param {() => number} [o.random] jitter source in [0, 1)
   * @param {object} [o.backoff] see backoff.js
   * @param {(fn: () => void, ms: number) => any} [o.setTimer] like setTimeout
   * @param {(timer: any) => void} [o.clearTimer] like clearTimeout
   * @param {(outbox: Outbox) => void} [o.onChange] after every change of the list
   * @param {(item: object, response: object) => void} [o.onAck]
   * @param {(item: object) => void} [o.onReject]
   * @param {(error: Error) => void} [o.onError] storage failures
   */
  constructor(o) {
    this.storage = o.storage;
    this.send = o.send;
    this.now = o.now ?? (() => Date.now());
    this.random = o.random ?? Math.random;
    this.backoffOptions = { ...DEFAULT_BACKOFF, ...(o.backoff ?? {}) };
    new Backoff(this.backoffOptions); // validates the options now, not at the first failure
    this.setTimer = o.setTimer ?? ((fn, ms) => setTimeout(fn, ms));
    this.clearTimer = o.clearTimer ?? ((t) => clearTimeout(t));
    this.onChange = o.onChange ?? (() => {});
    this.onAck = o.onAck ?? (() => {});
    this.onReject = o.onReject ?? (() => {});
    this.onError = o.onError ?? (() => {});
    this.timer = null;
    this.flushing = null;
    this.flushAgain = false;
    this.started = false;
    this.memory = emptyState();
  }

  _load() {
    try {
      const loaded = this.storage.load();
      if (loaded && loaded.version === OUTBOX_VERSION && Array.isArray(loaded.items)) {
        this.memory = { ...emptyState(), ...loaded };
      }
    } catch (error) {
      // Unreadable storage: go on with what this page holds rather than lose new readings.
      this.onError(error);
    }
    return this.memory;
  }

  _save() {
    try {
      this.storage.save(this.memory);
    } catch (error) {
      this.onError(error);
    }
  }

  _mutate(fn) {
    const state = this._load();
    const result = fn(state);
    this._save();
    this.onChange(this);
    return result;
  }

  /** A copy of the current list: {items, sent, failures, retryAtMs}. */
  snapshot() {
    return structuredClone(this._load());
  }

  pending() {
    return this.snapshot().items.filter((i) => i.state === 'pending');
  }

  rejected() {
    return this.snapshot().items.filter((i) => i.state === 'rejected');
  }

  /**
   * Queues a reading. `body` is serialised once, here: every retry sends these exact bytes.
   * A readingId already in the outbox is ignored (the first copy is kept).
   */
  add({ readingId, url, token, body, summary = {} }) {
    if (typeof readingId !== 'string' || readingId === '')
      throw new TypeError('readingId is required');
    const added = this._mutate((state) => {
      if (state.items.some((i) => i.readingId === readingId)) return false;
      state.items.push({
        readingId,
        url,
        token,
        body: typeof body === 'string' ? body : JSON.stringify(body),
        summary,
        addedMs: this.now(),
        attempts: 0,
        state: 'pending',
        lastStatus: 0,
        lastError: '',
        lastAttemptMs: 0,
      });
      return true;
    });
    if (added && this.started) this.flush();
    return added;
  }

  /** Removes a rejected item (the person has read why). Pending items cannot be dismissed. */
  dismiss(readingId) {
    return this._mutate((state) => {
      const before = state.items.length;
      state.items = state.items.filter(
        (i) => !(i.readingId === readingId && i.state === 'rejected'),
      );
      return state.items.length !== before;
    });
  }

  /** Starts sending: now, and whenever a retry falls due. */
  start() {
    this.started = true;
    this.flush();
  }

  stop() {
    this.started = false;
    if (this.timer !== null) this.clearTimer(this.timer);
    this.timer = null;
  }

  /** The gateway is reachable again (or the person asked): forget the backoffs, send now. */
  retryNow() {
    this._mutate((state) => {
      state.failures = 0;
      state.retryAtMs = 0;
      for (const i of state.items) delete i.holdUntilMs;
    });
    return this.flush();
  }

  _schedule(delayMs) {
    if (!this.started) return;
    if (this.timer !== null) this.clearTimer(this.timer);
    this.timer = this.setTimer(
      () => {
        this.timer = null;
        this.flush();
      },
      Math.max(0, delayMs),
    );
  }

  /** Sends what is due, oldest first, until the list is empty or a try fails transiently. */
  flush() {
    if (this.flushing) {
      this.flushAgain = true;
      return this.flushing;
    }
    this.flushing = this._flushLoop().finally(() => {
      this.flushing = null;
      if (this.flushAgain) {
        this.flushAgain = false;
        this.flush();
      } else {
        this._scheduleNext();
      }
    });
    return this.flushing;
  }

  /** The backoff after `failures` tries, or the gateway's Retry-After when that is longer. */
  _delay(failures, response) {
    const delay = Backoff.delayFor(failures, this.backoffOptions, this.random);
    const retryAfterMs = Number(response?.retryAfterS) * 1000;
    return Number.isFinite(retryAfterMs) && retryAfterMs > delay ? retryAfterMs : delay;
  }

  _scheduleNext() {
    const state = this._load();
    const pending = state.items.filter((i) => i.state === 'pending');
    if (pending.length === 0) return;
    const next = Math.min(...pending.map((i) => Math.max(state.retryAtMs, i.holdUntilMs ?? 0)));
    this._schedule(next - this.now());
  }

  async _flushLoop() {
    let sent = 0;
    for (;;) {
      const state = this._load();
      const startedMs = this.now();
      const item = state.items.find(
        (i) => i.state === 'pending' && !((i.holdUntilMs ?? 0) > startedMs),
      );
      if (!item || startedMs < state.retryAtMs) return sent;

      let outcome;
      let response = null;
      let error = '';
      try {
        response = await this.send(item);
        outcome = classifyStatus(response.status, response.body?.error);
        if (outcome !== 'ack') error = response.body?.error ?? `HTTP ${response.status}`;
      } catch (e) {
        outcome = 'retry';
        error = `no answer from the gateway (${e?.message ?? e})`;
      }

      const now = this.now();
      let current = null;
      this._mutate((s) => {
        current = s.items.find((i) => i.readingId === item.readingId) ?? null;
        if (current) {
          current.attempts += 1;
          current.lastAttemptMs = now;
          current.lastStatus = response?.status ?? 0;
          current.lastError = error;
        }
        if (outcome === 'ack') {
          s.items = s.items.filter((i) => i.readingId !== item.readingId);
          s.sent.unshift({
            readingId: item.readingId,
            summary: item.summary,
            ackMs: now,
            duplicate: Boolean(response.body?.duplicate),
            attempts: current ? current.attempts : item.attempts + 1,
          });
          s.sent.length = Math.min(s.sent.length, SENT_HISTORY);
          s.failures = 0;
          s.retryAtMs = 0;
        } else if (outcome === 'reject') {
          if (current) current.state = 'rejected';
        } else if (outcome === 'hold') {
          // The laptop answered: the link is fine, only this reading waits.
          s.failures = 0;
          s.retryAtMs = 0;
          if (current) {
            current.holds = (current.holds ?? 0) + 1;
            current.holdUntilMs = now + this._delay(current.holds, response);
          }
        } else {
          s.failures += 1;
          s.retryAtMs = now + this._delay(s.failures, response);
        }
      });

      if (outcome === 'ack') {
        sent += 1;
        this.onAck(item, response.body ?? {});
      } else if (outcome === 'reject') {
        if (current) this.onReject(current);
      } else if (outcome === 'retry') {
        return sent;
      }
    }
  }
}

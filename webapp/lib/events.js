// @ts-check
// The gateway's Server-Sent Events stream with a reconnection policy.
//
// EventSource reconnects by itself after a dropped connection (and sends Last-Event-ID, so the
// gateway replays what was missed). It gives up for good when an answer is not a 200 event
// stream — the gateway restarting behind a proxy, a 503 while DDS is not ready — and then
// readyState is CLOSED. This wrapper opens a fresh EventSource after such a give-up, with
// exponential backoff, and also when the page asks (phone woke up, network came back), since
// a phone's stream can die silently while the screen is off. A fresh EventSource sends no
// Last-Event-ID; the gateway then sends the current session, goal and map at connection,
// which is all a phone needs, and the dashboard fetches the readings it missed itself.

import { Backoff } from './backoff.js';

export const CONNECTING = 0;
export const OPEN = 1;
export const CLOSED = 2;

export class EventStream {
  /**
   * @param {object} o
   * @param {string} o.url
   * @param {string[]} o.events event names to listen to
   * @param {(type: string, data: object, lastEventId: string) => void} o.onEvent
   * @param {(status: 'connecting'|'open'|'retrying'|'closed', detail?: object) => void} [o.onStatus]
   * @param {new (url: string) => EventSource} [o.EventSource] constructor, injectable for tests
   * @param {object} [o.backoff] options of backoff.js
   * @param {() => number} [o.random]
   * @param {(fn: () => void, ms: number) => any} [o.setTimer] like setTimeout
   * @param {(timer: any) => void} [o.clearTimer] like clearTimeout
   */
  constructor(o) {
    this.url = o.url;
    this.events = o.events;
    this.onEvent = o.onEvent;
    this.onStatus = o.onStatus ?? (() => {});
    this.EventSourceImpl = o.EventSource ?? globalThis.EventSource;
    this.backoff = new Backoff(o.backoff ?? {}, o.random ?? Math.random);
    this.setTimer = o.setTimer ?? ((fn, ms) => setTimeout(fn, ms));
    this.clearTimer = o.clearTimer ?? ((t) => clearTimeout(t));
    this.source = null;
    this.timer = null;
    this.stopped = true;
    this.status = 'closed';
  }

  _setStatus(status, detail) {
    this.status = status;
    this.onStatus(status, detail);
  }

  start() {
    this.stopped = false;
    this._open();
  }

  stop() {
    this.stopped = true;
    if (this.timer !== null) this.clearTimer(this.timer);
    this.timer = null;
    if (this.source) this.source.close();
    this.source = null;
    this._setStatus('closed');
  }

  /** Drops the current connection and opens a new one now (keeps the backoff state). */
  restart() {
    if (this.stopped) return;
    if (this.timer !== null) this.clearTimer(this.timer);
    this.timer = null;
    this._open();
  }

  /** Call when the page becomes visible or the network returns: reopen a stream that is not open. */
  nudge() {
    if (this.stopped) return;
    if (!this.source || this.source.readyState !== OPEN) {
      this.backoff.reset();
      this.restart();
    }
  }

  _open() {
    if (this.source) this.source.close();
    const source = new this.EventSourceImpl(this.url);
    this.source = source;
    this._setStatus('connecting');
    source.onopen = () => {
      if (this.source !== source) return;
      this.backoff.reset();
      this._setStatus('open');
    };
    source.onerror = () => {
      if (this.source !== source) return;
      if (source.readyState === CLOSED) {
        source.close();
        this.source = null;
        const delayMs = this.backoff.next();
        this._setStatus('retrying', { delayMs });
        this.timer = this.setTimer(() => {
          this.timer = null;
          if (!this.stopped) this._open();
        }, delayMs);
      } else {
        // The browser is reconnecting on its own.
        this._setStatus('connecting');
      }
    };
    for (const type of this.events) {
      source.addEventListener(type, (event) => {
        if (this.source !== source) return;
        let data;
        try {
          data = JSON.parse(event.data);
        } catch {
          return; // not an event of this API; nothing to act on
        }
        this.onEvent(type, data, event.lastEventId ?? '');
      });
    }
  }
}

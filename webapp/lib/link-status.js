// @ts-check
// Whether the laptop is reachable, from evidence rather than from the event stream's state.
//
// A network that swallows packets (walking out of Wi-Fi range, a hotspot that went to sleep)
// resets nothing: the EventSource stays "open" for minutes while nothing arrives. So the link
// is `live` only while the gateway's heartbeats keep arriving (every event counts too) and no
// request has failed since the last success; one missed heartbeat window or one failed request
// says `offline` at once, and the first success (a heartbeat, an answered request) says `live`
// again.

// The gateway sends a heartbeat event this often unless it says otherwise (docs/api.md).
export const DEFAULT_HEARTBEAT_MS = 5000;
// Two heartbeats may be late (a busy phone, a slow network) before the link counts as lost.
export const MISSED_HEARTBEATS = 2.5;

export class LinkMonitor {
  /** @param {{heartbeatMs?: number, now?: () => number}} [o] */
  constructor({ heartbeatMs = DEFAULT_HEARTBEAT_MS, now = () => Date.now() } = {}) {
    this.now = now;
    this.heartbeatMs = heartbeatMs;
    this.startedMs = now();
    this.streamOpen = false;
    this.lastBeatMs = -Infinity; // a heartbeat or any event of the stream
    this.lastSuccessMs = -Infinity; // an answered request
    this.lastFailureMs = -Infinity; // a request with no answer, or a 5xx
    this.everLive = false;
  }

  /** How long without a heartbeat before the link is lost, ms. */
  windowMs() {
    return MISSED_HEARTBEATS * this.heartbeatMs;
  }

  /** The gateway's heartbeat; `intervalMs` as it announces it. */
  heartbeat(intervalMs) {
    if (Number.isFinite(intervalMs) && intervalMs >= 100) this.heartbeatMs = intervalMs;
    this.lastBeatMs = this.now();
  }

  /** The stream opened or closed (an open stream alone proves nothing). */
  stream(open) {
    this.streamOpen = open;
    if (open) this.lastBeatMs = this.now();
  }

  /** A request was answered (any status below 500: the laptop is there). */
  success() {
    this.lastSuccessMs = this.now();
  }

  /** A request got no answer (network error, timeout) or a 5xx. */
  failure() {
    this.lastFailureMs = this.now();
  }

  /** → 'live' | 'offline' | 'connecting' (only before the first evidence, within one window). */
  status() {
    const now = this.now();
    const failedSince = this.lastFailureMs > Math.max(this.lastSuccessMs, this.lastBeatMs);
    const beating = this.streamOpen && now - this.lastBeatMs <= this.windowMs();
    if (beating && !failedSince) {
      this.everLive = true;
      return 'live';
    }
    if (!this.everLive && !failedSince && now - this.startedMs <= this.windowMs())
      return 'connecting';
    return 'offline';
  }
}

// @ts-check
// Exponential backoff with jitter, shared by the outbox and the event stream.
//
// The n-th consecutive failure waits initialMs · factor^(n−1), capped at maxMs, then reduced
// by up to `jitter` of itself at random. The reduction spreads the retries of many phones that
// lost the gateway at the same moment, so they do not all hit it in the same second when it
// comes back.

export const DEFAULT_BACKOFF = Object.freeze({
  initialMs: 1000,
  factor: 2,
  // Long enough that a phone out of coverage for an hour sends ~60 requests, short enough that
  // a reading queued while the laptop was asleep leaves within half a minute of its return.
  maxMs: 30000,
  jitter: 0.2,
});

export class Backoff {
  constructor(options = {}, random = Math.random) {
    this.options = { ...DEFAULT_BACKOFF, ...options };
    const { initialMs, factor, maxMs, jitter } = this.options;
    if (
      !(initialMs > 0) ||
      !(factor >= 1) ||
      !(maxMs >= initialMs) ||
      !(jitter >= 0 && jitter < 1)
    ) {
      throw new RangeError(
        'backoff needs initialMs > 0, factor >= 1, maxMs >= initialMs, 0 <= jitter < 1',
      );
    }
    this.random = random;
    this.failures = 0;
  }

  /** Delay before the next try after one more failure. */
  next() {
    this.failures += 1;
    return Backoff.delayFor(this.failures, this.options, this.random);
  }

  reset() {
    this.failures = 0;
  }

  /** Delay after `failures` consecutive failures (>= 1). */
  static delayFor(failures, options = DEFAULT_BACKOFF, random = Math.random) {
    const { initialMs, factor, maxMs, jitter } = { ...DEFAULT_BACKOFF, ...options };
    const exponent = Math.max(0, failures - 1);
    // Compare exponents, not values: factor^exponent overflows to Infinity for long outages.
    const capped =
      exponent * Math.log(factor) >= Math.log(maxMs / initialMs)
        ? maxMs
        : initialMs * factor ** exponent;
    return Math.round(capped * (1 - jitter * random()));
  }
}

// A virtual clock with timers, so tests of retries and reconnections run in no real time.
export class FakeClock {
  constructor(startMs = 1_765_760_000_000) {
    this.nowMs = startMs;
    this.timers = new Map();
    this.nextId = 1;
    this.now = () => this.nowMs;
    this.setTimer = (fn, ms) => {
      const id = this.nextId++;
      this.timers.set(id, { at: this.nowMs + Math.max(0, ms), fn });
      return id;
    };
    this.clearTimer = (id) => {
      this.timers.delete(id);
    };
  }

  /** Time of the earliest timer, or Infinity. */
  nextTimerAt() {
    let at = Infinity;
    for (const t of this.timers.values()) at = Math.min(at, t.at);
    return at;
  }

  /** Advances to `ms` later, firing due timers in order and letting their promises settle. */
  async advance(ms) {
    const end = this.nowMs + ms;
    for (;;) {
      await settle();
      let first = null;
      for (const [id, t] of this.timers)
        if (t.at <= end && (!first || t.at < first[1].at)) first = [id, t];
      if (!first) break;
      this.timers.delete(first[0]);
      this.nowMs = first[1].at;
      first[1].fn();
    }
    this.nowMs = end;
    await settle();
  }
}

/** Lets queued promise callbacks run. */
export async function settle() {
  for (let i = 0; i < 20; i++) await new Promise((r) => setImmediate(r));
}

// @ts-check
// The readings of the session the dashboard follows, by index: a value that never changes once
// made, like the rest of the store's state, yet one that grows by a reading without a copy of
// all the others. A session gets a reading every few seconds from each person for hours; copying
// every reading known at each new one would cost the page more with each reading.
//
// A log is a view of the first `size` entries of a shelf shared with the logs it grew from and
// into: the readings in increasing index order, and where each index is. A reading appended to
// the newest log goes onto the shelf, which the older logs do not look past. Anything else — a
// reading known already, one older than the newest, or growing a log that is not the newest of
// its shelf — gets a new shelf: the lists the gateway sends are in index order and follow the
// newest reading known, so that happens only when a page of the list and an event overlap.

/**
 * A reading as the log needs it (proto.js reading(): its index, and the rest as it came).
 * @typedef {{index: number} & Record<string, any>} Indexed
 */

/**
 * @typedef {object} Shelf
 * @property {Indexed[]} readings in increasing index order
 * @property {Map<number, number>} at index → position in `readings`
 */

export class ReadingLog {
  /** @type {Shelf} */
  #shelf = { readings: [], at: new Map() };
  #size = 0;

  /**
   * @param {Shelf} shelf
   * @param {number} size
   */
  static #of(shelf, size) {
    const log = new ReadingLog();
    log.#shelf = shelf;
    log.#size = size;
    return log;
  }

  /** How many readings the log holds. */
  get size() {
    return this.#size;
  }

  /**
   * The reading of this index, or undefined.
   * @param {number} index
   */
  get(index) {
    const at = this.#shelf.at.get(index);
    return at !== undefined && at < this.#size ? this.#shelf.readings[at] : undefined;
  }

  /** @param {number} index */
  has(index) {
    return this.get(index) !== undefined;
  }

  /** The readings, oldest index first. */
  *values() {
    for (let i = 0; i < this.#size; i++) yield this.#shelf.readings[i];
  }

  /** The indices, in increasing order. */
  *keys() {
    for (const r of this.values()) yield r.index;
  }

  /**
   * The `n` readings of the highest indices, the highest first.
   * @param {number} n
   */
  newest(n) {
    const out = [];
    for (let i = this.#size - 1; i >= 0 && out.length < n; i--) out.push(this.#shelf.readings[i]);
    return out;
  }

  /**
   * This log with the readings of `list` added, a reading of an index already held replacing it
   * (as setting a Map's key would); this log itself when `list` is empty.
   * @param {readonly Indexed[]} list
   * @returns {ReadingLog}
   */
  with(list) {
    if (list.length === 0) return this;
    const shelf = this.#shelf;
    let last = this.#size > 0 ? shelf.readings[this.#size - 1].index : -Infinity;
    const ascending = list.every((r) => {
      const after = r.index > last;
      last = r.index;
      return after;
    });
    if (ascending && this.#size === shelf.readings.length) {
      for (const r of list) {
        shelf.at.set(r.index, shelf.readings.length);
        shelf.readings.push(r);
      }
      return ReadingLog.#of(shelf, shelf.readings.length);
    }
    /** @type {Map<number, Indexed>} */
    const byIndex = new Map();
    for (const r of this.values()) byIndex.set(r.index, r);
    for (const r of list) byIndex.set(r.index, r);
    const readings = [...byIndex.values()].sort((a, b) => a.index - b.index);
    const at = new Map(readings.map((r, i) => [r.index, i]));
    return ReadingLog.#of({ readings, at }, readings.length);
  }

  /**
   * Whether `other` is a view of the same shelf (one grew from the other without a copy): the
   * tests' way to see that adding a reading copied nothing.
   * @param {unknown} other
   */
  shares(other) {
    return other instanceof ReadingLog && other.#shelf === this.#shelf;
  }
}

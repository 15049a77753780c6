// @ts-check
// One value replaced, never changed in place, by named changes, with subscribers: what the
// pages' stores (phone-state.js, dashboard-state.js) are built on. A store keeps its cell
// private and offers only its transitions, so nothing else can change the state.

export class StateCell {
  #value;
  #subscribers = [];

  constructor(initial) {
    this.#value = Object.isFrozen(initial) ? initial : Object.freeze({ ...initial });
  }

  /** The current value (frozen). */
  get value() {
    return this.#value;
  }

  /** Calls fn(value, previous, name) after every change; returns the unsubscribe. */
  subscribe(fn) {
    this.#subscribers.push(fn);
    return () => {
      this.#subscribers = this.#subscribers.filter((f) => f !== fn);
    };
  }

  /**
   * Replaces the value by a copy with `changes` merged in, and tells the subscribers, unless
   * every change is already the value's (then nothing happens and it returns false).
   */
  change(name, changes) {
    const prev = this.#value;
    if (Object.keys(changes).every((k) => Object.is(prev[k], changes[k]))) return false;
    this.#value = Object.freeze({ ...prev, ...changes });
    for (const fn of this.#subscribers) fn(this.#value, prev, name);
    return true;
  }
}

// A store's cell, reachable only through commit(): a store offers its transitions, and
// `store.state` and `subscribe` to everyone else.
const cells = new WeakMap();

/** The base of the pages' stores: the state to read and the subscription. */
export class Store {
  constructor(initial) {
    cells.set(this, new StateCell(initial));
  }

  /** The current state (frozen: change it through a transition). */
  get state() {
    return cells.get(this).value;
  }

  /** Calls fn(state, previous, transition) after every change; returns the unsubscribe. */
  subscribe(fn) {
    return cells.get(this).subscribe(fn);
  }
}

/** For a store's own transitions: StateCell.change on the store's cell. */
export function commit(store, name, changes) {
  return cells.get(store).change(name, changes);
}

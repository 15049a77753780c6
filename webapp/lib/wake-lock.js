// @ts-check
// Keeping a phone's screen on while its person walks to the next cell (the Screen Wake Lock
// API). A lock is released whenever the page is hidden (the phone slept, another app came to
// the front), so the page asks again each time it is visible, and on a tap, since some browsers
// refuse a request that no gesture started.
//
// `navigator` and `document` are passed in, so that the behaviour is tested with fakes.

export const WAKE_LOCK_NOTES = Object.freeze({
  kept: 'kept on',
  released: 'may turn off',
  unsupported: 'may turn off (this browser cannot keep it on)',
});

export class WakeLockKeeper {
  /**
   * `onChange(note)` is called whenever the note shown to the person changes.
   * @param {object} o
   * @param {any} o.navigator the page's, or a fake with `wakeLock`
   * @param {any} o.document the page's, or a fake with `visibilityState` and events
   * @param {(note: string) => void} [o.onChange]
   */
  constructor({ navigator, document, onChange = () => {} }) {
    this.navigator = navigator;
    this.document = document;
    this.onChange = onChange;
    this.lock = null;
    this.pending = false; // one request at a time, or a tap and a visibility change make two locks
    this.note = '';
  }

  get supported() {
    return Boolean(this.navigator && 'wakeLock' in this.navigator);
  }

  /** Asks for a lock when the page is visible and holds none; resolves when the answer is in. */
  async request() {
    if (!this.supported) {
      this.setNote(WAKE_LOCK_NOTES.unsupported);
      return;
    }
    if (this.document.visibilityState !== 'visible' || this.lock || this.pending) return;
    this.pending = true;
    try {
      const lock = await this.navigator.wakeLock.request('screen');
      this.lock = lock;
      lock.addEventListener('release', () => {
        if (this.lock === lock) this.lock = null;
        this.setNote(WAKE_LOCK_NOTES.released);
      });
      this.setNote(WAKE_LOCK_NOTES.kept);
    } catch (error) {
      this.setNote(`${WAKE_LOCK_NOTES.released} (${error.message})`);
    } finally {
      this.pending = false;
    }
  }

  /** Requests now, again whenever the page becomes visible, and on any tap while unlocked. */
  start() {
    this.document.addEventListener('visibilitychange', () => {
      if (this.document.visibilityState === 'visible') this.request();
    });
    this.document.addEventListener(
      'click',
      () => {
        if (!this.lock) this.request();
      },
      { capture: true },
    );
    return this.request();
  }

  setNote(note) {
    if (note === this.note) return;
    this.note = note;
    this.onChange(note);
  }
}

// @ts-check
// The link chip's evidence: every answer (or its absence), every event and heartbeat of the
// stream goes to LinkMonitor (lib/link-status.js), which decides; its verdict goes into the
// store through linkChanged. Back from an outage, `onBack` runs (the outbox is sent now instead
// of at the end of its backoff).

import { Api } from '../lib/api.js';
import { LinkMonitor } from '../lib/link-status.js';

export function createLink(store, { onBack = () => {} } = {}) {
  const monitor = new LinkMonitor();
  let probing = false;

  function update() {
    const was = store.state.link;
    store.linkChanged(monitor.status());
    if (store.state.link === 'live' && was === 'offline') onBack();
  }

  const link = {
    update,
    /** A request was answered (true) or not, or with a 5xx (false). */
    reachable(ok) {
      if (ok) monitor.success();
      else monitor.failure();
      update();
    },
    /** Any event of the stream; a heartbeat says how often they come. */
    event(type, data) {
      monitor.heartbeat(type === 'heartbeat' ? Number(data.intervalMs) : undefined);
      update();
    },
    streamOpen(open) {
      monitor.stream(open);
      update();
    },
    /**
     * The stream dropped and the browser is reconnecting: is the laptop gone, or only the
     * stream? Asking now shows "Offline" at once instead of at the next position update.
     */
    async probe() {
      if (probing) return;
      probing = true;
      try {
        const r = await new Api({ timeoutMs: 5000 }).request('GET', '/healthz');
        link.reachable(r.status < 500);
      } catch {
        link.reachable(false);
      } finally {
        probing = false;
      }
    },
  };
  return link;
}

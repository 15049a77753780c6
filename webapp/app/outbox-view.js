// @ts-check
// The outbox panel: what waits to be sent, what was refused (with Dismiss), the last ten sent.

import { formatValue, formatTime } from '../lib/format.js';
import { formatCount } from '../lib/walk-text.js';

const $ = (id) => document.getElementById(id);

function describeTime(ms) {
  return formatTime(ms);
}

export function renderOutbox(s, snap, outbox) {
  const unit = s.session?.unit ?? '';
  const value = (summary) =>
    typeof summary?.value === 'number' ? formatValue(summary.value, unit) : '';
  const list = $('outbox-list');
  list.replaceChildren();
  const pending = snap.items.filter((i) => i.state === 'pending');
  $('outbox-summary').textContent =
    pending.length === 0
      ? 'Every reading has reached the laptop.'
      : `${formatCount(pending.length)} waiting to be sent${snap.retryAtMs > Date.now() ? `; next try at ${describeTime(snap.retryAtMs)}` : ''}.`;
  $('btn-retry').hidden = pending.length === 0;
  for (const item of snap.items) {
    const li = document.createElement('li');
    li.className = item.state;
    li.dataset.readingId = item.readingId;
    li.textContent = `${describeTime(item.summary?.takenUnixMs ?? item.addedMs)} · ${value(item.summary)} · ${item.summary?.source ?? ''}`;
    if (item.state === 'rejected') {
      const why = document.createElement('div');
      why.textContent = `Refused (${item.lastStatus}): ${item.lastError}`;
      const dismiss = document.createElement('button');
      dismiss.className = 'small-button';
      dismiss.type = 'button';
      dismiss.textContent = 'Dismiss';
      dismiss.addEventListener('click', () => outbox.dismiss(item.readingId));
      li.append(why, dismiss);
    } else if (item.attempts > 0) {
      const why = document.createElement('div');
      why.className = 'small';
      why.textContent = `${formatCount(item.attempts)} ${item.attempts === 1 ? 'try' : 'tries'}; last: ${item.lastError}`;
      li.append(why);
    }
    list.append(li);
  }
  for (const sent of snap.sent.slice(0, 10)) {
    const li = document.createElement('li');
    li.className = 'sent';
    li.textContent = `${describeTime(sent.summary?.takenUnixMs ?? sent.ackMs)} · ${value(sent.summary)} · sent ✓`;
    list.append(li);
  }
}

// The gateway's health pill and the certificate fingerprint the phones must match.

import { Api } from '../lib/api.js';
import * as proto from '../lib/proto.js';
import { formatFingerprint } from '../lib/validate.js';

const $ = (id) => document.getElementById(id);

export async function pollHealth() {
  try {
    const h = await new Api().get('/healthz');
    const pill = $('health');
    pill.textContent = `gateway ${h.status ?? '?'}`;
    pill.className = `pill ${h.status === 'ok' ? 'ok' : 'warn'}`;
    const problems = (h.problems ?? []).join('; ');
    $('health-detail').textContent = [
      h.version ? `v${h.version}` : '',
      `up ${proto.num(h.uptimeS)} s`,
      proto.num(h.journalPending) ? `${proto.num(h.journalPending)} readings not yet recorded` : '',
      problems,
    ].filter(Boolean).join(' · ');
    const fp = formatFingerprint(h.certificateSha256);
    if (fp) {
      // A line may break after a colon, never inside a byte pair (<wbr> is not copied).
      $('fingerprint').replaceChildren(...fp.split(':').flatMap((pair, i, all) =>
        (i + 1 < all.length ? [`${pair}:`, document.createElement('wbr')] : [pair])));
    } else {
      $('fingerprint').textContent = 'The gateway did not report its certificate fingerprint. Read it from the gateway\'s start-up output before the phones accept the certificate.';
    }
    $('fingerprint').dataset.present = fp ? 'yes' : 'no';
  } catch {
    $('health').textContent = 'gateway unreachable';
    $('health').className = 'pill bad';
    $('health-detail').textContent = 'Is `bionic up` still running?';
  }
}

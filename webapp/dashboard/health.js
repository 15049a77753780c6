// @ts-check
// The gateway's health (into the store: the header's pill is drawn with the key's state, so the
// two never disagree) and the certificate fingerprint the phones must match.

import { Api } from '../lib/api.js';
import { formatFingerprint } from '../lib/validate.js';

const $ = (id) => document.getElementById(id);

export async function pollHealth(store) {
  let h;
  try {
    h = await new Api().get('/healthz');
  } catch {
    store.healthReceived(null);
    return;
  }
  store.healthReceived(h);
  const fp = formatFingerprint(h.certificateSha256);
  if (fp) {
    // A line may break after a colon, never inside a byte pair (<wbr> is not copied).
    $('fingerprint').replaceChildren(
      ...fp
        .split(':')
        .flatMap((pair, i, all) =>
          i + 1 < all.length ? [`${pair}:`, document.createElement('wbr')] : [pair],
        ),
    );
  } else {
    $('fingerprint').textContent =
      "The gateway did not report its certificate fingerprint. Read it from the gateway's start-up output before the phones accept the certificate.";
  }
  $('fingerprint').dataset.present = fp ? 'yes' : 'no';
}

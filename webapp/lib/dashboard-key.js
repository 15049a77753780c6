// @ts-check
// The dashboard's laptop key: taken from the link `bionic up` prints (`#laptop=<key>` in the
// fragment), again whenever a new link is opened in the same tab, and recognised when the
// gateway no longer knows it. Each `bionic up` makes a new key, so a tab left open across a
// restart holds a key the new gateway refuses; the page must say that and what to do, and its
// header must not say "ok" beside it.

/**
 * The fragment of a dashboard link → {key, session, rest}: the laptop key (null when the
 * fragment has none), the session it names (null when none), and the fragment without the key
 * ('' or '#…'), for the address bar: the key must not stay there, in a bookmark or on a
 * shared screen.
 */
export function takeLaptopKey(hash) {
  const params = new URLSearchParams(String(hash ?? '').replace(/^#/, ''));
  const key = params.has('laptop') ? params.get('laptop').trim() : null;
  params.delete('laptop');
  const rest = params.toString();
  return { key: key || null, session: params.get('session') || null, rest: rest ? `#${rest}` : '' };
}

/**
 * Whether an answer says the gateway does not know the key sent (401 "unknown token…"): a
 * gateway started afresh since the key was given. A 401 for a missing key is not this.
 */
export function isKeyRefused(status, body) {
  return status === 401 && /^unknown token/i.test(String(body?.error ?? ''));
}

/** What the page says while its key is refused, in place of "offline" or "unknown token". */
export const KEY_REFUSED_TEXT =
  "The laptop's gateway was restarted and made a new laptop key, so it no longer knows the one this page has. " +
  'Open the dashboard link that `bionic up` printed last (in this tab is fine): the page picks it up and carries on. ' +
  'From another machine, paste the admin token the gateway printed at its start.';

/** The progress badge's words while the key is refused. */
export const KEY_REFUSED_BADGE = 'new key needed';

/**
 * The header's health pill → {text, kind, detail} from the last /healthz answer (null: none
 * came; undefined: not asked yet) and whether the gateway refuses this page's key. A gateway that answers but refuses
 * the key is up and restarted: the pill says so rather than "ok" beside a page that cannot
 * show anything.
 */
export function headerStatus(health, { keyRefused = false } = {}) {
  if (health === undefined) return { text: 'gateway …', kind: '', detail: '' };
  if (!health)
    return { text: 'gateway unreachable', kind: 'bad', detail: 'Is `bionic up` still running?' };
  const num = (v) => (v === undefined || v === null || v === '' ? 0 : Number(v));
  const facts = [
    health.version ? `v${health.version}` : '',
    `up ${num(health.uptimeS)} s`,
    num(health.journalPending) ? `${num(health.journalPending)} readings not yet recorded` : '',
    ...(health.problems ?? []),
  ];
  if (keyRefused) {
    return {
      text: 'gateway restarted',
      kind: 'bad',
      detail: ['new key needed: open the link `bionic up` printed last', ...facts]
        .filter(Boolean)
        .join(' · '),
    };
  }
  const status = health.status ?? '?';
  return {
    text: `gateway ${status}`,
    kind: status === 'ok' ? 'ok' : 'warn',
    detail: facts.filter(Boolean).join(' · '),
  };
}

/**
 * What the gateway warns of without being degraded (a join link the phones may not reach),
 * as one line for the page's banner; empty when nothing.
 */
export function healthWarning(health) {
  return (health?.warnings ?? []).filter(Boolean).join(' · ');
}

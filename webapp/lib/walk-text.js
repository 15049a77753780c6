// @ts-check
// The numbers the phone shows while walking, in the browser's language (lib/format.js gives
// its locales): counts, metres, a value range, and how many readings wait for the laptop.
// The sentences stay English; only their numbers follow the browser.

import { browserLocales } from './format.js';

/** A whole number, "1,234" or "1.234" as the browser writes it. */
export function formatCount(n, locales = browserLocales()) {
  return new Intl.NumberFormat(locales, { maximumFractionDigits: 0 }).format(n);
}

/** A number with at most `digits` decimals, "0.7" or "0,7" (no trailing zeros). */
export function formatNumber(x, digits = 3, locales = browserLocales()) {
  if (!Number.isFinite(x)) return String(x);
  return new Intl.NumberFormat(locales, { maximumFractionDigits: digits }).format(x);
}

/** A distance on the ground: one decimal below 10 m ("4.2 m"), whole metres above ("37 m"). */
export function formatMetres(m, locales = browserLocales()) {
  const digits = m < 10 ? 1 : 0;
  return `${new Intl.NumberFormat(locales, { minimumFractionDigits: digits, maximumFractionDigits: digits }).format(m)} m`;
}

/** "1 reading waits for the laptop", "3 readings wait for the laptop"; '' for none. */
export function waitingText(n, locales = browserLocales()) {
  if (!(n > 0)) return '';
  return n === 1
    ? `${formatCount(1, locales)} reading waits for the laptop`
    : `${formatCount(n, locales)} readings wait for the laptop`;
}

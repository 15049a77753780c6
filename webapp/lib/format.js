// @ts-check
// How numbers, units and times read on the phone and the dashboard: in the browser's language
// (its decimal separator, its date order), with a fixed number of decimals per magnitude and
// units with proper superscripts.

/** The browser's languages, most preferred first; undefined outside a browser (the default). */
export function browserLocales() {
  return globalThis.navigator?.languages?.length ? globalThis.navigator.languages : undefined;
}

// Making an Intl formatter costs far more than using one, and the tables format hundreds of
// values at each redraw: one formatter per kind, language and options, kept.
const formatters = new Map();
function formatter(Kind, locales, options) {
  const key = `${Kind.name}|${JSON.stringify(locales ?? null)}|${JSON.stringify(options)}`;
  let f = formatters.get(key);
  if (!f) {
    f = new Kind(locales, options);
    formatters.set(key, f);
  }
  return f;
}

/** A count, "1,234" or "1.234" as the browser's language groups it. */
export function formatCount(n, locales = browserLocales()) {
  return formatter(Intl.NumberFormat, locales, {}).format(n);
}

/** "m3/m3" → "m³/m³", "cm2" → "cm²": a 2 or 3 right after a unit's letter is a power. */
export function unitText(unit) {
  return String(unit ?? '').replace(
    /([A-Za-zµ])([23])(?![0-9])/g,
    (_, letter, power) => letter + (power === '2' ? '²' : '³'),
  );
}

/**
 * A reading's value: three decimals below 10 (a water content, 0.284), one above (a
 * conductivity, 212.0), in the browser's number format, with the unit when given.
 */
export function formatValue(v, unit = '', locales = browserLocales()) {
  const digits = Math.abs(v) < 10 ? 3 : 1;
  const text = formatter(Intl.NumberFormat, locales, {
    minimumFractionDigits: digits,
    maximumFractionDigits: digits,
  }).format(v);
  return unit ? `${text} ${unitText(unit)}` : text;
}

/** A time of day, "14:05:09" or "2:05:09 PM" as the browser's language writes it. */
export function formatTime(ms, locales = browserLocales()) {
  return formatter(Intl.DateTimeFormat, locales, {
    hour: '2-digit',
    minute: '2-digit',
    second: '2-digit',
  }).format(new Date(ms));
}

/** A date and time, "23.12.2026, 14:05" or "12/23/2026, 2:05 PM" by the browser's language. */
export function formatDateTime(ms, locales = browserLocales()) {
  return formatter(Intl.DateTimeFormat, locales, { dateStyle: 'short', timeStyle: 'short' }).format(
    new Date(ms),
  );
}

/**
 * A number with `digits` significant digits, trailing zeros kept ("0.0170", "4.00"), in the
 * browser's number format: the legend's range.
 */
export function formatSignificant(v, digits = 3, locales = browserLocales()) {
  if (!Number.isFinite(v)) return String(v);
  return formatter(Intl.NumberFormat, locales, {
    minimumSignificantDigits: digits,
    maximumSignificantDigits: digits,
    useGrouping: false,
  }).format(v);
}

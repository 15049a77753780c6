import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  unitText,
  formatValue,
  formatTime,
  formatDateTime,
  formatCount,
  formatSignificant,
} from '../lib/format.js';

test('units read with superscript powers', () => {
  assert.equal(unitText('m3/m3'), 'm³/m³');
  assert.equal(unitText('cm2'), 'cm²');
  assert.equal(unitText('µS/cm'), 'µS/cm');
  assert.equal(unitText('degC'), 'degC');
  assert.equal(unitText('ppm25'), 'ppm25'); // a number, not a power
  assert.equal(unitText(undefined), '');
});

test("values have a fixed number of decimals and the language's separator", () => {
  assert.equal(formatValue(0.28, 'm3/m3', 'en'), '0.280 m³/m³');
  assert.equal(formatValue(0.3, '', 'en'), '0.300');
  assert.equal(formatValue(0.284, '', 'de'), '0,284');
  assert.equal(formatValue(212, 'µS/cm', 'en'), '212.0 µS/cm');
  assert.equal(formatValue(1234.56, '', 'de'), '1.234,6');
});

test("dates and times follow the browser's language", () => {
  const ms = Date.UTC(2026, 11, 23, 14, 5, 9);
  const de = formatDateTime(ms, 'de-DE');
  const us = formatDateTime(ms, 'en-US');
  assert.match(de, /23\.12\.26/);
  assert.match(us, /12\/23\/26/);
  assert.notEqual(de, us);
  assert.match(formatTime(ms, 'de-DE'), /^\d\d:05:09$/);
  assert.match(formatTime(ms, 'en-US'), /05:09 [AP]M$/);
});

test("counts and significant digits in the browser's language; formatters are reused", () => {
  assert.equal(formatCount(1234, 'de-DE'), '1.234');
  assert.equal(formatCount(1234, 'en'), '1,234');
  assert.equal(formatSignificant(0.017, 3, 'de-DE'), '0,0170');
  assert.equal(formatSignificant(4, 3, 'en'), '4.00');
  assert.equal(formatSignificant(12345, 3, 'en'), '12300', 'no grouping in a legend');
  assert.equal(formatSignificant(NaN, 3, 'en'), 'NaN');
  // A table of hundreds of values must not build hundreds of formatters.
  const made = [];
  const Real = Intl.NumberFormat;
  Intl.NumberFormat = function NumberFormat(...args) {
    made.push(args);
    return new Real(...args);
  };
  try {
    for (let i = 0; i < 100; i++) formatValue(i / 1000, '', 'fr-FR');
  } finally {
    Intl.NumberFormat = Real;
  }
  assert.ok(made.length <= 1, `${made.length} formatters for 100 values`);
});

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { unitText, formatValue, formatTime, formatDateTime } from '../lib/format.js';

test('units read with superscript powers', () => {
  assert.equal(unitText('m3/m3'), 'm³/m³');
  assert.equal(unitText('cm2'), 'cm²');
  assert.equal(unitText('µS/cm'), 'µS/cm');
  assert.equal(unitText('degC'), 'degC');
  assert.equal(unitText('ppm25'), 'ppm25');  // a number, not a power
  assert.equal(unitText(undefined), '');
});

test('values have a fixed number of decimals and the language\'s separator', () => {
  assert.equal(formatValue(0.28, 'm3/m3', 'en'), '0.280 m³/m³');
  assert.equal(formatValue(0.3, '', 'en'), '0.300');
  assert.equal(formatValue(0.284, '', 'de'), '0,284');
  assert.equal(formatValue(212, 'µS/cm', 'en'), '212.0 µS/cm');
  assert.equal(formatValue(1234.56, '', 'de'), '1.234,6');
});

test('dates and times follow the browser\'s language', () => {
  const ms = Date.UTC(2026, 11, 23, 14, 5, 9);
  const de = formatDateTime(ms, 'de-DE');
  const us = formatDateTime(ms, 'en-US');
  assert.match(de, /23\.12\.26/);
  assert.match(us, /12\/23\/26/);
  assert.notEqual(de, us);
  assert.match(formatTime(ms, 'de-DE'), /^\d\d:05:09$/);
  assert.match(formatTime(ms, 'en-US'), /05:09 [AP]M$/);
});

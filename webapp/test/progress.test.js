import { test } from 'node:test';
import assert from 'node:assert/strict';
import { unmappedFigure, variogramText, FIT_MIN_READINGS } from '../lib/progress.js';
import { mapSummary } from '../lib/proto.js';

test('the unmapped share is shown in per cent with its one-line meaning', () => {
  const s = mapSummary({
    version: '3',
    measurementCount: 5,
    unmappedShare: 0.4249,
    unmappedReachM: 20,
  });
  const f = unmappedFigure(s);
  assert.equal(f.value, '42 %');
  assert.match(f.explain, /farther than 20 m \(two cells\) from every reading\. It only falls/);
  assert.equal(unmappedFigure(null).value, '–');
});

test('"not fitted" says why, and how many readings are still to come', () => {
  const prior = mapSummary({
    measurementCount: 6,
    variogram: { model: 'spherical', rangeM: 71.2, fitted: false },
  });
  assert.equal(
    variogramText(prior),
    `spherical, range 71 m (assumed: a variogram is fitted from ${FIT_MIN_READINGS} readings on; ${FIT_MIN_READINGS - 6} to go)`,
  );
  const fitted = mapSummary({
    measurementCount: 30,
    variogram: { model: 'spherical', rangeM: 40, fitted: true },
  });
  assert.equal(variogramText(fitted), 'spherical, range 40 m (fitted to the readings)');
  const large = mapSummary({
    measurementCount: 3000,
    neighbourhoodNmax: 64,
    variogram: { model: 'spherical', rangeM: 40, fitted: true },
  });
  assert.equal(
    variogramText(large),
    'spherical, range 40 m (fitted to the readings; each cell from its 64 nearest readings)',
  );
  assert.equal(variogramText(null), '–');
});

import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  radiiOfCurvature,
  toLocal,
  fromLocal,
  normaliseGrid,
  cellOf,
  cellCentre,
  distanceAndBearing,
  arrowAngleDeg,
  normaliseDeg,
  sameCell,
} from '../lib/geo.js';
import { grid, origin } from './newark-field.js';

const near = (a, b, tol, msg) =>
  assert.ok(Math.abs(a - b) <= tol, `${msg ?? ''} ${a} vs ${b} (±${tol})`);

test('radii of curvature match WGS84 at the equator and the pole', () => {
  const eq = radiiOfCurvature(0);
  near(eq.primeVerticalM, 6378137.0, 1e-6);
  near(eq.meridianM, 6335439.327, 1e-3);
  const pole = radiiOfCurvature(90);
  near(pole.meridianM, pole.primeVerticalM, 1e-6);
  near(pole.meridianM, 6399593.626, 1e-3);
});

test('one degree of latitude and longitude at 45° have their geodesic lengths', () => {
  // Reference lengths (GeographicLib Geodesic): 1° of latitude centred on 45° is 111131.7 m;
  // 1° of longitude along the 45th parallel is 78846.8 m.
  const lat = toLocal({ latDeg: 44.5, lonDeg: 10 }, { latDeg: 45.5, lonDeg: 10 });
  near(lat.northM, 111131.7, 15, 'latitude');
  const lon = toLocal({ latDeg: 45, lonDeg: 10 }, { latDeg: 45, lonDeg: 11 });
  near(lon.eastM, 78846.8, 0.5, 'longitude');
});

test('toLocal and fromLocal are inverse to a millimetre', () => {
  for (const [e, n] of [
    [0, 0],
    [150, 150],
    [-20, 73.5],
    [149.99, 0.01],
  ]) {
    const p = fromLocal(origin, { eastM: e, northM: n });
    const back = toLocal(origin, p);
    near(back.eastM, e, 1e-6);
    near(back.northM, n, 1e-6);
  }
});

test('longitude differences wrap across the antimeridian', () => {
  const o = { latDeg: -17, lonDeg: 179.9995 };
  const east = toLocal(o, { latDeg: -17, lonDeg: -179.9995 });
  assert.ok(east.eastM > 100 && east.eastM < 110, `${east.eastM}`);
  const p = fromLocal(o, { eastM: 106.4, northM: 0 });
  assert.ok(p.lonDeg < -179.99, `${p.lonDeg}`);
});

test('cells: origin is the south-west corner of cell (0, 0); row 0 is south', () => {
  const at = (e, n) => cellOf(grid, fromLocal(origin, { eastM: e, northM: n }));
  assert.deepEqual([at(0.01, 0.01).col, at(0.01, 0.01).row, at(0.01, 0.01).inside], [0, 0, true]);
  assert.deepEqual([at(15, 25).col, at(15, 25).row], [1, 2]);
  assert.deepEqual(
    [at(149.9, 149.9).col, at(149.9, 149.9).row, at(149.9, 149.9).inside],
    [14, 14, true],
  );
  assert.equal(at(150.1, 50).inside, false);
  assert.equal(at(50, -0.1).inside, false);
  assert.equal(at(-0.1, 50).col, -1);
});

test('a cell centre lies in its cell, 5 m from its edges', () => {
  const c = cellCentre(grid, { col: 7, row: 3 });
  const back = cellOf(grid, c);
  assert.deepEqual([back.col, back.row, back.inside], [7, 3, true]);
  near(back.eastM, 75, 1e-6);
  near(back.northM, 35, 1e-6);
});

test('normaliseGrid refuses an incomplete grid', () => {
  assert.equal(normaliseGrid(null), null);
  assert.equal(
    normaliseGrid({ originLatDeg: 1, originLonDeg: 2, cellSizeM: 10, widthCells: 5 }),
    null,
  );
  assert.deepEqual(normaliseGrid({ cellSizeM: 2, widthCells: 3, heightCells: 4 }), {
    originLatDeg: 0,
    originLonDeg: 0,
    cellSizeM: 2,
    widthCells: 3,
    heightCells: 4,
  });
});

test('bearing and distance to points in each direction', () => {
  const p = fromLocal(origin, { eastM: 50, northM: 50 });
  const cases = [
    [0, 30, 0],
    [30, 0, 90],
    [0, -30, 180],
    [-30, 0, 270],
    [20, 20, 45],
    [-20, 20, 315],
  ];
  for (const [de, dn, bearing] of cases) {
    const q = fromLocal(origin, { eastM: 50 + de, northM: 50 + dn });
    const r = distanceAndBearing(p, q);
    near(r.distanceM, Math.hypot(de, dn), 0.01, `distance to ${de},${dn}`);
    near(r.bearingDeg, bearing, 0.01, `bearing to ${de},${dn}`);
  }
  assert.deepEqual(distanceAndBearing(p, p), { distanceM: 0, bearingDeg: 0 });
});

test('the arrow turns against the heading', () => {
  assert.equal(arrowAngleDeg(90, 0), 90);
  assert.equal(arrowAngleDeg(90, 90), 0);
  assert.equal(arrowAngleDeg(10, 350), 20);
  assert.equal(arrowAngleDeg(350, 10), 340);
  assert.equal(arrowAngleDeg(200, null), 200, 'no compass: north-up');
  assert.equal(arrowAngleDeg(200, NaN), 200);
});

test('normaliseDeg and sameCell', () => {
  assert.equal(normaliseDeg(-90), 270);
  assert.equal(normaliseDeg(720), 0);
  assert.equal(normaliseDeg(-360), 0);
  assert.ok(sameCell({}, { col: 0, row: 0 }), 'omitted proto3 fields are zero');
  assert.ok(!sameCell({ col: 1 }, { col: 1, row: 1 }));
  assert.ok(!sameCell(null, { col: 0, row: 0 }));
});

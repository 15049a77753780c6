import { test } from 'node:test';
import assert from 'node:assert/strict';
import { fieldGridPreview, cellsAcross, CELL_TOLERANCE } from '../lib/dashboard-field.js';
import { fromLocal } from '../lib/geo.js';

const ORIGIN = { latDeg: 40.7636, lonDeg: -74.1721 };
const ring = (points, origin = ORIGIN) => {
  const r = points.map(([e, n]) => {
    const p = fromLocal(origin, { eastM: e, northM: n });
    return [p.lonDeg, p.latDeg];
  });
  return [[...r, r[0]]];
};
// A rectangle from its south-west corner (west, south) to its north-east one (east, north).
const rect = (west, south, east, north) =>
  ring([
    [west, south],
    [east, south],
    [east, north],
    [west, north],
  ]);
// A small triangle, for the files whose fault is in the roles of their polygons.
const SLIVER = ring([
  [0, 0],
  [9, 0],
  [9, 9],
]);
const feature = (role, coordinates, type = 'Polygon') => ({
  type: 'Feature',
  properties: role === undefined ? {} : { role },
  geometry: { type, coordinates },
});
const collection = (...features) => JSON.stringify({ type: 'FeatureCollection', features });
// The trial's field: 121 m × 80 m with a pond as a no-go area.
const TRIAL_BOUNDARY = rect(0, 0, 121, 80);
const TRIAL_POND = rect(40, 30, 70, 55);
const TRIAL = collection(feature('boundary', TRIAL_BOUNDARY), feature('nogo', TRIAL_POND));

test('cells across: the ceiling of extent / cell size, a whisker over a cell edge is no cell, at least 2', () => {
  assert.equal(cellsAcross(121, 10), 12);
  assert.equal(cellsAcross(126, 10), 13);
  assert.equal(cellsAcross(120, 10), 12);
  assert.equal(cellsAcross(120 + (10 * CELL_TOLERANCE) / 2, 10), 12);
  assert.equal(cellsAcross(5, 10), 2);
});

test('the form shows the grid a GeoJSON boundary gives, not the 15 × 15 default', () => {
  const p = fieldGridPreview(TRIAL, 10);
  assert.deepEqual([p.widthCells, p.heightCells], [12, 8]);
  assert.ok(Math.abs(p.eastM - 121) < 0.01 && Math.abs(p.northM - 80) < 0.01, JSON.stringify(p));
  assert.deepEqual(fieldGridPreview(TRIAL, 5).widthCells, 24);
  // field.test.mjs's meadow: 120 m × 100 m with a corner cut off → 12 × 10.
  const meadow = collection(
    feature(
      'boundary',
      ring([
        [0, 0],
        [120, 0],
        [120, 70],
        [60, 100],
        [0, 100],
      ]),
    ),
  );
  assert.deepEqual(
    [fieldGridPreview(meadow, 10).widthCells, fieldGridPreview(meadow, 10).heightCells],
    [12, 10],
  );
});

test("the gateway's rules for which polygon is the boundary", () => {
  const lone = JSON.stringify(feature(undefined, rect(0, 0, 30, 30)));
  assert.equal(
    fieldGridPreview(lone, 10).widthCells,
    3,
    'a single polygon without a role is the boundary',
  );
  const named = collection({
    ...feature(undefined, rect(0, 0, 50, 20)),
    properties: { Name: 'Boundary' },
  });
  assert.equal(fieldGridPreview(named, 10).widthCells, 5, 'the name says the role, in any case');
  const multi = collection(
    feature('boundary', [rect(0, 0, 20, 20), rect(40, 0, 60, 35)], 'MultiPolygon'),
  );
  assert.deepEqual(
    [fieldGridPreview(multi, 10).widthCells, fieldGridPreview(multi, 10).heightCells],
    [6, 3],
  );
  assert.match(fieldGridPreview(collection(feature('nogo', SLIVER)), 10).error, /0 boundary/);
  assert.match(
    fieldGridPreview(collection(feature('boundary', SLIVER), feature('boundary', SLIVER)), 10)
      .error,
    /2 boundary/,
  );
  const projected = JSON.stringify({
    ...JSON.parse(TRIAL),
    crs: { type: 'name', properties: { name: 'urn:ogc:def:crs:EPSG::32618' } },
  });
  assert.match(fieldGridPreview(projected, 10).error, /another coordinate system/);
  const wgs = JSON.stringify({
    ...JSON.parse(TRIAL),
    crs: { type: 'name', properties: { name: 'urn:ogc:def:crs:OGC:1.3:CRS84' } },
  });
  assert.equal(fieldGridPreview(wgs, 10).widthCells, 12);
  assert.match(fieldGridPreview('{"type":', 10).error, /not GeoJSON or KML/);
  assert.match(fieldGridPreview('', 10).error, /no field file/);
  assert.match(fieldGridPreview(TRIAL, 0.1).error, /cell size/);
  assert.match(
    fieldGridPreview(
      collection(
        feature('boundary', [
          [
            [500, 0],
            [501, 0],
            [501, 1],
            [500, 0],
          ],
        ]),
      ),
      10,
    ).error,
    /not WGS84/,
  );
});

test('a KML document from Google Earth', () => {
  const coords = (r) => r[0].map(([lon, lat]) => `${lon},${lat},0`).join(' ');
  const placemark = (
    name,
    r,
  ) => `<Placemark><name>${name}</name><Polygon><outerBoundaryIs><LinearRing><coordinates>
      ${coords(r)}
    </coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>`;
  const kml = `<?xml version="1.0" encoding="UTF-8"?><kml xmlns="http://www.opengis.net/kml/2.2"><Document><Folder>
    ${placemark('boundary', TRIAL_BOUNDARY)}
    ${placemark('No-go', TRIAL_POND)}
  </Folder></Document></kml>`;
  assert.deepEqual(
    [fieldGridPreview(kml, 10).widthCells, fieldGridPreview(kml, 10).heightCells],
    [12, 8],
  );
  const extended = `<kml><Placemark><name>Meadow</name><ExtendedData><Data name="role"><value>boundary</value></Data></ExtendedData>
    <Polygon><outerBoundaryIs><LinearRing><coordinates>${coords(rect(0, 0, 45, 45))}</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark></kml>`;
  assert.equal(fieldGridPreview(extended, 10).widthCells, 5);
});

test('far north, where meridians converge, the grid still covers every vertex', () => {
  const north = { latDeg: 69.65, lonDeg: 18.95 };
  // A field whose west-most vertex is its north-west one.
  const doc = collection(
    feature(
      'boundary',
      ring(
        [
          [5, 0],
          [205, 0],
          [205, 150],
          [0, 150],
        ],
        north,
      ),
    ),
  );
  const p = fieldGridPreview(doc, 10);
  assert.deepEqual([p.widthCells, p.heightCells], [21, 15]);
});

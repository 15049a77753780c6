// @ts-check
// The grid a field shape file will give, worked out in the browser before the session is
// created, so that the form shows the size the gateway will make rather than its defaults.
//
// The gateway is the authority (gateway/field_shape.cpp, with GDAL): this follows its rules —
// the one polygon whose role is "boundary" (or a single polygon without a role), its outer
// rings' bounding box in the plane tangent at its south-west corner, cells across = the ceiling
// of extent / cell size less a tolerance, at least 2 — but projects with geo.js, which differs
// from the gateway's frame by millimetres. A boundary drawn to within millimetres of a whole
// number of cells may therefore come out one cell different; the dashboard shows the
// gateway's answer once the session exists.

import { toLocal, fromLocal } from './geo.js';

// gateway/field_shape.cpp: `ceil(extent / cell_size - 0.5)`, at least 2 cells a side. A cell is
// in the field when its centre is, so a boundary that ends less than half a cell past a cell
// edge does not get one more column, which would be all obstacle.
export const CELL_TOLERANCE = 0.5;
export const MIN_CELLS = 2;

/** Cells across an extent of `extentM` metres in cells of `cellSizeM` (the gateway's rule). */
export function cellsAcross(extentM, cellSizeM) {
  return Math.max(MIN_CELLS, Math.ceil(extentM / cellSizeM - CELL_TOLERANCE));
}

// The gateway reads a role from these fields, in this order, and ignores case, '-', '_' and
// spaces ("No-Go" is "nogo").
const ROLE_FIELDS = ['role', 'Role', 'ROLE', 'Name', 'name'];

function roleOf(fields) {
  for (const f of ROLE_FIELDS) {
    const v = fields?.[f];
    if (v === undefined || v === null) continue;
    const role = String(v).toLowerCase().replace(/[-_ ]/g, '');
    if (role === 'boundary' || role === 'nogo') return role;
  }
  return '';
}

// A GeoJSON `crs` member that names anything but WGS84 longitude, latitude: the gateway
// transforms it, which this preview cannot.
function foreignCrs(doc) {
  const name = doc?.crs?.properties?.name;
  if (!name) return false;
  return !/(CRS84|EPSG:{1,2}4326|WGS ?84)$/i.test(String(name));
}

/** The outer rings ([[lon, lat], …] each) of a GeoJSON (multi)polygon; [] for other geometries. */
function outerRings(geometry) {
  if (!geometry) return [];
  if (geometry.type === 'Polygon')
    return geometry.coordinates?.length ? [geometry.coordinates[0]] : [];
  if (geometry.type === 'MultiPolygon')
    return (geometry.coordinates ?? []).filter((p) => p?.length).map((p) => p[0]);
  if (geometry.type === 'GeometryCollection')
    return (geometry.geometries ?? []).flatMap(outerRings);
  return [];
}

function polygonsOfGeojson(doc) {
  const features =
    doc.type === 'FeatureCollection'
      ? (doc.features ?? [])
      : doc.type === 'Feature'
        ? [doc]
        : [{ type: 'Feature', properties: {}, geometry: doc }];
  return features
    .map((f) => ({ role: roleOf(f?.properties), rings: outerRings(f?.geometry) }))
    .filter((p) => p.rings.length);
}

const tagText = (xml, tag) => {
  const m = xml.match(new RegExp(`<(?:\\w+:)?${tag}\\b[^>]*>([\\s\\S]*?)</(?:\\w+:)?${tag}>`, 'i'));
  return m ? m[1].replace(/<!\[CDATA\[([\s\S]*?)\]\]>/g, '$1').trim() : undefined;
};

function polygonsOfKml(text) {
  const placemarks = text.match(/<(?:\w+:)?Placemark\b[\s\S]*?<\/(?:\w+:)?Placemark>/gi) ?? [];
  return placemarks
    .map((p) => {
      const fields = { name: tagText(p, 'name') };
      // <Data name="role"><value>…</value></Data> or <SimpleData name="role">…</SimpleData>
      const data = p.match(
        /<(?:\w+:)?(?:Simple)?Data\s+name="role"[^>]*>([\s\S]*?)<\/(?:\w+:)?(?:Simple)?Data>/i,
      );
      if (data) fields.role = tagText(data[1], 'value') ?? data[1].trim();
      const rings = [
        ...p.matchAll(
          /<(?:\w+:)?outerBoundaryIs\b[\s\S]*?<(?:\w+:)?coordinates>([\s\S]*?)<\/(?:\w+:)?coordinates>/gi,
        ),
      ].map((m) =>
        m[1]
          .trim()
          .split(/\s+/)
          .map((t) => t.split(',').slice(0, 2).map(Number)),
      );
      return { role: roleOf(fields), rings };
    })
    .filter((p) => p.rings.length);
}

/**
 * The grid a field file gives with cells of `cellSizeM` →
 * {widthCells, heightCells, eastM, northM} (eastM × northM the boundary's extent), or
 * {error} saying why there is no preview (the gateway then says what it makes of the file).
 */
export function fieldGridPreview(text, cellSizeM) {
  const doc = String(text ?? '').trim();
  if (!doc) return { error: 'no field file' };
  if (!(cellSizeM >= 0.5 && cellSizeM <= 1000))
    return { error: 'the cell size must be from 0.5 to 1000 m' };
  let polygons;
  if (doc.startsWith('<')) {
    polygons = polygonsOfKml(doc);
  } else {
    let parsed;
    try {
      parsed = JSON.parse(doc);
    } catch {
      return { error: 'the file is not GeoJSON or KML' };
    }
    if (foreignCrs(parsed))
      return { error: 'the file is in another coordinate system: the gateway converts it' };
    polygons = polygonsOfGeojson(parsed);
  }
  let boundaries = polygons.filter((p) => p.role === 'boundary');
  const unnamed = polygons.filter((p) => !p.role);
  if (!boundaries.length && polygons.length === 1 && unnamed.length === 1) boundaries = unnamed;
  if (boundaries.length !== 1)
    return { error: `the file has ${boundaries.length} boundary polygons, not one` };
  const points = boundaries[0].rings
    .flat()
    .filter((c) => Array.isArray(c) && Number.isFinite(c[0]) && Number.isFinite(c[1]))
    .map(([lonDeg, latDeg]) => ({ latDeg, lonDeg }));
  if (
    points.length < 3 ||
    points.some((p) => Math.abs(p.latDeg) > 90 || Math.abs(p.lonDeg) > 180)
  ) {
    return { error: "the boundary's coordinates are not WGS84 longitude, latitude" };
  }
  // The frame at the bounding box's south-west corner, moved (once) so that every vertex has
  // east, north ≥ 0: meridians converge, so the corner in degrees is not quite the one in metres.
  let origin = {
    latDeg: Math.min(...points.map((p) => p.latDeg)),
    lonDeg: Math.min(...points.map((p) => p.lonDeg)),
  };
  let eastM = 0;
  let northM = 0;
  for (let pass = 0; pass < 2; pass++) {
    const local = points.map((p) => toLocal(origin, p));
    const minE = Math.min(0, ...local.map((l) => l.eastM));
    const minN = Math.min(0, ...local.map((l) => l.northM));
    eastM = Math.max(0, ...local.map((l) => l.eastM));
    northM = Math.max(0, ...local.map((l) => l.northM));
    if (minE >= 0 && minN >= 0) break;
    origin = fromLocal(origin, { eastM: minE, northM: minN });
  }
  return {
    widthCells: cellsAcross(eastM, cellSizeM),
    heightCells: cellsAcross(northM, cellSizeM),
    eastM,
    northM,
  };
}

// @ts-check
// Geometry between WGS84 fixes and the session grid.
//
// Frame: a local east/north plane tangent at the grid origin (the south-west corner of cell
// (0, 0)), in metres, x east and y north. Positions are projected with the ellipsoid's radii
// of curvature at the origin latitude (meridian M, prime vertical N):
//   north = M · Δφ,   east = N · cos φ0 · Δλ
// which is the first-order expansion of an exact ENU conversion (what GeographicLib's
// LocalCartesian computes). On a field a few hundred metres across the neglected terms are
// of order d²/R: about 4 mm at 150 m and 3 cm at 500 m, far below GPS accuracy, so cell
// membership agrees with the gateway's except within centimetres of a cell edge.

const WGS84_A_M = 6378137.0;
const WGS84_F = 1 / 298.257223563;
const WGS84_E2 = WGS84_F * (2 - WGS84_F);
const DEG = Math.PI / 180;

/** Radii of curvature (metres) of the WGS84 ellipsoid at a latitude in degrees. */
export function radiiOfCurvature(latDeg) {
  const s = Math.sin(latDeg * DEG);
  const w = Math.sqrt(1 - WGS84_E2 * s * s);
  return {
    meridianM: (WGS84_A_M * (1 - WGS84_E2)) / (w * w * w),
    primeVerticalM: WGS84_A_M / w,
  };
}

/** Longitude difference in degrees, wrapped to [-180, 180). */
function deltaLonDeg(fromDeg, toDeg) {
  let d = (toDeg - fromDeg) % 360;
  if (d >= 180) d -= 360;
  if (d < -180) d += 360;
  return d;
}

/**
 * East/north metres of `point` in the plane tangent at `origin`.
 * Both are {latDeg, lonDeg}.
 */
export function toLocal(origin, point) {
  const { meridianM, primeVerticalM } = radiiOfCurvature(origin.latDeg);
  return {
    eastM:
      primeVerticalM *
      Math.cos(origin.latDeg * DEG) *
      deltaLonDeg(origin.lonDeg, point.lonDeg) *
      DEG,
    northM: meridianM * (point.latDeg - origin.latDeg) * DEG,
  };
}

/** Inverse of toLocal: the {latDeg, lonDeg} at east/north metres from `origin`. */
export function fromLocal(origin, { eastM, northM }) {
  const { meridianM, primeVerticalM } = radiiOfCurvature(origin.latDeg);
  let lonDeg = origin.lonDeg + eastM / (primeVerticalM * Math.cos(origin.latDeg * DEG)) / DEG;
  if (lonDeg >= 180) lonDeg -= 360;
  if (lonDeg < -180) lonDeg += 360;
  return { latDeg: origin.latDeg + northM / meridianM / DEG, lonDeg };
}

/** Normalises a session Grid from its proto3 JSON (omitted fields are zero). */
export function normaliseGrid(grid) {
  if (!grid) return null;
  const g = {
    originLatDeg: Number(grid.originLatDeg ?? 0),
    originLonDeg: Number(grid.originLonDeg ?? 0),
    cellSizeM: Number(grid.cellSizeM ?? 0),
    widthCells: Number(grid.widthCells ?? 0),
    heightCells: Number(grid.heightCells ?? 0),
  };
  if (!(g.cellSizeM > 0) || !(g.widthCells > 0) || !(g.heightCells > 0)) return null;
  return g;
}

function gridOrigin(grid) {
  return { latDeg: grid.originLatDeg, lonDeg: grid.originLonDeg };
}

/**
 * The cell a fix falls in: {col, row, inside, eastM, northM}. `inside` is false off the grid
 * (col/row are then still the unbounded cell indices, useful for drawing).
 */
export function cellOf(grid, point) {
  const { eastM, northM } = toLocal(gridOrigin(grid), point);
  const col = Math.floor(eastM / grid.cellSizeM);
  const row = Math.floor(northM / grid.cellSizeM);
  const inside = col >= 0 && row >= 0 && col < grid.widthCells && row < grid.heightCells;
  return { col, row, inside, eastM, northM };
}

/** WGS84 position of the centre of a cell. */
export function cellCentre(grid, cell) {
  return fromLocal(gridOrigin(grid), {
    eastM: (cell.col + 0.5) * grid.cellSizeM,
    northM: (cell.row + 0.5) * grid.cellSizeM,
  });
}

/** Grid-plane metres (east, north from the origin) of a fix, for drawing. */
export function gridMetres(grid, point) {
  return toLocal(gridOrigin(grid), point);
}

/** Normalises an angle in degrees to [0, 360). */
export function normaliseDeg(deg) {
  // + 0 turns −0 into 0; the outer % maps tiny negative inputs that round to 360 back to 0.
  return (((deg % 360) + 360) % 360) + 0;
}

/**
 * Distance (metres) and initial bearing (degrees clockwise from true north) from one fix to
 * another, in the plane tangent at `from`.
 */
export function distanceAndBearing(from, to) {
  const { eastM, northM } = toLocal(from, to);
  const distanceM = Math.hypot(eastM, northM);
  const bearingDeg = distanceM === 0 ? 0 : normaliseDeg(Math.atan2(eastM, northM) / DEG);
  return { distanceM, bearingDeg };
}

/**
 * Angle at which to draw the arrow on screen, clockwise from the top of the phone: the
 * bearing to the target relative to where the phone points. With no heading (no compass) the
 * arrow is drawn north-up, i.e. the bearing itself.
 */
export function arrowAngleDeg(bearingDeg, headingDeg) {
  if (headingDeg === null || headingDeg === undefined || !Number.isFinite(headingDeg)) {
    return normaliseDeg(bearingDeg);
  }
  return normaliseDeg(bearingDeg - headingDeg);
}

/** True when two cells {col, row} are the same (proto3 JSON omits zero fields). */
export function sameCell(a, b) {
  if (!a || !b) return false;
  return Number(a.col ?? 0) === Number(b.col ?? 0) && Number(a.row ?? 0) === Number(b.row ?? 0);
}

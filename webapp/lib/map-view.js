// @ts-check
// The live map from the gateway's /map JSON: no map tiles, nothing from the internet. North is
// up; one grid cell is a square; row 0 is the south edge.
//
// This file holds the parts free of the canvas, exported for the unit tests: the colour
// scales, the value ranges and the session's uncertainty scale, the layer as RGBA pixels,
// metres ↔ pixels, the people's colours and the legend. map-draw.js draws with them.

import { browserLocales, formatSignificant, unitText } from './format.js';

// Viridis (estimate: perceptually uniform, readable by colour-blind people) and magma
// (uncertainty: bright = unknown), sampled at 9 stops from matplotlib's tables.
export const SCALES = {
  estimate: [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
  ],
  variance: [
    [0, 0, 4],
    [28, 16, 68],
    [79, 18, 123],
    [129, 37, 129],
    [181, 54, 122],
    [229, 80, 100],
    [251, 135, 97],
    [254, 194, 135],
    [252, 253, 191],
  ],
};

/** RGB of a scale at t in [0, 1] (clamped), linear between stops. */
export function colourAt(stops, t) {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(x));
  const f = x - i;
  return stops[i].map((c, k) => Math.round(c + (stops[i + 1][k] - c) * f));
}

/** CSS linear-gradient for a legend. */
export function legendGradient(layer) {
  const stops = SCALES[layer];
  return `linear-gradient(to right, ${stops.map((c, i) => `rgb(${c.join(',')}) ${(100 * i) / (stops.length - 1)}%`).join(', ')})`;
}

/**
 * The value range a layer is coloured over: [lo, hi], over the field's own cells: obstacle
 * cells (outside the boundary, no-go areas) are drawn grey and must not stretch the range; the
 * kriging there is an extrapolation nobody will measure.
 *
 * The estimate uses its own range, for contrast, but never narrower than `minSpan` (in the
 * variable's unit): a map of one reading is flat up to rounding noise, and stretching 1e-15
 * over the whole scale would paint noise as stark purple and yellow. The page passes a
 * fraction of the session's value range.
 *
 * The uncertainty layer is the kriging standard deviation, in the variable's unit, from 0 to
 * `sdScale` when one is given (a scale kept for the session, uncertaintyScale(): the same
 * colour is the same uncertainty in every map, so a map of 20 readings looks more uncertain
 * than one of 134), else to the map's own maximum. A provisional map's "variance" is a distance
 * to the nearest reading, not a deviation: it always uses its own range.
 */
export function layerRange(map, layer, minSpan = 0, { obstacles = [], sdScale = 0 } = {}) {
  const free = obstacles.length
    ? freeValues(map, layer === 'variance' ? map.variance : map.estimate, obstacles)
    : null;
  if (layer === 'variance') {
    if (sdScale > 0 && !map.provisional) return [0, sdScale];
    const v = free
      ? finiteMax(free)
      : Number.isFinite(map.varianceMax) && map.varianceMax > 0
        ? map.varianceMax
        : finiteMax(map.variance);
    return [0, v > 0 ? Math.sqrt(v) : 1];
  }
  let lo = map.estimateMin;
  let hi = map.estimateMax;
  if (free || !Number.isFinite(lo) || !Number.isFinite(hi))
    [lo, hi] = finiteRange(free ?? map.estimate);
  const span = Math.max(minSpan, 1e-9 * Math.max(1, Math.abs(lo), Math.abs(hi)));
  if (hi - lo < span) {
    const mid = (lo + hi) / 2;
    return [mid - span / 2, mid + span / 2];
  }
  return [lo, hi];
}

/**
 * The uncertainty scale of a session (the standard deviation at the top of the colour scale),
 * given the one kept so far (0 before any) and a newly received map. It is set by the first
 * kriged map: the larger of the prior deviation √(nugget + psill) of its variogram (what
 * "nothing known here" means) and the largest deviation over the field's cells, and from then
 * on only grows, when a map's largest deviation exceeds it (a fitted variogram with a larger
 * sill), so that colours never exaggerate what later readings removed. Provisional maps leave it
 * as it is (their layer is not a deviation). `maxSd` caps it (the session's value range: no
 * deviation means more than that).
 */
export function uncertaintyScale(previous, map, { obstacles = [], maxSd = Infinity } = {}) {
  const kept = previous > 0 ? previous : 0;
  if (!map || map.provisional || !map.variance) return kept;
  const v = map.variogram ?? {};
  const sill = (Number(v.nugget) || 0) + (Number(v.psill) || 0);
  const largest = finiteMax(
    obstacles.length ? freeValues(map, map.variance, obstacles) : map.variance,
  );
  const candidate = Math.max(sill > 0 ? Math.sqrt(sill) : 0, largest > 0 ? Math.sqrt(largest) : 0);
  const scale = Math.max(kept, Math.min(maxSd > 0 ? maxSd : Infinity, candidate));
  return scale > 0 ? scale : kept;
}

/** The narrowest estimate range worth a colour scale: 1 % of the session's value range. */
export function minEstimateSpan(session) {
  const range = session ? session.valueMax - session.valueMin : 0;
  return range > 0 ? range / 100 : 0;
}

/**
 * The legend's range labels and the caption under the map, for `map` (null before the first
 * one) shown as `layer` of the session's `variable`; numbers in the browser's language.
 * `options` as for layerRange (obstacles, sdScale), and `locales` for the number format.
 */
export function legendLabels(
  map,
  layer,
  minSpan,
  variable,
  unit = '',
  { obstacles = [], sdScale = 0, locales = browserLocales() } = {},
) {
  if (!map)
    return { lo: '', hi: '', caption: 'No map yet: it appears after the first three readings.' };
  const [lo, hi] = layerRange(map, layer, minSpan, { obstacles, sdScale });
  const unitShown = unitText(unit);
  const u = unitShown ? ` ${unitShown}` : '';
  const fixed = layer === 'variance' && sdScale > 0 && !map.provisional;
  const what =
    layer === 'variance'
      ? `Uncertainty: ± kriging standard deviation of ${variable}${unitShown ? ` in ${unitShown}` : ''}${fixed ? ', on a scale kept for the session' : ''}`
      : `Estimated ${variable}${unitShown ? ` in ${unitShown}` : ''}`;
  const provisional = map.provisional ? ' · provisional (kriging starts at 3 readings)' : '';
  const local =
    map.neighbourhoodNmax > 0 ? ` · each cell from its ${map.neighbourhoodNmax} nearest` : '';
  const sign = layer === 'variance' ? '±' : '';
  return {
    lo: `${sign}${formatSignificant(lo, 3, locales)}${u}`,
    hi: `${sign}${formatSignificant(hi, 3, locales)}${u}`,
    caption: `${what} · version ${map.version} · ${map.measurementCount} readings${local}${provisional}`,
  };
}

/**
 * The legend's elements of a page with the shared markup (ids legend-bar, legend-lo, legend-hi
 * and map-caption) and the map's canvas: what showLegend puts the legend into.
 * @param {(id: string) => HTMLElement | null} $ the page's element lookup
 * @param {HTMLCanvasElement} canvas
 */
export function legendElements($, canvas) {
  return {
    canvas,
    bar: $('legend-bar'),
    lo: $('legend-lo'),
    hi: $('legend-hi'),
    caption: $('map-caption'),
  };
}

/**
 * Puts the map's legend into the page's elements {canvas, bar, lo, hi, caption} (the phone page
 * and the dashboard share that markup): the layer's gradient, its range labels and the caption;
 * the canvas carries the map's version (data-map-version) for whoever waits for a new map, and
 * the legend's top (data-legend-hi, a plain number). The session's obstacles stay out of the
 * range; `sdScale` is the session's uncertainty scale, when the page keeps one.
 */
export function showLegend(
  { canvas, bar, lo, hi, caption },
  map,
  layer,
  session,
  { sdScale = 0 } = {},
) {
  canvas.dataset.mapVersion = String(map?.version ?? 0);
  bar.style.background = legendGradient(layer);
  const obstacles = session.obstacles ?? [];
  const legend = legendLabels(
    map,
    layer,
    minEstimateSpan(session),
    session.variable,
    session.unit,
    { obstacles, sdScale },
  );
  canvas.dataset.legendHi = map
    ? String(layerRange(map, layer, minEstimateSpan(session), { obstacles, sdScale })[1])
    : '';
  lo.textContent = legend.lo;
  hi.textContent = legend.hi;
  caption.textContent = legend.caption;
}

/** The values of the cells that are not obstacles. */
function freeValues(map, values, obstacles) {
  const w = map.widthCells;
  const blocked = new Set(obstacles.map((o) => o.row * w + o.col));
  const out = [];
  for (let i = 0; i < values.length; i++) if (!blocked.has(i)) out.push(values[i]);
  return out;
}

function finiteMax(values) {
  let m = -Infinity;
  for (const v of values) if (Number.isFinite(v) && v > m) m = v;
  return m;
}

function finiteRange(values) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (!Number.isFinite(v)) continue;
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  return Number.isFinite(lo) ? [lo, hi] : [0, 1];
}

export const NO_DATA_RGBA = [200, 200, 200, 255];
export const OBSTACLE_RGBA = [90, 90, 90, 255];

/**
 * A layer as RGBA pixels, one per cell, north up: image row 0 is grid row height−1.
 * Cells without a finite value (obstacles, no data) are grey.
 */
export function layerPixels(map, layer, obstacles = [], minSpan = 0, { sdScale = 0 } = {}) {
  const w = map.widthCells;
  const h = map.heightCells;
  const values =
    layer === 'variance' ? map.variance.map((x) => Math.sqrt(Math.max(0, x))) : map.estimate;
  const [lo, hi] = layerRange(map, layer, minSpan, { obstacles, sdScale });
  const stops = SCALES[layer];
  const out = new Uint8ClampedArray(w * h * 4);
  const blocked = new Set(obstacles.map((o) => o.row * w + o.col));
  for (let row = 0; row < h; row++) {
    for (let col = 0; col < w; col++) {
      const i = row * w + col;
      const p = ((h - 1 - row) * w + col) * 4;
      const v = values[i];
      let rgba;
      if (blocked.has(i)) rgba = OBSTACLE_RGBA;
      else if (!Number.isFinite(v)) rgba = NO_DATA_RGBA;
      else rgba = [...colourAt(stops, (v - lo) / (hi - lo)), 255];
      out.set(rgba, p);
    }
  }
  return out;
}

/**
 * Metres on the grid plane (east, north from the origin) → canvas pixels, fitting the whole
 * grid into widthPx × heightPx with a margin, centred, north up.
 */
/**
 * @param {{widthCells: number, heightCells: number, cellSizeM: number}} grid
 * @param {number} widthPx
 * @param {number} heightPx
 * @param {number | {left: number, right: number, top: number, bottom: number}} [marginPx]
 */
export function fieldTransform(
  { widthCells, heightCells, cellSizeM },
  widthPx,
  heightPx,
  marginPx = 8,
) {
  // A number for the same margin on every side, or {left, right, top, bottom} (room for axes).
  const m =
    typeof marginPx === 'number'
      ? { left: marginPx, right: marginPx, top: marginPx, bottom: marginPx }
      : marginPx;
  const fieldW = widthCells * cellSizeM;
  const fieldH = heightCells * cellSizeM;
  const scale = Math.max(
    1e-9,
    Math.min((widthPx - m.left - m.right) / fieldW, (heightPx - m.top - m.bottom) / fieldH),
  );
  const x0 = m.left + (widthPx - m.left - m.right - fieldW * scale) / 2;
  const y0 = m.top + (heightPx - m.top - m.bottom - fieldH * scale) / 2;
  return {
    scale,
    x0,
    y0,
    toPx: (eastM, northM) => ({ x: x0 + eastM * scale, y: y0 + (fieldH - northM) * scale }),
    cellCentrePx: (cell) => ({
      x: x0 + (cell.col + 0.5) * cellSizeM * scale,
      y: y0 + (fieldH - (cell.row + 0.5) * cellSizeM) * scale,
    }),
    cellPx: cellSizeM * scale,
  };
}

// Distinct, colour-blind-safe hues for agents (Okabe–Ito).
export const AGENT_COLOURS = [
  '#E69F00',
  '#56B4E9',
  '#009E73',
  '#F0E442',
  '#0072B2',
  '#D55E00',
  '#CC79A7',
  '#000000',
];

export function agentColour(agentId, agentIds) {
  const i = agentIds.indexOf(agentId);
  return AGENT_COLOURS[(i < 0 ? 0 : i) % AGENT_COLOURS.length];
}

// Room around the field for the cell numbers (left and bottom) and the north arrow.
export const MAP_MARGINS = Object.freeze({ left: 30, right: 10, top: 10, bottom: 24 });

// Drawing the live map on a canvas, from the gateway's /map JSON: no map tiles, nothing from
// the internet. North is up; one grid cell is a square; row 0 is the south edge.
//
// The pure parts (colour scales, the layer as RGBA pixels, metres ↔ pixels) are exported for
// the unit tests; drawField() is the only function that touches a canvas.

import { browserLocales, formatSignificant, unitText } from './format.js';

// Viridis (estimate: perceptually uniform, readable by colour-blind people) and magma
// (uncertainty: bright = unknown), sampled at 9 stops from matplotlib's tables.
export const SCALES = {
  estimate: [
    [68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
    [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37],
  ],
  variance: [
    [0, 0, 4], [28, 16, 68], [79, 18, 123], [129, 37, 129], [181, 54, 122],
    [229, 80, 100], [251, 135, 97], [254, 194, 135], [252, 253, 191],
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
  const free = obstacles.length ? freeValues(map, layer === 'variance' ? map.variance : map.estimate, obstacles) : null;
  if (layer === 'variance') {
    if (sdScale > 0 && !map.provisional) return [0, sdScale];
    const v = free ? finiteMax(free)
      : Number.isFinite(map.varianceMax) && map.varianceMax > 0 ? map.varianceMax : finiteMax(map.variance);
    return [0, v > 0 ? Math.sqrt(v) : 1];
  }
  let lo = map.estimateMin;
  let hi = map.estimateMax;
  if (free || !Number.isFinite(lo) || !Number.isFinite(hi)) [lo, hi] = finiteRange(free ?? map.estimate);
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
  const largest = finiteMax(obstacles.length ? freeValues(map, map.variance, obstacles) : map.variance);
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
export function legendLabels(map, layer, minSpan, variable, unit = '', { obstacles = [], sdScale = 0, locales = browserLocales() } = {}) {
  if (!map) return { lo: '', hi: '', caption: 'No map yet: it appears after the first three readings.' };
  const [lo, hi] = layerRange(map, layer, minSpan, { obstacles, sdScale });
  const unitShown = unitText(unit);
  const u = unitShown ? ` ${unitShown}` : '';
  const fixed = layer === 'variance' && sdScale > 0 && !map.provisional;
  const what = layer === 'variance'
    ? `Uncertainty: ± kriging standard deviation of ${variable}${unitShown ? ` in ${unitShown}` : ''}${fixed ? ', on a scale kept for the session' : ''}`
    : `Estimated ${variable}${unitShown ? ` in ${unitShown}` : ''}`;
  const provisional = map.provisional ? ' · provisional (kriging starts at 3 readings)' : '';
  const local = map.neighbourhoodNmax > 0 ? ` · each cell from its ${map.neighbourhoodNmax} nearest` : '';
  const sign = layer === 'variance' ? '±' : '';
  return {
    lo: `${sign}${formatSignificant(lo, 3, locales)}${u}`,
    hi: `${sign}${formatSignificant(hi, 3, locales)}${u}`,
    caption: `${what} · version ${map.version} · ${map.measurementCount} readings${local}${provisional}`,
  };
}

/**
 * Puts the map's legend into the page's elements {canvas, bar, lo, hi, caption} (the phone page
 * and the dashboard share that markup): the layer's gradient, its range labels and the caption;
 * the canvas carries the map's version (data-map-version) for whoever waits for a new map, and
 * the legend's top (data-legend-hi, a plain number). The session's obstacles stay out of the
 * range; `sdScale` is the session's uncertainty scale, when the page keeps one.
 */
export function showLegend({ canvas, bar, lo, hi, caption }, map, layer, session, { sdScale = 0 } = {}) {
  canvas.dataset.mapVersion = String(map?.version ?? 0);
  bar.style.background = legendGradient(layer);
  const obstacles = session.obstacles ?? [];
  const legend = legendLabels(map, layer, minEstimateSpan(session), session.variable, session.unit, { obstacles, sdScale });
  canvas.dataset.legendHi = map ? String(layerRange(map, layer, minEstimateSpan(session), { obstacles, sdScale })[1]) : '';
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
  const values = layer === 'variance' ? map.variance.map((x) => Math.sqrt(Math.max(0, x))) : map.estimate;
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
export function fieldTransform({ widthCells, heightCells, cellSizeM }, widthPx, heightPx, marginPx = 8) {
  // A number for the same margin on every side, or {left, right, top, bottom} (room for axes).
  const m = typeof marginPx === 'number'
    ? { left: marginPx, right: marginPx, top: marginPx, bottom: marginPx }
    : marginPx;
  const fieldW = widthCells * cellSizeM;
  const fieldH = heightCells * cellSizeM;
  const scale = Math.max(1e-9, Math.min((widthPx - m.left - m.right) / fieldW, (heightPx - m.top - m.bottom) / fieldH));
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
export const AGENT_COLOURS = ['#E69F00', '#56B4E9', '#009E73', '#F0E442', '#0072B2', '#D55E00', '#CC79A7', '#000000'];

export function agentColour(agentId, agentIds) {
  const i = agentIds.indexOf(agentId);
  return AGENT_COLOURS[(i < 0 ? 0 : i) % AGENT_COLOURS.length];
}

/** The step between numbered cells on an axis so that labels are at least `minGapPx` apart. */
export function tickStep(cellPx, minGapPx = 22) {
  for (const step of [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000]) {
    if (step * cellPx >= minGapPx) return step;
  }
  return 1000;
}

/** A round scale-bar length in metres (1, 2, 5 × 10^k) no longer than `maxPx` at `pxPerM`. */
export function scaleBarMetres(pxPerM, maxPx) {
  const maxM = maxPx / pxPerM;
  let best = 0;
  for (let k = -1; k <= 5; k++) {
    for (const d of [1, 2, 5]) {
      const m = d * 10 ** k;
      if (m <= maxM) best = m;
    }
  }
  return best;
}

/**
 * Places name labels beside their points so that no two overlap (and none covers another's
 * point): for each label, in order, the first free spot among eight around its point, then
 * further out; a label that finds none is stacked below the lowest one with a leader line.
 * @param {Array<{x, y, w, h}>} items point (x, y) and label size in pixels
 * @param {{width, height}} bounds the canvas
 * @returns {Array<{x, y, leader: boolean}>} top-left corner of each label
 */
export function placeLabels(items, bounds, radius = 8) {
  const placed = [];
  const points = items.map((it) => ({ x: it.x - radius, y: it.y - radius, w: 2 * radius, h: 2 * radius }));
  const hits = (r) => placed.some((p) => overlap(p, r)) || points.some((p) => overlap(p, r));
  const inside = (r) => r.x >= 0 && r.y >= 0 && r.x + r.w <= bounds.width && r.y + r.h <= bounds.height;
  const out = [];
  for (const it of items) {
    let chosen = null;
    for (const d of [1, 2, 3]) {
      const g = radius * d + 2;
      const spots = [
        [it.x + g, it.y - g - it.h], [it.x + g, it.y + g], [it.x - g - it.w, it.y - g - it.h], [it.x - g - it.w, it.y + g],
        [it.x + g, it.y - it.h / 2], [it.x - g - it.w, it.y - it.h / 2], [it.x - it.w / 2, it.y - g - it.h], [it.x - it.w / 2, it.y + g],
      ];
      for (const [x, y] of spots) {
        const r = { x, y, w: it.w, h: it.h };
        if (inside(r) && !hits(r)) { chosen = r; break; }
      }
      if (chosen) break;
    }
    let leader = false;
    if (!chosen) {
      // Stack: the first free row below the point, moving down until nothing overlaps.
      let y = it.y + radius + 2;
      const x = Math.min(Math.max(0, it.x - it.w / 2), bounds.width - it.w);
      let r = { x, y, w: it.w, h: it.h };
      for (let i = 0; i < 200 && hits(r); i++) {
        y += it.h + 1;
        if (y + it.h > bounds.height) y = 0;
        r = { x, y, w: it.w, h: it.h };
      }
      chosen = r;
      leader = true;
    }
    placed.push(chosen);
    out.push({ x: chosen.x, y: chosen.y, leader });
  }
  return out;
}

function overlap(a, b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

// Room around the field for the cell numbers (left and bottom) and the north arrow.
export const MAP_MARGINS = Object.freeze({ left: 30, right: 10, top: 10, bottom: 24 });

/**
 * Draws the field.
 * @param {CanvasRenderingContext2D} ctx
 * @param {object} v
 * @param {{widthCells, heightCells, cellSizeM}} v.grid
 * @param {object|null} v.map normalised Map (proto.js), or null before the first map
 * @param {'estimate'|'variance'} v.layer ('variance' is drawn as the standard deviation)
 * @param {number} [v.minSpan] narrowest estimate range (layerRange)
 * @param {number} [v.sdScale] the session's uncertainty scale (uncertaintyScale), 0 for none
 * @param {Array<{col,row}>} [v.obstacles]
 * @param {Array<{eastM,northM}>} [v.track] the phone's own path
 * @param {Array<{eastM,northM}>} [v.readings] where readings were taken
 * @param {Array<{id,label,colour,eastM,northM,self,gone}>} [v.agents]
 * @param {Array<{colour, waypoint?, goal?, route?, selected?}>} [v.goals] cells; the goal (✕)
 *   and the route are drawn for the selected person only, the next cell (square) for everyone
 */
export function drawField(ctx, v) {
  const { canvas } = ctx;
  const t = fieldTransform(v.grid, canvas.width, canvas.height, MAP_MARGINS);
  const { widthCells: w, heightCells: h } = v.grid;
  ctx.save();
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = '#ffffff';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = '#e8e8e8';
  ctx.fillRect(t.x0, t.y0, w * t.cellPx, h * t.cellPx);
  drawMapLayer(ctx, t, v, w, h);
  drawObstacles(ctx, t, v.obstacles ?? []);
  drawCellLines(ctx, t, w, h);
  ctx.strokeStyle = '#333';
  ctx.lineWidth = 2;
  ctx.strokeRect(t.x0, t.y0, w * t.cellPx, h * t.cellPx);
  drawAxes(ctx, t, w, h);
  drawTrack(ctx, t, v.track);
  drawReadings(ctx, t, v.readings ?? []);
  for (const g of v.goals ?? []) drawGoal(ctx, t, g);
  drawAgents(ctx, t, v.agents ?? []);
  drawNorthArrow(ctx, t.x0 + w * t.cellPx - 18, t.y0 + 8);
  drawScaleBar(ctx, t, w, h);
  ctx.restore();
  return t;
}

/** The map's layer (estimate or uncertainty), one pixel per cell scaled up, when it fits the grid. */
function drawMapLayer(ctx, t, v, w, h) {
  if (!v.map || v.map.widthCells !== w || v.map.heightCells !== h) return;
  const pixels = layerPixels(v.map, v.layer, v.obstacles ?? [], v.minSpan ?? 0, { sdScale: v.sdScale ?? 0 });
  const tile = (typeof OffscreenCanvas !== 'undefined')
    ? new OffscreenCanvas(w, h)
    : Object.assign(document.createElement('canvas'), { width: w, height: h });
  tile.getContext('2d').putImageData(new ImageData(pixels, w, h), 0, 0);
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(tile, t.x0, t.y0, w * t.cellPx, h * t.cellPx);
}

/** Obstacles (outside the field's boundary, no-go areas) hatched, so they read as "not here" on either layer. */
function drawObstacles(ctx, t, obstacles) {
  for (const o of obstacles) {
    const c = t.cellCentrePx(o);
    const x = c.x - t.cellPx / 2;
    const y = c.y - t.cellPx / 2;
    ctx.fillStyle = `rgb(${OBSTACLE_RGBA.slice(0, 3).join(',')})`;
    ctx.fillRect(x, y, t.cellPx, t.cellPx);
    if (t.cellPx >= 8) {
      ctx.strokeStyle = 'rgba(255,255,255,0.35)';
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(x, y + t.cellPx);
      ctx.lineTo(x + t.cellPx, y);
      ctx.stroke();
    }
  }
}

/** Cell lines, only while cells are big enough to tell apart. */
function drawCellLines(ctx, t, w, h) {
  if (t.cellPx < 6) return;
  ctx.strokeStyle = 'rgba(0,0,0,0.15)';
  ctx.lineWidth = 1;
  ctx.beginPath();
  for (let c = 0; c <= w; c++) {
    const x = t.x0 + c * t.cellPx;
    ctx.moveTo(x, t.y0);
    ctx.lineTo(x, t.y0 + h * t.cellPx);
  }
  for (let r = 0; r <= h; r++) {
    const y = t.y0 + r * t.cellPx;
    ctx.moveTo(t.x0, y);
    ctx.lineTo(t.x0 + w * t.cellPx, y);
  }
  ctx.stroke();
}

/** The walked track, white with a dark core. */
function drawTrack(ctx, t, track) {
  if (!track || track.length < 2) return;
  ctx.strokeStyle = 'rgba(255,255,255,0.9)';
  ctx.lineWidth = 3;
  ctx.beginPath();
  track.forEach((p, i) => {
    const q = t.toPx(p.eastM, p.northM);
    if (i === 0) ctx.moveTo(q.x, q.y); else ctx.lineTo(q.x, q.y);
  });
  ctx.stroke();
  ctx.strokeStyle = 'rgba(0,0,0,0.6)';
  ctx.lineWidth = 1;
  ctx.stroke();
}

/** Each reading a white dot. */
function drawReadings(ctx, t, readings) {
  for (const r of readings) {
    const q = t.toPx(r.eastM, r.northM);
    ctx.fillStyle = '#fff';
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.arc(q.x, q.y, 3, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
  }
}

/** A person's next cell (a square), and for the selected person the goal (✕) and route. */
function drawGoal(ctx, t, g) {
  if (g.selected && g.route && g.route.length > 0) {
    ctx.lineWidth = 3;
    ctx.setLineDash([6, 4]);
    for (const [colour, width] of [['#fff', 5], [g.colour, 3]]) {
      ctx.strokeStyle = colour;
      ctx.lineWidth = width;
      ctx.beginPath();
      g.route.forEach((cell, i) => {
        const q = t.cellCentrePx(cell);
        if (i === 0) ctx.moveTo(q.x, q.y); else ctx.lineTo(q.x, q.y);
      });
      ctx.stroke();
    }
    ctx.setLineDash([]);
  }
  if (g.selected && g.goal) {
    const q = t.cellCentrePx(g.goal);
    const s = Math.max(6, t.cellPx * 0.35);
    for (const [colour, width] of [['#fff', 6], [g.colour, 3]]) {
      ctx.strokeStyle = colour;
      ctx.lineWidth = width;
      ctx.beginPath();
      ctx.moveTo(q.x - s, q.y - s); ctx.lineTo(q.x + s, q.y + s);
      ctx.moveTo(q.x + s, q.y - s); ctx.lineTo(q.x - s, q.y + s);
      ctx.stroke();
    }
  }
  if (g.waypoint) {
    const q = t.cellCentrePx(g.waypoint);
    const s = Math.max(5, t.cellPx * 0.45);
    for (const [colour, width] of [['#fff', 5], [g.colour, 3]]) {
      ctx.strokeStyle = colour;
      ctx.lineWidth = width;
      ctx.strokeRect(q.x - s, q.y - s, 2 * s, 2 * s);
    }
  }
}

/** People as coloured dots (faded when gone), with labels moved apart so none hides another. */
function drawAgents(ctx, t, agents) {
  const { canvas } = ctx;
  const points = agents.map((a) => t.toPx(a.eastM, a.northM));
  agents.forEach((a, i) => {
    const q = points[i];
    ctx.globalAlpha = a.gone ? 0.45 : 1;
    ctx.fillStyle = a.colour;
    ctx.strokeStyle = a.self ? '#b00' : '#000';
    ctx.lineWidth = a.self ? 3 : 1.5;
    ctx.beginPath();
    ctx.arc(q.x, q.y, a.self ? 8 : 6, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    ctx.globalAlpha = 1;
  });
  ctx.font = '600 13px system-ui, sans-serif';
  ctx.textBaseline = 'top';
  const labelled = agents.map((a, i) => ({ a, q: points[i], text: a.gone ? `${a.label} (gone)` : a.label })).filter((x) => x.text);
  const spots = placeLabels(labelled.map(({ q, text }) => ({ x: q.x, y: q.y, w: ctx.measureText(text).width + 6, h: 17 })),
    { width: canvas.width, height: canvas.height });
  labelled.forEach(({ q, text, a }, i) => {
    const p = spots[i];
    const wPx = ctx.measureText(text).width + 6;
    if (p.leader) {
      ctx.strokeStyle = '#000';
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(q.x, q.y);
      ctx.lineTo(p.x + wPx / 2, p.y);
      ctx.stroke();
    }
    ctx.fillStyle = 'rgba(255,255,255,0.92)';
    ctx.fillRect(p.x, p.y, wPx, 17);
    ctx.strokeStyle = a.colour;
    ctx.lineWidth = 2;
    ctx.strokeRect(p.x, p.y, wPx, 17);
    ctx.fillStyle = '#000';
    ctx.fillText(text, p.x + 3, p.y + 2);
  });

}

function drawAxes(ctx, t, w, h) {
  const step = tickStep(t.cellPx);
  ctx.fillStyle = '#111';
  ctx.font = '12px system-ui, sans-serif';
  ctx.textBaseline = 'top';
  ctx.textAlign = 'center';
  for (let c = 0; c < w; c += step) {
    const q = t.cellCentrePx({ col: c, row: 0 });
    ctx.fillText(String(c), q.x, t.y0 + h * t.cellPx + 4);
  }
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (let r = 0; r < h; r += step) {
    const q = t.cellCentrePx({ col: 0, row: r });
    ctx.fillText(String(r), t.x0 - 4, q.y);
  }
  ctx.textAlign = 'left';
}

function drawNorthArrow(ctx, x, y) {
  ctx.fillStyle = 'rgba(255,255,255,0.9)';
  ctx.beginPath();
  ctx.arc(x, y + 14, 15, 0, 2 * Math.PI);
  ctx.fill();
  ctx.fillStyle = '#111';
  ctx.beginPath();
  ctx.moveTo(x, y + 1);
  ctx.lineTo(x + 6, y + 15);
  ctx.lineTo(x, y + 12);
  ctx.lineTo(x - 6, y + 15);
  ctx.closePath();
  ctx.fill();
  ctx.font = '700 10px system-ui, sans-serif';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  ctx.fillText('N', x, y + 17);
  ctx.textAlign = 'left';
}

function drawScaleBar(ctx, t, w, h) {
  const fieldPx = w * t.cellPx;
  const metres = scaleBarMetres(t.scale, fieldPx / 3);
  if (!(metres > 0)) return;
  const len = metres * t.scale;
  const x = t.x0 + fieldPx - len - 8;
  const y = t.y0 + h * t.cellPx - 12;
  ctx.fillStyle = 'rgba(255,255,255,0.9)';
  ctx.fillRect(x - 4, y - 16, len + 8, 22);
  ctx.fillStyle = '#111';
  ctx.fillRect(x, y, len, 4);
  ctx.fillRect(x, y - 3, 2, 7);
  ctx.fillRect(x + len - 2, y - 3, 2, 7);
  ctx.font = '600 11px system-ui, sans-serif';
  ctx.textBaseline = 'bottom';
  ctx.textAlign = 'center';
  ctx.fillText(`${metres} m`, x + len / 2, y - 1);
  ctx.textAlign = 'left';
}

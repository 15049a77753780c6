// @ts-check
// Drawing the live map on a canvas (map-view.js has the scales, the pixels and the transform it
// draws with): the layer, obstacles, cell lines and numbers, the track, the readings, the
// people with their labels kept apart, goals and routes, the north arrow and a scale bar.
// drawField() is the only function that touches a canvas; the label placement and the steps
// of the axes and the scale bar are exported for the unit tests.

import { fieldTransform, layerPixels, MAP_MARGINS, OBSTACLE_RGBA } from './map-view.js';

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
  const points = items.map((it) => ({
    x: it.x - radius,
    y: it.y - radius,
    w: 2 * radius,
    h: 2 * radius,
  }));
  const hits = (r) => placed.some((p) => overlap(p, r)) || points.some((p) => overlap(p, r));
  const inside = (r) =>
    r.x >= 0 && r.y >= 0 && r.x + r.w <= bounds.width && r.y + r.h <= bounds.height;
  const out = [];
  for (const it of items) {
    let chosen = null;
    for (const d of [1, 2, 3]) {
      const g = radius * d + 2;
      const spots = [
        [it.x + g, it.y - g - it.h],
        [it.x + g, it.y + g],
        [it.x - g - it.w, it.y - g - it.h],
        [it.x - g - it.w, it.y + g],
        [it.x + g, it.y - it.h / 2],
        [it.x - g - it.w, it.y - it.h / 2],
        [it.x - it.w / 2, it.y - g - it.h],
        [it.x - it.w / 2, it.y + g],
      ];
      for (const [x, y] of spots) {
        const r = { x, y, w: it.w, h: it.h };
        if (inside(r) && !hits(r)) {
          chosen = r;
          break;
        }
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
  const pixels = layerPixels(v.map, v.layer, v.obstacles ?? [], v.minSpan ?? 0, {
    sdScale: v.sdScale ?? 0,
  });
  const tile =
    typeof OffscreenCanvas !== 'undefined'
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
    if (i === 0) ctx.moveTo(q.x, q.y);
    else ctx.lineTo(q.x, q.y);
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
    for (const [colour, width] of [
      ['#fff', 5],
      [g.colour, 3],
    ]) {
      ctx.strokeStyle = colour;
      ctx.lineWidth = width;
      ctx.beginPath();
      g.route.forEach((cell, i) => {
        const q = t.cellCentrePx(cell);
        if (i === 0) ctx.moveTo(q.x, q.y);
        else ctx.lineTo(q.x, q.y);
      });
      ctx.stroke();
    }
    ctx.setLineDash([]);
  }
  if (g.selected && g.goal) {
    const q = t.cellCentrePx(g.goal);
    const s = Math.max(6, t.cellPx * 0.35);
    for (const [colour, width] of [
      ['#fff', 6],
      [g.colour, 3],
    ]) {
      ctx.strokeStyle = colour;
      ctx.lineWidth = width;
      ctx.beginPath();
      ctx.moveTo(q.x - s, q.y - s);
      ctx.lineTo(q.x + s, q.y + s);
      ctx.moveTo(q.x + s, q.y - s);
      ctx.lineTo(q.x - s, q.y + s);
      ctx.stroke();
    }
  }
  if (g.waypoint) {
    const q = t.cellCentrePx(g.waypoint);
    const s = Math.max(5, t.cellPx * 0.45);
    for (const [colour, width] of [
      ['#fff', 5],
      [g.colour, 3],
    ]) {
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
  const labelled = agents
    .map((a, i) => ({ a, q: points[i], text: a.gone ? `${a.label} (gone)` : a.label }))
    .filter((x) => x.text);
  const spots = placeLabels(
    labelled.map(({ q, text }) => ({ x: q.x, y: q.y, w: ctx.measureText(text).width + 6, h: 17 })),
    { width: canvas.width, height: canvas.height },
  );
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

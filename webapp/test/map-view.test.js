import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  colourAt,
  SCALES,
  layerPixels,
  layerRange,
  uncertaintyScale,
  minEstimateSpan,
  fieldTransform,
  NO_DATA_RGBA,
  OBSTACLE_RGBA,
  agentColour,
  AGENT_COLOURS,
  legendGradient,
  legendLabels,
  showLegend,
} from '../lib/map-view.js';
import { tickStep, scaleBarMetres, placeLabels } from '../lib/map-draw.js';
import { map as parseMap } from '../lib/proto.js';

test('colour scales: ends, midpoint interpolation, clamping', () => {
  const s = SCALES.estimate;
  assert.deepEqual(colourAt(s, 0), s[0]);
  assert.deepEqual(colourAt(s, 1), s.at(-1));
  assert.deepEqual(colourAt(s, -3), s[0]);
  assert.deepEqual(colourAt(s, 7), s.at(-1));
  assert.deepEqual(colourAt(s, NaN), s[0]);
  const mid = colourAt(s, 1 / 16); // halfway between stops 0 and 1
  assert.deepEqual(
    mid,
    s[0].map((c, i) => Math.round((c + s[1][i]) / 2)),
  );
  assert.match(legendGradient('variance'), /^linear-gradient\(to right, rgb\(0,0,4\) 0%/);
});

// A 3 × 2 map, rows from the south: row 0 = [0, 1, 2], row 1 = [3, 4, NaN].
const m = parseMap({
  version: '3',
  widthCells: 3,
  heightCells: 2,
  cellSizeM: 10,
  estimate: [0, 1, 2, 3, 4, 'NaN'],
  variance: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5],
  estimateMin: 0,
  estimateMax: 4,
  varianceMax: 1,
});

test('layer pixels are north up, scaled over the layer range, grey where no value', () => {
  const px = layerPixels(m, 'estimate', [{ col: 1, row: 0 }]);
  const at = (x, y) => [...px.slice((y * 3 + x) * 4, (y * 3 + x) * 4 + 4)];
  assert.deepEqual(
    at(0, 1),
    [...SCALES.estimate[0], 255],
    'south-west cell (value 0) is the bottom-left pixel',
  );
  assert.deepEqual(
    at(1, 0),
    [...SCALES.estimate.at(-1), 255],
    'cell (1, 1) = 4, the maximum, top middle',
  );
  assert.deepEqual(at(2, 0), NO_DATA_RGBA, 'NaN');
  assert.deepEqual(at(1, 1), OBSTACLE_RGBA, 'obstacle');
  // The uncertainty layer is the standard deviation: √0.5 of √1 up the scale.
  const v = layerPixels(m, 'variance');
  assert.deepEqual([...v.slice(0, 4)], [...colourAt(SCALES.variance, Math.sqrt(0.5)), 255]);
});

test('layer ranges fall back to the data, and a flat map is not degenerate', () => {
  assert.deepEqual(layerRange(m, 'estimate'), [0, 4]);
  assert.deepEqual(layerRange(m, 'variance'), [0, 1]);
  const flat = parseMap({
    widthCells: 2,
    heightCells: 2,
    estimate: [0.3, 0.3, 0.3, 0.3],
    variance: [],
  });
  const [lo, hi] = layerRange(flat, 'estimate');
  assert.ok(hi > lo && Math.abs((lo + hi) / 2 - 0.3) < 1e-12, 'a flat map is drawn mid-scale');
  assert.deepEqual(layerRange(flat, 'variance'), [0, 1]);
  // One reading: flat up to rounding noise. With the session's span it stays mid-scale.
  const noisy = parseMap({
    widthCells: 2,
    heightCells: 1,
    estimate: [0.325, 0.325 + 1e-13],
    estimateMin: 0.325,
    estimateMax: 0.325 + 1e-13,
  });
  const span = minEstimateSpan({ valueMin: 0, valueMax: 0.7 });
  assert.ok(Math.abs(span - 0.007) < 1e-12);
  const [a, b] = layerRange(noisy, 'estimate', span);
  assert.ok(Math.abs(b - a - span) < 1e-12);
  const px = layerPixels(noisy, 'estimate', [], span);
  assert.deepEqual([...px.slice(0, 3)], [...px.slice(4, 7)], 'noise does not change the colour');
  assert.deepEqual(layerRange(m, 'estimate', span), [0, 4], 'a real range is kept');
  assert.equal(minEstimateSpan(null), 0);
});

test('the field transform fits the grid, north up, centred', () => {
  const t = fieldTransform({ widthCells: 10, heightCells: 5, cellSizeM: 10 }, 216, 216, 8);
  assert.equal(t.scale, 2); // 100 m wide into 200 px
  assert.deepEqual(t.toPx(0, 0), { x: 8, y: 108 + 50 }, 'origin is the bottom-left corner');
  assert.deepEqual(t.toPx(100, 50), { x: 208, y: 58 });
  assert.deepEqual(t.cellCentrePx({ col: 0, row: 4 }), { x: 18, y: 68 });
  assert.equal(t.cellPx, 20);
});

test('agents keep their colour by position in the list', () => {
  const ids = ['a1', 'a2', 'a3'];
  assert.equal(agentColour('a2', ids), AGENT_COLOURS[1]);
  assert.equal(agentColour('zz', ids), AGENT_COLOURS[0]);
});

test('the legend names the layer, the version and the readings, or says there is no map', () => {
  assert.deepEqual(legendLabels(null, 'estimate', 0, 'vwc'), {
    lo: '',
    hi: '',
    caption: 'No map yet: it appears after the first three readings.',
  });
  const shown = legendLabels({ ...m, version: 7, measurementCount: 12 }, 'estimate', 0, 'vwc', '', {
    locales: 'en',
  });
  assert.deepEqual([shown.lo, shown.hi], ['0.00', '4.00']);
  assert.equal(shown.caption, 'Estimated vwc · version 7 · 12 readings');
  const local = legendLabels(
    { ...m, version: 9, measurementCount: 2500, neighbourhoodNmax: 64 },
    'estimate',
    0,
    'vwc',
    '',
    { locales: 'en' },
  );
  assert.equal(
    local.caption,
    'Estimated vwc · version 9 · 2500 readings · each cell from its 64 nearest',
    'a map kriged in a moving neighbourhood says so',
  );
  const early = legendLabels(
    { ...m, version: 1, measurementCount: 1, provisional: true },
    'variance',
    0,
    'vwc',
    'm3/m3',
    { locales: 'en' },
  );
  assert.match(
    early.caption,
    /^Uncertainty: ± kriging standard deviation of vwc in m³\/m³ · version 1 · 1 readings · provisional/,
  );
  assert.deepEqual(
    [early.lo, early.hi],
    ['±0.00 m³/m³', '±1.00 m³/m³'],
    'the legend names the unit',
  );
  const withUnit = legendLabels(
    { ...m, version: 7, measurementCount: 12 },
    'estimate',
    0,
    'vwc',
    'm3/m3',
    { locales: 'en' },
  );
  assert.equal(withUnit.hi, '4.00 m³/m³');
  const german = legendLabels(
    { ...m, version: 7, measurementCount: 12 },
    'variance',
    0,
    'vwc',
    'm3/m3',
    { locales: 'de-DE', sdScale: 0.017 },
  );
  assert.deepEqual(
    [german.lo, german.hi],
    ['±0,00 m³/m³', '±0,0170 m³/m³'],
    "numbers in the browser's language",
  );
  assert.match(german.caption, /on a scale kept for the session/);
});

test('axis numbers thin out on small cells; the scale bar is a round length', () => {
  assert.equal(tickStep(40), 1);
  assert.equal(tickStep(15), 2);
  assert.equal(tickStep(5), 5);
  assert.equal(tickStep(1), 50);
  assert.equal(scaleBarMetres(4, 200), 50, '200 px at 4 px/m is 50 m');
  assert.equal(scaleBarMetres(4, 190), 20);
  assert.equal(scaleBarMetres(0.5, 180), 200);
});

test("name labels never overlap each other or anyone's dot", () => {
  // Five people within a few pixels of each other (they stand together at the car).
  const items = [0, 1, 2, 3, 4].map((i) => ({ x: 200 + i, y: 200 + (i % 2), w: 50, h: 17 }));
  const spots = placeLabels(items, { width: 400, height: 400 });
  const rects = spots.map((p, i) => ({ x: p.x, y: p.y, w: items[i].w, h: items[i].h }));
  const overlap = (a, b) =>
    a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
  for (let i = 0; i < rects.length; i++) {
    for (let j = i + 1; j < rects.length; j++)
      assert.equal(overlap(rects[i], rects[j]), false, `labels ${i} and ${j}`);
    for (const it of items)
      assert.equal(
        overlap(rects[i], { x: it.x - 8, y: it.y - 8, w: 16, h: 16 }),
        false,
        `label ${i} on a dot`,
      );
    assert.ok(
      rects[i].x >= 0 && rects[i].y >= 0 && rects[i].x + 50 <= 400 && rects[i].y + 17 <= 400,
    );
  }
  // A lone person's label sits beside the dot, up and right.
  const [alone] = placeLabels([{ x: 100, y: 100, w: 40, h: 17 }], { width: 400, height: 400 });
  assert.deepEqual(alone, { x: 110, y: 100 - 10 - 17, leader: false });
});

test('showLegend fills the legend elements and marks the canvas with the map version', () => {
  const el = () => ({ textContent: '', style: {}, dataset: {} });
  const els = { canvas: el(), bar: el(), lo: el(), hi: el(), caption: el() };
  const session = { valueMin: 0, valueMax: 0.7, variable: 'vwc', unit: 'm3/m3' };
  const map = {
    version: 4,
    measurementCount: 6,
    provisional: false,
    estimate: [0.1, 0.3],
    variance: [0.01, 0.04],
    cols: 2,
    rows: 1,
  };
  showLegend(els, map, 'estimate', session);
  assert.equal(els.canvas.dataset.mapVersion, '4');
  assert.equal(els.bar.style.background, legendGradient('estimate'));
  const expected = legendLabels(map, 'estimate', minEstimateSpan(session), 'vwc', 'm3/m3');
  assert.deepEqual(
    [els.lo.textContent, els.hi.textContent, els.caption.textContent],
    [expected.lo, expected.hi, expected.caption],
  );
  showLegend(els, null, 'variance', session);
  assert.equal(els.canvas.dataset.mapVersion, '0');
  assert.equal(els.bar.style.background, legendGradient('variance'));
  assert.match(els.caption.textContent, /^No map yet/);
});

// A 4 × 1 field whose east cell is an obstacle (outside the boundary): kriging extrapolates
// there, with a deviation larger than anywhere in the field.
const withObstacle = parseMap({
  version: '9',
  widthCells: 4,
  heightCells: 1,
  cellSizeM: 10,
  estimate: [0.2, 0.25, 0.3, 0.9],
  variance: [0.0001, 0.000289, 0.0002, 0.000676],
  estimateMin: 0.2,
  estimateMax: 0.9,
  varianceMax: 0.000676,
  variogram: { model: 'spherical', nugget: 0.00002, psill: 0.00023, rangeM: 60 },
});
const obstacle = [{ col: 3, row: 0 }];

test("obstacle cells stay out of both layers' ranges and the legend", () => {
  const [, sdHi] = layerRange(withObstacle, 'variance', 0, { obstacles: obstacle });
  assert.ok(
    Math.abs(sdHi - 0.017) < 1e-12,
    `±0.017 is the field's largest deviation, not ±0.026 (${sdHi})`,
  );
  assert.ok(
    Math.abs(layerRange(withObstacle, 'variance')[1] - 0.026) < 1e-12,
    "without the obstacles, the map's maximum",
  );
  assert.deepEqual(layerRange(withObstacle, 'estimate', 0, { obstacles: obstacle }), [0.2, 0.3]);
  const legend = legendLabels(withObstacle, 'variance', 0, 'vwc', 'm3/m3', {
    obstacles: obstacle,
    locales: 'en',
  });
  assert.equal(legend.hi, '±0.0170 m³/m³');
  // The field's most uncertain cell is the top of the scale.
  const px = layerPixels(withObstacle, 'variance', obstacle);
  assert.deepEqual([...px.slice(4, 8)], [...SCALES.variance.at(-1), 255]);
  assert.deepEqual([...px.slice(12, 16)], OBSTACLE_RGBA);
});

test('the uncertainty scale is kept for the session: fewer readings look more uncertain', () => {
  const mapOf = (sd, { count, provisional = false, nugget = 0.00002, psill = 0.00028 } = {}) =>
    parseMap({
      version: String(count),
      measurementCount: count,
      widthCells: 2,
      heightCells: 1,
      provisional,
      estimate: [0.2, 0.3],
      variance: sd.map((x) => x * x),
      variogram: { model: 'spherical', nugget, psill, rangeM: 60 },
    });
  // A provisional map's layer is a distance, not a deviation: no scale from it.
  assert.equal(uncertaintyScale(0, mapOf([3, 5], { count: 2, provisional: true })), 0);
  // The first kriged map: the prior deviation √(nugget + psill) = √0.0003 ≈ 0.0173, or the
  // field's largest deviation when that is larger.
  const first = mapOf([0.01, 0.015], { count: 20 });
  const scale = uncertaintyScale(0, first);
  assert.ok(Math.abs(scale - Math.sqrt(0.0003)) < 1e-12);
  assert.ok(Math.abs(uncertaintyScale(0, mapOf([0.01, 0.03], { count: 20 })) - 0.03) < 1e-12);
  // Later maps keep it: 134 readings are drawn darker than 20, where a rescaled map looked the same.
  const later = mapOf([0.004, 0.006], { count: 134 });
  assert.equal(uncertaintyScale(scale, later), scale);
  const hiOf = (map, sdScale) => layerRange(map, 'variance', 0, { sdScale })[1];
  assert.equal(hiOf(later, scale), scale);
  const brightest = (map, sdScale) => layerPixels(map, 'variance', [], 0, { sdScale }).slice(4, 7);
  assert.deepEqual(
    [...brightest(first, 0)],
    [...brightest(later, 0)],
    'rescaled each time, both maps look equally uncertain',
  );
  const lum = ([r, g, b]) => r + g + b;
  assert.ok(
    lum(brightest(later, scale)) < lum(brightest(first, scale)),
    "on the session's scale, 134 readings look less uncertain",
  );
  // It only grows: a map more uncertain than the scale (a fitted variogram with a larger sill).
  assert.ok(Math.abs(uncertaintyScale(scale, mapOf([0.01, 0.05], { count: 30 })) - 0.05) < 1e-12);
  assert.equal(uncertaintyScale(scale, null), scale);
  // A degenerate prior (psill 1 when the first readings were all equal) is capped by the range.
  assert.equal(
    uncertaintyScale(0, mapOf([0.5, 0.9], { count: 3, nugget: 0, psill: 1 }), { maxSd: 0.7 }),
    0.7,
  );
  // Obstacles do not set it either (the prior here is √0.00025 ≈ 0.0158, the field's largest 0.017).
  const obstacleScale = uncertaintyScale(0, withObstacle, { obstacles: obstacle });
  assert.ok(Math.abs(obstacleScale - 0.017) < 1e-12, `${obstacleScale}`);
  // A provisional map keeps its own range whatever the session's scale.
  assert.deepEqual(
    layerRange(mapOf([3, 5], { count: 2, provisional: true }), 'variance', 0, { sdScale: scale }),
    [0, 5],
  );
});

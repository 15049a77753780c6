// The field the web app's tests stand on: Newark, NJ (the paper's field), a grid of 15 × 15
// cells of 10 m, and its origin as a position.
import { normaliseGrid } from '../lib/geo.js';

export const grid = normaliseGrid({
  originLatDeg: 40.7636,
  originLonDeg: -74.1721,
  cellSizeM: 10,
  widthCells: 15,
  heightCells: 15,
});
export const origin = { latDeg: grid.originLatDeg, lonDeg: grid.originLonDeg };

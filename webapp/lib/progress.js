// @ts-check
// The words for a map's progress on both pages: one figure that only falls as the field is
// covered (the gateway's unmappedShare: cells farther than two cells from every reading), and
// the variogram said in plain words, "not fitted" included.

// The kriging service fits the variogram from this many readings on (geostat/variogram_fit.h,
// min_points); before, it uses a prior whose range is the field's size.
export const FIT_MIN_READINGS = 20;

/** → {value, explain} for the "Still unmapped" figure of a MapSummary (proto.js), or dashes. */
export function unmappedFigure(summary) {
  if (!summary || !Number.isFinite(summary.unmappedShare)) {
    return {
      value: '–',
      explain:
        'Share of the field farther than two cells from every reading: it appears with the first map.',
    };
  }
  const pct = Math.round(100 * summary.unmappedShare);
  const reach = Math.round(summary.unmappedReachM);
  return {
    value: `${pct} %`,
    explain:
      `Share of the field farther than ${reach} m (two cells) from every reading. It only falls as people cover the field; ` +
      'when it is near 0 % and the map no longer changes much, the field is mapped.',
  };
}

/** The variogram in words, with why it is "not fitted" while that is so. */
export function variogramText(summary) {
  const v = summary?.variogram;
  if (!v?.model) return '–';
  // A large session is kriged in a moving neighbourhood (docs/geostatistics.md).
  const local =
    summary.neighbourhoodNmax > 0
      ? `; each cell from its ${summary.neighbourhoodNmax} nearest readings`
      : '';
  const range = `${v.model}, range ${v.rangeM.toFixed(0)} m`;
  if (v.fitted) return `${range} (fitted to the readings${local})`;
  const n = summary.measurementCount ?? 0;
  return `${range} (assumed: a variogram is fitted from ${FIT_MIN_READINGS} readings on; ${Math.max(0, FIT_MIN_READINGS - n)} to go)`;
}

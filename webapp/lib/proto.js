// @ts-check
// Reading the gateway's proto3 JSON (idl/api/v1/bionic_api.proto).
//
// proto3 JSON leaves out fields at their default (0, false, "", empty list), writes 64-bit
// integers as strings and non-finite doubles as "NaN"/"Infinity". These helpers turn a message
// into plain numbers and booleans with the defaults filled in, so the pages never test for
// `undefined` or compare strings with numbers.

import { normaliseGrid } from './geo.js';

/** A double or integer field; absent is `dflt`. "NaN"/"Infinity" strings become numbers. */
export function num(value, dflt = 0) {
  if (value === undefined || value === null || value === '') return dflt;
  const n = Number(value);
  return Number.isNaN(n) && value !== 'NaN' ? dflt : n;
}

export function cell(c) {
  return { col: num(c?.col), row: num(c?.row) };
}

export function fix(f) {
  if (!f) return null;
  const out = { latDeg: num(f.latDeg), lonDeg: num(f.lonDeg), accuracyM: num(f.accuracyM) };
  if (f.headingDeg !== undefined && f.headingDeg !== null) out.headingDeg = num(f.headingDeg);
  return out;
}

export function session(s) {
  if (!s) return null;
  return {
    sessionId: s.sessionId ?? '',
    name: s.name ?? '',
    variable: s.variable ?? '',
    unit: s.unit ?? '',
    valueMin: num(s.valueMin),
    valueMax: num(s.valueMax),
    grid: s.gridDefined ? normaliseGrid(s.grid) : null,
    gridDefined: Boolean(s.gridDefined),
    strategy: s.strategy ?? '',
    obstacles: (s.obstacles ?? []).map(cell),
    readingBudget: num(s.readingBudget),
    active: Boolean(s.active),
    createdUnixMs: num(s.createdUnixMs),
    maxGpsAccuracyM: num(s.maxGpsAccuracyM, 25),
    joinUrl: s.joinUrl ?? '',
    agents: num(s.agents),
    readings: num(s.readings),
    // The most readings the session can hold (beyond it each is refused); 0: not said.
    readingsMax: num(s.readingsMax),
    endedUnixMs: num(s.endedUnixMs),
    // '' (the planner's first goal), 'users' (people choose) or a start rule: 'centre', 'edges',
    // 'random', 'spread', 'ring', 'ring:R'; the gateway fills in startTeamSize (4) for a rule.
    start: s.start ?? '',
    startTeamSize: num(s.startTeamSize),
  };
}

export function goal(g) {
  if (!g) return null;
  const out = {
    seq: num(g.seq),
    mapVersion: num(g.mapVersion),
    waypoint: cell(g.waypoint),
    goal: cell(g.goal),
    route: (g.route ?? []).map(cell),
    finished: Boolean(g.finished),
    strategy: g.strategy ?? '',
    issuedUnixMs: num(g.issuedUnixMs),
    forReadingId: g.forReadingId ?? '',
    // The person's start spot (the session's start rule): walk there for the first reading.
    startSpot: Boolean(g.startSpot),
    waypointPos: null,
    goalPos: null,
  };
  // (0, 0) is a valid position only in the Gulf of Guinea, far from any field: treat an
  // omitted pair as "not sent" and let the page compute the cell centre from the grid.
  if (g.waypointLatDeg !== undefined || g.waypointLonDeg !== undefined) {
    out.waypointPos = { latDeg: num(g.waypointLatDeg), lonDeg: num(g.waypointLonDeg) };
  }
  if (g.goalLatDeg !== undefined || g.goalLonDeg !== undefined) {
    out.goalPos = { latDeg: num(g.goalLatDeg), lonDeg: num(g.goalLonDeg) };
  }
  return out;
}

/** The newer of two normalised goals (by seq); either may be null. */
export function newerGoal(current, candidate) {
  if (!candidate) return current;
  if (!current) return candidate;
  return candidate.seq > current.seq ? candidate : current;
}

export function variogram(v) {
  return {
    model: v?.model ?? '',
    nugget: num(v?.nugget),
    psill: num(v?.psill),
    rangeM: num(v?.rangeM),
    fitted: Boolean(v?.fitted),
    converged: Boolean(v?.converged),
  };
}

export function mapSummary(m) {
  if (!m) return null;
  return {
    version: num(m.version),
    measurementCount: num(m.measurementCount),
    variogram: variogram(m.variogram),
    computedUnixMs: num(m.computedUnixMs),
    provisional: Boolean(m.provisional),
    cellsSampled: num(m.cellsSampled),
    meanVariance: num(m.meanVariance, NaN),
    unmappedShare: num(m.unmappedShare, NaN),
    unmappedReachM: num(m.unmappedReachM, NaN),
    neighbourhoodNmax: num(m.neighbourhoodNmax),
  };
}

export function map(m) {
  if (!m) return null;
  const width = num(m.widthCells);
  const height = num(m.heightCells);
  const layer = (values) => {
    const out = new Float64Array(width * height).fill(NaN);
    (values ?? []).slice(0, width * height).forEach((v, i) => {
      out[i] = num(v, NaN);
    });
    return out;
  };
  return {
    sessionId: m.sessionId ?? '',
    version: num(m.version),
    measurementCount: num(m.measurementCount),
    widthCells: width,
    heightCells: height,
    cellSizeM: num(m.cellSizeM),
    estimate: layer(m.estimate),
    variance: layer(m.variance),
    variogram: variogram(m.variogram),
    computedUnixMs: num(m.computedUnixMs),
    provisional: Boolean(m.provisional),
    estimateMin: num(m.estimateMin, NaN),
    estimateMax: num(m.estimateMax, NaN),
    varianceMax: num(m.varianceMax, NaN),
    neighbourhoodNmax: num(m.neighbourhoodNmax),
  };
}

export function agentInfo(a) {
  return {
    agentId: a.agentId ?? '',
    displayName: a.displayName ?? '',
    joinedUnixMs: num(a.joinedUnixMs),
    lastSeenUnixMs: num(a.lastSeenUnixMs),
    fix: fix(a.fix),
    // The API omits the cell of a person outside the field: null, not (0, 0).
    cell: a.cell ? cell(a.cell) : null,
    readings: num(a.readings),
    goal: goal(a.goal),
    active: Boolean(a.active),
  };
}

export function agentList(l) {
  return (l?.agents ?? []).map(agentInfo);
}

export function reading(r) {
  return {
    readingId: r.readingId ?? '',
    agentId: r.agentId ?? '',
    agentSeq: num(r.agentSeq),
    takenUnixMs: num(r.takenUnixMs),
    fix: fix(r.fix),
    cell: cell(r.cell),
    value: num(r.value),
    sensor: r.sensor
      ? {
          vwcM3m3: r.sensor.vwcM3m3 === undefined ? null : num(r.sensor.vwcM3m3),
          temperatureC: r.sensor.temperatureC === undefined ? null : num(r.sensor.temperatureC),
          ecUsCm: r.sensor.ecUsCm === undefined ? null : num(r.sensor.ecUsCm),
          sensorId: r.sensor.sensorId ?? '',
        }
      : null,
    source: r.source ?? '',
    index: num(r.index),
  };
}

export function readingList(l) {
  return { readings: (l?.readings ?? []).map(reading), nextAfter: num(l?.nextAfter) };
}

// @ts-check
// Input checks, written to the gateway's rules (docs/api.md) so the pages refuse what the
// gateway would refuse, with a message the person can act on, before anything is queued.

// The control characters, U+0000–U+001F and U+007F–U+009F (Unicode's category Cc).
const CONTROL_RE = /\p{Cc}/u;

/** null when `name` is a valid JoinRequest.displayName (1–32 printable characters). */
export function displayNameError(name) {
  const chars = [...String(name ?? '')];
  if (chars.length === 0 || String(name).trim() === '') return 'Enter a name (1 to 32 characters).';
  if (chars.length > 32) return 'The name is longer than 32 characters.';
  if (CONTROL_RE.test(name)) return 'The name contains characters that cannot be printed.';
  return null;
}

/**
 * Parses a value typed by hand: a decimal number, with "." or "," as decimal mark (phones in
 * many locales offer only ","), inside the session's [valueMin, valueMax].
 * → {value} or {error}.
 */
export function parseManualValue(text, { valueMin, valueMax, unit = '' }) {
  const t = String(text ?? '')
    .trim()
    .replace(/\s+/g, '');
  if (t === '') return { error: 'Enter the value the sensor shows.' };
  if (!/^[+-]?(\d+([.,]\d*)?|[.,]\d+)([eE][+-]?\d+)?$/.test(t)) {
    return { error: `'${text}' is not a number.` };
  }
  const value = Number(t.replace(',', '.'));
  if (!Number.isFinite(value)) return { error: `'${text}' is not a finite number.` };
  if (value < valueMin || value > valueMax) {
    const u = unit ? ` ${unit}` : '';
    return { error: `The value must be between ${valueMin} and ${valueMax}${u}.` };
  }
  return { value };
}

const READING_ID_RE = /^[A-Za-z0-9._:-]{1,128}$/;

export function isReadingId(id) {
  return typeof id === 'string' && READING_ID_RE.test(id);
}

/**
 * A reading id: agent, per-agent counter and a random suffix, e.g. "a3-000017-7f2c". The
 * suffix keeps ids apart when the counter restarts (storage cleared, a second phone rejoining
 * as the same agent), since the gateway answers a reused id with other content with 409.
 */
export function makeReadingId(agentId, seq, random = Math.random) {
  const safeAgent = String(agentId)
    .replace(/[^A-Za-z0-9._:-]/g, '_')
    .slice(0, 64);
  const suffix = Math.floor(random() * 0x10000)
    .toString(16)
    .padStart(4, '0');
  return `${safeAgent}-${String(seq).padStart(6, '0')}-${suffix}`;
}

/** Session id and join token from the QR link's fragment "#s=<session>&t=<token>". */
export function parseJoinFragment(hash) {
  const params = new URLSearchParams(String(hash ?? '').replace(/^#/, ''));
  const sessionId = params.get('s') ?? '';
  const joinToken = params.get('t') ?? '';
  return { sessionId, joinToken };
}

// Default value ranges of the sensors' variables (the TEROS-12's ranges, docs/api.md; pH its
// whole scale, wider than the pH probe's: a session's range is what people may record).
export const VARIABLES = {
  vwc: { unit: 'm3/m3', valueMin: 0, valueMax: 0.7, label: 'Volumetric water content' },
  temperature: { unit: '°C', valueMin: -40, valueMax: 60, label: 'Soil temperature' },
  ec: { unit: 'µS/cm', valueMin: 0, valueMax: 20000, label: 'Bulk electrical conductivity' },
  ph: { unit: 'pH', valueMin: 0, valueMax: 14, label: 'Soil pH' },
};

// Where people start (CreateSessionRequest.start): '' the planner's first goal, 'users' people
// choose (only recorded), or a start rule whose spots are each person's first goal. The gateway
// also takes 'ring:R' (R in cells, > 0). A rule lays out spots for 1 to START_TEAM_MAX people
// (the gateway's default: 4, the paper's field team).
export const START_TEAM_MAX = 256;

/** True when `start` is a start rule (spots laid out for the team), not '' or 'users'. */
export function isStartRule(start) {
  const t = String(start ?? '');
  if (['centre', 'edges', 'random', 'spread', 'ring'].includes(t)) return true;
  const m = /^ring:(.+)$/.exec(t);
  if (!m || !/^(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$/.test(m[1])) return false;
  const r = Number(m[1]);
  return r > 0 && r <= 1e5;
}

// The gateway takes request bodies up to 16 KB; the other fields need well under 1 KB.
export const FIELD_FILE_MAX_CHARS = 15 * 1024;

/**
 * The dashboard's "new session" form → {request, errors}. `form` holds strings as read from
 * the inputs; `errors` maps a field name to a message, and `request` (a CreateSessionRequest)
 * is null when any error exists. `strategies` are the names GET /api/v1/strategies gave: only
 * the gateway knows them, so without that list (it could not be loaded) any strategy is sent
 * and the gateway's 400 says what is wrong. An empty strategy is left out: the gateway's default.
 */
export function buildCreateSessionRequest(form, { strategies = [] } = {}) {
  const errors = {};
  const number = (field, label) => {
    const t = String(form[field] ?? '').trim();
    const v = t === '' ? NaN : Number(t.replace(',', '.'));
    if (!Number.isFinite(v)) errors[field] = `${label} must be a number.`;
    return v;
  };
  const integer = (field, label, min, max) => {
    const v = number(field, label);
    if (!errors[field] && (!Number.isInteger(v) || v < min || v > max)) {
      errors[field] = `${label} must be a whole number from ${min} to ${max}.`;
    }
    return v;
  };

  const name = String(form.name ?? '').trim();
  if (name === '') errors.name = 'Give the session a name.';
  else if ([...name].length > 64) errors.name = 'The name is longer than 64 characters.';

  const variable = String(form.variable ?? '').trim();
  if (!/^[A-Za-z][A-Za-z0-9_]{0,31}$/.test(variable)) {
    errors.variable =
      'The variable is a word of letters, digits and _ (vwc, temperature, ec, ph or your own).';
  }
  const unit = String(form.unit ?? '').trim();
  if ([...unit].length > 16) errors.unit = 'The unit is longer than 16 characters.';

  const valueMin = number('valueMin', 'The lowest value');
  const valueMax = number('valueMax', 'The highest value');
  if (!errors.valueMin && !errors.valueMax && !(valueMin < valueMax)) {
    errors.valueMax = 'The highest value must be above the lowest.';
  }

  const cellSizeM = number('cellSizeM', 'The cell size');
  if (!errors.cellSizeM && (cellSizeM < 0.5 || cellSizeM > 1000)) {
    errors.cellSizeM = 'The cell size must be from 0.5 to 1000 m.';
  }
  const placement = ['fixed', 'shape'].includes(form.placement) ? form.placement : 'centre';
  // With a field shape the grid's size comes from the boundary: width and height are unused.
  const widthCells = placement === 'shape' ? 0 : integer('widthCells', 'The width', 2, 1000);
  const heightCells = placement === 'shape' ? 0 : integer('heightCells', 'The height', 2, 1000);

  const strategy = String(form.strategy ?? '').trim();
  const known = Array.isArray(strategies) ? strategies : [];
  if (strategy !== '' && known.length > 0 && !known.includes(strategy)) {
    errors.strategy = `The strategy is one of ${known.join(', ')}.`;
  }

  const start = String(form.start ?? '').trim();
  const startRule = isStartRule(start);
  if (start !== '' && start !== 'users' && !startRule) {
    errors.start =
      "The start is none, users' choice, centre, edges, random, spread, ring or ring:R (R in cells).";
  }
  // Only a rule lays out spots; empty is the gateway's default (4 people).
  const teamText = String(form.startTeamSize ?? '').trim();
  const startTeamSize =
    startRule && teamText !== ''
      ? integer('startTeamSize', 'The number of people', 1, START_TEAM_MAX)
      : 0;

  const maxGpsAccuracyM = number('maxGpsAccuracyM', 'The GPS accuracy limit');
  if (!errors.maxGpsAccuracyM && !(maxGpsAccuracyM > 0 && maxGpsAccuracyM <= 1000)) {
    errors.maxGpsAccuracyM = 'The GPS accuracy limit must be above 0 and at most 1000 m.';
  }

  const budgetText = String(form.readingBudget ?? '').trim();
  const readingBudget =
    budgetText === '' ? 0 : integer('readingBudget', 'The reading budget', 0, 100000);

  const fieldText = String(form.fieldGeojson ?? '');
  if (placement === 'shape') {
    if (fieldText.trim() === '') errors.fieldFile = "Choose the field's GeoJSON (or KML) file.";
    else if (fieldText.length > FIELD_FILE_MAX_CHARS) {
      errors.fieldFile = `The field file is larger than ${FIELD_FILE_MAX_CHARS / 1024} KB: simplify the polygons in QGIS (Vector › Geometry Tools › Simplify) and export again.`;
    }
  }
  let originLatDeg = NaN;
  let originLonDeg = NaN;
  if (placement === 'fixed') {
    originLatDeg = number('originLatDeg', 'The origin latitude');
    originLonDeg = number('originLonDeg', 'The origin longitude');
    if (!errors.originLatDeg && (originLatDeg < -90 || originLatDeg > 90)) {
      errors.originLatDeg = 'The latitude must be from -90 to 90°.';
    }
    if (!errors.originLonDeg && (originLonDeg < -180 || originLonDeg > 180)) {
      errors.originLonDeg = 'The longitude must be from -180 to 180°.';
    }
  }

  if (Object.keys(errors).length > 0) return { request: null, errors };

  const request = { name, variable, unit, valueMin, valueMax, maxGpsAccuracyM };
  if (strategy !== '') request.strategy = strategy;
  if (readingBudget > 0) request.readingBudget = readingBudget;
  if (start !== '') request.start = start;
  if (startTeamSize > 0) request.startTeamSize = startTeamSize;
  if (placement === 'fixed') {
    request.grid = { originLatDeg, originLonDeg, cellSizeM, widthCells, heightCells };
  } else if (placement === 'shape') {
    Object.assign(request, { fieldGeojson: fieldText, cellSizeM });
  } else {
    Object.assign(request, { centreOnFirstAgent: true, cellSizeM, widthCells, heightCells });
  }
  return { request, errors };
}

/** A fingerprint as colon-separated upper-case byte pairs ("AB:CD:…"), or '' when absent. */
export function formatFingerprint(value) {
  const hex = String(value ?? '')
    .replace(/[^0-9a-fA-F]/g, '')
    .toUpperCase();
  if (hex.length !== 64) return '';
  return hex.match(/../g).join(':');
}

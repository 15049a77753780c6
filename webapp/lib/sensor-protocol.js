// @ts-check
// The sensor's Bluetooth line protocol, version 1 (docs/sensor-protocol.md), without Web
// Bluetooth itself: the page hands this module the bytes of each TX notification and a
// function that writes to RX, so the same code runs against the real sensor, the mocked one of
// the browser tests and the firmware simulator in the unit tests.

export const NUS_SERVICE = '6e400001-b5a3-f393-e0a9-e50e24dcca9e';
export const NUS_RX = '6e400002-b5a3-f393-e0a9-e50e24dcca9e'; // phone writes requests
export const NUS_TX = '6e400003-b5a3-f393-e0a9-e50e24dcca9e'; // sensor notifies responses
export const SENSOR_NAME = 'Bionic TEROS-12';
export const PROTOCOL_VERSION = 1;

export const MAX_REQUEST_LINE_BYTES = 64; // before the LF
export const MAX_RESPONSE_LINE_BYTES = 512; // including the LF
// Web Bluetooth does not tell the page the negotiated MTU; 20 bytes (MTU 23 − 3) fits any.
export const WRITE_CHUNK_BYTES = 20;
// The longest request takes about 3.5 s on the sensor (sensor_timeout); 10 s is the
// protocol's safe app timeout.
export const REQUEST_TIMEOUT_MS = 10000;

const COMMANDS = new Set(['PING', 'INFO', 'READ']);
const ID_RE = /^[A-Za-z0-9_-]{1,16}$/;

export class ProtocolError extends Error {
  constructor(code, message) {
    super(message);
    this.name = 'ProtocolError';
    this.code = code;
  }
}

/** The request line for a command and an optional id, LF included. */
export function requestLine(command, id) {
  const upper = String(command).toUpperCase();
  if (!COMMANDS.has(upper)) throw new ProtocolError('bad_request', `unknown command '${command}'`);
  if (id !== undefined && !ID_RE.test(id)) {
    throw new ProtocolError('bad_request', 'a request id is 1 to 16 characters of A-Z a-z 0-9 _ -');
  }
  const line = id === undefined ? `${upper}\n` : `${upper} ${id}\n`;
  if (line.length - 1 > MAX_REQUEST_LINE_BYTES)
    throw new ProtocolError('bad_request', 'request line too long');
  return line;
}

/** Splits a request line into writes of at most `chunkBytes` bytes. */
export function chunkRequest(line, chunkBytes = WRITE_CHUNK_BYTES) {
  const bytes = new TextEncoder().encode(line);
  const chunks = [];
  for (let i = 0; i < bytes.length; i += chunkBytes) chunks.push(bytes.slice(i, i + chunkBytes));
  return chunks;
}

function toText(chunk) {
  if (typeof chunk === 'string') return chunk;
  if (chunk instanceof DataView) {
    return new TextDecoder('ascii').decode(
      new Uint8Array(chunk.buffer, chunk.byteOffset, chunk.byteLength),
    );
  }
  return new TextDecoder('ascii').decode(chunk);
}

/**
 * Concatenates notifications and cuts them at LF. A notification is not a line and a line
 * may span many notifications. A line longer than the protocol's 512 bytes is a broken sensor
 * or a lost LF: it is dropped whole, counted, and reported to `onOverflow`, and assembly
 * resumes after the next LF instead of growing without bound.
 */
export class LineAssembler {
  constructor({ maxLineBytes = MAX_RESPONSE_LINE_BYTES, onOverflow = () => {} } = {}) {
    this.maxLineBytes = maxLineBytes;
    this.onOverflow = onOverflow;
    this.pending = '';
    this.discarding = false;
    this.droppedLines = 0;
  }

  /** Feeds one notification (string, Uint8Array or DataView); returns the complete lines. */
  push(chunk) {
    this.pending += toText(chunk);
    const lines = [];
    let lf;
    while ((lf = this.pending.indexOf('\n')) >= 0) {
      const line = this.pending.slice(0, lf);
      this.pending = this.pending.slice(lf + 1);
      if (this.discarding || line.length + 1 > this.maxLineBytes) {
        this.discarding = false;
        this.droppedLines += 1;
        this.onOverflow();
      } else {
        lines.push(line);
      }
    }
    if (this.pending.length + 1 > this.maxLineBytes) {
      this.pending = '';
      this.discarding = true;
    }
    return lines;
  }

  /** A new session (reconnect, re-subscribe): bytes of an unfinished line are stale. */
  reset() {
    this.pending = '';
    this.discarding = false;
  }
}

/** Parses one response line; throws ProtocolError when it is not a protocol-1 response. */
export function parseResponse(line) {
  let value;
  try {
    value = JSON.parse(line);
  } catch {
    throw new ProtocolError('garbled_response', 'the sensor sent a line that is not JSON');
  }
  if (value === null || typeof value !== 'object' || Array.isArray(value)) {
    throw new ProtocolError('garbled_response', 'the sensor sent JSON that is not an object');
  }
  if (typeof value.ok !== 'boolean' || typeof value.type !== 'string') {
    throw new ProtocolError('garbled_response', 'the sensor response lacks "ok" or "type"');
  }
  return value;
}

// What the person should do after each error code (sensor-protocol.md §4.4).
const ERROR_ADVICE = {
  unknown_command: 'The app sent a request the sensor does not know; update the sensor firmware.',
  bad_request: 'The app sent a malformed request; update the sensor firmware.',
  line_too_long: 'The app sent a request the sensor refused as too long.',
  busy: 'The sensor is busy; try again.',
  sensor_absent:
    'No soil sensor answers: check that it is plugged into the board, or enter the value by hand.',
  sensor_timeout: 'The soil sensor did not finish its measurement; try again.',
  sensor_garbled:
    'The soil sensor answered garbage; try again, and check the wiring if it persists.',
  sensor_crc:
    "The soil sensor's data failed its check (noise on the cable); try again, and check the wiring if it persists.",
  timeout: 'The sensor did not answer within 10 s; move closer, or reconnect it.',
  disconnected: 'The sensor disconnected; reconnect it.',
  garbled_response: 'The sensor sent something the app cannot read; reconnect it.',
};

export function adviceFor(code) {
  return ERROR_ADVICE[code] ?? `The sensor reported '${code}'; try again.`;
}

// The channels a sensor firmware older than its sensor profiles reports: the TEROS-12's, as
// READ's top-level fields (sensor-protocol.md §4.3), with the ranges of the firmware's checks.
// `label` names the channel in messages to the person.
const LEGACY_CHANNELS = [
  { name: 'vwc', unit: 'm3/m3', min: 0, max: 0.7, field: 'vwc_m3m3', label: 'water content' },
  {
    name: 'temperature',
    unit: 'degC',
    min: -40,
    max: 60,
    field: 'temperature_c',
    label: 'temperature',
  },
  { name: 'ec', unit: 'uS/cm', min: 0, max: 20000, field: 'ec_us_cm', label: 'conductivity' },
];
const legacyChannel = (name) => LEGACY_CHANNELS.find((c) => c.name === name) ?? null;
const CHANNEL_NAME_RE = /^[a-z][a-z0-9_]{0,31}$/;
const hasOwn = (o, key) =>
  o !== null && typeof o === 'object' && Object.prototype.hasOwnProperty.call(o, key);
const finite = (v) => typeof v === 'number' && Number.isFinite(v);
// A READ response's `channels` or `status` object; null when absent or not an object.
const objectOf = (v) => (v !== null && typeof v === 'object' && !Array.isArray(v) ? v : null);

/** The channels an INFO response declares, validated; null when it declares none (older firmware). */
function declaredChannels(info) {
  if (info?.ok !== true || !Array.isArray(info.channels)) return null;
  const out = [];
  const seen = new Set();
  for (const c of info.channels) {
    if (c === null || typeof c !== 'object') continue;
    const { name, unit, min, max } = c;
    if (typeof name !== 'string' || !CHANNEL_NAME_RE.test(name) || seen.has(name)) continue;
    if (typeof unit !== 'string' || [...unit].length > 16) continue;
    if (!finite(min) || !finite(max) || !(min < max)) continue;
    seen.add(name);
    out.push({ name, unit, min, max });
  }
  return out;
}

/**
 * The channels a sensor reports, in READ's order: [{name, unit, min, max}], min and max its
 * valid range (limits included). From INFO's `channels`; firmware older than the sensor profiles
 * (or no INFO at all) has the TEROS-12's fixed three.
 */
export function sensorChannels(info) {
  return (
    declaredChannels(info) ??
    LEGACY_CHANNELS.map(({ name, unit, min, max }) => ({ name, unit, min, max }))
  );
}

/** True when READ can give the session's variable. */
export function sensorMeasures(variable, info) {
  return sensorChannels(info).some((c) => c.name === variable);
}

/**
 * A unit as compared: the sessions store what people type (°C, µS/cm, m³/m³), the firmware
 * sends printable ASCII (degC, uS/cm, m3/m3).
 */
function canonicalUnit(unit) {
  return String(unit ?? '')
    .normalize('NFKC')
    .trim()
    .replace(/\s+/g, '')
    .toLowerCase()
    .replace(/°/g, 'deg')
    .replace(/[µμ]/g, 'u')
    .replace(/³/g, '3')
    .replace(/²/g, '2');
}

/** True when a session's unit (empty: none stated) names the unit the channel reports. */
export function unitsAgree(sessionUnit, channelUnit) {
  const s = canonicalUnit(sessionUnit);
  return s === '' || s === canonicalUnit(channelUnit);
}

/**
 * Why the sensor cannot give a session's values, as a ProtocolError (code `no_channel` or
 * `unit_mismatch`), or null when it can. `unit` undefined: the unit is not checked.
 * @param {string} variable the session's
 * @param {object} info the sensor's INFO response
 * @param {{unit?: string}} [options]
 */
export function sessionMismatch(variable, info, { unit } = {}) {
  const channels = sensorChannels(info);
  const channel = channels.find((c) => c.name === variable);
  if (!channel) {
    const reported = channels.length > 0 ? channels.map((c) => c.name).join(', ') : 'no channel';
    return new ProtocolError(
      'no_channel',
      `The sensor reports ${reported}; this session records ${variable}: type the values.`,
    );
  }
  if (unit !== undefined && !unitsAgree(unit, channel.unit)) {
    return new ProtocolError(
      'unit_mismatch',
      `The sensor reports ${variable} in ${channel.unit}; this session records ${variable} in ${unit}: type the values, or make a session in the sensor's unit.`,
    );
  }
  return null;
}

/** A channel's value: from READ's `channels` when the firmware sends it, else its legacy field. */
function channelValue(response, name) {
  const channels = objectOf(response.channels);
  if (channels) return hasOwn(channels, name) ? channels[name] : undefined;
  const legacy = legacyChannel(name);
  return legacy ? response[legacy.field] : undefined;
}

/**
 * The value and Sensor message of a READ response for a session variable. Throws
 * ProtocolError when the response is an error, the sensor has no such channel (by `info`, its
 * INFO response, when given; else by the reading itself), the channel's unit is not the
 * session's (`unit`, checked when given with `info`), or the channel's value is not valid.
 * @param {any} response the READ response
 * @param {string} variable the session's
 * @param {object | null | undefined} info the sensor's INFO response, when known
 * @param {{unit?: string}} [options]
 */
export function measurementFromReading(response, variable, info, { unit } = {}) {
  if (!response.ok) {
    throw new ProtocolError(response.code ?? 'error', adviceFor(response.code));
  }
  if (response.type !== 'reading') {
    throw new ProtocolError(
      'garbled_response',
      `expected a reading, the sensor sent '${response.type}'`,
    );
  }
  if (info !== undefined && info !== null) {
    const mismatch = sessionMismatch(variable, info, { unit });
    if (mismatch) throw mismatch;
  } else {
    const channels = objectOf(response.channels);
    const known = channels
      ? CHANNEL_NAME_RE.test(variable) &&
        (hasOwn(channels, variable) || hasOwn(objectOf(response.status), variable))
      : legacyChannel(variable) !== null;
    if (!known) {
      throw new ProtocolError(
        'no_channel',
        `The sensor does not measure '${variable}'; enter the value by hand.`,
      );
    }
  }
  const label = legacyChannel(variable)?.label ?? variable;
  const value = channelValue(response, variable);
  if (!finite(value)) {
    const statuses = objectOf(response.status);
    const said = hasOwn(statuses, variable) ? statuses[variable] : undefined;
    const status = said === 'out_of_range' || said === 'sensor_error' ? said : 'missing';
    const why =
      status === 'out_of_range'
        ? `the sensor's ${label} is outside its calibrated range (raw ${JSON.stringify(response.raw ?? {})}); is it in the soil?`
        : status === 'sensor_error'
          ? `the sensor reported an error value for ${label}; take the reading again`
          : `the reading has no ${label}`;
    throw new ProtocolError(`channel_${status}`, why.charAt(0).toUpperCase() + why.slice(1) + '.');
  }
  // The Sensor message has fields for these three whichever profile reports them, in the
  // TEROS-12's units: a channel of the same name in another unit is not one of them (the
  // gateway checks those fields against the TEROS-12's ranges).
  const sensor = { sensorId: String(response.sensor_id ?? '') };
  const declared = info !== undefined && info !== null ? sensorChannels(info) : LEGACY_CHANNELS;
  const recorded = (name) => {
    const spec = declared.find((c) => c.name === name);
    if (!spec || !unitsAgree(legacyChannel(name).unit, spec.unit)) return undefined;
    const v = channelValue(response, name);
    return finite(v) ? v : response[legacyChannel(name).field];
  };
  for (const [name, key] of [
    ['vwc', 'vwcM3m3'],
    ['temperature', 'temperatureC'],
    ['ec', 'ecUsCm'],
  ]) {
    const v = recorded(name);
    if (finite(v)) sensor[key] = v;
  }
  return { value, sensor };
}

/**
 * Requests and responses over an injected link. One request at a time: the protocol answers in
 * order, and a phone that waits for each answer never meets `busy`.
 *
 * @param {object} o
 * @param {(bytes: Uint8Array) => Promise<void>} o.write one write to RX
 * @param {number} [o.timeoutMs]
 * @param {Function} [o.setTimer] / [o.clearTimer]
 */
export class SensorClient {
  constructor(o) {
    this.write = o.write;
    this.timeoutMs = o.timeoutMs ?? REQUEST_TIMEOUT_MS;
    this.setTimer = o.setTimer ?? ((fn, ms) => setTimeout(fn, ms));
    this.clearTimer = o.clearTimer ?? ((t) => clearTimeout(t));
    this.assembler = new LineAssembler({
      onOverflow: () =>
        this._fail(new ProtocolError('garbled_response', adviceFor('garbled_response'))),
    });
    this.nextId = 1;
    this.waiting = null; // {id, resolve, reject, timer}
    this.queue = Promise.resolve();
  }

  /** Feed every TX notification here. */
  onNotification(chunk) {
    for (const line of this.assembler.push(chunk)) {
      let response;
      try {
        response = parseResponse(line);
      } catch (error) {
        this._fail(error);
        continue;
      }
      const w = this.waiting;
      if (!w) continue; // a late answer to a request that already timed out
      // A response without id answers the request in progress only when the request could
      // not be parsed (line_too_long, bad id); others are stale answers of a past session.
      if (response.id === w.id || (response.id === undefined && response.ok === false)) {
        this._settle(w, () => w.resolve(response));
      }
    }
  }

  /** The link is gone (disconnect, notifications stopped): fail what waits. */
  onDisconnect() {
    this.assembler.reset();
    this._fail(new ProtocolError('disconnected', adviceFor('disconnected')));
  }

  _settle(w, fn) {
    this.clearTimer(w.timer);
    this.waiting = null;
    fn();
  }

  _fail(error) {
    const w = this.waiting;
    if (w) this._settle(w, () => w.reject(error));
  }

  /** Sends a command (PING, INFO, READ) and resolves with its parsed response. */
  request(command) {
    const run = () =>
      new Promise((resolve, reject) => {
        const id = `r${this.nextId}`;
        this.nextId = this.nextId >= 999999 ? 1 : this.nextId + 1;
        const line = requestLine(command, id);
        const w = { id, resolve, reject, timer: null };
        w.timer = this.setTimer(() => {
          if (this.waiting === w)
            this._settle(w, () => reject(new ProtocolError('timeout', adviceFor('timeout'))));
        }, this.timeoutMs);
        this.waiting = w;
        (async () => {
          for (const chunk of chunkRequest(line)) await this.write(chunk);
        })().catch((error) => {
          if (this.waiting === w)
            this._settle(w, () =>
              reject(
                new ProtocolError(
                  'disconnected',
                  `${adviceFor('disconnected')} (${error?.message ?? error})`,
                ),
              ),
            );
        });
      });
    const result = this.queue.then(run, run);
    this.queue = result.catch(() => {});
    return result;
  }
}

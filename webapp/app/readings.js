// @ts-check
// Taking readings: Get Reading (the sensor, or the dialog to type a value), the reading's id
// and body, and the outbox that keeps it until the gateway acknowledges it (lib/outbox.js).

import { Api, sessionPath } from '../lib/api.js';
import { Outbox, webStorage, memoryStorage, withSentTime } from '../lib/outbox.js';
import * as proto from '../lib/proto.js';
import { parseManualValue, makeReadingId } from '../lib/validate.js';
import { measurementFromReading, sessionMismatch, adviceFor } from '../lib/sensor-protocol.js';
import { cellOf } from '../lib/geo.js';
import { reportedFix, gateOf, readingPath } from '../lib/phone-state.js';
import { KEY_OUTBOX, storage, nextSeq } from './storage.js';
import { formatValue, unitText } from '../lib/format.js';
import { formatNumber } from '../lib/walk-text.js';

const $ = (id) => document.getElementById(id);

/** @typedef {import('../lib/phone-state.js').PhoneStore} PhoneStore */

export function startOutbox(store, { link, onChange }) {
  const format = (v) => formatValue(v, store.state.session?.unit);
  let kept = webStorage(KEY_OUTBOX);
  if (!storage) {
    kept = memoryStorage();
    store.noticed(
      'This browser does not let the page store data: readings are lost if the page is closed before they are sent.',
      true,
    );
  }
  const outbox = new Outbox({
    storage: kept,
    send: async (item) => {
      try {
        const r = await new Api({ token: item.token }).request('POST', item.url, {
          bodyText: withSentTime(item.body, Date.now()),
        });
        link.reachable(r.status < 500);
        return r;
      } catch (error) {
        link.reachable(false); // no answer at all: say "Offline" now, not at the next heartbeat
        throw error;
      }
    },
    onChange,
    onAck: (item, body) => {
      link.reachable(true);
      store.readingAcknowledged(
        item.readingId,
        `Reading ${format(item.summary.value)} reached the laptop ✓`,
      );
      if (body.goal && item.url.includes(`/${encodeURIComponent(store.state.sessionId)}/`))
        store.goalReceived(proto.goal(body.goal));
    },
    onReject: (item) => {
      store.readingRefused(item.readingId);
      store.noticed(
        `A reading was refused: ${item.lastError}. It stays in the outbox below, marked refused.`,
        true,
      );
    },
    onError: (error) => store.noticed(`Could not store the outbox: ${error.message}`, true),
  });
  outbox.start();
  $('btn-retry').addEventListener('click', () => outbox.retryNow());
  window.addEventListener('online', () => outbox.retryNow());
  return outbox;
}

/** The box to type a value in (index.html). */
const manualDialog = () => /** @type {HTMLDialogElement} */ ($('manual'));
const manualValue = () => /** @type {HTMLInputElement} */ ($('manual-value'));

/**
 * Get Reading and Type value. `sensor` is sensor.js's {ble, connect}, or null without Web
 * Bluetooth.
 * @param {PhoneStore} store
 * @param {{outbox: Outbox, sensor: {ble: any, connect: () => unknown} | null}} o
 */
export function startReadings(store, { outbox, sensor }) {
  const ble = sensor?.ble ?? null;
  const queue = (/** @type {QueuedReading} */ reading) => queueReading(store, outbox, reading);

  // The fix and time of a typed value are those of the moment the dialog opened.
  let manualFix = null;
  let manualTakenMs = 0;

  /**
   * The box to type a value. `reconnect`: Get Reading found the sensor forgotten by a reload;
   * `why`: why Get Reading cannot take the value from the sensor.
   */
  function openManual({ reconnect = false, why = '' } = {}) {
    const g = gateOf(store.state);
    if (!g.ok) {
      store.noticed(g.message, true);
      return;
    }
    manualFix = reportedFix(store.state);
    manualTakenMs = Date.now();
    const s = store.state.session;
    $('manual-why').hidden = !reconnect && !why;
    $('manual-why').textContent = reconnect
      ? 'The sensor is not connected: the browser forgets it when the page is loaded again (Web Bluetooth keeps no device across a reload). Connect it again, or type the value.'
      : why;
    $('manual-connect').hidden = !reconnect;
    $('manual-label').textContent =
      `${s.variable || 'Value'}${s.unit ? ` (${unitText(s.unit)})` : ''}, from ${formatNumber(s.valueMin)} to ${formatNumber(s.valueMax)}`;
    manualValue().value = '';
    $('manual-error').textContent = '';
    manualDialog().showModal();
    manualValue().focus();
  }

  $('btn-read').addEventListener('click', () => readFromSensor(store, ble, { queue, openManual }));
  $('btn-manual').addEventListener('click', () => openManual());
  $('manual-cancel').addEventListener('click', () => manualDialog().close());
  // From the tap on it: the browser opens its chooser only from a gesture.
  $('manual-connect').addEventListener('click', () => {
    manualDialog().close();
    sensor?.connect();
  });
  $('manual-form').addEventListener('submit', (event) => {
    event.preventDefault();
    const parsed = parseManualValue(manualValue().value, store.state.session);
    if (parsed.error) {
      $('manual-error').textContent = parsed.error;
      return;
    }
    manualDialog().close();
    queue({
      value: parsed.value,
      source: 'manual',
      sensorMsg: null,
      fix: manualFix,
      takenUnixMs: manualTakenMs,
    });
  });
}

/**
 * A reading as Get Reading or the typed value gives it.
 * @typedef {object} QueuedReading
 * @property {number} value
 * @property {'ble' | 'manual'} source
 * @property {object | null} [sensorMsg] the Sensor message, for a sensor's reading
 * @property {{latDeg: number, lonDeg: number, accuracyM: number}} fix
 * @property {number} takenUnixMs
 */

/**
 * A reading into the store (its notice, the cell it is in) and the outbox, under a new id.
 * @param {PhoneStore} store
 * @param {Outbox} outbox
 * @param {QueuedReading} reading
 */
function queueReading(store, outbox, { value, source, sensorMsg, fix, takenUnixMs }) {
  const format = (v) => formatValue(v, store.state.session?.unit);
  const { sessionId, agent, link, goal } = store.state;
  const readingId = makeReadingId(agent.agentId, nextSeq(sessionId, agent.agentId));
  /** @type {Record<string, unknown>} */
  const body = { readingId, takenUnixMs: String(takenUnixMs), fix, value, source };
  if (sensorMsg) body.sensor = sensorMsg;
  const grid = store.state.session?.grid;
  const here = grid ? cellOf(grid, fix) : null;
  store.readingQueued({
    readingId,
    goalSeq: goal?.seq ?? 0,
    cell: here?.inside ? here : null,
    notice:
      link === 'offline'
        ? `Reading ${format(value)} saved — waiting for the laptop`
        : `Reading ${format(value)} saved; sending…`,
  });
  outbox.add({
    readingId,
    url: sessionPath(sessionId, 'measurements'),
    token: agent.agentToken,
    body,
    summary: { value, source, takenUnixMs, latDeg: fix.latDeg, lonDeg: fix.lonDeg, sessionId },
  });
}

// What the sensor said of itself at its connection; an INFO that failed (no probe on the
// board) says nothing, and the reading then tells which channels it has.
const sensorInfo = (ble) => (ble?.info?.ok === true ? ble.info : undefined);
// A sensor without the session's variable, or in another unit, cannot give its values.
const typedOnly = (error) => error?.code === 'no_channel' || error?.code === 'unit_mismatch';

/**
 * Get Reading: a READ from the sensor, or the box to type the value when the sensor cannot
 * give it (none chosen, forgotten by a reload, without the session's variable or unit).
 * @param {PhoneStore} store
 * @param {any} ble the BleSensor, or null
 * @param {{queue: (reading: QueuedReading) => void,
 *   openManual: (o?: {reconnect?: boolean, why?: string}) => void}} o
 */
async function readFromSensor(store, ble, { queue, openManual }) {
  const format = (v) => formatValue(v, store.state.session?.unit);
  if (!gateOf(store.state).ok || store.state.busy) return;
  const path = readingPath(store.state, { sensorChosen: Boolean(ble?.connected || ble?.device) });
  if (path !== 'sensor') {
    openManual({ reconnect: path === 'reconnect' });
    return;
  }
  const known = store.state.session;
  const info = sensorInfo(ble);
  const mismatch = info ? sessionMismatch(known.variable, info, { unit: known.unit }) : null;
  if (mismatch) {
    openManual({ why: mismatch.message });
    return;
  }
  const fix = reportedFix(store.state);
  const takenUnixMs = Date.now();
  if (!store.sensorReadStarted()) return;
  let typeInstead = '';
  try {
    const response = await ble.read();
    // A READ after a dropped link reconnects, which asks INFO again: compare with that one.
    const s = store.state.session;
    const { value, sensor: sensorMsg } = measurementFromReading(
      response,
      s.variable,
      sensorInfo(ble),
      { unit: s.unit },
    );
    if (value < s.valueMin || value > s.valueMax) {
      store.noticed(
        `The sensor read ${format(value)}, outside this session's range ${formatNumber(s.valueMin)}–${formatNumber(s.valueMax)}. Check the sensor or type the value.`,
        true,
      );
      return;
    }
    queue({ value, source: 'ble', sensorMsg, fix, takenUnixMs });
  } catch (error) {
    if (typedOnly(error)) typeInstead = error.message;
    else store.noticed(`${error.message || adviceFor(error.code)}`, true);
  } finally {
    store.sensorReadFinished();
  }
  if (typeInstead) openManual({ why: typeInstead });
}

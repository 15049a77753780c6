// @ts-check
// The Sensor button: choosing the Bluetooth sensor (ble.js) and reporting its connection into
// the store. Returns {ble, connect} (the BleSensor, and the chooser to open from a tap), or null
// in a browser without Web Bluetooth.
//
// Web Bluetooth keeps no device across a page load: after a reload the sensor must be chosen
// again. The name of the last one connected is kept, so the page can say so instead of quietly
// falling back to typed values.

import { sessionMismatch } from '../lib/sensor-protocol.js';
import { BleSensor, bluetoothAvailable } from './ble.js';
import { KEY_SENSOR, load, save } from './storage.js';

const $ = (id) => document.getElementById(id);

export function startSensor(store) {
  const button = /** @type {HTMLButtonElement} */ ($('btn-sensor'));
  if (!bluetoothAvailable()) {
    button.disabled = true;
    button.textContent = 'No Bluetooth';
    store.sensorChanged(
      'none',
      'this browser has no Web Bluetooth (iOS never has): type the values',
    );
    return null;
  }
  const ble = new BleSensor({
    onStatus: (status, detail) => {
      store.sensorChanged(status, detail);
      if (status === 'connected') save(KEY_SENSOR, detail || 'the sensor');
    },
  });
  const remembered = load(KEY_SENSOR, '');
  if (typeof remembered === 'string' && remembered) {
    store.sensorChanged(
      'forgotten',
      `${remembered}: connect it again (the browser forgets it at a reload)`,
    );
  }
  /** Opens the browser's chooser; call it from a tap (the browser refuses it otherwise). */
  async function connect() {
    if (store.state.sensorStatus === 'connecting') return;
    try {
      const info = await ble.choose();
      const { session } = store.state;
      // An INFO that failed (no probe on the board) names no channels: READ then says why.
      const mismatch =
        session && info?.ok === true
          ? sessionMismatch(session.variable, info, { unit: session.unit })
          : null;
      if (mismatch) {
        store.noticed(mismatch.message, true);
      } else {
        store.noticed('Sensor connected: Get Reading now reads it.');
      }
    } catch (error) {
      if (error.name === 'NotFoundError') store.noticed('No sensor chosen.');
      else store.noticed(`Sensor: ${error.message}`, true);
    }
  }
  button.addEventListener('click', connect);
  return { ble, connect };
}

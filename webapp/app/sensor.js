// The Sensor button: choosing the Bluetooth sensor (ble.js) and reporting its connection into
// the store. Returns the BleSensor, or null in a browser without Web Bluetooth.

import { sensorMeasures } from '../lib/sensor-protocol.js';
import { BleSensor, bluetoothAvailable } from './ble.js';

const $ = (id) => document.getElementById(id);

export function startSensor(store) {
  const button = $('btn-sensor');
  if (!bluetoothAvailable()) {
    button.disabled = true;
    button.textContent = 'No Bluetooth';
    store.sensorChanged('none', 'this browser has no Web Bluetooth (iOS never has): type the values');
    return null;
  }
  const sensor = new BleSensor({ onStatus: (status, detail) => store.sensorChanged(status, detail) });
  button.addEventListener('click', async () => {
    if (store.state.sensorStatus === 'connecting') return;
    try {
      await sensor.choose();
      const { session } = store.state;
      if (session && !sensorMeasures(session.variable)) {
        store.noticed(`The sensor does not measure '${session.variable}': type the values for this session.`, true);
      } else {
        store.noticed('Sensor connected: Get Reading now reads it.');
      }
    } catch (error) {
      if (error.name === 'NotFoundError') store.noticed('No sensor chosen.');
      else store.noticed(`Sensor: ${error.message}`, true);
    }
  });
  return sensor;
}

// @ts-check
// The phone page: join, GPS, compass, arrow, readings (Bluetooth or by hand), outbox, live map.
// This file only wires the parts together. The page's state lives in one store
// (../lib/phone-state.js) that every part changes through named transitions and the rest reads
// or subscribes to; the logic worth testing lives in ../lib/ (unit-tested in Node); each file
// here joins one concern to the browser's APIs and the DOM (webapp/README.md lists them).

import { PhoneStore } from '../lib/phone-state.js';
import { WakeLockKeeper } from '../lib/wake-lock.js';
import { persist } from './storage.js';
import { startJoin } from './join.js';
import { createLink } from './link.js';
import { startGps, startCompass } from './position.js';
import { startSync } from './sync.js';
import { startOutbox, startReadings } from './readings.js';
import { startSensor } from './sensor.js';
import { startFieldView } from './field-view.js';

const store = new PhoneStore();
persist(store);
const wakeLock = new WakeLockKeeper({
  navigator,
  document,
  onChange: (note) => store.wakeLockChanged(note),
});

startJoin(store, {
  onField(api) {
    let renderSoon = () => {};
    let outbox = null;
    const link = createLink(store, { onBack: () => outbox?.retryNow() });
    outbox = startOutbox(store, { link, onChange: () => renderSoon() });
    const sensor = startSensor(store);
    startReadings(store, { outbox, sensor });
    renderSoon = startFieldView(store, { outbox, hasSensor: Boolean(sensor) });
    startGps(store);
    startCompass(store);
    startSync(store, { api, link });
    wakeLock.start();
  },
});

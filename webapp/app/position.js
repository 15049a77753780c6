// @ts-check
// Where the phone is and where it faces: the Geolocation watch and the orientation events,
// turned into the store's positionFixed/positionFailed and headingChanged transitions.

import { headingFromEvent, compassPlan } from '../lib/compass.js';

const GPS_ERRORS = {
  1: 'Location access was refused: allow it for this site in the browser settings, then reload.',
  2: 'No GPS position: go outside, and check that location is on.',
};

/**
 * Asks for orientation data: iOS (and recent Chrome) give it only after the person allowed it.
 * TypeScript's DOM types have no requestPermission on DeviceOrientationEvent, since only some
 * browsers have it; where it is missing this throws, as calling it would.
 * @returns {Promise<string>} 'granted' or 'denied'
 */
function orientationPermission() {
  const OrientationEvent =
    /** @type {typeof DeviceOrientationEvent & {requestPermission(): Promise<string>}} */ (
      DeviceOrientationEvent
    );
  return OrientationEvent.requestPermission();
}

export function startGps(store) {
  if (!('geolocation' in navigator)) {
    store.positionFailed('This browser has no GPS access.');
    return;
  }
  navigator.geolocation.watchPosition(
    (pos) => {
      store.positionFixed({
        latDeg: pos.coords.latitude,
        lonDeg: pos.coords.longitude,
        accuracyM: pos.coords.accuracy,
        atMs: pos.timestamp || Date.now(),
      });
    },
    (error) => {
      store.positionFailed(GPS_ERRORS[error.code] ?? 'Still waiting for a GPS position…');
    },
    { enableHighAccuracy: true, maximumAge: 0, timeout: 30000 },
  );
}

export function startCompass(store) {
  const plan = compassPlan(window);
  const onOrientation = (event) => {
    const h = headingFromEvent(event);
    if (h === null) return;
    // iOS reports the compass's accuracy in degrees (−1: uncalibrated).
    const acc = event.webkitCompassAccuracy;
    store.headingChanged(
      h,
      typeof acc === 'number' && (acc < 0 || acc > 25)
        ? 'calibrate: move the phone in a figure of eight'
        : '',
    );
  };
  for (const type of plan.events) window.addEventListener(type, onOrientation);
  store.compassPlanned({
    available: plan.events.length > 0,
    note: plan.needsPermission ? 'tap anywhere to allow the compass' : '',
  });
  if (!plan.needsPermission) return;
  // iOS (and recent Chrome) grant orientation data only from a user gesture: the first tap asks.
  const ask = async () => {
    try {
      const answer = await orientationPermission();
      // compass.js compassText says the rest (north-up, a reload asks again), once.
      store.compassAnswered({ granted: answer === 'granted', reason: 'compass refused' });
    } catch (error) {
      store.compassAnswered({ granted: false, reason: `compass unavailable (${error.message})` });
    }
  };
  document.addEventListener('click', ask, { once: true, capture: true });
}

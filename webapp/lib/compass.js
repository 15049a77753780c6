// @ts-check
// Compass heading from DeviceOrientation events, for a phone held flat in portrait.
//
// iOS Safari gives `webkitCompassHeading` (degrees clockwise from magnetic north) on plain
// `deviceorientation` events, after DeviceOrientationEvent.requestPermission() was granted
// from a user gesture. Chrome on Android fires `deviceorientationabsolute`, whose `alpha` is
// the rotation about the screen's normal counter-clockwise from north, hence heading =
// (360 − alpha) mod 360. A relative `deviceorientation` alpha (absolute false) is measured
// from an arbitrary start direction and would point the arrow wrongly: it is refused.

import { normaliseDeg } from './geo.js';

/** Heading in degrees [0, 360) from one orientation event, or null when it carries none. */
export function headingFromEvent(event) {
  if (!event) return null;
  const webkit = event.webkitCompassHeading;
  if (typeof webkit === 'number' && Number.isFinite(webkit) && webkit >= 0) {
    return normaliseDeg(webkit);
  }
  const absolute = event.type === 'deviceorientationabsolute' || event.absolute === true;
  if (absolute && typeof event.alpha === 'number' && Number.isFinite(event.alpha)) {
    return normaliseDeg(360 - event.alpha);
  }
  return null;
}

/**
 * How this browser gives a heading → {events, needsPermission}:
 *  - events: 'deviceorientationabsolute' where it exists (Chrome, Android), else plain
 *    'deviceorientation' (iOS Safari, whose events carry webkitCompassHeading; Firefox, whose
 *    events are absolute); none without DeviceOrientationEvent (not a secure context).
 *  - needsPermission: DeviceOrientationEvent.requestPermission exists and must be called from a
 *    tap. iOS 13+ sends no event before it; recent Chrome has it too and may send events
 *    without orientation data (alpha null) until it is granted.
 */
export function compassPlan(win) {
  const DOE = win.DeviceOrientationEvent;
  if (!DOE) return { events: [], needsPermission: false };
  const needsPermission = typeof DOE.requestPermission === 'function';
  if ('ondeviceorientationabsolute' in win)
    return { events: ['deviceorientationabsolute'], needsPermission };
  if ('ondeviceorientation' in win) return { events: ['deviceorientation'], needsPermission };
  return { events: [], needsPermission: false };
}

/**
 * The one line under the arrow about the compass, or '' when there is nothing to say:
 *  - a heading: only its note (calibrate), if any;
 *  - no heading: why the arrow is drawn north-up, said once. A refusal of the orientation
 *    permission is kept until the page is loaded again (iOS asks only once per page load), so the
 *    line says that a reload asks again.
 *
 * @param {object} o
 * @param {number|null} o.heading
 * @param {'none'|'waiting'|'refused'} o.compass phone-state.js
 * @param {string} [o.note] the store's compassNote (a calibration hint, a tap to allow, an error)
 */
export function compassText({ heading, compass, note = '' }) {
  if (heading !== null && heading !== undefined) return note;
  if (compass === 'refused') {
    return `${note || 'compass refused'}: the arrow is north-up; reload the page to be asked again`;
  }
  if (compass === 'none') return 'no compass: the arrow is north-up';
  return note
    ? `${note}; until then the arrow is north-up`
    : 'no compass heading yet: the arrow is north-up';
}

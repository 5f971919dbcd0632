// @ts-check
// The release point typed in one of the core's three forms (README `release`): north/east of the
// target, latitude/longitude (when the target has a position) or bearing/distance from the
// target. The page keeps and sends north/east (state.release); the other forms are converted with
// geo.js (the core's sphere) as they are typed, and every form is shown in #release-geo.

import { $, $input, $select } from './dom.js';
import { checkValue, showError, clearError } from './inputs.js';
import { toDisplay, showLength } from './units.js';
import { toLatLon, fromLatLon, fromBearing, toBearing, formatLatLon } from './geo.js';
import { store, geoReference, groundElevation } from './store.js';

/** The north/east inputs' range (inputs.js), m: a point typed in another form must lie in it. */
const MAX_OFFSET_M = 200000;

/** Rewrites the bound north/east inputs (set by buildReleaseEntry). */
let rewriteBound = () => {};

/**
 * The target moved (its latitude/longitude edited): a release typed as latitude/longitude stays
 * where it was typed, so its north/east about the new target is recomputed; in the other forms
 * the release keeps its place relative to the target. Call before the change is acted on.
 */
export function keepTypedRelease() {
  const g = geoReference();
  if (store.state.release_form !== 'lat-lon' || !g) return;
  const lat = Number($input('release-lat').value);
  const lon = Number($input('release-lon').value);
  if ($input('release-lat').value.trim() === '' || $input('release-lon').value.trim() === '' || !(Math.abs(lat) <= 90) || !(Math.abs(lon) <= 180)) return;
  const [north, east] = fromLatLon(lat, lon, g.latitude_deg, g.longitude_deg);
  if (Math.abs(north) > MAX_OFFSET_M || Math.abs(east) > MAX_OFFSET_M) return;
  store.state.release.north_m = Math.round(north * 100) / 100;
  store.state.release.east_m = Math.round(east * 100) / 100;
  rewriteBound();
}

/**
 * Fields of each form: [input id, check spec].
 * @type {Record<string, [string, { min: number, max: number, kind?: string }][]>}
 */
const FORMS = {
  'lat-lon': [['release-lat', { min: -90, max: 90 }], ['release-lon', { min: -180, max: 180 }]],
  bearing: [['release-bearing', { min: -360, max: 360 }], ['release-distance', { kind: 'length', min: 0, max: MAX_OFFSET_M }]],
};

/**
 * Wires the form selector and the lat/lon and bearing/distance inputs.
 * @param {(path: string) => void} changed the page's change handling (called with 'release')
 * @param {() => void} persist saves the state (the form choice alone changes no result)
 * @param {() => void} refreshBound rewrites the bound inputs (north/east) from the state
 */
export function buildReleaseEntry(changed, persist, refreshBound) {
  rewriteBound = refreshBound;
  const select = $select('release-form');
  select.addEventListener('change', () => {
    store.state.release_form = /** @type {'north-east' | 'lat-lon' | 'bearing'} */ (select.value);
    refreshReleaseEntry();
    persist();
  });
  for (const [form, fields] of Object.entries(FORMS)) {
    for (const [id] of fields) $input(id).addEventListener('input', () => typed(form, changed, refreshBound));
  }
}

/**
 * An edit of one form's pair: both valid → the release's north/east (to the centimetre).
 * @param {string} form @param {(path: string) => void} changed @param {() => void} refreshBound
 */
function typed(form, changed, refreshBound) {
  const values = [];
  for (const [id, spec] of FORMS[form]) {
    const input = $input(id);
    const [v, message] = checkValue(spec, input.value);
    if (message || v === null) {
      if (document.activeElement === input || input.value.trim() !== '') showError(input, message || 'required');
      return;
    }
    clearError(input);
    values.push(v);
  }
  let point;
  if (form === 'lat-lon') {
    const g = geoReference();
    if (!g) return showError($input('release-lat'), "set the target's latitude and longitude first");
    point = fromLatLon(values[0], values[1], g.latitude_deg, g.longitude_deg);
  } else point = fromBearing(values[0], values[1]);
  if (Math.abs(point[0]) > MAX_OFFSET_M || Math.abs(point[1]) > MAX_OFFSET_M) {
    return showError($input(FORMS[form][0][0]), `more than ${showLength(MAX_OFFSET_M)} north or east of the target`);
  }
  store.state.release.north_m = Math.round(point[0] * 100) / 100;
  store.state.release.east_m = Math.round(point[1] * 100) / 100;
  for (const id of ['release-north', 'release-east']) clearError($(id));
  refreshBound();
  changed('release');
}

/** Shows the chosen form's inputs, writes the other forms from the state (unless being typed in). */
export function refreshReleaseEntry() {
  const g = geoReference();
  const select = $select('release-form');
  const latLon = /** @type {HTMLOptionElement} */ (select.querySelector('option[value="lat-lon"]'));
  latLon.disabled = !g;
  latLon.textContent = g ? 'latitude/longitude' : "latitude/longitude (set the target's first)";
  // Without a target position the lat/lon form shows north/east (the choice is kept for later).
  const form = store.state.release_form === 'lat-lon' && !g ? 'north-east' : store.state.release_form;
  select.value = form;
  for (const f of ['north-east', 'lat-lon', 'bearing']) {
    for (const el of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll(`.release-form-${f}`))) el.hidden = f !== form;
  }
  const { north_m, east_m } = store.state.release;
  const [bearing, distance] = toBearing(north_m, east_m);
  /** @type {[string, string][]} */
  const shown = [['release-bearing', bearing.toFixed(1)], ['release-distance', String(Number(toDisplay('length', distance).toFixed(1)))]];
  if (g) {
    const [lat, lon] = toLatLon(north_m, east_m, g.latitude_deg, g.longitude_deg);
    shown.push(['release-lat', lat.toFixed(7)], ['release-lon', lon.toFixed(7)]); // 1e-7° ≈ 1 cm
  }
  for (const [id, text] of shown) {
    const input = $input(id);
    if (document.activeElement === input) continue;
    input.value = text;
    clearError(input);
  }
}

/** The release point in every form, one line (#release-geo). */
export function releaseGeoText() {
  const r = store.state.release;
  const g = geoReference();
  const [bearing, distance] = toBearing(r.north_m, r.east_m);
  const polar = `bearing ${bearing.toFixed(1)}° true, ${showLength(distance)} from the target`;
  const local = `${showLength(r.north_m)} north, ${showLength(r.east_m)} east`;
  if (!g) return `Release ${local} (${polar}), ${showLength(r.altitude_agl_m)} AGL, local frame (target at the origin).`;
  const [lat, lon] = toLatLon(r.north_m, r.east_m, g.latitude_deg, g.longitude_deg);
  const ground = groundElevation();
  const msl = ground !== null ? ` (${showLength(ground + r.altitude_agl_m)} MSL)` : ' (ground elevation not set: exports take it as 0 MSL)';
  return `Release at ${formatLatLon(lat, lon)} · ${local} · ${polar} · ${showLength(r.altitude_agl_m)} AGL${msl}.`;
}

/**
 * " (47.01667° N, 8.00000° E)" of a local point when the target has a position, else "".
 * @param {number} north @param {number} east
 */
export function latLonSuffix(north, east) {
  const g = geoReference();
  if (!g || !Number.isFinite(north) || !Number.isFinite(east)) return '';
  const [lat, lon] = toLatLon(north, east, g.latitude_deg, g.longitude_deg);
  return ` (${formatLatLon(lat, lon)})`;
}

/** The target's position and elevation as a summary row, or null in the local frame. */
export function targetRow() {
  const g = geoReference();
  if (!g) return null;
  const ground = groundElevation();
  return /** @type {[string, string]} */ (['Target', `${formatLatLon(g.latitude_deg, g.longitude_deg)}, ${ground !== null ? `${showLength(ground)} MSL` : 'elevation not set (0 MSL)'}`]);
}

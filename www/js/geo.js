// @ts-check
// Geography on the page, the same map as the core's (src/scenario/geo.rs): the local
// equirectangular map about the target on a sphere of R = 6,371,009 m (the model's
// EARTH_RADIUS): north = R·Δφ, east = R·cos φ₀·Δλ. Also bearing/distance from the target, the
// release point's three forms of a scenario document, degree labels and the lat/lon graticule
// of a map view. No DOM: unit-tested in Node (tests/js/geo.test.mjs).

/** The core's sphere, m (src/model/atmosphere.rs EARTH_RADIUS). */
export const EARTH_RADIUS_M = 6371009;
/** Two forms of one release point must agree within this, m (the core's AGREEMENT_M). */
export const AGREEMENT_M = 1;

const RAD = Math.PI / 180;

/** cos φ₀, kept away from 0 at the poles as the core does. @param {number} lat0 */
function cosLat(lat0) {
  return Math.max(Math.cos(lat0 * RAD), 1e-6);
}

/**
 * Local north/east (m) about the target (lat0, lon0) → [latitude, longitude], degrees.
 * @param {number} north @param {number} east @param {number} lat0 @param {number} lon0
 * @returns {[number, number]}
 */
export function toLatLon(north, east, lat0, lon0) {
  return [lat0 + north / EARTH_RADIUS_M / RAD, lon0 + east / (EARTH_RADIUS_M * cosLat(lat0)) / RAD];
}

/**
 * The inverse of `toLatLon`: [north, east] (m) of a latitude/longitude about the target
 * (longitudes across the antimeridian taken the short way round).
 * @param {number} lat @param {number} lon @param {number} lat0 @param {number} lon0
 * @returns {[number, number]}
 */
export function fromLatLon(lat, lon, lat0, lon0) {
  let dlon = lon - lon0;
  if (dlon > 180) dlon -= 360;
  else if (dlon < -180) dlon += 360;
  return [EARTH_RADIUS_M * (lat - lat0) * RAD, EARTH_RADIUS_M * cosLat(lat0) * dlon * RAD];
}

/**
 * The point `distance` m from the target on true bearing `bearing` (° clockwise from north,
 * from the target towards the point) → [north, east].
 * @param {number} bearing @param {number} distance
 * @returns {[number, number]}
 */
export function fromBearing(bearing, distance) {
  return [distance * Math.cos(bearing * RAD), distance * Math.sin(bearing * RAD)];
}

/**
 * [bearing (° true, 0 ≤ b < 360), distance (m)] of a north/east point from the target.
 * @param {number} north @param {number} east
 * @returns {[number, number]}
 */
export function toBearing(north, east) {
  const b = Math.atan2(east, north) / RAD;
  return [b < 0 ? b + 360 : b >= 360 ? b - 360 : b, Math.hypot(north, east)];
}

/**
 * A latitude/longitude as text: "47.01667° N, 8.00000° E".
 * @param {number} lat @param {number} lon @param {number} [digits]
 */
export function formatLatLon(lat, lon, digits = 5) {
  return `${Math.abs(lat).toFixed(digits)}° ${lat < 0 ? 'S' : 'N'}, ${Math.abs(lon).toFixed(digits)}° ${lon < 0 ? 'W' : 'E'}`;
}

/**
 * The release point of a scenario document as north/east: from `north_m`/`east_m`,
 * `latitude_deg`/`longitude_deg` (needs the target) or `bearing_deg`/`distance_m`, with the
 * core's rules (one form defines the point; north/east beside another must agree within 1 m).
 * Throws an Error naming the field at fault.
 * @param {Record<string, unknown>} release the document's `release`
 * @param {{ latitude_deg: number, longitude_deg: number } | null} target
 * @returns {{ north_m: number, east_m: number } | null} null: the document gives no point
 */
export function resolveReleasePoint(release, target) {
  const num = (/** @type {string} */ k) => {
    const v = release[k];
    if (v === undefined || v === null) return null;
    if (typeof v !== 'number' || !Number.isFinite(v)) throw new Error(`scenario.release.${k}: expected a number`);
    return v;
  };
  const pair = (/** @type {string} */ a, /** @type {string} */ b) => {
    const x = num(a);
    const y = num(b);
    if ((x === null) !== (y === null)) throw new Error(`scenario.release.${x === null ? a : b}: missing: \`${x === null ? b : a}\` needs \`${x === null ? a : b}\` beside it`);
    return x === null || y === null ? null : /** @type {[number, number]} */ ([x, y]);
  };
  const geographic = pair('latitude_deg', 'longitude_deg');
  const polar = pair('bearing_deg', 'distance_m');
  const given = pair('north_m', 'east_m');
  if (geographic && polar) throw new Error('scenario.release.bearing_deg: give the release point one way: latitude_deg/longitude_deg or bearing_deg/distance_m (or north_m/east_m), not two');
  /** @type {[number, number] | null} */
  let point = null;
  let form = '';
  if (geographic) {
    const [lat, lon] = geographic;
    if (lat < -90 || lat > 90) throw new Error(`scenario.release.latitude_deg: ${lat} is outside [-90, 90]`);
    if (lon < -180 || lon > 180) throw new Error(`scenario.release.longitude_deg: ${lon} is outside [-180, 180]`);
    if (!target) throw new Error('scenario.release.latitude_deg: a release by latitude/longitude needs the scenario\'s `target` (latitude_deg, longitude_deg)');
    point = fromLatLon(lat, lon, target.latitude_deg, target.longitude_deg);
    form = 'latitude_deg/longitude_deg';
  } else if (polar) {
    const [bearing, distance] = polar;
    if (bearing < -360 || bearing > 360) throw new Error(`scenario.release.bearing_deg: ${bearing} is outside [-360, 360]`);
    if (distance < 0 || distance > 200000) throw new Error(`scenario.release.distance_m: ${distance} is outside [0, 200000]`);
    point = fromBearing(bearing, distance);
    form = 'bearing_deg/distance_m';
  }
  if (!point) return given ? { north_m: given[0], east_m: given[1] } : null;
  if (given) {
    for (const [name, v, w] of /** @type {[string, number, number][]} */ ([['north_m', given[0], point[0]], ['east_m', given[1], point[1]]])) {
      if (Math.abs(v - w) > AGREEMENT_M) throw new Error(`scenario.release.${name}: ${v} disagrees with the release's ${form} (${w.toFixed(2)} m): give one form, or both agreeing within ${AGREEMENT_M} m`);
    }
  }
  return { north_m: point[0], east_m: point[1] };
}

/** Graticule spacings, degrees: 1″ … 10° (seconds, minutes, degrees at round values). */
const STEPS_DEG = [1, 2, 5, 10, 15, 30].map((s) => s / 3600)
  .concat([1, 2, 5, 10, 15, 30].map((m) => m / 60))
  .concat([1, 2, 5, 10]);

/**
 * The round spacing (degrees) giving at most `maxLines` lines over `spanDeg`.
 * @param {number} spanDeg @param {number} [maxLines]
 */
export function graticuleStep(spanDeg, maxLines = 6) {
  for (const s of STEPS_DEG) if (spanDeg / s <= maxLines) return s;
  return STEPS_DEG[STEPS_DEG.length - 1];
}

/**
 * A graticule value as degrees and minutes (and seconds when the step needs them): 47°01′ N.
 * @param {number} v degrees @param {number} step degrees @param {'lat' | 'lon'} axis
 */
export function graticuleLabel(v, step, axis) {
  const hemi = axis === 'lat' ? (v < 0 ? 'S' : 'N') : v < 0 ? 'W' : 'E';
  const total = Math.round(Math.abs(v) * 3600);
  const d = Math.floor(total / 3600);
  const m = Math.floor((total % 3600) / 60);
  const s = total % 60;
  const two = (/** @type {number} */ n) => String(n).padStart(2, '0');
  if (step >= 1) return `${d}° ${hemi}`;
  if (step >= 1 / 60) return `${d}°${two(m)}′ ${hemi}`;
  return `${d}°${two(m)}′${two(s)}″ ${hemi}`;
}

/**
 * The lat/lon lines crossing a map window (north/east about the target, m): each a parallel
 * (`north_m` constant) or a meridian (`east_m` constant) at a round spacing from the window's
 * extent, with its label.
 * @param {{ north0: number, north1: number, east0: number, east1: number }} win m
 * @param {number} lat0 @param {number} lon0 the target
 * @param {number} [maxLines] most lines on the longer axis (both share one spacing)
 * @returns {{ step_deg: number, parallels: { lat: number, north_m: number, label: string }[], meridians: { lon: number, east_m: number, label: string }[] }}
 */
export function graticule(win, lat0, lon0, maxLines = 8) {
  const [latA, lonA] = toLatLon(win.north0, win.east0, lat0, lon0);
  const [latB, lonB] = toLatLon(win.north1, win.east1, lat0, lon0);
  const step = graticuleStep(Math.max(latB - latA, lonB - lonA), maxLines);
  const lines = (/** @type {number} */ a, /** @type {number} */ b) => {
    const out = [];
    // Whole multiples of the step in seconds (exact labels, no float drift).
    const s = Math.round(step * 3600);
    for (let k = Math.ceil((a * 3600) / s); k * s <= b * 3600 && out.length < 100; k++) out.push((k * s) / 3600);
    return out;
  };
  return {
    step_deg: step,
    parallels: lines(latA, latB).map((lat) => ({ lat, north_m: fromLatLon(lat, lon0, lat0, lon0)[0], label: graticuleLabel(lat, step, 'lat') })),
    meridians: lines(lonA, lonB).map((lon) => ({ lon, east_m: fromLatLon(lat0, lon, lat0, lon0)[1], label: graticuleLabel(lon, step, 'lon') })),
  };
}

/**
 * The graticule as plot layers over a map window `win` in display units (x east, y north;
 * `L` display units per metre): faint parallels and meridians with their labels at the left and
 * bottom edges (the top corners hold the wind inset and the legend). Each layer carries `graticule: 'lat' | 'lon'` (the test hook reads them).
 * @param {{ x0: number, x1: number, y0: number, y1: number }} win
 * @param {number} lat0 @param {number} lon0 the target @param {number} L
 * @returns {import('./scale.js').Layer[]}
 */
export function graticuleLayers(win, lat0, lon0, L) {
  const g = graticule({ north0: win.y0 / L, north1: win.y1 / L, east0: win.x0 / L, east1: win.x1 / L }, lat0, lon0);
  const style = { color: '#7a93b8', width: 0.8, dash: [2, 3], alpha: 0.8 };
  const text = { type: 'text', font: '10px system-ui, sans-serif', color: '#4a6388' };
  return [
    { type: 'segments', graticule: 'lat', ...style, segments: g.parallels.flatMap((p) => [win.x0, p.north_m * L, win.x1, p.north_m * L]) },
    { type: 'segments', graticule: 'lon', ...style, segments: g.meridians.flatMap((m) => [m.east_m * L, win.y0, m.east_m * L, win.y1]) },
    ...g.parallels.map((p) => ({ ...text, graticule: 'lat', x: win.x0, y: p.north_m * L, text: p.label, dx: 3, dy: -1, baseline: 'bottom' })),
    ...g.meridians.map((m) => ({ ...text, graticule: 'lon', x: m.east_m * L, y: win.y0, text: m.label, dx: 3, dy: -2, baseline: 'bottom' })),
  ];
}

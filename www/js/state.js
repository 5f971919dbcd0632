// @ts-check
// The page state (always SI), its conversion to and from the scenario document the wasm package
// and the CLI read, and its persistence in localStorage and the URL hash (versioned, size-bounded).

import { resolveReleasePoint } from './geo.js';
import { sanitizeChoice, MAX_STATION_CHARS, MAX_TIME_CHARS } from './wind-choice.js';
import { OSM_TEMPLATE, MAX_TEMPLATE_CHARS } from './tiles.js';

export const STATE_VERSION = 2;
/** Older page states still read (v1: wind cap 30 m/s and the paper's release square by default). */
const READ_VERSIONS = [1, 2];
/** Most bytes (UTF-8) of sounding text the page accepts: the core's sounding reader's own limit
 * (src/wind/sounding/mod.rs MAX_TEXT_BYTES, 4 MiB; a whole scenario document may be 8 MiB). */
export const MAX_TEXT_BYTES = 4 * 1024 * 1024;
/** Most characters a link's scenario inflates to (a document with the longest sounding, escaped). */
const MAX_HASH_INFLATE = 16 * 1024 * 1024;

/** The length of `text` in UTF-8 bytes (what the core counts). @param {string} text */
export function utf8Bytes(text) {
  return new TextEncoder().encode(text).length;
}

/**
 * The sentence refusing sounding text too long for the core, or '' when it fits.
 * @param {string} what what is named ("The sounding", a file name) @param {number} bytes its UTF-8 bytes
 */
export function soundingSizeError(what, bytes) {
  if (bytes <= MAX_TEXT_BYTES) return '';
  return `${what} is ${bytes.toLocaleString('en')} bytes; the planner reads at most 4 MiB (${MAX_TEXT_BYTES.toLocaleString('en')} bytes) of sounding text.`;
}
/** Most bytes of a scenario JSON file. */
export const MAX_SCENARIO_FILE_BYTES = 16 * 1024 * 1024;
/** Most characters of a URL hash the page decodes, and most it writes. */
const MAX_HASH_READ = 4 * 1024 * 1024;
const MAX_HASH_WRITE = 256 * 1024;
/** Most characters stored in localStorage. */
const MAX_STORAGE_CHARS = 4 * 1024 * 1024;
const STORAGE_KEY = 'parafoil-planner.state';
/** The share link this browser last wrote for the state it keeps under STORAGE_KEY. */
const LINK_KEY = 'parafoil-planner.link';
const HASH_PREFIX = '#v1.';

export const DEFAULT_OPTIONS = {
  energy_management_margin: 5,
  min_control_energy_margin: 1,
  replan_threshold_m: 10,
  replan_rate_hz: 0.2,
  replan_every_cycle: false,
  guidance_rate_hz: 10,
  reference_samples: 400,
};
export const DEFAULT_ERRORS = {
  navigation: false,
  wind_error_fraction: 0,
  gust_mps: 0,
  mass_factor: 1,
  lift_factor: 1,
  drag_factor: 1,
};
/** The paper guidance's additions (`adaptive`: all on; `paper`: all off). */
export const ADDITION_KEYS = [
  'wind_error_estimate', 'periodic_replanning', 'final_heading_relaxation', 'measured_cross_track_rate',
  'short_middle_ccc', 'stay_near_min_energy', 'bank_feed_forward', 'energy_height', 'eta_at_planning_rate',
  'wind_error_full_horizon', 'wind_error_kalman', 'relaxation_nearest_heading', 'wind_error_gate',
  'cross_track_rate_gate',
  'landing_heading_fence',
  'stay_near_gate',
  'performance_estimate',
  'cross_track_rate_blend',
  'short_dubins_approach',
  'late_plan_hold',
  'landing_flare',
  'stretched_dubins_fallback',
  'landing_fence_radius_budget',
  'lateral_final_glide',
  'turn_drift',
  'strong_wind_reserve',
];
const PAPER_GUIDANCES = ['paper', 'adaptive'];
const GUIDANCES = ['adaptive', 'paper', 'homing', 't-approach'];
/** The additions a guidance starts from. */
export function baseAdditions(guidance) {
  const on = guidance !== 'paper';
  return Object.fromEntries(ADDITION_KEYS.map((k) => [k, on]));
}

export const DEFAULT_CAMPAIGN = {
  runs: 100,
  seed: 1,
  // Where drops start (src/montecarlo/dispersion.rs): around the release by default, or the
  // paper's square (Sec. VI) as a named protocol.
  release_kind: 'around-release',
  sigma_north_m: 50,
  sigma_east_m: 50,
  heading_sigma_deg: 15,
  half_width_m: 400,
  random_heading: false,
  mass_sigma: 0.1,
  lift_sigma: 0.05,
  drag_sigma: 0.05,
  wind_error_fraction: 0.2,
  navigation: true,
  gust_mps: 0,
};

/**
 * The drop plan from the aircraft (issue 13; scenario fields `aircraft`, `deployment`, `run_in`,
 * `reach_map`, README "Drop planning"). Off by default: the canopy then starts at trim at the
 * release point. The aircraft's heading and altitude are the release's (one value each).
 */
export const DEFAULT_DROP = {
  enabled: false,
  ground_speed_mps: 60,
  deployment: 'static-line',
  entry_north_m: -3000,
  entry_east_m: 0,
  length_m: 6000,
  reserve: 0,
  reach_resolution: 41,
  reach_realisations: 200,
};
const DEPLOYMENTS = ['none', 'static-line', 'drogue-delayed'];

/**
 * Takes the package's defaults (`scenarioDefaults()`, read from the Rust types) into the page's
 * DEFAULT_OPTIONS, DEFAULT_ERRORS and DEFAULT_CAMPAIGN: the literals above are only what the
 * page shows if the package cannot be read, so the page and the core cannot drift. Only keys the
 * page has, and only values of the same type (numbers finite), are taken. The page's own choices
 * stay: the scenario seed (1; the document's default is 0) and the release-dispersion σ shown
 * when the core leaves them to its default (null).
 */
export function adoptPackageDefaults(defaults) {
  if (!isObj(defaults)) return;
  const take = (target, src) => {
    if (!isObj(src)) return;
    for (const key of Object.keys(target)) {
      const v = src[key];
      if (typeof v === typeof target[key] && (typeof v !== 'number' || Number.isFinite(v))) target[key] = v;
    }
  };
  take(DEFAULT_OPTIONS, defaults.options);
  take(DEFAULT_ERRORS, defaults.errors);
  take(DEFAULT_CAMPAIGN, defaults.campaign);
  const rd = isObj(defaults.campaign) ? defaults.campaign.release_dispersion : null;
  if (isObj(rd)) {
    if (typeof rd.kind === 'string') DEFAULT_CAMPAIGN.release_kind = rd.kind;
    take(DEFAULT_CAMPAIGN, { sigma_north_m: rd.sigma_north_m, sigma_east_m: rd.sigma_east_m,
      heading_sigma_deg: rd.heading_sigma_deg, random_heading: rd.random_heading });
  }
}

/**
 * A wind level of a table (m AGL, degrees from, m/s).
 * @typedef {{ height_agl_m: number, from_deg: number, speed_mps: number }} Level
 * @typedef {typeof DEFAULT_OPTIONS} PageOptions
 * @typedef {typeof DEFAULT_ERRORS} PageErrors
 * @typedef {typeof DEFAULT_CAMPAIGN} PageCampaign
 * @typedef {typeof DEFAULT_DROP} PageDrop
 * @typedef {import('../../pkg/web/parafoil_planner.js').CanopySpec} CanopySpec
 * @typedef {import('../../pkg/web/parafoil_planner.js').Scenario} Scenario
 */
/**
 * The page state: every input the page keeps (SI units), what the link, localStorage and the
 * scenario file hold. `sanitizeState` makes one from untrusted JSON.
 * @typedef {{
 *   v: number,
 *   units: { length: 'm' | 'ft', speed: 'ms' | 'kt' },
 *   canopy: { preset: string, spec: CanopySpec },
 *   wind: { kind: 'sounding' | 'constant' | 'table', text: string, pick: number, station: string | null, time: string | null, from_deg: number, speed_mps: number, levels: Level[] },
 *   wind_speed_cap_mps: number | null,
 *   wind_speed_cap_rule: 'clip-flown' | 'scale-profile',
 *   target: { mode: 'local' | 'geo', latitude_deg: number | null, longitude_deg: number | null, elevation_m: number | null },
 *   final_heading: { auto: boolean, deg: number },
 *   release: { north_m: number, east_m: number, altitude_agl_m: number, heading_deg: number },
 *   release_form: 'north-east' | 'lat-lon' | 'bearing',
 *   guidance: 'adaptive' | 'paper' | 'homing' | 't-approach',
 *   additions: Record<string, boolean>,
 *   longitudinal_control: boolean,
 *   options: PageOptions,
 *   errors: PageErrors,
 *   seed: number,
 *   campaign: PageCampaign,
 *   view: { windFixed: boolean, altitudeAxis: 'distance' | 'time', windView: 'speed' | 'direction' | 'hodograph' },
 *   map: { half_width_m: number | null, resolution: number },
 *   basemap: { enabled: boolean, template: string },
 *   drop: PageDrop,
 * }} State
 */

/**
 * The state of a new page (the package's defaults once `adoptPackageDefaults` ran).
 * @param {CanopySpec | null | undefined} presetSpec the first preset's canopy
 * @returns {State}
 */
export function defaultState(presetSpec) {
  return {
    v: STATE_VERSION,
    units: { length: 'm', speed: 'ms' },
    canopy: { preset: 'parafoil-1', spec: /** @type {CanopySpec} */ (presetSpec ? { ...presetSpec } : null) },
    wind: { kind: 'constant', text: '', pick: 0, station: null, time: null, from_deg: 270, speed_mps: 5, levels: [] },
    wind_speed_cap_mps: null,
    wind_speed_cap_rule: 'clip-flown',
    target: { mode: 'local', latitude_deg: null, longitude_deg: null, elevation_m: null },
    final_heading: { auto: true, deg: 90 },
    release: { north_m: -300, east_m: -200, altitude_agl_m: 600, heading_deg: 0 },
    // How the release point is typed (the point itself is always kept as north/east).
    release_form: 'north-east',
    guidance: 'adaptive',
    additions: baseAdditions('adaptive'),
    longitudinal_control: true,
    options: { ...DEFAULT_OPTIONS },
    errors: { ...DEFAULT_ERRORS },
    seed: 1,
    campaign: { ...DEFAULT_CAMPAIGN },
    view: { windFixed: false, altitudeAxis: 'distance', windView: 'speed' },
    map: { half_width_m: null, resolution: 41 },
    // The map background under the ground track and release map: off until the user enables it.
    basemap: { enabled: false, template: OSM_TEMPLATE },
    drop: { ...DEFAULT_DROP },
  };
}

/**
 * Old field names of 0.x documents and page states (m/s fields before they were spelt `_mps`),
 * old → current: the package's `scenarioSchema().legacy_field_names` (tests/js/saved_link
 * checks they agree). States, saved files and share links made before the change keep loading.
 * @type {Readonly<Record<string, string>>}
 */
export const LEGACY_FIELD_NAMES = Object.freeze({
  airspeed_ms: 'airspeed_mps',
  speed_ms: 'speed_mps',
  gust_ms: 'gust_mps',
  wind_speed_cap_ms: 'wind_speed_cap_mps',
  ground_speed_ms: 'ground_speed_mps',
  exit_velocity_ms: 'exit_velocity_mps',
  wind_error_ms: 'wind_error_mps',
  ground_speed_sigma_ms: 'ground_speed_sigma_mps',
  velocity_noise_sigma_ms: 'velocity_noise_sigma_mps',
  gust_sigma_ms: 'gust_sigma_mps',
  touchdown_horizontal_ms: 'touchdown_horizontal_mps',
  touchdown_vertical_ms: 'touchdown_vertical_mps',
  ground_velocity_north_ms: 'ground_velocity_north_mps',
  ground_velocity_east_ms: 'ground_velocity_east_mps',
});

/**
 * A copy of untrusted JSON with every old field name ({@link LEGACY_FIELD_NAMES}) renamed; where
 * an object has both spellings the current one is kept. Strings, numbers and arrays' order are
 * untouched; depth is bounded like the JSON parser's input.
 * @param {any} value
 * @param {number} [depth]
 * @returns {any}
 */
export function withCurrentFieldNames(value, depth = 0) {
  if (depth > 64 || value === null || typeof value !== 'object') return value;
  if (Array.isArray(value)) return value.map((v) => withCurrentFieldNames(v, depth + 1));
  /** @type {Record<string, any>} */
  const out = {};
  for (const [k, v] of Object.entries(value)) {
    if (k === '__proto__') continue; // would set the copy's prototype
    const name = Object.hasOwn(LEGACY_FIELD_NAMES, k) ? LEGACY_FIELD_NAMES[k] : k;
    if (name !== k && Object.hasOwn(value, name)) continue;
    out[name] = withCurrentFieldNames(v, depth + 1);
  }
  return out;
}

/** @type {(v: unknown) => v is number} */
const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
/** @type {(v: unknown) => v is Record<string, any>} */
const isObj = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);

/** Copies into `base` only the keys it has, and only values of the same type (numbers finite). */
function mergeTyped(base, src, nullable = new Set()) {
  if (!isObj(src)) return base;
  for (const key of Object.keys(base)) {
    if (!(key in src)) continue;
    const b = base[key];
    const v = src[key];
    if (v === null && (nullable.has(key) || b === null)) base[key] = null;
    else if (typeof b === 'number' || (b === null && nullable.has(key))) {
      if (isNum(v)) base[key] = v;
    } else if (typeof b === 'boolean') {
      if (typeof v === 'boolean') base[key] = v;
    } else if (typeof b === 'string') {
      if (typeof v === 'string') base[key] = v;
    }
  }
  return base;
}

/**
 * A state from untrusted JSON (localStorage, URL, file): starts from the defaults and takes only
 * known keys with the right types, so a damaged or hostile document cannot inject anything.
 */
/**
 * @param {any} raw untrusted JSON (every field is checked before it is taken)
 * @param {Map<string, CanopySpec>} presetSpecs
 * @returns {State}
 */
export function sanitizeState(raw, presetSpecs) {
  raw = withCurrentFieldNames(raw);
  const firstSpec = presetSpecs.get('parafoil-1') || presetSpecs.values().next().value;
  const s = defaultState(firstSpec);
  if (!isObj(raw) || !READ_VERSIONS.includes(raw.v)) return s;
  if (isObj(raw.units)) {
    s.units.length = raw.units.length === 'ft' ? 'ft' : 'm';
    s.units.speed = raw.units.speed === 'kt' ? 'kt' : 'ms';
  }
  if (isObj(raw.canopy)) {
    const id = typeof raw.canopy.preset === 'string' ? raw.canopy.preset : 'parafoil-1';
    const base = presetSpecs.get(id) || firstSpec;
    s.canopy.preset = presetSpecs.has(id) || id === 'custom' ? id : 'parafoil-1';
    s.canopy.spec = mergeTyped({ ...base }, raw.canopy.spec);
    if (typeof s.canopy.spec.name === 'string') s.canopy.spec.name = s.canopy.spec.name.slice(0, 200);
  }
  if (isObj(raw.wind)) {
    const w = raw.wind;
    if (['sounding', 'constant', 'table'].includes(w.kind)) s.wind.kind = w.kind;
    if (typeof w.text === 'string') s.wind.text = w.text.slice(0, MAX_TEXT_BYTES);
    if (Number.isInteger(w.pick) && w.pick >= 0) s.wind.pick = w.pick;
    s.wind.station = sanitizeChoice(w.station, MAX_STATION_CHARS);
    s.wind.time = sanitizeChoice(w.time, MAX_TIME_CHARS);
    if (isNum(w.from_deg)) s.wind.from_deg = w.from_deg;
    if (isNum(w.speed_mps)) s.wind.speed_mps = w.speed_mps;
    s.wind.levels = sanitizeLevels(w.levels);
  }
  if (raw.wind_speed_cap_mps === null || isNum(raw.wind_speed_cap_mps)) s.wind_speed_cap_mps = raw.wind_speed_cap_mps;
  // A v1 state's 30 m/s was the page's old default (scaling the whole sounding), not a choice.
  if (raw.v === 1 && raw.wind_speed_cap_mps === 30) s.wind_speed_cap_mps = null;
  if (['clip-flown', 'scale-profile'].includes(raw.wind_speed_cap_rule)) s.wind_speed_cap_rule = raw.wind_speed_cap_rule;
  if (isObj(raw.target)) {
    mergeTyped(s.target, raw.target, new Set(['latitude_deg', 'longitude_deg', 'elevation_m']));
    s.target.mode = raw.target.mode === 'geo' ? 'geo' : 'local';
  }
  if (isObj(raw.final_heading)) mergeTyped(s.final_heading, raw.final_heading);
  mergeTyped(s.release, raw.release);
  if (['north-east', 'lat-lon', 'bearing'].includes(raw.release_form)) s.release_form = raw.release_form;
  if (GUIDANCES.includes(raw.guidance)) s.guidance = raw.guidance;
  s.additions = mergeTyped(baseAdditions(s.guidance), raw.additions);
  if (typeof raw.longitudinal_control === 'boolean') s.longitudinal_control = raw.longitudinal_control;
  mergeTyped(s.options, raw.options);
  mergeTyped(s.errors, raw.errors);
  if (Number.isInteger(raw.seed) && raw.seed >= 0) s.seed = raw.seed;
  mergeTyped(s.campaign, raw.campaign);
  // mergeTyped takes any string: the release kind must be one the core knows.
  if (!['around-release', 'paper-square'].includes(s.campaign.release_kind)) s.campaign.release_kind = DEFAULT_CAMPAIGN.release_kind;
  // v1 states held the paper's square as their (default) release fields.
  if (raw.v === 1 && isObj(raw.campaign)) applyLegacyRelease(s.campaign, raw.campaign, true);
  if (isObj(raw.view)) {
    if (typeof raw.view.windFixed === 'boolean') s.view.windFixed = raw.view.windFixed;
    if (['distance', 'time'].includes(raw.view.altitudeAxis)) s.view.altitudeAxis = raw.view.altitudeAxis;
    if (['speed', 'direction', 'hodograph'].includes(raw.view.windView)) s.view.windView = raw.view.windView;
  }
  mergeTyped(s.map, raw.map, new Set(['half_width_m']));
  if (isObj(raw.basemap)) {
    if (typeof raw.basemap.enabled === 'boolean') s.basemap.enabled = raw.basemap.enabled;
    // Any printable template is kept as typed (the panel says what is wrong with one); the
    // page's Content-Security-Policy decides which hosts an image may come from.
    const t = raw.basemap.template;
    if (typeof t === 'string' && t.length <= MAX_TEMPLATE_CHARS && !/[\u0000-\u001f\u007f]/.test(t)) s.basemap.template = t.trim();
  }
  mergeTyped(s.drop, raw.drop);
  if (!DEPLOYMENTS.includes(s.drop.deployment)) s.drop.deployment = DEFAULT_DROP.deployment;
  return s;
}

/** @returns {Level[]} */
function sanitizeLevels(levels) {
  if (!Array.isArray(levels)) return [];
  /** @type {Level[]} */
  const out = [];
  for (const l of levels.slice(0, 5000)) {
    if (isObj(l) && isNum(l.height_agl_m) && isNum(l.from_deg) && isNum(l.speed_mps)) {
      out.push({ height_agl_m: l.height_agl_m, from_deg: l.from_deg, speed_mps: l.speed_mps });
    }
  }
  return out;
}

/**
 * Old campaign release fields (`position_square_m`, `random_heading`) into the page's, with the
 * core's meaning (src/montecarlo/dispersion.rs, LegacyRelease): a square of side > 0 is the
 * paper's square (half-width = side / 2), 0 keeps the release point; the one absent takes its
 * old default (800 m, random heading). `always` applies the old defaults even when both are absent.
 */
function applyLegacyRelease(c, old, always = false) {
  const hasSquare = isNum(old.position_square_m);
  const hasHeading = typeof old.random_heading === 'boolean';
  if (!hasSquare && !hasHeading && !always) return;
  const side = hasSquare ? old.position_square_m : 800;
  c.random_heading = hasHeading ? old.random_heading : true;
  if (side > 0) {
    c.release_kind = 'paper-square';
    c.half_width_m = side / 2;
  } else {
    c.release_kind = 'around-release';
    c.sigma_north_m = 0;
    c.sigma_east_m = 0;
    c.heading_sigma_deg = 0;
  }
}

/** The page's campaign fields as the core's campaign document (CampaignSpec). */
/**
 * @param {PageCampaign} c
 * @returns {import('../../pkg/web/parafoil_planner.js').CampaignSpec}
 */
export function toCampaign(c) {
  /** @type {import('../../pkg/web/parafoil_planner.js').ReleaseDispersion} */
  const release_dispersion = c.release_kind === 'paper-square'
    ? { kind: 'paper-square', half_width_m: c.half_width_m, random_heading: c.random_heading }
    : { kind: 'around-release', sigma_north_m: c.sigma_north_m, sigma_east_m: c.sigma_east_m, heading_sigma_deg: c.heading_sigma_deg, random_heading: c.random_heading };
  return {
    runs: c.runs, seed: c.seed, release_dispersion,
    mass_sigma: c.mass_sigma, lift_sigma: c.lift_sigma, drag_sigma: c.drag_sigma,
    wind_error_fraction: c.wind_error_fraction, navigation: c.navigation, gust_mps: c.gust_mps,
  };
}

/** A core campaign document (new or old shape) into the page's campaign fields. */
function campaignFromDoc(c, doc) {
  mergeTyped(c, doc);
  const r = doc.release_dispersion;
  if (isObj(r)) {
    if (r.kind === 'paper-square') {
      c.release_kind = 'paper-square';
      c.half_width_m = isNum(r.half_width_m) ? r.half_width_m : 400;
      c.random_heading = typeof r.random_heading === 'boolean' ? r.random_heading : true;
    } else if (r.kind === 'around-release') {
      c.release_kind = 'around-release';
      const sigma = isNum(r.cep_m) ? r.cep_m / 1.1774100225154747 : 50;
      c.sigma_north_m = isNum(r.sigma_north_m) ? r.sigma_north_m : sigma;
      c.sigma_east_m = isNum(r.sigma_east_m) ? r.sigma_east_m : sigma;
      c.heading_sigma_deg = isNum(r.heading_sigma_deg) ? r.heading_sigma_deg : 15;
      c.random_heading = typeof r.random_heading === 'boolean' ? r.random_heading : false;
    } else {
      throw new Error('scenario.campaign.release_dispersion.kind: expected "around-release" or "paper-square"');
    }
  } else {
    applyLegacyRelease(c, doc);
  }
}

/** The scenario document (the JSON the CLI reads and the wasm functions take). */
/**
 * @param {State} state
 * @param {Map<string, CanopySpec>} presetSpecs
 * @returns {Scenario}
 */
export function toScenario(state, presetSpecs) {
  const c = state.canopy;
  let canopy;
  const base = presetSpecs.get(c.preset);
  if (base) {
    const overrides = {};
    for (const [k, v] of Object.entries(c.spec)) if (base[k] !== v) overrides[k] = v;
    canopy = /** @type {Scenario['canopy']} */ ({ preset: c.preset, overrides });
  } else {
    canopy = { ...c.spec };
  }
  const w = state.wind;
  const elevation = state.target.elevation_m;
  let wind;
  if (w.kind === 'sounding') {
    const choice = { ...(w.station !== null ? { station: w.station } : {}), ...(w.time !== null ? { time: w.time } : {}) };
    wind = { kind: 'sounding', text: w.text, pick: w.pick, ...choice, ground_elevation_m: elevation ?? null };
  } else if (w.kind === 'table') wind = { kind: 'table', levels: w.levels.map((l) => ({ ...l })), ground_elevation_m: elevation ?? null };
  else wind = { kind: 'constant', from_deg: w.from_deg, speed_mps: w.speed_mps, ground_elevation_m: elevation ?? null };
  /** @type {Scenario & Record<string, unknown>} */
  const doc = { canopy, wind: /** @type {Scenario['wind']} */ (wind) };
  if (state.wind_speed_cap_mps !== null) {
    doc.wind_speed_cap_mps = state.wind_speed_cap_mps;
    doc.wind_speed_cap_rule = state.wind_speed_cap_rule;
  }
  if (state.target.mode === 'geo' && isNum(state.target.latitude_deg) && isNum(state.target.longitude_deg)) {
    doc.target = { latitude_deg: state.target.latitude_deg, longitude_deg: state.target.longitude_deg, elevation_m: elevation ?? null };
  }
  doc.final_heading_deg = state.final_heading.auto ? null : state.final_heading.deg;
  doc.release = { ...state.release };
  doc.guidance = state.guidance;
  if (PAPER_GUIDANCES.includes(state.guidance)) {
    const base = baseAdditions(state.guidance);
    const changedKeys = ADDITION_KEYS.filter((k) => state.additions[k] !== base[k]);
    if (changedKeys.length) doc.guidance_options = Object.fromEntries(changedKeys.map((k) => [k, state.additions[k]]));
  }
  doc.longitudinal_control = state.longitudinal_control;
  doc.options = { ...state.options };
  doc.errors = { ...state.errors };
  doc.seed = state.seed;
  doc.campaign = toCampaign(state.campaign);
  Object.assign(doc, dropFields(state));
  return doc;
}

/** The scenario's drop-plan fields for the page's drop state (none when the drop plan is off). */
export function dropFields(state) {
  const d = state.drop;
  if (!d.enabled) return {};
  const r = state.release;
  const out = {
    aircraft: { ground_speed_mps: d.ground_speed_mps, heading_deg: r.heading_deg, altitude_agl_m: r.altitude_agl_m },
    run_in: { entry_north_m: d.entry_north_m, entry_east_m: d.entry_east_m, length_m: d.length_m, reserve: d.reserve },
  };
  if (d.deployment !== 'none') out.deployment = { preset: d.deployment };
  return out;
}

/** A scenario document's drop-plan fields into the page's drop state (a loaded file). */
function dropFromDoc(s, doc) {
  const d = s.drop;
  if (doc.aircraft === undefined || doc.aircraft === null) {
    d.enabled = false;
    return;
  }
  const a = doc.aircraft;
  if (!isObj(a)) throw new Error('scenario.aircraft: expected an object');
  if (!isNum(a.ground_speed_mps)) throw new Error('scenario.aircraft.ground_speed_mps: expected a number');
  if (!isNum(a.heading_deg)) throw new Error('scenario.aircraft.heading_deg: expected a number');
  if (!isNum(a.altitude_agl_m)) throw new Error('scenario.aircraft.altitude_agl_m: the page reads the AGL altitude (altitude_msl_m: use the CLI)');
  d.enabled = true;
  d.ground_speed_mps = a.ground_speed_mps;
  s.release.heading_deg = a.heading_deg;
  s.release.altitude_agl_m = a.altitude_agl_m;
  const dep = doc.deployment;
  if (dep === undefined || dep === null) d.deployment = 'none';
  else if (isObj(dep) && DEPLOYMENTS.includes(dep.preset) && (dep.overrides === undefined || (isObj(dep.overrides) && !Object.keys(dep.overrides).length))) d.deployment = dep.preset;
  else throw new Error('scenario.deployment: the page takes a preset without overrides ("static-line" or "drogue-delayed"; other deployments: use the CLI)');
  const r = doc.run_in;
  if (isObj(r)) {
    if (isObj(r.objective) && r.objective.objective !== 'largest-margin') throw new Error('scenario.run_in.objective: the page plans the largest-margin CARP (closest-margin: use the CLI)');
    if (isNum(r.through_north_m) && isNum(r.through_east_m) && isNum(r.half_length_m)) {
      const h = (a.heading_deg * Math.PI) / 180;
      d.entry_north_m = r.through_north_m - r.half_length_m * Math.cos(h);
      d.entry_east_m = r.through_east_m - r.half_length_m * Math.sin(h);
      d.length_m = 2 * r.half_length_m;
    } else {
      mergeTyped(d, r);
    }
    if (isNum(r.reserve)) d.reserve = r.reserve;
  }
  if (isObj(doc.reach_map)) {
    if (Number.isInteger(doc.reach_map.resolution)) d.reach_resolution = doc.reach_map.resolution;
    if (Number.isInteger(doc.reach_map.realisations)) d.reach_realisations = doc.reach_map.realisations;
  }
}

/**
 * A state from a scenario document (a loaded file). Keeps the page-only parts (units, campaign,
 * views) of `current`. Throws an Error naming the path at fault for wrong shapes; values are then
 * validated by the wasm core like any input.
 */
/**
 * @param {any} doc the parsed JSON of a scenario file
 * @param {State} current
 * @param {Map<string, CanopySpec>} presetSpecs
 * @returns {State}
 */
export function fromScenario(doc, current, presetSpecs) {
  if (!isObj(doc)) throw new Error('scenario: expected a JSON object');
  doc = withCurrentFieldNames(doc);
  const s = sanitizeState({ ...current, v: STATE_VERSION }, presetSpecs);
  const known = ['canopy', 'wind', 'wind_speed_cap_mps', 'wind_speed_cap_rule', 'target', 'final_heading_deg', 'release', 'guidance', 'guidance_options', 'longitudinal_control', 'options', 'errors', 'seed', 'campaign', 'aircraft', 'deployment', 'run_in', 'reach_map'];
  for (const k of Object.keys(doc)) if (!known.includes(k)) throw new Error(`scenario.${k}: unknown field`);
  if (doc.canopy !== undefined) {
    if (!isObj(doc.canopy)) throw new Error('scenario.canopy: expected an object');
    if (typeof doc.canopy.preset === 'string') {
      const base = presetSpecs.get(doc.canopy.preset);
      if (!base) throw new Error(`scenario.canopy.preset: unknown preset ${JSON.stringify(doc.canopy.preset.slice(0, 40))}`);
      const overrides = isObj(doc.canopy.overrides) ? doc.canopy.overrides : {};
      for (const k of Object.keys(overrides)) if (!(k in base)) throw new Error(`scenario.canopy.overrides.${k}: unknown canopy field`);
      s.canopy = { preset: doc.canopy.preset, spec: mergeTyped({ ...base }, overrides) };
    } else {
      const base = presetSpecs.get('parafoil-1');
      if (!base) throw new Error('the package has no parafoil-1 preset to start a custom canopy from');
      for (const k of Object.keys(doc.canopy)) if (!(k in base)) throw new Error(`scenario.canopy.${k}: unknown canopy field`);
      s.canopy = { preset: 'custom', spec: mergeTyped({ ...base }, doc.canopy) };
    }
  }
  if (doc.wind !== undefined) {
    const w = doc.wind;
    if (!isObj(w)) throw new Error('scenario.wind: expected an object');
    if (w.kind === 'sounding') {
      if (typeof w.text !== 'string') throw new Error('scenario.wind.text: expected the sounding text');
      const tooLong = soundingSizeError('scenario.wind.text', utf8Bytes(w.text));
      if (tooLong) throw new Error(tooLong);
      s.wind.kind = 'sounding';
      s.wind.text = w.text;
      s.wind.pick = Number.isInteger(w.pick) && w.pick >= 0 ? w.pick : 0;
      for (const [key, max] of /** @type {const} */ ([['station', MAX_STATION_CHARS], ['time', MAX_TIME_CHARS]])) {
        const v = w[key];
        if (v !== undefined && v !== null && sanitizeChoice(v, max) === null) throw new Error(`scenario.wind.${key}: expected printable text of 1 to ${max} characters`);
        s.wind[key] = v === undefined || v === null ? null : sanitizeChoice(v, max);
      }
      if (isNum(w.ground_elevation_m)) s.target.elevation_m = w.ground_elevation_m;
    } else if (w.kind === 'constant') {
      s.wind.kind = 'constant';
      if (isNum(w.ground_elevation_m)) s.target.elevation_m = w.ground_elevation_m;
      if (!isNum(w.from_deg)) throw new Error('scenario.wind.from_deg: expected a number');
      if (!isNum(w.speed_mps)) throw new Error('scenario.wind.speed_mps: expected a number');
      s.wind.from_deg = w.from_deg;
      s.wind.speed_mps = w.speed_mps;
    } else if (w.kind === 'table') {
      s.wind.kind = 'table';
      if (isNum(w.ground_elevation_m)) s.target.elevation_m = w.ground_elevation_m;
      s.wind.levels = sanitizeLevels(w.levels);
      if (!s.wind.levels.length) throw new Error('scenario.wind.levels: expected levels with height_agl_m, from_deg, speed_mps');
    } else {
      throw new Error('scenario.wind.kind: expected "sounding", "constant" or "table"');
    }
  }
  // A document without a cap has none (the core's default), whatever the page had.
  s.wind_speed_cap_mps = isNum(doc.wind_speed_cap_mps) ? doc.wind_speed_cap_mps : null;
  if (doc.wind_speed_cap_rule !== undefined) {
    if (!['clip-flown', 'scale-profile'].includes(doc.wind_speed_cap_rule)) throw new Error('scenario.wind_speed_cap_rule: expected "clip-flown" or "scale-profile"');
    s.wind_speed_cap_rule = doc.wind_speed_cap_rule;
  } else s.wind_speed_cap_rule = 'clip-flown';
  if (doc.target !== undefined && doc.target !== null) {
    if (!isObj(doc.target)) throw new Error('scenario.target: expected an object');
    mergeTyped(s.target, doc.target, new Set(['latitude_deg', 'longitude_deg', 'elevation_m']));
    s.target.mode = 'geo';
  } else if (doc.target === null) s.target.mode = 'local';
  if (doc.final_heading_deg !== undefined) {
    if (doc.final_heading_deg === null) s.final_heading.auto = true;
    else if (isNum(doc.final_heading_deg)) s.final_heading = { auto: false, deg: doc.final_heading_deg };
    else throw new Error('scenario.final_heading_deg: expected a number or null');
  }
  if (doc.release !== undefined) {
    if (!isObj(doc.release)) throw new Error('scenario.release: expected an object');
    const forms = ['latitude_deg', 'longitude_deg', 'bearing_deg', 'distance_m'];
    for (const k of Object.keys(doc.release)) if (!(k in s.release) && !forms.includes(k)) throw new Error(`scenario.release.${k}: unknown field`);
    // The point in any of the core's three forms, kept as north/east; the form typed is shown.
    const t = s.target.mode === 'geo' && isNum(s.target.latitude_deg) && isNum(s.target.longitude_deg) ? { latitude_deg: s.target.latitude_deg, longitude_deg: s.target.longitude_deg } : null;
    const point = resolveReleasePoint(doc.release, t);
    mergeTyped(s.release, doc.release);
    if (point) Object.assign(s.release, point);
    if (isNum(doc.release.latitude_deg)) s.release_form = 'lat-lon';
    else if (isNum(doc.release.bearing_deg)) s.release_form = 'bearing';
  }
  if (doc.guidance !== undefined) {
    if (!GUIDANCES.includes(doc.guidance)) throw new Error('scenario.guidance: expected paper, adaptive, homing or t-approach');
    s.guidance = doc.guidance;
  } else {
    s.guidance = 'adaptive';
  }
  s.additions = baseAdditions(s.guidance);
  if (doc.guidance_options !== undefined) {
    if (!isObj(doc.guidance_options)) throw new Error('scenario.guidance_options: expected an object');
    for (const [k, v] of Object.entries(doc.guidance_options)) {
      if (!ADDITION_KEYS.includes(k)) throw new Error(`scenario.guidance_options.${k}: unknown guidance option`);
      if (typeof v !== 'boolean') throw new Error(`scenario.guidance_options.${k}: expected true or false`);
      s.additions[k] = v;
    }
  }
  if (typeof doc.longitudinal_control === 'boolean') s.longitudinal_control = doc.longitudinal_control;
  if (doc.options !== undefined) mergeTyped(s.options, doc.options);
  if (doc.errors !== undefined) mergeTyped(s.errors, doc.errors);
  if (Number.isInteger(doc.seed) && doc.seed >= 0) s.seed = doc.seed;
  if (isObj(doc.campaign)) campaignFromDoc(s.campaign, doc.campaign);
  dropFromDoc(s, doc);
  return s;
}

// ---- persistence ----------------------------------------------------------------------------

function toBase64Url(bytes) {
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}
function fromBase64Url(s) {
  const b = atob(s.replace(/-/g, '+').replace(/_/g, '/'));
  const out = new Uint8Array(b.length);
  for (let i = 0; i < b.length; i++) out[i] = b.charCodeAt(i);
  return out;
}

async function deflate(text) {
  const stream = new Blob([text]).stream().pipeThrough(new CompressionStream('deflate-raw'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

async function inflate(bytes, limit) {
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate-raw'));
  const reader = stream.getReader();
  const chunks = [];
  let size = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    size += value.length;
    if (size > limit) {
      await reader.cancel();
      throw new Error('the link holds more data than the page accepts');
    }
    chunks.push(value);
  }
  return new TextDecoder().decode(await new Blob(chunks).arrayBuffer());
}

/** The state for sharing: a sounding too big for a link becomes the table of its parsed levels. */
function compactState(state, reportLevels) {
  const s = structuredClone(state);
  if (s.wind.kind === 'sounding' && reportLevels && reportLevels.length) {
    s.wind = { ...s.wind, kind: 'table', text: '', levels: reportLevels };
  } else if (s.wind.kind !== 'sounding') {
    s.wind.text = '';
  }
  return s;
}

export async function encodeHash(state, reportLevels) {
  let s = state.wind.kind === 'sounding' ? state : { ...state, wind: { ...state.wind, text: '' } };
  let hash = HASH_PREFIX + toBase64Url(await deflate(JSON.stringify(s)));
  if (hash.length > MAX_HASH_WRITE) {
    s = compactState(state, reportLevels);
    hash = HASH_PREFIX + toBase64Url(await deflate(JSON.stringify(s)));
  }
  return hash.length <= MAX_HASH_WRITE ? hash : null;
}

export async function decodeHash(hash) {
  if (!hash || !hash.startsWith(HASH_PREFIX)) return null;
  if (hash.length > MAX_HASH_READ) throw new Error('the link is too long');
  const text = await inflate(fromBase64Url(hash.slice(HASH_PREFIX.length)), MAX_HASH_INFLATE);
  return JSON.parse(text);
}

export function saveLocal(state, reportLevels) {
  let text = JSON.stringify(state);
  if (text.length > MAX_STORAGE_CHARS) text = JSON.stringify(compactState(state, reportLevels));
  try {
    localStorage.setItem(STORAGE_KEY, text);
    return true;
  } catch {
    try {
      localStorage.setItem(STORAGE_KEY, JSON.stringify(compactState(state, reportLevels)));
      return true;
    } catch {
      return false;
    }
  }
}

export function loadLocal() {
  try {
    const text = localStorage.getItem(STORAGE_KEY);
    if (!text || text.length > MAX_STORAGE_CHARS * 2) return null;
    return JSON.parse(text);
  } catch {
    return null;
  }
}

/**
 * Remembers `hash` as the link made from the state this browser keeps: a link carries a sounding
 * page's picked sounding only, so on reload the kept state (the whole page) is the better copy.
 * @param {string} hash
 */
export function rememberLink(hash) {
  try {
    localStorage.setItem(LINK_KEY, hash);
  } catch {
    /* storage may be disabled: reloads then read the link */
  }
}

/** The link this browser last made ({@link rememberLink}), or null. */
export function rememberedLink() {
  try {
    return localStorage.getItem(LINK_KEY);
  } catch {
    return null;
  }
}

export function clearLocal() {
  try {
    localStorage.removeItem(LINK_KEY);
    localStorage.removeItem(STORAGE_KEY);
  } catch {
    /* storage may be disabled: nothing to clear */
  }
}

// @ts-check
// The forms: every input bound to a path of the state, validated inline (type, range), converted
// between display units and SI, and able to show an error the core reports for its path.

import { h, $, $input } from './dom.js';
import { toDisplay, fromDisplay, unitLabel } from './units.js';

/** Canopy fields with the core's ranges (src/model/canopy.rs, CanopySpec::build). */
export const CANOPY_FIELDS = [
  { key: 'name', label: 'Name', type: 'text', maxLength: 200 },
  { key: 'glide_ratio', label: 'Glide ratio L/D', min: 0.3, max: 20 },
  { key: 'airspeed_mps', label: 'Airspeed V0', kind: 'speed', min: 0.5, max: 100 },
  { key: 'reference_altitude_m', label: 'V0 reference altitude', kind: 'length', suffix: 'MSL', min: -500, max: 20000 },
  { key: 'max_turn_rate_deg_s', label: 'Max turn rate (°/s)', min: 0.5, max: 180 },
  { key: 'max_bank_rate_deg_s', label: 'Max bank rate (°/s)', min: 0, exclusiveMin: true, max: 360 },
  { key: 'max_brake_rate_per_s', label: 'Max brake rate (1/s)', min: 0, exclusiveMin: true, max: 10 },
  { key: 'bank_time_constant_s', label: 'Bank time constant (s)', min: 0.01, max: 60 },
  { key: 'brake_time_constant_s', label: 'Brake time constant (s)', min: 0.01, max: 60 },
  { key: 'planning_turn_fraction', label: 'Planning turn fraction', min: 0.1, max: 1 },
  { key: 'area_m2', label: 'Area (m²)', min: 0.05, max: 5000 },
  { key: 'mass_kg', label: 'Mass (kg)', min: 0.05, max: 100000 },
  { key: 'trim_brake', label: 'Trim brake (0–1)', min: 0, max: 1 },
  { key: 'min_brake', label: 'Least brake (0–1)', min: 0, max: 1 },
  { key: 'max_brake', label: 'Most brake (0–1)', min: 0, max: 1 },
];

export const OPTION_FIELDS = [
  { key: 'energy_management_margin', label: 'Energy-management margin η', min: 0, max: 1000 },
  { key: 'min_control_energy_margin', label: 'Min-control-energy margin η', min: 0, max: 100 },
  { key: 'replan_threshold_m', label: 'Replan threshold', kind: 'length', min: 0, max: 1e6 },
  { key: 'replan_rate_hz', label: 'Replan rate (Hz)', min: 0.001, max: 100 },
  { key: 'guidance_rate_hz', label: 'Guidance rate (Hz)', min: 0.5, max: 100 },
  { key: 'reference_samples', label: 'Reference samples', min: 20, max: 20000, integer: true },
  { key: 'replan_every_cycle', label: 'Replan every cycle (closed loop)', type: 'checkbox' },
];

/** The paper guidance's additions (README, "Departures from the paper"); all on = adaptive. */
export const ADDITION_FIELDS = [
  { key: 'wind_error_estimate', label: 'Wind-error estimate from GPS velocity, booked ahead', type: 'checkbox' },
  { key: 'periodic_replanning', label: 'Lateral-only: replan every 5 s above one turn’s height', type: 'checkbox' },
  { key: 'final_heading_relaxation', label: 'Give up the final heading instead of homing (η < 0)', type: 'checkbox' },
  { key: 'measured_cross_track_rate', label: 'Cross-track rate from GPS velocity (eq. 101, not 102)', type: 'checkbox' },
  { key: 'short_middle_ccc', label: 'Modified Dubins: short-middle CCC words', type: 'checkbox' },
  { key: 'stay_near_min_energy', label: 'Min-control-energy: winding nearest the target', type: 'checkbox' },
  { key: 'bank_feed_forward', label: 'Bank feed-forward (current density, τσ lead)', type: 'checkbox' },
  { key: 'energy_height', label: 'Plan in energy height, not height', type: 'checkbox' },
  { key: 'eta_at_planning_rate', label: 'η with τ360 at 80 % turn rate (eq. 65: full rate)', type: 'checkbox' },
  { key: 'wind_error_full_horizon', label: 'Wind-error estimate booked over the whole descent (else one turn’s height)', type: 'checkbox' },
  { key: 'wind_error_kalman', label: 'Wind-error Kalman filter with airspeed and angle errors (else a 60 s filter)', type: 'checkbox' },
  { key: 'relaxation_nearest_heading', label: 'Giving up the final heading: the nearest reachable one first', type: 'checkbox' },
  { key: 'wind_error_gate', label: 'Wind-error estimates within 2σ of the filter booked in part only', type: 'checkbox' },
  { key: 'cross_track_rate_gate', label: 'Measured cross-track rate only while the wind-error estimate exceeds 2σ', type: 'checkbox' },
  { key: 'landing_heading_fence', label: 'Land within 80° of the required heading (fence in the last seconds)', type: 'checkbox' },
  { key: 'stay_near_gate', label: 'Stay-near winding only while a wind or airspeed error is found (after 30 s)', type: 'checkbox' },
  { key: 'performance_estimate', label: 'Estimate the canopy\'s sink rate and airspeed in flight and plan with them', type: 'checkbox' },
  { key: 'cross_track_rate_blend', label: 'Cross-track rate and damping blended from the paper\'s to the measured by how significant the wind or airspeed error found is', type: 'checkbox' },
  { key: 'short_dubins_approach', label: 'Just out of reach (η down to −0.2 with brake, −0.05 without): fly the Dubins path onto the final heading and land short, not home', type: 'checkbox' },
  { key: 'late_plan_hold', label: 'Below half a turn\'s height, keep the plan rather than home across the wind', type: 'checkbox' },
  { key: 'landing_flare', label: 'Flare: full brake a few seconds above the ground, timed to end on the target (with brake only)', type: 'checkbox' },
  { key: 'stretched_dubins_fallback', label: 'A little high where no modified Dubins radius or minimum-control-energy path exists: fly the Dubins path stretched onto the height left, not the stale plan', type: 'checkbox' },
  { key: 'landing_fence_radius_budget', label: 'With brake, let the landing heading fence cost up to 3 turn radii (at least 25 m) to keep the landing within 80° of the wind', type: 'checkbox' },
  { key: 'lateral_final_glide', label: 'Without brake, end every plan in 1.5 bank time constants of straight glide, so the canopy lands wings level', type: 'checkbox' },
  { key: 'turn_drift', label: 'Book the drift the plan\'s turns take off eq. 30\'s (a banked canopy sinks faster and drifts less)', type: 'checkbox' },
  { key: 'strong_wind_reserve', label: 'In winds near the airspeed, keep an energy reserve sized to the model error found and spend it as the canopy descends', type: 'checkbox' },
];

export const ERROR_FIELDS = [
  { key: 'navigation', label: 'Navigation errors', type: 'checkbox' },
  { key: 'wind_error_fraction', label: 'Wind error fraction', min: 0, max: 2 },
  { key: 'gust_mps', label: 'Gusts', kind: 'speed', min: 0, max: 30 },
  { key: 'mass_factor', label: 'Mass factor', min: 0.5, max: 2 },
  { key: 'lift_factor', label: 'Lift factor', min: 0.5, max: 2 },
  { key: 'drag_factor', label: 'Drag factor', min: 0.5, max: 2 },
];

export const CAMPAIGN_FIELDS = [
  { key: 'runs', label: 'Runs', min: 1, max: 100000, integer: true },
  { key: 'seed', label: 'Seed', min: 0, max: 2 ** 53 - 1, integer: true },
  { key: 'sigma_north_m', label: 'Release error σ north', kind: 'length', min: 0, max: 50000, release: 'around-release' },
  { key: 'sigma_east_m', label: 'Release error σ east', kind: 'length', min: 0, max: 50000, release: 'around-release' },
  { key: 'heading_sigma_deg', label: 'Heading scatter σ (°)', min: 0, max: 180, release: 'around-release' },
  { key: 'half_width_m', label: 'Paper square half-width', kind: 'length', min: 0, max: 50000, release: 'paper-square' },
  { key: 'mass_sigma', label: 'Mass σ (fraction)', min: 0, max: 0.5 },
  { key: 'lift_sigma', label: 'Lift σ (fraction)', min: 0, max: 0.5 },
  { key: 'drag_sigma', label: 'Drag σ (fraction)', min: 0, max: 0.5 },
  { key: 'wind_error_fraction', label: 'Wind error fraction', min: 0, max: 2 },
  { key: 'gust_mps', label: 'Gusts', kind: 'speed', min: 0, max: 30 },
  { key: 'random_heading', label: 'Random release heading (uniform)', type: 'checkbox' },
  { key: 'navigation', label: 'Navigation errors', type: 'checkbox' },
];

/** Everything bound: { input, spec, get(state), set(state, value) }. */
const bindings = [];
const invalid = new Map(); // input id → message

function getPath(obj, path) {
  return path.split('.').reduce((o, k) => (o == null ? undefined : o[k]), obj);
}
function setPath(obj, path, value) {
  const keys = path.split('.');
  const last = keys.pop();
  const o = keys.reduce((a, k) => a[k], obj);
  o[last] = value;
}

function roundForDisplay(v) {
  if (!Number.isFinite(v)) return '';
  return String(Number(v.toPrecision(10)));
}

/** Builds a labelled field for a spec. `statePath` is where the value lives in the state. */
export function makeField(spec, idPrefix, statePath, errorPath) {
  const id = `${idPrefix}-${spec.key.replace(/_/g, '-')}`;
  const err = h('span', { class: 'err', id: `${id}-err` });
  if (spec.type === 'checkbox') {
    const input = h('input', { type: 'checkbox', id, dataset: { path: errorPath } });
    return { el: h('div', { class: 'field check' }, h('label', {}, input, ' ', spec.label), err), input, spec: { ...spec, statePath } };
  }
  const label = h('label', { htmlFor: id });
  const input =
    spec.type === 'text'
      ? h('input', { type: 'text', id, maxLength: spec.maxLength || 200, autocomplete: 'off', dataset: { path: errorPath } })
      : h('input', { type: 'number', id, step: 'any', inputMode: 'decimal', dataset: { path: errorPath } });
  input.setAttribute('aria-describedby', err.id);
  return { el: h('div', { class: 'field' }, label, input, err), input, label, spec: { ...spec, statePath } };
}

function labelText(spec) {
  if (!spec.kind) return spec.label;
  return `${spec.label} (${unitLabel(spec.kind)}${spec.suffix ? ' ' + spec.suffix : ''})`;
}

/** Checks a typed value against a spec; returns [valueSI, message]. */
export function checkValue(spec, raw) {
  if (spec.type === 'text') return [raw, null];
  const text = raw.trim();
  if (text === '') return spec.optional ? [null, null] : [null, 'required'];
  const display = Number(text);
  if (!Number.isFinite(display)) return [null, 'not a number'];
  const v = spec.kind ? fromDisplay(spec.kind, display) : display;
  if (spec.integer && !Number.isInteger(v)) return [null, 'must be a whole number'];
  const show = (x) => (spec.kind ? `${roundForDisplay(toDisplay(spec.kind, x))} ${unitLabel(spec.kind)}` : String(x));
  if (spec.min !== undefined && (spec.exclusiveMin ? v <= spec.min : v < spec.min - 1e-12)) {
    return [null, spec.exclusiveMin ? `must be more than ${show(spec.min)}` : `must be at least ${show(spec.min)}`];
  }
  if (spec.max !== undefined && v > spec.max + 1e-12) return [null, `must be at most ${show(spec.max)}`];
  return [v, null];
}

/**
 * Binds an input to `statePath` of the state obtained with `getState()`; `onChange(path)` runs after
 * a valid edit. Returns the binding.
 */
export function bind(input, spec, getState, onChange) {
  const b = { input, spec };
  bindings.push(b);
  const event = spec.type === 'checkbox' ? 'change' : 'input';
  input.addEventListener(event, () => {
    const state = getState();
    if (spec.type === 'checkbox') {
      setPath(state, spec.statePath, input.checked);
      clearError(input);
      onChange(spec.statePath);
      return;
    }
    const [value, message] = checkValue(spec, input.value);
    if (message) {
      showError(input, message);
      return;
    }
    clearError(input);
    setPath(state, spec.statePath, value);
    onChange(spec.statePath);
  });
  return b;
}

/** Shows the campaign fields of one release dispersion kind. */
export function showReleaseFields(kind) {
  for (const el of document.querySelectorAll(/** @type {'div'} */ ('#mc-form [data-release]'))) el.hidden = el.dataset.release !== kind;
}

/** Writes every bound input from the state (after a load, a preset change or a unit change). */
export function refreshInputs(state) {
  const kind = /** @type {HTMLSelectElement | null} */ (document.getElementById('mc-release-kind'));
  if (kind) {
    kind.value = state.campaign.release_kind;
    showReleaseFields(state.campaign.release_kind);
  }
  const rule = /** @type {HTMLSelectElement | null} */ (document.getElementById('wind-cap-rule'));
  if (rule) rule.value = state.wind_speed_cap_rule;
  for (const { input, spec, label } of bindings) {
    if (label) label.textContent = labelText(spec);
    const v = getPath(state, spec.statePath);
    if (spec.type === 'checkbox') input.checked = Boolean(v);
    else if (spec.type === 'text') input.value = v ?? '';
    else {
      if (invalid.has(input.id) && document.activeElement === input) continue;
      const converted = spec.kind && toDisplay(spec.kind, 1) !== 1;
      const shown = spec.kind ? toDisplay(spec.kind, v) : v;
      input.value = v === null || v === undefined ? '' : converted ? String(Number(shown.toFixed(2))) : roundForDisplay(shown);
      clearError(input);
    }
  }
  for (const span of document.querySelectorAll(/** @type {'span'} */ ('[data-unit]'))) span.textContent = unitLabel(span.dataset.unit ?? '');
}

export function showError(input, message) {
  input.setAttribute('aria-invalid', 'true');
  // A field folded away (the canopy's details on a phone) is unfolded to show what is wrong.
  const folded = input.closest('details');
  if (folded && !folded.open) folded.open = true;
  const err = document.getElementById(`${input.id}-err`);
  if (err) err.textContent = message;
  invalid.set(input.id, message);
}

export function clearError(input) {
  input.removeAttribute('aria-invalid');
  const err = document.getElementById(`${input.id}-err`);
  if (err) err.textContent = '';
  invalid.delete(input.id);
}

/** Clears the errors the core reported (not the inline ones of fields being typed). */
export function clearCoreErrors() {
  for (const el of document.querySelectorAll('[data-core-error]')) {
    el.removeAttribute('data-core-error');
    clearError(el);
  }
}

/** Labels of fields whose current text is invalid. */
export function invalidFields() {
  return [...invalid.keys()].map((id) => {
    const label = document.querySelector(`label[for="${id}"]`);
    return label ? label.textContent : id;
  });
}

/**
 * Shows a core error (a ParafoilError, or the same fields posted by a worker: `path` such as
 * "canopy.mass_kg", `reason` the message without its location) next to the input whose
 * data-path is its path. Returns true when an input was found.
 */
export function showCoreError(error) {
  if (!error || typeof error.path !== 'string') return false;
  const path = error.path.replace('.overrides.', '.');
  const input = document.querySelector(`[data-path="${CSS.escape(path)}"]`);
  if (!input) return false;
  showError(input, error.reason || error.message);
  input.setAttribute('data-core-error', 'true');
  return true;
}

/** Builds the field groups into their containers and binds them. */
export function buildForms(getState, onChange) {
  const canopyBox = $('canopy-fields');
  for (const spec of CANOPY_FIELDS) {
    const f = makeField(spec, 'canopy', `canopy.spec.${spec.key}`, `canopy.${spec.key}`);
    canopyBox.appendChild(f.el);
    const b = bind(f.input, f.spec, getState, onChange);
    b.label = f.label;
  }
  const optionBox = $('option-fields');
  optionBox.appendChild(h('h4', { class: 'group', text: 'Planner options' }));
  for (const spec of OPTION_FIELDS) {
    const f = makeField(spec, 'opt', `options.${spec.key}`, `options.${spec.key}`);
    optionBox.appendChild(f.el);
    bind(f.input, f.spec, getState, onChange).label = f.label;
  }
  const additionBox = $('addition-fields');
  additionBox.appendChild(h('h4', { class: 'group', text: 'Additions to the paper (all on = adaptive, all off = paper)' }));
  for (const spec of ADDITION_FIELDS) {
    const f = makeField(spec, 'add', `additions.${spec.key}`, `guidance_options.${spec.key}`);
    additionBox.appendChild(f.el);
    bind(f.input, f.spec, getState, onChange);
  }
  const errorBox = $('error-fields');
  errorBox.appendChild(h('h4', { class: 'group', text: 'Simulated errors' }));
  for (const spec of ERROR_FIELDS) {
    const f = makeField(spec, 'err', `errors.${spec.key}`, `errors.${spec.key}`);
    errorBox.appendChild(f.el);
    bind(f.input, f.spec, getState, onChange).label = f.label;
  }
  const seed = makeField({ key: 'seed', label: 'Seed', min: 0, max: 2 ** 53 - 1, integer: true }, 'scenario', 'seed', 'seed');
  errorBox.appendChild(seed.el);
  bind(seed.input, seed.spec, getState, onChange).label = seed.label;

  const mcBox = $('mc-form');
  // Where drops start: around the scenario's release (default) or the paper's protocol.
  const kind = h('select', { id: 'mc-release-kind', dataset: { path: 'campaign.release_dispersion' } },
    h('option', { value: 'around-release', text: 'around the release (release error, heading scatter)' }),
    h('option', { value: 'paper-square', text: "paper protocol: square about the target, wind-fixed" }));
  kind.addEventListener('change', () => {
    const c = getState().campaign;
    c.release_kind = kind.value;
    // The paper's protocol draws the heading at random; around the release it is scattered.
    c.random_heading = kind.value === 'paper-square';
    refreshInputs(getState());
    onChange('campaign.release_kind');
  });
  mcBox.appendChild(h('div', { class: 'field' }, h('label', { htmlFor: 'mc-release-kind', text: 'Drops start' }), kind));
  for (const spec of CAMPAIGN_FIELDS) {
    // Errors name campaign.release_dispersion.<field> for the release fields.
    const errorPath = spec.release ? `campaign.release_dispersion.${spec.key}` : `campaign.${spec.key}`;
    const f = makeField(spec, 'mc', `campaign.${spec.key}`, errorPath);
    if (spec.release) f.el.dataset.release = spec.release;
    mcBox.appendChild(f.el);
    bind(f.input, f.spec, getState, onChange).label = f.label;
  }

  // Fields written in index.html.
  /** @type {[string, object, string][]} */
  const simple = [
    ['wind-from', { key: 'from_deg', min: -360, max: 720 }, 'wind.from_deg'],
    ['wind-speed', { key: 'speed_mps', kind: 'speed', min: 0, max: 150 }, 'wind.speed_mps'],
    ['wind-cap', { key: 'cap', kind: 'speed', min: 0.1, max: 200, optional: true }, 'wind_speed_cap_mps'],
    ['target-lat', { key: 'lat', min: -90, max: 90, optional: true }, 'target.latitude_deg'],
    ['target-lon', { key: 'lon', min: -180, max: 180, optional: true }, 'target.longitude_deg'],
    ['ground-elev', { key: 'elev', kind: 'length', min: -500, max: 9000, optional: true }, 'target.elevation_m'],
    ['final-heading', { key: 'final', min: -360, max: 720 }, 'final_heading.deg'],
    ['release-north', { key: 'north', kind: 'length', min: -200000, max: 200000 }, 'release.north_m'],
    ['release-east', { key: 'east', kind: 'length', min: -200000, max: 200000 }, 'release.east_m'],
    ['release-alt', { key: 'alt', kind: 'length', min: 1, max: 15000 }, 'release.altitude_agl_m'],
    ['release-heading', { key: 'heading', min: -360, max: 720 }, 'release.heading_deg'],
    ['map-half', { key: 'half', kind: 'length', min: 10, max: 1e5, optional: true }, 'map.half_width_m'],
  ];
  for (const [id, spec, path] of simple) {
    const input = $input(id);
    if (input.getAttribute('aria-describedby') === null && document.getElementById(`${id}-err`)) {
      input.setAttribute('aria-describedby', `${id}-err`);
    }
    bind(input, { ...spec, statePath: path }, getState, onChange);
  }
  const finalAuto = $('final-auto');
  bind(finalAuto, { key: 'auto', type: 'checkbox', statePath: 'final_heading.auto' }, getState, onChange);
}

// @ts-check
// The page: state, persistence (localStorage + URL hash), wiring of inputs, views, exports and the
// Monte Carlo panel to the wasm package.

import { h, $, replaceChildren, fmt, markStale, $button, $input, $select, $textarea } from './dom.js';
import { loadPackage } from './pkg.js';
import { Plot } from './plot.js';
import * as units from './units.js';
import { showLength, showSpeed, unitLabel } from './units.js';
import {
  buildForms, refreshInputs, invalidFields, showCoreError, clearCoreErrors, clearError,
} from './inputs.js';
import {
  MAX_TEXT_CHARS, MAX_SCENARIO_FILE_BYTES, adoptPackageDefaults, defaultState, sanitizeState, toScenario, fromScenario, toCampaign,
  encodeHash, decodeHash, saveLocal, loadLocal, clearLocal, baseAdditions,
} from './state.js';
import {
  trackLayers, altitudeLayers, controlLayers, marginLayers, windLayers, releaseMapLayers, windLevels,
} from './views.js';
import { download, landingsCsv, toLatLon, exportActions } from './export.js';
import { MonteCarloPanel } from './mc.js';
import { DropPanel } from './drop.js';
import { renderWindReport } from './report.js';
import { installTestHook } from './testhook.js';

let pp = null;
const presets = new Map();
let state = null;
let report = null; // wind parse report of the current sounding
let usedWind = null; // the winds the planner uses (windUsed: after the cap), what the views draw
let windError = null;
let plan = null;
let flight = null;
let replay = null; // { run } when the flight shown is a Monte Carlo replay
let releaseMap = null;
let plots = {};
let mc = null;
let computeWorker = null; // plan, simulate and release maps, off the page's thread
let mapId = 0;
let shownMapHalf = null;
let computeSeq = 0;
const pendingCompute = new Map();
let resultSeq = 0; // the latest plan/simulate request: older answers are dropped
let drop = null; // the drop plan from the aircraft (run-in, CARP, reach map)
let inputGen = 0; // generation of the inputs: +1 on every edit; results record the one they are for
let mapKey = ''; // the inputs of the release map shown (the scenario without the release point)
let persisting = 0;

const timers = {};
const armed = new Set(); // debounce timers not yet fired (the page is not settled while any is)
function debounce(name, ms, fn) {
  clearTimeout(timers[name]);
  armed.add(name);
  timers[name] = setTimeout(() => {
    armed.delete(name);
    fn();
  }, ms);
}
function disarm(name) {
  clearTimeout(timers[name]);
  armed.delete(name);
}

function status(text, isError = false) {
  const el = $('status');
  el.textContent = text;
  el.classList.toggle('error', isError);
}

function keepStatus(text, isError = false) {
  const el = $('keep-status');
  el.textContent = text;
  el.classList.toggle('error', isError);
}

const describe = (e) => (e && e.message ? e.message : String(e));

// ---- start-up -----------------------------------------------------------------------------------

async function main() {
  try {
    pp = await loadPackage();
    adoptPackageDefaults(pp.scenarioDefaults());
  } catch (e) {
    status(describe(e), true);
    document.body.dataset.ready = 'error';
    return;
  }
  loadPresets();
  state = await restoreState();
  units.setUnits(state.units);
  buildPresetSelect();
  buildForms(() => state, changed);
  makePlots();
  wire();
  mc = new MonteCarloPanel({
    getScenario: scenarioOrThrow,
    getCampaign: () => toCampaign(state.campaign),
    onReplay: showReplay,
  });
  drop = new DropPanel({
    getState: () => state,
    getScenario: scenarioOrThrow,
    changed,
    setRelease,
    runMonteCarlo: () => mc.run(),
    mapHalfWidth,
    geo: geoReference,
    gen: () => inputGen,
    redraw: () => {
      drawTrack();
      drawRelease();
    },
    showCoreError,
  });
  installTestHook({
    plots,
    gen: () => inputGen,
    settled: () => !armed.size && !pendingCompute.size && !persisting && !drop.busy() && !mc.running,
    drop,
  });
  computeWorker = new Worker(new URL('./montecarlo-worker.js', import.meta.url), { type: 'module' });
  computeWorker.onmessage = (e) => computeMessage(e.data);
  computeWorker.onerror = (e) => status(`The planner worker failed: ${e.message || 'unknown error'}`, true);
  refreshAll();
  parseWindNow();
  // The canopy's performance line is there from the start: its arrival with the first plan
  // pushed the wind inputs down under a user's (or a test's) pointer.
  checkCanopy();
  planNow();
  drop.changed('');
  // A scenario restored from this browser gets its link in the address bar too.
  if (!location.hash && loadLocal()) persistSoon();
  $('version').textContent = `Planner ${pp.version()}.`;
  status(`Ready. Planner ${pp.version()}.`);
  document.body.dataset.ready = 'true';
}

function loadPresets() {
  for (const { id, spec } of pp.canopyPresets()) presets.set(id, spec);
}

async function restoreState() {
  let raw = null;
  let from = '';
  if (location.hash) {
    try {
      raw = await decodeHash(location.hash);
      from = 'the link';
    } catch (e) {
      keepStatus(`The link's scenario could not be read (${describe(e)}); using the saved one.`, true);
    }
  }
  if (!raw) {
    raw = loadLocal();
    if (raw) from = 'this browser';
  }
  const s = sanitizeState(raw, presets);
  if (raw && from) keepStatus(`Scenario restored from ${from}.`);
  return s;
}

function buildPresetSelect() {
  const sel = $('canopy-preset');
  replaceChildren(
    sel,
    [...presets.entries()].map(([id, spec]) => h('option', { value: id, text: spec.name ? `${spec.name}` : id })),
    h('option', { value: 'custom', text: 'Custom (every field)' }),
  );
}

function makePlots() {
  plots.track = new Plot($('view-track'), {
    equalAspect: true, zoom: true, scaleBar: 'm', title: 'Ground track (north up)',
    onClick: (pt) => drop.click(plots.track, pt),
  });
  plots.altitude = new Plot($('view-altitude'), { zoom: true, title: 'Altitude' });
  plots.controls = new Plot($('view-controls'), { zoom: true, title: 'Bank and brake' });
  plots.margin = new Plot($('view-margin'), { zoom: true, title: 'Altitude margin η' });
  plots.wind = new Plot($('view-wind'), { zoom: true, title: 'Wind profile' });
  plots.release = new Plot($('view-release'), {
    equalAspect: true,
    zoom: true,
    scaleBar: 'm',
    title: 'Release map (η over release points)',
    onClick: ({ x, y }) => drop.click(plots.release, { x, y }) || setRelease(units.fromDisplay('length', y), units.fromDisplay('length', x)),
  });
}

// ---- wiring -----------------------------------------------------------------------------------

/** The radio buttons of group `name`. @returns {HTMLInputElement[]} */
function radios(name) {
  return [.../** @type {NodeListOf<HTMLInputElement>} */ (document.querySelectorAll(`input[name="${name}"]`))];
}

/** The form control an input or change event came from. @param {Event} e */
const inputOf = (e) => /** @type {HTMLInputElement} */ (e.target);

function wire() {
  const exports = exportActions({
    current: () => ({ plan, flight, release: state.release, geo: geoReference(), name: exportName(), stats: mc?.stats }),
    status: keepStatus,
  });
  for (const r of radios('unit-length')) r.addEventListener('change', () => setUnits({ length: r.value }));
  for (const r of radios('unit-speed')) r.addEventListener('change', () => setUnits({ speed: r.value }));

  $('canopy-preset').addEventListener('change', (e) => {
    const id = inputOf(e).value;
    state.canopy.preset = id;
    if (presets.has(id)) state.canopy.spec = { ...presets.get(id) };
    refreshInputs(state);
    changed('canopy');
  });

  for (const r of radios('wind-kind')) {
    r.addEventListener('change', () => {
      state.wind.kind = r.value;
      showWindPanels();
      parseWindNow();
      changed('wind.kind');
    });
  }
  $('wind-text').addEventListener('input', (e) => {
    const text = inputOf(e).value;
    if (text.length > MAX_TEXT_CHARS) {
      setWindError(`The sounding is longer than ${MAX_TEXT_CHARS} characters.`);
      return;
    }
    state.wind.text = text;
    state.wind.pick = 0;
    debounce('parse', 250, () => {
      parseWindNow();
      changed('wind.text');
    });
  });
  $('wind-file').addEventListener('change', async (e) => {
    const file = inputOf(e).files?.[0];
    if (!file) return;
    if (file.size > MAX_TEXT_CHARS) {
      setWindError(`${file.name}: larger than ${MAX_TEXT_CHARS} bytes.`);
      return;
    }
    const text = await file.text();
    $textarea('wind-text').value = text;
    state.wind.text = text;
    state.wind.pick = 0;
    state.wind.kind = 'sounding';
    refreshRadios();
    showWindPanels();
    parseWindNow();
    changed('wind.text');
  });
  $('wind-pick').addEventListener('change', (e) => {
    state.wind.pick = Number(inputOf(e).value) || 0;
    parseWindNow();
    changed('wind.pick');
  });
  $('wind-table-text').addEventListener('input', (e) => {
    const levels = parseTable(inputOf(e).value);
    if (levels) {
      state.wind.levels = levels;
      if (!levels.length) setWindError('Table: enter at least one level (height m AGL, from °, speed m/s).');
      changed('wind.levels');
    }
  });

  for (const r of radios('target-mode')) {
    r.addEventListener('change', () => {
      state.target.mode = r.value;
      showTargetFields();
      changed('target.mode');
    });
  }
  for (const r of radios('control-mode')) {
    r.addEventListener('change', () => {
      state.longitudinal_control = r.value === 'both';
      changed('longitudinal_control');
    });
  }
  $('guidance').addEventListener('change', (e) => {
    state.guidance = inputOf(e).value;
    // Paper and adaptive differ only in their additions: choosing one sets them all.
    state.additions = baseAdditions(state.guidance);
    refreshInputs(state);
    changed('guidance');
  });
  $('wind-cap-rule').addEventListener('change', (e) => {
    state.wind_speed_cap_rule = inputOf(e).value;
    changed('wind_speed_cap_rule');
  });

  $('btn-plan').addEventListener('click', () => planNow(true));
  $('btn-simulate').addEventListener('click', () => simulateNow());
  $('scenario-form').addEventListener('submit', (e) => e.preventDefault());

  $('track-wind-fixed').addEventListener('change', (e) => {
    state.view.windFixed = inputOf(e).checked;
    drawTrack();
    persistSoon();
  });
  $('altitude-axis').addEventListener('change', (e) => {
    state.view.altitudeAxis = inputOf(e).value;
    drawAltitude();
    persistSoon();
  });
  $('wind-view').addEventListener('change', (e) => {
    state.view.windView = inputOf(e).value;
    drawWind();
    persistSoon();
  });
  for (const b of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll('[data-zoom]'))) {
    b.addEventListener('click', () => {
      const z = b.dataset.zoom;
      if (z === 'in') plots.track.zoom(1.25);
      else if (z === 'out') plots.track.zoom(0.8);
      else plots.track.resetView();
    });
  }
  for (const b of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll('[data-png]'))) {
    b.addEventListener('click', () => exports.png(b.dataset.png));
  }
  $('map-res').addEventListener('change', (e) => {
    state.map.resolution = Number(inputOf(e).value);
    persistSoon();
    computeMap();
  });
  $('btn-map').addEventListener('click', () => computeMap(true));

  $('btn-save-scenario').addEventListener('click', saveScenarioFile);
  $('file-load-scenario').addEventListener('change', loadScenarioFile);
  $('btn-copy-link').addEventListener('click', copyLink);
  $('btn-reset').addEventListener('click', resetAll);
  $('btn-export-geojson').addEventListener('click', () => exports.geo('geojson'));
  $('btn-export-kml').addEventListener('click', () => exports.geo('kml'));
  $('btn-export-csv').addEventListener('click', exports.csv);
  $('btn-export-png').addEventListener('click', exports.allPng);
  $('btn-mc-csv').addEventListener('click', () => {
    if (mc.stats) download(new Blob([landingsCsv(mc.stats)], { type: 'text/csv' }), 'parafoil-landings.csv');
  });
  window.addEventListener('hashchange', async () => {
    if (!location.hash || location.hash === lastHash) return;
    try {
      const raw = await decodeHash(location.hash);
      if (raw) {
        state = sanitizeState(raw, presets);
        units.setUnits(state.units);
        markScenarioStale();
        newInputs();
        refreshAll();
        parseWindNow();
        planNow();
      }
    } catch (e) {
      keepStatus(`The link's scenario could not be read: ${describe(e)}`, true);
    }
  });
}

function setUnits(u) {
  state.units = { ...state.units, ...u };
  units.setUnits(state.units);
  refreshInputs(state);
  plots.track.opts.scaleBar = unitLabel('length');
  plots.release.opts.scaleBar = unitLabel('length');
  drawAll();
  renderSummaries();
  renderReport();
  renderReleaseGeo();
  checkCanopy();
  mc.draw();
  mc.table();
  drop.unitsChanged();
  persistSoon();
}

function refreshRadios() {
  for (const r of radios('unit-length')) r.checked = r.value === state.units.length;
  for (const r of radios('unit-speed')) r.checked = r.value === state.units.speed;
  for (const r of radios('wind-kind')) r.checked = r.value === state.wind.kind;
  for (const r of radios('target-mode')) r.checked = r.value === state.target.mode;
  for (const r of radios('control-mode')) r.checked = (r.value === 'both') === state.longitudinal_control;
}

function refreshAll() {
  refreshRadios();
  $select('canopy-preset').value = presets.has(state.canopy.preset) ? state.canopy.preset : 'custom';
  $select('guidance').value = state.guidance;
  $textarea('wind-text').value = state.wind.text;
  $textarea('wind-table-text').value = state.wind.levels.map((l) => `${l.height_agl_m} ${l.from_deg} ${l.speed_ms}`).join('\n');
  $input('track-wind-fixed').checked = state.view.windFixed;
  $select('altitude-axis').value = state.view.altitudeAxis;
  $select('wind-view').value = state.view.windView;
  $select('map-res').value = String(state.map.resolution);
  if ($select('map-res').value !== String(state.map.resolution)) $select('map-res').value = '41';
  refreshInputs(state);
  showWindPanels();
  showTargetFields();
  drop?.refresh();
  plots.track.opts.scaleBar = unitLabel('length');
  plots.release.opts.scaleBar = unitLabel('length');
}

function showWindPanels() {
  $('wind-sounding').hidden = state.wind.kind !== 'sounding';
  $('wind-constant').hidden = state.wind.kind !== 'constant';
  $('wind-table').hidden = state.wind.kind !== 'table';
}

function showTargetFields() {
  for (const el of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll('.field.geo'))) el.hidden = state.target.mode !== 'geo';
  syncFinalHeading();
  renderReleaseGeo();
}

/** With "into the surface wind" ticked, the disabled field shows the heading the planner chose. */
function syncFinalHeading() {
  const input = $input('final-heading');
  input.disabled = state.final_heading.auto;
  if (state.final_heading.auto) {
    const p = flight?.initial_plan || plan;
    // Without a plan (an input to fix) the last heading stays shown.
    if (p && Number.isFinite(p.final_heading_deg)) input.value = String(Math.round(p.final_heading_deg));
  }
}

function renderReleaseGeo() {
  const t = state.target;
  const el = $('release-geo');
  if (t.mode === 'geo' && Number.isFinite(t.latitude_deg) && Number.isFinite(t.longitude_deg)) {
    const [lat, lon] = toLatLon(state.release.north_m, state.release.east_m, t.latitude_deg, t.longitude_deg);
    const ground = groundElevation();
    const msl = Number.isFinite(ground)
      ? ` (${showLength(ground + state.release.altitude_agl_m)} MSL)`
      : ' (ground elevation not set: exports take it as 0 MSL)';
    el.textContent = `Release at ${lat.toFixed(5)}°, ${lon.toFixed(5)}°, ${showLength(state.release.altitude_agl_m)} AGL${msl}.`;
  } else {
    el.textContent = `Release ${showLength(state.release.altitude_agl_m)} AGL, local frame (target at the origin, north/east).`;
  }
}

function groundElevation() {
  if (Number.isFinite(state.target.elevation_m)) return state.target.elevation_m;
  if (state.wind.kind === 'sounding' && report && Number.isFinite(report.ground_elevation_m)) return report.ground_elevation_m;
  return null;
}

/**
 * Marks the results shown for the scenario as it was (plan, flight, release map, Monte Carlo)
 * out of date after an edit of `path` (none: everything). The release map is η over release
 * points at the release altitude and heading: moving the release point leaves it current.
 */
function markScenarioStale(path = '') {
  if (plan || flight) {
    markStale('panel-track', true);
    markStale('results', true);
  }
  const movesRelease = path === 'release' || path === 'release.north_m' || path === 'release.east_m';
  if (releaseMap && !movesRelease) markStale('panel-release', true);
  if (mc?.stats) markStale('panel-mc', true);
}

/** A whole new set of inputs (a loaded file or link, a reset): a new generation, the drop plan redone. */
function newInputs() {
  inputGen++;
  document.body.dataset.inputGen = String(inputGen);
  queueMicrotask(() => drop.changed(''));
}

/** After every valid edit of a scenario input. */
function changed(path) {
  inputGen++;
  document.body.dataset.inputGen = String(inputGen);
  persistSoon();
  drop.changed(path);
  if (path.startsWith('map')) {
    if (releaseMap) markStale('panel-release', true);
    debounce('map', 300, computeMap);
  }
  if (path.startsWith('campaign')) {
    if (mc?.stats) markStale('panel-mc', true);
    return;
  }
  if (path.startsWith('map')) return;
  markScenarioStale(path);
  clearCoreErrors();
  if (path === 'final_heading.auto') {
    // Unticking starts from the heading the planner chose (into the surface wind).
    const p = flight?.initial_plan || plan;
    if (!state.final_heading.auto && p && Number.isFinite(p.final_heading_deg)) {
      state.final_heading.deg = Math.round(p.final_heading_deg);
      refreshInputs(state);
    }
    syncFinalHeading();
  }
  if (releaseMap && !path.startsWith('release.north') && !path.startsWith('release.east') && path !== 'release') {
    $('map-status').textContent = 'The scenario changed: the map follows once the plan is made.';
  }
  if (path.startsWith('canopy')) checkCanopy();
  if (state.wind.kind === 'sounding' && (path === 'target.elevation_m')) parseWindNow();
  renderReleaseGeo();
  if (path.startsWith('wind') || path === 'target.elevation_m' || path === 'release.altitude_agl_m') {
    refreshUsedWind();
    drawWind();
  }
  debounce('plan', 250, () => planNow());
}

function checkCanopy() {
  const el = $('canopy-performance');
  try {
    const p = pp.glidePerformance(state.canopy.spec);
    el.textContent = `Glide angle ${p.glide_angle_deg.toFixed(1)}°, sink rate ${showSpeed(p.sink_rate_ms, 2)}, R_min ${showLength(p.min_turn_radius_m, 1)}, planning radius ${showLength(p.planning_turn_radius_m, 1)}, ${showLength(p.altitude_per_turn_m)} per full turn.`;
    return true;
  } catch (e) {
    if (!showCoreError(e)) el.textContent = describe(e);
    else el.textContent = '';
    return false;
  }
}

// ---- wind ---------------------------------------------------------------------------------------

function setWindError(message) {
  windError = message;
  $('wind-error').textContent = message || '';
  const ta = $('wind-text');
  if (message) ta.setAttribute('aria-invalid', 'true');
  else ta.removeAttribute('aria-invalid');
}

function parseWindNow() {
  report = null;
  setWindError(null);
  if (state.wind.kind === 'table') {
    parseTable($textarea('wind-table-text').value);
    if (!state.wind.levels.length && !windError) setWindError('Table: enter at least one level (height m AGL, from °, speed m/s).');
  }
  if (state.wind.kind === 'sounding') {
    if (!state.wind.text.trim()) {
      setWindError('Paste a sounding or open a file (or choose a constant wind).');
    } else {
      try {
        const elev = state.target.elevation_m;
        report = pp.parseWind(state.wind.text, state.wind.pick, Number.isFinite(elev) ? elev : undefined);
      } catch (e) {
        setWindError(`Sounding: ${describe(e)}`);
      }
    }
  }
  renderReport();
  refreshUsedWind();
  drawWind();
  renderReleaseGeo();
  // What was parsed, for tests and assistive tools: the text length and the outcome.
  $('wind-fieldset').dataset.parsed = `${state.wind.kind}:${state.wind.text.length}:${report ? 'ok' : 'error'}`;
}

/**
 * The winds the planner uses (the core's windUsed: the input after the scenario's wind speed cap)
 * for the wind views, and the notice saying what the cap changed. Without a valid scenario the
 * views fall back to the winds as given and the notice is hidden.
 */
function refreshUsedWind() {
  usedWind = null;
  try {
    if (!(state.wind.kind !== 'constant' && windError)) usedWind = pp.windUsed(toScenario(state, presets));
  } catch {
    usedWind = null; // the plan reports the error next to its input
  }
  const notice = $('wind-notice');
  const a = usedWind?.adjustment;
  notice.hidden = !a;
  notice.textContent = a ? `${a.notice} Every view, plan, simulation, release map and Monte Carlo uses these winds.` : '';
  const fs = $('wind-fieldset');
  if (a) {
    fs.dataset.windAdjusted = a.rule;
    fs.dataset.windAdjustedLevels = String(a.levels.length);
  } else {
    delete fs.dataset.windAdjusted;
    delete fs.dataset.windAdjustedLevels;
  }
}

function parseTable(text) {
  const levels = [];
  const lines = text.split('\n');
  for (let i = 0; i < lines.length; i++) {
    const line = lines[i].trim();
    if (!line || line.startsWith('#')) continue;
    const parts = line.split(/[\s,;]+/).map(Number);
    if (parts.length !== 3 || parts.some((v) => !Number.isFinite(v))) {
      setWindError(`Table line ${i + 1}: expected height (m AGL), from (°), speed (m/s)`);
      $('wind-table-text').setAttribute('aria-invalid', 'true');
      return null;
    }
    levels.push({ height_agl_m: parts[0], from_deg: parts[1], speed_ms: parts[2] });
  }
  if (levels.length > 5000) {
    setWindError('Table: at most 5000 levels');
    return null;
  }
  setWindError(null);
  $('wind-table-text').removeAttribute('aria-invalid');
  return levels;
}

function renderReport() {
  renderWindReport(report, state.wind.pick);
}

// ---- plan and simulate ------------------------------------------------------------------------

/** The scenario document, or an Error saying which inputs to fix. */
function scenarioOrThrow() {
  const bad = invalidFields();
  if (bad.length) throw new Error(`Fix the highlighted fields first: ${bad.join(', ')}.`);
  if (state.wind.kind !== 'constant' && windError) throw new Error(windError);
  return toScenario(state, presets);
}

/** A core error: next to the input it names (when there is one) and in the run status. */
function runError(e) {
  const message = describe(e);
  showCoreError(e);
  $('run-error').textContent = message;
}

/** Sends a request to the compute worker; resolves with its answer, rejects with its error. */
function compute(type, payload) {
  const id = ++computeSeq;
  return new Promise((resolve, reject) => {
    pendingCompute.set(id, { resolve, reject });
    computeWorker.postMessage({ type, id, ...payload });
  });
}

function computeMessage(msg) {
  if (msg.type === 'ready') return;
  if (msg.id === null) {
    status(msg.message, true);
    return;
  }
  const p = pendingCompute.get(msg.id);
  if (!p) return;
  pendingCompute.delete(msg.id);
  // The worker posts a ParafoilError's fields (code, path, reason) beside its message.
  if (msg.type === 'error') p.reject(Object.assign(new Error(msg.message), msg.error || {}));
  else p.resolve(msg);
}

async function planNow(userAsked = false) {
  disarm('plan');
  const seq = ++resultSeq;
  const gen = inputGen;
  $('run-error').textContent = '';
  clearCoreErrors();
  let scenario;
  try {
    scenario = scenarioOrThrow();
  } catch (e) {
    plan = null;
    flight = null;
    if (userAsked || !windError) $('run-error').textContent = describe(e);
    showResults();
    return false;
  }
  $('panel-track').dataset.busy = 'plan';
  try {
    const answer = await compute('plan', { scenario });
    if (seq !== resultSeq) return false;
    plan = answer.plan;
    flight = null;
    replay = null;
    checkCanopy();
    $('panel-track').dataset.gen = String(gen);
    // The release map is cheap (41 × 41 in milliseconds): keep it in step with the scenario
    // (recomputed only when an input it depends on changed, not after every plan).
    computeMap();
  } catch (e) {
    if (seq !== resultSeq) return false;
    plan = null;
    flight = null;
    runError(e);
  }
  showResults();
  return Boolean(plan);
}

function showResults() {
  delete $('panel-track').dataset.busy;
  markStale('panel-track', false);
  markStale('results', false);
  renderSummaries();
  drawAll();
  markFlight();
  $('panel-track').dataset.plan = plan ? plan.kind : '';
  const p = flight?.initial_plan || plan;
  $('panel-track').dataset.surfaceWindMs = p ? String(p.surface_wind_ms) : '';
}

async function simulateNow() {
  disarm('plan');
  const seq = ++resultSeq;
  $('run-error').textContent = '';
  let scenario;
  try {
    scenario = scenarioOrThrow();
  } catch (e) {
    $('run-error').textContent = describe(e);
    return;
  }
  status('Simulating…');
  $('panel-track').dataset.busy = 'simulate';
  try {
    const answer = await compute('simulate', { scenario });
    if (seq !== resultSeq) return;
    flight = answer.flight;
    // Baseline guidance flies without a plan: the plan view then shows the paper planner's for
    // comparison (the one the Plan button makes).
    plan = flight.initial_plan || plan;
    replay = null;
    status(`Simulated in ${(answer.elapsed_ms / 1000).toFixed(2)} s.`);
  } catch (e) {
    if (seq !== resultSeq) return;
    flight = null;
    status('The simulation stopped on an error.', true);
    runError(e);
  }
  showResults();
}

/** Facts about the shown flight as data attributes (read by the end-to-end tests). */
function markFlight() {
  const panel = $('panel-track');
  panel.dataset.flight = flight ? 'true' : 'false';
  if (flight) {
    panel.dataset.missM = String(flight.miss_m);
    panel.dataset.landingNorthM = String(flight.landing_north_m);
    panel.dataset.landingEastM = String(flight.landing_east_m);
    panel.dataset.replay = replay ? String(replay.run) : '';
  } else {
    for (const k of ['missM', 'landingNorthM', 'landingEastM', 'replay']) delete panel.dataset[k];
  }
}

async function showReplay(scenario, run) {
  const seq = ++resultSeq;
  status(`Simulating Monte Carlo run ${run + 1}…`);
  try {
    const answer = await compute('simulate', { scenario });
    if (seq !== resultSeq) return;
    flight = answer.flight;
    plan = flight.initial_plan || plan;
    replay = { run, release: scenario.release };
    status(`Showing Monte Carlo run ${run + 1}. Plan or simulate to return to the scenario.`);
  } catch (e) {
    if (seq !== resultSeq) return;
    $('mc-error').textContent = `Run ${run + 1}: ${describe(e)}`;
    status('');
    return;
  }
  showResults();
}

function summaryRows(el, rows) {
  replaceChildren(el, rows.filter(Boolean).map(([k, v]) => [h('dt', { text: k }), h('dd', { text: v })]));
}

function renderSummaries() {
  const p = flight?.initial_plan || plan;
  if (p) {
    summaryRows($('plan-summary'), [
      ['Plan', `${p.kind.replace(/-/g, ' ')}${p.reachable === false ? ' (target out of reach)' : ''}`],
      ['Altitude margin η', fmt(p.altitude_margin, 2)],
      p.word ? ['Dubins path', p.word] : null,
      ['Altitude to lose τ_f', showLength(p.tau_f_m)],
      ['Shortest path needs τ_min', showLength(p.tau_min_m)],
      ['One turn costs τ_360', showLength(p.tau_360_m)],
      ['Final heading', `${fmt(p.final_heading_deg, 0)}° true${state.final_heading.auto ? ' (into the surface wind)' : ''}`],
      ['Surface wind', `from ${fmt(p.surface_wind_from_deg, 0)}° at ${showSpeed(p.surface_wind_ms)}${p.wind_adjustment ? ' (after the wind speed cap)' : ''}`],
      p.wind_adjustment ? ['Winds changed', p.wind_adjustment.notice] : null,
      ['R_min / planning radius', `${showLength(p.min_turn_radius_m, 1)} / ${showLength(p.planning_turn_radius_m, 1)}`],
    ]);
  } else replaceChildren($('plan-summary'));
  if (flight) {
    summaryRows($('flight-summary'), [
      replay ? ['Showing', `Monte Carlo run ${replay.run + 1}`] : null,
      ['Miss distance', showLength(flight.miss_m, 1)],
      ['Landing', `${showLength(flight.landing_north_m, 1)} north, ${showLength(flight.landing_east_m, 1)} east`],
      ['Heading error', `${fmt(flight.heading_error_deg, 1)}° (flown ${fmt(flight.final_heading_deg, 0)}°, required ${fmt(flight.required_heading_deg, 0)}°)`],
      ['Touchdown', `${showSpeed(flight.touchdown_horizontal_ms)} horizontal, ${showSpeed(flight.touchdown_vertical_ms)} vertical`],
      ['Flight time', `${fmt(flight.flight_time_s, 1)} s`],
    ]);
  } else replaceChildren($('flight-summary'));
  syncFinalHeading();
}

// ---- views --------------------------------------------------------------------------------------

function levels() {
  return windLevels(state, report, usedWind);
}

function drawTrack() {
  const layers = trackLayers({ state, plan, flight, levels: levels(), windFixed: state.view.windFixed });
  // The run-in is drawn in the ground frame only (the wind-fixed frame moves with the air).
  if (!state.view.windFixed) layers.push(...drop.layers());
  describePlot('view-track', 'Ground track: planned and flown paths, top-down, north up. Drag or arrow keys pan, wheel or plus/minus zoom, 0 resets.');
  const u = unitLabel('length');
  const frame = state.view.windFixed ? 'wind-fixed frame, coincides with the ground at touchdown' : 'ground frame';
  plots.track.set(layers, {
    xLabel: `east of target (${u}) · ${frame}`,
    yLabel: `north of target (${u})`,
    title: state.view.windFixed ? 'Air-relative path (wind-fixed frame)' : 'Ground track (north up)',
    empty: 'Plan to see the ground track',
    keepView: false,
  });
}

function drawAltitude() {
  const v = altitudeLayers({ plan, flight, axis: state.view.altitudeAxis });
  plots.altitude.set(v.layers, { xLabel: v.xLabel, yLabel: v.yLabel, empty: 'Plan or simulate to see the altitude', include: [[0, 0]] });
}

function drawControls() {
  const v = controlLayers({ flight });
  plots.controls.set(v.layers, { xLabel: v.xLabel, yLabel: v.yLabel, empty: 'Simulate to see the commands' });
}

function drawMargin() {
  const v = marginLayers({ flight, plan, state });
  plots.margin.set(v.layers, { xLabel: v.xLabel, yLabel: v.yLabel, empty: 'Simulate to see η over the flight' });
}

function drawWind() {
  if (!plots.wind) return;
  const lv = levels();
  // What the view draws, for the end-to-end tests: the surface speed and the fastest level.
  const panel = $('panel-wind');
  panel.dataset.surfaceSpeedMs = lv.length ? String(lv[0].speed) : '';
  panel.dataset.maxSpeedMs = lv.length ? String(Math.max(...lv.map((l) => l.speed))) : '';
  const v = windLayers({ levels: lv, mode: state.view.windView, state, groundMsl: groundElevation() });
  plots.wind.opts.equalAspect = Boolean(v.equal);
  plots.wind.set(v.layers, { title: v.title, xLabel: v.xLabel, yLabel: v.yLabel, bounds: v.bounds, include: v.include, empty: 'No wind profile (the sounding did not parse)' });
}

function drawRelease() {
  const v = releaseMapLayers({ map: releaseMap, state, plan });
  v.layers.push(...drop.layers({ contours: true }));
  describePlot('view-release', 'Release map: altitude margin η over release points (red infeasible, green feasible, black line η = 0), the target and the release point; click to set the release point.');
  const u = unitLabel('length');
  plots.release.set(v.layers, { xLabel: `release east of target (${u})`, yLabel: `release north of target (${u})`, keepView: true });
}

/** A canvas's text alternative: what it always shows, plus the drop plan drawn on it. */
function describePlot(id, base) {
  $(id).setAttribute('aria-label', [base, drop.description()].filter(Boolean).join(' '));
}

function drawAll() {
  if (!plots.track) return;
  drawTrack();
  drawAltitude();
  drawControls();
  drawMargin();
  drawWind();
  drawRelease();
}

function setRelease(north, east, how = '') {
  if (!Number.isFinite(north) || !Number.isFinite(east)) return;
  state.release.north_m = Math.round(north);
  state.release.east_m = Math.round(east);
  for (const id of ['release-north', 'release-east']) clearError($(id));
  refreshInputs(state);
  $('map-status').textContent = `Release point set${how ? ` ${how}` : ''}: ${showLength(state.release.north_m)} north, ${showLength(state.release.east_m)} east.`;
  changed('release');
  drawRelease();
}

/**
 * The map's half-width: the user's, or (blank) one that holds every reachable release point —
 * still-air glide range plus the drift of the strongest wind over the descent, with a margin.
 */
function mapHalfWidth() {
  if (Number.isFinite(state.map.half_width_m)) return state.map.half_width_m;
  const spec = state.canopy.spec;
  const alt = state.release.altitude_agl_m;
  const sink = spec.airspeed_ms / Math.sqrt(1 + spec.glide_ratio ** 2);
  const wind = Math.max(0, ...levels().filter((l) => l.h <= alt * 1.2).map((l) => l.speed));
  const reach = alt * spec.glide_ratio + (wind * alt) / sink;
  return Math.max(200, Math.ceil((reach * 1.08) / 100) * 100);
}

async function computeMap(force = false) {
  let scenario;
  try {
    scenario = scenarioOrThrow();
  } catch (e) {
    $('map-status').textContent = describe(e);
    return;
  }
  const gen = inputGen;
  const params = { half_width_m: mapHalfWidth(), resolution: state.map.resolution };
  // η over release points depends on neither the release point, the campaign nor the run-in.
  const key = JSON.stringify({ ...scenario, release: { ...scenario.release, north_m: 0, east_m: 0 }, campaign: null, run_in: null, params });
  if (!force && releaseMap && key === mapKey) {
    markStale('panel-release', false);
    $('panel-release').dataset.gen = String(gen);
    return;
  }
  const id = ++mapId;
  $button('btn-map').disabled = true;
  $('map-status').textContent = `Computing ${state.map.resolution} × ${state.map.resolution} release points…`;
  try {
    const answer = await compute('map', { scenario, params });
    if (id !== mapId) return;
    releaseMap = answer.map;
    mapKey = key;
    $('panel-release').dataset.gen = String(gen);
    markStale('panel-release', false);
    const feasible = Array.from(releaseMap.eta).filter((v) => v >= 0).length;
    $('map-status').textContent = `${feasible} of ${releaseMap.eta.length} release points feasible (η ≥ 0), computed in ${(answer.elapsed_ms / 1000).toFixed(2)} s. Click the map to move the release point.`;
    $('panel-release').dataset.map = 'true';
    if (releaseMap.half_width_m !== shownMapHalf) plots.release.window = null;
    shownMapHalf = releaseMap.half_width_m;
    drawRelease();
  } catch (e) {
    if (id === mapId) $('map-status').textContent = `Release map: ${describe(e)}`;
  } finally {
    if (id === mapId) $button('btn-map').disabled = false;
  }
}

// ---- keeping work ------------------------------------------------------------------------------

let lastHash = '';
function persistSoon() {
  debounce('persist', 300, persistNow);
}

function compactLevels() {
  return (report?.levels || [])
    .filter((l) => Number.isFinite(l.height_agl_m) && Number.isFinite(l.from_deg) && Number.isFinite(l.speed_ms))
    .map((l) => ({ height_agl_m: l.height_agl_m, from_deg: l.from_deg, speed_ms: l.speed_ms }));
}

async function persistNow() {
  persisting++;
  try {
    await persistOnce();
  } finally {
    persisting--;
  }
}

async function persistOnce() {
  const levelsNow = compactLevels();
  if (!saveLocal(state, levelsNow)) keepStatus('This browser did not let the page save the scenario.', true);
  try {
    const hash = await encodeHash(state, levelsNow);
    if (hash) {
      lastHash = hash;
      history.replaceState(null, '', hash);
    }
  } catch (e) {
    keepStatus(`The link could not be updated: ${describe(e)}`, true);
  }
}

function saveScenarioFile() {
  try {
    const doc = toScenario(state, presets);
    download(new Blob([JSON.stringify(doc, null, 2) + '\n'], { type: 'application/json' }), 'parafoil-scenario.json');
    keepStatus('Scenario saved as parafoil-scenario.json.');
  } catch (e) {
    keepStatus(describe(e), true);
  }
}

async function loadScenarioFile(e) {
  const input = inputOf(e);
  const file = input.files?.[0];
  input.value = '';
  if (!file) return;
  if (file.size > MAX_SCENARIO_FILE_BYTES) {
    keepStatus(`${file.name}: larger than ${MAX_SCENARIO_FILE_BYTES} bytes.`, true);
    return;
  }
  try {
    const doc = JSON.parse(await file.text());
    state = fromScenario(doc, state, presets);
    markScenarioStale();
    newInputs();
    units.setUnits(state.units);
    refreshAll();
    parseWindNow();
    checkCanopy();
    planNow();
    persistSoon();
    keepStatus(`Loaded ${file.name}.`);
  } catch (err) {
    keepStatus(`${file.name}: ${describe(err)}`, true);
  }
}

async function copyLink() {
  await persistNow();
  try {
    await navigator.clipboard.writeText(location.href);
    keepStatus('Link copied: it restores this scenario.');
  } catch {
    keepStatus('The address bar holds the link to this scenario (the clipboard was not available).');
  }
}

function resetAll() {
  clearLocal();
  state = defaultState(presets.get('parafoil-1'));
  units.setUnits(state.units);
  markScenarioStale();
  newInputs();
  releaseMap = null;
  refreshAll();
  parseWindNow();
  planNow();
  persistSoon();
  keepStatus('Scenario reset to the defaults.');
}

function geoReference() {
  const t = state.target;
  if (t.mode !== 'geo' || !Number.isFinite(t.latitude_deg) || !Number.isFinite(t.longitude_deg)) return null;
  return { latitude_deg: t.latitude_deg, longitude_deg: t.longitude_deg, elevation_m: groundElevation() ?? 0 };
}

function exportName() {
  const station = report?.station?.identifier || report?.station?.name || '';
  return [state.canopy.spec.name, station].filter(Boolean).join(' · ') || 'parafoil drop';
}

main().catch((e) => {
  status(`The page failed to start: ${describe(e)}`, true);
  document.body.dataset.ready = 'error';
});

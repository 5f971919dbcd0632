// @ts-check
// The drop plan from the aircraft (issue 13): the run-in panel (entry point, true heading, ground
// speed, altitude AGL, track length, reserve, deployment), the CARP and release windows from the
// package's `carp`, the probability-of-reach map from its chunked `ReachMap` (in a worker, with
// progress), their layers on the ground track and the release map (run-in, window segments, CARP,
// 50/90/99 % contours told apart by dash pattern and label), the text list, click-to-release on
// the track and "Monte Carlo from the CARP". Everything physical comes from the package; the page
// only draws, lists and projects a click onto the drawn line.

import { h, $, replaceChildren, fmt, markStale, $button, $progress, $input, $select } from './dom.js';
import { makeField, bind, checkValue, showError, clearError } from './inputs.js';
import { factor, toDisplay, fromDisplay, showLength, showSpeed, unitLabel } from './units.js';
import { toLatLon, fromLatLon, formatLatLon } from './geo.js';

/** Run-in fields with the core's ranges (src/planning/carp.rs, src/sim/deployment.rs). */
const RUN_IN_FIELDS = [
  { key: 'entry_north_m', label: 'Entry north of target', kind: 'length', min: -500000, max: 500000, path: 'drop.entry_north_m', core: 'run_in.entry_north_m' },
  { key: 'entry_east_m', label: 'Entry east of target', kind: 'length', min: -500000, max: 500000, path: 'drop.entry_east_m', core: 'run_in.entry_east_m' },
  { key: 'heading_deg', label: 'True heading (°)', min: -360, max: 720, path: 'release.heading_deg', core: 'aircraft.heading_deg' },
  { key: 'ground_speed_mps', label: 'Ground speed', kind: 'speed', min: 0, exclusiveMin: true, max: 400, path: 'drop.ground_speed_mps', core: 'aircraft.ground_speed_mps' },
  { key: 'altitude_agl_m', label: 'Altitude', kind: 'length', suffix: 'AGL', min: 1, max: 15000, path: 'release.altitude_agl_m', core: 'aircraft.altitude_agl_m' },
  { key: 'length_m', label: 'Track length', kind: 'length', min: 0, exclusiveMin: true, max: 200000, path: 'drop.length_m', core: 'run_in.length_m' },
  { key: 'reserve', label: 'Reserve η at opening', min: 0, max: 10000, path: 'drop.reserve', core: 'run_in.reserve' },
  { key: 'reach_realisations', label: 'Reach map realisations', min: 1, max: 100000, integer: true, path: 'drop.reach_realisations', core: 'reach_map.realisations' },
];
/** Release-map inputs the run-in panel shares (one value each: the aircraft's is the release's). */
const TWINS = { 'release.heading_deg': ['release-heading', 'runin-heading-deg'], 'release.altitude_agl_m': ['release-alt', 'runin-altitude-agl-m'] };

/** Contour styles: told apart by dash pattern and by the label drawn on each, not only colour. */
const CONTOUR_STYLE = {
  0.5: { dash: [], width: 2.2, color: '#3b1f73', label: '50 %' },
  0.9: { dash: [9, 5], width: 2, color: '#3b1f73', label: '90 %' },
  0.99: { dash: [2, 4], width: 2, color: '#3b1f73', label: '99 %' },
};
/** Pixels from the drawn run-in within which a click sets the release on it. */
const SNAP_PX = 12;
const DEBOUNCE_MS = 300;

const deg = Math.PI / 180;

/** How η is counted when the guidance flares: above the flare height, where its plans end. */
const aboveFlare = (flareHeightM) => (flareHeightM > 0 ? ` above the ${showLength(flareHeightM)} flare height` : '');

/** The scenario without what the drop plan does not depend on: the release point and the campaign. */
function carpKey(doc) {
  const { campaign, release, ...rest } = doc;
  return JSON.stringify({ ...rest, release: { altitude_agl_m: release.altitude_agl_m, heading_deg: release.heading_deg } });
}

/** The reach map depends on neither the run-in's entry nor its length. */
function reachKey(doc, spec) {
  const { campaign, release, run_in: runIn, ...rest } = doc;
  return JSON.stringify({ ...rest, reserve: runIn?.reserve, spec, release: { altitude_agl_m: release.altitude_agl_m, heading_deg: release.heading_deg } });
}

export class DropPanel {
  /**
   * @param {object} deps getState(), getScenario() (throws when inputs are invalid), changed(path),
   *   setRelease(north_m, east_m), runMonteCarlo(), mapHalfWidth(), geo() → {latitude_deg,
   *   longitude_deg} | null, redraw() (the track and release views), status(text, isError).
   */
  constructor(deps) {
    this.deps = deps;
    this.carp = null;
    this.reach = null;
    this.carpKey = '';
    this.reachKeyDone = '';
    this.id = 0;
    this.carpId = null; // request in flight
    this.reachId = null;
    this.timer = null;
    this.gen = 0; // the page's input generation the shown results were computed for
    this.pending = new Map();
    this.worker = new Worker(new URL('./montecarlo-worker.js', import.meta.url), { type: 'module' });
    this.worker.onmessage = (e) => this.#message(e.data);
    this.worker.onerror = (e) => this.#error(`The drop-plan worker failed: ${e.message || 'unknown error'}`);
    this.#build();
  }

  get state() {
    return this.deps.getState();
  }

  /** True while a CARP or reach map for the current inputs is pending (for tests: `settled`). */
  busy() {
    return this.timer !== null || this.carpId !== null || this.reachId !== null;
  }

  #build() {
    const box = $('runin-fields');
    const enabled = makeField({ key: 'enabled', label: 'Plan the drop from the aircraft (run-in, CARP, release window)', type: 'checkbox' }, 'runin', 'drop.enabled', 'aircraft');
    box.appendChild(enabled.el);
    bind(enabled.input, enabled.spec, this.deps.getState, (p) => this.#edited(p));
    const dep = h('select', { id: 'runin-deployment', dataset: { path: 'deployment' } },
      h('option', { value: 'static-line', text: 'static line (src/sim/deployment.rs preset)' }),
      h('option', { value: 'drogue-delayed', text: 'drogue, delayed opening (preset)' }),
      h('option', { value: 'none', text: 'none: canopy flying at the release point' }));
    dep.addEventListener('change', () => {
      this.state.drop.deployment = dep.value;
      this.#edited('drop.deployment');
    });
    box.appendChild(h('div', { class: 'field' }, h('label', { htmlFor: 'runin-deployment', text: 'Deployment' }), dep));
    for (const spec of RUN_IN_FIELDS) {
      const f = makeField(spec, 'runin', spec.path, spec.core);
      box.appendChild(f.el);
      bind(f.input, f.spec, this.deps.getState, (p) => this.#edited(p)).label = f.label;
      if (spec.key === 'entry_east_m') this.#latLonFields(box);
    }
    const res = h('select', { id: 'runin-reach-resolution' }, [21, 41, 61, 101].map((n) => h('option', { value: String(n), text: `${n} × ${n}` })));
    res.addEventListener('change', () => {
      this.state.drop.reach_resolution = Number(res.value);
      this.#edited('drop.reach_resolution');
    });
    box.appendChild(h('div', { class: 'field' }, h('label', { htmlFor: 'runin-reach-resolution', text: 'Reach map points' }), res));
    $('btn-carp').addEventListener('click', () => this.compute(true));
    $('btn-mc-carp').addEventListener('click', () => this.monteCarloFromCarp());
  }

  /** Entry latitude/longitude inputs (shown when the target has a position): typed, they set north/east. */
  #latLonFields(box) {
    for (const [key, label, min, max] of [['entry_lat', 'Entry latitude (° N)', -90, 90], ['entry_lon', 'Entry longitude (° E)', -180, 180]]) {
      const f = makeField({ key, label, min, max }, 'runin', '', 'run_in');
      f.label.textContent = label;
      f.el.classList.add('runin-geo');
      box.appendChild(f.el);
      f.input.addEventListener('input', () => this.#latLonTyped(f.input, { min, max }));
    }
  }

  #latLonTyped(input, spec) {
    const [value, message] = checkValue(spec, input.value);
    if (message) {
      showError(input, message);
      return;
    }
    clearError(input);
    const g = this.deps.geo();
    const lat = input.id === 'runin-entry-lat' ? value : Number($input('runin-entry-lat').value);
    const lon = input.id === 'runin-entry-lon' ? value : Number($input('runin-entry-lon').value);
    if (!g || !Number.isFinite(lat) || !Number.isFinite(lon)) return;
    const [north, east] = fromLatLon(lat, lon, g.latitude_deg, g.longitude_deg);
    const d = this.state.drop;
    d.entry_north_m = Math.round(north * 10) / 10;
    d.entry_east_m = Math.round(east * 10) / 10;
    for (const [id, v] of [['runin-entry-north-m', d.entry_north_m], ['runin-entry-east-m', d.entry_east_m]]) {
      $input(id).value = String(Number(toDisplay('length', v).toFixed(1)));
      clearError($(id));
    }
    this.deps.changed('drop.entry');
  }

  /** An edit in the run-in panel: the page's change handling (stale marks, plan, persist). */
  #edited(path) {
    this.deps.changed(path);
  }

  /** Writes the panel's own inputs from the state (the bound ones go through refreshInputs). */
  refresh() {
    const d = this.state.drop;
    $select('runin-deployment').value = d.deployment;
    $select('runin-reach-resolution').value = String(d.reach_resolution);
    if ($select('runin-reach-resolution').value !== String(d.reach_resolution)) $select('runin-reach-resolution').value = '41';
    const g = this.deps.geo();
    if (g) {
      const [lat, lon] = toLatLon(d.entry_north_m, d.entry_east_m, g.latitude_deg, g.longitude_deg);
      for (const [id, v] of /** @type {[string, number][]} */ ([['runin-entry-lat', lat], ['runin-entry-lon', lon]])) {
        if (document.activeElement !== $(id)) {
          $input(id).value = v.toFixed(6);
          clearError($(id));
        }
      }
    }
    for (const el of document.querySelectorAll(/** @type {'div'} */ ('#runin-fields .field:not(.check)'))) el.hidden = !d.enabled || (el.classList.contains('runin-geo') && !g);
    $('panel-drop').hidden = !d.enabled;
  }

  /**
   * After every valid edit of a scenario input (`path`): keeps the twin inputs in step, marks the
   * drop plan out of date when an input it depends on changed and recomputes it (debounced).
   */
  changed(path) {
    const twins = TWINS[path];
    if (twins) {
      for (const id of twins) {
        const el = $input(id);
        if (document.activeElement !== el) {
          const kind = path.endsWith('altitude_agl_m') ? 'length' : null;
          const v = path.split('.').reduce((o, k) => o[k], this.state);
          el.value = String(Number((kind ? toDisplay(kind, v) : v).toFixed(2)));
          clearError(el);
        }
      }
    }
    if (path.startsWith('drop.entry') || path === 'target.latitude_deg' || path === 'target.longitude_deg' || path === 'target.mode' || path === 'drop.enabled') this.refresh();
    if (!this.state.drop.enabled) {
      if (this.carp || this.reach || this.busy()) this.#clear();
      return;
    }
    let doc;
    try {
      doc = this.deps.getScenario();
    } catch {
      if (this.carp) markStale('panel-drop', true);
      return; // the field at fault shows why; the results stay marked out of date
    }
    const carpChanged = carpKey(doc) !== this.carpKey || !this.carp;
    if (carpChanged || reachKey(doc, this.#reachSpec()) !== this.reachKeyDone) {
      if (this.carp) markStale('panel-drop', true);
      this.#schedule();
    } else if (this.busy()) {
      // Work in flight is for other inputs than these (an edit and its undo): settle it afresh.
      this.#schedule();
    } else {
      // The inputs are back to those of the results shown (a field edited and restored, or one
      // the drop plan does not depend on): the results are current for this generation.
      this.requestGen = this.deps.gen();
      this.#current();
    }
  }

  #schedule() {
    clearTimeout(this.timer);
    this.timer = setTimeout(() => {
      this.timer = null;
      this.compute();
    }, DEBOUNCE_MS);
  }

  #clear() {
    clearTimeout(this.timer);
    this.timer = null;
    if (this.reachId !== null) this.#post({ type: 'cancel', id: this.reachId });
    this.carpId = null;
    this.reachId = null;
    this.carp = null;
    this.reach = null;
    this.carpKey = '';
    this.reachKeyDone = '';
    markStale('panel-drop', false);
    this.render();
    this.deps.redraw();
  }

  /** Computes the CARP and window for the current inputs, then the reach map (`force`: even if current). */
  compute(force = false) {
    clearTimeout(this.timer);
    this.timer = null;
    if (!this.state.drop.enabled) return;
    let doc;
    try {
      doc = this.deps.getScenario();
    } catch (e) {
      this.#error(e instanceof Error ? e.message : String(e));
      return;
    }
    const key = carpKey(doc);
    this.requestGen = this.deps.gen();
    if (!force && key === this.carpKey && this.carp) {
      this.#startReach(doc, false);
      return;
    }
    // A reach map still running is for older inputs: stop it (the new CARP starts the next).
    if (this.reachId !== null) this.#post({ type: 'cancel', id: this.reachId });
    this.reachId = null;
    const id = ++this.id;
    this.carpId = id;
    $('drop-error').textContent = '';
    $('drop-status').textContent = 'Computing the CARP and the release window…';
    this.pending.set(id, { kind: 'carp', key, doc, force });
    this.#post({ type: 'carp', id, scenario: doc });
  }

  #reachSpec() {
    const d = this.state.drop;
    const o = this.carp;
    return {
      half_width_m: this.deps.mapHalfWidth(),
      // Release points whose opening is near the target: the opening offset back from it.
      centre_north_m: o ? -o.opening_offset_north_m : 0,
      centre_east_m: o ? -o.opening_offset_east_m : 0,
      resolution: d.reach_resolution,
      realisations: d.reach_realisations,
      reserve: d.reserve,
    };
  }

  #startReach(doc, force) {
    const spec = this.#reachSpec();
    const key = reachKey(doc, spec);
    if (!force && key === this.reachKeyDone && this.reach) {
      if (this.reachId !== null) this.#post({ type: 'cancel', id: this.reachId });
      this.reachId = null;
      this.#current();
      return;
    }
    const id = ++this.id;
    this.reachId = id;
    this.pending.set(id, { kind: 'reach', key, t0: performance.now() });
    const bar = $progress('reach-progress');
    bar.max = spec.resolution;
    bar.value = 0;
    $('panel-drop').dataset.reach = 'running';
    $('reach-status').textContent = `Probability of reach: ${spec.resolution} × ${spec.resolution} release points × ${spec.realisations} realisations…`;
    this.#post({ type: 'reach', id, scenario: doc, spec });
  }

  /** @param {import('./protocol.js').ToWorker} msg */
  #post(msg) {
    this.worker.postMessage(msg);
  }

  #message(msg) {
    if (msg.type === 'ready') return;
    if (msg.id === null) {
      this.#error(msg.message);
      return;
    }
    const p = this.pending.get(msg.id);
    if (!p) return;
    if (msg.type === 'reachProgress') {
      if (msg.id !== this.reachId) return;
      $progress('reach-progress').value = msg.rows_done;
      $('panel-drop').dataset.reachProgress = `${msg.rows_done}/${msg.rows}`;
      return;
    }
    this.pending.delete(msg.id);
    if (msg.type === 'reachCancelled') return;
    if (msg.type === 'error') {
      if (msg.id === this.carpId) this.carpId = null;
      if (msg.id === this.reachId) this.reachId = null;
      if (msg.id !== this.id) return; // superseded
      this.carp = p.kind === 'carp' ? null : this.carp;
      this.#error(msg.message, msg.error);
      this.render();
      this.deps.redraw();
      return;
    }
    if (msg.type === 'carp') {
      if (msg.id !== this.carpId) return;
      this.carpId = null;
      this.carp = msg.carp;
      this.carpKey = p.key;
      $('drop-status').textContent = `CARP and release window computed in ${(msg.elapsed_ms / 1000).toFixed(2)} s (${msg.carp.evaluations} η evaluations).`;
      this.render();
      this.deps.redraw();
      this.#startReach(p.doc, p.force);
      return;
    }
    if (msg.type === 'reach') {
      if (msg.id !== this.reachId) return;
      this.reachId = null;
      this.reach = msg.result;
      this.reachKeyDone = p.key;
      const r = msg.result;
      const s = r.spec;
      $('panel-drop').dataset.reach = 'done';
      $('reach-status').textContent = `Probability of reach (η ≥ ${fmt(s.reserve, 1)} at opening${aboveFlare(r.flare_height_m)}, planning model): ${s.resolution} × ${s.resolution} release points × ${s.realisations} realisations in ${(msg.elapsed_ms / 1000).toFixed(2)} s; largest ${fmt(100 * r.max_probability, 1)} %; ${r.failed_realisations} realisation${r.failed_realisations === 1 ? '' : 's'} opened on the ground (counted as not reaching). Dispersions (1σ): wind error ${showSpeed(s.wind_error_mps)}, mass ${fmt(100 * s.mass_sigma, 0)} %, lift ${fmt(100 * s.lift_sigma, 0)} %, deployment time ${fmt(100 * s.deployment_time_sigma, 0)} %, ground speed ${showSpeed(s.ground_speed_sigma_mps)}, heading ${fmt(s.heading_sigma_deg, 0)}°, release ${showLength(s.release_sigma_m)}; not in it: gusts, navigation errors, guidance.`;
      this.#current();
      this.deps.redraw();
    }
  }

  /** Results are current for the inputs they were asked for. */
  #current() {
    this.gen = this.requestGen;
    markStale('panel-drop', false);
    $('panel-drop').dataset.gen = String(this.gen);
  }

  #error(message, fields) {
    $('drop-error').textContent = message;
    $('drop-status').textContent = '';
    if (fields?.path) this.deps.showCoreError({ ...fields, message });
  }

  /** The text list: CARP, windows (green/red light), opening offset. */
  render() {
    const panel = $('panel-drop');
    const c = this.carp;
    const list = $('drop-list');
    $button('btn-mc-carp').disabled = !c?.carp;
    if (!c) {
      replaceChildren(list);
      for (const k of ['carpNorthM', 'carpEastM', 'windows']) delete panel.dataset[k];
      return;
    }
    const where = (p) => `${showLength(p.north_m)} north, ${showLength(p.east_m)} east${p.latitude_deg !== null ? ` (${formatLatLon(p.latitude_deg, p.longitude_deg)})` : ''}`;
    const along = (p) => `${fmt(p.time_s, 1)} s after the entry point, ${showLength(p.distance_m)} along the track`;
    const items = [];
    if (c.carp) {
      items.push(['CARP', `${where(c.carp)}; ${along(c.carp)}; η at opening ${fmt(c.carp.altitude_margin, 2)}${aboveFlare(c.flare_height_m)}`]);
    } else {
      items.push(['CARP', `none: no point of this run-in reaches the target with η ≥ ${fmt(c.reserve, 1)} at opening`]);
    }
    c.windows.forEach((w, i) => {
      const name = c.windows.length > 1 ? `Window ${i + 1}` : 'Release window';
      items.push([name, `green light ${along(w.green)}${w.open_at_entry ? ' (open at the entry point)' : ''}; red light ${along(w.red)}${w.open_at_end ? ' (open at the end of the track)' : ''}; ${fmt(w.duration_s, 1)} s long`]);
      items.push([`${name}: green light at`, where(w.green)]);
      items.push([`${name}: red light at`, where(w.red)]);
    });
    items.push(['Opening', `${showLength(c.opening_offset_north_m)} north, ${showLength(c.opening_offset_east_m)} east of the release, ${showLength(c.opening_height_agl_m)} AGL, heading ${fmt(c.opening_heading_deg, 0)}°, ${fmt(c.deployment_time_s, 1)} s after release`]);
    items.push(['Run-in', `${fmt(c.heading_deg, 0)}° true at ${showSpeed(c.ground_speed_mps)}, ${showLength(c.altitude_agl_m)} AGL, ${showLength(c.length_m)} from ${showLength(c.entry_north_m)} north, ${showLength(c.entry_east_m)} east; reserve η ${fmt(c.reserve, 1)}`]);
    replaceChildren(list, items.map(([k, v]) => [h('dt', { text: k }), h('dd', { text: v })]));
    panel.dataset.windows = String(c.windows.length);
    if (c.carp) {
      panel.dataset.carpNorthM = String(c.carp.north_m);
      panel.dataset.carpEastM = String(c.carp.east_m);
    } else {
      delete panel.dataset.carpNorthM;
      delete panel.dataset.carpEastM;
    }
  }

  /** The run-in as drawn (display units: x east, y north): entry, unit direction, length. */
  #track() {
    const c = this.carp;
    const d = this.state.drop;
    if (!d.enabled) return null;
    const L = factor('length');
    const hd = (c ? c.heading_deg : this.state.release.heading_deg) * deg;
    const [n, e, len] = c ? [c.entry_north_m, c.entry_east_m, c.length_m] : [d.entry_north_m, d.entry_east_m, d.length_m];
    return { x: e * L, y: n * L, ux: Math.sin(hd), uy: Math.cos(hd), len: len * L };
  }

  /**
   * Layers of the drop plan for a plot: the run-in line (not sizing the view: it may be long),
   * the window segments, the CARP and, on the release map, the reach contours with labels.
   */
  layers({ contours = false } = {}) {
    const t = this.#track();
    if (!t) return [];
    const L = factor('length');
    const layers = [];
    layers.push({ type: 'line', x: [t.x, t.x + t.ux * t.len], y: [t.y, t.y + t.uy * t.len], color: '#555', width: 1.5, dash: [6, 3], noBounds: true, label: 'run-in (click to release on it)' });
    layers.push({ type: 'arrow', x: t.x, y: t.y, dx: t.ux, dy: t.uy, lengthPx: 26, color: '#555', width: 1.5, head: 8, text: 'entry', noBounds: true });
    const c = this.carp;
    if (c) {
      const seg = [];
      for (const w of c.windows) seg.push(w.green.east_m * L, w.green.north_m * L, w.red.east_m * L, w.red.north_m * L);
      if (seg.length) {
        layers.push({ type: 'segments', segments: seg, color: '#137333', width: 6, alpha: 0.75, label: 'release window (green → red light)' });
        /** @type {{ x: number[], y: number[] }} */
        const ends = { x: [], y: [] };
        for (let i = 0; i < seg.length; i += 2) {
          ends.x.push(seg[i]);
          ends.y.push(seg[i + 1]);
        }
        layers.push({ type: 'points', x: ends.x, y: ends.y, r: 4, shape: 'ring', color: '#137333', width: 2 });
      }
      if (c.carp) {
        layers.push({ type: 'points', x: [c.carp.east_m * L], y: [c.carp.north_m * L], r: 6, shape: 'cross', color: '#000', width: 2.5, label: 'CARP' });
        layers.push({ type: 'text', x: c.carp.east_m * L, y: c.carp.north_m * L, dx: 8, dy: -10, text: 'CARP', color: '#000', font: 'bold 12px system-ui, sans-serif' });
      }
    }
    if (contours && this.reach) {
      for (const k of this.reach.contours) {
        const style = CONTOUR_STYLE[k.level] || { dash: [4, 2], width: 1.5, color: '#3b1f73', label: `${Math.round(k.level * 100)} %` };
        if (!k.segments.length) continue;
        const seg = [];
        let east = -Infinity;
        let at = [0, 0];
        for (const [n1, e1, n2, e2] of k.segments) {
          seg.push(e1 * L, n1 * L, e2 * L, n2 * L);
          if (e1 > east) {
            east = e1;
            at = [e1 * L, n1 * L];
          }
        }
        layers.push({ type: 'segments', segments: seg, color: style.color, width: style.width, dash: style.dash, label: `P(reach) = ${style.label}`, contour: k.level });
        // The label on the contour itself (its easternmost point): readable without the legend.
        layers.push({ type: 'text', x: at[0], y: at[1], dx: 4, text: style.label, color: style.color, font: 'bold 11px system-ui, sans-serif' });
      }
    }
    return layers;
  }

  /** What a plot with these layers shows, for its text alternative. */
  description() {
    const c = this.carp;
    if (!this.state.drop.enabled || !c) return '';
    const parts = [`run-in at ${fmt(c.heading_deg, 0)}° true from ${showLength(c.entry_north_m)} north, ${showLength(c.entry_east_m)} east, ${showLength(c.length_m)} long`];
    if (c.carp) parts.push(`CARP at ${showLength(c.carp.north_m)} north, ${showLength(c.carp.east_m)} east`);
    parts.push(`${c.windows.length} release window${c.windows.length === 1 ? '' : 's'} drawn as a thick segment on the track`);
    if (this.reach) parts.push(`probability-of-reach contours ${this.reach.contours.filter((k) => k.segments.length).map((k) => `${Math.round(k.level * 100)} %`).join(', ') || 'none (no level reached)'} (50 % solid, 90 % dashed, 99 % dotted)`);
    return `Drop plan: ${parts.join('; ')}.`;
  }

  /**
   * A click at data point (x east, y north, display units) on `plot`: when it is within a few
   * pixels of the run-in, sets the release at the nearest point of the track and returns true.
   */
  click(plot, { x, y }) {
    const t = this.#track();
    if (!t || !plot.frame) return false;
    const s = Math.min(t.len, Math.max(0, (x - t.x) * t.ux + (y - t.y) * t.uy));
    const qx = t.x + t.ux * s;
    const qy = t.y + t.uy * s;
    const [px, py] = plot.toPixel(x, y);
    const [ax, ay] = plot.toPixel(qx, qy);
    if (Math.hypot(px - ax, py - ay) > SNAP_PX) return false;
    this.deps.setRelease(fromDisplay('length', qy), fromDisplay('length', qx), 'on the run-in');
    return true;
  }

  /** Sets the release at the CARP and runs the Monte Carlo campaign from there. */
  monteCarloFromCarp() {
    const p = this.carp?.carp;
    if (!p) return;
    this.deps.setRelease(p.north_m, p.east_m, 'at the CARP');
    this.deps.runMonteCarlo();
  }

  /** Drawn contour pieces per level, for tests: {"0.5": n, …}. */
  drawnContours() {
    if (!this.reach) return {};
    return Object.fromEntries(this.reach.contours.map((k) => [String(k.level), k.segments.length]));
  }

  unitsChanged() {
    this.render();
    for (const el of document.querySelectorAll(/** @type {'span'} */ ('#runin-fields [data-unit]'))) el.textContent = unitLabel(el.dataset.unit ?? '');
  }
}

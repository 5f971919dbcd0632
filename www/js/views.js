// @ts-check
// The views: layers for the plots, built from a plan, a flight, the wind levels and the state.
// Data arrive in SI and leave in display units.

/** @typedef {import('./scale.js').Layer} Layer */
import { factor, unitLabel } from './units.js';
import { contourSegments, rampColor } from './plot.js';

const PHASE_COLORS = {
  'energy-management': '#d35400',
  'minimum-control-energy': '#1f6fd1',
  'modified-dubins': '#1e9e50',
  homing: '#8e44ad',
  'short-dubins': '#b7950b',
  'stretched-dubins': '#a0522d',
};
const FALLBACK = ['#c0392b', '#16a085', '#7f8c8d', '#b7950b', '#2c3e50', '#e84393'];

/** A stable key for a phase name ("Energy management", "energy_management" → "energy-management"). */
export function phaseKey(name) {
  return String(name ?? '')
    .toLowerCase()
    .replace(/[^a-z0-9]+/g, '-')
    .replace(/^-|-$/g, '');
}

export function phaseColor(name, index = 0) {
  const k = phaseKey(name);
  if (PHASE_COLORS[k]) return PHASE_COLORS[k];
  for (const [key, c] of Object.entries(PHASE_COLORS)) if (k.includes(key.split('-')[0])) return c;
  return FALLBACK[index % FALLBACK.length];
}

/**
 * Dash pattern of a phase: the flown path's phases are told apart by dash as well as colour
 * (energy management solid, minimum control energy long dashes, modified Dubins dots, homing
 * dash-dot, short Dubins dot-dash-dash, stretched Dubins dot-dot-gap), and the legend shows
 * both.
 */
const PHASE_DASHES = {
  'energy-management': [],
  'minimum-control-energy': [12, 5],
  'modified-dubins': [2, 4],
  homing: [12, 4, 2, 4],
  'short-dubins': [2, 4, 8, 4],
  'stretched-dubins': [1, 2, 1, 7],
};
const FALLBACK_DASHES = [[6, 3], [1, 3], [9, 3, 1, 3, 1, 3], [4, 6]];

/** @returns {number[]} */
export function phaseDash(name, index = 0) {
  const k = phaseKey(name);
  if (PHASE_DASHES[k]) return PHASE_DASHES[k];
  for (const [key, d] of Object.entries(PHASE_DASHES)) if (k.includes(key.split('-')[0])) return d;
  return FALLBACK_DASHES[index % FALLBACK_DASHES.length];
}

export function phaseLabel(name) {
  const k = phaseKey(name);
  return k ? k.replace(/-/g, ' ') : 'unknown';
}

const scale = (arr, f) => Array.from(arr || [], (v) => v * f);
const deg = Math.PI / 180;

/**
 * The wind as levels sorted by height: [{ h, north, east, speed, from }], SI (toward-vectors).
 * `used` is the core's `windUsed(scenario)`: the levels the planner flies, after the scenario's
 * wind speed cap, so the views draw exactly what is planned with. Without it (an input the core
 * does not accept yet) the levels come from the parse report, the constant wind or the table,
 * as given.
 */
export function windLevels(state, report, used) {
  const w = state.wind;
  const mk = (h, from, speed) => ({ h, from, speed, north: -speed * Math.cos(from * deg), east: -speed * Math.sin(from * deg) });
  let levels = [];
  if (used && Array.isArray(used.levels)) {
    levels = used.levels.map((l) => ({ h: l.height_agl_m, from: l.from_deg, speed: l.speed_mps, north: l.toward_north_mps, east: l.toward_east_mps }));
    if (levels.length === 1) {
      // One level holds at every height: draw it up past the release.
      const top = Math.max(state.release.altitude_agl_m * 1.1, 100, levels[0].h + 1);
      levels.push({ ...levels[0], h: top });
    }
  } else if (w.kind === 'sounding' && report) {
    for (const l of report.levels || []) {
      if (Number.isFinite(l.height_agl_m) && Number.isFinite(l.speed_mps) && Number.isFinite(l.from_deg)) {
        levels.push(mk(l.height_agl_m, l.from_deg, l.speed_mps));
      }
    }
  } else if (w.kind === 'constant') {
    const top = Math.max(state.release.altitude_agl_m * 1.1, 100);
    levels = [mk(0, w.from_deg, w.speed_mps), mk(top, w.from_deg, w.speed_mps)];
  } else if (w.kind === 'table') {
    levels = w.levels.map((l) => mk(l.height_agl_m, l.from_deg, l.speed_mps));
  }
  levels.sort((a, b) => a.h - b.h);
  return levels;
}

/** Wind toward-vector at height h (linear in height, held beyond the ends). */
export function windAt(levels, h) {
  if (!levels.length) return [0, 0];
  if (h <= levels[0].h) return [levels[0].north, levels[0].east];
  const last = levels[levels.length - 1];
  if (h >= last.h) return [last.north, last.east];
  let lo = 0;
  let hi = levels.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (levels[mid].h <= h) lo = mid;
    else hi = mid;
  }
  const a = levels[lo];
  const b = levels[hi];
  const t = b.h > a.h ? (h - a.h) / (b.h - a.h) : 0;
  return [a.north + (b.north - a.north) * t, a.east + (b.east - a.east) * t];
}

/**
 * The flown path in the wind-fixed frame (eqs. 28–31: the frame drifts with the air and coincides
 * with the ground frame at touchdown): p_w(t) = p(t) + ∫_t^T w(h(τ)) dτ. Also the target's path
 * in that frame (the same integral from the origin).
 */
export function windFixedFlight(flight, levels) {
  const n = flight.t_s.length;
  const driftN = new Float64Array(n);
  const driftE = new Float64Array(n);
  for (let i = n - 2; i >= 0; i--) {
    const dt = flight.t_s[i + 1] - flight.t_s[i];
    const [an, ae] = windAt(levels, flight.height_agl_m[i]);
    const [bn, be] = windAt(levels, flight.height_agl_m[i + 1]);
    driftN[i] = driftN[i + 1] + ((an + bn) / 2) * dt;
    driftE[i] = driftE[i + 1] + ((ae + be) / 2) * dt;
  }
  const north = new Float64Array(n);
  const east = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    north[i] = flight.north_m[i] + driftN[i];
    east[i] = flight.east_m[i] + driftE[i];
  }
  return { north, east, targetNorth: driftN, targetEast: driftE };
}

/** Planning axes (x along the final heading, y 90° clockwise of it) → ground-aligned north/east. */
export function planningToNorthEast(x, y, finalHeadingDeg) {
  const c = Math.cos(finalHeadingDeg * deg);
  const s = Math.sin(finalHeadingDeg * deg);
  const north = new Float64Array(x.length);
  const east = new Float64Array(x.length);
  for (let i = 0; i < x.length; i++) {
    north[i] = x[i] * c - y[i] * s;
    east[i] = x[i] * s + y[i] * c;
  }
  return { north, east };
}

/** Wind arrows for the ground track: up to five levels between the ground and the release. */
function windArrowItems(levels, top, L, S) {
  if (!levels.length) return [];
  const heights = [0, top * 0.25, top * 0.5, top * 0.75, top];
  const maxSpeed = Math.max(...heights.map((hh) => Math.hypot(...windAt(levels, hh))), 0.1);
  return heights.map((hh, i) => {
    const [n, e] = windAt(levels, hh);
    const sp = Math.hypot(n, e);
    return {
      h: hh,
      north: n,
      east: e,
      lengthPx: 6 + (14 * sp) / maxSpeed,
      long: `${(hh * L).toFixed(0)} ${unitLabel('length')} AGL: ${(sp * S).toFixed(1)} ${unitLabel('speed')}`,
      short: `${(hh * L).toFixed(0)}: ${(sp * S).toFixed(1)}`,
      color: rampColor([[0, [40, 90, 160]], [1, [180, 40, 40]]], i / 4),
    };
  });
}

/** Ground track (or wind-fixed frame) layers. */
export function trackLayers({ state, plan, flight, levels, windFixed }) {
  const L = factor('length');
  const S = factor('speed');
  /** @type {Layer[]} */
  const layers = [];
  const legend = [];
  const shownPlan = flight?.initial_plan || plan;
  const rmin = shownPlan?.min_turn_radius_m ?? plan?.min_turn_radius_m;
  const finalDeg = flight?.required_heading_deg ?? shownPlan?.final_heading_deg;
  const planLabel = (kind) => (['paper', 'adaptive'].includes(state.guidance) ? `planned (${phaseLabel(kind)})` : `paper planner's plan (${phaseLabel(kind)}), for comparison`);
  if (rmin > 0) {
    layers.push({ type: 'circle', cx: 0, cy: 0, r: rmin * L, color: '#555', dash: [4, 3], width: 1, label: 'R_min' });
    layers.push({ type: 'circle', cx: 0, cy: 0, r: 2 * rmin * L, color: '#999', dash: [8, 4], width: 1, label: '2 R_min' });
  }
  if (windFixed) {
    const windFixedPlan = () => {
      if (!shownPlan?.wind_fixed_x_m?.length) return;
      const p = planningToNorthEast(shownPlan.wind_fixed_x_m, shownPlan.wind_fixed_y_m, shownPlan.final_heading_deg);
      layers.push({ type: 'line', x: scale(p.east, L), y: scale(p.north, L), color: flight ? '#1b1f24' : phaseColor(shownPlan.kind), width: flight ? 1.2 : 2, dash: [6, 4], label: `${planLabel(shownPlan.kind)}, air-relative` });
    };
    if (!flight?.t_s?.length) windFixedPlan();
    if (flight?.t_s?.length) {
      const wf = windFixedFlight(flight, levels);
      layers.push({ type: 'colorline', x: scale(wf.east, L), y: scale(wf.north, L), codes: flight.phase, colorOf: (c) => phaseColor(flight.phases?.[c], c), dashOf: (c) => phaseDash(flight.phases?.[c], c), width: 4, alpha: 0.6 });
      layers.push({ type: 'line', x: scale(wf.targetEast, L), y: scale(wf.targetNorth, L), color: '#444', width: 1, dash: [2, 3], label: 'target in the air frame' });
      layers.push({ type: 'points', x: [wf.east[0] * L], y: [wf.north[0] * L], r: 5, shape: 'square', color: '#333', label: 'release' });
      addPhaseLegend(legend, flight);
      windFixedPlan();
    }
  } else {
    for (const p of flight?.plans || []) {
      if (!p.north_m?.length) continue;
      layers.push({ type: 'line', x: scale(p.east_m, L), y: scale(p.north_m, L), color: phaseColor(p.kind), width: 1, alpha: 0.35, dash: [3, 3] });
    }
    if (flight?.t_s?.length) {
      // Flown path wide and light, the plan thin and dashed on top of it: both stay visible.
      layers.push({ type: 'colorline', x: scale(flight.east_m, L), y: scale(flight.north_m, L), codes: flight.phase, colorOf: (c) => phaseColor(flight.phases?.[c], c), dashOf: (c) => phaseDash(flight.phases?.[c], c), width: 4, alpha: 0.6 });
      addPhaseLegend(legend, flight);
    }
    if (shownPlan?.north_m?.length) {
      layers.push({ type: 'line', x: scale(shownPlan.east_m, L), y: scale(shownPlan.north_m, L), color: flight ? '#1b1f24' : phaseColor(shownPlan.kind), width: flight ? 1.2 : 2, dash: [6, 4], label: planLabel(shownPlan.kind) });
    }
    if (flight?.t_s?.length) {
      layers.push({ type: 'points', x: [flight.landing_east_m * L], y: [flight.landing_north_m * L], r: 6, shape: 'cross', color: '#000', width: 2.5, label: `landing (miss ${(flight.miss_m * L).toFixed(1)} ${unitLabel('length')})` });
    }
    // The release of the flight shown (a Monte Carlo replay starts elsewhere), else the scenario's.
    const r = flight?.t_s?.length
      ? { north_m: flight.north_m[0], east_m: flight.east_m[0], heading_deg: flight.heading_deg[0] }
      : state.release;
    layers.push({ type: 'points', x: [r.east_m * L], y: [r.north_m * L], r: 5, shape: 'square', color: '#333', label: 'release' });
    layers.push({ type: 'arrow', x: r.east_m * L, y: r.north_m * L, dx: Math.sin(r.heading_deg * deg), dy: Math.cos(r.heading_deg * deg), lengthPx: 26, color: '#333', width: 1.5, head: 7 });
  }
  layers.push({ type: 'points', x: [0], y: [0], r: 5, shape: 'target', color: '#b3261e', width: 2, label: 'target' });
  if (Number.isFinite(finalDeg) && rmin > 0) {
    const len = 2 * rmin * L;
    const dx = Math.sin(finalDeg * deg);
    const dy = Math.cos(finalDeg * deg);
    layers.push({ type: 'arrow', x: -dx * len, y: -dy * len, dx: dx * len * 0.92, dy: dy * len * 0.92, color: '#b3261e', width: 2.5, head: 10, noBounds: true, label: `required final heading ${finalDeg.toFixed(0)}°` });
  }
  if (legend.length) layers.push({ type: 'legend', items: legend });
  const top = state.release.altitude_agl_m;
  layers.push({ type: 'windArrows', items: windArrowItems(levels, top, L, S), title: `wind toward · ${unitLabel('length')} AGL: ${unitLabel('speed')}` });
  return layers;
}

function addPhaseLegend(legend, flight) {
  const seen = new Set(flight.phase);
  for (const code of [...seen].sort((a, b) => a - b)) {
    legend.push({ label: `flown: ${phaseLabel(flight.phases?.[code])}`, color: phaseColor(flight.phases?.[code], code), dash: phaseDash(flight.phases?.[code], code) });
  }
}

/** Altitude against distance to the target or against time. */
export function altitudeLayers({ plan, flight, axis }) {
  const L = factor('length');
  /** @type {Layer[]} */
  const layers = [];
  const shownPlan = flight?.initial_plan || plan;
  const dist = (n, e) => Array.from(n, (v, i) => Math.hypot(v, e[i]) * L);
  if (axis === 'time') {
    if (flight?.t_s?.length) {
      layers.push({ type: 'colorline', x: flight.t_s, y: scale(flight.height_agl_m, L), codes: flight.phase, colorOf: (c) => phaseColor(flight.phases?.[c], c), dashOf: (c) => phaseDash(flight.phases?.[c], c), width: 2 });
      /** @type {{ label: string, color: string, dash: number[] }[]} */
      const items = [];
      addPhaseLegend(items, flight);
      layers.push({ type: 'legend', items });
      for (const p of flight.plans || []) layers.push({ type: 'vline', x: p.time_s, color: '#999', dash: [2, 3], width: 1 });
    }
    return { layers, xLabel: 'time since release (s)', yLabel: `height (${unitLabel('length')} AGL)` };
  }
  if (shownPlan?.north_m?.length) {
    layers.push({ type: 'line', x: dist(shownPlan.north_m, shownPlan.east_m), y: scale(shownPlan.height_agl_m, L), color: phaseColor(shownPlan.kind), dash: [6, 4], width: 2, label: 'planned' });
  }
  if (flight?.t_s?.length) {
    layers.push({ type: 'line', x: dist(flight.north_m, flight.east_m), y: scale(flight.height_agl_m, L), color: '#222', width: 1.5, label: 'flown' });
  }
  return { layers, xLabel: `distance to target (${unitLabel('length')})`, yLabel: `height (${unitLabel('length')} AGL)` };
}

/** Bank (°) and brake (%) against time. */
export function controlLayers({ flight }) {
  /** @type {Layer[]} */
  const layers = [];
  if (flight?.t_s?.length) {
    layers.push({ type: 'hline', y: 0, color: '#999', width: 1 });
    layers.push({ type: 'line', x: flight.t_s, y: flight.bank_deg, color: '#1f6fd1', width: 1.5, label: 'bank (°)' });
    if (flight.brake?.length) layers.push({ type: 'line', x: flight.t_s, y: scale(flight.brake, 100), color: '#d35400', width: 1.5, label: 'brake ε, relative to trim (%)' });
  }
  return { layers, xLabel: 'time since release (s)', yLabel: 'bank σ (°), brake ε (%)' };
}

/** Altitude margin η over the flight, with the planner's thresholds. */
export function marginLayers({ flight, plan, state }) {
  /** @type {Layer[]} */
  const layers = [];
  if (flight?.t_s?.length) {
    layers.push({ type: 'hline', y: 0, color: '#b3261e', width: 1, label: 'η = 0' });
    layers.push({ type: 'hline', y: state.options.min_control_energy_margin, color: '#1e9e50', dash: [4, 3], width: 1, label: 'modified Dubins below' });
    layers.push({ type: 'hline', y: state.options.energy_management_margin, color: '#d35400', dash: [4, 3], width: 1, label: 'energy management above' });
    layers.push({ type: 'line', x: flight.t_s, y: flight.altitude_margin, color: '#222', width: 1.5, label: 'η (flown)' });
    const plans = flight.plans || [];
    if (plans.length) {
      layers.push({ type: 'points', x: plans.map((p) => p.time_s), y: plans.map((p) => p.altitude_margin), r: 3.5, color: '#1f6fd1', label: 'replans' });
    }
  } else if (plan) {
    layers.push({ type: 'points', x: [0], y: [plan.altitude_margin], r: 4, color: '#1f6fd1', label: 'η at release (plan)' });
    layers.push({ type: 'hline', y: 0, color: '#b3261e', width: 1 });
  }
  return { layers, xLabel: 'time since release (s)', yLabel: 'altitude margin η' };
}

/** Wind profile: speed or direction against height, or a hodograph. */
export function windLayers({ levels, mode, state, groundMsl }) {
  const L = factor('length');
  const S = factor('speed');
  /** @type {Layer[]} */
  const layers = [];
  const hs = levels.map((l) => l.h * L);
  const top = state.release.altitude_agl_m * L;
  const msl = Number.isFinite(groundMsl) ? ` · ground at ${(groundMsl * L).toFixed(0)} ${unitLabel('length')} MSL` : '';
  if (mode === 'hodograph') {
    const within = levels.filter((l) => l.h <= state.release.altitude_agl_m * 1.5 + 1);
    const use = within.length >= 2 ? within : levels;
    layers.push({ type: 'line', x: use.map((l) => l.east * S), y: use.map((l) => l.north * S), color: '#1f6fd1', width: 1.5, label: 'toward-vector tip' });
    layers.push({ type: 'points', x: use.map((l) => l.east * S), y: use.map((l) => l.north * S), r: 2.5, color: '#1f6fd1' });
    const step = Math.max(1, Math.ceil(use.length / 8));
    use.forEach((l, i) => {
      if (i % step === 0 || i === use.length - 1) layers.push({ type: 'text', x: l.east * S, y: l.north * S, text: `${(l.h * L).toFixed(0)}`, dx: 5, dy: -6, color: '#444', keepInside: true });
    });
    layers.push({ type: 'points', x: [0], y: [0], r: 3, shape: 'cross', color: '#000', include: true });
    return { layers, xLabel: `wind toward east (${unitLabel('speed')})`, yLabel: `toward north (${unitLabel('speed')})`, title: `Hodograph (labels: ${unitLabel('length')} AGL)${msl}`, equal: true, include: /** @type {[number, number][]} */ ([[0, 0]]) };
  }
  if (levels.length) {
    const x = mode === 'direction' ? levels.map((l) => ((l.from % 360) + 360) % 360) : levels.map((l) => l.speed * S);
    // Directions wrap at 360°: the line breaks there instead of sweeping across the plot.
    const lx = [];
    const ly = [];
    x.forEach((v, i) => {
      if (mode === 'direction' && i > 0 && Math.abs(v - x[i - 1]) > 180) {
        lx.push(NaN);
        ly.push(NaN);
      }
      lx.push(v);
      ly.push(hs[i]);
    });
    layers.push({ type: 'line', x: lx, y: ly, color: mode === 'direction' ? '#8e44ad' : '#1f6fd1', width: 1.5, label: mode === 'direction' ? 'from (° true)' : 'speed' });
    layers.push({ type: 'points', x, y: hs, r: 2.5, color: mode === 'direction' ? '#8e44ad' : '#1f6fd1' });
    layers.push({ type: 'hline', y: top, color: '#d35400', dash: [5, 3], width: 1, label: 'release altitude' });
  }
  const bounds = levels.length ? windBounds(levels, mode, S, L, top) : null;
  return {
    layers,
    xLabel: mode === 'direction' ? 'wind from (° true)' : `wind speed (${unitLabel('speed')})`,
    yLabel: `height (${unitLabel('length')} AGL)`,
    title: `Wind profile${msl}`,
    bounds,
  };
}

function windBounds(levels, mode, S, L, top) {
  const yTop = Math.max(top * 1.4, 50 * L);
  const inRange = levels.filter((l) => l.h * L <= yTop);
  const use = inRange.length ? inRange : levels;
  if (mode === 'direction') return { x0: 0, x1: 360, y0: 0, y1: yTop };
  const maxS = Math.max(...use.map((l) => l.speed * S), 1);
  return { x0: 0, x1: maxS * 1.1, y0: 0, y1: yTop };
}

/** Colour of an altitude margin on the release map: red below 0, green above, grey if unknown. */
export function etaColor(v, range) {
  if (!Number.isFinite(v)) return [200, 200, 200, 255];
  if (v < 0) {
    const c = rampColor([[0, [255, 225, 220]], [1, [160, 20, 20]]], -v / range);
    return [...c, 255];
  }
  const c = rampColor([[0, [225, 245, 215]], [1, [20, 120, 50]]], v / range);
  return [...c, 255];
}

/** Release map: η over release points, η = 0 outlined, target and current release marked. */
export function releaseMapLayers({ map, state, plan }) {
  const L = factor('length');
  /** @type {Layer[]} */
  const layers = [];
  if (map) {
    const n = map.resolution;
    const half = map.half_width_m * L;
    const finite = Array.from(map.eta).filter(Number.isFinite);
    const range = Math.max(1, ...finite.map(Math.abs).sort((a, b) => a - b).slice(Math.floor(finite.length * 0.95)).slice(0, 1));
    layers.push({ type: 'heatmap', x0: -half, x1: half, y0: -half, y1: half, nx: n, ny: n, values: map.eta, colormap: (v) => etaColor(v, range) });
    const cell = (2 * half) / n;
    const seg = contourSegments(map.eta, n, n, -half, -half, cell, cell, 0);
    layers.push({ type: 'segments', segments: seg, color: '#000', width: 2, label: 'η = 0 (feasible inside)' });
    layers.push({ type: 'legend', items: [{ label: `η < 0 infeasible (to −${range.toFixed(0)})`, color: '#a01414' }, { label: `η ≥ 0 feasible (to +${range.toFixed(0)})`, color: '#147832' }] });
  }
  const rmin = plan?.min_turn_radius_m;
  if (rmin > 0) layers.push({ type: 'circle', cx: 0, cy: 0, r: rmin * L, color: '#333', dash: [4, 3], width: 1 });
  layers.push({ type: 'points', x: [0], y: [0], r: 5, shape: 'target', color: '#b3261e', width: 2, label: 'target' });
  const r = state.release;
  layers.push({ type: 'points', x: [r.east_m * L], y: [r.north_m * L], r: 5, shape: 'square', color: '#1f3fbf', label: 'release point' });
  layers.push({ type: 'arrow', x: r.east_m * L, y: r.north_m * L, dx: Math.sin(r.heading_deg * deg), dy: Math.cos(r.heading_deg * deg), lengthPx: 22, color: '#1f3fbf', width: 1.5, head: 7 });
  return { layers };
}

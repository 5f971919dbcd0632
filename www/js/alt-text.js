// @ts-check
// The text alternatives of the plots (each canvas has role="img" and this as its aria-label):
// what is drawn, with its numbers, in words — rewritten after every plan, simulation, map and
// campaign. Pure (display units through units.js): tests/js/alt_text.test.mjs.

import { showLength, showSpeed } from './units.js';
import { phaseLabel } from './views.js';

/**
 * @typedef {import('../../pkg/web/parafoil_planner.js').Plan} Plan
 * @typedef {import('../../pkg/web/parafoil_planner.js').Flight} Flight
 * @typedef {import('../../pkg/web/parafoil_planner.js').MarginMap} MarginMap
 * @typedef {import('../../pkg/web/parafoil_planner.js').CampaignResult} Statistics
 */

const n0 = (v) => (Number.isFinite(v) ? v.toFixed(0) : '–');
const n1 = (v) => (Number.isFinite(v) ? v.toFixed(1) : '–');
const n2 = (v) => (Number.isFinite(v) ? v.toFixed(2) : '–');

/** The phases a flight went through, in order ("energy management, then modified dubins"). */
export function phaseSequence(flight) {
  /** @type {string[]} */
  const seq = [];
  let last = -1;
  for (const code of flight.phase) {
    if (code !== last) seq.push(phaseLabel(flight.phases?.[code] ?? String(code)));
    last = code;
  }
  return seq.join(', then ');
}

const where = (north, east) => `${showLength(north)} north, ${showLength(east)} east of the target`;

/**
 * The ground track.
 * @param {{ plan: Plan | null, flight: Flight | null, release: { north_m: number, east_m: number, altitude_agl_m: number },
 *   windFixed: boolean }} p
 */
export function trackText({ plan, flight, release, windFixed }) {
  const parts = [windFixed ? 'Air-relative path in the wind-fixed frame, north up' : 'Ground track, top-down, north up, target at the centre'];
  const shown = flight?.initial_plan || plan;
  if (shown) {
    parts.push(`planned path (${phaseLabel(shown.kind)}${shown.word ? `, Dubins ${shown.word}` : ''}) dashed, altitude margin η ${n2(shown.altitude_margin)}, final heading ${n0(shown.final_heading_deg)}° true`);
  }
  if (flight && flight.t_s.length) {
    parts.push(`flown path by phase (${phaseSequence(flight)}; phases differ in colour and dash, see the legend)`);
    parts.push(`landing ${showLength(flight.miss_m, 1)} from the target, ${where(flight.landing_north_m, flight.landing_east_m)}`);
  } else if (!shown) {
    parts.push('no plan yet');
  }
  parts.push(`release ${where(release.north_m, release.east_m)} at ${showLength(release.altitude_agl_m)} AGL`);
  return `${parts.join('; ')}. Drag or arrow keys pan, wheel or plus/minus zoom, 0 resets.`;
}

/** Altitude against distance or time. @param {{ plan: Plan | null, flight: Flight | null, axis: string }} p */
export function altitudeText({ plan, flight, axis }) {
  const shown = flight?.initial_plan || plan;
  if (!shown && !flight) return 'Altitude view: plan or simulate to see the altitude.';
  const parts = [`Height above ground against ${axis === 'time' ? 'time since release' : 'distance to the target'}`];
  if (shown && axis !== 'time') parts.push(`planned descent from ${showLength(shown.height_agl_m[0])} AGL (dashed)`);
  if (flight && flight.t_s.length) parts.push(`flown descent over ${n1(flight.flight_time_s)} s${axis === 'time' ? `, by phase (${phaseSequence(flight)})` : ''}`);
  return `${parts.join('; ')}.`;
}

/** Bank and brake. @param {{ flight: Flight | null }} p */
export function controlsText({ flight }) {
  if (!flight || !flight.t_s.length) return 'Bank and brake view: simulate to see the commands.';
  const range = (a) => (a && a.length ? `${n0(Math.min(...a))} to ${n0(Math.max(...a))}` : '–');
  const brake = flight.brake?.length ? `, brake ${range(Array.from(flight.brake, (v) => v * 100))} % of trim` : '';
  return `Bank angle ${range(Array.from(flight.bank_deg))}°${brake}, over ${n1(flight.flight_time_s)} s of flight.`;
}

/** Altitude margin η over the flight. @param {{ flight: Flight | null, plan: Plan | null }} p */
export function marginText({ flight, plan }) {
  if (flight && flight.t_s.length) {
    const eta = flight.altitude_margin;
    const replans = flight.plans?.length ?? 0;
    return `Altitude margin η against time: ${n2(eta[0])} at release, ${n2(eta[eta.length - 1])} at touchdown, ${replans} plan${replans === 1 ? '' : 's'} marked; lines at η = 0 and at the planner's phase thresholds.`;
  }
  if (plan) return `Altitude margin η at release (plan): ${n2(plan.altitude_margin)}; simulate to see η over the flight.`;
  return 'Altitude margin view: simulate to see η over the flight.';
}

/** The wind profile. @param {{ levels: { h: number, speed: number, from: number }[], mode: string }} p */
export function windText({ levels, mode }) {
  if (!levels.length) return 'Wind profile: none (the wind input did not parse).';
  const fastest = levels.reduce((a, b) => (b.speed > a.speed ? b : a));
  const what = mode === 'hodograph' ? 'Hodograph of the wind toward-vectors, labelled by height' : mode === 'direction' ? 'Wind direction (from, ° true) against height' : 'Wind speed against height';
  return `${what}: ${levels.length} level${levels.length === 1 ? '' : 's'}, surface wind from ${n0(levels[0].from)}° at ${showSpeed(levels[0].speed)}, strongest ${showSpeed(fastest.speed)} at ${showLength(fastest.h)} AGL.`;
}

/** The release map. @param {{ map: MarginMap | null, release: { north_m: number, east_m: number } }} p */
export function releaseText({ map, release }) {
  const point = `release point ${where(release.north_m, release.east_m)}`;
  if (!map) return `Release map: not computed yet; ${point}.`;
  const feasible = Array.from(map.eta).filter((v) => v >= 0).length;
  return `Release map: altitude margin η over ${map.resolution} × ${map.resolution} release points within ${showLength(map.half_width_m)} of the target (red infeasible, green feasible, black line η = 0): ${feasible} of ${map.eta.length} feasible; ${point}. Click to set the release point.`;
}

/** The Monte Carlo landings. @param {{ stats: Statistics | null }} p */
export function scatterText({ stats }) {
  if (!stats) return 'Landing scatter: run a Monte Carlo campaign to see the landings.';
  const landed = stats.run.length - stats.failed_runs;
  return `Landing scatter of ${landed} of ${stats.run.length} runs around the target${stats.failed_runs ? ` (${stats.failed_runs} failed, not drawn)` : ''}: CEP50 ${showLength(stats.cep50_m, 1)}, CEP90 ${showLength(stats.cep90_m, 1)}, circles at R_min and 2 R_min, 95 % covariance ellipse. Click a landing to replay that run.`;
}

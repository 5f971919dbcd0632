// @ts-check
// Plan and simulate: requests to the compute worker, the answers into the store (older answers
// dropped), the summaries and the facts the end-to-end tests read as data attributes.

import { h, $, $input, replaceChildren, fmt, markStale } from './dom.js';
import { showLength, showSpeed } from './units.js';
import { showCoreError, clearCoreErrors } from './inputs.js';
import { releaseGeoText, refreshReleaseEntry, latLonSuffix, targetRow } from './release-entry.js';
import { store, disarm, status, describe, scenarioOrThrow } from './store.js';
import { compute } from './compute.js';
import { drawAll, computeMap } from './draw.js';

/** With "into the surface wind" ticked, the disabled field shows the heading the planner chose. */
export function syncFinalHeading() {
  const input = $input('final-heading');
  input.disabled = store.state.final_heading.auto;
  if (store.state.final_heading.auto) {
    const p = store.flight?.initial_plan || store.plan;
    // Without a plan (an input to fix) the last heading stays shown.
    if (p && Number.isFinite(p.final_heading_deg)) input.value = String(Math.round(p.final_heading_deg));
  }
}

/** The release point in every form (#release-geo) and the release entry's inputs. */
export function renderReleaseGeo() {
  $('release-geo').textContent = releaseGeoText();
  refreshReleaseEntry();
}

export function checkCanopy() {
  const el = $('canopy-performance');
  try {
    const p = store.pp.glidePerformance(store.state.canopy.spec);
    el.textContent = `Glide angle ${p.glide_angle_deg.toFixed(1)}°, sink rate ${showSpeed(p.sink_rate_mps, 2)}, R_min ${showLength(p.min_turn_radius_m, 1)}, planning radius ${showLength(p.planning_turn_radius_m, 1)}, ${showLength(p.altitude_per_turn_m)} per full turn.`;
    return true;
  } catch (e) {
    if (!showCoreError(e)) el.textContent = describe(e);
    else el.textContent = '';
    return false;
  }
}

/** A core error: next to the input it names (when there is one) and in the run status. */
export function runError(e) {
  const message = describe(e);
  showCoreError(e);
  $('run-error').textContent = message;
}

export async function planNow(userAsked = false) {
  disarm('plan');
  const seq = ++store.resultSeq;
  const gen = store.inputGen;
  $('run-error').textContent = '';
  clearCoreErrors();
  let scenario;
  try {
    scenario = scenarioOrThrow();
  } catch (e) {
    store.plan = null;
    store.flight = null;
    if (userAsked || !store.windError) $('run-error').textContent = describe(e);
    showResults();
    return false;
  }
  $('panel-track').dataset.busy = 'plan';
  try {
    const answer = await compute('plan', { scenario });
    if (seq !== store.resultSeq) return false;
    store.plan = answer.plan;
    store.flight = null;
    store.replay = null;
    checkCanopy();
    $('panel-track').dataset.gen = String(gen);
    // The release map is cheap (41 × 41 in milliseconds): keep it in step with the scenario
    // (recomputed only when an input it depends on changed, not after every plan).
    computeMap();
  } catch (e) {
    if (seq !== store.resultSeq) return false;
    store.plan = null;
    store.flight = null;
    runError(e);
  }
  showResults();
  return Boolean(store.plan);
}

export function showResults() {
  delete $('panel-track').dataset.busy;
  markStale('panel-track', false);
  markStale('results', false);
  renderSummaries();
  drawAll();
  markFlight();
  $('panel-track').dataset.plan = store.plan ? store.plan.kind : '';
  const p = store.flight?.initial_plan || store.plan;
  $('panel-track').dataset.surfaceWindMs = p ? String(p.surface_wind_mps) : '';
}

/**
 * Simulates `scenario` in the compute worker and keeps the flight (and `replay`: which Monte Carlo
 * run it is, or null) unless a newer request (`seq`) has superseded it; returns the answer, or
 * null when superseded.
 * @param {import('./protocol.js').Scenario} scenario
 * @param {number} seq
 * @param {{ run: number, release: import('./protocol.js').Scenario['release'] } | null} replay
 */
async function flyAndKeep(scenario, seq, replay) {
  const answer = await compute('simulate', { scenario });
  if (seq !== store.resultSeq) return null;
  store.flight = answer.flight;
  // Baseline guidance flies without a plan: the plan view then shows the paper planner's for
  // comparison (the one the Plan button makes).
  store.plan = answer.flight.initial_plan || store.plan;
  store.replay = replay;
  return answer;
}

export async function simulateNow() {
  disarm('plan');
  const seq = ++store.resultSeq;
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
    const answer = await flyAndKeep(scenario, seq, null);
    if (!answer) return;
    status(`Simulated in ${(answer.elapsed_ms / 1000).toFixed(2)} s.`);
  } catch (e) {
    if (seq !== store.resultSeq) return;
    store.flight = null;
    status('The simulation stopped on an error.', true);
    runError(e);
  }
  showResults();
}

/** Facts about the shown flight as data attributes (read by the end-to-end tests). */
export function markFlight() {
  const panel = $('panel-track');
  panel.dataset.flight = store.flight ? 'true' : 'false';
  if (store.flight) {
    panel.dataset.missM = String(store.flight.miss_m);
    panel.dataset.landingNorthM = String(store.flight.landing_north_m);
    panel.dataset.landingEastM = String(store.flight.landing_east_m);
    panel.dataset.replay = store.replay ? String(store.replay.run) : '';
  } else {
    for (const k of ['missM', 'landingNorthM', 'landingEastM', 'replay']) delete panel.dataset[k];
  }
}

export async function showReplay(scenario, run) {
  const seq = ++store.resultSeq;
  status(`Simulating Monte Carlo run ${run + 1}…`);
  try {
    if (!(await flyAndKeep(scenario, seq, { run, release: scenario.release }))) return;
    status(`Showing Monte Carlo run ${run + 1}. Plan or simulate to return to the scenario.`);
  } catch (e) {
    if (seq !== store.resultSeq) return;
    $('mc-error').textContent = `Run ${run + 1}: ${describe(e)}`;
    status('');
    return;
  }
  showResults();
}

/**
 * η in plain words: the height to spare counted in full circles (eq. 65: (τ_f − τ_min) / τ_360).
 * @param {number} eta
 */
export function marginWords(eta) {
  if (!Number.isFinite(eta)) return 'not known';
  if (eta < 0) return 'out of reach: not enough height for the shortest way in';
  const turns = eta.toFixed(1);
  return `${turns} full circle${turns === '1.0' ? '' : 's'} of height to spare`;
}

export function summaryRows(el, rows) {
  replaceChildren(el, rows.filter(Boolean).map(([k, v]) => [h('dt', { text: k }), h('dd', { text: v })]));
}

export function renderSummaries() {
  const p = store.flight?.initial_plan || store.plan;
  if (p) {
    summaryRows($('plan-summary'), [
      ['Plan', `${p.kind.replace(/-/g, ' ')}${p.reachable === false ? ' (target out of reach)' : ''}`],
      targetRow(),
      ['Altitude margin η', `${fmt(p.altitude_margin, 2)} (${marginWords(p.altitude_margin)})`],
      p.word ? ['Dubins path', p.word] : null,
      ['Height to lose τ_f', showLength(p.tau_f_m)],
      ['Shortest way in uses τ_min', showLength(p.tau_min_m)],
      ['One full circle costs τ_360', showLength(p.tau_360_m)],
      ['Final heading', `${fmt(p.final_heading_deg, 0)}° true${store.state.final_heading.auto ? ' (into the surface wind)' : ''}`],
      ['Surface wind', `from ${fmt(p.surface_wind_from_deg, 0)}° at ${showSpeed(p.surface_wind_mps)}${p.wind_adjustment ? ' (after the wind speed cap)' : ''}`],
      p.wind_adjustment ? ['Winds changed', p.wind_adjustment.notice] : null,
      ['R_min / planning radius', `${showLength(p.min_turn_radius_m, 1)} / ${showLength(p.planning_turn_radius_m, 1)}`],
    ]);
  } else replaceChildren($('plan-summary'));
  if (store.flight) {
    summaryRows($('flight-summary'), [
      store.replay ? ['Showing', `Monte Carlo run ${store.replay.run + 1}`] : null,
      ['Miss distance', showLength(store.flight.miss_m, 1)],
      ['Landing', `${showLength(store.flight.landing_north_m, 1)} north, ${showLength(store.flight.landing_east_m, 1)} east${latLonSuffix(store.flight.landing_north_m, store.flight.landing_east_m)}`],
      ['Heading error', `${fmt(store.flight.heading_error_deg, 1)}° (flown ${fmt(store.flight.final_heading_deg, 0)}°, required ${fmt(store.flight.required_heading_deg, 0)}°)`],
      ['Touchdown', `${showSpeed(store.flight.touchdown_horizontal_mps)} horizontal, ${showSpeed(store.flight.touchdown_vertical_mps)} vertical`],
      ['Flight time', `${fmt(store.flight.flight_time_s, 1)} s`],
      ['Control travel', `bank ${fmt(store.flight.bank_travel_deg, 0)}°, brake ${fmt(store.flight.brake_travel, 2)} of full`],
    ]);
  } else replaceChildren($('flight-summary'));
  syncFinalHeading();
}

// @ts-check
// The Monte Carlo panel: runs a campaign in Web Workers with progress and cancel, draws the
// landing scatter (R_min, 2 R_min, CEP50, CEP90, covariance ellipse), fills the statistics table,
// and replays a run when its landing is clicked. A campaign runs over every worker whose package
// has loaded (one per core): its runs are cut into blocks handed to whichever worker is free
// (mc-schedule.js), the worker with block 0 merges the others (protocol.js), and the result is
// the unsplit campaign's exactly (runs depend only on the seed and run number).

import { h, $, replaceChildren, markStale, $button, $canvas, $input, $progress, $table } from './dom.js';
import { Plot } from './plot.js';
import { scatterView } from './scale.js';
import { Schedule } from './mc-schedule.js';
import { scatterText } from './alt-text.js';
import { factor, unitLabel } from './units.js';

/** The χ²-scaled ellipse of a 2-D covariance (x variance, y variance, covariance) about (mx, my). */
export function ellipseFromMoments(mx, my, sxx, syy, sxy, chi2 = 5.991) {
  if (![mx, my, sxx, syy, sxy].every(Number.isFinite)) return null;
  const mid = (sxx + syy) / 2;
  const d = Math.sqrt(((sxx - syy) / 2) ** 2 + sxy ** 2);
  const l1 = mid + d;
  const l2 = Math.max(mid - d, 0);
  const angle = 0.5 * Math.atan2(2 * sxy, sxx - syy);
  const k = Math.sqrt(chi2);
  return { cx: mx, cy: my, rx: k * Math.sqrt(l1), ry: k * Math.sqrt(l2), angle };
}

/**
 * The per-run columns of a Statistics object: landing north/east (m), the run number of each row
 * and whether the row's drop failed.
 */
export function landings(s) {
  return {
    north: s.north_m,
    east: s.east_m,
    runOf: (i) => s.run[i],
    failed: (i) => s.failed[i] !== 0,
  };
}

export function failedCount(s) {
  return s.failed_runs;
}

/** What a campaign's release_dispersion means, in words. */
function releaseText(r, len) {
  if (!r) return '–';
  const heading = r.random_heading ? 'random heading' : null;
  if (r.kind === 'paper-square') return `paper protocol: square ±${len(r.half_width_m)} about the target (wind-fixed)${heading ? `, ${heading}` : ''}`;
  return `around the release: σ ${len(r.sigma_north_m)} north, ${len(r.sigma_east_m)} east, ${heading || `heading σ ${r.heading_sigma_deg}°`}`;
}

/** Most campaign workers (one per core the browser reports, at most this many). */
const MAX_WORKERS = 16;

/**
 * @typedef {import('./protocol.js').FromWorker} FromWorker
 * @typedef {import('./protocol.js').ToWorker} ToWorker
 * @typedef {import('./protocol.js').CampaignRecords} CampaignRecords
 * @typedef {import('./protocol.js').Statistics} Statistics
 * @typedef {import('./protocol.js').Scenario} Scenario
 * @typedef {import('./protocol.js').CampaignSpec} CampaignSpec
 * @typedef {{ id: number, t0: number, total: number, scenario: Scenario, campaign: CampaignSpec,
 *   schedule: Schedule<CampaignRecords>, merging: boolean }} Running
 */

export class MonteCarloPanel {
  /**
   * @param {{ getScenario: () => Scenario, getCampaign: () => CampaignSpec,
   *   onReplay: (scenario: Scenario, run: number) => void }} deps getScenario() throws when the
   *   inputs are invalid; onReplay simulates and shows one run.
   */
  constructor(deps) {
    this.deps = deps;
    this.id = 0;
    /** @type {Running | null} */
    this.running = null;
    /** @type {Statistics | null} */
    this.stats = null;
    /** @type {CampaignSpec | null} */
    this.campaign = null;
    /** @type {number | null} */
    this.selected = null;
    /** @type {string | null} why no worker can run campaigns (every one failed to load) */
    this.loadError = null;
    /** @type {Map<number, number>} replay request id → run */
    this.pendingReplay = new Map();
    /** @type {number | null} the worker holding the last campaign (it serves the replays) */
    this.replayWorker = null;
    this.plot = new Plot($canvas('view-scatter'), {
      equalAspect: true,
      zoom: true,
      scaleBar: unitLabel('length'),
      title: 'Landings around the target',
      onPick: ({ layer, index }) => {
        if (layer.runs) this.replay(layer.runs[index]);
      },
    });
    this.plot.set([], { empty: 'Run a Monte Carlo campaign to see the landings' });
    // One worker per core; each joins campaigns once its package has loaded (a campaign started
    // before then hands it blocks when it is ready).
    const cores = Math.min(MAX_WORKERS, Math.max(1, navigator.hardwareConcurrency || 1));
    /** @type {Set<number>} workers whose package has loaded */
    this.readyWorkers = new Set();
    /** @type {Set<number>} workers that failed */
    this.failedWorkers = new Set();
    this.workers = Array.from({ length: cores }, (_, k) => this.#spawn(k));
    $('btn-mc-run').addEventListener('click', () => this.run());
    $('btn-mc-cancel').addEventListener('click', () => this.cancel());
    $('btn-mc-replay').addEventListener('click', () => {
      const n = Number($input('mc-replay-run').value);
      const runs = this.stats ? this.stats.run.length : 0; // every run, landed or failed
      if (!this.stats || !Number.isInteger(n) || n < 1 || n > runs) {
        $('mc-error').textContent = this.stats ? `Replay: choose a run from 1 to ${runs}.` : 'Replay: run a campaign first.';
        return;
      }
      $('mc-error').textContent = '';
      this.replay(n - 1);
    });
  }

  run() {
    $('mc-error').textContent = '';
    let scenario;
    let campaign;
    try {
      scenario = this.deps.getScenario();
      campaign = this.deps.getCampaign();
    } catch (e) {
      this.#fail(e instanceof Error ? e.message : String(e));
      return;
    }
    if (this.loadError) {
      this.#fail(this.loadError);
      return;
    }
    const id = ++this.id;
    const runs = campaign.runs ?? 0;
    this.running = {
      id,
      t0: performance.now(),
      total: runs,
      scenario,
      campaign,
      schedule: new Schedule(runs, this.workers.length),
      merging: false,
    };
    this.stats = null;
    this.campaign = campaign;
    this.selected = null;
    markStale('panel-mc', false);
    $button('btn-mc-run').disabled = true;
    $button('btn-mc-cancel').disabled = false;
    $button('btn-mc-csv').disabled = true;
    $button('btn-mc-replay').disabled = true;
    const bar = $progress('mc-progress');
    bar.max = runs;
    bar.value = 0;
    this.#status(`Running 0 of ${runs}…`);
    $('panel-mc').dataset.state = 'running';
    $('panel-mc').dataset.blocks = String(this.running.schedule.count);
    for (const k of [...this.readyWorkers].sort((a, b) => a - b)) this.#handOut(k);
  }

  /** Gives worker `k` the next block of the running campaign, if it is free and one is left. */
  #handOut(k) {
    const r = this.running;
    if (!r || r.merging || r.schedule.busyWorkers().has(k)) return;
    const block = r.schedule.take(k);
    if (block) this.#post(k, { type: 'block', id: r.id, scenario: r.scenario, campaign: r.campaign, block });
  }

  /** @param {number} k @param {ToWorker} msg */
  #post(k, msg) {
    this.workers[k].postMessage(msg);
  }

  /** Worker `k` (loads the package itself; reports with its index). */
  #spawn(k) {
    const w = new Worker(new URL('./montecarlo-worker.js', import.meta.url), { type: 'module' });
    w.onmessage = (e) => this.#message(e.data, k);
    w.onerror = (e) => this.#workerFailed(k, `the Monte Carlo worker failed: ${e.message || 'unknown error'}`);
    return w;
  }

  /** Worker `k` cannot run (its package did not load, or it crashed). */
  #workerFailed(k, message) {
    this.readyWorkers.delete(k);
    this.failedWorkers.add(k);
    $('panel-mc').dataset.workers = String(this.readyWorkers.size);
    if (this.failedWorkers.size === this.workers.length) this.loadError = message;
    const r = this.running;
    // A block (or the keeper's block 0) lost with the worker: the campaign cannot complete.
    if (r && (r.schedule.busyWorkers().has(k) || r.schedule.keeper === k || this.loadError)) this.#fail(message);
  }

  #cancelWorkers(running) {
    for (const k of running.schedule.workersUsed) this.#post(k, { type: 'cancel', id: running.id });
  }

  cancel() {
    if (!this.running) return;
    this.#cancelWorkers(this.running);
    $button('btn-mc-cancel').disabled = true;
    this.#status('Cancelling…');
  }

  /** Forgets the campaign shown (a reset to the defaults): no scatter, table or export left. */
  clear() {
    this.cancel();
    this.running = null;
    this.stats = null;
    this.campaign = null;
    this.selected = null;
    this.#finish();
    markStale('panel-mc', false);
    $button('btn-mc-csv').disabled = true;
    $button('btn-mc-replay').disabled = true;
    $progress('mc-progress').value = 0;
    this.#status('');
    $('mc-error').textContent = '';
    $('panel-mc').dataset.state = 'idle';
    this.draw();
    this.table();
  }

  replay(run) {
    if (!Number.isInteger(run) || this.replayWorker === null) return;
    this.selected = run;
    this.draw();
    const id = ++this.id;
    this.pendingReplay.set(id, run);
    this.#post(this.replayWorker, { type: 'runScenario', id, run });
  }

  #status(text) {
    $('mc-status').textContent = text;
  }

  #fail(message) {
    $('mc-error').textContent = message;
    if (this.running) this.#cancelWorkers(this.running);
    this.#finish();
    $('panel-mc').dataset.state = 'error';
  }

  #finish() {
    this.running = null;
    $button('btn-mc-run').disabled = false;
    $button('btn-mc-cancel').disabled = true;
  }

  #showProgress() {
    const r = this.running;
    if (!r) return;
    const done = r.schedule.doneRuns();
    $progress('mc-progress').max = r.total;
    $progress('mc-progress').value = done;
    $('panel-mc').dataset.progress = `${done}/${r.total}`;
    this.#status(`Running ${done} of ${r.total}…`);
  }

  /** After block `block` finished on worker `k`: the next block to `k`, or the merge when all are in. */
  #blockFinished(k, block, records) {
    const r = /** @type {Running} */ (this.running);
    r.schedule.done(block, records);
    this.#showProgress();
    if (!r.schedule.complete()) {
      this.#handOut(k);
      return;
    }
    r.merging = true;
    this.#post(/** @type {number} */ (r.schedule.keeper), { type: 'merge', id: r.id, records: r.schedule.records });
  }

  /**
   * @param {FromWorker} msg
   * @param {number} k
   */
  #message(msg, k) {
    if (msg.type === 'ready') {
      this.readyWorkers.add(k);
      $('panel-mc').dataset.workers = String(this.readyWorkers.size);
      if (k === 0) $('panel-mc').dataset.worker = 'ready';
      this.#handOut(k);
      return;
    }
    if (msg.type === 'scenario') {
      const run = this.pendingReplay.get(msg.id);
      this.pendingReplay.delete(msg.id);
      if (run !== undefined) this.deps.onReplay(msg.scenario, run);
      return;
    }
    if (msg.type === 'error') {
      if (msg.id !== null && this.pendingReplay.has(msg.id)) {
        this.pendingReplay.delete(msg.id);
        $('mc-error').textContent = msg.message;
        return;
      }
      if (msg.id === null) this.#workerFailed(k, msg.message);
      else if (msg.id === this.running?.id) this.#fail(msg.message);
      return;
    }
    const r = this.running;
    if (!r || !('id' in msg) || msg.id !== r.id) return;
    if (msg.type === 'progress') {
      r.schedule.progress(msg.block, msg.done);
      this.#showProgress();
    } else if (msg.type === 'blockDone') {
      this.#blockFinished(k, msg.block, null);
    } else if (msg.type === 'records') {
      this.#blockFinished(k, msg.block, msg.records);
    } else if (msg.type === 'cancelled') {
      const done = r.schedule.doneRuns();
      this.#cancelWorkers(r);
      this.#finish();
      this.#status(`Cancelled after ${done} of ${r.total} runs.`);
      $('panel-mc').dataset.state = 'cancelled';
    } else if (msg.type === 'done') {
      const workers = r.schedule.workersUsed.size;
      const blocks = r.schedule.count;
      const elapsed = performance.now() - r.t0;
      this.#finish();
      this.replayWorker = k;
      this.stats = msg.stats;
      $progress('mc-progress').value = $progress('mc-progress').max;
      const failed = failedCount(msg.stats);
      const on = workers > 1 ? ` on ${workers} workers (${blocks} blocks)` : '';
      this.#status(`${msg.stats.runs} runs in ${(elapsed / 1000).toFixed(2)} s${on}${failed ? `, ${failed} failed` : ''}. Click a landing to replay it.`);
      $('mc-status').dataset.elapsedMs = String(Math.round(elapsed));
      $('panel-mc').dataset.state = 'done';
      $('panel-mc').dataset.unreachable = String(msg.stats.unreachable_runs);
      $('panel-mc').dataset.workersUsed = String(workers);
      $button('btn-mc-csv').disabled = false;
      $button('btn-mc-replay').disabled = false;
      $input('mc-replay-run').max = String(msg.stats.run.length);
      this.draw();
      this.table();
    }
  }

  /** Redraws the scatter (after a result, a selection or a unit change). */
  draw() {
    const s = this.stats;
    this.plot.opts.scaleBar = unitLabel('length');
    $('view-scatter').setAttribute('aria-label', scatterText({ stats: s }));
    if (!s) {
      $('mc-outside').textContent = '';
      delete $('view-scatter').dataset.landings;
      delete $('view-scatter').dataset.outside;
      this.plot.set([], { empty: 'Run a Monte Carlo campaign to see the landings', xLabel: '', yLabel: '' });
      return;
    }
    const L = factor('length');
    const xs = [];
    const ys = [];
    const runs = [];
    const { north, east, runOf, failed } = landings(s);
    for (let i = 0; i < north.length; i++) {
      if (failed(i) || !Number.isFinite(north[i]) || !Number.isFinite(east[i])) continue;
      xs.push(east[i] * L);
      ys.push(north[i] * L);
      runs.push(runOf(i));
    }
    const u = unitLabel('length');
    /** @type {import('./scale.js').Layer[]} */
    const circles = [
      { type: 'circle', cx: 0, cy: 0, r: s.rmin_m * L, color: '#555', dash: [4, 3], width: 1, label: `R_min ${(s.rmin_m * L).toFixed(0)} ${u}` },
      { type: 'circle', cx: 0, cy: 0, r: 2 * s.rmin_m * L, color: '#999', dash: [8, 4], width: 1, label: `2 R_min` },
      { type: 'circle', cx: 0, cy: 0, r: s.cep50_m * L, color: '#1e9e50', width: 2, label: `CEP50 ${(s.cep50_m * L).toFixed(1)} ${u}` },
      { type: 'circle', cx: 0, cy: 0, r: s.cep90_m * L, color: '#d35400', width: 2, label: `CEP90 ${(s.cep90_m * L).toFixed(1)} ${u}` },
    ];
    // The campaign's own mean and covariance [nn, ne, ee] (x = east, y = north here).
    const [mn, me] = s.mean_landing_m;
    const [cnn, cne, cee] = s.landing_covariance_m2;
    const ell = ellipseFromMoments(me * L, mn * L, cee * L * L, cnn * L * L, cne * L * L);
    if (ell) circles.push({ type: 'ellipse', ...ell, color: '#8e44ad', width: 1.5, dash: [6, 3], label: '95 % covariance ellipse' });
    const sel = this.selected === null ? null : runs.indexOf(this.selected);
    $('view-scatter').dataset.landings = String(xs.length);
    // The circles are drawn over the landings (a dense cloud hid them), then the target.
    /** @type {import('./scale.js').Layer[]} */
    const layers = [
      { type: 'points', x: xs, y: ys, r: 3.5, color: '#1f6fd1', hit: true, runs, highlight: sel !== null && sel >= 0 ? sel : null, label: `landings (${xs.length})` },
      ...circles,
      { type: 'points', x: [0], y: [0], r: 5, shape: 'target', color: '#b3261e', width: 2, label: 'target' },
    ];
    const view = scatterView(xs, ys, s.cep90_m * L, 2 * s.rmin_m * L);
    $('view-scatter').dataset.outside = String(view.outside);
    $('mc-outside').textContent = view.outside ? `${view.outside} of ${xs.length} landings lie beyond the view, which is sized for the CEP circles: zoom out (wheel, − key) to see them.` : '';
    const bounds = { x0: -view.half, x1: view.half, y0: -view.half, y1: view.half };
    this.plot.set(layers, { xLabel: `east of target (${u})`, yLabel: `north of target (${u})`, keepView: false, bounds, pad: 0 });
  }

  /** Fills the statistics table. */
  table() {
    const s = this.stats;
    const body = $table('mc-stats').tBodies[0];
    if (!s) {
      body.replaceChildren();
      return;
    }
    const L = factor('length');
    const u = unitLabel('length');
    const len = (v) => (Number.isFinite(v) ? `${(v * L).toFixed(1)} ${u}` : '–');
    const frac = (v) => {
      if (!Number.isFinite(v)) return '–';
      return v <= 1 ? `${(v * 100).toFixed(0)} %` : String(v);
    };
    const degs = (v) => (Number.isFinite(v) ? `${v.toFixed(1)}°` : '–');
    const speed = (v) => (Number.isFinite(v) ? `${(v * factor('speed')).toFixed(2)} ${unitLabel('speed')}` : '–');
    const rows = [
      ['Drops start', releaseText(this.campaign?.release_dispersion, len)],
      ['Runs', String(s.runs)],
      ['Failed', String(failedCount(s))],
      ['Target out of reach at release (η < 0)', `${s.unreachable_runs} of ${s.run.length}`],
      ['Miss distance, mean', len(s.miss_mean_m)],
      ['Miss distance, median', len(s.miss_median_m)],
      ['Miss distance, 90th percentile', len(s.miss_p90_m)],
      ['Miss distance, max', len(s.miss_max_m)],
      ['CEP50', len(s.cep50_m)],
      ['CEP90', len(s.cep90_m)],
      ['Within R_min', frac(s.within_rmin)],
      ['Within 2 R_min', frac(s.within_2rmin)],
      ['Heading error, mean', degs(s.heading_error_mean_deg)],
      ['Heading error, max', degs(s.heading_error_max_deg)],
      ['R_min', len(s.rmin_m)],
      ['Touchdown horizontal, mean', speed(s.touchdown_horizontal_mean_mps)],
      ['Touchdown vertical, mean', speed(s.touchdown_vertical_mean_mps)],
      ['Control travel per drop, mean', `bank ${degs(s.bank_travel_mean_deg)}, brake ${Number.isFinite(s.brake_travel_mean) ? s.brake_travel_mean.toFixed(2) : '–'} of full`],
      ['Mean landing (north, east)', `${len(s.mean_landing_m[0])}, ${len(s.mean_landing_m[1])}`],
    ];
    replaceChildren(
      body,
      rows.map(([k, v]) => h('tr', {}, h('th', { scope: 'row', text: k }), h('td', { text: v }))),
    );
    if (s.failures?.length) {
      body.appendChild(h('tr', {}, h('th', { scope: 'row', text: 'First failure' }), h('td', { text: `run ${s.failures[0].run + 1}: ${s.failures[0].error}` })));
    }
  }
}

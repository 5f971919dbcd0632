// @ts-check
// Web Worker: runs the wasm package off the page's thread — blocks of Monte Carlo campaigns in
// chunks with progress and cancel, and single plans, simulations, release maps, CARPs and reach
// maps. The page starts one worker for those and one per core for campaigns, so a campaign never
// delays a plan. The messages, and how a campaign's blocks are flown and merged, are in
// protocol.js.

import { loadPackage } from './pkg.js';

/**
 * @typedef {import('./protocol.js').ToWorker} ToWorker
 * @typedef {import('./protocol.js').FromWorker} FromWorker
 * @typedef {import('./protocol.js').BlockRequest} BlockRequest
 * @typedef {import('./protocol.js').MergeRequest} MergeRequest
 * @typedef {import('./protocol.js').ReachRequest} ReachRequest
 * @typedef {import('./protocol.js').ErrorFields} ErrorFields
 * @typedef {InstanceType<import('./pkg.js').Pkg['MonteCarlo']>} MonteCarlo
 */

const CHUNK_MS = 40;
/** @type {import('./pkg.js').Pkg | null} */
let pp = null;

/** @param {FromWorker} msg */
const post = (msg) => postMessage(msg);

/**
 * A ParafoilError's fields as plain data.
 * @param {unknown} e
 * @returns {ErrorFields | null}
 */
function errorFields(e) {
  if (!e || typeof e !== 'object' || !('code' in e) || typeof e.code !== 'string') return null;
  const f = /** @type {{ code: string, path?: string, line?: number, column?: number, reason?: string, message?: string }} */ (e);
  return { code: f.code, path: f.path ?? null, line: f.line ?? null, column: f.column ?? null, reason: f.reason ?? f.message ?? '' };
}

/** @type {MonteCarlo | null} the whole campaign last merged here (kept for replays) */
let campaign = null;
/** @type {{ id: number, mc: MonteCarlo, t0: number } | null} block 0 of the campaign flying now, if this worker got it */
let keeper = null;
/** @type {number | null} */
let cancelId = null;
const ready = loadPackage().then(
  (mod) => {
    pp = mod;
    post({ type: 'ready', version: mod.version() });
  },
  (e) => post({ type: 'error', id: null, message: e instanceof Error ? e.message : String(e), error: errorFields(e) }),
);

const yieldToMessages = () => new Promise((resolve) => setTimeout(resolve, 0));

/** Lets go of a keeper that belongs to no running campaign. */
function dropKeeper() {
  keeper?.mc.free();
  keeper = null;
}

/**
 * Flies one block of a campaign, in chunks (progress between them, cancel checked).
 * @param {import('./pkg.js').Pkg} pp
 * @param {BlockRequest} msg
 */
async function flyBlock(pp, { id, scenario, campaign: settings, block }) {
  const t0 = performance.now();
  if (keeper && keeper.id !== id) dropKeeper();
  const mc = new pp.MonteCarlo(scenario, settings);
  let held = false;
  try {
    mc.shard(block.index, block.count);
    let status = mc.progress();
    post({ type: 'progress', id, block: block.index, done: 0, total: status.total });
    while (!status.finished) {
      const start = performance.now();
      do status = mc.step(1);
      while (!status.finished && performance.now() - start < CHUNK_MS);
      post({ type: 'progress', id, block: block.index, done: status.done, total: status.total });
      if (status.finished) break;
      await yieldToMessages();
      if (cancelId === id) {
        post({ type: 'cancelled', id });
        return;
      }
    }
    if (block.index === 0) {
      keeper = { id, mc, t0 };
      held = true;
      post({ type: 'blockDone', id, block: 0, keeper: true });
    } else if (keeper && keeper.id === id) {
      keeper.mc.merge(mc.records());
      post({ type: 'blockDone', id, block: block.index, keeper: false });
    } else {
      post({ type: 'records', id, block: block.index, records: mc.records() });
    }
  } finally {
    if (!held) mc.free();
  }
}

/**
 * The keeper: merges the other workers' records and reports the whole campaign.
 * @param {MergeRequest} msg
 */
function merge({ id, records }) {
  if (!keeper || keeper.id !== id) throw new Error('this worker holds no block 0 of that campaign');
  const { mc, t0 } = keeper;
  keeper = null;
  try {
    for (const r of records) mc.merge(r);
  } catch (e) {
    mc.free();
    throw e;
  }
  if (campaign) campaign.free();
  campaign = mc;
  post({ type: 'done', id, stats: mc.result(), elapsed_ms: performance.now() - t0 });
}

/** @type {number | null} the reach map being computed; a newer request or a cancel replaces it */
let reachId = null;

/**
 * A probability-of-reach map in chunks of rows, with progress between them.
 * @param {import('./pkg.js').Pkg} pp
 * @param {ReachRequest} msg
 */
async function reach(pp, { id, scenario, spec }) {
  reachId = id;
  const t0 = performance.now();
  const job = new pp.ReachMap(scenario, spec);
  try {
    for (;;) {
      const start = performance.now();
      let p;
      do p = job.step(1);
      while (!p.finished && performance.now() - start < CHUNK_MS);
      post({ type: 'reachProgress', id, rows_done: p.rows_done, rows: p.rows });
      if (p.finished) break;
      await yieldToMessages();
      if (reachId !== id || cancelId === id) {
        post({ type: 'reachCancelled', id });
        return;
      }
    }
    post({ type: 'reach', id, result: job.result(), elapsed_ms: performance.now() - t0 });
  } finally {
    job.free();
  }
}

onmessage = async (event) => {
  /** @type {ToWorker} */
  const msg = event.data;
  if (!msg || typeof msg !== 'object') return;
  if (msg.type === 'cancel') {
    cancelId = msg.id;
    // A keeper waiting for records that will not come: let go of it now.
    if (keeper && keeper.id === msg.id) dropKeeper();
    return;
  }
  await ready;
  if (!pp) return;
  try {
    const t0 = performance.now();
    const elapsed = () => performance.now() - t0;
    switch (msg.type) {
      case 'block':
        await flyBlock(pp, msg);
        break;
      case 'merge':
        merge(msg);
        break;
      case 'runScenario':
        if (!campaign) throw new Error('no Monte Carlo campaign to replay');
        post({ type: 'scenario', id: msg.id, scenario: campaign.runScenario(msg.run) });
        break;
      case 'plan':
        post({ type: 'plan', id: msg.id, plan: pp.plan(msg.scenario), elapsed_ms: elapsed() });
        break;
      case 'simulate':
        post({ type: 'flight', id: msg.id, flight: pp.simulate(msg.scenario), elapsed_ms: elapsed() });
        break;
      case 'carp':
        post({ type: 'carp', id: msg.id, carp: pp.carp(msg.scenario), elapsed_ms: elapsed() });
        break;
      case 'reach':
        await reach(pp, msg);
        break;
      case 'map':
        post({ type: 'map', id: msg.id, map: pp.marginMap(msg.scenario, msg.params), elapsed_ms: elapsed() });
        break;
    }
  } catch (e) {
    post({ type: 'error', id: msg.id, message: e instanceof Error ? e.message : String(e), error: errorFields(e) });
  }
};

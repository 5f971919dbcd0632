// @ts-check
// Web Worker: runs the wasm package off the page's thread — Monte Carlo campaigns in chunks with
// progress and cancel, and single plans, simulations and release maps. The page starts one for
// plans and one or more for campaigns, so a campaign never delays a plan. A campaign split over
// several workers gives each a shard ({index, count}); the shards other than 0 send their
// records, shard 0 waits for them ('shardDone'), merges them ('merge') and reports the result.
// Messages in:  {type:'run', id, scenario, campaign, shard?} | {type:'merge', id, records} |
//               {type:'cancel', id} | {type:'runScenario', id, run} |
//               {type:'plan' | 'simulate', id, scenario} | {type:'map', id, scenario, params} |
//               {type:'carp', id, scenario} | {type:'reach', id, scenario, spec} (a newer
//               'reach' or a 'cancel' of its id stops the one running)
// Messages out: {type:'ready', version} | {type:'progress', id, done, total} |
//               {type:'done', id, stats, elapsed_ms} | {type:'shardDone', id} |
//               {type:'records', id, records} | {type:'cancelled', id, done, total} |
//               {type:'scenario', id, scenario} | {type:'plan', id, plan, elapsed_ms} |
//               {type:'flight', id, flight, elapsed_ms} | {type:'map', id, map, elapsed_ms} |
//               {type:'carp', id, carp, elapsed_ms} |
//               {type:'reachProgress', id, rows_done, rows} | {type:'reach', id, result, elapsed_ms} |
//               {type:'reachCancelled', id} | {type:'error', id, message}

import { loadPackage } from './pkg.js';

const CHUNK_MS = 40;
let pp = null;
/** A ParafoilError's fields as plain data (structured clone keeps only an Error's message). */
function errorFields(e) {
  if (!e || typeof e.code !== 'string') return null;
  return { code: e.code, path: e.path ?? null, line: e.line ?? null, column: e.column ?? null, reason: e.reason ?? e.message };
}

let campaign = null; // the MonteCarlo object of the last campaign (kept for replays)
let pending = null; // {id, mc, t0}: shard 0 of a split campaign, waiting for the other records
let cancelId = null;
const ready = loadPackage().then(
  (mod) => {
    pp = mod;
    postMessage({ type: 'ready', version: mod.version() });
  },
  (e) => postMessage({ type: 'error', id: null, message: e.message, error: errorFields(e) }),
);

const yieldToMessages = () => new Promise((resolve) => setTimeout(resolve, 0));

let activeId = null;

/** Keeps `mc` as the campaign that replays run from (freeing the previous one). */
function keep(mc) {
  if (campaign && campaign !== mc) campaign.free();
  campaign = mc;
}

async function run({ id, scenario, campaign: settings, shard }) {
  activeId = id;
  const t0 = performance.now();
  if (pending) {
    pending.mc.free();
    pending = null;
  }
  const mc = new pp.MonteCarlo(scenario, settings);
  const split = shard && shard.count > 1;
  let kept = false;
  try {
    if (split) mc.shard(shard.index, shard.count);
    let status = mc.progress();
    postMessage({ type: 'progress', id, done: 0, total: status.total });
    for (;;) {
      const start = performance.now();
      do status = mc.step(1);
      while (!status.finished && performance.now() - start < CHUNK_MS);
      postMessage({ type: 'progress', id, done: status.done, total: status.total });
      if (status.finished) break;
      await yieldToMessages();
      if (cancelId === id || activeId !== id) {
        postMessage({ type: 'cancelled', id, done: status.done, total: status.total });
        return;
      }
    }
    if (!split) {
      const stats = mc.result();
      keep(mc);
      kept = true;
      postMessage({ type: 'done', id, stats, elapsed_ms: performance.now() - t0 });
    } else if (shard.index === 0) {
      pending = { id, mc, t0 };
      kept = true;
      postMessage({ type: 'shardDone', id });
    } else {
      postMessage({ type: 'records', id, records: mc.records() });
    }
  } finally {
    if (!kept) mc.free();
  }
}

/** Shard 0: merges the other shards' records and reports the whole campaign. */
function merge({ id, records }) {
  if (!pending || pending.id !== id) throw new Error('no campaign shard is waiting for these records');
  const { mc, t0 } = pending;
  pending = null;
  try {
    for (const r of records) mc.merge(r);
  } catch (e) {
    mc.free();
    throw e;
  }
  keep(mc);
  postMessage({ type: 'done', id, stats: mc.result(), elapsed_ms: performance.now() - t0 });
}

let reachId = null; // the reach map being computed; a newer request or a cancel replaces it

/** A probability-of-reach map in chunks of rows, with progress between them. */
async function reach({ id, scenario, spec }) {
  reachId = id;
  const t0 = performance.now();
  const job = new pp.ReachMap(scenario, spec);
  try {
    for (;;) {
      const start = performance.now();
      let p;
      do p = job.step(1);
      while (!p.finished && performance.now() - start < CHUNK_MS);
      postMessage({ type: 'reachProgress', id, rows_done: p.rows_done, rows: p.rows });
      if (p.finished) break;
      await yieldToMessages();
      if (reachId !== id || cancelId === id) {
        postMessage({ type: 'reachCancelled', id });
        return;
      }
    }
    postMessage({ type: 'reach', id, result: job.result(), elapsed_ms: performance.now() - t0 });
  } finally {
    job.free();
  }
}

onmessage = async (event) => {
  const msg = event.data;
  if (!msg || typeof msg !== 'object') return;
  if (msg.type === 'cancel') {
    cancelId = msg.id;
    // Shard 0 waiting for records that will not come: let go of it now.
    if (pending && pending.id === msg.id) {
      pending.mc.free();
      pending = null;
    }
    return;
  }
  await ready;
  if (!pp) return;
  try {
    if (msg.type === 'run') await run(msg);
    else if (msg.type === 'merge') merge(msg);
    else if (msg.type === 'runScenario') {
      if (!campaign) throw new Error('no Monte Carlo campaign to replay');
      postMessage({ type: 'scenario', id: msg.id, scenario: campaign.runScenario(msg.run) });
    } else if (msg.type === 'plan') {
      const t0 = performance.now();
      const plan = pp.plan(msg.scenario);
      postMessage({ type: 'plan', id: msg.id, plan, elapsed_ms: performance.now() - t0 });
    } else if (msg.type === 'simulate') {
      const t0 = performance.now();
      const flight = pp.simulate(msg.scenario);
      postMessage({ type: 'flight', id: msg.id, flight, elapsed_ms: performance.now() - t0 });
    } else if (msg.type === 'carp') {
      const t0 = performance.now();
      const carp = pp.carp(msg.scenario);
      postMessage({ type: 'carp', id: msg.id, carp, elapsed_ms: performance.now() - t0 });
    } else if (msg.type === 'reach') {
      await reach(msg);
    } else if (msg.type === 'map') {
      const t0 = performance.now();
      const map = pp.marginMap(msg.scenario, msg.params);
      postMessage({ type: 'map', id: msg.id, map, elapsed_ms: performance.now() - t0 });
    }
  } catch (e) {
    postMessage({ type: 'error', id: msg.id, message: e instanceof Error ? e.message : String(e), error: errorFields(e) });
  }
};

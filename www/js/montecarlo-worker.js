// Web Worker: runs the wasm package off the page's thread — Monte Carlo campaigns in chunks with
// progress and cancel, and single plans, simulations and release maps. The page starts two: one
// for campaigns, one for the rest, so a campaign never delays a plan.
// Messages in:  {type:'run', id, scenario, campaign} | {type:'cancel', id} |
//               {type:'runScenario', id, run} | {type:'plan' | 'simulate', id, scenario} |
//               {type:'map', id, scenario, params}
// Messages out: {type:'ready', version} | {type:'progress', id, done, total} |
//               {type:'done', id, stats, elapsed_ms} | {type:'cancelled', id, done, total} |
//               {type:'scenario', id, scenario} | {type:'plan', id, plan, elapsed_ms} |
//               {type:'flight', id, flight, elapsed_ms} | {type:'map', id, map, elapsed_ms} |
//               {type:'error', id, message}

import { loadPackage } from './pkg.js';

const CHUNK_MS = 40;
let pp = null;
let campaign = null; // the MonteCarlo object of the last campaign (kept for replays)
let cancelId = null;
const ready = loadPackage().then(
  (mod) => {
    pp = mod;
    postMessage({ type: 'ready', version: mod.version() });
  },
  (e) => postMessage({ type: 'error', id: null, message: e.message }),
);

const yieldToMessages = () => new Promise((resolve) => setTimeout(resolve, 0));

let activeId = null;

async function run({ id, scenario, campaign: settings }) {
  activeId = id;
  const t0 = performance.now();
  const mc = new pp.MonteCarlo(scenario, settings);
  let kept = false;
  try {
    let status = { done: 0, total: settings.runs, finished: false };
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
    const stats = mc.result();
    if (campaign) campaign.free();
    campaign = mc;
    kept = true;
    postMessage({ type: 'done', id, stats, elapsed_ms: performance.now() - t0 });
  } finally {
    if (!kept) mc.free();
  }
}

onmessage = async (event) => {
  const msg = event.data;
  if (!msg || typeof msg !== 'object') return;
  if (msg.type === 'cancel') {
    cancelId = msg.id;
    return;
  }
  await ready;
  if (!pp) return;
  try {
    if (msg.type === 'run') await run(msg);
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
    } else if (msg.type === 'map') {
      const t0 = performance.now();
      const map = pp.marginMap(msg.scenario, msg.params);
      postMessage({ type: 'map', id: msg.id, map, elapsed_ms: performance.now() - t0 });
    }
  } catch (e) {
    postMessage({ type: 'error', id: msg.id, message: e?.message || String(e) });
  }
};

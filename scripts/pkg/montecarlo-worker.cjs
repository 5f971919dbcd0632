// parafoil-planner: one worker of runMonteCarlo's pool (Node worker_threads; copied into node/ by
// scripts/write-pkg-entries.mjs). Flies shard `index` of `count` (runs index, index + count, …)
// in chunks, posting its progress after each, then its records; any error is posted as a
// ParafoilError's toJSON(). The pool ends a worker by terminate() (cancel), never by message.
'use strict';
const { parentPort, workerData } = require('node:worker_threads');
const pkg = require('./parafoil_planner.js');

const { scenario, campaign, index, count, chunk } = workerData;
let mc;
try {
  mc = new pkg.MonteCarlo(scenario, campaign);
  mc.shard(index, count);
  let progress = mc.progress();
  parentPort.postMessage({ type: 'progress', index, done: progress.done, total: progress.total });
  while (!progress.finished) {
    progress = mc.step(chunk);
    parentPort.postMessage({ type: 'progress', index, done: progress.done, total: progress.total });
  }
  parentPort.postMessage({ type: 'records', index, records: mc.records() });
} catch (e) {
  const error = e instanceof pkg.ParafoilError ? e.toJSON() : { message: String(e && e.message ? e.message : e), code: 'internal' };
  parentPort.postMessage({ type: 'error', index, error });
} finally {
  if (mc) mc.free();
}

// parafoil-planner: runMonteCarlo, the Promise API of a Monte Carlo campaign over a pool of
// Node worker_threads (copied into node/ by scripts/write-pkg-entries.mjs; the Node build's
// glue exports it). Each worker flies one shard of the campaign (MonteCarlo.shard), a collector
// in the calling thread merges the shards' records, so the result is the unsplit campaign's
// exactly, bit for bit, whatever the number of workers. An AbortSignal terminates the workers
// and rejects with the signal's reason.
'use strict';
const { Worker } = require('node:worker_threads');
const os = require('node:os');
const path = require('node:path');

/** Most workers a pool starts (and the campaign's MAX_SHARDS). */
const MAX_WORKERS = 256;
/** Runs a worker flies between two progress reports. */
const DEFAULT_CHUNK = 10;

function argumentError(pkg, name, reason) {
  return new pkg.ParafoilError(`${name}: ${reason}`, { code: 'invalid-argument', path: name, reason });
}

function abortReason(signal) {
  if (signal.reason !== undefined) return signal.reason;
  const e = new Error('This operation was aborted');
  e.name = 'AbortError';
  return e;
}

/** The options, checked (never coerced). */
function readOptions(pkg, options) {
  if (options === undefined || options === null) return {};
  if (typeof options !== 'object' || Array.isArray(options)) throw argumentError(pkg, 'options', 'must be an object { onProgress, signal, workers }');
  const { onProgress, signal, workers, chunk } = options;
  if (onProgress !== undefined && typeof onProgress !== 'function') throw argumentError(pkg, 'options.onProgress', 'must be a function');
  if (signal !== undefined && (signal === null || typeof signal.aborted !== 'boolean' || typeof signal.addEventListener !== 'function')) {
    throw argumentError(pkg, 'options.signal', 'must be an AbortSignal');
  }
  for (const [name, value, max] of [['options.workers', workers, MAX_WORKERS], ['options.chunk', chunk, 2 ** 32 - 1]]) {
    if (value !== undefined && !(Number.isInteger(value) && value >= 1 && value <= max)) {
      throw argumentError(pkg, name, `must be a whole number from 1 to ${max}, got ${typeof value === 'number' ? value : typeof value}`);
    }
  }
  return { onProgress, signal, workers, chunk };
}

function defaultWorkers() {
  return typeof os.availableParallelism === 'function' ? os.availableParallelism() : os.cpus().length;
}

/**
 * Runs the campaign over `options.workers` worker threads (default: the available cores, at most
 * one per run) and resolves with `MonteCarlo.result()` of the whole campaign.
 */
function runMonteCarlo(pkg, scenario, campaign, options) {
  return new Promise((resolve, reject) => {
    let opts;
    let collector;
    let runs;
    try {
      opts = readOptions(pkg, options);
      if (opts.signal && opts.signal.aborted) throw abortReason(opts.signal);
      // Validates the scenario and campaign here, before any worker starts, and counts the runs
      // (a collector flies none, so its own progress counts none).
      const probe = new pkg.MonteCarlo(scenario, campaign);
      runs = probe.progress().total;
      probe.free();
      collector = pkg.MonteCarlo.collector(scenario, campaign);
    } catch (e) {
      reject(e);
      return;
    }
    const count = Math.max(1, Math.min(opts.workers ?? defaultWorkers(), runs, MAX_WORKERS));
    const chunk = opts.chunk ?? DEFAULT_CHUNK;
    const done = new Array(count).fill(0);
    const workers = [];
    let pending = count;
    let settled = false;

    const finish = (error, value) => {
      if (settled) return;
      settled = true;
      if (opts.signal) opts.signal.removeEventListener('abort', onAbort);
      for (const w of workers) w.terminate();
      collector.free();
      if (error) reject(error);
      else resolve(value);
    };
    const onAbort = () => finish(abortReason(opts.signal));
    if (opts.signal) opts.signal.addEventListener('abort', onAbort);

    const workerFile = path.join(__dirname, 'montecarlo-worker.js');
    const campaignArg = campaign === null ? undefined : campaign;
    for (let index = 0; index < count; index++) {
      const worker = new Worker(workerFile, { workerData: { scenario, campaign: campaignArg, index, count, chunk } });
      workers.push(worker);
      worker.on('message', (m) => {
        if (settled) return;
        if (m.type === 'progress') {
          done[m.index] = m.done;
          if (opts.onProgress) {
            const sum = done.reduce((a, b) => a + b, 0);
            try {
              opts.onProgress({ done: sum, total: runs, finished: sum >= runs });
            } catch (e) {
              finish(e);
            }
          }
        } else if (m.type === 'records') {
          try {
            collector.merge(m.records);
          } catch (e) {
            finish(e);
            return;
          }
          pending -= 1;
          if (pending === 0) {
            let result;
            try {
              result = collector.result();
            } catch (e) {
              finish(e);
              return;
            }
            finish(null, result);
          }
        } else if (m.type === 'error') {
          finish(new pkg.ParafoilError(m.error.message, m.error));
        }
      });
      worker.on('error', (e) => finish(new pkg.ParafoilError(`parafoil-planner: a Monte Carlo worker failed: ${e && e.message}`, { code: 'internal' })));
      worker.on('exit', (code) => {
        if (!settled && code !== 0) finish(new pkg.ParafoilError(`parafoil-planner: a Monte Carlo worker exited with code ${code}`, { code: 'internal' }));
      });
    }
  });
}

module.exports = { runMonteCarlo };

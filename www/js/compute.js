// @ts-check
// The compute worker's client: plans, simulations and release maps run off the page's thread in
// one worker (www/js/montecarlo-worker.js); each request gets an id, its answer resolves it.

import { status } from './store.js';

/**
 * @typedef {import('./protocol.js').FromWorker} FromWorker
 * @typedef {import('./protocol.js').Scenario} Scenario
 * @typedef {{ plan: { scenario: Scenario }, simulate: { scenario: Scenario },
 *   map: { scenario: Scenario, params: import('./protocol.js').MarginMapSpec } }} Requests
 * @typedef {{ plan: import('./protocol.js').PlanAnswer, simulate: import('./protocol.js').FlightAnswer,
 *   map: import('./protocol.js').MapAnswer }} Answers
 */

/** @type {Worker | null} */
let computeWorker = null;
let computeSeq = 0;
/**
 * Requests sent and not answered yet (the page is not settled while one is).
 * @type {Map<number, { resolve: (answer: any) => void, reject: (e: Error) => void }>}
 */
export const pendingCompute = new Map();

/** Starts the worker (once, at start-up). */
export function startCompute() {
  computeWorker = new Worker(new URL('./montecarlo-worker.js', import.meta.url), { type: 'module' });
  computeWorker.onmessage = (e) => computeMessage(e.data);
  computeWorker.onerror = (e) => status(`The planner worker failed: ${e.message || 'unknown error'}`, true);
}

/**
 * Sends a request to the compute worker; resolves with its answer, rejects with its error.
 * @template {keyof Requests} K
 * @param {K} type
 * @param {Requests[K]} payload
 * @returns {Promise<Answers[K]>}
 */
export function compute(type, payload) {
  const id = ++computeSeq;
  const worker = computeWorker;
  if (!worker) return Promise.reject(new Error('the compute worker is not started'));
  return new Promise((resolve, reject) => {
    pendingCompute.set(id, { resolve, reject });
    worker.postMessage(/** @type {import('./protocol.js').ToWorker} */ ({ type, id, ...payload }));
  });
}

/** @param {FromWorker} msg */
export function computeMessage(msg) {
  if (msg.type === 'error' && msg.id === null) {
    status(msg.message, true);
    return;
  }
  if (msg.type === 'ready' || msg.id === null) return;
  const p = pendingCompute.get(msg.id);
  if (!p) return;
  pendingCompute.delete(msg.id);
  // The worker posts a ParafoilError's fields (code, path, reason) beside its message.
  if (msg.type === 'error') p.reject(Object.assign(new Error(msg.message), msg.error || {}));
  else p.resolve(msg);
}

// The browser app of the bundler tests (Vite, webpack, esbuild): init() on the main thread,
// plan the drop there and in a module worker, and leave both summaries in window.__result.
import init, { plan, ParafoilError } from 'parafoil-planner';
import { SCENARIO, summarise } from './scenario.js';

function inWorker() {
  const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  return new Promise((resolve, reject) => {
    worker.onmessage = (e) => (e.data.error ? reject(new Error(e.data.error)) : resolve(e.data));
    worker.onerror = (e) => reject(new Error(`worker: ${e.message}`));
    worker.postMessage(SCENARIO);
  });
}

async function main() {
  await init();
  let refused = null;
  try {
    plan({ ...SCENARIO, release: { ...SCENARIO.release, heading_deg: 'x' } });
  } catch (e) {
    refused = { parafoil: e instanceof ParafoilError, code: e.code, path: e.path };
  }
  return { main: summarise(plan(SCENARIO)), worker: await inWorker(), refused };
}

main().then(
  (result) => (window.__result = result),
  (e) => (window.__result = { error: String(e?.stack ?? e) }),
);

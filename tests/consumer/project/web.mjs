// The browser build, initialised in Node with the wasm bytes passed explicitly.
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import init, * as web from 'parafoil-planner/web';
import { check, checkErrors } from './check.mjs';

const { canopyPreset, glidePerformance, version } = web;

// Before init(): a ParafoilError saying so, not wasm-bindgen's "reading '__wbindgen_malloc'".
let early;
try {
  canopyPreset('parafoil-1');
} catch (e) {
  early = e;
}
if (!(early instanceof web.ParafoilError) || early.code !== 'not-initialised' || !/call init\(\) first/.test(early.message)) {
  throw new Error(`a call before init() threw ${early}`);
}

const wasmPath = createRequire(import.meta.url).resolve('parafoil-planner/web/parafoil_planner_bg.wasm');
await init({ module_or_path: await readFile(wasmPath) });
check('web', version, canopyPreset, glidePerformance);
checkErrors('web', web);

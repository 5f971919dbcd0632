// The browser build, initialised in Node with the wasm bytes passed explicitly.
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import init, { canopyPreset, glidePerformance, version } from 'parafoil-planner/web';
import { check } from './check.mjs';

const wasmPath = createRequire(import.meta.url).resolve('parafoil-planner/web/parafoil_planner_bg.wasm');
await init({ module_or_path: await readFile(wasmPath) });
check('web', version, canopyPreset, glidePerformance);

// Node, ES module: the README's code for the web build (`await init()`) runs unchanged; initSync()
// is there too.
import init, { initSync, plan, ParafoilError } from 'parafoil-planner';
import * as pkg from 'parafoil-planner';
import { SCENARIO, summarise } from '../app/scenario.js';

await init();
initSync();
if (pkg.default !== init || typeof pkg.init !== 'function') throw new Error('init exports');
let refused;
try {
  plan({ ...SCENARIO, release: { ...SCENARIO.release, heading_deg: 'x' } });
} catch (e) {
  refused = { parafoil: e instanceof ParafoilError, code: e.code, path: e.path };
}
console.log(`RESULT ${JSON.stringify({ main: summarise(plan(SCENARIO)), refused })}`);

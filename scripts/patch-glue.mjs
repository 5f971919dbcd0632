// Finishes the wasm-bindgen glue of pkg/web and pkg/node (run by scripts/build-pkg.sh):
//  1. ParafoilError (src/wasm/parafoil-error.js) reaches the glue as a snippet the glue imports
//     but does not export: export it from each entry. The Node build's copy is made CommonJS,
//     like the rest of node/ (its package.json says "type": "commonjs").
//  2. wasm-bindgen's own errors leave as a ParafoilError too: a method of a freed object
//     ("null pointer passed to rust") throws code `object-freed`, any other `internal`.
//  3. Web build: a call before init() resolved throws code `not-initialised`, "parafoil-planner:
//     call init() first", instead of "Cannot read properties of undefined".
// Each edit checks that the generated text it replaces is there exactly once, and fails the
// build otherwise (a new wasm-bindgen version must be looked at, not patched blindly).
// Usage: node patch-glue.mjs PKG_DIR
import { readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join, relative } from 'node:path';

const [out] = process.argv.slice(2);
if (!out) {
  console.error('usage: node patch-glue.mjs PKG_DIR');
  process.exit(2);
}

function fail(message) {
  console.error(`[patch-glue] error: ${message}`);
  process.exit(1);
}

function findSnippet(dir) {
  const found = [];
  const walk = (d) => {
    for (const e of readdirSync(d, { withFileTypes: true })) {
      const p = join(d, e.name);
      if (e.isDirectory()) walk(p);
      else if (e.name === 'parafoil-error.js') found.push(p);
    }
  };
  walk(join(dir, 'snippets'));
  if (found.length !== 1) fail(`expected one parafoil-error.js snippet under ${dir}/snippets, found ${found.length}`);
  return found[0];
}

function replaceOnce(text, from, to, what) {
  const count = text.split(from).length - 1;
  if (count !== 1) fail(`${what}: expected the generated text ${JSON.stringify(from)} once, found it ${count} times`);
  return text.replace(from, () => to);
}

const THROW = 'throw new Error(getStringFromWasm0(arg0, arg1));';
const GLUE_ERROR = `
// parafoil-planner (scripts/patch-glue.mjs): wasm-bindgen's own errors as ParafoilErrors.
function __parafoil_glue_error(message) {
  if (message === 'null pointer passed to rust') {
    return new __ParafoilError('parafoil-planner: object was freed (free() was called, or the object was not made by this package)', { code: 'object-freed' });
  }
  return new __ParafoilError(\`parafoil-planner: \${message}\`, { code: 'internal' });
}
`;

for (const build of ['web', 'node']) {
  const dir = join(out, build);
  const entry = join(dir, 'parafoil_planner.js');
  const snippet = findSnippet(dir);
  const rel = `./${relative(dir, snippet).split('\\').join('/')}`;
  let glue = readFileSync(entry, 'utf8');
  glue = replaceOnce(glue, THROW, 'throw __parafoil_glue_error(getStringFromWasm0(arg0, arg1));', `${build} throw`);
  if (build === 'web') {
    glue = replaceOnce(
      glue,
      'let wasmModule, wasmInstance, wasm;',
      `// parafoil-planner (scripts/patch-glue.mjs): a call before init() says so.
const __parafoil_uninitialised = new Proxy({}, {
  get() {
    throw new __ParafoilError('parafoil-planner: call init() first (and wait for it to resolve)', { code: 'not-initialised' });
  },
});
let wasmModule, wasmInstance, wasm = __parafoil_uninitialised;`,
      'web wasm binding',
    );
    const initChecks = glue.split('if (wasm !== undefined) return wasm;').length - 1;
    if (initChecks !== 2) fail(`web init: expected 2 "wasm !== undefined" checks, found ${initChecks}`);
    glue = glue.split('if (wasm !== undefined) return wasm;').join('if (wasm !== __parafoil_uninitialised) return wasm;');
    glue += `${GLUE_ERROR}import { ParafoilError as __ParafoilError } from '${rel}';\nexport { ParafoilError } from '${rel}';\n`;
  } else {
    let code = readFileSync(snippet, 'utf8');
    code = replaceOnce(code, 'export class ParafoilError ', 'class ParafoilError ', 'node snippet');
    writeFileSync(snippet, `${code}\nmodule.exports = { ParafoilError };\n`);
    glue += `${GLUE_ERROR}const { ParafoilError: __ParafoilError } = require('${rel}');\nexports.ParafoilError = __ParafoilError;\n`;
  }
  writeFileSync(entry, glue);
  console.error(`[patch-glue] ${build}: ParafoilError exported from ${rel}`);
}

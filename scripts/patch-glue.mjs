// Finishes the wasm-bindgen glue of pkg/web and pkg/node (run by scripts/build-pkg.sh):
//  1. ParafoilError (src/wasm/parafoil-error.js) reaches the glue as a snippet the glue imports
//     but does not export: export it from each entry. The Node build's copy is made CommonJS,
//     like the rest of node/ (its package.json says "type": "commonjs").
//  2. wasm-bindgen's own errors leave as a ParafoilError too: a method of a freed object
//     ("null pointer passed to rust") throws code `object-freed`, any other `internal`.
//  3. Web build: a call before init() resolved throws code `not-initialised`, "parafoil-planner:
//     call init() first", instead of "Cannot read properties of undefined".
//  4. Types that compile under any `lib`: each .d.ts references lib `esnext.disposable` (the
//     classes' `[Symbol.dispose]`, so `lib: ["es2022"]` works without `skipLibCheck`), and the
//     web build's init types name no DOM type (`Response`, `WebAssembly.Module`, … resolve to
//     `never` where the consumer's lib lacks them); `InitOutput` (the raw wasm exports, `any`
//     typed) is an opaque record.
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

const DOM_FREE_TYPES = `
/** The instance type of a global class, or \`never\` where the consumer's \`lib\` lacks it (no DOM). */
type __Global<Name extends string> = typeof globalThis extends { [K in Name]: { prototype: infer T } } ? T : never;
type __WebAssembly<Name extends string> = typeof globalThis extends { WebAssembly: { [K in Name]: { prototype: infer T } } } ? T : never;
/** What \`init()\` accepts: a URL or request of the \`.wasm\` file, a fetch \`Response\`, its bytes or a compiled module. */
export type InitInput = __Global<'Request'> | string | __Global<'URL'> | __Global<'Response'> | ArrayBuffer | ArrayBufferView | __WebAssembly<'Module'>;
/** The raw wasm exports (internal: use the package's functions). */
export type InitOutput = { readonly memory: __WebAssembly<'Memory'>; readonly [name: string]: unknown };
/** What \`initSync()\` accepts: the \`.wasm\` bytes or a compiled module. */
export type SyncInitInput = ArrayBuffer | ArrayBufferView | __WebAssembly<'Module'>;
`;

function patchTypes(build, file) {
  let dts = readFileSync(file, 'utf8');
  dts = `/// <reference lib="esnext.disposable" />\n${dts}`;
  if (build === 'web') {
    dts = replaceOnce(dts, 'export type InitInput = RequestInfo | URL | Response | BufferSource | WebAssembly.Module;\n', DOM_FREE_TYPES, 'web InitInput');
    const output = dts.match(/\nexport interface InitOutput \{\n[^}]*\n\}\n/g) ?? [];
    if (output.length !== 1) fail(`web types: expected one InitOutput interface, found ${output.length}`);
    dts = dts.replace(output[0], '\n');
    dts = replaceOnce(dts, 'export type SyncInitInput = BufferSource | WebAssembly.Module;\n', '', 'web SyncInitInput');
  }
  // tsify writes Option<T> as `T | undefined` (serde-wasm-bindgen's default reading); these
  // bindings convert through JSON, where an absent value is `null` in outputs and `null` or
  // absent in inputs (the page and the README write `"final_heading_deg": null`).
  const optionals = dts.split(' | undefined').length - 1;
  if (optionals === 0) fail(`${build} types: no tsify Option field (\` | undefined\`) found`);
  dts = dts.replace(/ \| undefined(?=[;\s},])/g, ' | null');
  if (/\bundefined\b/.test(dts.replace(/\/\*[\s\S]*?\*\//g, ''))) fail(`${build} types: an \`undefined\` is left`);
  const code = dts.replace(/\/\*[\s\S]*?\*\//g, '').replace(/\/\/.*$/gm, '');
  for (const dom of ['RequestInfo', 'BufferSource', 'WebAssembly.']) {
    if (code.includes(dom)) fail(`${build} types still name the DOM type ${dom}`);
  }
  writeFileSync(file, dts);
}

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
  patchTypes(build, join(dir, 'parafoil_planner.d.ts'));
  console.error(`[patch-glue] ${build}: ParafoilError exported from ${rel}`);
}

// Packaging test: `npm pack` pkg/, install the tarball into a fresh project in a temp dir, and use
// it the ways consumers do — ESM import, CommonJS require, the web build in Node, TypeScript.
// Needs pkg/ built (scripts/build-pkg.sh) and the root node_modules (typescript).
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import { cp, mkdtemp, readFile, readdir, rm, writeFile } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';

const run = promisify(execFile);
const ROOT = resolve(fileURLToPath(new URL('../..', import.meta.url)));
const PKG = join(ROOT, 'pkg');
const TSC = join(ROOT, 'node_modules', 'typescript', 'bin', 'tsc');
const NPM_FLAGS = ['--no-audit', '--no-fund', '--loglevel=error', '--offline'];

let work;
let project;

async function sh(cmd, args, cwd) {
  try {
    return await run(cmd, args, { cwd, env: { ...process.env, npm_config_update_notifier: 'false' } });
  } catch (e) {
    throw new Error(`${cmd} ${args.join(' ')} failed in ${cwd}:\n${e.stdout ?? ''}${e.stderr ?? ''}`);
  }
}

before(async () => {
  work = await mkdtemp(join(tmpdir(), 'parafoil-consumer-'));
  await sh('npm', ['pack', PKG, '--pack-destination', work, ...NPM_FLAGS], work);
  const tarballs = (await readdir(work)).filter((f) => f.endsWith('.tgz'));
  assert.equal(tarballs.length, 1, `one tarball expected, got ${tarballs}`);

  project = join(work, 'project');
  await cp(join(ROOT, 'tests', 'consumer', 'project'), project, { recursive: true });
  await writeFile(
    join(project, 'package.json'),
    JSON.stringify({ name: 'consumer', private: true, type: 'module' }, null, 2) + '\n',
  );
  await sh('npm', ['install', join(work, tarballs[0]), ...NPM_FLAGS], project);
});

after(async () => {
  if (work) await rm(work, { recursive: true, force: true });
});

test('the tarball holds both builds, the README, both licence files and no stray files', async () => {
  const { stdout } = await sh('npm', ['pack', PKG, '--dry-run', '--json', ...NPM_FLAGS], work);
  const files = JSON.parse(stdout)[0].files.map((f) => f.path).sort();
  for (const f of [
    'README.md',
    'LICENSE-MIT',
    'LICENSE-APACHE',
    'package.json',
    'node/package.json',
    'node/parafoil_planner.js',
    'node/parafoil_planner.d.ts',
    'node/parafoil_planner_bg.wasm',
    'web/parafoil_planner.js',
    'web/parafoil_planner.d.ts',
    'web/parafoil_planner_bg.wasm',
    'node/parafoil_planner.mjs',
    'node/parafoil_planner.d.mts',
    'inline/parafoil_planner.js',
    'inline/parafoil_planner.d.ts',
  ]) {
    assert.ok(files.includes(f), `missing ${f} in ${files}`);
  }
  assert.ok(files.every((f) => /^(README\.md|LICENSE-MIT|LICENSE-APACHE|package\.json|node\/|web\/|inline\/)/.test(f)), `stray files: ${files}`);
});

test('the installed package carries its licences, the repository and the homepage', async () => {
  const installed = join(project, 'node_modules', 'parafoil-planner');
  const meta = JSON.parse(await readFile(join(installed, 'package.json'), 'utf8'));
  assert.equal(meta.license, 'MIT OR Apache-2.0');
  assert.match(meta.repository?.url ?? '', /^git\+https:\/\/.+\.git$/);
  assert.match(meta.homepage ?? '', /^https:\/\/.+#readme$/);
  for (const [file, first] of [['LICENSE-MIT', 'MIT License'], ['LICENSE-APACHE', 'Apache License']]) {
    const text = await readFile(join(installed, file), 'utf8');
    assert.equal(text, await readFile(join(ROOT, file), 'utf8'), `${file} is the repository's`);
    assert.ok(text.includes(first) && text.includes('the parafoil-planner authors'), `${file}: ${text.slice(0, 80)}`);
  }
});

// The declarations are generated (tsify on the Rust types, wasm-bindgen for the functions): a
// change of the Rust types shows here as a diff of the committed snapshot, to be reviewed as an
// API change. After a deliberate change: UPDATE_TYPES=1 node --test tests/consumer/consumer.test.mjs
const SNAPSHOT = join(ROOT, 'tests', 'consumer', 'parafoil_planner.d.ts');

test('the built declarations are the committed snapshot, and no data type is hand-written', async () => {
  const built = await readFile(join(PKG, 'web', 'parafoil_planner.d.ts'), 'utf8');
  if (process.env.UPDATE_TYPES === '1') await writeFile(SNAPSHOT, built);
  const committed = await readFile(SNAPSHOT, 'utf8');
  if (built !== committed) {
    const a = built.split('\n');
    const b = committed.split('\n');
    const i = a.findIndex((line, k) => line !== b[k]);
    assert.fail(`pkg/web/parafoil_planner.d.ts drifted from tests/consumer/parafoil_planner.d.ts at line ${i + 1}:\n  built:     ${a[i]}\n  committed: ${b[i]}\n(review, then rerun with UPDATE_TYPES=1)`);
  }
  // The only TypeScript written by hand in src/wasm.rs: aliases and the ParafoilError class.
  const source = await readFile(join(ROOT, 'src', 'wasm.rs'), 'utf8');
  const sections = [...source.matchAll(/typescript_custom_section\)\]\s*const \w+: &str = r#"([\s\S]*?)"#;/g)].map((m) => m[1]);
  assert.equal(sections.length, 1, 'one hand-written section');
  assert.doesNotMatch(sections[0], /export interface|export type \w+ = ["{]/, 'a data type written by hand in src/wasm.rs');
  for (const name of ['Scenario', 'PlanOutput', 'Flight', 'Statistics', 'CampaignResult', 'WindReport', 'Carp', 'GuidanceCommand', 'RunResult']) {
    assert.match(built, new RegExp(`export interface ${name} (extends [\\w, ]+ )?\\{`), `${name} generated`);
  }
  for (const name of ['ErrorCode', 'Phase', 'PlanKind', 'Preset', 'GuidanceKind']) {
    assert.match(built, new RegExp(`export type ${name} = "`), `${name} a generated literal union`);
  }
});

test('ESM import', async () => {
  const { stdout } = await sh(process.execPath, ['esm.mjs'], project);
  assert.match(stdout, /esm: ok/);
});

test('CommonJS require', async () => {
  const { stdout } = await sh(process.execPath, ['cjs.cjs'], project);
  assert.match(stdout, /cjs: ok/);
});

test('web build in Node with init({ module_or_path: bytes })', async () => {
  const { stdout } = await sh(process.execPath, ['web.mjs'], project);
  assert.match(stdout, /web: ok/);
});

test('TypeScript consumer type-checks with tsc --strict --noEmit', async () => {
  await sh(process.execPath, [TSC, '-p', 'tsconfig.json'], project);
});

test('every JS example in the package README runs against the installed package', async () => {
  const readme = await readFile(join(project, 'node_modules', 'parafoil-planner', 'README.md'), 'utf8');
  const blocks = [...readme.matchAll(/```js\n([\s\S]*?)```/g)].map((m) => m[1]);
  assert.ok(blocks.length >= 3, `expected the README's Node examples, found ${blocks.length}`);
  for (const [i, code] of blocks.entries()) {
    const file = join(project, `readme-${i}.${code.includes('require(') ? 'cjs' : 'mjs'}`);
    await writeFile(file, code);
    const { stdout } = await sh(process.execPath, [file], project);
    assert.notEqual(stdout.trim(), '', `README example ${i} printed nothing`);
  }
});

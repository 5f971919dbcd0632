// Share links already in users' hands keep loading: tests/data/page-share-link.txt is the URL
// hash the page's "share" made (www/js/state.js encodeHash) for the state whose saved scenario
// file is tests/data/page-saved-scenario.json (tests/data/SOURCES.md). Decoded and read back by
// today's page it gives that same document, and the package plans it.
// Needs the Node build (scripts/build-pkg.sh).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const pkg = require('../../pkg/node/parafoil_planner.js');
const state = await import('../../www/js/state.js');
const data = (name) => readFileSync(new URL(`../data/${name}`, import.meta.url), 'utf8');

test("a share link made by today's page reads back as its saved scenario, and plans", async () => {
  state.adoptPackageDefaults(pkg.scenarioDefaults());
  const presets = new Map(pkg.canopyPresets().map((p) => [p.id, p.spec]));
  const raw = await state.decodeHash(data('page-share-link.txt').trim());
  const doc = state.toScenario(state.sanitizeState(raw, presets), presets);
  assert.deepEqual(doc, JSON.parse(data('page-saved-scenario.json')));
  assert.ok(Number.isFinite(pkg.plan(doc).altitude_margin));
  state.adoptPackageDefaults(null);
});

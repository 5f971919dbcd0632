// State sanitising (www/js/state.js): whatever the link, localStorage or a scenario file holds,
// the page state keeps only known keys with values of the right type, and a scenario document
// goes to the page state and back unchanged. Needs the Node build (scripts/build-pkg.sh) for
// the canopy presets.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import * as state from '../../www/js/state.js';

const require = createRequire(import.meta.url);
const pkg = require('../../pkg/node/parafoil_planner.js');
const presets = new Map(pkg.canopyPresets().map(({ id, spec }) => [id, spec]));
state.adoptPackageDefaults(pkg.scenarioDefaults());
const fresh = () => state.defaultState(presets.get('parafoil-1'));

test('anything that is not a page state of a version read gives the defaults', () => {
  for (const raw of [null, 42, 'x', [], {}, { v: 99 }, { v: '2' }]) {
    assert.deepEqual(state.sanitizeState(raw, presets), fresh(), JSON.stringify(raw));
  }
});

test('unknown keys are dropped, wrong types and non-finite numbers ignored, enums checked', () => {
  const raw = {
    v: 2,
    evil: '<script>',
    __proto__polluted: { x: 1 },
    units: { length: 'ft', speed: 'furlongs/fortnight' },
    release: { north_m: 123, east_m: '456', altitude_agl_m: NaN, heading_deg: Infinity, extra: 1 },
    wind: { kind: 'hurricane', from_deg: 90, speed_ms: -3, pick: 1.5, text: 7, levels: [{ height_agl_m: 0, from_deg: 10, speed_ms: 2 }, { height_agl_m: 'a' }, null] },
    guidance: 'autopilot',
    target: { mode: 'mars', latitude_deg: 47.5, longitude_deg: 'east' },
    seed: -1,
    campaign: { runs: 500, release_kind: 'everywhere', seed: 'x' },
    view: { windFixed: 'yes', altitudeAxis: 'time', windView: 'sideways' },
    drop: { enabled: true, deployment: 'rocket', ground_speed_ms: 70 },
    canopy: { preset: 'no-such-canopy', spec: { glide_ratio: 4, airspeed_ms: 'fast', name: 'N'.repeat(500), colour: 'red' } },
  };
  const s = state.sanitizeState(raw, presets);
  const d = fresh();
  assert.deepEqual(Object.keys(s).sort(), Object.keys(d).sort());
  assert.deepEqual(s.units, { length: 'ft', speed: 'ms' });
  assert.deepEqual(s.release, { ...d.release, north_m: 123 });
  assert.equal(s.wind.kind, d.wind.kind);
  assert.equal(s.wind.from_deg, 90);
  assert.equal(s.wind.speed_ms, -3); // a number: the form and the core range-check it, naming the field
  assert.equal(s.wind.pick, 0);
  assert.equal(s.wind.text, '');
  assert.deepEqual(s.wind.levels, [{ height_agl_m: 0, from_deg: 10, speed_ms: 2 }]);
  assert.equal(s.guidance, 'adaptive');
  assert.deepEqual(s.target, { ...d.target, mode: 'local', latitude_deg: 47.5 });
  assert.equal(s.seed, d.seed);
  assert.equal(s.campaign.runs, 500);
  assert.equal(s.campaign.release_kind, d.campaign.release_kind);
  assert.equal(s.campaign.seed, d.campaign.seed);
  assert.deepEqual(s.view, { ...d.view, altitudeAxis: 'time' });
  assert.equal(s.drop.enabled, true);
  assert.equal(s.drop.deployment, d.drop.deployment);
  assert.equal(s.drop.ground_speed_ms, 70);
  assert.equal(s.canopy.preset, 'parafoil-1');
  assert.equal(s.canopy.spec.glide_ratio, 4);
  assert.equal(s.canopy.spec.airspeed_ms, presets.get('parafoil-1').airspeed_ms);
  assert.equal(s.canopy.spec.name.length, 200);
  assert.equal('colour' in s.canopy.spec, false);
});

test('a v1 state: its 30 m/s cap was the old default (dropped), its campaign the paper square', () => {
  const s = state.sanitizeState({ v: 1, wind_speed_cap_ms: 30, campaign: { position_square_m: 600 } }, presets);
  assert.equal(s.wind_speed_cap_ms, null);
  assert.equal(s.campaign.release_kind, 'paper-square');
  assert.equal(s.campaign.half_width_m, 300);
  assert.equal(s.campaign.random_heading, true);
});

test('a scenario document goes into the page state and back unchanged', () => {
  const s0 = fresh();
  s0.wind = { ...s0.wind, kind: 'table', levels: [{ height_agl_m: 0, from_deg: 200, speed_ms: 3 }, { height_agl_m: 800, from_deg: 240, speed_ms: 9 }] };
  s0.release = { north_m: -450, east_m: 120, altitude_agl_m: 750, heading_deg: 30 };
  s0.guidance = 'paper';
  s0.additions = state.baseAdditions('paper');
  s0.additions.periodic_replanning = true;
  s0.final_heading = { auto: false, deg: 135 };
  s0.canopy.spec = { ...s0.canopy.spec, glide_ratio: 2.9 };
  const doc = state.toScenario(s0, presets);
  assert.deepEqual(doc.canopy, { preset: 'parafoil-1', overrides: { glide_ratio: 2.9 } });
  assert.deepEqual(doc.guidance_options, { periodic_replanning: true });
  assert.equal(doc.final_heading_deg, 135);
  // The core reads it (the page and the CLI take the same document).
  assert.equal(typeof pkg.plan(doc).altitude_margin, 'number');
  const back = state.toScenario(state.fromScenario(JSON.parse(JSON.stringify(doc)), fresh(), presets), presets);
  assert.deepEqual(back, doc);
});

test('a scenario file with a field the page does not know is refused, naming it', () => {
  assert.throws(() => state.fromScenario({ release: { north_m: 1, elevation: 2 } }, fresh(), presets), /scenario\.release\.elevation: unknown field/);
  assert.throws(() => state.fromScenario({ guidance_options: { warp: true } }, fresh(), presets), /scenario\.guidance_options\.warp/);
  assert.throws(() => state.fromScenario({ wind: { kind: 'constant', from_deg: 'west', speed_ms: 3 } }, fresh(), presets), /scenario\.wind\.from_deg/);
});

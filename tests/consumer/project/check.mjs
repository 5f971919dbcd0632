// Shared assertions: the installed package computes the paper's Parafoil 1 figures and reports
// invalid input as an Error naming the field. Exits non-zero (via a thrown AssertionError) otherwise.
import assert from 'node:assert/strict';

export function check(label, version, canopyPreset, glidePerformance) {
  assert.match(version(), /^\d+\.\d+\.\d+/, `${label}: version`);
  const spec = canopyPreset('parafoil-1');
  assert.match(spec.name, /Parafoil 1/, `${label}: preset name`);
  const perf = glidePerformance(spec);
  assert.ok(Math.abs(perf.glide_angle_deg + 25.2) < 1e-9, `${label}: glide angle ${perf.glide_angle_deg}`);
  assert.ok(Math.abs(perf.min_turn_radius_m - 16.4) < 0.05, `${label}: min turn radius ${perf.min_turn_radius_m}`);
  assert.throws(() => glidePerformance({ ...spec, glide_ratio: -1 }), /canopy\.glide_ratio/, `${label}: invalid field`);
  assert.throws(() => canopyPreset('nope'), /canopy\.preset/, `${label}: unknown preset`);
  console.log(`${label}: ok ${version()} glide ${perf.glide_angle_deg.toFixed(1)}° r_min ${perf.min_turn_radius_m.toFixed(1)} m`);
}

// The page's geography (www/js/geo.js) against the core's sphere and rules (src/scenario/geo.rs).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { toLatLon, fromLatLon, fromBearing, toBearing, resolveReleasePoint, graticule, graticuleStep, graticuleLabel, graticuleLayers, formatLatLon } from '../../www/js/geo.js';

test('one arc-minute of latitude north of 47°N 8°E is 1853.25 m (R = 6,371,009 m)', () => {
  const [n, e] = fromLatLon(47 + 1 / 60, 8, 47, 8);
  assert.ok(Math.abs(n - 1853.25) < 0.005, `north ${n}`);
  assert.equal(e, 0);
  // One arc-minute of longitude there is that times cos 47° (1263.9 m).
  const [, e2] = fromLatLon(47, 8 + 1 / 60, 47, 8);
  assert.ok(Math.abs(e2 - n * Math.cos((47 * Math.PI) / 180)) < 1e-6, `east ${e2}`);
  const [lat, lon] = toLatLon(n, 0, 47, 8);
  assert.ok(Math.abs(lat - (47 + 1 / 60)) < 1e-9 && lon === 8);
});

test('toLatLon and fromLatLon are inverses; the antimeridian is crossed the short way', () => {
  for (const [n, e] of [[-300, -200], [5000, 12000], [0, -40000]]) {
    const [lat, lon] = toLatLon(n, e, -33.9, 151.2);
    const [n2, e2] = fromLatLon(lat, lon, -33.9, 151.2);
    assert.ok(Math.abs(n2 - n) < 1e-6 && Math.abs(e2 - e) < 1e-6);
  }
  const [, east] = fromLatLon(0, -179.99, 0, 179.99);
  assert.ok(east > 0 && Math.abs(east - 0.02 * (Math.PI / 180) * 6371009) < 1e-6);
});

test('bearing/distance from the target: true bearing, clockwise from north', () => {
  const [n, e] = fromBearing(90, 1000);
  assert.ok(Math.abs(n) < 1e-9 && Math.abs(e - 1000) < 1e-9);
  const [b, d] = toBearing(-300, -200);
  assert.ok(Math.abs(b - (180 + (Math.atan2(200, 300) * 180) / Math.PI)) < 1e-9);
  assert.ok(Math.abs(d - Math.hypot(300, 200)) < 1e-9);
  const [n2, e2] = fromBearing(b, d);
  assert.ok(Math.abs(n2 + 300) < 1e-9 && Math.abs(e2 + 200) < 1e-9);
});

test('a document release point in each form; disagreeing or half forms are refused naming the field', () => {
  const target = { latitude_deg: 47, longitude_deg: 8 };
  assert.deepEqual(resolveReleasePoint({ north_m: -300, east_m: -200, altitude_agl_m: 600 }, null), { north_m: -300, east_m: -200 });
  const p = resolveReleasePoint({ latitude_deg: 47 + 1 / 60, longitude_deg: 8 }, target);
  assert.ok(p && Math.abs(p.north_m - 1853.25) < 0.005 && p.east_m === 0);
  const q = resolveReleasePoint({ bearing_deg: 180, distance_m: 500, north_m: -500.5, east_m: 0 }, null);
  assert.ok(q && Math.abs(q.north_m + 500) < 1e-9);
  assert.equal(resolveReleasePoint({ altitude_agl_m: 600 }, null), null);
  assert.throws(() => resolveReleasePoint({ latitude_deg: 47, longitude_deg: 8 }, null), /release\.latitude_deg: .*needs the scenario's `target`/);
  assert.throws(() => resolveReleasePoint({ bearing_deg: 10 }, null), /release\.distance_m: missing/);
  assert.throws(() => resolveReleasePoint({ bearing_deg: 180, distance_m: 500, north_m: -498, east_m: 0 }, null), /release\.north_m: -498 disagrees/);
  assert.throws(() => resolveReleasePoint({ bearing_deg: 0, distance_m: 5, latitude_deg: 47, longitude_deg: 8 }, target), /release\.bearing_deg: give the release point one way/);
  assert.throws(() => resolveReleasePoint({ latitude_deg: 95, longitude_deg: 8 }, target), /release\.latitude_deg: 95 is outside/);
});

test('the graticule: round spacing from the extent, lines where those degrees are', () => {
  assert.equal(graticuleStep(0.1, 6), 1 / 60);
  assert.equal(graticuleStep(0.02, 6), 15 / 3600);
  assert.equal(graticuleStep(3, 6), 0.5);
  assert.equal(graticuleStep(10, 6), 2);
  const g = graticule({ north0: -2000, north1: 2000, east0: -2000, east1: 2000 }, 47, 8, 6);
  // 4 km at 47°N spans 0.036° of latitude and 0.053° of longitude: 1′ lines (0.0167°) suit.
  assert.equal(g.step_deg, 1 / 60);
  assert.deepEqual(g.parallels.map((p) => p.label), ['46°59′ N', '47°00′ N', '47°01′ N']);
  assert.ok(Math.abs(g.parallels[2].north_m - 1853.25) < 0.005);
  assert.equal(g.meridians.length, 3);
  assert.deepEqual(g.meridians.map((m) => m.label), ['7°59′ E', '8°00′ E', '8°01′ E']);
  for (const m of g.meridians) assert.ok(Math.abs(toLatLon(0, m.east_m, 47, 8)[1] - m.lon) < 1e-9);
  assert.equal(graticuleLabel(-0.5 - 15 / 3600, 15 / 3600, 'lon'), '0°30′15″ W');
  assert.equal(formatLatLon(-33.5, -70.25, 2), '33.50° S, 70.25° W');
});

test('graticule layers in display units (ft): parallels at R·Δφ, meridians at R·cos φ₀·Δλ, each labelled', () => {
  const ft = 1 / 0.3048;
  const win = { x0: -8000 * ft, x1: 8000 * ft, y0: -6000 * ft, y1: 6000 * ft };
  const layers = graticuleLayers(win, 47, 8, ft);
  const lat = layers.filter((l) => l.type === 'text' && l.graticule === 'lat');
  const lon = layers.filter((l) => l.type === 'text' && l.graticule === 'lon');
  // 12 km of latitude (0.108°) and 16 km of longitude (0.21°) at 47°N: 2′ lines (at most 8).
  assert.deepEqual(lat.map((l) => l.text), ['46°58′ N', '47°00′ N', '47°02′ N']);
  assert.deepEqual(lon.map((l) => l.text), ['7°54′ E', '7°56′ E', '7°58′ E', '8°00′ E', '8°02′ E', '8°04′ E', '8°06′ E']);
  assert.ok(Math.abs(lat[2].y - 2 * 1853.2496 * ft) < 0.01 * ft);
  assert.ok(Math.abs(lon[0].x + 6 * 1853.2496 * Math.cos((47 * Math.PI) / 180) * ft) < 0.01 * ft);
  const seg = layers.find((l) => l.type === 'segments' && l.graticule === 'lat');
  assert.equal(seg?.segments.length, 12); // 3 parallels × 4 coordinates
  for (const l of [...lat, ...lon]) assert.ok(l.x >= win.x0 && l.x <= win.x1 && l.y >= win.y0 && l.y <= win.y1);
});

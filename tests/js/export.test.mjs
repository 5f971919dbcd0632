// Exports (www/js/export.js): the CSV of the planned and flown paths, the Monte Carlo landings
// CSV, KML and GeoJSON, from a real plan, flight and campaign of the Node build
// (scripts/build-pkg.sh).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { csv, landingsCsv, kml, geojson, toLatLon, fromLatLon } from '../../www/js/export.js';

const require = createRequire(import.meta.url);
const pkg = require('../../pkg/node/parafoil_planner.js');

const release = { north_m: -300, east_m: -200, altitude_agl_m: 500, heading_deg: 0 };
const scenario = { wind: { kind: 'constant', from_deg: 250, speed_mps: 5 }, release };
const flight = pkg.simulate(scenario);
const plan = flight.initial_plan;
const geo = { latitude_deg: 46.5, longitude_deg: 7.25, elevation_m: 600 };

/** Splits a CSV without quoted commas (none of these exports quotes a number). */
const table = (text) => text.trimEnd().split('\n').map((l) => l.split(','));

test('path CSV: a header, one row per plan point and per flight sample, numbers as given', () => {
  const rows = table(csv({ plan, flight, geo }));
  const header = rows[0];
  assert.deepEqual(header, ['series', 't_s', 'tau_m', 'north_m', 'east_m', 'height_agl_m', 'heading_deg', 'bank_deg', 'brake', 'altitude_margin', 'phase', 'latitude_deg', 'longitude_deg']);
  const col = Object.fromEntries(header.map((h, i) => [h, i]));
  const planRows = rows.filter((r) => r[0] === 'plan');
  const flightRows = rows.filter((r) => r[0] === 'flight');
  assert.equal(planRows.length, plan.north_m.length);
  assert.equal(flightRows.length, flight.t_s.length);
  assert.equal(rows.length, 1 + planRows.length + flightRows.length);
  for (const r of rows) assert.equal(r.length, header.length);
  const last = flightRows[flightRows.length - 1];
  const i = flight.t_s.length - 1;
  // 10 significant digits, so within 1e-9 relative of the flight's own numbers.
  for (const [name, values] of [['t_s', flight.t_s], ['north_m', flight.north_m], ['east_m', flight.east_m], ['height_agl_m', flight.height_agl_m]]) {
    const v = Number(last[col[name]]);
    assert.ok(Math.abs(v - values[i]) <= 1e-9 * Math.max(1, Math.abs(values[i])), `${name}: ${v} vs ${values[i]}`);
  }
  const [lat, lon] = toLatLon(flight.north_m[i], flight.east_m[i], geo.latitude_deg, geo.longitude_deg);
  // The same 10 significant digits: relative, not 1e-9° absolute (46.5° is written to 1e-8°).
  assert.ok(Math.abs(Number(last[col.latitude_deg]) - lat) <= 1e-9 * Math.abs(lat), `latitude ${last[col.latitude_deg]} vs ${lat}`);
  assert.ok(Math.abs(Number(last[col.longitude_deg]) - lon) <= 1e-9 * Math.abs(lon), `longitude ${last[col.longitude_deg]} vs ${lon}`);
  assert.equal(planRows[0][col.phase], plan.kind);
  assert.ok(flight.phases.includes(last[col.phase]), `phase name ${last[col.phase]}`);
  // Without a geographic target the latitude/longitude cells are empty, not 0 or NaN.
  const local = table(csv({ plan, flight, geo: null }));
  assert.ok(local.slice(1).every((r) => r[col.latitude_deg] === '' && r[col.longitude_deg] === ''));
});

test('landings CSV: one row per run, failed runs flagged with empty landing cells', () => {
  const mc = new pkg.MonteCarlo(scenario, { runs: 6, seed: 3 });
  while (!mc.step(6).finished);
  const stats = mc.result();
  mc.free();
  const rows = table(landingsCsv(stats));
  assert.deepEqual(rows[0], ['run', 'north_m', 'east_m', 'miss_m', 'heading_error_deg', 'failed']);
  assert.equal(rows.length, 1 + 6);
  rows.slice(1).forEach((r, i) => {
    // Numbered as the page shows runs (the replay field counts from 1).
    assert.equal(Number(r[0]), stats.run[i] + 1);
    assert.equal(Number(r[0]), i + 1);
    assert.equal(r[5], String(stats.failed[i]));
    if (stats.failed[i]) assert.equal(r[1], '');
    else assert.ok(Math.abs(Number(r[3]) - stats.miss_m[i]) <= 1e-9 * Math.max(1, stats.miss_m[i]));
  });
});

test('KML: the target, release, paths and landing as placemarks at MSL heights, names escaped', () => {
  const text = kml({ plan, flight, release, geo, name: 'Canopy <A&B> "test"' });
  assert.match(text, /^<\?xml version="1.0" encoding="UTF-8"\?>\n<kml xmlns="http:\/\/www.opengis.net\/kml\/2.2">/);
  assert.match(text, /<Document><name>Canopy &lt;A&amp;B&gt; &quot;test&quot;<\/name>/);
  const names = [...text.matchAll(/<Placemark><name>([^<]*)<\/name>/g)].map((m) => m[1]);
  assert.deepEqual(names.map((n) => n.split(' ')[0]), ['target', 'release', 'planned', 'flown', 'landing']);
  const target = text.match(/<name>target<\/name><Point><altitudeMode>absolute<\/altitudeMode><coordinates>([^<]*)<\/coordinates>/)[1];
  assert.equal(target, `${geo.longitude_deg},${geo.latitude_deg},${geo.elevation_m}`);
  const rel = text.match(/<name>release<\/name><Point><altitudeMode>absolute<\/altitudeMode><coordinates>([^<]*)</)[1].split(',').map(Number);
  const [n, e] = fromLatLon(rel[1], rel[0], geo.latitude_deg, geo.longitude_deg);
  assert.ok(Math.abs(n - release.north_m) < 0.05 && Math.abs(e - release.east_m) < 0.05, `${n}, ${e}`); // 7 decimals of a degree ≈ 1 cm
  assert.equal(rel[2], geo.elevation_m + release.altitude_agl_m);
  const line = text.match(/<name>flown[^<]*<\/name><Style>.*?<\/Style><LineString><altitudeMode>absolute<\/altitudeMode><coordinates>([^<]*)</)[1];
  assert.equal(line.split(' ').length, flight.north_m.length);
});

test('GeoJSON: the same pieces as features, longitude first', () => {
  const doc = JSON.parse(geojson({ plan, flight, release, geo, name: 'x' }));
  assert.equal(doc.type, 'FeatureCollection');
  assert.deepEqual(doc.features.map((f) => f.properties.kind), ['target', 'release', 'plan', 'flight', 'landing']);
  assert.deepEqual(doc.features[0].geometry, { type: 'Point', coordinates: [geo.longitude_deg, geo.latitude_deg, geo.elevation_m] });
  assert.equal(doc.features[3].geometry.coordinates.length, flight.north_m.length);
});

test('KML with a campaign run: one placemark per landed run, named by the run number of the landings CSV', () => {
  const mc = new pkg.MonteCarlo(scenario, { runs: 8, seed: 5 });
  while (!mc.step(8).finished);
  const stats = mc.result();
  mc.free();
  // One run taken as failed (a campaign here lands them all): it has no placemark.
  const failed = Array.from(stats.failed);
  failed[2] = 1;
  const landings = { north: stats.north_m, east: stats.east_m, failed, run: stats.run };
  const text = kml({ plan, flight, release, geo, name: 'x', landings });
  const folder = text.match(/<Folder><name>Monte Carlo landings \((\d+) landed\)<\/name>([\s\S]*?)<\/Folder>/);
  assert.ok(folder, 'a landings folder');
  const marks = [...folder[2].matchAll(/<Placemark><name>run (\d+)<\/name><styleUrl>#landing<\/styleUrl><Point><altitudeMode>absolute<\/altitudeMode><coordinates>([^<]*)<\/coordinates>/g)];
  const landed = failed.filter((f) => !f).length;
  assert.equal(landed, 7);
  assert.equal(marks.length, landed);
  assert.equal(Number(folder[1]), landed);
  // The style the placemarks use is a shared style of the document.
  assert.match(text, /<Document><name>x<\/name>[\s\S]*<Style id="landing">[\s\S]*<Folder>/);
  // Run numbers and positions agree with the landings CSV's rows.
  const rows = table(landingsCsv(stats)).slice(1);
  const byRun = new Map(rows.map((r) => [Number(r[0]), r]));
  assert.ok(!marks.some((m) => Number(m[1]) === stats.run[2] + 1), 'no placemark for the failed run');
  for (const m of marks) {
    const row = byRun.get(Number(m[1]));
    assert.ok(row, `run ${m[1]} is a row of the CSV`);
    const [lon, lat, alt] = m[2].split(',').map(Number);
    const [n, e] = fromLatLon(lat, lon, geo.latitude_deg, geo.longitude_deg);
    assert.ok(Math.abs(n - Number(row[1])) < 0.05 && Math.abs(e - Number(row[2])) < 0.05, `run ${m[1]}: ${n}, ${e} vs ${row[1]}, ${row[2]}`);
    assert.equal(alt, geo.elevation_m);
  }
  // Without a campaign, no folder.
  assert.doesNotMatch(kml({ plan, flight, release, geo, name: 'x' }), /Folder|landing"/);
});

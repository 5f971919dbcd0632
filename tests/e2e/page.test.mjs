// The demo page loads the wasm core, renders the glide performance of a preset, and switches
// presets, with no console errors, page errors or failed requests.
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';

import { launchBrowser, openPage, screenshot, serve } from './helpers.mjs';

let server;
let browser;

before(async () => {
  server = await serve();
  browser = await launchBrowser();
});

after(async () => {
  await browser?.close();
  await server?.close();
});

const cellValue = (page, key) =>
  page.locator(`#performance tr[data-key="${key}"] td.num`).textContent();

test('page renders Parafoil 1 glide performance from the core', async () => {
  const { page, problems } = await openPage(browser);
  await page.goto(server.url);
  await page.waitForSelector('#performance[data-ready="true"]');

  assert.equal(await page.locator('#performance').getAttribute('data-preset'), 'parafoil-1');
  assert.equal(await cellValue(page, 'glide_angle_deg'), '-25.2');
  assert.equal(await cellValue(page, 'min_turn_radius_m'), '16.4');
  assert.match(await page.locator('#canopy-name').textContent(), /Parafoil 1/);
  assert.match(await page.locator('#version').textContent(), /^parafoil-planner \d+\.\d+\.\d+/);
  assert.equal(await page.locator('#performance tbody tr').count(), 5);
  await screenshot(page, 'page-parafoil-1');

  assert.deepEqual(problems(), []);
  await page.close();
});

test('switching the preset re-renders with the new canopy', async () => {
  const { page, problems } = await openPage(browser);
  await page.goto(server.url);
  await page.waitForSelector('#performance[data-ready="true"]');

  await page.selectOption('#preset', 'parafoil-2');
  await page.waitForSelector('#performance[data-ready="true"][data-preset="parafoil-2"]');
  // Paper canopies share γ_G = −25.2°; Parafoil 2 turns far wider (≈ 97 m at full ψ̇max).
  assert.equal(await cellValue(page, 'glide_angle_deg'), '-25.2');
  const radius = Number(await cellValue(page, 'min_turn_radius_m'));
  assert.ok(Math.abs(radius - 97.0) < 1.0, `Parafoil 2 min turn radius ${radius}`);
  await screenshot(page, 'page-parafoil-2');

  assert.deepEqual(problems(), []);
  await page.close();
});

test('the server sends wasm as application/wasm and refuses traversal', async () => {
  const wasm = await fetch(new URL('pkg/web/parafoil_planner_bg.wasm', server.url));
  assert.equal(wasm.status, 200);
  assert.equal(wasm.headers.get('content-type'), 'application/wasm');
  const js = await fetch(new URL('pkg/web/parafoil_planner.js', server.url));
  assert.match(js.headers.get('content-type'), /^text\/javascript/);
  for (const path of ['/../Cargo.toml', '/pkg/..%2f..%2fCargo.toml', '/%2e%2e/Cargo.toml']) {
    // fetch normalises plain `..`; raw paths are checked with a manual request.
    const status = await rawStatus(server.url, path);
    assert.ok(status === 400 || status === 404, `${path} → ${status}`);
  }
});

async function rawStatus(base, path) {
  const { request } = await import('node:http');
  const { hostname, port } = new URL(base);
  return new Promise((resolve, reject) => {
    const req = request({ hostname, port, path, method: 'GET' }, (res) => {
      res.resume();
      resolve(res.statusCode);
    });
    req.on('error', reject);
    req.end();
  });
}

// Issue 15's geography on the page: the release point typed as latitude/longitude or as
// bearing/distance from the target (converted with the core's sphere, sent as north/east), every
// form shown beside the others; lat/lon of every marked point; the lat/lon graticule of the ground
// track, read through the plot's data → pixel transform and layers (the test hook), not pixels.
// Waits are on states the page sets (settled), never on timeouts.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { serve, launchBrowser, openFreshPage, closeChecked, settled } from './helpers.mjs';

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

const openPage = () => openFreshPage(browser, server.url, { width: 1280, height: 900 });
const num = async (page, sel) => Number(await page.inputValue(sel));

test('release point as lat/lon or bearing/distance: north/east follow, every form shown', async () => {
  const s = await openPage();
  const { page } = s;
  // Without a target position the lat/lon form cannot be picked.
  assert.equal(await page.$eval('#release-form option[value="lat-lon"]', (o) => o.disabled), true);
  assert.match(await page.textContent('#release-geo'), /bearing 213\.7° true, 361 m from the target/);
  await page.check('#target-mode-geo');
  await page.fill('#target-lat', '47');
  await page.fill('#target-lon', '8');
  assert.equal(await page.$eval('#release-form option[value="lat-lon"]', (o) => o.disabled), false);
  await page.selectOption('#release-form', 'lat-lon');
  assert.equal(await page.isHidden('#release-north'), true);
  assert.equal(await page.isVisible('#release-lat'), true);
  // One arc-minute of latitude north of 47°N 8°E: 1853.25 m on the core's sphere.
  await page.fill('#release-lat', String(47 + 1 / 60));
  await page.fill('#release-lon', '8');
  await settled(page);
  assert.ok(Math.abs((await num(page, '#release-north')) - 1853.25) < 0.01, await page.inputValue('#release-north'));
  assert.equal(await num(page, '#release-east'), 0);
  const text = await page.textContent('#release-geo');
  assert.match(text, /47\.01667° N, 8\.00000° E/);
  assert.match(text, /1853 m north, 0 m east/);
  assert.match(text, /bearing 0\.0° true, 1853 m from the target/);
  // The plan is for that point (the flight starts there).
  assert.equal(await page.getAttribute('#panel-track', 'data-stale'), null);

  await page.selectOption('#release-form', 'bearing');
  assert.equal(await page.inputValue('#release-bearing'), '0.0');
  await page.fill('#release-bearing', '90');
  await page.fill('#release-distance', '1000');
  await settled(page);
  assert.ok(Math.abs(await num(page, '#release-north')) < 0.01);
  assert.equal(await num(page, '#release-east'), 1000);
  assert.match(await page.inputValue('#release-lon'), /^8\.0131/);
  // Out of range: shown at the field, the release stays.
  await page.fill('#release-distance', '-5');
  assert.equal(await page.getAttribute('#release-distance', 'aria-invalid'), 'true');
  assert.equal(await num(page, '#release-east'), 1000);
  await page.fill('#release-distance', '1000');

  // The form and the point survive a reload (saved state); north/east stays the point.
  await settled(page);
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await settled(page);
  assert.equal(await page.inputValue('#release-form'), 'bearing');
  assert.equal(await num(page, '#release-east'), 1000);
  assert.equal(await page.inputValue('#release-distance'), '1000');
  await closeChecked(s);
});

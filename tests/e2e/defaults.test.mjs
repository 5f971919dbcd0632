// Issue 13's honest defaults in the page: a jet-stream sounding keeps its surface wind in the plan
// and in the wind views (no cap unless asked for; a cap changes only what the drop flies through
// unless the paper's rule is chosen, and the page says so); a Monte Carlo from an out-of-reach
// release reports it out of reach; results are marked out of date as soon as an input changes.
// No console errors. Every wait is on a state the page sets (no timing assertions).

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { serve, launchBrowser, openFreshPage, closeChecked, ROOT, OUTPUT_DIR, settled } from './helpers.mjs';

const OUT = path.join(OUTPUT_DIR, 'defaults');
const OTX = fs.readFileSync(path.join(ROOT, 'tests/data/soundings/uwyo-otx-2021021112.html'), 'utf8');
/** The OTX surface wind: 8 kt. */
const OTX_SURFACE_MS = (8 * 1852) / 3600;

let server;
let browser;

before(async () => {
  fs.mkdirSync(OUT, { recursive: true });
  server = await serve();
  browser = await launchBrowser();
});

after(async () => {
  await browser?.close();
  await server?.close();
});

const openPage = () => openFreshPage(browser, server.url, { width: 1280, height: 800 });
const done = closeChecked;

/**
 * Runs `edit` and returns, per panel id, the banner text each showed when it was marked out of
 * date (`null`: never marked). A MutationObserver records the mark as it happens, so a result
 * that is recomputed right away cannot race the check.
 */
async function staleMarks(page, panels, edit) {
  await page.evaluate((ids) => {
    window.__stale = Object.fromEntries(ids.map((id) => [id, null]));
    window.__staleObservers?.forEach((o) => o.disconnect());
    window.__staleObservers = ids.map((id) => {
      const el = document.getElementById(id);
      const o = new MutationObserver(() => {
        if (el.dataset.stale === 'true' && window.__stale[id] === null) window.__stale[id] = el.querySelector(':scope > .stale-banner')?.textContent ?? '';
      });
      o.observe(el, { attributes: true, attributeFilter: ['data-stale'] });
      return o;
    });
  }, panels);
  await edit();
  return page.evaluate(() => window.__stale);
}

/** An edit of a scenario input: the plan is marked out of date at once, then replaced. */
async function replanned(page, edit) {
  const marks = await staleMarks(page, ['panel-track'], edit);
  assert.match(marks['panel-track'] ?? 'not marked', /Out of date — re-run/, 'results marked out of date');
  await page.waitForSelector('#panel-track[data-plan]:not([data-plan=""]):not([data-stale]):not([data-busy])');
  await settled(page);
}

const num = async (page, selector, attr) => Number(await page.getAttribute(selector, attr));

test('a jet-stream sounding keeps its surface wind in the plan and in the views', async () => {
  const s = await openPage();
  const { page } = s;
  await page.waitForSelector('#panel-track[data-plan]:not([data-plan=""]):not([data-busy])');
  assert.equal(await page.inputValue('#wind-cap'), '', 'no wind cap by default');
  await page.check('#wind-kind-sounding');
  await page.fill('#wind-text', OTX);
  await page.waitForFunction((n) => (document.querySelector('#wind-fieldset').dataset.parsed || '') === `sounding:${n}:ok`, OTX.length);
  // (An empty sounding box had no plan to mark out of date: the new plan simply arrives.)
  await page.waitForSelector('#panel-track[data-plan]:not([data-plan=""]):not([data-busy])');
  const planned = await num(page, '#panel-track', 'data-surface-wind-ms');
  const drawn = await num(page, '#panel-wind', 'data-surface-speed-ms');
  assert.ok(Math.abs(planned - OTX_SURFACE_MS) < 1e-9, `plan's surface wind ${planned} m/s`);
  assert.equal(drawn, planned, 'the wind view draws the planned surface wind');
  assert.ok((await num(page, '#panel-wind', 'data-max-speed-ms')) > 72, 'the jet stream is drawn as given');
  assert.equal(await page.isHidden('#wind-notice'), true);
  assert.match(await page.textContent('#plan-summary'), /Surface wind.*4\.1/s);

  // A 30 m/s cap by the default rule changes nothing the drop flies through.
  await replanned(page, () => page.fill('#wind-cap', '30'));
  assert.equal(await num(page, '#panel-track', 'data-surface-wind-ms'), planned);
  assert.equal(await num(page, '#panel-wind', 'data-surface-speed-ms'), planned);
  assert.equal(await page.isHidden('#wind-notice'), true);

  // The paper's rule scales the whole sounding, the surface wind with it, and the page says so.
  await replanned(page, () => page.selectOption('#wind-cap-rule', 'scale-profile'));
  const scaled = await num(page, '#panel-track', 'data-surface-wind-ms');
  assert.ok(scaled < 0.5 * planned, `scaled surface wind ${scaled} m/s`);
  assert.equal(await num(page, '#panel-wind', 'data-surface-speed-ms'), scaled, 'the view draws the scaled winds');
  assert.ok(Math.abs((await num(page, '#panel-wind', 'data-max-speed-ms')) - 30) < 1e-9);
  assert.equal(await page.isVisible('#wind-notice'), true);
  const notice = await page.textContent('#wind-notice');
  assert.match(notice, /scales the whole profile/);
  assert.match(notice, /by 0\.41\d/);
  assert.match(await page.textContent('#plan-summary'), /Winds changed/);
  await page.locator('#wind-fieldset').screenshot({ path: path.join(OUT, 'wind-cap-notice.png') });

  // A cap that clips levels below the release: the notice names them; the surface is kept.
  await replanned(page, () => page.selectOption('#wind-cap-rule', 'clip-flown'));
  await replanned(page, () => page.fill('#wind-cap', '4.3'));
  assert.equal(await page.isVisible('#wind-notice'), true);
  assert.match(await page.textContent('#wind-notice'), /clips \d+ levels? the drop flies through/);
  assert.equal(await num(page, '#panel-track', 'data-surface-wind-ms'), planned);
  assert.equal(await num(page, '#panel-wind', 'data-surface-speed-ms'), planned);
  assert.ok((await num(page, '#panel-wind', 'data-max-speed-ms')) > 72, 'levels above the release as given');

  // No cap again: the input's winds.
  await replanned(page, () => page.fill('#wind-cap', ''));
  assert.equal(await page.isHidden('#wind-notice'), true);
  assert.equal(await num(page, '#panel-track', 'data-surface-wind-ms'), planned);
  await done(s);
});

test('a Monte Carlo from an out-of-reach release reports it out of reach; edits mark it out of date', async () => {
  const s = await openPage();
  const { page } = s;
  await page.waitForSelector('#panel-track[data-plan]:not([data-plan=""]):not([data-busy])');
  // 8 m/s from the west, released 2.5 km east (upwind of nothing: the target is behind the wind).
  await replanned(page, () => page.fill('#wind-from', '270'));
  await replanned(page, () => page.fill('#wind-speed', '8'));
  await replanned(page, () => page.fill('#release-north', '0'));
  await replanned(page, () => page.fill('#release-east', '2500'));
  await replanned(page, () => page.fill('#release-heading', '270'));
  assert.match(await page.textContent('#plan-summary'), /target out of reach/);
  assert.equal(await page.inputValue('#mc-release-kind'), 'around-release', 'drops start around the release by default');
  await page.fill('#mc-runs', '8');
  await page.click('#btn-mc-run');
  await page.waitForSelector('#panel-mc[data-state="done"]', { timeout: 60_000 });
  assert.equal(await page.getAttribute('#panel-mc', 'data-unreachable'), '8');
  const rows = await page.$$eval('#mc-stats tr', (trs) => Object.fromEntries(trs.map((tr) => [tr.cells[0].textContent, tr.cells[1].textContent])));
  assert.equal(rows['Target out of reach at release (η < 0)'], '8 of 8');
  assert.match(rows['Drops start'], /around the release: σ 50\.0 m north, 50\.0 m east, heading σ 15°/);
  assert.equal(await page.getAttribute('#panel-mc', 'data-stale'), null);
  await page.locator('#panel-mc').screenshot({ path: path.join(OUT, 'monte-carlo-out-of-reach.png') });

  // A campaign input changes: the statistics are out of date, the plan is not.
  await page.fill('#mc-sigma-north-m', '80');
  assert.equal(await page.getAttribute('#panel-mc', 'data-stale'), 'true');
  assert.match(await page.textContent('#panel-mc .stale-banner'), /Out of date — re-run/);
  assert.equal(await page.getAttribute('#panel-track', 'data-stale'), null);
  // Running again makes them current.
  await page.click('#btn-mc-run');
  await page.waitForSelector('#panel-mc[data-state="done"]', { timeout: 60_000 });
  assert.equal(await page.getAttribute('#panel-mc', 'data-stale'), null);
  assert.equal(await page.$('#panel-mc .stale-banner'), null);
  // Moving the release point: the plan and the statistics are out of date, the release map (η
  // over release points at this altitude and heading) is not.
  await page.waitForSelector('#panel-release[data-map="true"]:not([data-stale])');
  let marks = await staleMarks(page, ['panel-track', 'panel-release', 'panel-mc'], () => page.fill('#release-east', '0'));
  assert.match(marks['panel-track'], /Out of date — re-run/);
  assert.match(marks['panel-mc'], /Out of date — re-run/);
  assert.equal(marks['panel-release'], null);
  await page.waitForSelector('#panel-track[data-plan]:not([data-plan=""]):not([data-stale]):not([data-busy])');
  // The release altitude: plan, release map and statistics are all out of date at once.
  await page.waitForSelector('#panel-release[data-map="true"]:not([data-stale])');
  marks = await staleMarks(page, ['panel-track', 'panel-release'], () => page.fill('#release-alt', '700'));
  assert.match(marks['panel-track'], /Out of date — re-run/);
  assert.match(marks['panel-release'], /Out of date — re-run/);
  await page.waitForSelector('#panel-track[data-plan]:not([data-plan=""]):not([data-stale]):not([data-busy])');
  // The plan and the map are recomputed on their own; the Monte Carlo waits for a re-run.
  await page.waitForSelector('#panel-release[data-map="true"]:not([data-stale])');
  assert.equal(await page.getAttribute('#panel-mc', 'data-stale'), 'true');

  // The paper's protocol is an explicit choice, and the table says which was run.
  await page.selectOption('#mc-release-kind', 'paper-square');
  assert.equal(await page.isVisible('#mc-half-width-m'), true);
  assert.equal(await page.isHidden('#mc-sigma-north-m'), true);
  await page.click('#btn-mc-run');
  await page.waitForSelector('#panel-mc[data-state="done"]', { timeout: 60_000 });
  const paper = await page.$$eval('#mc-stats tr', (trs) => Object.fromEntries(trs.map((tr) => [tr.cells[0].textContent, tr.cells[1].textContent])));
  assert.match(paper['Drops start'], /paper protocol: square ±400\.0 m about the target \(wind-fixed\), random heading/);
  await done(s);
});

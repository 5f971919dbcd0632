// Issue 15's rough edges of the page, each as a newcomer met it: after m → ft the release map
// shows the same ground (not zoomed 3.28×); "Reset to defaults" clears the Monte Carlo results and
// can be undone; the page refuses sounding text over the core's 4 MiB with the core's sizes; focus
// on "Load scenario JSON" is visible; the seven PNG buttons have different accessible names; the
// Monte Carlo scatter is sized for the CEP circles, drawn over the landings. No console errors;
// waits are on states the page sets.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { pageSuite, closeChecked, settled } from './helpers.mjs';

const suite = pageSuite();

const toPixel = (page, plot, x, y) => page.evaluate(([n, a, b]) => window.__parafoilTest.toPixel(n, a, b), [plot, x, y]);

test('after m → ft the release map shows the same ground', async () => {
  const s = await suite.open();
  const { page } = s;
  const [north, east] = [Number(await page.inputValue('#release-north')), Number(await page.inputValue('#release-east'))];
  const inMetres = await toPixel(page, 'release', east, north);
  const corner = await toPixel(page, 'release', east + 500, north - 300);
  await page.check('input[name="unit-length"][value="ft"]');
  await settled(page);
  const ft = 1 / 0.3048;
  const inFeet = await toPixel(page, 'release', east * ft, north * ft);
  const cornerFt = await toPixel(page, 'release', (east + 500) * ft, (north - 300) * ft);
  for (const [a, b] of [[inMetres, inFeet], [corner, cornerFt]]) {
    assert.ok(Math.abs(a[0] - b[0]) < 1 && Math.abs(a[1] - b[1]) < 1, `same pixel in m and ft: ${a} vs ${b}`);
  }
  // And back.
  await page.check('input[name="unit-length"][value="m"]');
  await settled(page);
  const back = await toPixel(page, 'release', east, north);
  assert.ok(Math.abs(back[0] - inMetres[0]) < 1 && Math.abs(back[1] - inMetres[1]) < 1, `${back} vs ${inMetres}`);
  await closeChecked(s);
});

test('"Reset to defaults" clears the Monte Carlo results and "Undo reset" brings the scenario back', async () => {
  const s = await suite.open();
  const { page } = s;
  await page.fill('#release-alt', '800');
  await page.fill('#mc-runs', '8');
  await settled(page);
  await page.click('#btn-mc-run');
  await page.waitForSelector('#panel-mc[data-state="done"]');
  assert.ok((await page.$$('#mc-stats tr')).length > 0);
  assert.equal(await page.isHidden('#btn-undo-reset'), true, 'no undo before a reset');

  await page.click('#btn-reset');
  await settled(page);
  assert.equal(await page.inputValue('#release-alt'), '600');
  assert.equal((await page.$$('#mc-stats tr')).length, 0, 'the statistics of the old scenario are gone');
  assert.equal(await page.getAttribute('#view-scatter', 'data-landings'), null);
  assert.equal(await page.isDisabled('#btn-mc-csv'), true, 'no landings CSV of the old campaign');
  assert.equal(await page.getAttribute('#panel-mc', 'data-state'), 'idle');
  assert.match(await page.textContent('#keep-status'), /Undo reset/);

  await page.click('#btn-undo-reset');
  await settled(page);
  assert.equal(await page.inputValue('#release-alt'), '800', 'the scenario before the reset');
  assert.equal(await page.inputValue('#mc-runs'), '8');
  assert.equal(await page.isHidden('#btn-undo-reset'), true);
  assert.match(await page.textContent('#keep-status'), /Reset undone/);

  // An edit after a reset ends the undo (it would throw the edit away).
  await page.click('#btn-reset');
  await settled(page);
  assert.equal(await page.isVisible('#btn-undo-reset'), true);
  await page.fill('#release-alt', '700');
  await settled(page);
  assert.equal(await page.isHidden('#btn-undo-reset'), true);
  await closeChecked(s);
});

test("sounding text over the core's 4 MiB is refused with the core's sizes", async () => {
  const s = await suite.open();
  const { page } = s;
  await page.check('#wind-kind-sounding');
  // 4 MiB + 1 byte: two-byte characters, so fewer characters than bytes.
  const text = '°'.repeat(2 * 1024 * 1024) + 'x';
  await page.fill('#wind-text', text);
  await page.waitForFunction(() => document.querySelector('#wind-error').textContent.length > 0);
  assert.equal(await page.textContent('#wind-error'), 'The sounding is 4,194,305 bytes; the planner reads at most 4 MiB (4,194,304 bytes) of sounding text.');
  assert.equal(await page.getAttribute('#wind-text', 'aria-invalid'), 'true');
  await closeChecked(s);
});

test('focus on "Load scenario JSON" is visible; the PNG buttons are told apart', async () => {
  const s = await suite.open();
  const { page } = s;
  await page.focus('#btn-save-scenario');
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement?.id), 'file-load-scenario');
  const outline = await page.$eval('label[for="file-load-scenario"]', (l) => getComputedStyle(l).outlineStyle);
  assert.equal(outline, 'solid', 'the label drawn as the button shows the focus');
  await page.keyboard.press('Tab');
  assert.equal(await page.$eval('label[for="file-load-scenario"]', (l) => getComputedStyle(l).outlineStyle), 'none', 'and loses it after');

  const buttons = page.locator('[data-png]');
  assert.equal(await buttons.count(), 7);
  const names = [];
  for (let i = 0; i < 7; i++) {
    const b = buttons.nth(i);
    names.push(await b.getAttribute('aria-label'));
    assert.equal(await b.textContent(), 'PNG');
  }
  assert.equal(new Set(names).size, 7, `distinct names: ${names}`);
  for (const n of names) assert.match(n, /^PNG of the /, 'the name starts with the visible label');
  // Through the accessibility tree, as a screen reader finds them.
  assert.equal(await page.getByRole('button', { name: 'PNG of the release map', exact: true }).count(), 1);
  await closeChecked(s);
});

test('the Monte Carlo scatter is sized for the CEP circles and draws them over the landings', async () => {
  const s = await suite.open();
  const { page } = s;
  await page.fill('#mc-runs', '40');
  await settled(page);
  await page.click('#btn-mc-run');
  await page.waitForSelector('#panel-mc[data-state="done"]');
  const layers = await page.evaluate(() => window.__parafoilTest.layers('scatter'));
  const landings = layers.findIndex((l) => l.type === 'points' && /^landings/.test(l.label));
  const cep90 = layers.findIndex((l) => l.type === 'circle' && /^CEP90/.test(l.label));
  assert.ok(landings >= 0 && cep90 > landings, `the CEP circles drawn after the landings: ${layers.map((l) => l.label)}`);
  const rows = await page.$$eval('#mc-stats tr', (trs) => Object.fromEntries(trs.map((tr) => [tr.cells[0].textContent, tr.cells[1].textContent])));
  const r90 = Number.parseFloat(rows.CEP90);
  const [cx] = await toPixel(page, 'scatter', 0, 0);
  const [ex] = await toPixel(page, 'scatter', r90, 0);
  const [width, height] = await page.$eval('#view-scatter', (c) => [c.clientWidth, c.clientHeight]);
  const side = Math.min(width, height);
  // The view: CEP90 with room, or 2 R_min with room up to ten CEP90s (a tight campaign is drawn
  // about its landings); the CEP90 circle many points wide.
  const twoRmin = 2 * Number.parseFloat(rows.R_min);
  const ringsShown = Math.min(twoRmin, (10 * r90) / 1.2);
  const [rx] = await toPixel(page, 'scatter', ringsShown, 0);
  assert.ok(ex - cx >= 15, `CEP90 (${r90} m) drawn ${ex - cx} px wide of ${side}: not a dot under the points`);
  assert.ok(Math.max(ex, rx) - cx > side / 4, `the wider of CEP90 and 2 R_min (at most 10 CEP90) fills the view: ${Math.max(ex, rx) - cx} px of ${side}`);
  assert.ok(Math.max(ex, rx) - cx < side / 2 + 1, 'and fits in it');
  // Whatever the view leaves out is said under it.
  const outside = Number(await page.getAttribute('#view-scatter', 'data-outside'));
  if (outside) assert.match(await page.textContent('#mc-outside'), new RegExp(`^${outside} of \\d+ landings lie beyond the view`));
  else assert.equal(await page.textContent('#mc-outside'), '');
  await closeChecked(s);
});

test('η and τ are explained in plain words', async () => {
  const s = await suite.open();
  const { page } = s;
  const terms = await page.$$eval('#plan-summary dt', (dts) => Object.fromEntries(dts.map((dt) => [dt.textContent, dt.nextElementSibling.textContent])));
  assert.match(terms['Altitude margin η'], /^-?\d+\.\d\d \((\d+\.\d full circles? of height to spare|out of reach: not enough height for the shortest way in)\)$/);
  for (const k of ['Height to lose τ_f', 'Shortest way in uses τ_min', 'One full circle costs τ_360']) assert.ok(terms[k], `${k} listed`);
  const glossary = await page.textContent('#terms');
  assert.match(glossary, /What η and τ mean/);
  assert.match(glossary, /height to spare, counted in full circles: η = \(τ_f − τ_min\) \/ τ_360/);
  assert.match(glossary, /below 0 the target cannot be reached/);
  await closeChecked(s);
});

test('legends: the markers drawn, never over the data; hodograph labels kept inside the plot', async () => {
  const s = await suite.open();
  const { page } = s;
  await page.click('#btn-simulate');
  await page.waitForSelector('#panel-track[data-flight="true"]:not([data-busy])');
  await settled(page);
  for (const name of ['track', 'altitude', 'controls', 'margin', 'wind', 'release']) {
    const legend = await page.evaluate((n) => window.__parafoilTest.legend(n), name);
    assert.equal(legend.covered, 0, `the ${name} legend covers no data (or is drawn below the axes)`);
  }
  const track = await page.evaluate(() => window.__parafoilTest.legend('track'));
  const release = track.items.find((i) => i.label === 'release');
  assert.ok(release && release.kind === 'points' && release.shape === 'square', `the release's legend swatch is its square marker: ${JSON.stringify(track.items)}`);
  await page.selectOption('#wind-view', 'hodograph');
  await settled(page);
  const labels = (await page.evaluate(() => window.__parafoilTest.layers('wind'))).filter((l) => l.type === 'text');
  assert.ok(labels.length >= 2, 'height labels drawn');
  assert.ok(labels.every((l) => l.keepInside), 'every hodograph label is kept inside the plot');
  await closeChecked(s);
});

// Shared helpers for the browser end-to-end tests (node --test + playwright-core + Debian Chromium).
// Never downloads a browser: it drives the system Chromium (CHROMIUM env, default /usr/bin/chromium).
import { mkdtemp, mkdir, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { before, after } from 'node:test';
import { chromium } from 'playwright-core';

import { startServer } from '../../scripts/serve.mjs';

export const ROOT = resolve(fileURLToPath(new URL('../..', import.meta.url)));
export const OUTPUT_DIR = join(ROOT, 'test-output');
export const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';

export const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
];

/** Serves www/ and pkg/ on a free 127.0.0.1 port. Returns `{ url, close() }`. */
export async function serve() {
  return startServer({ port: 0 });
}

/**
 * Launches headless Chromium with a fresh user-data dir (removed by `close()`).
 * Returns `{ context, close() }`; open pages with `context.newPage()`.
 */
export async function launchBrowser() {
  const userDataDir = await mkdtemp(join(tmpdir(), 'parafoil-e2e-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM,
    headless: true,
    args: CHROMIUM_ARGS,
    viewport: { width: 1000, height: 700 },
  });
  return {
    context,
    async close() {
      await context.close();
      await rm(userDataDir, { recursive: true, force: true });
    },
  };
}

/** Generous timeout for loaded CI machines (2 cores shared with compilers). */
export const TIMEOUT_MS = 60_000;

/**
 * Opens a page in `browser` with the e2e timeouts and problem collection set up.
 * Returns `{ page, problems() }`.
 */
export async function openPage(browser) {
  const page = await browser.context.newPage();
  page.setDefaultTimeout(TIMEOUT_MS);
  page.setDefaultNavigationTimeout(TIMEOUT_MS);
  return { page, ...collectProblems(page) };
}

/**
 * Opens `url` in a fresh page of `browser` with the page's local storage cleared (the page
 * restores its last state from there; tests share one browser profile) unless `keep`,
 * `width` × `height`, and waits until the page is ready and settled (the first plan, map and
 * save done: nothing moves under the first click). Returns `{ page, problems() }`.
 */
export async function openFreshPage(browser, url, { width = 1280, height = 800, keep = false } = {}) {
  const { page, problems } = await openPage(browser);
  await page.setViewportSize({ width, height });
  if (!keep) {
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Storage.clearDataForOrigin', { origin: new URL(url).origin, storageTypes: 'local_storage' });
    await cdp.detach();
  }
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]');
  await settled(page);
  return { page, problems };
}

/** Asserts that `page` logged no problem, then closes it. */
/**
 * One server and one browser for a test file: registers node:test's `before`/`after` for them and
 * returns `open(url?, options?)`, a fresh page on them ([`openFreshPage`]; `url` defaults to the
 * server's, `options` to a 1280 × 900 viewport), and `url()`, the server's address.
 */
export function pageSuite({ width = 1280, height = 900 } = {}) {
  const shared = serverAndBrowser();
  return {
    open: (url = shared.server.url, options = {}) => openFreshPage(shared.browser, url, { width, height, ...options }),
    url: () => shared.server.url,
  };
}

/**
 * One server ([`serve`]) and one browser ([`launchBrowser`]) for a test file, started in
 * node:test's `before` and closed in its `after`: `{ server, browser }`, set once `before` ran.
 */
export function serverAndBrowser() {
  const shared = { server: undefined, browser: undefined };
  before(async () => {
    shared.server = await serve();
    shared.browser = await launchBrowser();
  });
  after(async () => {
    await shared.browser?.close();
    await shared.server?.close();
  });
  return shared;
}

export async function closeChecked({ page, problems }) {
  const found = problems();
  if (found.length) throw new Error(`problems: ${found.join('\n')}`);
  await page.close();
}

/**
 * Records console errors, uncaught page errors and failed requests of `page`.
 * `problems()` lists them as strings: a test asserts it is empty.
 */
export function collectProblems(page) {
  const problems = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') problems.push(`console.error: ${msg.text()}`);
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) => {
    const why = req.failure()?.errorText;
    // A reload or navigation cancels the loads still in flight (the page's own module, a
    // worker's wasm): Chromium reports those as ERR_ABORTED. They are not failures of the page.
    if (why === 'net::ERR_ABORTED') return;
    problems.push(`request failed: ${req.url()} (${why})`);
  });
  page.on('response', (res) => {
    if (res.status() >= 400) problems.push(`HTTP ${res.status()}: ${res.url()}`);
  });
  return { problems: () => [...problems] };
}

/** Saves a full-page screenshot as test-output/<name>.png and returns its path. */
export async function screenshot(page, name) {
  await mkdir(OUTPUT_DIR, { recursive: true });
  const path = join(OUTPUT_DIR, `${name}.png`);
  await page.screenshot({ path, fullPage: true });
  return path;
}

/**
 * Waits until every result the page shows is for its current inputs: no debounce armed, no
 * worker request pending, nothing being saved, no drop plan or Monte Carlo running (the page's
 * `window.__parafoilTest.settled()`, www/js/testhook.js). The explicit state to wait on instead of
 * a timeout.
 */
export async function settled(page) {
  await page.waitForFunction(() => window.__parafoilTest?.settled() === true);
}

/**
 * Clicks data point (x, y) (display units) of plot `name` (`track`, `release`, …) drawn on the
 * canvas `selector`, through the plot's own data → pixel transform. Call on a settled page: the
 * transform is the one of the picture being clicked. Returns the CSS pixel clicked.
 */
export async function clickPlot(page, name, selector, x, y) {
  const [px, py] = await page.evaluate(([n, a, b]) => window.__parafoilTest.toPixel(n, a, b), [name, x, y]);
  await page.locator(selector).click({ position: { x: px, y: py } });
  return [px, py];
}

/**
 * Pastes `text` as the wind sounding the way a planner does (clipboard, select all, Ctrl+V) and
 * waits until the page has parsed exactly that text. Not `page.fill`: Playwright fills a textarea
 * through `execCommand('insertText')`, which Chromium runs in time quadratic in the text's lines
 * (the 231 KB, 3,221-line TFX page of tests/data/soundings took 47-53 s of the 60 s timeout, and
 * once went over it in CI); a real paste of that page takes 0.14 s.
 */
export async function pasteSounding(page, text) {
  await page.check('#wind-kind-sounding');
  await page.context().grantPermissions(['clipboard-read', 'clipboard-write'], { origin: new URL(page.url()).origin });
  await page.evaluate((t) => navigator.clipboard.writeText(t), text);
  await page.focus('#wind-text');
  await page.keyboard.press('ControlOrMeta+A');
  await page.keyboard.press('ControlOrMeta+V');
  await page.waitForFunction((n) => (document.querySelector('#wind-fieldset').dataset.parsed || '').startsWith(`sounding:${n}:`), text.length);
  await settled(page);
}

/** The sounding chooser's options as [value, text]. */
export const soundingOptions = (page) => page.$$eval('#wind-pick option', (os) => os.map((o) => [o.value, o.textContent]));

// The browser side of the end-to-end tests, in one place: Debian's Chromium driven by
// playwright-core (never a downloaded browser: `npx playwright install` fails on this machine) with
// the flags every test uses, the page at AEROPROP_URL (served by build.sh), waiting for it to show
// a result, console errors and uncaught exceptions collected per page, and teardown.
//
// A test file calls one of these at its top level; each registers its own before/after hooks:
//
//   const { open } = useBrowser();        // a browser for the file; `await open(url?, options?)`
//                                         //   gives a fresh { page, errors } per test
//   const session = usePage(url?, opts?); // a browser and one page shared by the file's tests:
//                                         //   session.page, session.errors (and session.open)
import { after, before } from 'node:test';
import { chromium } from 'playwright-core';

export const BASE_URL = process.env.AEROPROP_URL ?? 'http://127.0.0.1:8080/';

/** Generous: a wasm run takes a fraction of a second, but the machine may be busy. */
const RESULT_TIMEOUT_MS = 30_000;

const CHROMIUM_FLAGS = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

/** Debian's Chromium (or $CHROMIUM), headless. */
export async function launch() {
  return chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: CHROMIUM_FLAGS });
}

/**
 * Opens the page and collects console errors and uncaught exceptions into `errors`. Waits for
 * the first result unless `waitForResult` is false.
 */
export async function openPage(browser, url = BASE_URL, { width = 1280, height = 900, waitForResult = true } = {}) {
  const page = await browser.newPage({ viewport: { width, height }, acceptDownloads: true });
  const errors = [];
  page.on('console', (msg) => { if (msg.type() === 'error') errors.push(msg.text()); });
  page.on('pageerror', (err) => errors.push(String(err)));
  await page.goto(url);
  if (waitForResult) await waitForIdleResult(page, 0);
  return { page, errors };
}

/**
 * One browser for the test file: launched before its tests, closed after them. `open(url,
 * options)` opens a page in it (openPage's arguments after the browser). `then(session)`, if
 * given, runs in the same before hook once the browser is up (node:test may start a file's
 * before hooks together, so one that needs the browser must not be a hook of its own).
 */
export function useBrowser(then = async () => {}) {
  const session = {
    browser: null,
    open: (url, options) => openPage(session.browser, url, options),
  };
  before(async () => {
    session.browser = await launch();
    await then(session);
  });
  after(async () => { await session.browser?.close(); });
  return session;
}

/**
 * One browser and one page for the test file, opened at `url` (default: the page's default
 * scenario) before its tests and waited for: `session.page`, `session.errors` (what the page
 * logged as errors since it opened), and `session.open(...)` for another page in the browser.
 */
export function usePage(url = BASE_URL, options = {}) {
  const session = { page: null, errors: null, open: null };
  useBrowser(async (browser) => {
    session.open = browser.open;
    Object.assign(session, await browser.open(url, options));
  });
  return session;
}

/** Waits until a result newer than `generation` is shown and nothing more is pending. */
export async function waitForIdleResult(page, generation) {
  await page.waitForFunction(
    (g) => window.aeroprop && window.aeroprop.generation > g && !window.aeroprop.busy,
    generation, { timeout: RESULT_TIMEOUT_MS });
}

/** Runs `action` (edits, a click) and waits for the result it leads to. */
export async function afterResult(page, action) {
  const generation = await page.evaluate(() => window.aeroprop.generation);
  await action();
  await waitForIdleResult(page, generation);
}

export async function selectPreset(page, name) {
  await afterResult(page, () => page.selectOption('#preset-picker', name));
}

/**
 * Puts an ensemble spec (an object or JSON text) in the ensemble panel's JSON box and applies
 * it (the core checks it first); the panel's message, or null when it was accepted.
 */
export async function applyEnsembleSpec(page, spec) {
  await page.evaluate(() => { document.querySelector('#ensemble details.ens-json').open = true; });
  await page.fill('#ens-json', typeof spec === 'string' ? spec : JSON.stringify(spec));
  const applications = await page.evaluate(() => window.aeroprop.ensemble().applications);
  await page.click('#ens-apply-json');
  await page.waitForFunction((n) => window.aeroprop.ensemble().applications > n, applications);
  return page.evaluate(() => window.aeroprop.ensemble().message);
}

/**
 * Clicks the panel's Run and waits until that ensemble is done, refused or cancelled; the
 * panel afterwards. Polls every 100 ms rather than every frame, so that a benchmark's waiting
 * costs its runs nothing.
 */
export async function runEnsemble(page, { timeout = 120_000 } = {}) {
  const generation = await page.evaluate(() => window.aeroprop.ensemble().generation);
  await page.click('#ens-run');
  await page.waitForFunction((g) => {
    const e = window.aeroprop.ensemble();
    return e.generation > g && ['done', 'error', 'cancelled'].includes(e.state);
  }, generation, { timeout, polling: 100 });
  return page.evaluate(() => window.aeroprop.ensemble());
}

// The pipeline end to end: the page loads the wasm core and shows a trim computed in the browser
// that agrees with the command line's.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { launch, openPage } from './browser.mjs';

const CLI = process.env.AEROPROP_CLI ?? 'target/release/aeroprop';
let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser?.close(); });

test('the page trims the operating point in the browser as the CLI does', async () => {
  const { page, errors } = await openPage(browser);
  await page.selectOption('#op-engine', 'parker-fit');
  await page.waitForSelector('#op-table:not([hidden])');
  await page.waitForFunction(() => document.querySelector('#op-status').textContent.includes('WebAssembly'));
  const shown = Number(await page.textContent('td[data-key="alpha_deg"]'));
  const cli = JSON.parse(execFileSync(CLI, ['trim', '--mach', '6', '--altitude-m', '24000', '--engine', 'parker-fit']));
  assert.ok(Math.abs(shown - cli.alpha_deg) < 1e-4, `page ${shown} vs CLI ${cli.alpha_deg}`);
  assert.deepEqual(errors, []);
});

test('an altitude outside the atmosphere shows the reason, not a crash', async () => {
  const { page, errors } = await openPage(browser);
  await page.selectOption('#op-engine', 'parker-fit');
  await page.waitForSelector('#op-table:not([hidden])');
  await page.fill('#op-altitude', '120000');
  await page.dispatchEvent('#op-altitude', 'input');
  await page.waitForFunction(() => document.querySelector('#op-status').classList.contains('error'));
  assert.match(await page.textContent('#op-status'), /altitude_m/);
  assert.deepEqual(errors, []);
});

// "Export CSV" downloads the columns the command line writes for the same scenario.
//
// The file is the core's own CSV writer (the wasm handle's csv()), so the text is the CLI's
// format exactly: same header, rows, modes and models. And the numbers are the same doubles:
// every exp, ln, pow, sin... of the core goes through crate/src/numerics/math.rs, the `libm`
// crate on both targets (std would call the system's libm natively and Rust's port in wasm), so
// the downloaded file equals `aeroprop run --format csv` byte for byte.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { afterResult, selectPreset, useBrowser } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const { open } = useBrowser();

async function downloadCsv(page) {
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
  assert.match(download.suggestedFilename(), /\.csv$/);
  return readFileSync(await download.path(), 'utf8');
}

/** The page's file against the CLI's output, byte for byte; a failure names the first row. */
function compareCsv(t, pageCsv, cliCsv) {
  const pageRows = pageCsv.split('\n');
  const cliRows = cliCsv.split('\n');
  assert.equal(pageRows[0], cliRows[0], 'same header');
  assert.equal(pageRows.length, cliRows.length, 'same number of rows');
  const i = cliRows.findIndex((line, k) => line !== pageRows[k]);
  assert.equal(i, -1, `row ${i} differs\npage: ${pageRows[i]}\nCLI:  ${cliRows[i]}`);
  t.diagnostic(`${cliRows.length - 2} rows byte-identical to the CLI's`);
}

test('the exported CSV is `aeroprop run --format csv` byte for byte', async (t) => {
  const { page, errors } = await open();
  await selectPreset(page, 'elevator-disturbance');
  const pageCsv = await downloadCsv(page);
  const scenario = await page.evaluate(() => window.aeroprop.scenarioText);
  assert.ok(pageCsv.endsWith('\n') && !pageCsv.endsWith('\n\n'), 'one final newline, as the CLI writes');
  compareCsv(t, pageCsv, cli(['run', '{scenario}', '--format', 'csv'], scenario));
  assert.deepEqual(errors, []);
});

test('the exported CSV matches `aeroprop run --format csv` for a preset', async (t) => {
  const { page, errors } = await open();
  await selectPreset(page, 'critical-engine');
  const pageCsv = await downloadCsv(page);
  const scenario = await page.evaluate(() => window.aeroprop.scenarioText);
  const cliCsv = cli(['run', '{scenario}', '--format', 'csv'], scenario);
  assert.ok(pageCsv.endsWith('\n') && !pageCsv.endsWith('\n\n'), 'one final newline, as the CLI writes');
  compareCsv(t, pageCsv, cliCsv);
  assert.deepEqual(errors, []);
});

test('the exported CSV matches the CLI for an edited scenario with a run that stops early', async (t) => {
  const { page, errors } = await open();
  await selectPreset(page, 'fuel-step');
  await afterResult(page, async () => {
    await page.selectOption('#f-altitude-kind', 'step');
    await page.fill('#f-step-t', '2');
    await page.fill('#f-step-delta', '5000');
    // The widest shaping limits: the step is flown almost unshaped and both runs stop.
    await page.fill('#f-shape-rate', '200');
    await page.fill('#f-shape-accel', '50');
    await page.fill('#f-shape-rate-change', '400');
  });
  assert.equal(await page.locator('#stop-notes li').count(), 2, 'both runs stop, and the page says so');
  const pageCsv = await downloadCsv(page);
  const scenario = await page.evaluate(() => window.aeroprop.scenarioText);
  compareCsv(t, pageCsv, cli(['run', '{scenario}', '--format', 'csv'], scenario));
  assert.deepEqual(errors, []);
});

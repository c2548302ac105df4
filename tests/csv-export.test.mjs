// "Export CSV" downloads the columns the command line writes for the same scenario.
//
// The file is the core's own CSV writer (the wasm handle's csv()), so the text is the CLI's
// format exactly: same header, rows, modes and models. And the numbers are the same doubles:
// every exp, ln, pow, sin... of the core goes through crate/src/math.rs, the `libm` crate on
// both targets (std would call the system's libm natively and Rust's port in wasm), so the
// downloaded file equals `aeroprop run --format csv` byte for byte (but see RICCATI_ULPS).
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

// Not yet byte for byte where the LQR design differs in the last bits between the builds:
// critical-engine's and fuel-step's trims (std's ln and exp in the Riccati solver's matrix sign
// iteration, crate/src/control/riccati.rs, not routed through crate/src/math.rs yet: the only
// difference left; see cli-page-parity.test.mjs). There the numbers are checked to 1e-8 of each column's scale (1.3e-9
// measured) and everything else exactly; a scenario whose design agrees must match byte for byte.
const RICCATI_ULPS = 1e-8;

/**
 * The page's file against the CLI's output: byte for byte (`tol` 0), or with every text field
 * exact and the numbers to `tol` of each column's scale. A failure names the row.
 */
function compareCsv(t, pageCsv, cliCsv, tol = 0) {
  const pageRows = pageCsv.split('\n');
  const cliRows = cliCsv.split('\n');
  assert.equal(pageRows[0], cliRows[0], 'same header');
  assert.equal(pageRows.length, cliRows.length, 'same number of rows');
  if (pageCsv === cliCsv) {
    t.diagnostic(`${cliRows.length - 2} rows byte-identical to the CLI's`);
    return;
  }
  const i = cliRows.findIndex((line, k) => line !== pageRows[k]);
  assert.ok(tol > 0, `row ${i} differs\npage: ${pageRows[i]}\nCLI:  ${cliRows[i]}`);
  const header = cliRows[0].split(',');
  const table = (rows) => rows.slice(1, -1).map((line) => line.split(','));
  const [page, native] = [table(pageRows), table(cliRows)];
  const scale = header.map((_, j) => Math.max(1e-300, ...native.map((row) => Math.abs(Number(row[j])) || 0)));
  native.forEach((row, r) => row.forEach((b, j) => {
    const a = page[r][j];
    if (a === b) return;
    const numeric = a !== '' && b !== '' && Number.isFinite(Number(a)) && Number.isFinite(Number(b));
    assert.ok(numeric, `row ${r + 1} ${header[j]}: '${a}' vs '${b}' (text must match exactly)`);
    assert.ok(Math.abs(Number(a) - Number(b)) <= tol * scale[j], `row ${r + 1} ${header[j]}: ${a} vs ${b}`);
  }));
  t.diagnostic(`numbers to ${tol} of each column's scale (the Riccati solver's ulps)`);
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
  compareCsv(t, pageCsv, cliCsv, RICCATI_ULPS);
  assert.deepEqual(errors, []);
});

test('the exported CSV matches the CLI for an edited scenario with a run that stops early', async (t) => {
  const { page, errors } = await open();
  await selectPreset(page, 'fuel-step');
  await afterResult(page, async () => {
    await page.selectOption('#f-altitude-kind', 'step');
    await page.fill('#f-step-t', '2');
    await page.fill('#f-step-delta', '5000');
  });
  assert.equal(await page.locator('#stop-notes li').count(), 2, 'both runs stop, and the page says so');
  const pageCsv = await downloadCsv(page);
  const scenario = await page.evaluate(() => window.aeroprop.scenarioText);
  compareCsv(t, pageCsv, cli(['run', '{scenario}', '--format', 'csv'], scenario), RICCATI_ULPS);
  assert.deepEqual(errors, []);
});

// "Export CSV" downloads the columns the command line writes for the same scenario.
//
// The file is the core's own CSV writer (the wasm handle's csv()), so the text is the CLI's
// format exactly: same header, rows, modes and models. The numbers agree to the last few bits
// only: the wasm build and the native build use different implementations of exp, pow, sin...
// (Rust's libm port against the system's libm), which differ by an ulp here and there. The test
// compares the text exactly where it can and the numbers to 1e-6 of each column's scale.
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

function compareCsv(t, pageCsv, cliCsv) {
  const pageRows = pageCsv.trimEnd().split('\n').map((line) => line.split(','));
  const cliRows = cliCsv.trimEnd().split('\n').map((line) => line.split(','));
  assert.deepEqual(pageRows[0], cliRows[0], 'same header');
  assert.equal(pageRows.length, cliRows.length, 'same number of rows');
  const header = cliRows[0];
  const scale = header.map((_, j) => Math.max(1e-300, ...cliRows.slice(1).map((row) => Math.abs(Number(row[j])) || 0)));
  let identical = 0;
  for (let i = 1; i < cliRows.length; i++) {
    if (pageRows[i].join(',') === cliRows[i].join(',')) identical++;
    for (let j = 0; j < header.length; j++) {
      const a = pageRows[i][j];
      const b = cliRows[i][j];
      if (a === b) continue;
      const numeric = a !== '' && b !== '' && Number.isFinite(Number(a)) && Number.isFinite(Number(b));
      assert.ok(numeric, `row ${i} ${header[j]}: '${a}' vs '${b}' (text must match exactly)`);
      assert.ok(Math.abs(Number(a) - Number(b)) <= 1e-6 * scale[j], `row ${i} ${header[j]}: ${a} vs ${b}`);
    }
  }
  t.diagnostic(`${identical} of ${cliRows.length - 1} rows byte-identical to the CLI's`);
}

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
  });
  assert.equal(await page.locator('#stop-notes li').count(), 2, 'both runs stop, and the page says so');
  const pageCsv = await downloadCsv(page);
  const scenario = await page.evaluate(() => window.aeroprop.scenarioText);
  compareCsv(t, pageCsv, cli(['run', '{scenario}', '--format', 'csv'], scenario));
  assert.deepEqual(errors, []);
});

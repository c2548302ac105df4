// The controller view shows the gain vector and the open- and closed-loop poles the core
// designed, the same as `aeroprop run` reports for the scenario, and a gain schedule's designs as
// `aeroprop margins` reports them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { deflateRawSync } from 'node:zlib';
import { afterResult, BASE_URL, selectPreset, useBrowser } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const { open } = useBrowser();

const close = (a, b) => Math.abs(a - b) <= 1e-6 * Math.max(1, Math.abs(b));

test('gains and poles are those of `aeroprop run`, and follow the weights', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'controller-check');
  await afterResult(page, () => page.fill('#f-controller-q-diag-2', '4'));
  const shown = await page.evaluate(() => ({
    controller: window.aeroprop.result().controller,
    scenario: window.aeroprop.scenarioText,
  }));
  assert.deepEqual(JSON.parse(shown.scenario).controller.q_diag, [0, 0, 4, 0, 1, 1]);
  const native = JSON.parse(cli(['run', '{scenario}'], shown.scenario)).controller;
  shown.controller.gain.forEach((k, i) => assert.ok(close(k, native.gain[i]), `K[${i}] ${k} vs ${native.gain[i]}`));
  for (const key of ['open_loop_eigenvalues', 'closed_loop_eigenvalues']) {
    assert.equal(shown.controller[key].length, native[key].length);
    shown.controller[key].forEach((z, i) => assert.ok(close(z.re, native[key][i].re) && close(z.im, native[key][i].im), `${key}[${i}]`));
  }
  assert.ok(shown.controller.closed_loop_eigenvalues.every((z) => z.re < 0), 'the closed loop is stable');
  // Shown as numbers in the tables and as points on the pole plot.
  assert.equal(await page.locator('#gain-table tr').count(), 6);
  // The table's columns: the design model's open loop and closed loop (all six states) and the
  // two flown loops (six each).
  assert.equal(await page.locator('#poles-table tbody tr').count(), 6);
  assert.equal(await page.locator('#poles-chart canvas').count(), 1);
  assert.match(await page.textContent('#riccati-note'), /relative residual/);
  assert.deepEqual(errors, []);
});

test('a gain schedule is shown: its designs\' gains against Mach and margins, those of `aeroprop margins`', async () => {
  const scenario = JSON.parse(cli(['preset', 'acceleration-protected']));
  scenario.duration_s = 5;
  scenario.fuel_steps = [];
  scenario.altitude_command = { kind: 'hold' };
  scenario.controller.schedule = { mach: [5.0, 5.1, 5.2, 5.3] };
  const text = JSON.stringify(scenario);
  const link = `${BASE_URL}#s=1.${Buffer.from(deflateRawSync(Buffer.from(text))).toString('base64url')}`;
  const { page, errors } = await open(link);
  const native = JSON.parse(cli(['margins', '{scenario}'], text)).schedule;
  assert.equal(native.length, 4);
  await page.waitForSelector('#schedule-view:not([hidden])');
  assert.equal(await page.locator('#schedule-table tbody tr').count(), 4);
  assert.equal(await page.locator('#schedule-chart canvas').count(), 1);
  const shown = await page.evaluate(() => [...document.querySelectorAll('#schedule-table tbody tr')]
    .map((row) => [...row.cells].map((c) => Number(c.textContent.replace('−', '-')))));
  shown.forEach((cells, i) => {
    assert.ok(close(cells[0], native[i].mach), `Mach ${cells[0]}`);
    // K α to K w, to the 5 digits shown.
    [1, 2, 3, 4, 5].forEach((k, j) => {
      const want = native[i].gain[k];
      assert.ok(Math.abs(cells[2 + j] - want) <= 5e-5 * Math.abs(want), `design ${i} K[${k}] ${cells[2 + j]} vs ${want}`);
    });
  });
  // Without a schedule the block is hidden.
  await selectPreset(page, 'controller-check');
  assert.equal(await page.locator('#schedule-view').isHidden(), true);
  assert.deepEqual(errors, []);
});

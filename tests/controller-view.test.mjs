// The controller view shows the gain vector and the open- and closed-loop poles the core
// designed, the same as `aeroprop run` reports for the scenario.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, useBrowser } from './support/page.mjs';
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

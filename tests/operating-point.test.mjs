// The trimmed operating point shown in the controller view is the command line's trim:
// the page trims in the browser (wasm, in the worker) as `aeroprop trim` does natively.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, useBrowser } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const { open } = useBrowser();

const TOLERANCE = 1e-6; // wasm and native libm differ in the last bits, nothing more

test('a full trim with the Parker fit agrees with `aeroprop trim`', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'fuel-step');
  await afterResult(page, async () => {
    await page.selectOption('#f-engine', 'parker-fit');
    await page.selectOption('#f-trim', 'full');
  });
  const shown = await page.evaluate(() => window.aeroprop.result().trim);
  const native = JSON.parse(cli(['trim', '--mach', '6', '--altitude-m', '24000', '--engine', 'parker-fit']));
  for (const key of ['alpha_deg', 'delta_e_deg', 'phi1', 'thrust_N_per_m']) {
    assert.ok(Math.abs(shown[key] - native[key]) <= TOLERANCE * Math.max(1, Math.abs(native[key])),
      `${key}: page ${shown[key]} vs CLI ${native[key]}`);
  }
  const table = Number(await page.textContent('#trim-table td[data-key="alpha_deg"]'));
  assert.ok(Math.abs(table - native.alpha_deg) < 1e-3, `table shows ${table}`);
  assert.equal(await page.textContent('#trim-table td[data-key="mode"]'), 'unmodelled');
  assert.deepEqual(errors, []);
});

test('a fixed-fuel trim with the one-dimensional engine agrees with `aeroprop trim --phi1`', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'critical-engine');
  const shown = await page.evaluate(() => window.aeroprop.result().trim);
  const native = JSON.parse(cli(['trim', '--mach', '5', '--altitude-m', '22000', '--phi1', '0.56']));
  for (const key of ['alpha_deg', 'delta_e_deg', 'vdot_m_s2', 'margin']) {
    assert.ok(Math.abs(shown[key] - native[key]) <= TOLERANCE * Math.max(1, Math.abs(native[key])),
      `${key}: page ${shown[key]} vs CLI ${native[key]}`);
  }
  assert.equal(shown.mode, native.mode);
  assert.deepEqual(errors, []);
});

test('an altitude outside the atmosphere shows the reason next to the field, not a crash', async () => {
  const { page, errors } = await open();
  const before = await page.evaluate(() => window.aeroprop.generation);
  await page.fill('#f-altitude', '120000');
  await page.waitForSelector('#f-altitude[aria-invalid="true"]');
  // The field's help, then its error (www/field-help.js).
  const message = await page.textContent(`#${(await page.getAttribute('#f-altitude', 'aria-describedby')).split(' ').at(-1)}`);
  assert.match(message, /at most 50000/);
  assert.match(await page.textContent('#status'), /Not simulated/);
  assert.equal(await page.evaluate(() => window.aeroprop.generation), before, 'the last good plots stay');
  assert.deepEqual(errors, []);
});

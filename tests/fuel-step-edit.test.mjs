// Editing a fuel step re-simulates and changes the thrust plot, and only after the step.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, useBrowser } from './support/page.mjs';

const { open } = useBrowser();

const thrust = (page) => page.evaluate(() => window.aeroprop.plotted('thrust'));

test('editing a fuel step changes the thrust plot from the step on', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'fuel-step');
  const before = await thrust(page);
  // The first step (phi1 +0.25 at 15 s) becomes +0.15.
  await afterResult(page, () => page.fill('#f-fuel-steps-0-delta-phi', '0.15'));
  const after = await thrust(page);
  assert.deepEqual(after.data[0], before.data[0], 'same sample instants');
  const t = after.data[0];
  for (let series = 1; series < after.data.length; series++) {
    const early = t.findIndex((x) => x >= 14.9);
    const late = t.findIndex((x) => x >= 20);
    assert.deepEqual(after.data[series].slice(0, early), before.data[series].slice(0, early),
      `${after.labels[series]}: unchanged before the step`);
    assert.ok(after.data[series][late] < before.data[series][late] - 1,
      `${after.labels[series]}: less thrust at 20 s with the smaller step`);
  }
  assert.equal(await page.inputValue('#preset-picker'), '', 'the picker says the scenario is edited');
  assert.deepEqual(errors, []);
});

test('adding and removing fuel steps with the keyboard re-plots', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'critical-engine');
  const before = await thrust(page);
  await afterResult(page, async () => {
    await page.focus('[data-add="fuel_steps"]');
    await page.keyboard.press('Enter');
  });
  // The new row takes the focus, so the user can type its time straight away.
  assert.equal(await page.evaluate(() => document.activeElement.dataset.path), 'fuel_steps[0].t_s');
  const added = await thrust(page);
  assert.notDeepEqual(added.data[1], before.data[1], 'the new step changes the thrust');
  await afterResult(page, async () => {
    await page.focus('[aria-label="Remove fuel step 1"]');
    await page.keyboard.press('Enter');
  });
  assert.deepEqual((await thrust(page)).data, before.data, 'removing it gives the preset back');
  assert.deepEqual(errors, []);
});

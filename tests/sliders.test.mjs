// The sliders beside the editor's main numbers (www/slider.js): one for each of the fuel
// steps' size and time, the disturbances' size and interval, phi1, Mach, altitude and the LQR
// weights; labelled, moved from the keyboard, kept in step with the number field both ways;
// their spans the schema's limits (the Mach range of the engine, the duration for times, a
// logarithmic span about a weight whose schema range is huge); a move re-simulates at once and
// one drag is one step of the undo history. (Their speed is the browser benchmark's "slider
// updates per second": tests/bench/browser-bench.mjs.)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, usePage, waitForIdleResult } from './support/page.mjs';

const session = usePage();

const scenario = (page) => page.evaluate(() => JSON.parse(window.aeroprop.scenarioText));
const span = (page, id) => page.evaluate((sliderId) => JSON.parse(document.getElementById(sliderId).dataset.span), id);

test('the main numbers have labelled sliders, and only they', async () => {
  const { page } = session;
  await selectPreset(page, 'critical-engine');
  await afterResult(page, () => page.click('[data-add="fuel_steps"]'));
  const sliders = await page.evaluate(() => [...document.querySelectorAll('#editor input[type="range"]')]
    .map((s) => ({ id: s.id, label: s.getAttribute('aria-label'), of: s.dataset.sliderFor })));
  const paths = await page.evaluate((list) => list.map((s) => document.getElementById(s.of).dataset.path), sliders);
  assert.deepEqual(paths.sort(), [
    'controller.q_diag[0]', 'controller.q_diag[1]', 'controller.q_diag[2]', 'controller.q_diag[3]',
    'controller.q_diag[4]', 'controller.q_diag[5]', 'controller.r',
    'elevator_disturbances[0].delta_deg', 'elevator_disturbances[0].end_s', 'elevator_disturbances[0].start_s',
    'fuel_steps[0].delta_phi', 'fuel_steps[0].t_s',
    'initial.altitude_m', 'initial.mach', 'initial.phi1',
  ]);
  for (const s of sliders) assert.match(s.label, /\S.*\(slider\)$/, `${s.id} is labelled`);
  assert.equal(sliders.find((s) => s.of === 'f-mach').label, 'Mach (slider)');
});

test('the spans come from the schema: Mach by engine, times to the duration, weights logarithmic', async () => {
  const { page } = session;
  await selectPreset(page, 'fuel-step');
  assert.deepEqual(await span(page, 'f-mach-slider'), { lo: 4, hi: 7, log: false, step: 0.1 }, "one-d's Mach range");
  assert.deepEqual(await span(page, 'f-fuel-steps-0-t-s-slider'), { lo: 0, hi: 30, log: false, step: 0.5 }, 'ends at the duration');
  assert.deepEqual(await span(page, 'f-altitude-slider'), { lo: 5000, hi: 50000, log: false, step: 100 });
  // Q h = 1 in a schema range of [0, 1e8]: three decades either side; Q V = 0: 0 to 10.
  assert.deepEqual(await span(page, 'f-controller-q-diag-2-slider'), { lo: 0.001, hi: 1000, log: true, step: null });
  assert.deepEqual(await span(page, 'f-controller-q-diag-0-slider'), { lo: 0, hi: 10, log: false, step: 0.1 });
  await page.selectOption('#f-engine', 'parker-fit');
  assert.deepEqual(await span(page, 'f-mach-slider'), { lo: 1, hi: 15, log: false, step: 0.1 }, "parker-fit's Mach range");
  await page.fill('#f-duration', '27');
  assert.equal((await span(page, 'f-fuel-steps-0-t-s-slider')).hi, 27);
  await page.waitForFunction(() => !window.aeroprop.busy);
});

test('slider and number field follow each other; a move re-simulates; a drag is one undo step', async () => {
  const { page, errors } = session;
  await selectPreset(page, 'fuel-step');
  const before = await scenario(page);
  // The number field moves the slider.
  await afterResult(page, () => page.fill('#f-fuel-steps-0-delta-phi', '0.3'));
  assert.equal(await page.inputValue('#f-fuel-steps-0-delta-phi-slider'), String(Math.round((0.3 + 2) / 0.01)));
  const typed = await page.evaluate(() => window.aeroprop.scenarioText);
  // The keyboard moves the slider and the number field, and each move is simulated.
  await afterResult(page, async () => {
    await page.focus('#f-fuel-steps-0-delta-phi-slider');
    await page.keyboard.press('ArrowRight');
  });
  assert.equal(await page.inputValue('#f-fuel-steps-0-delta-phi'), '0.31');
  assert.equal((await scenario(page)).fuel_steps[0].delta_phi, 0.31);
  // A drag with the mouse: many values, one gesture.
  const box = await page.locator('#f-fuel-steps-0-delta-phi-slider').boundingBox();
  const generation = await page.evaluate(() => window.aeroprop.generation);
  await page.mouse.move(box.x + box.width * 0.5, box.y + box.height / 2);
  await page.mouse.down();
  for (let i = 1; i <= 8; i++) {
    await page.mouse.move(box.x + box.width * (0.5 + i * 0.01), box.y + box.height / 2);
    await page.waitForTimeout(60);
  }
  await page.mouse.up();
  await waitForIdleResult(page, generation);
  const dragged = await scenario(page);
  assert.equal(await page.inputValue('#f-fuel-steps-0-delta-phi'), String(dragged.fuel_steps[0].delta_phi));
  assert.notEqual(dragged.fuel_steps[0].delta_phi, 0.31, 'the drag moved the value');
  assert.ok((await page.evaluate(() => window.aeroprop.generation)) > generation + 1, 'the drag showed results on its way');
  // One undo goes back over the whole drag, to the keyboard's value; then the typed one; then the preset.
  await afterResult(page, () => page.click('#undo'));
  assert.equal((await scenario(page)).fuel_steps[0].delta_phi, 0.31);
  await afterResult(page, () => page.click('#undo'));
  assert.equal(await page.evaluate(() => window.aeroprop.scenarioText), typed);
  await afterResult(page, () => page.click('#undo'));
  assert.deepEqual(await scenario(page), before);
  assert.equal(await page.inputValue('#f-fuel-steps-0-delta-phi-slider'), String(Math.round((0.25 + 2) / 0.01)));
  assert.deepEqual(errors, []);
});

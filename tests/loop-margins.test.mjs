// The controller panel's design model, flown loops and margins: the design model is an editor
// field that travels in the share link; the pole plot shows the design model's and both flown
// loops' poles with a legend entry each; the margins table and the Bode plots show what
// `aeroprop margins` answers for the scenario on the page.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, useBrowser } from './support/page.mjs';
import { cli, linkFragment } from './support/scenario.mjs';

const { open } = useBrowser();

const close = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(b));

/** The number a margins-table cell shows, as formatNumber writes it with 4 digits. */
const shown = (v, scale = 1) => {
  if (v === null) return '–';
  const x = v * scale;
  const decimals = Math.max(0, 3 - Math.floor(Math.log10(Math.abs(x))));
  return x.toFixed(decimals);
};

test('design model, flown poles, margins and Bode plots are those of `aeroprop margins`', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'elevator-disturbance');
  assert.equal(await page.inputValue('#f-design-model'), 'airframe');
  assert.deepEqual(await page.$$eval('#f-design-model option', (o) => o.map((x) => x.value)), ['airframe', 'with-engine']);
  for (const design of ['airframe', 'with-engine']) {
    if (design !== 'airframe') await afterResult(page, () => page.selectOption('#f-design-model', design));
    const shownState = await page.evaluate(() => ({
      loops: window.aeroprop.result().loops,
      scenario: window.aeroprop.scenarioText,
    }));
    const scenario = JSON.parse(shownState.scenario);
    assert.equal(scenario.controller.design_model, design);
    const native = JSON.parse(cli(['margins', '{scenario}'], shownState.scenario));
    const page_ = shownState.loops.margins;
    assert.equal(page_.design_model, design);
    page_.gain.forEach((k, i) => assert.ok(close(k, native.gain[i]), `K[${i}]`));
    for (const model of ['coupled', 'uncoupled']) {
      const [p, n] = [page_.closed_loop[model], native.closed_loop[model]];
      for (const key of ['gain_margin_db', 'phase_margin_deg', 'gain_crossover_rad_s', 'phase_crossover_rad_s', 'delay_margin_s']) {
        assert.ok(close(p[key], n[key]), `${model} ${key}: ${p[key]} vs ${n[key]}`);
      }
      p.eigenvalues.forEach((z, i) => assert.ok(close(z.re, n.eigenvalues[i].re) && close(z.im, n.eigenvalues[i].im), `${model} λ${i}`));
      // The table row shows the same numbers.
      const cells = await page.$$eval(`#margins-table tr[data-model="${model}"] td`, (tds) => tds.map((td) => td.textContent));
      assert.deepEqual(cells, [model, shown(n.gain_margin_db), shown(n.phase_margin_deg), shown(n.gain_crossover_rad_s),
        shown(n.phase_crossover_rad_s), shown(n.delay_margin_s, 1e3)]);
    }
    // The unstable speed mode is named, not an error.
    assert.match(await page.textContent('#margins-note'), /coupled loop unstable: λ = /);
    assert.match(await page.textContent('#design-model-note'), design === 'airframe' ? /airframe only/ : /with the engine/);
    // Poles: four sets on one plot, a legend entry each; the table lists the flown loops' six.
    const legend = await page.$$eval('#poles-chart .u-legend .u-series th', (ths) => ths.map((th) => th.textContent.trim()).filter(Boolean));
    assert.deepEqual(legend, ['design model, open loop ×', 'design model, closed loop ○', 'flown coupled □', 'flown uncoupled △']);
    assert.equal(await page.locator('#poles-table tbody tr').count(), 6);
    // Bode: magnitude and phase of both broken loops, from the core's frequency response.
    const responses = shownState.loops.responses;
    assert.equal(responses.coupled.omega_rad_s.length, 301);
    for (const id of ['#bode-magnitude-chart', '#bode-phase-chart']) {
      assert.equal(await page.locator(`${id} canvas`).count(), 1);
      const labels = await page.$$eval(`${id} .u-legend .u-series th`, (ths) => ths.map((th) => th.textContent.trim()).filter(Boolean));
      assert.deepEqual(labels, ['coupled L(jω)', 'uncoupled L(jω)']);
    }
    // At the reported gain crossover the plotted magnitude passes through 0 dB.
    const { omega_rad_s: w, magnitude_db: db } = responses.coupled;
    const wc = native.closed_loop.coupled.gain_crossover_rad_s;
    const i = w.findIndex((x) => x > wc);
    assert.ok(db[i - 1] > 0 && db[i] < 0, `|L| crosses 0 dB between ${w[i - 1]} and ${w[i]} rad/s`);
    // The design model travels in the share link.
    if (design === 'with-engine') {
      const { page: shared } = await open(new URL(linkFragment(scenario), page.url()).href);
      assert.equal(await shared.inputValue('#f-design-model'), 'with-engine');
      const other = await shared.evaluate(() => window.aeroprop.result().loops.margins.design_model);
      assert.equal(other, 'with-engine');
      await shared.close();
    }
  }
  assert.deepEqual(errors, []);
});

// Each of the paper's four cases plots: every time chart has data for both models, and a
// screenshot of each is saved under screenshots/ (git-ignored) for a person to look at.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { launch, openPage, PRESETS, selectPreset } from './browser.mjs';

const CHARTS = ['mach', 'altitude', 'attitude', 'pitch-rate', 'elevator', 'fuel', 'thrust', 'moment',
  'drag', 'mass-flow', 'margin', 'mode'];

let browser;
let page;
let errors;
before(async () => {
  browser = await launch();
  ({ page, errors } = await openPage(browser));
  mkdirSync('screenshots', { recursive: true });
});
after(async () => { await browser?.close(); });

for (const name of PRESETS) {
  test(`preset ${name} plots both models in every chart`, async (t) => {
    await selectPreset(page, name);
    const shown = await page.evaluate(() => JSON.parse(window.aeroprop.scenarioText).name);
    assert.equal(shown, name);
    for (const chart of CHARTS) {
      const { labels, data } = await page.evaluate((key) => window.aeroprop.plotted(key), chart);
      for (const model of ['coupled', 'uncoupled']) {
        const columns = labels.map((label, i) => [label, data[i]]).filter(([label]) => label?.endsWith(` ${model}`));
        assert.ok(columns.length > 0, `${chart}: a series for ${model}`);
        for (const [label, values] of columns) {
          const plotted = values.filter((v) => v !== null);
          assert.ok(plotted.length > 100, `${chart}: ${label} has data`);
          assert.ok(plotted.every(Number.isFinite), `${chart}: ${label} has no NaN`);
        }
      }
    }
    const ms = await page.evaluate(() => window.aeroprop.runMs);
    t.diagnostic(`${name}: run time in the status line ${Math.round(ms)} ms`);
    await page.waitForTimeout(300); // let the engine view draw its profiles
    await page.screenshot({ path: `screenshots/${name}.png`, fullPage: true });
    assert.deepEqual(errors, []);
  });
}

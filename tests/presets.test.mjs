// Each of the paper's four cases plots: every time chart has data for both models, and a
// screenshot of each is saved under screenshots/ (git-ignored) for a person to look at.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { selectPreset, usePage } from './support/page.mjs';
import { PRESETS } from './support/scenario.mjs';

const CHARTS = ['mach', 'altitude', 'attitude', 'pitch-rate', 'elevator', 'fuel', 'thrust', 'moment',
  'drag', 'mass-flow', 'margin', 'mode'];

const session = usePage();
before(() => mkdirSync('screenshots', { recursive: true }));

for (const name of PRESETS) {
  test(`preset ${name} plots both models in every chart`, async (t) => {
    await selectPreset(session.page, name);
    const shown = await session.page.evaluate(() => JSON.parse(window.aeroprop.scenarioText).name);
    assert.equal(shown, name);
    for (const chart of CHARTS) {
      const { labels, data } = await session.page.evaluate((key) => window.aeroprop.plotted(key), chart);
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
    const ms = await session.page.evaluate(() => window.aeroprop.runMs);
    t.diagnostic(`${name}: run time in the status line ${Math.round(ms)} ms`);
    await session.page.waitForTimeout(300); // let the engine view draw its profiles
    await session.page.screenshot({ path: `screenshots/${name}.png`, fullPage: true });
    assert.deepEqual(session.errors, []);
  });
}

// An automated accessibility scan: axe-core (node_modules/axe-core, injected into the page)
// finds no violation on the page as it loads, with every panel and disclosure open (the
// events, the engine and airframe parameters, the operability map's boundary values, the
// ensemble's spec JSON and its results after a small 2-D sweep and a Monte Carlo), at
// 1440x900 and on a 390x844 phone (its results and its scenario). Colour contrast (at least
// 4.5:1 for text) is among axe's rules.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { applyEnsembleSpec, runEnsemble, useBrowser } from './support/page.mjs';

const require = createRequire(import.meta.url);
const AXE = readFileSync(require.resolve('axe-core/axe.min.js'), 'utf8');

const { open } = useBrowser();

/** axe's violations on the page: [{ id, impact, nodes: [target and message] }]. */
async function violations(page) {
  if (!(await page.evaluate(() => Boolean(window.axe)))) await page.addScriptTag({ content: AXE });
  return page.evaluate(async () => {
    const result = await window.axe.run(document, { resultTypes: ['violations'] });
    return result.violations.map((v) => ({
      id: v.id, impact: v.impact,
      nodes: v.nodes.slice(0, 5).map((n) => `${n.target.join(' ')}: ${n.failureSummary?.split('\n')[1]?.trim() ?? ''}`),
    }));
  });
}

function openEverything(page) {
  return page.evaluate(() => document.querySelectorAll('details').forEach((d) => { d.open = true; }));
}

const SWEEP_2D = {
  version: 1, base: { preset: 'critical-engine' },
  sweep: [{ path: 'initial.phi1', from: 0.5, to: 0.6, steps: 2 }, { path: 'vehicle_params.moment_scale', from: 0.9, to: 1.1, steps: 2 }],
};
const MONTE_CARLO = {
  version: 1, base: { preset: 'critical-engine' },
  monte_carlo: { runs: 4, seed: 3, dispersions: [{ path: 'initial.phi1', normal: { mean: 0.56, sd: 0.01 } }] },
};

for (const [width, height] of [[1440, 900], [390, 844]]) {
  test(`axe finds no violation at ${width}x${height}: the page, its panels open, the ensemble's results`, async () => {
    const { page, errors } = await open(undefined, { width, height });
    assert.deepEqual(await violations(page), [], 'as loaded');
    await openEverything(page);
    assert.deepEqual(await violations(page), [], 'every disclosure open');
    for (const spec of [SWEEP_2D, MONTE_CARLO]) {
      assert.equal(await applyEnsembleSpec(page, spec), null);
      const done = await runEnsemble(page);
      assert.equal(done.state, 'done');
      await openEverything(page);
      assert.deepEqual(await violations(page), [], `the ensemble's results (${spec.sweep ? '2-D sweep' : 'Monte Carlo'})`);
    }
    if (width < 900) {
      await page.click('#view-switch [data-show="scenario"]');
      assert.deepEqual(await violations(page), [], 'the phone\'s scenario pane');
    }
    assert.deepEqual(errors, []);
  });
}

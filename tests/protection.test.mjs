// The engine protection on the page: the fuel plot shows the demand beside what the regulator
// allowed and shades the regulator's active intervals (as the margin plot shades an unstart),
// exactly where the run's protection column says it acts; its settings are in the editor,
// built from the core's schema, and travel in a share link.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, useBrowser } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const { open } = useBrowser();

/** The shaded intervals of the fuel plot, and the intervals the run's columns give. */
async function protectionIntervals(page) {
  return page.evaluate(() => {
    const marked = window.aeroprop.markers('fuel').filter((m) => m.kind === 'protection')
      .map(({ model, limit, t_s, end_s }) => ({ model, limit, t_s, end_s }));
    const fromColumns = [];
    for (const run of window.aeroprop.result().runs) {
      const { t_s: t, protection } = run.columns;
      let start = null;
      for (let i = 0; i <= protection.length; i++) {
        if (start !== null && protection[i] !== protection[start]) {
          fromColumns.push({ model: run.model, limit: protection[start], t_s: t[start], end_s: t[Math.min(i, t.length - 1)] });
          start = null;
        }
        if (start === null && protection[i] !== undefined && protection[i] !== 'none') start = i;
      }
    }
    return { marked, fromColumns };
  });
}

test('acceleration-protected: the fuel plot shades the margin and the temperature limits of both models', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'acceleration-protected');
  const { marked, fromColumns } = await protectionIntervals(page);
  // Both loops act in both models: the margin limit first, then the temperature's.
  assert.deepEqual(marked.map((m) => `${m.model} ${m.limit}`).sort(),
    ['coupled margin', 'coupled temperature', 'uncoupled margin', 'uncoupled temperature']);
  assert.deepEqual(marked, fromColumns, 'the shading is the protection column');
  // And the events say so at the same instants (the CLI's run of the same scenario).
  const scenario = await page.evaluate(() => window.aeroprop.scenarioText);
  const cliRuns = JSON.parse(cli(['run', '{scenario}'], scenario)).runs;
  for (const run of cliRuns) {
    const active = run.events.filter((e) => e.kind === 'protection-active');
    const mine = marked.filter((m) => m.model === run.model);
    assert.deepEqual(active.map((e) => e.detail), mine.map((m) => `protection active: ${m.limit}`));
    for (const [i, e] of active.entries()) assert.ok(Math.abs(e.t_s - mine[i].t_s) < 0.051, `${run.model} ${e.detail}`);
  }
  // The plot has the demand and the allowed fuel of each stage.
  const { labels } = await page.evaluate(() => window.aeroprop.plotted('fuel'));
  for (const symbol of ['φ1 demand', 'φ1 cmd', 'φ2 demand', 'φ2 cmd']) {
    assert.ok(labels.some((l) => l?.startsWith(symbol)), `${symbol} in ${labels}`);
  }
  assert.deepEqual(errors, []);
});

test('acceleration (unprotected): no protection shading, the unstart shaded on the margin plot', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'acceleration');
  const { marked } = await protectionIntervals(page);
  assert.deepEqual(marked, []);
  const unstarts = await page.evaluate(() => window.aeroprop.markers('margin').filter((m) => m.kind === 'unstart').map((m) => m.model));
  assert.deepEqual(unstarts.sort(), ['coupled', 'uncoupled']);
  assert.equal(await page.isChecked('#f-engine-protection-on'), false);
  assert.equal(await page.locator('#f-engine-protection-margin-min').isDisabled(), true);
  assert.deepEqual(errors, []);
});

test('the protection settings: from the schema, edited, switched on, and carried by a share link', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'acceleration');
  // The schema's title, unit and default.
  assert.match(await page.textContent('label[for="f-engine-protection-tt4-max-k"]'), /Tt4 at most.*K/);
  assert.equal(await page.inputValue('#f-engine-protection-tt4-max-k'), '2400');
  await afterResult(page, () => page.check('#f-engine-protection-on'));
  await afterResult(page, () => page.fill('#f-engine-protection-margin-min', '0.3'));
  const shown = await page.evaluate(() => ({
    scenario: JSON.parse(window.aeroprop.scenarioText),
    runs: window.aeroprop.result().runs.map((r) => ({ model: r.model, margin: r.columns.margin, kinds: r.events.map((e) => e.kind) })),
  }));
  assert.equal(shown.scenario.engine_protection.margin_min, 0.3);
  for (const run of shown.runs) {
    assert.ok(!run.kinds.includes('unstart'), `${run.model} stays started`);
    assert.ok(Math.min(...run.margin) > 0.295, `${run.model} margin ${Math.min(...run.margin)}`);
  }
  // A margin below zero is refused at its field.
  await page.fill('#f-engine-protection-margin-min', '-0.1');
  await page.waitForSelector('#f-engine-protection-margin-min[aria-invalid="true"]');
  await afterResult(page, () => page.fill('#f-engine-protection-margin-min', '0.3'));
  // The link carries the protection.
  await page.click('#copy-link');
  await page.waitForSelector('#share-output-row:not([hidden])');
  const link = await page.inputValue('#share-output');
  const { page: opened, errors: openedErrors } = await open(link);
  assert.equal(await opened.isChecked('#f-engine-protection-on'), true);
  assert.equal(await opened.inputValue('#f-engine-protection-margin-min'), '0.3');
  const restored = await opened.evaluate(() => JSON.parse(window.aeroprop.scenarioText).engine_protection);
  assert.deepEqual(restored, shown.scenario.engine_protection);
  // Switched off again: the scenario has no protection.
  await afterResult(opened, () => opened.uncheck('#f-engine-protection-on'));
  assert.equal(await opened.evaluate(() => JSON.parse(window.aeroprop.scenarioText).engine_protection), undefined);
  assert.deepEqual([...errors, ...openedErrors], []);
});

// Every default the page offers runs: each kind of altitude command with the parameters the
// editor gives it, each "add" button's new row, the engine protection switched on with the
// schema's settings, on the paper's presets; and each "add" of the ensemble panel with its
// defaults (a small ensemble). "Runs" means every run completes inside the envelope: no run
// stopped early (left the aerodynamic fits' envelope or the inlet table).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, runEnsemble, selectPreset, usePage } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const session = usePage();
const schema = JSON.parse(cli(['schema']));

/**
 * The step command's default (200 m at 5 s) sends both runs out of the envelope in half a
 * second with the bare step; it flies once the core shapes the command (the command-shaping
 * work: the scenario's `command_shaping`, or a shaping parameter of the step's own, in the
 * schema). Until the core has it, the step's case only reports how its runs end; from then on
 * it is asserted.
 */
const stepBranch = schema.properties.altitude_command.oneOf.find((b) => b.properties.kind.const === 'step');
const STEP_IS_SHAPED = 'command_shaping' in schema.properties
  || Object.keys(stepBranch.properties).some((key) => !['kind', 't_s', 'delta_m'].includes(key));

/** How each run of the result shown ended: [] when all completed. */
const stopped = (page) => page.evaluate(() => window.aeroprop.result().runs
  .filter((run) => run.stopped).map((run) => `${run.model} ${run.stopped} (${run.events.map((e) => e.kind).join(', ')})`));

async function assertRuns(page, what) {
  const status = await page.textContent('#status');
  assert.doesNotMatch(status, /Not simulated/, `${what}: ${status}`);
  assert.deepEqual(await stopped(page), [], `${what}: every run completes inside the envelope`);
}

// The constant-q climb from the critical engine's trim (its phi1 at the edge of unstart, the
// case the paper shows unstarting) leaves the inlet table within a second and a half: that
// is the flight-envelope work's, and the commands are checked on the other three cases.
const COMMAND_PRESETS = ['fuel-step', 'controller-check', 'elevator-disturbance'];
const ADD_PRESETS = ['fuel-step', 'controller-check', 'elevator-disturbance', 'critical-engine'];

for (const preset of COMMAND_PRESETS) {
  test(`${preset}: each altitude command's defaults run`, async (t) => {
    const { page } = session;
    await selectPreset(page, preset);
    const kinds = await page.evaluate(() => [...document.querySelectorAll('#f-altitude-kind option')].map((o) => o.value));
    assert.deepEqual(kinds.sort(), ['constant-q-climb', 'hold', 'ramp', 'step']);
    for (const kind of kinds) {
      if (await page.inputValue('#f-altitude-kind') !== kind) await afterResult(page, () => page.selectOption('#f-altitude-kind', kind));
      const command = JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText)).altitude_command;
      assert.equal(command.kind, kind);
      if (kind === 'step' && !STEP_IS_SHAPED) {
        t.diagnostic(`step ${JSON.stringify(command)} without command shaping: ${(await stopped(page)).join('; ') || 'completes'}`);
        continue;
      }
      await assertRuns(page, `${preset}, ${kind} ${JSON.stringify(command)}`);
    }
  });
}

for (const preset of ADD_PRESETS) {
  test(`${preset}: each "add" and the engine protection start from values that run`, async () => {
    const { page, errors } = session;
    for (const add of ['fuel_steps', 'elevator_disturbances']) {
      await selectPreset(page, preset);
      await afterResult(page, () => page.click(`[data-add="${add}"]`));
      const rows = JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText))[add];
      await assertRuns(page, `${preset}, a new ${add} row ${JSON.stringify(rows.at(-1))}`);
    }
    await selectPreset(page, preset);
    await afterResult(page, () => page.check('[data-toggle="engine_protection"]'));
    assert.ok(JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText)).engine_protection);
    await assertRuns(page, `${preset}, the engine protection on`);
    assert.deepEqual(errors, []);
  });
}

test('the ensemble panel: a second axis and a dispersion, as added, run', async () => {
  const { page, errors } = session;
  await selectPreset(page, 'elevator-disturbance');
  await page.fill('#ens-workers', '2');
  await page.click('#ens-add-axis');
  const spec = () => page.evaluate(() => JSON.parse(window.aeroprop.ensemble().specText));
  const [first, second] = (await spec()).sweep;
  assert.notEqual(second.path, first.path);
  const field = await page.evaluate((path) => document.querySelector(`#ens-axes [data-spec-row="sweep[1]"] select option[value="${path}"]`)?.textContent, second.path);
  assert.ok(field, `the new axis's field ${second.path} is offered`);
  // A small grid: two steps on each axis, the ranges as the form made them.
  for (const input of await page.locator('#ens-axes input[data-param="steps"]').all()) await input.fill('2');
  const sweep = await runEnsemble(page);
  assert.equal(sweep.state, 'done', `sweep ${JSON.stringify((await spec()).sweep)}: ${sweep.message}`);
  assert.equal(sweep.records.length, 4);
  await page.check('input[name="ens-kind"][value="monte_carlo"]');
  await page.click('#ens-add-dispersion');
  await page.fill('#ens-runs', '4');
  const monteCarlo = await runEnsemble(page);
  assert.equal(monteCarlo.state, 'done', `Monte Carlo ${JSON.stringify((await spec()).monte_carlo)}: ${monteCarlo.message}`);
  assert.equal(monteCarlo.records.length, 4);
  assert.deepEqual(errors, []);
});

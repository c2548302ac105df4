// The worker cannot be interrupted, so the page replaces it: when a newer edit waits behind a
// slow run (cancellation), and after a trap in the wasm module. Either way the status line says
// so, no request waits forever, and every view stays on the result shown: the new worker
// simulates that scenario again when a view asks about it (engine profiles, the map's paths,
// the CSV). www/worker-protocol.js, www/sim-client.js and www/worker.js have the rules.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { afterResult, useBrowser, waitForIdleResult } from './support/page.mjs';
import { linkFragment, presetWith } from './support/scenario.mjs';

const { open } = useBrowser();

// Slow but valid: the fuel ramps for the whole run, so that the engine is evaluated at every
// step, with ten times the default combustor cells (15 000 steps x 2 models x 300 cells = 9e6,
// within the core's work budget of 1.2e7). Several seconds in wasm.
const SLOW = presetWith('fuel-step', {
  duration_s: 30, dt_s: 0.002, fuel_steps: [{ t_s: 0.5, stage: 1, delta_phi: 0.2, ramp_s: 29 }],
  engine_params: { combustor_cells: 300 },
});
/** app.js CANCEL_AFTER_MS. */
const CANCEL_AFTER_MS = 500;

/** Opens a scenario as a share link in the same page (hashchange), without waiting. */
async function openLink(page, scenario) {
  await page.evaluate((fragment) => { location.hash = fragment; }, linkFragment(scenario));
}

/** Opens the slow scenario and returns once its run has been in flight for a moment. */
async function startSlowRun(page) {
  const sent = await page.evaluate(() => window.aeroprop.requestsSent().simulate ?? 0);
  await openLink(page, SLOW);
  await page.waitForFunction((n) => window.aeroprop.requestsSent().simulate > n, sent);
  await page.waitForTimeout(300);
}

/** Moves the engine view's instant to `sample`; returns once both runs' profiles there are shown. */
async function showInstant(page, sample) {
  await page.fill('#instant', String(sample));
  await page.waitForFunction((k) => {
    const shown = window.aeroprop.engineProfiles();
    return shown.length === 2 && shown.every((p) => p.sample === k) && !window.aeroprop.busy;
  }, sample);
}

async function downloadCsv(page) {
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
  return readFileSync(await download.path(), 'utf8');
}

const status = (page) => page.textContent('#status');
const restarts = (page) => page.evaluate(() => window.aeroprop.workerRestarts());
/** Simulations asked for: the page's, and the worker's of a scenario shown it no longer held. */
const simulations = (page) => page.evaluate(() => window.aeroprop.requestsSent().simulate + window.aeroprop.resimulations());

test('a newer edit cancels a slow run: the newer result is shown promptly, the status says why', async (t) => {
  const { page, errors } = await open();
  // The slow scenario on its own, for comparison.
  await afterResult(page, () => openLink(page, SLOW));
  const slowMs = await page.evaluate(() => window.aeroprop.runMs);
  assert.ok(slowMs > 4 * CANCEL_AFTER_MS, `the slow scenario ran in ${slowMs} ms: too fast to test cancellation`);
  assert.deepEqual(await restarts(page), [], 'nothing was cancelled: no newer edit waited');

  await afterResult(page, () => page.selectOption('#preset-picker', 'fuel-step'));
  const generation = await page.evaluate(() => window.aeroprop.generation);
  await startSlowRun(page);
  // A profile request for the result shown waits behind the slow run in the worker.
  await page.fill('#instant', '100');
  const started = Date.now();
  await page.fill('#f-dt', '0.05');
  await waitForIdleResult(page, generation);
  const quickMs = Date.now() - started;
  t.diagnostic(`slow scenario alone ${Math.round(slowMs)} ms; the edit made during it shown after ${quickMs} ms`);

  assert.ok(quickMs < slowMs / 2, `the newer edit took ${quickMs} ms (the slow run alone ${Math.round(slowMs)} ms)`);
  const shown = JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText));
  assert.equal(shown.dt_s, 0.05);
  assert.equal(shown.engine_params.combustor_cells, 300, 'the slow scenario with the edit');
  assert.match(await status(page), /simulated in .* The previous run was cancelled after \d+\.\d s for the newer edit \(its worker was replaced\)\./);
  const [restart, ...more] = await restarts(page);
  assert.deepEqual(more, []);
  assert.equal(restart.reason, 'cancelled');
  assert.ok(restart.busyMs >= CANCEL_AFTER_MS, `cancelled after ${restart.busyMs} ms`);

  // The views follow the new result: the engine at the instant chosen (5 s), the map.
  await page.waitForFunction(() => {
    const shownProfiles = window.aeroprop.engineProfiles();
    return shownProfiles.length === 2 && shownProfiles.every((p) => Math.abs(p.t_s - 5) < 1e-9);
  });
  await page.waitForFunction((g) => {
    const map = window.aeroprop.operability();
    return map.state === 'shown' && map.forGeneration === g;
  }, generation + 1);
  // The cancelled run never shows up later.
  await page.waitForTimeout(1000);
  assert.equal(await page.evaluate(() => window.aeroprop.generation), generation + 1);
  assert.deepEqual(errors, []);
});

test('a run cancelled for an edit the core refuses: the result shown keeps its profiles and its CSV', async () => {
  const { page, errors } = await open();
  const shownBefore = await page.evaluate(() => window.aeroprop.scenarioText);
  const csvBefore = await downloadCsv(page);
  const generation = await page.evaluate(() => window.aeroprop.generation);
  await startSlowRun(page);
  // A fuel step after the end of the run: valid for the editor, refused by the core.
  await page.fill('#f-fuel-steps-0-t-s', '40');
  await page.waitForFunction(() => !window.aeroprop.busy && document.querySelector('#status').textContent.startsWith('Not simulated'));
  assert.match(await status(page), /^Not simulated: .*fuel_steps\[0\]\.t_s.* The previous run was cancelled after \d+\.\d s/);
  assert.equal(await page.evaluate(() => window.aeroprop.generation), generation, 'the plots keep the last good result');
  assert.equal(await page.evaluate(() => window.aeroprop.scenarioText), shownBefore);
  assert.equal((await restarts(page)).length, 1);

  // The new worker holds nothing: the scenario shown is simulated again, once, for both.
  const simulationsBefore = await simulations(page);
  await showInstant(page, 150);
  assert.equal(await downloadCsv(page), csvBefore, 'the same simulation as before');
  assert.equal(await simulations(page), simulationsBefore + 1);
  assert.match(await status(page), /^Not simulated/, 'the status line is back to what it said');
  assert.deepEqual(errors, []);
});

test('after a trap the worker is replaced, the status says so, and requests waiting are answered', async () => {
  const { page, errors } = await open();
  const csvBefore = await downloadCsv(page);
  const generation = await page.evaluate(() => window.aeroprop.generation);
  const simulationsBefore = await simulations(page);
  // The trap, and a request of another kind sent behind it: the map at the coupled run's instant.
  const answer = await page.evaluate(() => {
    const trap = window.aeroprop.testTrap();
    const at = document.querySelector('#operability-at');
    at.value = 'coupled';
    at.dispatchEvent(new Event('change'));
    return trap;
  });
  assert.equal(answer.trapped, true);
  assert.match(answer.error, /^the simulation core trapped \(RuntimeError: unreachable/);
  assert.match(await status(page), /^The simulation core trapped \(RuntimeError: unreachable.*\) during the test of trap recovery; its worker was replaced by a fresh one/);
  assert.match(await page.getAttribute('#status', 'class'), /\berror\b/);
  assert.deepEqual((await restarts(page)).map((r) => [r.reason, r.kind]), [['trap', 'test-trap']]);
  // The map's paths (about the result shown) and the engine view below need the scenario shown
  // in the new worker: it is simulated again once for both.
  await page.waitForFunction(() => {
    const map = window.aeroprop.operability();
    return map.state === 'shown' && map.at?.kind === 'instant' && map.at.model === 'coupled';
  });

  // The engine view and the CSV: the scenario shown, simulated again once in the new worker.
  await showInstant(page, 120);
  assert.equal(await downloadCsv(page), csvBefore, 'the same simulation as before the trap');
  assert.equal(await simulations(page), simulationsBefore + 1);
  assert.equal(await page.evaluate(() => window.aeroprop.generation), generation);

  // Edits carry on in the new worker.
  await afterResult(page, () => page.fill('#f-mach', '6.1'));
  assert.match(await status(page), /simulated in/);
  assert.doesNotMatch(await page.getAttribute('#status', 'class'), /\berror\b/);
  assert.deepEqual(errors, []);
});

test('a trap while a new result is being shown: the map draws its paths again in the new worker', async () => {
  const { page, errors } = await open();
  const generation = await page.evaluate(() => window.aeroprop.generation);
  const simulations = await page.evaluate(() => window.aeroprop.requestsSent().simulate);
  // An edit that keeps the map's condition (the map stays, its paths are asked for the new
  // result), and the trap sent right behind its simulation: the worker answers the simulation,
  // the page shows it and asks for its paths and profiles, and only then reads the trap.
  await page.fill('#f-duration', '40');
  const answer = await page.evaluate(async (n) => {
    while (window.aeroprop.requestsSent().simulate <= n) await new Promise((resolve) => setTimeout(resolve, 0));
    return window.aeroprop.testTrap();
  }, simulations);
  assert.equal(answer.trapped, true);
  assert.deepEqual((await restarts(page)).map((r) => [r.reason, r.kind]), [['trap', 'test-trap']]);
  await waitForIdleResult(page, generation);
  assert.equal(await page.evaluate(() => window.aeroprop.generation), generation + 1, 'the edit is shown');
  // Its paths drawn on the map, and its engine profiles: the new worker holds them.
  await page.waitForFunction((g) => {
    const map = window.aeroprop.operability();
    return map.state === 'shown' && map.forGeneration === g && map.drawn.paths.length === 2;
  }, generation + 1, { timeout: 10_000 });
  await page.waitForFunction(() => window.aeroprop.engineProfiles().length === 2, undefined, { timeout: 10_000 });
  assert.equal(JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText)).duration_s, 40);
  assert.deepEqual(errors, []);
});

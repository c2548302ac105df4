// Live editing: edits are debounced, the simulation runs in a worker (the page keeps
// answering), and edits made while a run is in flight replace each other instead of queueing:
// only the latest scenario is simulated next, and it is the one shown at the end. Fast runs
// never replace the worker.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, useBrowser } from './support/page.mjs';

const { open } = useBrowser();

test('a burst of keystrokes is one simulation', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'fuel-step');
  const before = await page.evaluate(() => window.aeroprop.requestsSent().simulate);
  await afterResult(page, async () => {
    await page.click('#f-fuel-steps-0-delta-phi', { clickCount: 3 });
    await page.locator('#f-fuel-steps-0-delta-phi').pressSequentially('0.125', { delay: 30 });
  });
  const after = await page.evaluate(() => window.aeroprop.requestsSent().simulate);
  assert.equal(after - before, 1, 'five keystrokes, one simulation');
  assert.deepEqual(await page.evaluate(() => window.aeroprop.workerRestarts()), [], 'fast runs are never cancelled');
  assert.equal(JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText)).fuel_steps[0].delta_phi, 0.125);
  assert.deepEqual(errors, []);
});

test('edits during slow runs supersede each other; the page stays responsive; the last edit wins', async (t) => {
  const { page, errors } = await open();
  await selectPreset(page, 'fuel-step');
  // 200 s of flight at a ten times finer step, sampled every 0.01 s, makes each run take about
  // half a second or more (the time loop is now fast enough that a finer step alone does not):
  // edits 200 ms apart then arrive while a run is in flight. (Values respect the inputs' steps.)
  // A run still going after half a second with an edit waiting is cancelled (app.js
  // CANCEL_AFTER_MS, tests/worker-recovery.test.mjs), so some of these are: either way the
  // edits in between are skipped and the last one is shown.
  await afterResult(page, () => page.fill('#f-duration', '200'));
  await afterResult(page, () => page.fill('#f-sample', '0.01'));
  await afterResult(page, () => page.fill('#f-dt', '0.001'));
  const before = await page.evaluate(() => window.aeroprop.requestsSent().simulate);
  const edits = [0.1, 0.11, 0.12, 0.13, 0.14, 0.15, 0.16, 0.17, 0.18, 0.19];
  const generation = await page.evaluate(() => window.aeroprop.generation);
  let slowestFrameMs = 0;
  for (const value of edits) {
    await page.fill('#f-fuel-steps-0-delta-phi', String(value));
    // The main thread answers at once even while the worker simulates.
    const started = Date.now();
    await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => resolve())));
    slowestFrameMs = Math.max(slowestFrameMs, Date.now() - started);
    await page.waitForTimeout(200);
  }
  await page.waitForFunction((g) => window.aeroprop.generation > g && !window.aeroprop.busy, generation, { timeout: 60_000 });
  const sent = (await page.evaluate(() => window.aeroprop.requestsSent().simulate)) - before;
  assert.ok(sent < edits.length, `${sent} simulations for ${edits.length} edits`);
  const cancelled = (await page.evaluate(() => window.aeroprop.workerRestarts())).length;
  t.diagnostic(`${sent} simulations for ${edits.length} edits 200 ms apart (${cancelled} cancelled); slowest frame ${slowestFrameMs} ms`);
  assert.ok(slowestFrameMs < 500, `a frame took ${slowestFrameMs} ms`);
  const shown = JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText));
  assert.equal(shown.fuel_steps[0].delta_phi, edits.at(-1));
  assert.equal(shown.dt_s, 0.001);
  assert.deepEqual(errors, []);
});

test('an edit is one request: its answer draws the plots, the engine view and the map with its paths', async (t) => {
  const { page, errors } = await open();
  await selectPreset(page, 'fuel-step');
  const sent = () => page.evaluate(() => window.aeroprop.requestsSent());
  /** Every view drawn for the result shown, the closure effects' row too (they follow apart). */
  const drawn = () => page.waitForFunction(() => {
    const map = window.aeroprop.operability();
    const profiles = window.aeroprop.engineProfiles();
    return map.state === 'shown' && map.forGeneration === window.aeroprop.generation
      && profiles.length === 2 && profiles.every((p) => p.largest_closure_effects);
  });
  await drawn();
  for (const [field, value, what] of [['#f-duration', '25', 'an edit that keeps the map'], ['#f-mach', '6.1', 'an edit that moves the map']]) {
    const before = await sent();
    const computed = await page.evaluate(() => window.aeroprop.operability().computations);
    await afterResult(page, () => page.fill(field, value));
    await drawn();
    const after = await sent();
    const requests = Object.fromEntries(Object.keys(after).map((kind) => [kind, after[kind] - (before[kind] ?? 0)]).filter(([, n]) => n > 0));
    t.diagnostic(`${what}: ${JSON.stringify(requests)}`);
    // The margin's closure effects cost some seventy engine evaluations a run: they are asked
    // apart, after the result is drawn (engine-view.js).
    assert.deepEqual(requests, { simulate: 1, closureEffects: 1 }, what);
    const maps = (await page.evaluate(() => window.aeroprop.operability().computations)) - computed;
    assert.equal(maps, field === '#f-mach' ? 1 : 0, `${what}: maps computed`);
  }
  assert.deepEqual(errors, []);
});

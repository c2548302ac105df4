// The engine view: p, M and T along the duct for each model at the chosen instant, equal to
// what `aeroprop run --profile-at` computes, with the isolator, the injectors, each model's
// shock train and thermal throat marked; the instant follows the plots' cursor and the
// keyboard-driven slider; the Parker fit, which has no duct, says so.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, usePage } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const session = usePage();

const close = (a, b, tolerance = 1e-6) => Math.abs(a - b) <= tolerance * Math.max(1, Math.abs(b));

async function profilesAt(t) {
  await session.page.waitForFunction((want) => {
    const shown = window.aeroprop.engineProfiles();
    return shown.length > 0 && shown.every((p) => Math.abs(p.t_s - want) < 1e-9);
  }, t);
  return session.page.evaluate(() => window.aeroprop.engineProfiles());
}

test('both models\' duct profiles at the instant are the command line\'s, with the stations marked', async () => {
  await selectPreset(session.page, 'critical-engine');
  assert.equal(await session.page.textContent('#instant-output'), 't = 20.00 s', 'two thirds into the run by default');
  const scenario = await session.page.evaluate(() => window.aeroprop.scenarioText);
  const native = JSON.parse(cli(['run', '{scenario}', '--profile-at', '20'], scenario)).profiles;
  // The view redraws after the run: wait for this preset's profiles (the last preset's, at the
  // same instant, can still be shown; the flows differ in their number of points).
  await session.page.waitForFunction((lengths) => {
    const shown = window.aeroprop.engineProfiles();
    return shown.length === lengths.length && shown.every((p, i) => p.profile.x_m.length === lengths[i]);
  }, native.map((p) => p.profile.x_m.length));
  const shown = await profilesAt(20);
  assert.deepEqual(shown.map((p) => p.model), ['coupled', 'uncoupled']);
  for (const [i, mine] of shown.entries()) {
    const theirs = native[i];
    assert.equal(mine.model, theirs.model);
    for (const column of ['x_m', 'p_Pa', 'mach', 'T_K', 'Tt_K']) {
      assert.equal(mine.profile[column].length, theirs.profile[column].length, `${mine.model} ${column} length`);
      mine.profile[column].forEach((v, j) => assert.ok(close(v, theirs.profile[column][j]), `${mine.model} ${column}[${j}]`));
    }
  }
  const marks = await session.page.evaluate(() => window.aeroprop.engineMarkers());
  const stations = native[0].report.duct.stations;
  const isolator = marks.find((m) => m.kind === 'isolator');
  assert.ok(close(isolator.start_m, stations.isolator_start_m) && close(isolator.end_m, stations.isolator_end_m));
  assert.deepEqual(marks.filter((m) => m.kind === 'injector').map((m) => m.x_m), stations.injectors_m);
  for (const theirs of native) {
    const train = marks.find((m) => m.kind === 'shock-train' && m.model === theirs.model);
    assert.ok(close(train.start_m, theirs.report.duct.shock_train.start_m), `${theirs.model} shock train start`);
    assert.ok(close(train.end_m, theirs.report.duct.shock_train.end_m), `${theirs.model} shock train end`);
    const throat = marks.find((m) => m.kind === 'thermal-throat' && m.model === theirs.model);
    assert.ok(close(throat.x_m, theirs.report.duct.stations.thermal_throat_m), `${theirs.model} thermal throat`);
  }
  // Three profile charts with one series per model and quantity.
  for (const key of ['pressure', 'mach', 'temperature']) {
    assert.equal(await session.page.locator(`[data-chart="engine-${key}"] canvas`).count(), 1);
  }
  assert.deepEqual(session.errors, []);
});

test('the instant follows the slider from the keyboard and the cursor over any time plot', async () => {
  await selectPreset(session.page, 'fuel-step');
  await session.page.focus('#instant');
  await session.page.keyboard.press('Home');
  assert.equal(await session.page.textContent('#instant-output'), 't = 0.00 s');
  await profilesAt(0);
  for (let i = 0; i < 3; i++) await session.page.keyboard.press('ArrowRight');
  assert.equal(await session.page.textContent('#instant-output'), 't = 0.15 s');
  await profilesAt(0.15);

  // Half-way across the drag plot's area is half-way through the 30 s run.
  const area = session.page.locator('[data-chart="drag"] .u-over');
  await area.scrollIntoViewIfNeeded(); // the results pane scrolls on its own
  const box = await area.boundingBox();
  await session.page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await session.page.waitForFunction(() => document.querySelector('#instant-output').textContent !== 't = 0.15 s');
  const t = Number((await session.page.textContent('#instant-output')).match(/[\d.]+/)[0]);
  assert.ok(Math.abs(t - 15) < 0.5, `cursor at ${t} s`);
  await profilesAt(t);
  // Leaving the plots keeps the instant.
  await session.page.mouse.move(5, 5);
  await session.page.waitForTimeout(200);
  assert.equal(await session.page.textContent('#instant-output'), `t = ${t.toFixed(2)} s`);
  assert.deepEqual(session.errors, []);
});

test('editing keeps the chosen instant', async () => {
  await selectPreset(session.page, 'fuel-step');
  await session.page.focus('#instant');
  await session.page.keyboard.press('End');
  await afterResult(session.page, () => session.page.fill('#f-fuel-steps-0-delta-phi', '0.2'));
  assert.equal(await session.page.textContent('#instant-output'), 't = 30.00 s');
  await profilesAt(30);
});

test('the Parker fit has no duct: the engine view says so', async () => {
  await selectPreset(session.page, 'fuel-step');
  await afterResult(session.page, () => session.page.selectOption('#f-engine', 'parker-fit'));
  await session.page.waitForSelector('#engine-message:not([hidden])');
  assert.match(await session.page.textContent('#engine-message'), /Parker thrust fit has no duct/);
  assert.equal(await session.page.locator('#engine-charts').isVisible(), false);
  // Back to the one-dimensional engine, the profiles return.
  await afterResult(session.page, () => session.page.selectOption('#f-engine', 'one-d'));
  await session.page.waitForSelector('#engine-charts:not([hidden])');
  assert.deepEqual(session.errors, []);
});

// The margin plot marks an unstart for exactly the models whose run has an unstart event, and
// the command line agrees on which models unstart.
//
// The paper's critical-engine case unstarts the coupled inlet at 15 s; in this model neither
// run of that preset unstarts (a documented divergence, README "The paper's cases"), so the
// marking is tested on the preset pushed over the edge: a gentle climb (5 m/s from 2 s) pulls
// the nose up, and only the coupled intake sees that alpha (the margin falls as alpha rises),
// so only the coupled inlet unstarts; a large fuel step at 15 s unstarts both.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, usePage } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const session = usePage();

async function unstartModels() {
  const shown = await session.page.evaluate(() => ({
    runs: window.aeroprop.result().runs.map((run) => ({ model: run.model, kinds: run.events.map((e) => e.kind) })),
    marked: window.aeroprop.markers('margin').filter((m) => m.kind === 'unstart').map((m) => m.model),
    scenario: window.aeroprop.scenarioText,
  }));
  const byEvents = shown.runs.filter((run) => run.kinds.includes('unstart')).map((run) => run.model);
  const cliRuns = JSON.parse(cli(['run', '{scenario}'], shown.scenario)).runs;
  const byCli = cliRuns.filter((run) => run.events.some((e) => e.kind === 'unstart')).map((run) => run.model);
  assert.deepEqual(byEvents, byCli, 'the page and the command line agree on which models unstart');
  assert.deepEqual([...new Set(shown.marked)].sort(), [...byEvents].sort(), 'a marker for exactly those models');
  return byEvents;
}

async function addFuelStep(deltaPhi) {
  await afterResult(session.page, async () => {
    await session.page.click('[data-add="fuel_steps"]');
    await session.page.fill('#f-fuel-steps-0-t-s', '15');
    await session.page.fill('#f-fuel-steps-0-delta-phi', String(deltaPhi));
  });
}

test('critical-engine as preset: no unstart, so no marker (the known divergence)', async () => {
  await selectPreset(session.page, 'critical-engine');
  assert.deepEqual(await unstartModels(), []);
});

test('critical-engine in a gentle climb: only the coupled inlet unstarts', async () => {
  await selectPreset(session.page, 'critical-engine');
  await afterResult(session.page, () => session.page.selectOption('#f-altitude-kind', 'ramp'));
  await afterResult(session.page, () => session.page.fill('#f-ramp-start', '2'));
  await afterResult(session.page, () => session.page.fill('#f-ramp-end', '12'));
  await afterResult(session.page, () => session.page.fill('#f-ramp-rate', '5'));
  assert.deepEqual(await unstartModels(), ['coupled']);
  assert.equal(await session.page.locator('#events-table tr[data-kind="unstart"][data-model="coupled"]').count(), 1);
});

test('critical-engine with +0.2 fuel at 15 s: both inlets unstart, both marked', async () => {
  await selectPreset(session.page, 'critical-engine');
  await addFuelStep(0.2);
  assert.deepEqual(await unstartModels(), ['coupled', 'uncoupled']);
  assert.deepEqual(session.errors, []);
});

// Invalid input: the reason appears next to its field (from HTML checks, or from the core's
// checks through the `field` of its error), the last good plots stay, and fixing the input
// clears the message and re-plots.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, usePage } from './support/page.mjs';

const session = usePage();

async function errorNextTo(selector) {
  await session.page.waitForSelector(`${selector}[aria-invalid="true"]`);
  // The field's help first (www/field-help.js), then its error.
  const id = (await session.page.getAttribute(selector, 'aria-describedby')).split(' ').at(-1);
  // The message sits in the same field (or the same row of a list) as its input.
  const sameContainer = await session.page.evaluate(([sel, errorId]) => {
    const input = document.querySelector(sel);
    const container = input.closest('[data-row]') ?? input.closest('.field');
    return container.contains(document.getElementById(errorId));
  }, [selector, id]);
  assert.ok(sameContainer, 'the message is next to its input');
  return session.page.textContent(`#${id}`);
}

/** Shows the fuel-step preset; what an invalid edit must then leave shown (its generation, the thrust plot). */
async function showFuelStep() {
  await selectPreset(session.page, 'fuel-step');
  return session.page.evaluate(() => ({ generation: window.aeroprop.generation, thrust: window.aeroprop.plotted('thrust') }));
}

async function stillShowsLastGoodPlots({ generation, thrust }) {
  await session.page.waitForFunction(() => !window.aeroprop.busy);
  assert.equal(await session.page.evaluate(() => window.aeroprop.generation), generation, 'no new result');
  assert.deepEqual(await session.page.evaluate(() => window.aeroprop.plotted('thrust')), thrust, 'the plots stay');
  assert.match(await session.page.textContent('#status'), /Not simulated/);
}

test('a Mach outside the inlet table is refused next to the Mach field', async () => {
  const lastGood = await showFuelStep();
  await session.page.fill('#f-mach', '7.5');
  assert.match(await errorNextTo('#f-mach'), /at most 7/);
  await stillShowsLastGoodPlots(lastGood);
  await afterResult(session.page, () => session.page.fill('#f-mach', '6.5'));
  assert.equal(await session.page.locator('.field-error').count(), 0, 'fixing it clears the message');
});

test('a negative duration is refused next to the duration field', async () => {
  const lastGood = await showFuelStep();
  await session.page.fill('#f-duration', '-3');
  assert.match(await errorNextTo('#f-duration'), /at least 0.1/);
  await stillShowsLastGoodPlots(lastGood);
});

test('a fuel step outside the run is refused by the core, next to that step', async () => {
  const lastGood = await showFuelStep();
  // The second step is at 25 s; a 20 s run does not reach it. Only the core knows that.
  await session.page.fill('#f-duration', '20');
  const message = await errorNextTo('#f-fuel-steps-1-t-s');
  assert.match(message, /25 is outside the allowed range \[0, 20\]/);
  await stillShowsLastGoodPlots(lastGood);
});

test('a text that is no number is refused, and an empty required field too', async () => {
  await selectPreset(session.page, 'fuel-step');
  await session.page.fill('#f-phi2', '');
  assert.match(await errorNextTo('#f-phi2'), /enter a number/);
  await afterResult(session.page, () => session.page.fill('#f-phi2', '0'));
  await session.page.fill('#f-r', '0');
  assert.match(await errorNextTo('#f-r'), /must be at least 1e-8/);
  assert.deepEqual(session.errors, []);
});

test('an error of an engine parameter opens its section and shows there', async () => {
  await selectPreset(session.page, 'fuel-step');
  await session.page.click('details.engine-params summary');
  await session.page.fill('#f-engine-params-gamma', '3');
  assert.match(await errorNextTo('#f-engine-params-gamma'), /must be at most 1\.67/);
  // Closed again, the section opens by itself when another edit meets the same error.
  await session.page.click('details.engine-params summary');
  await session.page.fill('#f-mach', '6.1');
  await session.page.waitForFunction(() => document.querySelector('details.engine-params').open);
  assert.match(await errorNextTo('#f-engine-params-gamma'), /must be at most 1\.67/);
  assert.deepEqual(session.errors, []);
});

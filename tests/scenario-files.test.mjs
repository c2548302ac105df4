// Scenario JSON files: exported from one page and imported into another, the scenario and the
// plots come back; a file that is not a scenario is refused with the reason and changes nothing.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { afterResult, selectPreset, useBrowser } from './support/page.mjs';

const { open } = useBrowser();

test('an exported scenario imported into a new page gives the same scenario and plots', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'critical-engine');
  await afterResult(page, () => page.fill('#f-elevator-disturbances-0-delta-deg', '0.4'));
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
  assert.match(download.suggestedFilename(), /critical-engine\.json$/);
  const file = readFileSync(await download.path(), 'utf8');
  const original = await page.evaluate(() => ({ scenario: window.aeroprop.scenarioText, thrust: window.aeroprop.plotted('thrust') }));
  assert.deepEqual(JSON.parse(file), JSON.parse(original.scenario));

  const { page: other, errors: otherErrors } = await open();
  await afterResult(other, () => other.setInputFiles('#import-json', {
    name: 'scenario.json', mimeType: 'application/json', buffer: Buffer.from(file),
  }));
  const imported = await other.evaluate(() => ({ scenario: window.aeroprop.scenarioText, thrust: window.aeroprop.plotted('thrust') }));
  assert.equal(imported.scenario, original.scenario);
  assert.deepEqual(imported.thrust, original.thrust);
  assert.deepEqual([...errors, ...otherErrors], []);
});

for (const [what, text, reason] of [
  ['not JSON', 'hello', /scenario/],
  ['an unknown field', JSON.stringify({ version: 1, initial: { mach: 5, altitude_m: 22000 }, colour: 'red' }), /unknown field `colour`/],
  ['an out-of-range Mach', JSON.stringify({ version: 1, initial: { mach: 9, altitude_m: 22000 } }), /initial\.mach/],
]) {
  test(`importing a file with ${what} says why and keeps the scenario`, async () => {
    const { page, errors } = await open();
    const before = await page.evaluate(() => ({ generation: window.aeroprop.generation, scenario: window.aeroprop.scenarioText }));
    await page.setInputFiles('#import-json', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from(text) });
    await page.waitForSelector('#link-message:not([hidden])');
    const message = await page.textContent('#link-message');
    assert.match(message, /Could not import bad\.json/);
    assert.match(message, reason);
    const after = await page.evaluate(() => ({ generation: window.aeroprop.generation, scenario: window.aeroprop.scenarioText }));
    assert.deepEqual(after, before);
    assert.deepEqual(errors, []);
  });
}

// A share link whose scenario parses but has a value the core refuses opens in the editor with
// that field marked and every other value kept, simulates nothing until the field is fixed,
// and leaves the address bar on the link opened until the user edits; the results meanwhile
// say that nothing was simulated. A link that does not parse says so and shows the default
// scenario, the address bar also kept.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { deflateRawSync } from 'node:zlib';
import { afterResult, BASE_URL, useBrowser, waitForIdleResult } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const { open } = useBrowser();

const linkFor = (payload) => `${BASE_URL}#s=1.${deflateRawSync(Buffer.from(payload)).toString('base64url')}`;

test('a link with an out-of-range value opens with the field marked, the rest kept, nothing simulated', async () => {
  const scenario = JSON.parse(cli(['preset', 'critical-engine']));
  scenario.initial.mach = 9.5; // one-d's range is [4, 7]
  scenario.duration_s = 27;
  scenario.elevator_disturbances[0].delta_deg = 0.4;
  const link = linkFor(JSON.stringify(scenario));
  const { page, errors } = await open(link, { waitForResult: false });
  await page.waitForSelector('#f-mach[aria-invalid="true"]');
  const mark = await page.evaluate(() => {
    const input = document.getElementById('f-mach');
    const ids = input.getAttribute('aria-describedby').split(' ');
    return ids.map((id) => document.getElementById(id)?.textContent ?? '').join(' | ');
  });
  assert.match(mark, /outside the allowed range \[4, 7\]/, 'the core\'s reason, next to the field');
  assert.equal(await page.inputValue('#f-mach'), '9.5');
  assert.equal(await page.inputValue('#f-duration'), '27', 'the other values are the link\'s');
  assert.equal(await page.inputValue('#f-elevator-disturbances-0-delta-deg'), '0.4');
  assert.equal(await page.inputValue('#f-phi1'), '0.56');
  assert.match(await page.textContent('#link-message'), /not valid: invalid initial\.mach.*field marked; nothing is simulated/);
  assert.equal(await page.evaluate(() => window.aeroprop.generation), 0, 'nothing simulated');
  assert.equal(await page.evaluate(() => window.aeroprop.requestsSent().simulate ?? 0), 0);
  assert.match((await page.evaluate(() => window.aeroprop.stale())).text, /Nothing simulated yet: fix the field Mach/);
  assert.equal(page.url(), link, 'the address bar keeps the link opened');
  // Fixing the field simulates the link's scenario with the fix, and only then the link changes.
  await page.fill('#f-mach', '5');
  await waitForIdleResult(page, 0);
  const shown = JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText));
  assert.deepEqual(shown, { ...scenario, initial: { ...scenario.initial, mach: 5 } });
  assert.notEqual(page.url(), link);
  assert.equal((await page.evaluate(() => window.aeroprop.stale())).stale, false);
  // Back returns to the link as it was opened, the field marked again.
  await page.goBack();
  await page.waitForSelector('#f-mach[aria-invalid="true"]');
  assert.equal(page.url(), link);
  assert.equal(await page.inputValue('#f-mach'), '9.5');
  assert.deepEqual(errors, []);
});

test('a link with a bad row value marks that row\'s field', async () => {
  const scenario = JSON.parse(cli(['preset', 'fuel-step']));
  scenario.fuel_steps[1].t_s = 45; // after the 30 s duration
  const { page, errors } = await open(linkFor(JSON.stringify(scenario)), { waitForResult: false });
  await page.waitForSelector('#f-fuel-steps-1-t-s[aria-invalid="true"]');
  assert.equal(await page.inputValue('#f-fuel-steps-0-t-s'), '15');
  assert.equal(await page.evaluate(() => window.aeroprop.generation), 0);
  await afterResult(page, () => page.fill('#f-fuel-steps-1-t-s', '20'));
  assert.equal(JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText)).fuel_steps[1].t_s, 20);
  assert.deepEqual(errors, []);
});

test('a link that does not parse says so, shows the default scenario and keeps the address', async () => {
  const link = linkFor('{"version": 1, "initial": ');
  const { page, errors } = await open(link);
  assert.match(await page.textContent('#link-message'), /could not be opened: the link is damaged \(it does not contain JSON\)\. Showing the default scenario \(fuel-step\)/);
  assert.equal(JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText)).name, 'fuel-step');
  await page.waitForFunction(() => !window.aeroprop.busy);
  assert.equal(page.url(), link, 'the address bar keeps the link opened');
  assert.deepEqual(errors, []);
});

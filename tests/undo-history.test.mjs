// Undo and redo over the scenario's edits (www/history.js), as the browser's session history:
// the buttons, Ctrl+Z, Ctrl+Shift+Z and Ctrl+Y, and the browser's Back and Forward, each
// restore the exact scenario text of the step (the share link's JSON and the editor's);
// typing a number is one step, not one per key; an edit the core refuses is undone back to the
// scenario shown.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { inflateRawSync } from 'node:zlib';
import { afterResult, selectPreset, useBrowser } from './support/page.mjs';

const { open } = useBrowser();

const shownText = (page) => page.evaluate(() => window.aeroprop.scenarioText);
/** The scenario JSON the address bar's link carries. */
const linkScenario = (page) => page.evaluate(() => location.hash).then((hash) =>
  JSON.parse(inflateRawSync(Buffer.from(hash.replace(/^#s=1\./, ''), 'base64url')).toString('utf8')));

/** The preset, then three edits: typing (one step for all its keys), a row added, a select. */
async function threeEdits(page) {
  await selectPreset(page, 'fuel-step');
  const steps = [await shownText(page)];
  await afterResult(page, async () => {
    await page.click('#f-mach', { clickCount: 3 });
    await page.locator('#f-mach').pressSequentially('6.25', { delay: 40 });
  });
  steps.push(await shownText(page));
  await afterResult(page, () => page.click('[data-add="elevator_disturbances"]'));
  steps.push(await shownText(page));
  await afterResult(page, () => page.selectOption('#f-design-model', 'with-engine'));
  steps.push(await shownText(page));
  assert.equal(new Set(steps).size, 4, 'four different scenarios');
  return steps;
}

/** Checks the scenario shown, the link and the editor's fields are those of `text`. */
async function assertShows(page, text, what) {
  assert.equal(await shownText(page), text, `${what}: the scenario shown`);
  assert.deepEqual(await linkScenario(page), JSON.parse(text), `${what}: the link`);
  const scenario = JSON.parse(text);
  assert.equal(Number(await page.inputValue('#f-mach')), scenario.initial.mach, `${what}: the editor's Mach`);
  assert.equal(await page.locator('#elevator-disturbances [data-row]').count(), scenario.elevator_disturbances.length, `${what}: the editor's rows`);
}

test('the buttons undo and redo each edit, typing a number as one step', async () => {
  const { page, errors } = await open();
  const steps = await threeEdits(page);
  for (let i = steps.length - 2; i >= 0; i--) {
    await afterResult(page, () => page.click('#undo'));
    await assertShows(page, steps[i], `undo to step ${i}`);
  }
  for (let i = 1; i < steps.length; i++) {
    await afterResult(page, () => page.click('#redo'));
    await assertShows(page, steps[i], `redo to step ${i}`);
  }
  assert.equal(await page.locator('#redo').isDisabled(), true, 'nothing left to redo');
  assert.deepEqual(errors, []);
});

test('Ctrl+Z, Ctrl+Shift+Z and Ctrl+Y do the same, and Back and Forward follow them', async () => {
  const { page, errors } = await open();
  const steps = await threeEdits(page);
  await page.locator('#f-altitude').focus();
  await afterResult(page, () => page.keyboard.press('Control+z'));
  await assertShows(page, steps[2], 'Ctrl+Z');
  await afterResult(page, () => page.keyboard.press('Control+z'));
  await assertShows(page, steps[1], 'Ctrl+Z twice');
  await afterResult(page, () => page.keyboard.press('Control+Shift+z'));
  await assertShows(page, steps[2], 'Ctrl+Shift+Z');
  await afterResult(page, () => page.keyboard.press('Control+y'));
  await assertShows(page, steps[3], 'Ctrl+Y');
  await afterResult(page, () => page.goBack());
  await assertShows(page, steps[2], 'Back');
  await afterResult(page, () => page.goBack());
  await assertShows(page, steps[1], 'Back twice');
  await afterResult(page, () => page.goForward());
  await assertShows(page, steps[2], 'Forward');
  // Back as far as the page's first entry: the default preset it opened with, which the test
  // then chose again (a step of its own).
  await afterResult(page, () => page.goBack());
  await afterResult(page, () => page.goBack());
  await assertShows(page, steps[0], 'Back to the preset chosen');
  await afterResult(page, () => page.goBack());
  await assertShows(page, steps[0], 'Back to the page opened');
  assert.equal(await page.locator('#undo').isDisabled(), true, 'nothing left to undo');
  assert.equal(await page.inputValue('#preset-picker'), 'fuel-step', 'the preset is named again');
  assert.deepEqual(errors, []);
});

test('undo after an edit the core refuses goes back to the scenario shown', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'fuel-step');
  const good = await shownText(page);
  await page.fill('#f-fuel-steps-0-t-s', '45'); // beyond the 30 s duration: the core refuses it
  await page.waitForSelector('#f-fuel-steps-0-t-s[aria-invalid="true"]');
  await afterResult(page, () => page.click('#undo'));
  await assertShows(page, good, 'undo of a refused edit');
  assert.equal(await page.inputValue('#f-fuel-steps-0-t-s'), '15');
  assert.equal(await page.locator('[aria-invalid="true"]').count(), 0, 'no field marked any more');
  assert.deepEqual(errors, []);
});

// The editor's field help (www/field-help.js) and the results' stale mark (www/stale.js): a
// field's schema description shows under it while it has the focus (a tap focuses it too) and
// is its accessible description, with its error when it has one; while a field is invalid the
// results are marked as the last good scenario's, naming the field, and no longer claim the
// preset's name.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, usePage } from './support/page.mjs';

const session = usePage();
const schema = JSON.parse(
  (await import('./support/scenario.mjs')).cli(['schema']),
);

const description = (page, id) => page.evaluate((inputId) => {
  const input = document.getElementById(inputId);
  return (input.getAttribute('aria-describedby') ?? '').split(' ').filter(Boolean)
    .map((ref) => document.getElementById(ref)?.textContent ?? '').join(' | ');
}, id);
const helpVisible = (page, id) => page.locator(`#${id}-help`).isVisible();

test('a field\'s help shows on focus and on tap, from the schema, and describes the field', async () => {
  const { page } = session;
  await selectPreset(page, 'fuel-step');
  const phi1 = schema.properties.initial.properties.phi1.description;
  assert.equal(await helpVisible(page, 'f-phi1'), false, 'hidden until focused');
  await page.focus('#f-phi1');
  assert.equal(await helpVisible(page, 'f-phi1'), true);
  assert.equal(await page.textContent('#f-phi1-help'), phi1);
  assert.equal(await description(page, 'f-phi1'), phi1);
  // Its slider shows the same help.
  await page.focus('#f-phi1-slider');
  assert.equal(await helpVisible(page, 'f-phi1'), true);
  await page.focus('#f-mach');
  assert.equal(await helpVisible(page, 'f-phi1'), false, 'one help at a time');
  assert.equal(await helpVisible(page, 'f-mach'), true);
  // A row's field.
  await page.focus('#f-fuel-steps-0-t-s');
  assert.equal(await page.textContent('#f-fuel-steps-0-t-s-help'), schema.properties.fuel_steps.items.properties.t_s.description);
  await page.locator('#f-fuel-steps-0-t-s').blur();
});

test('on a touch screen a tap on a field shows its help', async () => {
  const context = await session.page.context().browser().newContext({ hasTouch: true, isMobile: true, viewport: { width: 390, height: 844 } });
  const page = await context.newPage();
  await page.goto(session.page.url());
  await page.waitForFunction(() => window.aeroprop?.generation > 0 && !window.aeroprop.busy, null, { timeout: 30_000 });
  // A phone shows one pane at a time, the results first: to the scenario's.
  await page.tap('#view-switch [data-show="scenario"]');
  await page.locator('#f-altitude').scrollIntoViewIfNeeded();
  await page.tap('#f-altitude');
  assert.equal(await helpVisible(page, 'f-altitude'), true);
  assert.equal(await page.textContent('#f-altitude-help'), schema.properties.initial.properties.altitude_m.description);
  await context.close();
});

test('an invalid field: error and help both describe it; the results are marked stale, naming the field', async () => {
  const { page, errors } = session;
  await selectPreset(page, 'fuel-step');
  assert.equal((await page.evaluate(() => window.aeroprop.stale())).stale, false);
  assert.match(await page.textContent('#status'), /^fuel-step: /, 'the preset, unchanged, is named');
  await page.fill('#f-mach', '');
  await page.waitForSelector('#f-mach[aria-invalid="true"]');
  await page.waitForFunction(() => !window.aeroprop.busy);
  assert.match(await description(page, 'f-mach'), /Flight Mach number.* \| enter a number$/);
  const stale = await page.evaluate(() => window.aeroprop.stale());
  assert.equal(stale.stale, true);
  assert.match(stale.text, /^Stale: these results are of the last good scenario \(fuel-step\); fix the field Mach to simulate/);
  const pane = await page.evaluate(() => {
    const mark = document.getElementById('stale-mark');
    const results = mark.parentElement;
    return { role: mark.getAttribute('role'), describedBy: results.getAttribute('aria-describedby'), visible: mark.checkVisibility() };
  });
  assert.deepEqual(pane, { role: 'status', describedBy: 'stale-mark', visible: true });
  assert.equal(await page.inputValue('#preset-picker'), '', 'the picker says custom, not the preset');
  assert.doesNotMatch(await page.textContent('#status'), /^fuel-step/);
  // An edited scenario is not called by the preset's name.
  await afterResult(page, () => page.fill('#f-mach', '6.2'));
  assert.equal((await page.evaluate(() => window.aeroprop.stale())).stale, false);
  assert.match(await page.textContent('#status'), /^fuel-step \(edited\): /);
  // The core's refusal marks them too.
  await page.fill('#f-fuel-steps-0-t-s', '45');
  await page.waitForSelector('#f-fuel-steps-0-t-s[aria-invalid="true"]');
  await page.waitForFunction(() => window.aeroprop.stale().stale);
  assert.match((await page.evaluate(() => window.aeroprop.stale())).text, /last good scenario \(fuel-step \(edited\)\); fix the field fuel step 1: t/);
  await afterResult(page, () => page.fill('#f-fuel-steps-0-t-s', '15'));
  assert.deepEqual(errors, []);
});

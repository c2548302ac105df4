// Share links: "copy link" puts the scenario in the fragment as #s=1.<base64url(deflate-raw)>,
// a new page opened on it shows the same scenario and the same plots, and a broken, truncated
// or tampered link says so and falls back to the default scenario without throwing. (A link
// whose scenario parses but has a bad value opens in the editor with that field marked:
// tests/refused-link.test.mjs.)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { deflateRawSync, inflateRawSync } from 'node:zlib';
import { afterResult, BASE_URL, selectPreset, useBrowser } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const CHARTS = ['mach', 'altitude', 'attitude', 'pitch-rate', 'elevator', 'fuel', 'thrust', 'moment',
  'drag', 'mass-flow', 'margin', 'mode'];
const DEFAULT_PRESET = 'fuel-step';

const { open } = useBrowser();

const base64url = (bytes) => Buffer.from(bytes).toString('base64url');
const linkFor = (payload, version = 1) => `${BASE_URL}#s=${version}.${base64url(deflateRawSync(Buffer.from(payload)))}`;

test('a copied link opened in a new page restores the scenario and its plots', async () => {
  const { page, errors } = await open();
  await selectPreset(page, 'elevator-disturbance');
  await afterResult(page, async () => {
    await page.fill('#f-mach', '5.3');
    await page.click('[data-add="fuel_steps"]');
    await page.fill('#f-fuel-steps-0-t-s', '8');
  });
  await page.click('#copy-link');
  await page.waitForSelector('#share-output-row:not([hidden])');
  const link = await page.inputValue('#share-output');
  assert.equal(link, page.url(), 'the address bar carries the same link');
  const original = await page.evaluate((charts) => ({
    scenario: window.aeroprop.scenarioText,
    plots: charts.map((key) => window.aeroprop.plotted(key)),
  }), CHARTS);

  // The fragment is plain deflate-raw JSON: any tool can read it.
  const payload = new URL(link).hash.replace(/^#s=1\./, '');
  assert.deepEqual(JSON.parse(inflateRawSync(Buffer.from(payload, 'base64url')).toString('utf8')),
    JSON.parse(original.scenario));

  const { page: opened, errors: openedErrors } = await open(link);
  const restored = await opened.evaluate((charts) => ({
    scenario: window.aeroprop.scenarioText,
    plots: charts.map((key) => window.aeroprop.plotted(key)),
  }), CHARTS);
  assert.equal(restored.scenario, original.scenario);
  assert.deepEqual(restored.plots, original.plots);
  assert.equal(await opened.inputValue('#f-mach'), '5.3');
  assert.equal(await opened.locator('#link-message').isVisible(), false);
  assert.deepEqual([...errors, ...openedErrors], []);
});

const preset = JSON.parse(cli(['preset', 'critical-engine']));
const BROKEN_LINKS = [
  ['not base64url', `${BASE_URL}#s=1.@@not*base64@@`, /base64url/],
  ['truncated', linkFor(JSON.stringify(preset)).slice(0, -40), /truncated or damaged/],
  ['tampered compressed bytes', (() => {
    const bytes = deflateRawSync(Buffer.from(JSON.stringify(preset)));
    for (let i = 10; i < 30; i++) bytes[i] ^= 0x5a;
    return `${BASE_URL}#s=1.${base64url(bytes)}`;
  })(), /damaged|not valid/],
  ['not JSON', linkFor('{"version": 1, "initial": '), /JSON/],
  ['an unknown field', linkFor(JSON.stringify({ ...preset, warp_drive: true })), /unknown field `warp_drive`/],
  ['a newer link version', linkFor(JSON.stringify(preset), 2), /version 2/],
  ['no version', `${BASE_URL}#s=${base64url(deflateRawSync(Buffer.from('{}')))}`, /version/],
  ['oversize in the address bar', `${BASE_URL}#s=1.${'A'.repeat(100_000)}`, /larger than 64 KiB/],
  ['oversize once decompressed', linkFor(`{"name": "${' '.repeat(200_000)}"}`), /larger than 64 KiB/],
];

for (const [what, link, reason] of BROKEN_LINKS) {
  test(`a link with ${what} shows a message and falls back to the default scenario`, async () => {
    const { page, errors } = await open(link);
    const message = await page.textContent('#link-message');
    assert.equal(await page.locator('#link-message').isVisible(), true);
    assert.match(message, /share link could not be opened/);
    assert.match(message, reason);
    const shown = await page.evaluate(() => JSON.parse(window.aeroprop.scenarioText).name);
    assert.equal(shown, DEFAULT_PRESET);
    assert.deepEqual(errors, []);
  });
}

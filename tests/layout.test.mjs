// The layout a new user meets: at 1440x900 and on a 390x844 phone the run's summary and the
// safety-margin plot are in the first screen after load; the summary's numbers are the run's
// (against the command line: `aeroprop ensemble` computes the same outcomes in Rust, `aeroprop
// run` gives the columns); the results stay in view while a field at the bottom of the editor
// is focused (side by side on a desktop; on a phone the switch bar keeps the run's digest in
// view and each pane's scroll place); a skip link leads to the results.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, useBrowser } from './support/page.mjs';
import { cli, presetWith } from './support/scenario.mjs';

const { open } = useBrowser();

const SIZES = [[1440, 900], [390, 844]];

/** An element's box in the window (CSS px), or null when it is not rendered. */
function box(page, selector) {
  return page.evaluate((s) => {
    const e = document.querySelector(s);
    if (!e || !e.getClientRects().length) return null;
    const r = e.getBoundingClientRect();
    return { top: r.top, bottom: r.bottom, left: r.left, right: r.right };
  }, selector);
}

function assertInWindow(b, height, what) {
  assert.ok(b, `${what} is shown`);
  assert.ok(b.top >= 0 && b.bottom <= height, `${what} spans y ${Math.round(b.top)}-${Math.round(b.bottom)} in a ${height} px window`);
}

for (const [width, height] of SIZES) {
  test(`at ${width}x${height} the summary and the margin plot are in the first screen after load`, async () => {
    const { page, errors } = await open(undefined, { width, height });
    await page.waitForTimeout(300); // the resize observers settle
    assert.equal(await page.evaluate(() => window.scrollY), 0);
    assertInWindow(await box(page, '#summary-table'), height, 'the summary');
    assertInWindow(await box(page, '[data-chart="margin"] canvas'), height, 'the margin plot');
    // The margin plot is the first time plot.
    assert.equal(await page.evaluate(() => document.querySelector('#time-charts [data-chart]').dataset.chart), 'margin');
    // The paper is cited and the docs and the source are linked.
    const header = await page.textContent('.page-header');
    assert.match(header, /Lv, Chang, Dong, Ma and Xu/);
    assert.match(header, /Modeling and coupling characteristics for an airframe-propulsion-integrated hypersonic vehicle/);
    const links = await page.$$eval('.citation a', (as) => as.map((a) => a.getAttribute('href')));
    assert.ok(links.includes('docs/model.md') && links.includes('crate/src/'), links.join(' '));
    assert.deepEqual(errors, []);
  });
}

/** The outcomes `aeroprop ensemble` computes for one run of `preset` (a sweep of one point). */
function cliOutcomes(preset) {
  const r = presetWith(preset).controller.r;
  const spec = { version: 1, base: { preset }, sweep: [{ path: 'controller.r', from: r, to: r, steps: 1 }] };
  return JSON.parse(cli(['ensemble', '{scenario}'], JSON.stringify(spec))).runs[0].outcomes;
}

const close = (a, b, what) => {
  if (a === null || b === null) return assert.equal(a, b, what);
  assert.ok(Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(b)), `${what}: ${a} against ${b}`);
};

for (const preset of ['critical-engine', 'acceleration', 'acceleration-protected']) {
  test(`the summary of ${preset} is the run's (aeroprop ensemble and aeroprop run)`, async () => {
    const { page, errors } = await open();
    await selectPreset(page, preset);
    const summaries = await page.evaluate(() => window.aeroprop.summary());
    const outcomes = cliOutcomes(preset);
    const run = JSON.parse(cli(['run', '{scenario}'], JSON.stringify(presetWith(preset))));
    for (const s of summaries) {
      const o = outcomes[s.model];
      for (const key of ['min_margin', 'first_unstart_s', 'final_mach', 'max_alpha_excursion_deg', 'max_elevator_excursion_deg', 'saturation_s']) {
        close(s[key], o[key], `${preset} ${s.model} ${key}`);
      }
      // When and which limit: the sample of the lowest margin in the command line's columns.
      const c = run.runs.find((r) => r.model === s.model).columns;
      const finite = c.margin.map((m) => (m === null ? Infinity : m));
      const lowest = finite.indexOf(Math.min(...finite));
      assert.equal(s.min_margin_t_s, c.t_s[lowest], `${preset} ${s.model}: time of the lowest margin`);
      assert.equal(s.margin_limit, c.margin_limit[lowest], `${preset} ${s.model}: the limit that governed`);
      const limits = [...new Set(c.protection.filter((p) => p !== 'none'))];
      assert.deepEqual(s.protection_limits, limits, `${preset} ${s.model}: the protection's limits`);
      // The table shows them.
      const cell = (key) => page.textContent(`#summary-table td[data-key="${key}"][data-model="${s.model}"]`);
      const [shownMargin, at] = (await cell('min_margin')).match(/^(\S+) at (\S+) s/).slice(1).map(Number);
      assert.ok(Math.abs(shownMargin - s.min_margin) <= 5e-3 * Math.abs(s.min_margin) + 1e-12, `${shownMargin} shows ${s.min_margin}`);
      assert.equal(at, Number(s.min_margin_t_s.toFixed(2)));
      assert.equal(await cell('first_unstart_s'), s.first_unstart_s === null ? 'none' : `at ${s.first_unstart_s.toFixed(2)} s`);
      assert.equal(await cell('final_mach'), s.final_mach.toFixed(3));
      const protection = await cell('protection_s');
      if (preset.endsWith('-protected')) assert.match(protection, /^acted from \d+\.\d\d s/);
      else assert.equal(protection, 'off');
    }
    if (preset === 'acceleration') assert.ok(summaries.every((s) => s.first_unstart_s !== null), 'both inlets unstart');
    // The preset's description says what the paper and this model show.
    assert.match(await page.textContent('#preset-description'), new RegExp(`^${preset}\\. .*This model: `));
    assert.deepEqual(errors, []);
  });
}

test('the margin plot has lines at 0 and, with the protection on, at margin_min', async () => {
  const { page, errors } = await open();
  const plain = await page.evaluate(() => window.aeroprop.references('margin'));
  assert.deepEqual(plain.map((r) => r.value), [0]);
  await selectPreset(page, 'acceleration-protected');
  const protectedRefs = await page.evaluate(() => window.aeroprop.references('margin'));
  assert.deepEqual(protectedRefs.map((r) => r.value), [0, presetWith('acceleration-protected').engine_protection.margin_min]);
  assert.deepEqual(errors, []);
});

test('at 1440x900 the results stay in view while a field at the bottom of the editor is focused', async () => {
  const { page, errors } = await open(undefined, { width: 1440, height: 900 });
  // The editor's last field: the air's temperature offset, at the bottom of its last section.
  const last = page.locator('#editor [data-path="atmosphere_params.temperature_offset_k"]');
  await last.evaluate((input) => { input.closest('details').open = true; });
  await last.focus();
  await page.waitForTimeout(200);
  assertInWindow(await box(page, '#summary-table'), 900, 'the summary');
  assertInWindow(await box(page, '[data-chart="margin"] canvas'), 900, 'the margin plot');
  const field = await last.boundingBox();
  assert.ok(field.y >= 0 && field.y + field.height <= 900, 'the focused field is in view');
  // Typing there re-runs, and the summary shown is the new run's.
  await afterResult(page, () => last.fill('1'));
  assertInWindow(await box(page, '#summary-table'), 900, 'the summary after the edit');
  assert.deepEqual(errors, []);
});

test('on a phone the switch shows the scenario or the results, each at its own scroll place, the digest in view', async () => {
  const { page, errors } = await open(undefined, { width: 390, height: 844 });
  assert.equal(await box(page, '#editor'), null, 'the results first: the editor hidden');
  await page.evaluate(() => document.querySelector('#engine-view').scrollIntoView());
  const resultsPlace = await page.evaluate(() => window.scrollY);
  assert.ok(resultsPlace > 500);
  await page.click('#view-switch [data-show="scenario"]');
  assert.equal(await box(page, '#results'), null, 'the results hidden');
  const last = page.locator('#editor input:visible').last();
  await last.focus();
  await page.waitForTimeout(200);
  // The switch bar, with the run's lowest margins, stays at the top of the screen.
  assertInWindow(await box(page, '#view-switch'), 844, 'the switch bar');
  assert.match(await page.textContent('#switch-digest'), /coupled: margin ≥ \d/);
  const scenarioPlace = await page.evaluate(() => window.scrollY);
  await page.click('#view-switch [data-show="results"]');
  assert.equal(await page.evaluate(() => window.scrollY), resultsPlace, 'the results where they were left');
  await page.click('#view-switch [data-show="scenario"]');
  assert.equal(await page.evaluate(() => window.scrollY), scenarioPlace, 'the scenario where it was left');
  assert.equal(await page.getAttribute('#view-switch [data-show="scenario"]', 'aria-pressed'), 'true');
  assert.deepEqual(errors, []);
});

test('the skip link is the first tab stop and leads to the results, on a phone from the scenario too', async () => {
  const { page, errors } = await open(undefined, { width: 390, height: 844 });
  const url = page.url();
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.className), 'skip-link');
  await page.keyboard.press('Enter');
  await page.waitForTimeout(100);
  assert.equal(await page.evaluate(() => document.activeElement.id), 'results');
  await page.click('#view-switch [data-show="scenario"]');
  await page.focus('.skip-link');
  await page.keyboard.press('Enter');
  await page.waitForTimeout(100);
  assert.equal(await page.evaluate(() => document.activeElement.id), 'results');
  assert.notEqual(await box(page, '#results'), null, 'the results shown on the phone');
  assert.equal(page.url(), url, 'the share link in the address bar is kept');
  assert.deepEqual(errors, []);
});

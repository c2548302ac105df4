// The time plots from the keyboard alone: each plot is a tab stop whose keys zoom and pan the
// time axis of every plot (as a drag does with the mouse) and show the whole run again (as a
// double-click does); legend entries are toggle buttons that Enter and Space work (as a click
// does). The page's hint under the plots says so.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { usePage } from './support/page.mjs';

const session = usePage();
const CHARTS = ['mach', 'thrust', 'margin', 'mode'];

/** The time axis in view of each chart in CHARTS. */
async function timeAxes() {
  return session.page.evaluate((keys) => keys.map((key) => window.aeroprop.plotView(key).x), CHARTS);
}

async function assertAllAt(expected, what) {
  for (const [i, [min, max]] of (await timeAxes()).entries()) {
    assert.ok(Math.abs(min - expected[0]) < 1e-9 && Math.abs(max - expected[1]) < 1e-9,
      `${what}: ${CHARTS[i]} shows [${min}, ${max}], not [${expected}]`);
  }
}

test('+, -, the arrows and 0 zoom, pan and reset the time axis of every plot', async () => {
  const { page } = session;
  // fuel-step, the default: 30 s.
  await assertAllAt([0, 30], 'at first');
  const host = page.locator('[data-chart="thrust"] .chart-host');
  assert.equal(await host.getAttribute('tabindex'), '0');
  assert.match(await host.getAttribute('aria-label'), /\+ and − zoom the time axis/);
  await host.focus();
  // Keys pressed in turn, and the time axis every plot shows after them.
  const steps = [
    [['+'], [7.5, 22.5], 'zoomed in once, about the middle'],
    [['='], [11.25, 18.75], 'zoomed in twice'],
    [['ArrowRight'], [13.125, 20.625], 'panned a quarter of the view later'],
    [['ArrowLeft', 'ArrowLeft'], [9.375, 16.875], 'panned back twice'],
    [['-'], [5.625, 20.625], 'zoomed out about the middle of the view'],
    // Panning stops at the ends of the run.
    [Array(6).fill('ArrowLeft'), [0, 15], 'panned to the start'],
    [['0'], [0, 30], '0 shows the whole run'],
    [['-'], [0, 30], 'no zooming out beyond the whole run'],
    [['+', 'Escape'], [0, 30], 'Escape shows the whole run too'],
  ];
  for (const [keys, expected, what] of steps) {
    for (const key of keys) await page.keyboard.press(key);
    await assertAllAt(expected, what);
  }
  // The mouse's double-click after a keyboard zoom: the same whole run.
  await page.keyboard.press('+');
  await page.locator('[data-chart="mach"] .u-over').dblclick();
  await assertAllAt([0, 30], 'a double-click after a keyboard zoom');
  assert.deepEqual(session.errors, []);
});

test('legend entries are tab stops: Enter and Space hide and show a line', async () => {
  const { page } = session;
  await page.locator('[data-chart="thrust"] .chart-host').focus();
  // The next tab stop after the plot is its first line's legend entry.
  await page.keyboard.press('Tab');
  const focused = await page.evaluate(() => {
    const el = document.activeElement;
    return { role: el.getAttribute('role'), pressed: el.getAttribute('aria-pressed'), text: el.textContent, chart: el.closest('[data-chart]')?.dataset.chart };
  });
  assert.deepEqual(focused, { role: 'button', pressed: 'true', text: 'T coupled', chart: 'thrust' });
  const shown = () => page.evaluate(() => ({ thrust: window.aeroprop.plotView('thrust').shown, mach: window.aeroprop.plotView('mach').shown }));
  assert.deepEqual(await shown(), { thrust: [true, true], mach: [true, true] });

  await page.keyboard.press('Enter');
  assert.deepEqual(await shown(), { thrust: [false, true], mach: [true, true] }, 'Enter hides the line, in its plot only (as a click does)');
  assert.equal(await page.evaluate(() => document.activeElement.getAttribute('aria-pressed')), 'false');
  assert.equal(await page.locator('[data-chart="thrust"] tr.u-series.u-off').count(), 1);
  await page.keyboard.press('Space');
  assert.deepEqual(await shown(), { thrust: [true, true], mach: [true, true] }, 'Space shows it again');
  assert.equal(await page.evaluate(() => document.activeElement.getAttribute('aria-pressed')), 'true');

  // The next entry is the uncoupled line's; a click keeps aria-pressed true to what is shown.
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.textContent), 'T uncoupled');
  await page.keyboard.press(' ');
  assert.deepEqual((await shown()).thrust, [true, false]);
  await page.locator('[data-chart="thrust"] tr.u-series.u-off th').click();
  assert.deepEqual((await shown()).thrust, [true, true]);
  assert.equal(await page.evaluate(() => document.activeElement.getAttribute('aria-pressed')), 'true');
  assert.deepEqual(session.errors, []);
});

test('the hint under the plots gives the keys', async () => {
  const hint = await session.page.textContent('#plot-keys-hint');
  assert.match(hint, /Drag across a plot to zoom in, double-click to zoom out/);
  assert.match(hint, /From the keyboard, Tab to a plot: \+ and − zoom .* ← and → pan, 0 or Esc shows the whole run/);
  assert.match(hint, /Enter or Space on a legend entry hides or shows its line/);
});

test('the engine view\'s profile legends are keyboard toggles too', async () => {
  const { page } = session;
  const card = page.locator('[data-chart^="engine-"]').first();
  const entry = card.locator('tr.u-series th[role="button"]').first();
  await entry.focus();
  assert.equal(await entry.getAttribute('aria-pressed'), 'true');
  await page.keyboard.press('Enter');
  assert.equal(await entry.getAttribute('aria-pressed'), 'false');
  assert.equal(await card.locator('tr.u-series.u-off').count(), 1, 'Enter hides the line');
  await page.keyboard.press(' ');
  assert.equal(await entry.getAttribute('aria-pressed'), 'true');
  assert.equal(await card.locator('tr.u-series.u-off').count(), 0, 'Space shows it again');
  assert.deepEqual(session.errors, []);
});

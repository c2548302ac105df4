// The views' details: the models told apart by line style as well as colour, in the plots and
// in their legends (the keys draw the line; the poles' keys open, as the plot draws them);
// marker labels inside the plot and apart from each other; the Bode phase axis ticked at
// multiples of 90 deg; the operability map's cells painted as its bisected boundary says, at
// each view; its readout following the plane; its blank cells said where; no emoji glyph;
// the ensemble's Cancel labelling what stays on screen, its 2-D map with a numeric colour
// scale and the fields' titles, a run opened from it scrolled into view.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, applyEnsembleSpec, BASE_URL, runEnsemble, selectPreset, usePage, waitForIdleResult } from './support/page.mjs';
import { linkFragment, presetWith } from './support/scenario.mjs';

const session = usePage(BASE_URL, { width: 1440, height: 900 });

/** A chart's legend keys: for each series, its label and the key's stroke and dash pattern. */
function legendKeys(page, selector) {
  return page.$$eval(`${selector} .u-legend tr.u-series`, (rows) => rows.map((row) => {
    const line = row.querySelector('svg.line-key line');
    const path = row.querySelector('svg.line-key path');
    return {
      label: row.querySelector('th')?.textContent.trim(),
      stroke: (line ?? path)?.getAttribute('stroke') ?? null,
      dash: line?.getAttribute('stroke-dasharray') ?? null,
      fill: path?.getAttribute('fill') ?? null,
    };
  }).filter((k) => k.stroke));
}

test('coupled solid, uncoupled dashed: in the time plots and their legends, the engine view and the Bode plots', async () => {
  const { page } = session;
  await selectPreset(page, 'fuel-step');
  for (const selector of ['[data-chart="margin"]', '[data-chart="attitude"]', '[data-chart="engine-pressure"]', '#bode-phase-chart']) {
    const keys = await legendKeys(page, selector);
    const coupled = keys.filter((k) => /coupled/.test(k.label) && !/uncoupled/.test(k.label));
    const uncoupled = keys.filter((k) => /uncoupled/.test(k.label));
    assert.ok(coupled.length && uncoupled.length, `${selector}: both models keyed (${keys.map((k) => k.label)})`);
    // The first quantity: coupled solid, uncoupled dashed; every uncoupled key has a pattern.
    assert.equal(coupled[0].dash, null, `${selector}: coupled solid`);
    assert.ok(uncoupled.every((k) => k.dash), `${selector}: uncoupled dashed`);
    // No two keys of a chart look the same (colour and pattern).
    const looks = keys.map((k) => `${k.stroke} ${k.dash}`);
    assert.equal(new Set(looks).size, looks.length, `${selector}: ${looks.join(' | ')}`);
  }
  // The fuel chart's legend is a grid: three columns (demand, command, burning).
  assert.equal(await page.locator('[data-chart="fuel"] .u-legend.legend-grid-3').count(), 1);
  // The poles' keys are open shapes, as the plot draws them (the cross has no inside).
  const poles = await legendKeys(page, '#poles-chart');
  assert.equal(poles.length, 4);
  assert.ok(poles.every((k) => k.fill === 'none'), JSON.stringify(poles));
  assert.deepEqual(session.errors, []);
});

test('marker labels stay inside the plot and apart: two runs that stop 1 s apart', async () => {
  const { page } = session;
  // An unshaped step (the widest shaping limits): both runs leave the envelope, 1 s apart.
  const scenario = presetWith('fuel-step', {
    altitude_command: { kind: 'step', t_s: 5, delta_m: 200 },
    command_shaping: { climb_rate_max_m_s: 200, vertical_accel_max_m_s2: 50, rate_change_max_m_s: 400 },
  });
  await page.goto('about:blank');
  await page.goto(`${BASE_URL}${linkFragment(scenario)}`);
  await waitForIdleResult(page, 0);
  for (const key of ['margin', 'fuel', 'mach']) {
    const { labels, plot } = await page.evaluate((k) => window.aeroprop.markerLabels(k), key);
    assert.deepEqual(labels.map((l) => l.label), ['coupled stopped', 'uncoupled stopped']);
    for (const l of labels) {
      assert.ok(l.left >= plot.left && l.left + l.width <= plot.left + plot.width + 0.5, `${key}: '${l.label}' inside the plot`);
    }
    const [a, b] = labels;
    const apart = a.top !== b.top || a.left + a.width <= b.left || b.left + b.width <= a.left;
    assert.ok(apart, `${key}: the labels do not overlap (${JSON.stringify(labels)})`);
  }
  // Zoomed to after a protection band began, its label is at the plot's left edge, not cut.
  await page.goto('about:blank');
  await page.goto(BASE_URL);
  await waitForIdleResult(page, 0);
  await selectPreset(page, 'critical-engine-protected');
  await page.locator('[data-chart="fuel"] .chart-host').focus();
  for (let i = 0; i < 3; i++) await page.keyboard.press('+');
  for (let i = 0; i < 20; i++) await page.keyboard.press('ArrowLeft'); // to the run's start
  await page.keyboard.press('ArrowRight');
  const marks = await page.evaluate(() => window.aeroprop.markers('fuel'));
  const [from] = (await page.evaluate(() => window.aeroprop.plotView('fuel'))).x;
  assert.ok(marks.some((m) => m.kind === 'protection' && m.t_s < from && m.end_s > from), 'a protection band began before the view');
  const { labels, plot } = await page.evaluate(() => window.aeroprop.markerLabels('fuel'));
  for (const l of labels) assert.ok(l.left >= plot.left && l.left + l.width <= plot.left + plot.width + 0.5, `'${l.label}' inside the plot`);
  assert.deepEqual(session.errors, []);
});

test('the Bode phase axis is ticked at multiples of 90 deg', async () => {
  const { page } = session;
  const splits = await page.evaluate(async () => {
    const { phaseSplits } = await import('./www/controller-view.js');
    return [[-640, -80], [-200, 10], [-190, -150], [-1500, 0]].map(([lo, hi]) => phaseSplits(lo, hi));
  });
  for (const ticks of splits) {
    assert.ok(ticks.length >= 1 && ticks.length <= 9, JSON.stringify(ticks));
    assert.ok(ticks.every((t) => t % 45 === 0), JSON.stringify(ticks));
    if (ticks.length > 1) assert.ok([45, 90, 180, 360, 720].includes(ticks[1] - ticks[0]), JSON.stringify(ticks));
  }
  assert.deepEqual(splits[2], [-180], 'a narrow range about -180 deg still shows -180');
  assert.deepEqual(splits[0], [-630, -540, -450, -360, -270, -180, -90]);
});

/**
 * The map's canvas beside its boundary: for each bisected boundary point in view, a pixel 7 px
 * above the line (in the plane's phi1) must be the unstarted hatch (dark) and one 7 px below a
 * started colour (light), away from the paths, the trim point and the instant's marks.
 */
function hatchAgainstBoundary(page) {
  return page.evaluate(() => {
    const { drawn, map } = window.aeroprop.operability();
    const canvas = document.querySelector('#operability-canvas');
    const ratio = canvas.width / drawn.geometry.width;
    const pixels = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
    const { box } = drawn.geometry;
    const { view } = drawn;
    const xs = map[drawn.plane === 'phi2' ? 'phi2' : 'alpha_deg'];
    const bx = map.boundary[drawn.plane === 'phi2' ? 'phi2' : 'alpha_deg'];
    const px = (v) => box.left + ((v - view.x[0]) / (view.x[1] - view.x[0])) * box.width;
    const py = (p) => box.top + box.height - ((p - view.phi1[0]) / (view.phi1[1] - view.phi1[0])) * box.height;
    const marks = [...drawn.paths.flatMap((p) => p.x.map((x, k) => [px(x), py(p.phi1[k])])),
      [px(drawn.trim.x), py(drawn.trim.phi1)], ...drawn.instant.map((m) => [px(m.x), py(m.phi1)])];
    const nearMark = (x, y) => marks.some(([a, b]) => Math.hypot(a - x, b - y) < 12);
    const lightness = (x, y) => {
      const i = (Math.round(y * ratio) * canvas.width + Math.round(x * ratio)) * 4;
      return (pixels.data[i] + pixels.data[i + 1] + pixels.data[i + 2]) / 3;
    };
    const inBox = (x, y) => x > box.left + 2 && x < box.left + box.width - 2 && y > box.top + 2 && y < box.top + box.height - 2;
    const evaluatedNear = (a) => {
      const j = xs.reduce((best, v, k) => (Math.abs(v - a) < Math.abs(xs[best] - a) ? k : best), 0);
      return map.mode.every((row) => row[j] !== null);
    };
    const wrong = [];
    let checked = 0;
    bx.forEach((a, k) => {
      const b = map.boundary.phi1_unstart[k];
      if (b === null || !evaluatedNear(a)) return;
      const x = px(a);
      for (const [dy, dark] of [[-7, true], [7, false]]) {
        const y = py(b) + dy;
        if (!inBox(x, y) || nearMark(x, y)) continue;
        checked += 1;
        const l = lightness(x, y);
        if (dark ? l > 130 : l < 150) wrong.push({ a, b, side: dark ? 'above' : 'below', lightness: Math.round(l) });
      }
    });
    return { checked, wrong };
  });
}

test('the operability map\'s cells agree with its bisected boundary, zoomed around the paths and whole', async () => {
  const { page } = session;
  await selectPreset(page, 'critical-engine');
  await page.waitForFunction(() => window.aeroprop.operability().state === 'shown');
  for (const view of ['around', 'whole']) {
    await page.selectOption('#operability-view', view);
    await page.waitForFunction((v) => window.aeroprop.operability().drawn?.view?.kind === v, view);
    const { checked, wrong } = await hatchAgainstBoundary(page);
    assert.ok(checked >= 4, `${view}: ${checked} points checked`);
    assert.deepEqual(wrong, [], view);
  }
  assert.deepEqual(session.errors, []);
});

test('the readout follows the plane; blank cells are said where', async () => {
  const { page } = session;
  await page.selectOption('#operability-view', 'around');
  await page.locator('#operability-canvas').hover();
  assert.match(await page.textContent('#operability-readout'), /^α /);
  await page.selectOption('#operability-plane', 'phi2');
  await page.waitForFunction(() => window.aeroprop.operability().drawn?.plane === 'phi2' && window.aeroprop.operability().state === 'shown');
  const readout = await page.textContent('#operability-readout');
  assert.ok(/^φ2 /.test(readout) || /^Point at the map/.test(readout), readout);
  assert.doesNotMatch(readout, /^α /);
  await page.selectOption('#operability-plane', 'alpha');
  await page.mouse.move(5, 5);
  // Where the cells that could not be evaluated are (the core's map gives their count, not a reason each).
  const note = await page.evaluate(async () => {
    const { failedCellsNote } = await import('./www/operability/summary.js');
    const { PLANES } = await import('./www/operability/geometry.js');
    const mode = [[null, 'scram', 'scram'], [null, null, 'scram']];
    return failedCellsNote({ plane: PLANES.alpha, x: [1, 2, 3], phi1: [0.5, 0.6], mode, failed_cells: 3 });
  });
  assert.equal(note, '3 cells could not be evaluated (grey): α 1.00° at φ1 0.500 to 0.600 (2 cells); α 2.00° at φ1 0.600. '
    + 'There the engine model returned an error or a margin that is not finite; the core\'s map does not say which, cell by cell.');
  assert.deepEqual(session.errors, []);
});

test('the busy status is said in words, not with an emoji', async () => {
  const { page } = session;
  const content = await page.evaluate(() => {
    const probe = document.createElement('p');
    probe.className = 'status busy';
    document.body.append(probe);
    const text = getComputedStyle(probe, '::before').content;
    probe.remove();
    return text;
  });
  assert.equal(content, '"Working: "');
});

test('the ensemble: a 2-D map with a numeric colour scale and titled axes, Cancel labelled, a run opened in view', async () => {
  const { page } = session;
  await selectPreset(page, 'critical-engine');
  const spec = {
    version: 1, base: { preset: 'critical-engine' },
    sweep: [{ path: 'initial.phi1', from: 0.5, to: 0.6, steps: 3 }, { path: 'vehicle_params.moment_scale', from: 0.9, to: 1.1, steps: 2 }],
  };
  assert.equal(await applyEnsembleSpec(page, spec), null);
  assert.equal((await runEnsemble(page)).state, 'done');
  const { drawn } = await page.evaluate(() => window.aeroprop.ensemble());
  assert.ok(drawn.map.scale.length >= 2, `colour scale ticks ${drawn.map.scale}`);
  assert.ok(drawn.map.labels.every((l) => / \[.+\]$/.test(l) && !l.startsWith('[')), drawn.map.labels.join(' | '));
  assert.match(drawn.map.labels[0], /\[initial\.phi1\]$/);
  // Open a cell's run: the main view shows it, scrolled to its summary.
  await afterResult(page, async () => {
    const canvas = page.locator('#ens-map');
    await canvas.scrollIntoViewIfNeeded();
    const b = await canvas.boundingBox();
    await page.mouse.click(b.x + 64 + 5, b.y + b.height - 45);
  });
  const top = await page.evaluate(() => document.querySelector('#run-summary').getBoundingClientRect().top);
  assert.ok(top >= -1 && top < 900, `the summary at y ${top}`);
  // A bigger ensemble, cancelled: the results shown are labelled as the previous ones.
  const big = { ...spec, sweep: [{ ...spec.sweep[0], steps: 40 }, { ...spec.sweep[1], steps: 40 }] };
  assert.equal(await applyEnsembleSpec(page, big), null);
  await page.click('#ens-run');
  await page.waitForFunction(() => (window.aeroprop.ensemble().progress?.done ?? 0) > 0);
  await page.click('#ens-cancel');
  assert.match(await page.textContent('#ens-progress-text'), /^cancelled after \d+ of 1600 runs$/);
  assert.match(await page.textContent('#ens-results-note'), /previous ensemble's \(6 runs/);
  assert.equal(await page.locator('#ens-results-note').isVisible(), true);
  assert.deepEqual(session.errors, []);
});

// The engine operability map panel: the margin over (alpha, phi1) at the scenario's initial
// condition, equal to `aeroprop map` for the same condition, with the bisected boundary, the
// trim point and each run's path (intake_alpha_deg, phi1_effective) drawn; recomputed only when
// the condition changes; a message for the Parker fit. And the other plane, (phi2, phi1) at the
// intake's alpha, equal to `aeroprop map --x-axis phi2`, paths (phi2_effective, phi1_effective).
//
// The crossing. The paper's critical-engine coupled inlet unstarts at 15 s; in this model the
// preset's paths stay inside the boundary (a documented divergence, README "The paper's
// cases"), so the crossing is tested on the preset in a gentle climb, as unstart-marker.test.mjs
// does: a 5 m/s altitude ramp from 2 s to 12 s pitches the coupled vehicle nose-up and unstarts
// only its inlet. Mapped at the coupled run's own flight condition at the instant of its unstart
// (the panel's "Map at" choice), the coupled path crosses the boundary; the uncoupled inlet, at
// its own condition, is inside it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { afterResult, selectPreset, usePage } from './support/page.mjs';
import { cli, PRESETS } from './support/scenario.mjs';

const session = usePage();

/** Waits until the panel shows the current result (its map computed) and returns what it drew. */
async function shownMap() {
  await session.page.waitForFunction(() => {
    const o = window.aeroprop.operability();
    return o.forGeneration === window.aeroprop.generation && !o.pending
      && (o.state === 'message' || o.state === 'shown');
  }, undefined, { timeout: 30_000 });
  return session.page.evaluate(() => window.aeroprop.operability());
}

/** The command line's map at a flight condition (numbers as JS prints them: exact round trip). */
function cliMap({ mach, altitude_m: altitude, phi2 }) {
  return JSON.parse(cli(['map', '--mach', String(mach), '--altitude-m', String(altitude), '--phi2', String(phi2)]));
}

const close = (a, b, tolerance = 1e-9) => Math.abs(a - b) <= tolerance;

function assertSameMap(mine, theirs, what) {
  assert.deepEqual(mine.alpha_deg, theirs.alpha_deg, `${what}: alpha axis`);
  assert.deepEqual(mine.phi1, theirs.phi1, `${what}: phi1 axis`);
  assert.deepEqual(mine.boundary.alpha_deg, theirs.boundary.alpha_deg, `${what}: boundary alphas`);
  theirs.boundary.phi1_unstart.forEach((b, k) => {
    const m = mine.boundary.phi1_unstart[k];
    assert.ok(b === null ? m === null : close(m, b), `${what}: boundary at alpha ${theirs.alpha_deg[k]}: ${m} vs ${b}`);
  });
  // A few margin cells across the plane (scram, ram, near the boundary, unstarted), and every mode.
  for (const [i, j] of [[0, 0], [12, 10], [20, 4], [22, 8], [23, 9], [24, 16], [30, 20], [40, 0]]) {
    const [m, b] = [mine.margin[i][j], theirs.margin[i][j]];
    assert.ok(b === null ? m === null : close(m, b), `${what}: margin at phi1 ${theirs.phi1[i]}, alpha ${theirs.alpha_deg[j]}: ${m} vs ${b}`);
  }
  assert.deepEqual(mine.mode, theirs.mode, `${what}: modes`);
  assert.equal(mine.in_table, theirs.in_table);
  assert.equal(mine.failed_cells, theirs.failed_cells);
}

/** The boundary's phi1 at alpha, linear between its bisected points (null: none, or off the axis). */
function boundaryAt(boundary, alpha) {
  const a = boundary.alpha_deg;
  if (alpha < a[0] || alpha > a[a.length - 1]) return null;
  let k = 0;
  while (k < a.length - 2 && alpha > a[k + 1]) k++;
  const [p0, p1] = [boundary.phi1_unstart[k], boundary.phi1_unstart[k + 1]];
  if (p0 === null || p1 === null) return null;
  return p0 + ((alpha - a[k]) / (a[k + 1] - a[k])) * (p1 - p0);
}

/** Samples of a run's path (from the result's own columns) above the boundary of `map`. */
function aboveBoundary(run, map) {
  const { t_s: t, intake_alpha_deg: alpha, phi1_effective: phi1 } = run.columns;
  return t.map((time, k) => ({ t: time, k, b: boundaryAt(map.boundary, alpha[k]), phi1: phi1[k] }))
    .filter(({ b, phi1: p }) => b !== null && p > b);
}

async function result() {
  return session.page.evaluate(() => window.aeroprop.result());
}

async function modifiedCriticalEngine(deltaPhi) {
  await selectPreset(session.page, 'critical-engine');
  await afterResult(session.page, async () => {
    await session.page.click('[data-add="fuel_steps"]');
    await session.page.fill('#f-fuel-steps-0-t-s', '15');
    await session.page.fill('#f-fuel-steps-0-delta-phi', String(deltaPhi));
  });
}

/** critical-engine with the altitude command a 5 m/s climb from 2 s to 12 s (unstart-marker.test.mjs). */
async function gentleClimb() {
  await selectPreset(session.page, 'critical-engine');
  await afterResult(session.page, () => session.page.selectOption('#f-altitude-kind', 'ramp'));
  await afterResult(session.page, () => session.page.fill('#f-ramp-start', '2'));
  await afterResult(session.page, () => session.page.fill('#f-ramp-end', '12'));
  await afterResult(session.page, () => session.page.fill('#f-ramp-rate', '5'));
}

/** Moves the shared instant to a sample with the engine view's slider (as the keyboard does). */
async function moveInstantTo(sample) {
  await session.page.evaluate((v) => {
    const slider = document.querySelector('#instant');
    slider.value = String(v);
    slider.dispatchEvent(new Event('input', { bubbles: true }));
  }, sample);
}

async function mapAt(choice) {
  await session.page.selectOption('#operability-at', choice);
  return shownMap();
}

for (const name of PRESETS) {
  test(`${name}: the panel shows the command line's map at the initial condition, trim and paths`, async () => {
    await selectPreset(session.page, name);
    const shown = await shownMap();
    const scenario = JSON.parse(await session.page.evaluate(() => window.aeroprop.scenarioText));
    assert.equal(shown.state, 'shown');
    assert.equal(shown.at.kind, 'initial');
    const condition = { mach: scenario.initial.mach, altitude_m: scenario.initial.altitude_m, phi2: scenario.initial.phi2 };
    assert.deepEqual({ mach: shown.at.mach, altitude_m: shown.at.altitude_m, phi2: shown.at.phi2 }, condition);
    assertSameMap(shown.map, cliMap(condition), name);
    const said = await session.page.textContent('#operability-condition');
    assert.match(said, /the initial condition; the runs' Mach drifts as they accelerate/);
    assert.ok(said.includes(`Mach ${scenario.initial.mach.toFixed(3)}`), said);

    const { trim, runs } = await result();
    assert.equal(shown.drawn.plane, 'alpha');
    assert.deepEqual(shown.drawn.trim, { x: trim.alpha_deg, phi1: trim.phi1 }, 'trim point at the trim alpha and phi1');
    // Each run's path is its intake alpha and burning phi1, the instant marked on it.
    assert.deepEqual(shown.drawn.paths.map((p) => p.model), runs.map((r) => r.model));
    for (const [i, path] of shown.drawn.paths.entries()) {
      assert.deepEqual(path.x, runs[i].columns.intake_alpha_deg, `${path.model} path alpha`);
      assert.deepEqual(path.phi1, runs[i].columns.phi1_effective, `${path.model} path phi1`);
    }
    const sample = Number(await session.page.inputValue('#instant'));
    for (const [i, mark] of shown.drawn.instant.entries()) {
      assert.equal(mark.sample, sample, 'the instant of the shared cursor');
      assert.equal(mark.x, runs[i].columns.intake_alpha_deg[sample]);
      assert.equal(mark.phi1, runs[i].columns.phi1_effective[sample]);
    }
    // The text summary names the boundary at the trim alpha and the trim point's distance to it.
    const atTrim = boundaryAt(shown.map.boundary, trim.alpha_deg);
    const summary = await session.page.textContent('#operability-summary');
    assert.ok(summary.includes(`is φ1 = ${atTrim.toFixed(4)}`), summary);
    assert.ok(summary.includes(`lies ${(atTrim - trim.phi1).toPrecision(3)} below it`), summary);
    assert.ok(await session.page.locator('#operability-canvas').isVisible());
    assert.ok((await session.page.locator('#operability-legend li').count()) >= 5);
    assert.deepEqual(session.errors, []);
  });
}

test('the trim point is drawn where the trim alpha and phi1 fall on the canvas', async () => {
  // fuel-step: at the default instant (20 s) neither run's marker sits on the trim point.
  await selectPreset(session.page, 'fuel-step');
  for (const view of ['around', 'whole']) {
    await session.page.selectOption('#operability-view', view);
    const shown = await shownMap();
    const { box } = shown.drawn.geometry;
    const { x: alpha, phi1 } = shown.drawn.view;
    const x = box.left + ((shown.drawn.trim.x - alpha[0]) / (alpha[1] - alpha[0])) * box.width;
    const y = box.top + box.height - ((shown.drawn.trim.phi1 - phi1[0]) / (phi1[1] - phi1[0])) * box.height;
    const pixel = await session.page.evaluate(([px, py]) => {
      const canvas = document.querySelector('#operability-canvas');
      const ratio = canvas.width / canvas.getBoundingClientRect().width;
      return Array.from(canvas.getContext('2d').getImageData(Math.round(px * ratio), Math.round(py * ratio), 1, 1).data);
    }, [x, y]);
    // The trim marker's fill, #111827.
    assert.ok(Math.abs(pixel[0] - 17) < 12 && Math.abs(pixel[1] - 24) < 12 && Math.abs(pixel[2] - 39) < 12,
      `${view} view: pixel ${pixel} at the trim point`);
  }
  await session.page.selectOption('#operability-view', 'around');
  // Under the pointer, the readout gives the cell's margin and mode.
  await session.page.locator('#operability-canvas').hover(); // its centre, scrolled into view
  assert.match(await session.page.textContent('#operability-readout'), /nearest cell .*: margin [\d.]+ \((length|pressure) limit\), (scram|ram)|unstarted/);
  await session.page.mouse.move(5, 5);
  assert.match(await session.page.textContent('#operability-readout'), /Point at the map/);
});

test('critical-engine as shipped: neither path crosses the boundary (the documented divergence)', async () => {
  // The paper's coupled inlet unstarts here; in this model the coupled path stays just inside
  // (README "The paper's cases"), and so does the uncoupled one.
  await selectPreset(session.page, 'critical-engine');
  const shown = await shownMap();
  const { runs } = await result();
  for (const run of runs) {
    assert.deepEqual(aboveBoundary(run, shown.map), [], `${run.model} stays below the boundary`);
    assert.equal(shown.drawn.paths.find((p) => p.model === run.model).firstAbove, null);
  }
  assert.match(await session.page.textContent('#operability-summary'), /coupled path stays below the boundary.*uncoupled path stays below/);
});

test('critical-engine in a gentle climb: mapped at the coupled run\'s unstart, only the coupled path crosses', async () => {
  await gentleClimb();
  const { runs } = await result();
  const [coupled] = runs;
  assert.deepEqual(runs.map((r) => r.events.some((e) => e.kind === 'unstart')), [true, false], 'only the coupled inlet unstarts');
  const unstart = coupled.events.find((e) => e.kind === 'unstart').t_s;

  // At the coupled run's flight condition at the first sample after its unstart.
  const k = coupled.columns.t_s.findIndex((t) => t >= unstart);
  assert.equal(coupled.columns.mode[k], 'unstarted');
  assert.notEqual(coupled.columns.mode[k - 1], 'unstarted');
  await moveInstantTo(k);
  const atUnstart = await mapAt('coupled');
  assert.deepEqual(atUnstart.at, {
    kind: 'instant', plane: 'alpha', model: 'coupled', sample: k, t_s: coupled.columns.t_s[k],
    mach: coupled.columns.mach[k], altitude_m: coupled.columns.altitude_m[k], phi2: coupled.columns.phi2_effective[k],
    alpha_deg: coupled.columns.intake_alpha_deg[k],
  });
  assertSameMap(atUnstart.map, cliMap(atUnstart.at), 'the map at the coupled unstart');
  assert.ok(aboveBoundary(coupled, atUnstart.map).length > 0, 'the coupled path crosses the boundary');
  // The coupled point at the instant is above the boundary, and was below it a sample before.
  const mark = atUnstart.drawn.instant.find((m) => m.model === 'coupled');
  assert.ok(mark.phi1 > mark.boundary_phi1, `${mark.phi1} vs ${mark.boundary_phi1}`);
  assert.ok(coupled.columns.phi1_effective[k - 1] < boundaryAt(atUnstart.map.boundary, coupled.columns.intake_alpha_deg[k - 1]));
  const shownTime = coupled.columns.t_s[k].toFixed(2).replace('.', '\\.');
  assert.match(await session.page.textContent('#operability-condition'), new RegExp(`the coupled run's flight condition at t = ${shownTime} s, the instant`));
  assert.match(await session.page.textContent('#operability-summary'), /coupled path rises above the boundary/);

  // Mapped at the uncoupled run's own condition at that instant, its point is inside.
  const own = await mapAt('uncoupled');
  const point = own.drawn.instant.find((m) => m.model === 'uncoupled');
  assert.ok(point.phi1 < point.boundary_phi1, 'the uncoupled inlet at its own condition is inside the boundary');
  await mapAt('initial');
  assert.deepEqual(session.errors, []);
});

test('+0.2 phi1 at 15 s: both paths cross, each at its own unstart', async () => {
  await modifiedCriticalEngine(0.2);
  const { runs } = await result();
  const initial = await shownMap();
  for (const run of runs) {
    assert.ok(aboveBoundary(run, initial.map).length > 0, `${run.model} crosses the initial-condition boundary`);
    const unstart = run.events.find((e) => e.kind === 'unstart').t_s;
    const k = run.columns.t_s.findIndex((t) => t >= unstart);
    await moveInstantTo(k);
    const own = await mapAt(run.model);
    const mark = own.drawn.instant.find((m) => m.model === run.model);
    assert.ok(mark.phi1 > mark.boundary_phi1, `${run.model}: above its own boundary at its unstart`);
  }
  await mapAt('initial');
  assert.deepEqual(session.errors, []);
});

/** The command line's (phi2, phi1) map at where the page's phi2 map is (`at`, its query's axes). */
function cliPhi2Map(at, query) {
  return JSON.parse(cli(['map', '--x-axis', 'phi2', '--mach', String(at.mach), '--altitude-m', String(at.altitude_m),
    '--alpha-at-deg', String(at.alpha_deg), '--phi2-axis', query.phi2_axis.join(':'), '--phi1', query.phi1.join(':')]));
}

/** The phi2 map's x axis and boundary are phi2; otherwise it compares as the alpha map does. */
function assertSamePhi2Map(mine, theirs, what) {
  assert.equal(mine.x_axis, 'phi2');
  assert.equal(mine.alpha_deg, theirs.alpha_deg, `${what}: the intake alpha`);
  const asAlpha = (m) => ({ ...m, alpha_deg: m.phi2, boundary: { alpha_deg: m.boundary.phi2, phi1_unstart: m.boundary.phi1_unstart } });
  assertSameMap(asAlpha(mine), asAlpha(theirs), what);
}

test('the phi2 plane: acceleration-protected at the initial condition is the command line\'s phi2 map, paths (phi2, phi1)', async () => {
  await selectPreset(session.page, 'acceleration-protected');
  await session.page.selectOption('#operability-plane', 'phi2');
  const shown = await shownMap();
  const { trim, runs } = await result();
  assert.equal(shown.drawn.plane, 'phi2');
  // At the initial condition the map is at the trim's intake alpha.
  assert.equal(shown.at.alpha_deg, trim.alpha_deg);
  assert.deepEqual(shown.query.phi2_axis, [0, 1, 41], 'the runs burn little phi2: the axis is 0 to 1');
  assertSamePhi2Map(shown.map, cliPhi2Map(shown.at, shown.query), 'acceleration-protected');
  assert.deepEqual(shown.drawn.trim, { x: trim.phi2, phi1: trim.phi1 }, 'trim point at the trim phi2 and phi1');
  for (const [i, path] of shown.drawn.paths.entries()) {
    assert.deepEqual(path.x, runs[i].columns.phi2_effective, `${path.model} path phi2`);
    assert.deepEqual(path.phi1, runs[i].columns.phi1_effective, `${path.model} path phi1`);
  }
  // The regulator moves fuel to stage 2 during the run: the paths leave phi2 = 0.
  assert.ok(shown.drawn.paths.every((p) => Math.max(...p.x) > 0.01), 'stage-2 fuel along the paths');
  assert.equal(await session.page.textContent('#operability-boundary-table th'), 'φ2 (–)');
  assert.match(await session.page.textContent('#operability-condition'), /the intake's α = 2\.32°/);
  assert.match(await session.page.textContent('#operability-summary'), /at the trim stage-2 fuel \(φ2 = 0\)/);
  assert.match(await session.page.getAttribute('#operability-canvas', 'aria-label'), /over stage-2 fuel and stage-1 fuel/);
  await session.page.selectOption('#operability-plane', 'alpha');
  assert.equal((await shownMap()).drawn.plane, 'alpha');
  assert.deepEqual(session.errors, []);
});

test('the phi2 plane: acceleration mapped at the coupled run\'s unstart, the coupled path crosses the boundary', async () => {
  await selectPreset(session.page, 'acceleration');
  const { runs } = await result();
  const [coupled] = runs;
  const unstart = coupled.events.find((e) => e.kind === 'unstart').t_s;
  const k = coupled.columns.t_s.findIndex((t) => t >= unstart);
  await moveInstantTo(k);
  await session.page.selectOption('#operability-plane', 'phi2');
  const shown = await mapAt('coupled');
  assert.equal(shown.at.alpha_deg, coupled.columns.intake_alpha_deg[k], 'at the intake alpha of the instant');
  assertSamePhi2Map(shown.map, cliPhi2Map(shown.at, shown.query), 'acceleration at the coupled unstart');
  const path = shown.drawn.paths.find((p) => p.model === 'coupled');
  assert.ok(path.firstAbove, 'the coupled path rises above the boundary');
  assert.ok(Math.abs(path.firstAbove.t_s - unstart) <= 0.1 + 1e-9, `crossing at ${path.firstAbove.t_s} s, unstart at ${unstart} s`);
  const mark = shown.drawn.instant.find((m) => m.model === 'coupled');
  assert.equal(mark.x, coupled.columns.phi2_effective[k]);
  assert.ok(mark.phi1 > mark.boundary_phi1, `${mark.phi1} vs ${mark.boundary_phi1}`);
  assert.match(await session.page.textContent('#operability-summary'), /coupled path rises above the boundary at t = [\d.]+ s \(φ2 0/);
  await session.page.selectOption('#operability-plane', 'alpha');
  await mapAt('initial');
  assert.deepEqual(session.errors, []);
});

test('the map is recomputed when the initial condition changes, not on other edits', async () => {
  await selectPreset(session.page, 'elevator-disturbance');
  const first = await shownMap();
  // Maps computed by the core (with a simulation, or on the panel's request) and the panel's requests.
  const sent = async () => session.page.evaluate(() => [window.aeroprop.operability().computations, window.aeroprop.requestsSent().operability ?? 0]);
  const before = await sent();
  await afterResult(session.page, () => session.page.fill('#f-elevator-disturbances-0-delta-deg', '0.3'));
  await afterResult(session.page, () => session.page.fill('#f-duration', '25'));
  let shown = await shownMap();
  assert.deepEqual(await sent(), before, 'no map computed or asked for edits that keep the condition');
  assert.equal(shown.computations, first.computations);
  assert.deepEqual(shown.map.boundary, first.map.boundary);
  // Moving the cursor only moves the marks.
  await moveInstantTo(100);
  shown = await shownMap();
  assert.deepEqual(await sent(), before);
  assert.equal(shown.drawn.instant[0].sample, 100);
  // So does the cursor over any time plot: half-way across the drag plot is half-way through.
  await session.page.locator('[data-chart="drag"] .u-over').hover();
  await session.page.waitForFunction(() => window.aeroprop.operability().drawn.instant[0].sample !== 100);
  shown = await shownMap();
  assert.ok(Math.abs(shown.drawn.instant[0].t_s - 12.5) < 0.5, `instant at ${shown.drawn.instant[0].t_s} s`);
  assert.deepEqual(await sent(), before);

  await afterResult(session.page, () => session.page.fill('#f-altitude', '23000'));
  shown = await shownMap();
  assert.equal(shown.at.altitude_m, 23000);
  assert.ok((await sent())[0] > before[0], 'the new condition\'s map computed');
  assertSameMap(shown.map, cliMap(shown.at), 'after the altitude edit');
});

test('the map is drawn in the scenario\'s air: a density factor reaches the query and the core\'s map', async () => {
  await selectPreset(session.page, 'critical-engine');
  const before = await shownMap();
  await session.page.click('#atmosphere-param-fields >> xpath=.. >> summary');
  await afterResult(session.page, () => session.page.fill('#f-atmosphere-params-density-scale', '1.2'));
  const shown = await shownMap();
  assert.deepEqual(shown.query.atmosphere_params, { density_scale: 1.2, temperature_offset_k: 0 });
  const { at } = shown;
  const cliAnswer = JSON.parse(cli(['map', '--mach', String(at.mach), '--altitude-m', String(at.altitude_m), '--phi2', String(at.phi2),
    '--atmosphere-params', JSON.stringify({ density_scale: 1.2 })]));
  assertSameMap(shown.map, cliAnswer, 'density factor 1.2');
  // Denser air, a shorter shock train: the boundary moves up.
  const k = shown.map.boundary.phi1_unstart.findIndex((b, i) => b !== null && before.map.boundary.phi1_unstart[i] !== null);
  assert.ok(shown.map.boundary.phi1_unstart[k] > before.map.boundary.phi1_unstart[k], 'the boundary rises in denser air');
  assert.deepEqual(session.errors, []);
});

test('the map\'s time in the page', async (t) => {
  await selectPreset(session.page, 'elevator-disturbance');
  // Several new conditions, so that each is a fresh map in the worker.
  for (const mach of ['5.01', '5.02', '5.03', '5.04', '5.05']) {
    await afterResult(session.page, () => session.page.fill('#f-mach', mach));
    await shownMap();
  }
  const { timingsMs } = await shownMap();
  const recent = timingsMs.slice(-5).sort((a, b) => a - b);
  t.diagnostic(`operabilityMap in the worker: median ${recent[2].toFixed(1)} ms of ${recent.map((v) => v.toFixed(1)).join(', ')}`);
  assert.ok(recent[2] < 1000);
});

test('at Mach 4 part of the alpha axis is outside the inlet table: the panel says so', async () => {
  await selectPreset(session.page, 'critical-engine');
  // At Mach 4 the preset's phi1 0.56 cannot be trimmed started: the page says so, and keeps the
  // last good result (and its map) rather than hanging.
  const generation = await session.page.evaluate(() => window.aeroprop.generation);
  await session.page.fill('#f-mach', '4');
  await session.page.waitForFunction(() => /Not simulated/.test(document.querySelector('#status').textContent));
  assert.match(await session.page.textContent('#status'), /engine unstarts at this operating point \(phi1 = 0\.56.*Mach 4\.000/);
  assert.equal(await session.page.evaluate(() => window.aeroprop.generation), generation);
  assert.equal((await shownMap()).state, 'shown');
  // With less fuel it trims, and the map at Mach 4 is drawn with its note.
  await afterResult(session.page, () => session.page.fill('#f-phi1', '0.2'));
  const shown = await shownMap();
  assert.equal(shown.state, 'shown');
  assert.equal(shown.at.mach, 4);
  assert.equal(shown.map.in_table, false);
  assert.match(shown.note, /outside the inlet table/);
  // The note speaks of failed cells exactly when the core reports some.
  if (shown.map.failed_cells > 0) assert.match(shown.note, /could not be evaluated/);
  else assert.doesNotMatch(shown.note, /could not be evaluated/);
  assertSameMap(shown.map, cliMap(shown.at), 'Mach 4');
  assert.deepEqual(session.errors, []);
});

test('with the Parker fit the panel says it has no map', async () => {
  await selectPreset(session.page, 'fuel-step');
  await afterResult(session.page, () => session.page.selectOption('#f-engine', 'parker-fit'));
  const shown = await shownMap();
  assert.equal(shown.state, 'message');
  assert.match(await session.page.textContent('#operability-message'), /Parker thrust fit has no inlet or duct/);
  assert.equal(await session.page.locator('#operability-figure').isVisible(), false);
  await afterResult(session.page, () => session.page.selectOption('#f-engine', 'one-d'));
  assert.equal((await shownMap()).state, 'shown');
  assert.ok(await session.page.locator('#operability-figure').isVisible());
  assert.deepEqual(session.errors, []);
});

test('in a narrow window the map fits', async () => {
  const narrow = await session.open(undefined, { width: 390, height: 850 });
  await narrow.page.waitForFunction(() => window.aeroprop.operability().state === 'shown');
  await narrow.page.waitForTimeout(300);
  const layout = await narrow.page.evaluate(() => ({
    right: document.querySelector('#operability-canvas').getBoundingClientRect().right,
    width: window.innerWidth,
    scroll: document.documentElement.scrollWidth,
  }));
  assert.ok(layout.right <= layout.width, `the map reaches ${layout.right} px in ${layout.width}`);
  assert.ok(layout.scroll <= layout.width);
  assert.deepEqual(narrow.errors, []);
  await narrow.page.close();
});

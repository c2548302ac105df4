// The flight corridor panel: closed by default and computing nothing until opened; opened, it
// draws the default corridor, whose cells equal `aeroprop corridor` at the same query (the
// page's wasm computes the same doubles: trimmable, reason and margin of every cell to 1e-12
// relative, and every boundary); each run's trajectory on its plane is the run's own columns
// (Mach, and q = rho V^2 / 2 from the altitude and speed, checked against the command line's
// corridor at the sample's altitude); the instant follows the shared
// cursor; the keyboard reads a cell; the CSV is the command line's; no axe violation on the
// open panel; no console error.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { afterResult, selectPreset, usePage } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const require = createRequire(import.meta.url);
const AXE = readFileSync(require.resolve('axe-core/axe.min.js'), 'utf8');

const session = usePage();

const corridor = () => session.page.evaluate(() => window.aeroprop.corridor());

/** Opens the panel and waits for its corridor and the result's trajectories to be drawn. */
async function openedCorridor() {
  await session.page.evaluate(() => {
    document.querySelector('#corridor-details').open = true;
  });
  await session.page.waitForFunction(() => {
    const c = window.aeroprop.corridor();
    return c.state === 'message' || (c.state === 'shown' && c.drawn?.generation === window.aeroprop.generation);
  }, undefined, { timeout: 180_000 });
  return corridor();
}

/** The command line's corridor at the page's query (its engine and atmosphere, as flags). */
function cliCorridor(query, format = 'json') {
  const args = ['corridor', '--format', format];
  if (query.engine) args.push('--engine', query.engine);
  if (query.engine_params) args.push('--engine-params', JSON.stringify(query.engine_params));
  if (query.atmosphere) args.push('--atmosphere', query.atmosphere);
  if (query.atmosphere_params) args.push('--atmosphere-params', JSON.stringify(query.atmosphere_params));
  const out = cli(args);
  return format === 'json' ? JSON.parse(out) : out;
}

const relClose = (a, b, rel = 1e-12) => a === b || Math.abs(a - b) <= rel * Math.max(Math.abs(a), Math.abs(b));

test('closed by default, the panel computes nothing', async () => {
  const c = await corridor();
  assert.equal(c.open, false);
  assert.equal(c.computations, 0);
  assert.equal(c.report, null);
});

test('opened, it draws the default corridor, equal to aeroprop corridor cell by cell', async () => {
  const c = await openedCorridor();
  assert.equal(c.state, 'shown', c.message ?? '');
  assert.equal(c.computations, 1);
  const theirs = cliCorridor(c.query);
  const mine = c.report;
  assert.deepEqual(mine.mach, theirs.mach);
  assert.deepEqual(mine.q_pa, theirs.q_pa);
  assert.equal(mine.height_axis, 'q_pa');
  assert.equal(mine.trimmable_cells, theirs.trimmable_cells);
  assert.equal(mine.cells.length, 9);
  assert.equal(mine.cells[0].length, 13);
  theirs.cells.forEach((row, i) => row.forEach((cell, j) => {
    const m = mine.cells[i][j];
    const at = `cell [${i}][${j}] (Mach ${cell.mach}, q ${cell.q_pa})`;
    assert.equal(m.trimmable, cell.trimmable, `${at}: trimmable`);
    assert.equal(m.reason ?? null, cell.reason ?? null, `${at}: reason`);
    assert.ok(cell.margin === null ? m.margin === null : relClose(m.margin, cell.margin), `${at}: margin ${m.margin} vs ${cell.margin}`);
    assert.equal(m.margin_limit ?? null, cell.margin_limit ?? null, `${at}: margin limit`);
    for (const field of ['altitude_m', 'phi1', 'alpha_deg', 'delta_e_deg', 'tt4_k', 'max_accel_m_s2']) {
      const [a, b] = [m[field], cell[field]];
      assert.ok(b === null ? a === null : relClose(a, b), `${at}: ${field} ${a} vs ${b}`);
    }
  }));
  assert.equal(mine.boundaries.length, theirs.boundaries.length);
  mine.boundaries.forEach((b, k) => {
    assert.deepEqual([b.from, b.to, b.along, b.reason], [theirs.boundaries[k].from, theirs.boundaries[k].to, theirs.boundaries[k].along, theirs.boundaries[k].reason]);
    assert.ok(relClose(b.mach, theirs.boundaries[k].mach) && relClose(b.q_pa, theirs.boundaries[k].q_pa), `boundary ${k}`);
  });
  // Drawn: a segment per boundary, lines of constant altitude, the summary and legend in words.
  assert.equal(c.drawn.segments.length, theirs.boundaries.length);
  assert.ok(c.drawn.iso.length >= 2, `iso-lines: ${c.drawn.iso}`);
  assert.match(c.summary, new RegExp(`${theirs.trimmable_cells} of 117 cells trim`));
  const legend = await session.page.locator('#corridor-legend').innerText();
  for (const words of ['unstarted', 'inlet table', 'insufficient thrust', 'constant altitude', 'coupled trajectory', 'uncoupled trajectory']) {
    assert.ok(legend.includes(words), `legend says "${words}": ${legend}`);
  }
  assert.match(c.status, /Computed in a worker in \d/);
});

test("each run's trajectory is its columns: Mach, and q from its altitude and speed", async () => {
  const c = await corridor();
  const result = await session.page.evaluate(() => window.aeroprop.result());
  assert.equal(c.paths.length, result.runs.length);
  c.paths.forEach((path, k) => {
    const cols = result.runs[k].columns;
    assert.equal(path.model, result.runs[k].model);
    assert.deepEqual(path.t_s, cols.t_s);
    assert.deepEqual(path.mach, cols.mach);
    assert.deepEqual(path.altitude_m, cols.altitude_m);
    // q = rho V^2 / 2 = (rho a^2 / 2) M^2, with rho a^2 / 2 at the sample's altitude from the
    // command line's corridor on an altitude axis there (its cell's q / M^2).
    for (const i of [0, cols.t_s.length - 1]) {
      const h = cols.altitude_m[i];
      const there = JSON.parse(cli(['corridor', '--altitude-m', `${h}:${h + 1}:2`, '--mach', '4:7:2', '--jobs', '1']));
      const cell = there.cells[0][0];
      const expected = (cell.q_pa / cell.mach ** 2) * cols.mach[i] ** 2;
      assert.ok(relClose(path.q_pa[i], expected, 1e-9), `${path.model} q at sample ${i}: ${path.q_pa[i]} vs ${expected}`);
    }
  });
  const drawn = c.drawn.trajectories;
  assert.deepEqual(drawn.map((t) => t.model), result.runs.map((r) => r.model));
  drawn.forEach((t, k) => {
    assert.equal(t.points, result.runs[k].columns.t_s.length);
    assert.ok(relClose(t.first[0], result.runs[k].columns.mach[0]) && relClose(t.first[1], c.paths[k].q_pa[0] / 1000));
  });
});

test('the instant follows the shared cursor', async () => {
  const before = (await corridor()).drawn.instant;
  const target = Math.floor(before[0].sample / 2) + 17;
  await session.page.evaluate((sample) => {
    const slider = document.querySelector('#instant');
    slider.value = String(sample);
    slider.dispatchEvent(new Event('input', { bubbles: true }));
  }, target);
  await session.page.waitForFunction((s) => window.aeroprop.corridor().drawn.instant[0]?.sample === Math.min(s, window.aeroprop.instant), target, { timeout: 10_000 });
  const c = await corridor();
  const inst = await session.page.evaluate(() => window.aeroprop.instant);
  const result = await session.page.evaluate(() => window.aeroprop.result());
  c.drawn.instant.forEach((mark, k) => {
    const i = Math.min(inst, result.runs[k].columns.t_s.length - 1);
    assert.equal(mark.sample, i);
    assert.equal(mark.x, result.runs[k].columns.mach[i]);
    assert.ok(relClose(mark.y, c.paths[k].q_pa[i] / 1000));
  });
});

/** The readout's Mach and q (kPa). */
function readCell(text) {
  const found = text.match(/^Mach ([\d.]+), q ([\d.]+) kPa, altitude [\d.]+ km: /);
  assert.ok(found, text);
  return [Number(found[1]), Number(found[2])];
}

test('the keyboard reads a cell, the pointer too', async () => {
  await session.page.focus('#corridor-canvas');
  await session.page.keyboard.press('ArrowRight');
  await session.page.keyboard.press('ArrowUp');
  let c = await corridor();
  const cell = c.report.cells[1][1];
  assert.deepEqual(readCell(c.readout), [cell.mach, cell.q_pa / 1000]);
  assert.match(c.readout, cell.trimmable ? /: trimmable;/ : /not trimmable/);
  assert.match(c.readout, /margin .*Tt4 .*(largest acceleration|no φ1)/);
  const box = c.drawn.geometry.box;
  const canvas = await session.page.locator('#corridor-canvas').boundingBox();
  await session.page.mouse.move(canvas.x + box.left + box.width - 3, canvas.y + box.top + 3);
  c = await corridor();
  const top = c.report.cells[8][12];
  assert.deepEqual(readCell(c.readout), [top.mach, top.q_pa / 1000]);
});

test("the CSV download is the command line's", async () => {
  const c = await corridor();
  const [download] = await Promise.all([
    session.page.waitForEvent('download'),
    session.page.click('#corridor-export-csv'),
  ]);
  const text = readFileSync(await download.path(), 'utf8');
  assert.equal(text.trimEnd(), cliCorridor(c.query, 'csv').trimEnd());
  assert.equal(download.suggestedFilename(), 'aeroprop-corridor.csv');
});

/** Waits for the panel to show the result shown with a corridor computed `computations` times. */
async function settled(computations) {
  await session.page.waitForFunction((n) => {
    const c = window.aeroprop.corridor();
    return c.state === 'shown' && c.computations === n && c.drawn?.generation === window.aeroprop.generation;
  }, computations, { timeout: 180_000 });
  return corridor();
}

test('the trajectories follow each run; the corridor is computed again only for another engine or atmosphere', async () => {
  await selectPreset(session.page, 'controller-check');
  let c = await settled(1);
  const result = await session.page.evaluate(() => window.aeroprop.result());
  assert.deepEqual(c.paths[0].mach, result.runs[0].columns.mach, 'the new run\'s trajectory');
  await afterResult(session.page, () => session.page.evaluate(() => {
    const input = document.querySelector('[data-path="engine_params.combustion_efficiency"]');
    input.value = '0.85';
    input.dispatchEvent(new Event('input', { bubbles: true }));
    input.dispatchEvent(new Event('change', { bubbles: true }));
  }));
  c = await settled(2);
  assert.equal(c.query.engine_params.combustion_efficiency, 0.85);
  const theirs = cliCorridor(c.query);
  assert.equal(c.report.trimmable_cells, theirs.trimmable_cells);
  theirs.cells.flat().forEach((cell, k) => {
    const m = c.report.cells.flat()[k];
    assert.equal(m.trimmable, cell.trimmable);
    assert.ok(cell.margin === null ? m.margin === null : relClose(m.margin, cell.margin), `cell ${k}: margin ${m.margin} vs ${cell.margin}`);
  });
});

test('axe finds no violation on the open panel', async () => {
  await session.page.addScriptTag({ content: AXE });
  const violations = await session.page.evaluate(async () => {
    const result = await window.axe.run('#corridor', { resultTypes: ['violations'] });
    return result.violations.map((v) => ({ id: v.id, nodes: v.nodes.slice(0, 5).map((n) => n.target.join(' ')) }));
  });
  assert.deepEqual(violations, []);
});

test('no console error', () => {
  assert.deepEqual(session.errors, []);
});

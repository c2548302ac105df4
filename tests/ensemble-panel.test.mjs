// The ensemble panel end to end: a small sweep gives the command line's records and
// aggregates bit for bit (the CLI as the independent reference) and draws its plots; the same
// records with 1 and 2 workers; Cancel stops the runs and leaves a panel that runs again, and
// so does a worker's trap; a bad spec is refused naming its field; the spec travels in a share
// link; a run opens in the main view; the CSV export is `aeroprop ensemble --format csv` byte
// for byte.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { deflateRawSync, inflateRawSync } from 'node:zlib';
import { applyEnsembleSpec, BASE_URL, runEnsemble, usePage, waitForIdleResult } from './support/page.mjs';
import { cli } from './support/scenario.mjs';

const session = usePage();

const SWEEP = {
  version: 1, base: { preset: 'elevator-disturbance' },
  sweep: [{ path: 'elevator_disturbances[0].delta_deg', from: -2, to: 2, steps: 5 }],
};
const MONTE_CARLO = {
  version: 1, base: { preset: 'critical-engine' },
  monte_carlo: {
    runs: 6, seed: 7, dispersions: [
      { path: 'initial.phi1', normal: { mean: 0.56, sd: 0.01 } },
      { path: 'vehicle_params.moment_scale', uniform: { low: 0.9, high: 1.1 } }],
  },
};

const panel = (page) => page.evaluate(() => window.aeroprop.ensemble());

async function setWorkers(page, n) {
  await page.fill('#ens-workers', String(n));
}

/** The page's address once its fragment's ensemble part (e=1.<deflate-raw base64url>) is `specText`. */
async function linkCarrying(page, specText) {
  for (;;) {
    const part = new URL(page.url()).hash.split('&').find((p) => p.startsWith('e=1.'));
    if (part && inflateRawSync(Buffer.from(part.slice(4), 'base64url')).toString('utf8') === specText) return page.url();
    await page.waitForTimeout(50);
  }
}

const cliEnsemble = (spec, format = 'json') => cli(['ensemble', '{scenario}', '--format', format], JSON.stringify(spec));

test('untouched, the form sweeps a field the base has, around its value; a picked field gets a range around its own', async () => {
  const { page } = session;
  await waitForIdleResult(page, 0);
  // The page opens on a preset without elevator disturbances: the form does not offer one.
  const main = JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText));
  let spec = JSON.parse((await panel(page)).specText);
  const [axis] = spec.sweep;
  const expected = main.elevator_disturbances.length ? 'elevator_disturbances[0].delta_deg'
    : main.fuel_steps.length ? 'fuel_steps[0].delta_phi' : 'initial.phi1';
  assert.equal(axis.path, expected);
  // Around the base's value: 10 % either side.
  const value = expected === 'initial.phi1' ? main.initial.phi1
    : expected.startsWith('fuel') ? main.fuel_steps[0].delta_phi : main.elevator_disturbances[0].delta_deg;
  assert.ok(Math.abs(axis.from - 0.9 * value) < 1e-6 * Math.abs(value) && Math.abs(axis.to - 1.1 * value) < 1e-6 * Math.abs(value),
    `${axis.from}..${axis.to} about ${value}`);
  const done = await runEnsemble(page);
  assert.equal(done.state, 'done', done.message ?? '');
  // Picking the initial Mach sweeps 10 % about the scenario's, within the inlet table.
  await page.selectOption('#ens-axes select', 'initial.mach');
  spec = JSON.parse((await panel(page)).specText);
  const mach = main.initial.mach;
  assert.deepEqual([spec.sweep[0].from, spec.sweep[0].to], [Math.max(4, Number((0.9 * mach).toPrecision(6))), Math.min(7, Number((1.1 * mach).toPrecision(6)))]);
  assert.deepEqual(session.errors, []);
});

test('a small sweep: the records and aggregates are the CLI\'s bit for bit, and every plot is drawn', async () => {
  const { page, errors } = session;
  assert.equal(await applyEnsembleSpec(page, SWEEP), null);
  const shown = await runEnsemble(page);
  assert.equal(shown.state, 'done', shown.message);
  const native = JSON.parse(cliEnsemble(SWEEP));
  // deepStrictEqual compares numbers with Object.is: the same doubles, -0 not 0.
  assert.deepStrictEqual(shown.records, native.runs);
  assert.deepStrictEqual(shown.aggregates, native.aggregates);
  // Fan charts: four, both models, 5 percentiles each; nothing drawn is NaN.
  assert.deepEqual(Object.keys(shown.drawn.fans), ['margin', 'altitude_m', 'alpha_deg', 'delta_e_deg']);
  for (const [key, { labels, data }] of Object.entries(shown.drawn.fans)) {
    assert.equal(labels.length, 11, `${key}: t and 2 x 5 percentiles`);
    for (const column of data) assert.ok(column.every((v) => v === null || Number.isFinite(v)), `${key}: no NaN`);
  }
  // Zero-width at the start: every percentile is the runs' common initial value.
  const margin = shown.drawn.fans.margin.data;
  assert.ok(margin.slice(1, 6).every((p) => p[0] === margin[1][0]));
  assert.equal(shown.drawn.versus.order.length, 5, 'one point per sweep step');
  assert.deepEqual(shown.drawn.versus.data[0], [-2, -1, 0, 1, 2]);
  assert.ok(shown.drawn.cdf.data.length >= 2);
  const rows = await page.$$eval('#ens-aggregates tbody tr', (trs) => trs.map((tr) => tr.dataset.row));
  assert.ok(rows.includes('p_unstart') && rows.includes('min_margin'));
  assert.match(shown.status, /^5 runs in [\d.]+ s on \d workers?, \d+ runs\/s\.$/);
  const stats = await page.evaluate(() => window.__aeropropEnsembleStats);
  assert.deepEqual(Object.keys(stats).sort(), ['firstProgressMs', 'overheadMs', 'runMsSum', 'runs', 'wallMs', 'workers']);
  assert.equal(stats.runs, 5);
  assert.deepEqual(errors, []);
});

test('the CSV export is aeroprop ensemble --format csv, byte for byte', async () => {
  const { page } = session;
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#ens-export-csv')]);
  const text = readFileSync(await download.path(), 'utf8');
  assert.equal(text, cliEnsemble(SWEEP, 'csv'));
});

test('clicking a run opens its scenario in the main view', async () => {
  const { page } = session;
  const generation = await page.evaluate(() => window.aeroprop.generation);
  await page.evaluate(() => { document.querySelector('#ensemble #ens-runs-table').closest('details').open = true; });
  await page.click('#ens-runs-table tr[data-index="3"] button');
  await waitForIdleResult(page, generation);
  const scenario = JSON.parse(await page.evaluate(() => window.aeroprop.scenarioText));
  assert.equal(scenario.elevator_disturbances[0].delta_deg, 1, 'run 3 of -2, -1, 0, 1, 2');
  // The main view's run of that scenario has the outcome the ensemble reported for it.
  const opened = JSON.parse(cli(['ensemble', '{scenario}'], JSON.stringify({ ...SWEEP, base: scenario, sweep: [{ ...SWEEP.sweep[0], from: 1, to: 1, steps: 1 }] })));
  assert.deepStrictEqual(opened.runs[0].outcomes, (await panel(page)).records[3].outcomes);
});

test('a Monte Carlo gives the same records with 1 and 2 workers, and the CLI\'s', async () => {
  const { page } = session;
  assert.equal(await applyEnsembleSpec(page, MONTE_CARLO), null);
  await setWorkers(page, 1);
  const one = await runEnsemble(page);
  assert.equal(one.stats.workers, 1);
  await setWorkers(page, 2);
  const two = await runEnsemble(page);
  assert.equal(two.stats.workers, 2);
  assert.deepStrictEqual(two.records, one.records);
  const native = JSON.parse(cliEnsemble(MONTE_CARLO));
  assert.deepStrictEqual(two.records, native.runs);
  assert.deepStrictEqual(two.aggregates, native.aggregates);
  const inputs = await page.$$eval('#ens-correlations tbody tr', (trs) => trs.map((tr) => `${tr.dataset.model} ${tr.dataset.input}`));
  assert.deepEqual(inputs.sort(), ['coupled initial.phi1', 'coupled vehicle_params.moment_scale',
    'uncoupled initial.phi1', 'uncoupled vehicle_params.moment_scale']);
  assert.equal(two.drawn.versus.order.length, 6, 'the scatter has every run');
});

test('Cancel stops the runs, and the panel runs the next ensemble', async () => {
  const { page, errors } = session;
  const big = { ...MONTE_CARLO, monte_carlo: { ...MONTE_CARLO.monte_carlo, runs: 2000 } };
  assert.equal(await applyEnsembleSpec(page, big), null);
  const generation = (await panel(page)).generation;
  await page.click('#ens-run');
  await page.waitForFunction(() => (window.aeroprop.ensemble().progress?.done ?? 0) >= 1);
  await page.click('#ens-cancel');
  const cancelled = await panel(page);
  assert.equal(cancelled.state, 'cancelled');
  assert.equal(cancelled.workers, 0, 'the workers were terminated');
  assert.ok(cancelled.generation > generation);
  assert.ok(cancelled.progress.done < 2000);
  // No progress arrives after the cancel (the terminated workers' answers are gone).
  await page.waitForTimeout(400);
  assert.deepEqual((await panel(page)).progress, cancelled.progress);
  assert.equal(await applyEnsembleSpec(page, SWEEP), null);
  const again = await runEnsemble(page);
  assert.equal(again.state, 'done');
  assert.equal(again.records.length, 5);
  assert.deepEqual(errors, []);
});

test('a trap in an ensemble worker replaces it, and the next ensemble gives the CLI\'s records', async () => {
  const { page, errors } = session;
  const answer = await page.evaluate(() => window.aeroprop.ensembleTestTrap());
  assert.equal(answer.trapped, true);
  assert.match(answer.error, /^the simulation core trapped \(RuntimeError: unreachable/);
  assert.equal(await applyEnsembleSpec(page, SWEEP), null);
  const again = await runEnsemble(page);
  assert.equal(again.state, 'done', again.message ?? '');
  assert.deepStrictEqual(again.records, JSON.parse(cliEnsemble(SWEEP)).runs);
  assert.deepEqual(errors, []);
});

test('a bad spec is refused with a message naming the field, and nothing runs', async () => {
  const { page } = session;
  const bad = { ...SWEEP, sweep: [{ ...SWEEP.sweep[0], path: 'initial.nope' }] };
  assert.match(await applyEnsembleSpec(page, bad), /sweep\[0\]\.path/);
  assert.match(await applyEnsembleSpec(page, '{"version": 1, "base": '), /not JSON/);
  // From the form: 0 steps, refused at Run with the field marked.
  assert.equal(await applyEnsembleSpec(page, SWEEP), null);
  await page.fill('#ens-axes input[data-param="steps"]', '0');
  const refused = await runEnsemble(page);
  assert.equal(refused.state, 'error');
  assert.match(refused.message, /sweep\[0\]\.steps/);
  assert.equal(await page.getAttribute('#ens-axes input[data-param="steps"]', 'aria-invalid'), 'true');
  // One tab runs the whole ensemble, so the per-process work limit holds for it: 100 000 runs
  // over a base at the scenario's budget are refused at the run count, as the CLI refuses them.
  const base = { ...JSON.parse(cli(['preset', 'controller-check'])), duration_s: 20, dt_s: 1e-4, sample_s: 20 };
  const huge = {
    version: 1,
    base,
    monte_carlo: { runs: 100000, seed: 1, dispersions: [{ path: 'initial.phi1', normal: { mean: 0.3, sd: 0.01 } }] },
  };
  const applied = await applyEnsembleSpec(page, huge);
  const message = applied ?? (await runEnsemble(page)).message;
  assert.match(message, /monte_carlo\.runs/);
  assert.match(message, /--shard/);
});

test('the spec travels in the share link, is restored without running, and a broken one says so', async () => {
  const { page } = session;
  const spec = { ...SWEEP, sweep: [SWEEP.sweep[0], { path: 'initial.phi1', from: 0.3, to: 0.36, steps: 3 }] };
  assert.equal(await applyEnsembleSpec(page, spec), null);
  // The link carries this spec once its (debounced) update is done: read it back from the fragment.
  const link = await linkCarrying(page, JSON.stringify(spec));
  const { page: other, errors } = await session.open(link);
  await other.waitForFunction(() => window.aeroprop.ensemble()?.status.startsWith('Spec restored'));
  const restored = await panel(other);
  assert.deepEqual(JSON.parse(restored.specText), spec);
  assert.equal(restored.state, 'idle', 'not run on load');
  // The restored 2-D sweep runs and draws its map, with one cell per grid point.
  const ran = await runEnsemble(other);
  assert.equal(ran.drawn.map.cells.length, 15);
  assert.deepEqual(errors, []);
  await other.close();
  const { page: broken } = await session.open(`${BASE_URL}${new URL(link).hash.replace(/&e=1\.(.{8})/, '&e=1.$1!!')}`);
  await broken.waitForFunction(() => window.aeroprop.ensemble()?.message !== null);
  assert.match((await panel(broken)).message, /ensemble spec in this link could not be opened: the link is damaged/);
  await broken.close();
});

test('a seed passes through a link exactly: one the page cannot hold (above 2^53 - 1) is refused at monte_carlo.seed', async () => {
  const { page } = session;
  assert.equal(await applyEnsembleSpec(page, MONTE_CARLO), null);
  const text = JSON.stringify(MONTE_CARLO);
  const link = new URL(await linkCarrying(page, text));
  // The link with its ensemble part replaced by the spec with `seed` (as text: JSON.parse would
  // round it).
  const withSeed = (seed) => {
    const spec = text.replace('"seed":7', `"seed":${seed}`);
    const url = new URL(link);
    url.hash = url.hash.replace(/e=1\.[^&]*/, `e=1.${deflateRawSync(Buffer.from(spec)).toString('base64url')}`);
    return url.href;
  };
  // 2^53 + 1 (which JSON.parse reads as 2^53) and 2^64 - 1.
  for (const seed of ['9007199254740993', '18446744073709551615']) {
    const { page: other } = await session.open(withSeed(seed));
    await other.waitForFunction(() => window.aeroprop.ensemble()?.message !== null);
    const restored = await panel(other);
    assert.match(restored.message, /monte_carlo\.seed/, seed);
    assert.notEqual(restored.state, 'running');
    await other.close();
  }
  const { page: largest, errors } = await session.open(withSeed('9007199254740991'));
  await largest.waitForFunction(() => window.aeroprop.ensemble()?.status.startsWith('Spec restored'));
  assert.match((await panel(largest)).specText, /"seed":9007199254740991[,}]/);
  assert.deepEqual(errors, []);
  await largest.close();
});

test('in a 390 px window the panel and its results fit', async () => {
  const { page, errors } = await session.open(undefined, { width: 390, height: 850 });
  const twoD = { ...SWEEP, sweep: [{ ...SWEEP.sweep[0], steps: 3 }, { path: 'initial.phi1', from: 0.3, to: 0.36, steps: 2 }] };
  for (const spec of [twoD, MONTE_CARLO]) {
    assert.equal(await applyEnsembleSpec(page, spec), null);
    assert.equal((await runEnsemble(page)).state, 'done');
    await page.evaluate(() => { document.querySelector('#ens-runs-table').closest('details').open = true; });
    const layout = await page.evaluate(() => ({
      scrollWidth: document.documentElement.scrollWidth,
      innerWidth: window.innerWidth,
      widest: Math.max(...[...document.querySelectorAll('#ensemble canvas')].map((c) => c.getBoundingClientRect().right)),
    }));
    assert.ok(layout.scrollWidth <= layout.innerWidth, `page ${layout.scrollWidth} px in a ${layout.innerWidth} px window`);
    assert.ok(layout.widest <= layout.innerWidth, `a chart reaches ${layout.widest} px`);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

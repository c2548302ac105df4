// Ensemble benchmark: the 1000-run Monte Carlo of tests/bench/ensemble-spec.json (the
// critical-engine preset, both models, the pitching moment dispersed by 2 %: the spec of the
// native benchmark, crate/benches/ensemble.rs) through the page's ensemble panel in Debian's
// headless Chromium with 1 and 2 workers, against the native figures with 1 and 2 jobs. Prints one `name: value unit` line per figure:
// wall times, parallel efficiency (2 against 1), browser/native ratio at the same
// parallelism, the overhead outside the runs (spec, module instances, transfer, aggregation,
// bands, drawing: window.__aeropropEnsembleStats.overheadMs over the wall time), the first
// progress update after Run (pool warm, and cold: the workers made at Run) and Cancel's
// latency (click to the workers terminated and the panel idle).
//
//   AEROPROP_URL=http://127.0.0.1:8080/ node tests/bench/ensemble-bench.mjs
//
// Env: AEROPROP_URL (the served site), BENCH_NATIVE_ENSEMBLE_JSON (the native benchmark's
// figures, BENCH_ENSEMBLE_JSON of crate/benches/ensemble.rs; without it `aeroprop ensemble
// --jobs 1` and `--jobs 2` are timed here, AEROPROP_CLI default target/release/aeroprop),
// BENCH_ENSEMBLE_RUNS (the spec's 1000), BENCH_JSON (also write the figures there), CHROMIUM.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { applyEnsembleSpec, launch, openPage, runEnsemble } from '../support/page.mjs';

const BASE_URL = process.env.AEROPROP_URL ?? 'http://127.0.0.1:8080/';
const CLI = process.env.AEROPROP_CLI ?? 'target/release/aeroprop';
const SPEC = JSON.parse(readFileSync(new URL('./ensemble-spec.json', import.meta.url), 'utf8'));
const RUNS = Number(process.env.BENCH_ENSEMBLE_RUNS ?? SPEC.monte_carlo.runs);
const WARMUP_RUNS = 20;

const specFor = (runs) => ({ ...SPEC, monte_carlo: { ...SPEC.monte_carlo, runs } });

/** Applies `spec` in the panel's JSON box (checked by the core) with `workers` workers. */
async function applySpec(page, spec, workers) {
  await page.fill('#ens-workers', String(workers));
  const message = await applyEnsembleSpec(page, spec);
  if (message) throw new Error(message);
}

/** Runs the applied spec; the panel's stats. */
async function runOnce(page) {
  const shown = await runEnsemble(page, { timeout: 600_000 });
  if (shown.state !== 'done') throw new Error(`the ensemble ended ${shown.state}`);
  return page.evaluate(() => window.__aeropropEnsembleStats);
}

/** Click on Cancel to the panel cancelled (the pool terminates its workers in the handler). */
async function cancelLatency(page) {
  await page.click('#ens-run');
  await page.waitForFunction(() => (window.aeroprop.ensemble().progress?.done ?? 0) >= 4);
  return page.evaluate(() => {
    const started = performance.now();
    document.getElementById('ens-cancel').click();
    const e = window.aeroprop.ensemble();
    if (e.state !== 'cancelled' || e.workers !== 0) throw new Error('Cancel did not stop the workers at once');
    return performance.now() - started;
  });
}

/** The native wall time with `jobs` threads: the native benchmark's, or the CLI timed here. */
function nativeMs(jobs) {
  const figuresPath = process.env.BENCH_NATIVE_ENSEMBLE_JSON;
  if (figuresPath && existsSync(figuresPath) && RUNS === SPEC.monte_carlo.runs) {
    const wall = JSON.parse(readFileSync(figuresPath, 'utf8'))[`jobs_${jobs}_wall_s`];
    if (wall) return wall * 1000;
  }
  if (!existsSync(CLI)) return null;
  const file = join(mkdtempSync(join(tmpdir(), 'aeroprop-bench-')), 'spec.json');
  writeFileSync(file, JSON.stringify(specFor(RUNS)));
  const started = process.hrtime.bigint();
  execFileSync(CLI, ['ensemble', file, '--jobs', String(jobs)], { maxBuffer: 256 << 20 });
  return Number(process.hrtime.bigint() - started) / 1e6;
}

const browser = await launch();
const figures = { runs: RUNS, machine_cores: (await import('node:os')).cpus().length };
try {
  const { page } = await openPage(browser, BASE_URL);
  for (const workers of [1, 2]) {
    // A short ensemble first: the workers' modules loaded and compiled by the optimising tier.
    await applySpec(page, specFor(WARMUP_RUNS), workers);
    await runOnce(page);
    await applySpec(page, specFor(RUNS), workers);
    figures[`browser_${workers}`] = await runOnce(page);
  }
  figures.cancel_ms = await cancelLatency(page);
  // The pool is empty after Cancel: the next Run makes its workers (a cold start).
  await applySpec(page, specFor(WARMUP_RUNS), 2);
  figures.cold_first_progress_ms = (await runOnce(page)).firstProgressMs;
  figures.user_agent = await page.evaluate(() => navigator.userAgent);
} finally {
  await browser.close();
}
figures.native_1_ms = nativeMs(1);
figures.native_2_ms = nativeMs(2);

const [b1, b2] = [figures.browser_1, figures.browser_2];
figures.parallel_efficiency = b1.wallMs / (2 * b2.wallMs);
figures.overhead_fraction_1 = b1.overheadMs / b1.wallMs;
figures.overhead_fraction_2 = b2.overheadMs / b2.wallMs;
const s = (ms) => (ms / 1000).toFixed(2);
console.log(`ensemble ${RUNS} runs critical-engine browser 1 worker: ${s(b1.wallMs)} s`);
console.log(`ensemble ${RUNS} runs critical-engine browser 2 workers: ${s(b2.wallMs)} s`);
console.log(`ensemble browser parallel efficiency (2 vs 1): ${(100 * figures.parallel_efficiency).toFixed(0)} %`);
console.log(`ensemble browser overhead outside runs, 1 worker: ${(100 * figures.overhead_fraction_1).toFixed(1)} %`);
console.log(`ensemble browser overhead outside runs, 2 workers: ${(100 * figures.overhead_fraction_2).toFixed(1)} %`);
console.log(`ensemble first progress after Run (pool warm, 2 workers): ${b2.firstProgressMs.toFixed(0)} ms`);
console.log(`ensemble first progress after Run (pool cold, 2 workers): ${figures.cold_first_progress_ms.toFixed(0)} ms`);
console.log(`ensemble Cancel latency: ${figures.cancel_ms.toFixed(1)} ms`);
if (figures.native_1_ms) {
  figures.browser_native_ratio_1 = b1.wallMs / figures.native_1_ms;
  figures.browser_native_ratio_2 = b2.wallMs / figures.native_2_ms;
  figures.native_parallel_efficiency = figures.native_1_ms / (2 * figures.native_2_ms);
  console.log(`ensemble ${RUNS} runs critical-engine native 1 job: ${s(figures.native_1_ms)} s`);
  console.log(`ensemble ${RUNS} runs critical-engine native 2 jobs: ${s(figures.native_2_ms)} s`);
  console.log(`ensemble native parallel efficiency (2 vs 1): ${(100 * figures.native_parallel_efficiency).toFixed(0)} %`);
  console.log(`ensemble browser/native ratio, 1 worker: ${figures.browser_native_ratio_1.toFixed(2)}`);
  console.log(`ensemble browser/native ratio, 2 workers: ${figures.browser_native_ratio_2.toFixed(2)}`);
}
if (process.env.BENCH_JSON) writeFileSync(process.env.BENCH_JSON, JSON.stringify(figures, null, 2));

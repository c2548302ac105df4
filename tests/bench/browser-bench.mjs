// Browser benchmark: the page's own wasm module (www/pkg/aeroprop.js, as built by
// build.sh) in Debian's headless Chromium, timing `simulate(preset('fuel-step'))`: the
// 30 s fuel-step preset with both models, exactly what a re-plot of the page costs in the
// core; and the 45 s acceleration with and without the engine protection. The first runs warm the engine up and are discarded; the median of the rest is
// reported, one `name: value unit` line per figure. Then, on the page itself, the slider
// updates per second of each of the paper's presets (`sliderRates`). With BENCH_SITE_DIR, also
// the first visit of the built site (first-load.mjs): bytes transferred, the time of the first
// plots.
//
//   AEROPROP_URL=http://127.0.0.1:8080/ BENCH_SITE_DIR=dist node tests/bench/browser-bench.mjs
//
// Env: AEROPROP_URL (the served site, as for the end-to-end tests), BENCH_RUNS (measured
// runs, 15), BENCH_WARMUP (discarded runs, 5), BENCH_JSON (also write the figures there),
// BENCH_NATIVE_JSON (the native figures of tests/bench/native-summary.mjs: adds the
// wasm/native ratio), BENCH_SITE_DIR (the site ./build.sh site built), BENCH_LOADS (its cold
// loads, 5), CHROMIUM.
import { readFileSync, writeFileSync, existsSync } from 'node:fs';
import { chromium } from 'playwright-core';
import { measureFirstLoad, printFirstLoad } from './first-load.mjs';

const BASE_URL = process.env.AEROPROP_URL ?? 'http://127.0.0.1:8080/';
const RUNS = Number(process.env.BENCH_RUNS ?? 15);
const WARMUP = Number(process.env.BENCH_WARMUP ?? 5);

/**
 * Slider updates per second, for each of the paper's presets on the page itself: the slider
 * of the preset's main number (below) is moved one position every SLIDER_EVENT_MS by synthetic
 * input events, back and forth over SLIDER_SWING positions about its value, for SLIDER_DRAG_MS;
 * a plotted update is a result shown (the page's `generation`), counted over the drag.
 */
const SLIDERS = {
  'controller-check': 'f-controller-q-diag-2-slider',
  'fuel-step': 'f-fuel-steps-0-delta-phi-slider',
  'elevator-disturbance': 'f-elevator-disturbances-0-delta-deg-slider',
  'critical-engine': 'f-elevator-disturbances-0-delta-deg-slider',
};
const SLIDER_DRAG_MS = Number(process.env.BENCH_SLIDER_MS ?? 4000);
const SLIDER_EVENT_MS = 16;
const SLIDER_SWING = 10;

async function sliderRates(browser) {
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  await page.goto(BASE_URL);
  const idle = (g) => page.waitForFunction((n) => window.aeroprop?.generation > n && !window.aeroprop.busy, g, { timeout: 60_000 });
  await idle(0);
  const rates = {};
  for (const [preset, slider] of Object.entries(SLIDERS)) {
    const before = await page.evaluate(() => window.aeroprop.generation);
    await page.selectOption('#preset-picker', preset);
    await idle(before);
    rates[preset] = await page.evaluate(({ id, dragMs, eventMs, swing }) => new Promise((resolve) => {
      const input = document.getElementById(id);
      const start = Number(input.value);
      const first = window.aeroprop.generation;
      const started = performance.now();
      let step = 0;
      const timer = setInterval(() => {
        step += 1;
        // A triangle wave about the start: start, start + swing, start - swing, ...
        const phase = step % (4 * swing);
        const offset = phase < swing ? phase : phase < 3 * swing ? 2 * swing - phase : phase - 4 * swing;
        input.value = String(start + offset);
        input.dispatchEvent(new Event('input', { bubbles: true }));
        const elapsed = performance.now() - started;
        if (elapsed >= dragMs) {
          clearInterval(timer);
          resolve({ updates: window.aeroprop.generation - first, seconds: elapsed / 1000, events: step });
        }
      }, eventMs);
    }), { id: slider, dragMs: SLIDER_DRAG_MS, eventMs: SLIDER_EVENT_MS, swing: SLIDER_SWING });
    await page.waitForFunction(() => !window.aeroprop.busy, null, { timeout: 60_000 });
  }
  await page.close();
  return Object.fromEntries(Object.entries(rates).map(([preset, r]) => [preset, { ...r, per_s: r.updates / r.seconds, slider: SLIDERS[preset] }]));
}

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
let figures;
try {
  const page = await browser.newPage();
  // A blank page of the site's origin, so that the module and its .wasm load as the page's do,
  // without the page's own work competing for the core.
  const blank = new URL('bench-blank.html', BASE_URL).href;
  await page.route(blank, (route) =>
    route.fulfill({ contentType: 'text/html', body: '<!doctype html><title>aeroprop bench</title>' }));
  await page.goto(blank);
  figures = await page.evaluate(async ({ moduleUrl, runs, warmup }) => {
    const core = await import(moduleUrl);
    await core.default();
    const median = (xs) => {
      const s = [...xs].sort((a, b) => a - b);
      const m = s.length >> 1;
      return s.length % 2 ? s[m] : 0.5 * (s[m - 1] + s[m]);
    };
    /** Median simulate() and result() times of `name`, both models. */
    const time = (name) => {
      const text = core.preset(name).ok;
      const simulateMs = [];
      const resultMs = [];
      for (let i = 0; i < warmup + runs; i++) {
        const t0 = performance.now();
        const answer = core.simulate(text);
        const t1 = performance.now();
        if (answer.error) throw new Error(answer.error);
        const result = answer.ok.result();
        const t2 = performance.now();
        if (result.runs.length !== 2) throw new Error(`${name}: unexpected result shape`);
        answer.ok.free();
        if (i >= warmup) {
          simulateMs.push(t1 - t0);
          resultMs.push(t2 - t1);
        }
      }
      return { simulateMs, resultMs };
    };
    const fuelStep = time('fuel-step');
    // The engine protection's cost: the acceleration with and without it.
    const bare = time('acceleration');
    const protectedRun = time('acceleration-protected');
    return {
      runs,
      simulate_ms: median(fuelStep.simulateMs),
      simulate_min_ms: Math.min(...fuelStep.simulateMs),
      result_ms: median(fuelStep.resultMs),
      acceleration_ms: median(bare.simulateMs),
      acceleration_protected_ms: median(protectedRun.simulateMs),
      user_agent: navigator.userAgent,
    };
  }, { moduleUrl: new URL('www/pkg/aeroprop.js', BASE_URL).href, runs: RUNS, warmup: WARMUP });
  await page.close();
  figures.slider_updates_per_s = await sliderRates(browser);
  if (process.env.BENCH_SITE_DIR) {
    Object.assign(figures, await measureFirstLoad(browser, process.env.BENCH_SITE_DIR, Number(process.env.BENCH_LOADS ?? 5)));
  }
} finally {
  await browser.close();
}

const fmt = (ms) => (ms < 1 ? ms.toFixed(2) : ms.toFixed(1));
console.log(`browser fuel-step both models (median of ${figures.runs}): ${fmt(figures.simulate_ms)} ms`);
console.log(`browser result columns to JS (median of ${figures.runs}): ${fmt(figures.result_ms)} ms`);
console.log(`browser acceleration both models (median of ${figures.runs}): ${fmt(figures.acceleration_ms)} ms`);
console.log(`browser acceleration-protected both models (median of ${figures.runs}): ${fmt(figures.acceleration_protected_ms)} ms`);
for (const [preset, rate] of Object.entries(figures.slider_updates_per_s)) {
  console.log(`browser slider updates per second, ${preset} (${rate.slider}, ${rate.events} input events over ${rate.seconds.toFixed(1)} s): ${rate.per_s.toFixed(1)} /s`);
}
if (figures.first_load_bytes !== undefined) printFirstLoad(figures);
const nativePath = process.env.BENCH_NATIVE_JSON;
if (nativePath && existsSync(nativePath)) {
  const native = JSON.parse(readFileSync(nativePath, 'utf8'));
  const nativeMs = native['fuel-step both models']?.ms;
  if (nativeMs) {
    figures.wasm_native_ratio = figures.simulate_ms / nativeMs;
    console.log(`wasm/native ratio: ${figures.wasm_native_ratio.toFixed(2)}`);
  }
}
if (process.env.BENCH_JSON) writeFileSync(process.env.BENCH_JSON, JSON.stringify(figures, null, 2));

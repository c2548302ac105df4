// One `name: value unit` line per criterion benchmark of this run (the median of its samples),
// read from target/criterion/*/new/{benchmark,estimates}.json; used by `./build.sh bench`.
//
//   node tests/bench/native-summary.mjs [SINCE_EPOCH_S] [OUT_JSON]
//
// Only benchmarks written since SINCE_EPOCH_S are reported (old results of benchmarks that no
// longer exist stay in target/criterion). OUT_JSON gets {name: {ms, line}} for the browser
// harness, which divides by the native fuel-step figure for the wasm/native ratio.
import { existsSync, readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

const ROOT = join('target', 'criterion');
const since = Number(process.argv[2] ?? 0) * 1000;
const out = process.argv[3];

/** Shorter names for the figures the issue asks for by name. */
const NAMES = {
  'fuel-step preset, both models (30 s, dt 0.01 s)': 'fuel-step both models',
};

function format(ns) {
  if (ns >= 1e6) return [ns / 1e6, 'ms'];
  if (ns >= 1e3) return [ns / 1e3, 'µs'];
  return [ns, 'ns'];
}

const figures = {};
for (const dir of existsSync(ROOT) ? readdirSync(ROOT).sort() : []) {
  const estimates = join(ROOT, dir, 'new', 'estimates.json');
  const meta = join(ROOT, dir, 'new', 'benchmark.json');
  if (!existsSync(estimates) || !existsSync(meta) || statSync(estimates).mtimeMs < since) continue;
  const id = JSON.parse(readFileSync(meta, 'utf8')).full_id;
  const ns = JSON.parse(readFileSync(estimates, 'utf8')).median.point_estimate;
  const name = NAMES[id] ?? id;
  const [value, unit] = format(ns);
  const line = `native ${name}: ${value < 10 ? value.toFixed(2) : value.toFixed(1)} ${unit}`;
  figures[name] = { ms: ns / 1e6, line };
  console.log(line);
}
if (out) writeFileSync(out, JSON.stringify(figures, null, 2));

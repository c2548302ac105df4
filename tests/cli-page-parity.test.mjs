// One front door: every command's answer from the command line equals what the page's wasm
// module answers for the same request (the same keys, array lengths, strings and numbers).
//
// Both go through crate/src/api.rs; the CLI only parses flags and the binding only parses JSON.
// Numbers agree to rounding, not bit for bit: the wasm build and the native build use different
// implementations of exp, pow, sin... (Rust's libm port against the system's libm), which differ
// by an ulp here and there. A single evaluation is compared to 1e-9 relative; a run, in which
// those ulps grow over thousands of steps, to 1e-6 of each column's scale (as csv-export does).
// No browser is needed: the module is loaded into Node from www/pkg.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { CLI, cli, PRESETS } from './support/scenario.mjs';

const core = await import('../www/pkg/aeroprop.js');
core.initSync({ module: readFileSync(new URL('../www/pkg/aeroprop_bg.wasm', import.meta.url)) });

/** The command line's answer to a request on stdin. */
const cliStdin = (args, input) => execFileSync(CLI, args, { input, encoding: 'utf8' });

/** The wasm answer's value, or a failed assertion with its error. */
function ok(answer, what) {
  assert.ok(answer && !answer.error, `${what}: ${answer?.error}`);
  return answer.ok;
}

/** Typed arrays as plain arrays and NaN as null, as the CLI's JSON writes them. */
function plain(value) {
  if (ArrayBuffer.isView(value)) return Array.from(value, (v) => (Number.isNaN(v) ? null : v));
  if (typeof value === 'number') return Number.isNaN(value) ? null : value;
  if (Array.isArray(value)) return value.map(plain);
  if (value && typeof value === 'object') return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, plain(v)]));
  return value;
}

/** Deep equality with numbers to `tolerance(path, a, b)`. */
function assertSame(page, native, path, close) {
  if (typeof native === 'number' && typeof page === 'number') {
    assert.ok(close(path, page, native), `${path}: page ${page} vs CLI ${native}`);
    return;
  }
  if (Array.isArray(native)) {
    assert.ok(Array.isArray(page), `${path}: not an array on the page`);
    assert.equal(page.length, native.length, `${path}: length`);
    native.forEach((v, i) => assertSame(page[i], v, `${path}[${i}]`, close));
    return;
  }
  if (native && typeof native === 'object') {
    assert.ok(page && typeof page === 'object', `${path}: not an object on the page`);
    assert.deepEqual(Object.keys(page).sort(), Object.keys(native).sort(), `${path}: keys`);
    for (const key of Object.keys(native)) assertSame(page[key], native[key], `${path}.${key}`, close);
    return;
  }
  assert.equal(page, native, path);
}

const relative = (tol) => (_, a, b) => Math.abs(a - b) <= tol * Math.max(Math.abs(a), Math.abs(b), 1e-300);

function same(page, native, what, close = relative(1e-9)) {
  assertSame(plain(page), native, what, close);
}

test('trim and linearize: the CLI and the page answer the same', () => {
  const query = { mach: 5, altitude_m: 22000, phi1: 0.33 };
  const flags = ['--mach', '5', '--altitude-m', '22000', '--phi1', '0.33'];
  same(ok(core.trim(JSON.stringify(query)), 'trim'), JSON.parse(cli(['trim', ...flags])), 'trim');
  // The linearisation's entries are finite differences: compared to 1e-7 of each matrix's scale.
  const native = JSON.parse(cli(['linearize', ...flags]));
  const page = ok(core.linearize(JSON.stringify(query)), 'linearize');
  const scale = (name) => Math.max(...native[name].flat().map(Math.abs));
  same(page, native, 'linearize', (path, a, b) => {
    const matrix = /^linearize\.(A|B)\[/.exec(path)?.[1];
    if (matrix) return Math.abs(a - b) <= 1e-7 * scale(matrix);
    return relative(1e-7)(path, a, b) || Math.abs(a - b) <= 1e-9;
  });
});

test('lqr, engine, engine-duct and duct: the CLI and the page answer the same', () => {
  const lqr = { A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [[1, 0], [0, 1]], R: [[1]] };
  same(ok(core.lqr(JSON.stringify(lqr)), 'lqr'), JSON.parse(cliStdin(['lqr'], JSON.stringify(lqr))), 'lqr');

  const engine = { mach: 5, altitude_m: 22000, alpha_deg: 2, phi1: 0.4, phi2: 0.1 };
  const engineFlags = ['--mach', '5', '--altitude-m', '22000', '--alpha-deg', '2', '--phi1', '0.4', '--phi2', '0.1'];
  same(ok(core.engine(JSON.stringify(engine)), 'engine'), JSON.parse(cli(['engine', ...engineFlags])), 'engine');

  const entrance = { m2: 2.5, p2_Pa: 50000, Tt2_K: 1400, phi1: 0.4 };
  const entranceFlags = ['--m2', '2.5', '--p2-pa', '50000', '--tt2-k', '1400', '--phi1', '0.4'];
  same(ok(core.engineDuct(JSON.stringify(entrance)), 'engine-duct'), JSON.parse(cli(['engine-duct', ...entranceFlags])), 'engine-duct');

  const duct = { gamma: 1.4, inflow: { mach: 2, p_Pa: 50000, T_K: 600 }, x_m: [0, 0.5, 1], area_m2: [0.1, 0.15, 0.2], cf: 0.003 };
  same(ok(core.duct(JSON.stringify(duct)), 'duct'), JSON.parse(cliStdin(['duct'], JSON.stringify(duct))), 'duct');
});

test('map: the CLI and the page answer the same, engine parameters included', () => {
  const query = { mach: 5, altitude_m: 22000, phi2: 0.05, alpha_deg: [0, 4, 3], phi1: [0.2, 0.6, 5], engine_params: { combustion_efficiency: 0.85 } };
  const flags = ['--mach', '5', '--altitude-m', '22000', '--phi2', '0.05', '--alpha-deg', '0:4:3', '--phi1', '0.2:0.6:5',
    '--engine-params', JSON.stringify(query.engine_params)];
  same(ok(core.operabilityMap(JSON.stringify(query)), 'map'), JSON.parse(cli(['map', ...flags])), 'map', (path, a, b) => relative(1e-7)(path, a, b));
});

for (const name of PRESETS) {
  test(`${name}: the page's result has the CLI's shape and numbers (runs, trim, controller)`, () => {
    const text = cli(['preset', name]);
    const native = JSON.parse(cli(['run', '{scenario}', '--format', 'json'], text));
    const handle = ok(core.simulate(text), 'simulate');
    const page = plain(handle.result());
    const scales = native.runs.map((run) => Object.fromEntries(Object.entries(run.columns)
      .filter(([, v]) => typeof v[0] === 'number' || v[0] === null)
      .map(([k, v]) => [k, Math.max(1e-300, ...v.map((x) => Math.abs(x ?? 0)))])));
    same(page, native, name, (path, a, b) => {
      const column = /^[^.]+\.runs\[(\d+)\]\.columns\.([^[]+)\[/.exec(path);
      if (column) return Math.abs(a - b) <= 1e-6 * scales[Number(column[1])][column[2]];
      // A residual is rounding itself: both at rounding level is agreement.
      if (path.endsWith('residual')) return a < 1e-12 && b < 1e-12;
      return relative(1e-6)(path, a, b);
    });
    handle.free();
  });
}

test('the result columns are defined once: the core lists them with units, in the CLI\'s order', () => {
  const columns = ok(core.columns(), 'columns');
  const header = cli(['run', '{scenario}', '--format', 'csv'], cli(['preset', 'controller-check'])).split('\n')[0].split(',');
  // The CSV puts mode and model after margin; the list holds the numeric columns in order.
  assert.deepEqual(columns.map((c) => c.name), header.filter((h) => h !== 'mode' && h !== 'model'));
  for (const c of columns) assert.ok(c.unit && c.description, `${c.name}: unit and description`);
});

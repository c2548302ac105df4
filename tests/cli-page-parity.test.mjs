// One front door: every command's answer from the command line equals what the page's wasm
// module answers for the same request (the same keys, array lengths, strings and numbers).
//
// Both go through crate/src/api/; the CLI only parses flags and the binding only parses JSON.
// Numbers agree bit for bit: every exp, ln, pow, sin... of the core goes through
// crate/src/numerics/math.rs, the `libm` crate on both targets (std would call the system's libm
// natively and Rust's port in wasm, which differ by an ulp here and there, and over a run's
// thousands of steps by 1e-6 of a column's scale). So numbers are compared with Object.is (-0 is not 0), and a run's CSV from
// the wasm handle equals `aeroprop run --format csv` byte for byte.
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

/** Deep equality, numbers compared by `close(path, a, b)`. */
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

/** The same double: -0 is not 0 (the CSV writes them differently). */
const exact = (_, a, b) => Object.is(a, b);

function same(page, native, what, close = exact) {
  assertSame(plain(page), native, what, close);
}

/** Two texts byte for byte; a failure names the first line that differs (not a 1 MB diff). */
function sameText(page, native, what) {
  if (page === native) return;
  const [p, n] = [page.split('\n'), native.split('\n')];
  const at = Array.from({ length: Math.max(p.length, n.length) }, (_, k) => k).find((k) => p[k] !== n[k]);
  assert.fail(`${what}: line ${at + 1} differs (${p.length} lines on the page, ${n.length} from the CLI)\n` +
    `page: ${p[at]}\nCLI:  ${n[at]}`);
}

test('trim and linearize: the CLI and the page answer the same', () => {
  const query = { mach: 5, altitude_m: 22000, phi1: 0.33 };
  const flags = ['--mach', '5', '--altitude-m', '22000', '--phi1', '0.33'];
  same(ok(core.trim(JSON.stringify(query)), 'trim'), JSON.parse(cli(['trim', ...flags])), 'trim');
  // The finite differences too: the same differences of the same doubles.
  same(ok(core.linearize(JSON.stringify(query)), 'linearize'), JSON.parse(cli(['linearize', ...flags])), 'linearize');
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
  same(ok(core.operabilityMap(JSON.stringify(query)), 'map'), JSON.parse(cli(['map', ...flags])), 'map');
});

for (const name of PRESETS) {
  test(`${name}: the page's result and CSV are the CLI's, bit for bit (runs, trim, controller)`, () => {
    const text = cli(['preset', name]);
    const native = JSON.parse(cli(['run', '{scenario}', '--format', 'json'], text));
    const handle = ok(core.simulate(text), 'simulate');
    // The CLI prints the CSV with one final newline; the handle's text has none.
    const [pageCsv, cliCsv] = [`${handle.csv()}\n`, cli(['run', '{scenario}', '--format', 'csv'], text)];
    same(handle.result(), native, name);
    sameText(pageCsv, cliCsv, `${name} CSV`);
    handle.free();
  });
}

test('margins and linearize --design-model/--model: the CLI and the page answer the same', () => {
  for (const name of PRESETS) {
    const text = cli(['preset', name]);
    for (const design of ['airframe', 'with-engine']) {
      const scenario = JSON.stringify({ ...JSON.parse(text), controller: { ...JSON.parse(text).controller, design_model: design } });
      const native = JSON.parse(cli(['margins', '{scenario}'], scenario));
      same(ok(core.margins(scenario), 'margins'), native, `${name} ${design} margins`);
      const handle = ok(core.simulate(scenario), 'simulate');
      same(ok(handle.margins(), 'handle.margins'), native, `${name} ${design} handle.margins`);
      handle.free();
    }
  }
  const query = { mach: 5, altitude_m: 22000, phi1: 0.33 };
  const flags = ['--mach', '5', '--altitude-m', '22000', '--phi1', '0.33'];
  for (const [design, model] of [['airframe', 'coupled'], ['with-engine', 'uncoupled']]) {
    same(ok(core.linearize(JSON.stringify({ ...query, design_model: design, model })), 'linearize'),
      JSON.parse(cli(['linearize', ...flags, '--design-model', design, '--model', model])), `linearize ${design} ${model}`);
  }
});

test('the result columns are defined once: the core lists them with units, in the CLI\'s order', () => {
  const columns = ok(core.columns(), 'columns');
  const header = cli(['run', '{scenario}', '--format', 'csv'], cli(['preset', 'controller-check'])).split('\n')[0].split(',');
  // The CSV puts mode and model after margin and the other text columns (the protection's
  // limit, the margin's governing part) after their numbers; the list holds the numeric
  // columns in order.
  const text = ['model', ...ok(core.categoryColumns(), 'categoryColumns').map((c) => c.name)];
  assert.deepEqual(text, ['model', 'mode', 'protection', 'margin_limit']);
  assert.deepEqual(columns.map((c) => c.name), header.filter((h) => !text.includes(h)));
  for (const c of columns) assert.ok(c.unit && c.symbol && c.description, `${c.name}: unit, symbol and description`);
});

/** The command line's failure with `--error-format json`: its exit code and the parsed object. */
function cliError(args, input) {
  try {
    execFileSync(CLI, [...args, '--error-format', 'json'], { input, encoding: 'utf8', stdio: ['pipe', 'pipe', 'pipe'] });
  } catch (e) {
    return { status: e.status, answer: JSON.parse(e.stderr) };
  }
  assert.fail(`${args.join(' ')} succeeded`);
}

test('errors: the CLI (--error-format json) and the page answer the same {error, kind, field, reason}', () => {
  const preset = JSON.parse(cli(['preset', 'fuel-step']));
  const cases = [
    ['a Mach past the inlet table', { ...preset, initial: { ...preset.initial, mach: 7.5 } }, 'initial.mach'],
    ['a fuel step after the end', { ...preset, duration_s: 20 }, 'fuel_steps[1].t_s'],
    ['a fixed-fuel trim that unstarts the engine', { ...preset, initial: { ...preset.initial, phi1: 1.5 } }, 'initial.phi1'],
  ];
  for (const [what, scenario, field] of cases) {
    const text = JSON.stringify(scenario);
    const native = cliError(['run', '-'], text);
    assert.equal(native.status, 1, `${what}: exit code`);
    const page = core.simulate(text);
    assert.deepEqual(page, native.answer, what);
    assert.equal(native.answer.field, field, `${what}: the field`);
  }
  // A request that is not even JSON, and one the engine cannot answer.
  assert.deepEqual(core.lqr('{"A": [[1]]'), cliError(['lqr'], '{"A": [[1]]').answer, 'lqr: malformed JSON');
  const query = { mach: 5, altitude_m: 22000, alpha_deg: 2, phi1: 9, phi2: 0 };
  const flags = Object.entries(query).flatMap(([k, v]) => [`--${k.replaceAll('_', '-')}`, String(v)]);
  assert.deepEqual(core.engine(JSON.stringify(query)), cliError(['engine', ...flags]).answer, 'engine: phi1 out of range');
});

test('a usage error with --error-format json is an invalid-input object and exit code 2', () => {
  const { status, answer } = cliError(['trim', '--no-such-flag']);
  assert.equal(status, 2);
  assert.equal(answer.kind, 'invalid-input');
  assert.equal(answer.field, 'command line');
  assert.match(answer.reason, /--no-such-flag/);
});

test('ensemble: each run and the aggregates from the module are the CLI\'s, bit for bit', () => {
  const spec = JSON.stringify({
    version: 1, base: { preset: 'critical-engine' },
    monte_carlo: { runs: 4, seed: 5, dispersions: [{ path: 'initial.phi1', normal: { mean: 0.5, sd: 0.02 } }] },
  });
  const native = JSON.parse(cli(['ensemble', '{scenario}'], spec));
  const handle = ok(core.ensemblePrepare(spec), 'ensemblePrepare');
  assert.equal(handle.totalRuns(), 4);
  const runs = [0, 1, 2, 3].map((i) => ok(handle.run(i), `run ${i}`));
  assertSame(plain(runs), native.runs, 'runs', exact);
  assertSame(plain(ok(handle.aggregates(JSON.stringify(runs)), 'aggregates')), native.aggregates, 'aggregates', exact);
  assert.equal(handle.run(4).field, 'index');
  handle.free();
});

test('ensemble: the prepared Ensemble handle\'s chunks, CSV and run scenarios are the CLI\'s', () => {
  const spec = JSON.stringify({
    version: 1, base: { preset: 'critical-engine' },
    monte_carlo: {
      runs: 5, seed: 3, dispersions: [
        { path: 'initial.phi1', normal: { mean: 0.55, sd: 0.02 } },
        { path: 'engine_params.combustion_efficiency', log_normal: { median: 0.9, sigma: 0.02 } }],
    },
  });
  const native = JSON.parse(cli(['ensemble', '{scenario}'], spec));
  const handle = ok(core.ensemblePrepare(spec), 'ensemblePrepare');
  assert.equal(handle.totalRuns(), 5);
  // Chunks of any split give the same records, with or without traces.
  const first = ok(handle.runChunk(0, 2, true), 'runChunk 0..2');
  const rest = ok(handle.runChunk(2, 5, false), 'runChunk 2..5');
  assertSame(plain([...first.records, ...rest.records]), native.runs, 'chunked runs', exact);
  const { models, signals, points } = ok(handle.traceLayout(), 'traceLayout');
  assert.equal(first.traces.length, 2 * models.length * signals.length * points);
  assert.equal(rest.traces, null);
  assertSame(plain(ok(handle.run(4), 'run 4')), native.runs[4], 'run 4', exact);
  assert.equal(handle.runChunk(4, 6, false).field, 'index');
  // The CSV of the records (in any order) is `--format csv` byte for byte.
  const records = [...rest.records, ...first.records];
  sameText(`${ok(core.Ensemble.csv(JSON.stringify(records)), 'Ensemble.csv')}\n`, cli(['ensemble', '{scenario}', '--format', 'csv'], spec), 'ensemble CSV');
  // A run's scenario is the base with the run's inputs, and run alone it gives the run's outcomes.
  const scenario = ok(handle.scenario(2), 'scenario');
  assert.equal(JSON.parse(scenario).initial.phi1, native.runs[2].inputs['initial.phi1']);
  const alone = JSON.stringify({ version: 1, base: JSON.parse(scenario), sweep: [{ path: 'initial.phi1', from: native.runs[2].inputs['initial.phi1'], to: native.runs[2].inputs['initial.phi1'], steps: 1 }] });
  assertSame(JSON.parse(cli(['ensemble', '{scenario}'], alone)).runs[0].outcomes, native.runs[2].outcomes, 'run 2 alone', exact);
  // The outcomes the page labels are the CSV's outcome columns, in its order (between
  // `unstarted` and `stopped`).
  const header = cli(['ensemble', '{scenario}', '--format', 'csv'], spec).split('\n')[0].split(',');
  assert.deepEqual(ok(core.Ensemble.outcomes(), 'Ensemble.outcomes').map((o) => o.name),
    header.slice(header.indexOf('unstarted') + 1, header.indexOf('stopped')));
  handle.free();
});

test('ensemble: where every run fails, the prepared handle\'s aggregates still give each model\'s runs and failed runs, as the CLI\'s', () => {
  const spec = JSON.stringify({
    version: 1, base: { preset: 'fuel-step' },
    sweep: [{ path: 'initial.altitude_m', from: 45000, to: 50000, steps: 2 }],
  });
  const native = JSON.parse(cli(['ensemble', '{scenario}'], spec));
  const handle = ok(core.ensemblePrepare(spec), 'ensemblePrepare');
  const { records } = ok(handle.runChunk(0, 2, false), 'runChunk 0..2');
  const aggregates = plain(ok(handle.aggregates(JSON.stringify(records)), 'aggregates'));
  assertSame(aggregates, native.aggregates, 'aggregates', exact);
  assert.deepEqual(Object.keys(aggregates).sort(), ['coupled', 'uncoupled']);
  assert.equal(aggregates.coupled.failed_runs, 2);
  handle.free();
});

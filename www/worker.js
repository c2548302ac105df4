// The simulation core runs here, off the page's main thread, so that a run never freezes the
// page. The worker loads the wasm module itself and keeps the latest successful simulation, so
// the page can ask for engine profiles at any instant and for the CSV without re-running.
//
// Protocol: the page posts { id, kind, ...arguments }; the worker answers { id, ok } or
// { id, error, field? } or { id, stale: true } (a request about a simulation that has since
// been replaced) or { id, error, trapped: true } (see below). Requests are answered in order;
// the page (sim-client.js) sends at most one request of each kind at a time, so nothing queues
// up here while the user drags a value.
//
// The binding returns every error of the core as a value, so an exception out of a call into
// the module is a trap (a WebAssembly.RuntimeError: "unreachable" after a panic or an
// allocation failure, an out-of-bounds access) or the glue failing. After one the instance's
// memory may be corrupt: the worker answers that request and every later one with the error
// and `trapped`, never calls into the module again, and the page replaces the worker.
// A worker is also replaced, mid-run, to cancel a slow simulation (sim-client.js): all that it
// held is then gone, which the page knows (app.js, `aboutShown`).
import init, {
  categoryColumns, checkScenario, columns, operabilityMap, preset, presetNames, scenarioSchema, simulate, version,
} from './pkg/aeroprop.js';

const coreReady = init();

/** The latest successful simulation: { id, handle, sampleCounts }. Failed runs never replace it. */
let current = null;
/** The error that ended this instance's use, once a call into it has thrown. */
let trapped = null;

const handlers = {
  hello() {
    const names = presetNames().ok;
    const presets = Object.fromEntries(names.map((name) => [name, preset(name).ok]));
    // The result columns' names, units and symbols: the plots' labels come from the core.
    return { ok: { version: version(), presets, columns: columns().ok, categoryColumns: categoryColumns().ok } };
  },

  /** The scenario format's JSON Schema (`aeroprop schema`): the editor's labels, ranges, choices. */
  schema() {
    return scenarioSchema();
  },

  check({ scenario }) {
    return checkScenario(scenario);
  },

  /**
   * Runs a scenario and keeps it as `resultId` (by default this request's id), with the sample
   * the views show first (`instantSample`, nearest to `instantS`, the instant chosen before). With `restore`
   * the page already has the result (it is simulating again the scenario an earlier worker
   * held) and gets only { resultId, runMs, sampleCounts } back.
   */
  simulate({ scenario, resultId = null, restore = false, instantS = null }, id) {
    const started = performance.now();
    const answer = simulate(scenario);
    if (answer.error) return answer;
    const handle = answer.ok;
    const result = handle.result();
    const runMs = performance.now() - started;
    // The controller's flown loops: margins and the broken loops' frequency responses (the
    // core's, computed once per simulation; not counted in runMs, the simulation's time). A
    // loop that cannot be analysed says why in the controller view; the run is still shown.
    const margins = handle.margins();
    const responses = margins.error ? null : handle.loopResponses();
    result.loops = margins.error ? { error: margins.error }
      : { margins: margins.ok, responses: responses.ok ?? null, error: responses.error ?? null };
    // The sample the views show: the core's nearest to the instant chosen before (or its default).
    const instant = handle.instantSample(instantS ?? undefined);
    if (instant.error) {
      handle.free();
      return instant;
    }
    current?.handle.free();
    const sampleCounts = result.runs.map((run) => run.columns.t_s.length);
    current = { id: resultId ?? id, handle, sampleCounts };
    if (restore) return { ok: { resultId: current.id, runMs, sampleCounts } };
    // The columns are fresh Float64Arrays: hand their buffers over instead of copying them
    // (never a view into the wasm memory, which transferring would detach).
    const transfer = result.runs.flatMap((run) => Object.values(run.columns))
      .filter((a) => a.byteOffset === 0 && a.buffer.byteLength === a.byteLength)
      .map((a) => a.buffer);
    return { reply: { ok: { result, runMs, resultId: id, instantSample: instant.ok } }, transfer };
  },

  /** The engine's profile at one sample for every run (a run that stopped early shows its last). */
  profiles({ resultId, sample }) {
    if (current?.id !== resultId) return { stale: true };
    const profiles = current.sampleCounts.map((count, run) => {
      const at = Math.max(0, Math.min(sample, count - 1));
      const answer = current.handle.profile(run, at);
      return answer.error ? { sample: at, ...answer } : { sample: at, ...answer.ok };
    });
    return { ok: profiles };
  },

  /**
   * For every run at one sample, the engine parameters whose 1 % moves the margin most:
   * asked apart from the profiles, which it would slow some seventyfold.
   */
  closureEffects({ resultId, sample }) {
    if (current?.id !== resultId) return { stale: true };
    const effects = current.sampleCounts.map((count, run) => {
      const at = Math.max(0, Math.min(sample, count - 1));
      const answer = current.handle.closureEffects(run, at);
      return answer.error ? { sample: at, ...answer } : { sample: at, effects: answer.ok };
    });
    return { ok: effects };
  },

  /**
   * The engine's operability map over (alpha, phi1) at one flight condition (the query as
   * `aeroprop map` takes it); `mapMs` is the core's time for it, measured here.
   */
  operability({ query }) {
    const started = performance.now();
    const answer = operabilityMap(JSON.stringify(query));
    const mapMs = performance.now() - started;
    return answer.error ? answer : { ok: { map: answer.ok, mapMs } };
  },

  /**
   * Each run's path against an operability map's unstart boundary (the map's `boundary`), as
   * the core computes it: the boundary's phi1 per sample, the first sample above it, and the
   * boundary at the trim alpha.
   */
  paths({ resultId, boundary }) {
    if (current?.id !== resultId) return { stale: true };
    const answer = current.handle.mapPaths(JSON.stringify(boundary));
    if (answer.error) return answer;
    return { reply: answer, transfer: answer.ok.paths.map((path) => path.boundary_phi1.buffer) };
  },

  csv({ resultId }) {
    if (current?.id !== resultId) return { stale: true };
    return { ok: current.handle.csv() };
  },

  /** Test hook (tests/worker-recovery.test.mjs): behaves as a call into the module that traps. */
  'test-trap'() {
    throw new WebAssembly.RuntimeError('unreachable (the test-trap hook)');
  },
};

self.onmessage = async (event) => {
  const { id, kind, ...args } = event.data;
  let outcome;
  try {
    await coreReady;
  } catch (e) {
    // Nothing was called: the module could not be fetched or compiled (replacing the worker
    // would not help), which the page shows as a message rather than a silent failure.
    self.postMessage({ id, error: `the simulation core could not load: ${e?.message ?? e}` });
    return;
  }
  if (trapped) {
    self.postMessage({ id, error: trapped, trapped: true });
    return;
  }
  try {
    const handler = handlers[kind];
    outcome = handler ? handler(args, id) : { error: `unknown request '${kind}'` };
  } catch (e) {
    const what = e instanceof WebAssembly.RuntimeError ? 'trapped' : 'failed';
    trapped = `the simulation core ${what} (${e?.name ?? 'Error'}: ${e?.message ?? e})`;
    current = null; // never freed: that too would call into the instance
    outcome = { error: trapped, trapped: true };
  }
  if (outcome.reply) {
    self.postMessage({ id, ...outcome.reply }, outcome.transfer);
  } else {
    self.postMessage({ id, ...outcome });
  }
};

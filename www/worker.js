// The simulation core runs here, off the page's main thread, so that a run never freezes the
// page. The worker loads the wasm module itself and owns the result: it keeps the latest
// successful simulation with its scenario text, so that the page can ask about the result it
// shows (engine profiles at any instant, the margin's closure effects, the map and the runs'
// paths on it, the CSV) without re-running. Such a request names its scenario: one the worker
// does not hold (a replaced worker holds nothing) is simulated again first, and the answer
// says so (`resimulated`). The core is deterministic, so that is the same simulation.
//
// One edit is one request: the answer to `simulate` carries what the views first show, the
// engine profiles at the instant and the operability map the panel asks for, with the runs'
// paths against its boundary.
//
// Requests and answers, trap and worker replacement: worker-protocol.js. The page
// (sim-client.js) sends at most one request of each kind at a time, so nothing queues up here
// while the user drags a value.
import init, {
  categoryColumns, checkScenario, columns, operabilityMap, preset, presetNames, scenarioSchema, simulate, version,
} from './pkg/aeroprop.js';
import { mapKey, mapWanted } from './operability/query.js';
import { serve } from './worker-protocol.js';

/** The latest successful simulation: { scenario, handle, runMs, sampleCounts }. Failed runs never replace it. */
let current = null;
/** The latest operability map computed: { key, map, mapMs }, or null. */
let latestMap = null;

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
   * Runs a scenario and keeps it, with what the views show first: `instantSample`, the core's
   * sample nearest to `instantS` (the instant chosen before), the engine `profiles` there, and
   * with `map` (the operability panel's { at, plane }) the map it wants and the runs' paths on it.
   * A `live` one (a slider's move, one of many in a drag) answers the result and its instant
   * alone: the loops' margins, the profiles and the map cost about as much again as the run, and
   * the page asks for them once the drag settles: the whole answer for the scenario held is
   * made from the simulation kept, not run again (`runMs` is then the kept run's).
   */
  simulate({ scenario, instantS = null, map = null, live = false }) {
    const kept = !live && current?.scenario === scenario ? current : null;
    const started = performance.now();
    const answer = kept ? { ok: kept.handle } : simulate(scenario);
    if (answer.error) return answer;
    const handle = answer.ok;
    const result = handle.result();
    const runMs = kept ? kept.runMs : performance.now() - started;
    if (live) return liveAnswer(scenario, handle, result, runMs, instantS);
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
      if (!kept) handle.free();
      return instant;
    }
    const entry = kept ?? hold(scenario, handle, result.runs, runMs);
    const profiles = profilesAt(entry, instant.ok);
    const wanted = map && mapWanted(JSON.parse(scenario), result, map, instant.ok);
    const mapAnswer = wanted ? mapWithPaths(entry, wanted) : null;
    // The columns are fresh Float64Arrays: hand their buffers over instead of copying them
    // (never a view into the wasm memory, which transferring would detach).
    const transfer = columnBuffers(result);
    if (mapAnswer?.paths) transfer.push(...pathBuffers(mapAnswer.paths));
    return { reply: { ok: { result, runMs, instantSample: instant.ok, profiles, map: mapAnswer } }, transfer };
  },

  /** The engine's profile at one sample for every run (a run that stopped early shows its last). */
  profiles({ scenario, sample }) {
    return about(scenario, (entry) => ({ ok: profilesAt(entry, sample) }));
  },

  /**
   * For every run at one sample, the engine parameters whose 1 % moves the margin most:
   * asked apart from the profiles, which it would slow some seventyfold.
   */
  closureEffects({ scenario, sample }) {
    return about(scenario, (entry) => ({
      ok: perRun(entry, sample, (run, at) => {
        const answer = entry.handle.closureEffects(run, at);
        return answer.error ? answer : { ok: { effects: answer.ok } };
      }),
    }));
  },

  /**
   * The operability map of `query` (as `aeroprop map` takes it) and the runs of `scenario`
   * against its boundary: see `mapWithPaths`.
   */
  operability({ query, scenario }) {
    return about(scenario, (entry) => {
      const answer = mapWithPaths(entry, { query });
      return answer.paths ? { reply: { ok: answer }, transfer: pathBuffers(answer.paths) } : { ok: answer };
    });
  },

  /**
   * Each run's trajectory on the flight corridor's plane, `[{model, t_s, mach, q_pa,
   * altitude_m}]` from its columns (the corridor panel's; api::corridor_paths).
   */
  corridorPaths({ scenario }) {
    return about(scenario, (entry) => entry.handle.corridorPaths());
  },

  csv({ scenario }) {
    return about(scenario, (entry) => ({ ok: entry.handle.csv() }));
  },
};

/** A live `simulate`'s answer: the result and its instant, the simulation kept. */
function liveAnswer(scenario, handle, result, runMs, instantS) {
  const instant = handle.instantSample(instantS ?? undefined);
  if (instant.error) {
    handle.free();
    return instant;
  }
  hold(scenario, handle, result.runs, runMs);
  const transfer = columnBuffers(result);
  return { reply: { ok: { result, runMs, instantSample: instant.ok, profiles: null, map: null, live: true } }, transfer };
}

/** The result's columns' buffers, handed over rather than copied (never a view into the wasm memory). */
function columnBuffers(result) {
  return result.runs.flatMap((run) => Object.values(run.columns))
    .filter((a) => a.byteOffset === 0 && a.buffer.byteLength === a.byteLength)
    .map((a) => a.buffer);
}

/**
 * Keeps a simulation as the current one (runs' sample counts from `runs`, the result's;
 * `runMs` its run's time).
 */
function hold(scenario, handle, runs, runMs = null) {
  current?.handle.free();
  current = { scenario, handle, runMs, sampleCounts: runs.map((run) => run.columns.t_s.length) };
  return current;
}

/**
 * `answer(entry)` about the simulation of `scenario`, simulated again first when it is not
 * the one held (the answer then has `resimulated`); a scenario the core refuses gives its error.
 */
function about(scenario, answer) {
  if (current?.scenario === scenario) return answer(current);
  const simulated = simulate(scenario);
  if (simulated.error) return simulated;
  const outcome = answer(hold(scenario, simulated.ok, simulated.ok.result().runs));
  if (outcome.reply) outcome.reply.resimulated = true;
  else outcome.resimulated = true;
  return outcome;
}

function profilesAt(entry, sample) {
  return perRun(entry, sample, (run, at) => entry.handle.profile(run, at));
}

/**
 * `ask(run, at)`'s answer for every run at `sample` (a run that stopped early at its last):
 * { sample, ...ok } or { sample, error, ... }.
 */
function perRun(entry, sample, ask) {
  return entry.sampleCounts.map((count, run) => {
    const at = Math.max(0, Math.min(sample, count - 1));
    const answer = ask(run, at);
    return answer.error ? { sample: at, ...answer } : { sample: at, ...answer.ok };
  });
}

/**
 * The map of `wanted.query` (the latest one computed is kept: an edit that keeps the flight
 * condition keeps its map) and each run's path against its unstart boundary, as the core
 * computes it: the boundary's phi1 per sample, the first sample above it, and the boundary at
 * the trim alpha. { query, at, map, mapMs, computed, paths } | { query, at, error } (the map's)
 * | { ..., pathsError }; `computed` when the core computed the map for this answer, `mapMs` its
 * time, measured here.
 */
function mapWithPaths(entry, { query, at = null }) {
  const key = mapKey(query);
  let computed = false;
  if (latestMap?.key !== key) {
    const started = performance.now();
    const answer = operabilityMap(key);
    const mapMs = performance.now() - started;
    if (answer.error) return { query, at, error: answer.error };
    latestMap = { key, map: answer.ok, mapMs };
    computed = true;
  }
  const { map, mapMs } = latestMap;
  const paths = entry.handle.mapPaths(JSON.stringify(map.boundary));
  const common = { query, at, map, mapMs, computed };
  return paths.error ? { ...common, pathsError: paths.error } : { ...common, paths: paths.ok };
}

function pathBuffers(report) {
  return report.paths.map((path) => path.boundary_phi1.buffer);
}

serve(handlers, {
  ready: init(),
  // Never freed: that too would call into the instance.
  onTrap: () => {
    current = null;
    latestMap = null;
  },
});

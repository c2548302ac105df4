// The simulation core runs here, off the page's main thread, so that a run never freezes the
// page. The worker loads the wasm module itself and keeps the latest successful simulation, so
// the page can ask for engine profiles at any instant and for the CSV without re-running.
//
// Protocol: the page posts { id, kind, ...arguments }; the worker answers { id, ok } or
// { id, error, field? } or { id, stale: true } (a request about a simulation that has since
// been replaced). Requests are answered in order; the page (sim-client.js) sends at most one
// request of each kind at a time, so nothing queues up here while the user drags a value.
import init, {
  checkScenario, operabilityMap, preset, presetNames, simulate, version,
} from './pkg/aeroprop.js';

const coreReady = init();

/** The latest successful simulation: { id, handle, sampleCounts }. Failed runs never replace it. */
let current = null;

const handlers = {
  hello() {
    const names = presetNames().ok;
    const presets = Object.fromEntries(names.map((name) => [name, preset(name).ok]));
    return { ok: { version: version(), presets } };
  },

  check({ scenario }) {
    return checkScenario(scenario);
  },

  simulate({ scenario }, id) {
    const started = performance.now();
    const answer = simulate(scenario);
    if (answer.error) return answer;
    const handle = answer.ok;
    const result = handle.result();
    const runMs = performance.now() - started;
    current?.handle.free();
    current = { id, handle, sampleCounts: result.runs.map((run) => run.columns.t_s.length) };
    // The columns are fresh Float64Arrays: hand their buffers over instead of copying them
    // (never a view into the wasm memory, which transferring would detach).
    const transfer = result.runs.flatMap((run) => Object.values(run.columns))
      .filter((a) => a.byteOffset === 0 && a.buffer.byteLength === a.byteLength)
      .map((a) => a.buffer);
    return { reply: { ok: { result, runMs, resultId: id } }, transfer };
  },

  /** The engine's profile at one sample for every run (a run that stopped early shows its last). */
  profiles({ resultId, sample }) {
    if (current?.id !== resultId) return { stale: true };
    const profiles = current.sampleCounts.map((count, run) => {
      const at = Math.max(0, Math.min(sample, count - 1));
      const answer = current.handle.profile(run, at);
      return answer.error ? { sample: at, error: answer.error } : { sample: at, ...answer.ok };
    });
    return { ok: profiles };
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

  csv({ resultId }) {
    if (current?.id !== resultId) return { stale: true };
    return { ok: current.handle.csv() };
  },
};

self.onmessage = async (event) => {
  const { id, kind, ...args } = event.data;
  let outcome;
  try {
    await coreReady;
    const handler = handlers[kind];
    outcome = handler ? handler(args, id) : { error: `unknown request '${kind}'` };
  } catch (e) {
    // The binding returns errors as values; reaching here means the core could not load or
    // trapped, which the page shows as a message rather than a silent failure.
    outcome = { error: `simulation core failure: ${e?.message ?? e}` };
  }
  if (outcome.reply) {
    self.postMessage({ id, ...outcome.reply }, outcome.transfer);
  } else {
    self.postMessage({ id, ...outcome });
  }
};

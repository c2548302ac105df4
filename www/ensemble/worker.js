// One worker of the ensemble pool (pool.js): its own module instance, holding one
// prepared ensemble (the core's `Ensemble`: spec parsed and checked, base scenario resolved,
// once) and running the chunks of runs it is handed. A worker apart from the page's
// simulation worker (../worker.js), so that an ensemble never delays the main view's re-runs and
// Cancel can terminate the pool without touching the scenario shown.
//
// The corridor panel (../corridor-view.js) has a pool of its own, one worker of this file:
// `corridor` and `corridorCsv` stand on their query alone and hold nothing.
//
// Requests and answers, and a trap (the pool's client then replaces the worker):
// ../worker-protocol.js.
import init, {
  corridor, corridorCsv, Ensemble, ensemblePrepare,
} from '../pkg/aeroprop.js';
import { serve } from '../worker-protocol.js';

/** The prepared ensemble, `{ specText, handle }`; one at a time. */
let current = null;

const handlers = {
  /**
   * Prepares `spec` (kept until the next prepare): { totalRuns, traceTimes, layout, outcomes },
   * `layout` how a run's traces are laid out, `outcomes` the outcomes' names and units.
   */
  prepare({ spec }) {
    const answer = ensemblePrepare(spec);
    if (answer.error) return answer;
    current?.handle.free();
    current = { specText: spec, handle: answer.ok };
    const { handle } = current;
    return {
      ok: {
        totalRuns: handle.totalRuns(), traceTimes: handle.traceTimes(), layout: handle.traceLayout().ok, outcomes: Ensemble.outcomes().ok,
      },
    };
  },

  /**
   * Runs `from..to` of the prepared ensemble: { records, traces (null unless `traced`),
   * runMs }, runMs the time inside the core's runs. The traces' buffer is transferred.
   */
  chunk({ from, to, traced }) {
    if (!current) return { error: 'no ensemble is prepared in this worker' };
    const started = performance.now();
    const answer = current.handle.runChunk(from, to, traced);
    const runMs = performance.now() - started;
    if (answer.error) return answer;
    const { records, traces } = answer.ok;
    return { reply: { ok: { from, to, records, traces, runMs } }, transfer: traces ? [traces.buffer] : [] };
  },

  /** The percentile bands of `runs` runs' traces (one Float64Array, as `chunk` gives them). */
  bands({ traces, runs }) {
    if (!current) return { error: 'no ensemble is prepared in this worker' };
    const answer = current.handle.bands(traces, runs);
    if (answer.error) return answer;
    const { models } = answer.ok;
    const buffers = [answer.ok.t_s.buffer];
    for (const signals of Object.values(models)) {
      for (const band of Object.values(signals)) buffers.push(band.flying.buffer, ...band.p.map((p) => p.buffer));
    }
    return { reply: answer, transfer: buffers };
  },

  /**
   * The aggregates of the records (the core's, as `aeroprop ensemble` computes them) by the
   * prepared ensemble: every model it runs, even when all its runs failed.
   */
  aggregates({ records }) {
    if (!current) return { error: 'no ensemble is prepared in this worker' };
    return current.handle.aggregates(JSON.stringify(records));
  },

  /**
   * The flight corridor of `query` (a JSON text, `aeroprop corridor`'s query): { ok: report,
   * corridorMs }, corridorMs the time inside the core.
   */
  corridor({ query }) {
    const started = performance.now();
    const answer = corridor(query);
    return answer.error ? answer : { ok: { report: answer.ok, corridorMs: performance.now() - started } };
  },

  /** The corridor's cells as `aeroprop corridor --format csv` writes them. */
  corridorCsv({ query }) {
    return corridorCsv(query);
  },

  /** The records as `aeroprop ensemble --format csv` writes them (without the last newline). */
  csv({ records }) {
    return Ensemble.csv(JSON.stringify(records));
  },

  /**
   * Run `index`'s scenario of `spec`, normalised, to open in the main view (by the prepared
   * ensemble when it is that spec's, else by one prepared for this request).
   */
  scenario({ spec, index }) {
    if (current?.specText === spec) return current.handle.scenario(index);
    const answer = ensemblePrepare(spec);
    if (answer.error) return answer;
    try {
      return answer.ok.scenario(index);
    } finally {
      answer.ok.free();
    }
  },
};

serve(handlers, {
  ready: init(),
  onTrap: () => {
    current = null; // never freed: that too would call into the instance
  },
});

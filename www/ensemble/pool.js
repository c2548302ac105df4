// The ensemble's Web Workers (worker.js), each with its own module instance holding
// the prepared ensemble, and the runs handed out to them in chunks.
//
// Scheduling: every worker gets a first chunk of one run, so that the first progress update
// comes one run (some 20 ms) after the workers are ready; later chunks hold about 1/8 of what
// each worker has left (at most MAX_CHUNK runs), so that the workers finish together. Each
// worker has two chunks queued, so it never waits for the page between chunks. Records are
// stored by run index: results do not depend on the number of workers or on the order in
// which chunks come back.
//
// A worker cannot be interrupted, so Cancel terminates every worker (effective at once, not
// after the chunk in flight) and the pool makes new ones on the next run.
import { WorkerClient } from '../worker-protocol.js';

export const MAX_WORKERS = 8;
/** Most runs in one chunk: about 0.3 s of work, so progress moves several times a second. */
const MAX_CHUNK = 16;
/** Chunks queued per worker. */
const QUEUED_CHUNKS = 2;

/** The default number of workers: one per core the browser reports, at most MAX_WORKERS. */
export function defaultWorkerCount() {
  return Math.max(1, Math.min(MAX_WORKERS, navigator.hardwareConcurrency || 2));
}

/**
 * One worker (../worker-protocol.js): a request resolves to its answer; a trap replaces it, and
 * what it had not answered then resolves to the trap's error (those requests stand on the
 * ensemble the old worker had prepared, so they are not sent again).
 */
function poolWorker() {
  return new WorkerClient(new URL('./worker.js', import.meta.url), { name: 'an ensemble worker', resend: () => false });
}

export class EnsemblePool {
  constructor() {
    this.workers = [];
    /** Counts runs and cancellations: an answer for an older run is ignored. */
    this.generation = 0;
  }

  /** Has `count` workers ready (new ones start loading their module now). */
  warm(count) {
    while (this.workers.length > count) this.workers.pop().terminate();
    while (this.workers.length < count) this.workers.push(poolWorker());
  }

  /** A request to one worker (the first), for what needs no pool: plan, aggregates, CSV. */
  request(kind, args, transfer) {
    this.warm(Math.max(1, this.workers.length));
    return this.workers[0].request(kind, args, transfer);
  }

  /** Stops the run in progress within the time it takes to terminate the workers. */
  cancel() {
    this.generation += 1;
    for (const w of this.workers) w.terminate();
    this.workers = [];
  }

  /**
   * Runs the ensemble of `specText` on `count` workers. `onProgress({ done, total, elapsedMs })`
   * follows each chunk. Resolves to { records, traces, tracedRuns, plan, stats } with
   * records[k] run k's record and traces the first `tracedRuns` runs' traces one after
   * another, or { cancelled } or { error, field?, reason? } (the spec's error).
   */
  async run(specText, { count, maxTracedRuns, onProgress }) {
    const generation = ++this.generation;
    const started = performance.now();
    this.warm(count);
    const prepared = await Promise.all(this.workers.map((w) => w.request('prepare', { spec: specText })));
    if (generation !== this.generation || prepared.some((p) => p.cancelled)) return { cancelled: true };
    const failed = prepared.find((p) => p.error);
    if (failed) return failed;
    const plan = prepared[0].ok;
    const state = {
      generation, plan, total: plan.totalRuns, next: 0, done: 0, runMsSum: 0, firstProgressMs: null,
      tracedRuns: Math.min(plan.totalRuns, maxTracedRuns),
      records: new Array(plan.totalRuns),
      traceLen: plan.layout.models.length * plan.layout.signals.length * plan.layout.points,
    };
    state.traces = new Float64Array(state.tracedRuns * state.traceLen);
    const outcome = await this.schedule(state, started, onProgress);
    if (outcome.cancelled || outcome.error) return outcome;
    const wallMs = performance.now() - started; // spec, module instances and runs
    return {
      records: state.records, traces: state.traces, tracedRuns: state.tracedRuns, plan,
      stats: { runs: state.total, workers: this.workers.length, runPhaseMs: wallMs, runMsSum: state.runMsSum, firstProgressMs: state.firstProgressMs },
    };
  }

  /** Hands out the chunks until every run is done, a worker fails or the run is cancelled. */
  schedule(state, started, onProgress) {
    return new Promise((resolve) => {
      const feed = (worker, first) => {
        if (state.next >= state.total) return;
        const from = state.next;
        const to = this.chunkEnd(state, first);
        state.next = to;
        worker.request('chunk', { from, to, traced: from < state.tracedRuns }).then((answer) => {
          if (state.generation !== this.generation || answer.cancelled) return resolve({ cancelled: true });
          if (answer.error) {
            this.cancel(); // the other workers' runs are of no use now
            return resolve(answer);
          }
          this.store(state, answer.ok);
          const elapsedMs = performance.now() - started;
          state.firstProgressMs ??= elapsedMs;
          onProgress({ done: state.done, total: state.total, elapsedMs });
          if (state.done === state.total) resolve({ done: true });
          else feed(worker, false);
        });
      };
      for (let q = 0; q < QUEUED_CHUNKS; q++) for (const w of this.workers) feed(w, q === 0);
    });
  }

  /** The end of the next chunk: one run first, then 1/8 of a worker's share of what is left. */
  chunkEnd(state, first) {
    const left = state.total - state.next;
    const size = first ? 1 : Math.max(1, Math.min(MAX_CHUNK, Math.floor(left / (8 * this.workers.length))));
    let to = state.next + size;
    // A chunk is traced or not as a whole: none crosses the last traced run.
    if (state.next < state.tracedRuns) to = Math.min(to, state.tracedRuns);
    return Math.min(to, state.total);
  }

  store(state, { from, to, records, traces, runMs }) {
    for (const record of records) state.records[record.index] = record;
    if (traces) state.traces.set(traces, from * state.traceLen);
    state.done += to - from;
    state.runMsSum += runMs;
  }
}

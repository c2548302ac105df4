// The page's side of the simulation worker (worker.js): promises for requests, and
// "latest only" channels so that fast input (dragging a value, moving the cursor) never queues
// up work. A channel has at most one request in flight; a newer call replaces the one waiting
// behind it, whose promise resolves to { superseded: true }.
//
// A worker cannot be interrupted, so a slow run is cancelled by replacing the worker: a new
// one starts and loads the module afresh. That happens when a channel opened with
// `cancelAfterMs` has a newer request waiting and the worker has been on the one in flight for
// that long (see `LatestOnlyChannel.watch`), and after a trap (any answer with `trapped`).
// The requests still unanswered then are not left hanging: the one cancelled resolves to
// { restarted, cancelled: true }; those that read the simulation the old worker held
// (HELD_STATE) resolve to { restarted } (its state is gone; the page decides what to do);
// all others depend only on their arguments and are sent again to the new worker.
// `restarted` is the reason: 'cancelled' or 'trap'.

/** Request kinds whose answer depends on the simulation the worker holds. */
const HELD_STATE = new Set(['profiles', 'closureEffects', 'csv']);

export class SimulationClient {
  /** `onRestart({ reason, kind, busyMs, error? })` follows every replacement of the worker. */
  constructor({ onRestart = () => {} } = {}) {
    this.onRestart = onRestart;
    this.nextId = 1;
    /** Unanswered requests in the order sent: id -> { kind, args, resolve, epoch, startedAt }. */
    this.pending = new Map();
    /** Requests sent, by kind: shows that superseded requests never reach the worker. */
    this.sent = {};
    /** Counts the workers replaced; an answer carries the epoch of the worker that gave it. */
    this.epoch = 0;
    /** Each replacement: { reason, kind, busyMs, error? }, for the status line and tests. */
    this.restarts = [];
    this.start();
  }

  /** Sends one request; resolves to { ok } | { error, field?, trapped? } | { stale } | { restarted }, with `epoch`. */
  request(kind, args = {}) {
    return this.send(kind, args).answer;
  }

  /** As `request`, with the request's id (for `busyFor`). */
  send(kind, args = {}) {
    const id = this.nextId++;
    this.sent[kind] = (this.sent[kind] ?? 0) + 1;
    const answer = new Promise((resolve) => {
      this.pending.set(id, { kind, args, resolve, epoch: this.epoch, startedAt: null });
      this.post(id);
    });
    return { id, answer };
  }

  /** A channel for `kind` on which only the latest request matters. */
  latestOnly(kind, { cancelAfterMs = null } = {}) {
    return new LatestOnlyChannel(this, kind, cancelAfterMs);
  }

  /**
   * How long the worker has been on request `id`, in ms: 0 while it waits behind earlier
   * ones (the worker answers in order, so a request starts when the one before it is answered).
   */
  busyFor(id) {
    const startedAt = this.pending.get(id)?.startedAt;
    return startedAt === null || startedAt === undefined ? 0 : performance.now() - startedAt;
  }

  /**
   * Replaces the worker. `reason` is 'cancelled' or 'trap'; `cancel` the id of the request
   * given up (its answer is no longer wanted), if any.
   */
  restart({ reason, kind, cancel = null, error }) {
    const busyMs = cancel === null ? 0 : this.busyFor(cancel);
    this.worker.terminate();
    this.epoch += 1;
    this.start();
    for (const [id, entry] of this.pending) {
      if (id !== cancel && !HELD_STATE.has(entry.kind)) {
        entry.epoch = this.epoch;
        entry.startedAt = null;
        this.post(id);
        continue;
      }
      this.pending.delete(id);
      entry.resolve({ restarted: reason, ...(id === cancel ? { cancelled: true } : {}), epoch: entry.epoch });
    }
    this.markStarted();
    const restart = { reason, kind, busyMs, ...(error ? { error } : {}) };
    this.restarts.push(restart);
    this.onRestart(restart);
  }

  // --- internals ---

  start() {
    const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    // A replaced worker's late messages (already queued when it was terminated) are ignored.
    worker.onmessage = (event) => {
      if (worker === this.worker) this.answered(event.data);
    };
    // A worker that fails to start or load its module reports here; answer every pending
    // request with the failure so that nothing waits forever.
    worker.onerror = (event) => {
      event.preventDefault();
      if (worker !== this.worker) return;
      const error = `the simulation worker failed: ${event.message || 'could not load its module'}`;
      for (const entry of this.pending.values()) entry.resolve({ error, epoch: entry.epoch });
      this.pending.clear();
    };
    this.worker = worker;
  }

  post(id) {
    const { kind, args } = this.pending.get(id);
    this.worker.postMessage({ id, kind, ...args });
    this.markStarted();
  }

  answered({ id, ...answer }) {
    const entry = this.pending.get(id);
    if (!entry) return;
    this.pending.delete(id);
    this.markStarted();
    // The trapped request gets its error; the others go to a fresh worker first.
    if (answer.trapped) this.restart({ reason: 'trap', kind: entry.kind, error: answer.error });
    entry.resolve({ ...answer, epoch: entry.epoch });
  }

  /** The oldest unanswered request is the one the worker is on. */
  markStarted() {
    const head = this.pending.values().next().value;
    if (head && head.startedAt === null) head.startedAt = performance.now();
  }
}

class LatestOnlyChannel {
  constructor(client, kind, cancelAfterMs) {
    this.client = client;
    this.kind = kind;
    this.cancelAfterMs = cancelAfterMs;
    this.inFlight = null; // the promise of the request in flight
    this.inFlightId = null;
    this.queued = null; // { args, resolve }
    this.watching = null; // the timer of `watch`
  }

  get busy() {
    return this.inFlight !== null || this.queued !== null;
  }

  call(args) {
    return new Promise((resolve) => {
      this.queued?.resolve({ superseded: true });
      this.queued = { args, resolve };
      if (!this.inFlight) this.pump();
      else this.watch();
    });
  }

  /** Resolves once nothing is in flight or waiting. */
  async idle() {
    while (this.inFlight) await this.inFlight;
  }

  pump() {
    const next = this.queued;
    this.queued = null;
    if (!next) return;
    const { id, answer } = this.client.send(this.kind, next.args);
    this.inFlightId = id;
    this.inFlight = answer.then((reply) => {
      this.inFlight = null;
      this.inFlightId = null;
      next.resolve(reply);
      this.pump();
    });
  }

  /**
   * Cancellation, on a channel opened with `cancelAfterMs`: a newer request waits for the one
   * in flight only while the worker has been on that one for less than `cancelAfterMs`; past
   * that, the worker is replaced and the newer request goes to the new one. Measured from when
   * the worker started on it, not from when it was sent, so that a run queued behind other work
   * is not cancelled for that work's time. Runs faster than that are never cancelled: fast edits
   * keep the "latest only" behaviour above, and only a slow run is given up.
   */
  watch() {
    if (this.cancelAfterMs === null || this.watching) return;
    const check = () => {
      this.watching = null;
      if (!this.inFlight || !this.queued) return;
      const busyMs = this.client.busyFor(this.inFlightId);
      if (busyMs >= this.cancelAfterMs) {
        this.client.restart({ reason: 'cancelled', kind: this.kind, cancel: this.inFlightId });
      } else {
        this.watching = setTimeout(check, this.cancelAfterMs - busyMs);
      }
    };
    check();
  }
}

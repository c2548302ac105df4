// The request/response protocol of the page's Web Workers, both sides: worker.js (the
// simulation) and ensemble/worker.js (an ensemble's runs) answer with `serve`, the page asks
// with a `WorkerClient`.
//
// The page posts { id, kind, ...arguments }; the worker answers { id, ok } or { id, error, ... }
// (every error of the core is a value), in the order asked. An exception out of a handler is a
// trap (a WebAssembly.RuntimeError: "unreachable" after a panic or an allocation failure, an
// out-of-bounds access) or the glue failing: the instance's memory may be corrupt, so that
// request and every later one are answered with the error and `trapped`, and the module is
// never called again. The client then replaces the worker.
//
// A worker cannot be interrupted, so it is also replaced to cancel a request in flight
// (`restart` with `cancel`). After a replacement no request waits forever: the one cancelled
// resolves to { restarted, cancelled: true }; the others are sent again to the new worker when
// `resend(kind)` says they stand on their arguments alone (and nothing of theirs was
// transferred), else they resolve to { error, restarted }. `restarted` is the reason:
// 'cancelled' or 'trap'.

/**
 * The worker's side: answers each request with `handlers[kind](args, id)`, once `ready` (the
 * module's `init()`) has resolved. A handler returns { ok } | { error, ... }, or
 * { reply, transfer } to hand buffers over instead of copying them. `onTrap()` runs once, after
 * the first exception (it must not call into the module). A request of kind 'test-trap' (a
 * test hook: tests/worker-recovery.test.mjs, tests/ensemble-panel.test.mjs) behaves as a call
 * into the module that traps.
 */
export function serve(handlers, { ready, onTrap = () => {} }) {
  let trapped = null;
  self.onmessage = async (event) => {
    const { id, kind, ...args } = event.data;
    try {
      await ready;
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
    let outcome;
    try {
      const handler = kind === 'test-trap' ? testTrap : handlers[kind];
      outcome = handler ? handler(args, id) : { error: `unknown request '${kind}'` };
    } catch (e) {
      const what = e instanceof WebAssembly.RuntimeError ? 'trapped' : 'failed';
      trapped = `the simulation core ${what} (${e?.name ?? 'Error'}: ${e?.message ?? e})`;
      onTrap();
      outcome = { error: trapped, trapped: true };
    }
    if (outcome.reply) self.postMessage({ id, ...outcome.reply }, outcome.transfer);
    else self.postMessage({ id, ...outcome });
  };
}

function testTrap() {
  throw new WebAssembly.RuntimeError('unreachable (the test-trap hook)');
}

/** The page's side: one worker of `url` and its unanswered requests, each a promise. */
export class WorkerClient {
  /**
   * `name` says which worker in a failure's message ('the simulation worker'); `resend(kind)`
   * whether a request of that kind is sent again to a replacement worker; `onRestart({ reason,
   * kind, busyMs, error? })` follows every replacement.
   */
  constructor(url, { name, resend = () => true, onRestart = () => {} }) {
    this.url = url;
    this.name = name;
    this.resend = resend;
    this.onRestart = onRestart;
    this.nextId = 1;
    /** Unanswered requests in the order sent: id -> { kind, args, transfer, resolve, startedAt }. */
    this.pending = new Map();
    /** Requests sent, by kind. */
    this.sent = {};
    /** Each replacement: { reason, kind, busyMs, error? }. */
    this.restarts = [];
    this.start();
  }

  /** Sends one request; resolves to the worker's answer (see the top of this file). */
  request(kind, args = {}, transfer = []) {
    return this.send(kind, args, transfer).answer;
  }

  /** As `request`, with the request's id (for `busyFor` and `restart`). */
  send(kind, args = {}, transfer = []) {
    const id = this.nextId++;
    this.sent[kind] = (this.sent[kind] ?? 0) + 1;
    const answer = new Promise((resolve) => {
      this.pending.set(id, { kind, args, transfer, resolve, startedAt: null });
      this.post(id);
    });
    return { id, answer };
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
   * given up (its answer is no longer wanted), if any; `error` the trap's.
   */
  restart({ reason, kind, cancel = null, error }) {
    const busyMs = cancel === null ? 0 : this.busyFor(cancel);
    this.worker.terminate();
    this.start();
    for (const [id, entry] of this.pending) {
      if (id !== cancel && entry.transfer.length === 0 && this.resend(entry.kind)) {
        entry.startedAt = null;
        this.post(id);
        continue;
      }
      this.pending.delete(id);
      if (id === cancel) entry.resolve({ restarted: reason, cancelled: true });
      else entry.resolve({ error: error ?? `${this.name} was replaced`, restarted: reason });
    }
    this.markStarted();
    const restart = { reason, kind, busyMs, ...(error ? { error } : {}) };
    this.restarts.push(restart);
    this.onRestart(restart);
  }

  /** Ends the worker for good; what it had not answered resolves to { cancelled: true }. */
  terminate() {
    this.worker.terminate();
    this.resolveAll({ cancelled: true });
  }

  // --- internals ---

  start() {
    const worker = new Worker(this.url, { type: 'module' });
    // A replaced worker's late messages (already queued when it was terminated) are ignored.
    worker.onmessage = (event) => {
      if (worker === this.worker) this.answered(event.data);
    };
    // A worker that fails to start or load its module reports here; answer every pending
    // request with the failure so that nothing waits forever.
    worker.onerror = (event) => {
      event.preventDefault();
      if (worker === this.worker) this.resolveAll({ error: `${this.name} failed: ${event.message || 'could not load its module'}` });
    };
    this.worker = worker;
  }

  post(id) {
    const { kind, args, transfer } = this.pending.get(id);
    this.worker.postMessage({ id, kind, ...args }, transfer);
    this.markStarted();
  }

  answered({ id, ...answer }) {
    const entry = this.pending.get(id);
    if (!entry) return;
    this.pending.delete(id);
    this.markStarted();
    // The trapped request gets its error; the others go to a fresh worker first.
    if (answer.trapped) this.restart({ reason: 'trap', kind: entry.kind, error: answer.error });
    entry.resolve(answer);
  }

  resolveAll(answer) {
    for (const entry of this.pending.values()) entry.resolve(answer);
    this.pending.clear();
  }

  /** The oldest unanswered request is the one the worker is on. */
  markStarted() {
    const head = this.pending.values().next().value;
    if (head && head.startedAt === null) head.startedAt = performance.now();
  }
}

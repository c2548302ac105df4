// The page's side of the simulation worker (worker.js): promises for requests, and
// "latest only" channels so that fast input (dragging a value, moving the cursor) never queues
// up work. A channel has at most one request in flight; a newer call replaces the one waiting
// behind it, whose promise resolves to { superseded: true }.

export class SimulationClient {
  constructor() {
    this.worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    this.nextId = 1;
    this.waiting = new Map();
    /** Requests sent, by kind: shows that superseded requests never reach the worker. */
    this.sent = {};
    this.worker.onmessage = (event) => {
      const { id, ...answer } = event.data;
      this.waiting.get(id)?.(answer);
      this.waiting.delete(id);
    };
    // A worker that fails to start or load its module reports here; answer every pending
    // request with the failure so that nothing waits forever.
    this.worker.onerror = (event) => {
      event.preventDefault();
      const error = `the simulation worker failed: ${event.message || 'could not load its module'}`;
      for (const resolve of this.waiting.values()) resolve({ error });
      this.waiting.clear();
    };
  }

  /** Sends one request; resolves to { ok } | { error, field? } | { stale: true }. */
  request(kind, args = {}) {
    const id = this.nextId++;
    this.sent[kind] = (this.sent[kind] ?? 0) + 1;
    return new Promise((resolve) => {
      this.waiting.set(id, resolve);
      this.worker.postMessage({ id, kind, ...args });
    });
  }

  /** A channel for `kind` on which only the latest request matters. */
  latestOnly(kind) {
    return new LatestOnlyChannel((args) => this.request(kind, args));
  }
}

class LatestOnlyChannel {
  constructor(send) {
    this.send = send;
    this.inFlight = null;
    this.queued = null; // { args, resolve }
  }

  get busy() {
    return this.inFlight !== null || this.queued !== null;
  }

  call(args) {
    return new Promise((resolve) => {
      this.queued?.resolve({ superseded: true });
      this.queued = { args, resolve };
      if (!this.inFlight) this.pump();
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
    this.inFlight = this.send(next.args).then((answer) => {
      this.inFlight = null;
      next.resolve(answer);
      this.pump();
    });
  }
}

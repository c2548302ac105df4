// The page's side of the simulation worker (worker.js): a WorkerClient (worker-protocol.js)
// and "latest only" channels so that fast input (dragging a value, moving the cursor) never
// queues up work. A channel has at most one request in flight; a newer call replaces the one
// waiting behind it, whose promise resolves to { superseded: true }.
//
// A worker cannot be interrupted, so a slow run is cancelled by replacing the worker: a new
// one starts and loads the module afresh. That happens when a channel opened with
// `cancelAfterMs` has a newer request waiting and the worker has been on the one in flight for
// that long (see `LatestOnlyChannel.watch`), and after a trap. Every request names what it is
// about (a scenario, a query), so all those unanswered but the one cancelled are sent again to
// the new worker, which simulates a scenario again when a request is about one it does not hold.
import { WorkerClient } from './worker-protocol.js';

export class SimulationClient extends WorkerClient {
  /** `onRestart({ reason, kind, busyMs, error? })` follows every replacement of the worker. */
  constructor({ onRestart = () => {} } = {}) {
    super(new URL('./worker.js', import.meta.url), { name: 'the simulation worker', onRestart });
  }

  /** A channel for `kind` on which only the latest request matters. */
  latestOnly(kind, { cancelAfterMs = null } = {}) {
    return new LatestOnlyChannel(this, kind, cancelAfterMs);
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

  /**
   * Sends `args` once the request in flight, if any, is answered (a request waiting before
   * resolves { superseded }). `cancels: false` waits for the one in flight however long it
   * takes: a slider's drag shows every result it can rather than cancel each slow run for the
   * next value, which would show none.
   */
  call(args, { cancels = true } = {}) {
    return new Promise((resolve) => {
      this.queued?.resolve({ superseded: true });
      this.queued = { args, resolve, cancels };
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
      if (!this.inFlight || !this.queued?.cancels) return;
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

// The instant the page looks at: one sample of the result shown (an index into the longest
// run's columns), the same in every view. app.js holds the one SelectedInstant; whoever moves
// the instant (the time plots' cursor, the engine view's slider, a new result) sets it, and the
// views that show it subscribe instead of keeping their own copy.

export class SelectedInstant {
  constructor() {
    /** The sample, or null before the first result. */
    this.sample = null;
    /**
     * The time the user chose last (slider or cursor), null until then: a new result shows the
     * sample the core finds nearest to it, so that editing keeps the instant.
     */
    this.chosenS = null;
    this.listeners = new Set();
  }

  /**
   * Calls `listener(sample, by)` after each change (not for the current value); returns a
   * function that unsubscribes it.
   */
  subscribe(listener) {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  /** Remembers `t_s` as the instant the user chose (the sample follows with `set`). */
  choose(t_s) {
    this.chosenS = t_s;
  }

  /**
   * Moves the instant to `sample`; `by` names what moved it ('cursor', 'engine view', ...), so
   * that a listener can leave alone the view the change came from. Setting the current sample
   * again changes nothing and calls no one.
   */
  set(sample, by) {
    if (sample === this.sample) return;
    this.sample = sample;
    for (const listener of [...this.listeners]) listener(sample, by);
  }
}

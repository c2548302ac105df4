// Undo and redo over the scenario's edits, as the browser's own session history: every
// scenario shown is an entry whose fragment is its share link and whose state carries its
// scenario text (history.state.aeroprop = { index, key, scenario }). An edit pushes an entry,
// or replaces the current one when it belongs to the same gesture (editor.js `gesture`: typing
// in one field, one drag of a slider), so that typing a number is one step. Undo is Back and
// redo is Forward (the buttons, Ctrl+Z, Ctrl+Shift+Z and Ctrl+Y call history.back() and
// forward()), and both end in `popstate`, which restores the entry's scenario: the page's Back
// and Forward buttons and its undo are one history.
//
// An edit not yet shown (a value the editor or the core refuses, a run in flight) is undone by
// going back to the scenario shown, without leaving its entry.

/** The shortest time between two replacements of the current entry during a gesture. */
const REPLACE_EVERY_MS = 600;

export class EditHistory {
  /**
   * `restore(scenarioText)` shows an entry's scenario again (an entry the page made);
   * `reopen()` opens the address bar's link afresh (an entry it did not make: the link opened,
   * a fragment typed in).
   */
  constructor({ restore, reopen }) {
    this.restore = restore;
    this.reopen = reopen;
    const own = history.state?.aeroprop;
    /** This entry's place in the page's history, and the last one there is (for redo). */
    this.index = own?.index ?? 0;
    this.top = this.index;
    /** An edit made after the entry shown was recorded. */
    this.dirty = false;
    // The entry opened becomes the page's (its address unchanged) so that Back returns to it.
    if (!own) history.replaceState({ ...history.state, aeroprop: { index: this.index, key: 'open' } }, '');
    window.addEventListener('popstate', (event) => this.popped(event.state?.aeroprop));
    this.buttons = makeButtons(() => this.undo(), () => this.redo());
    document.addEventListener('keydown', (event) => this.key(event));
    this.refresh();
  }

  /** True while the current entry is the page's own (a hashchange then needs no reopening). */
  get ownsEntry() {
    return Boolean(history.state?.aeroprop);
  }

  /** A replacement of the current entry is waiting (replaceSoon). */
  get writing() {
    return Boolean(this.pending);
  }

  /** The buttons' group, for the page to place. */
  get element() {
    return this.buttons.group;
  }

  /** Makes a new entry the browser made (a fragment typed into the address bar) the page's. */
  adopt() {
    this.flush();
    this.index += 1;
    this.top = this.index;
    history.replaceState({ aeroprop: { index: this.index, key: 'open' } }, '');
    this.refresh();
  }

  /** Something was edited (not yet recorded). */
  edited() {
    this.dirty = true;
    this.refresh();
  }

  /**
   * Records the scenario shown: `url` its link, `origin` why it is shown: { kind: 'edit', key }
   * (the editor's gesture), 'load' (a preset, a file, a run of the ensemble: a new entry),
   * 'open' (what the address bar opened: its entry), 'restore' (from this history: nothing to
   * record), 'link' (the same scenario, a new link: the ensemble spec changed).
   */
  record(url, scenarioText, origin) {
    this.dirty = false;
    const current = this.pending?.state.aeroprop ?? history.state?.aeroprop;
    const entry = (index, key) => ({ aeroprop: { index, key, scenario: scenarioText } });
    if (origin.kind === 'restore') {
      // The entry's address stays as it was opened (a link of the same scenario).
    } else if (origin.kind === 'edit' && current?.key === origin.key) {
      this.replaceSoon(entry(this.index, origin.key), url);
    } else if (origin.kind === 'link' || origin.kind === 'open') {
      this.flush();
      history.replaceState(entry(this.index, origin.kind === 'link' ? current?.key : origin.kind), '', url);
    } else {
      this.flush();
      this.index += 1;
      this.top = this.index;
      history.pushState(entry(this.index, origin.key ?? `load-${this.index}`), '', url);
    }
    this.refresh();
  }

  undo() {
    this.flush();
    const current = history.state?.aeroprop;
    if (this.dirty && current?.scenario) {
      this.dirty = false;
      this.restore(current.scenario);
    } else if (this.index > 0) {
      history.back();
    }
    this.refresh();
  }

  redo() {
    this.flush();
    if (this.index < this.top) history.forward();
  }

  // --- internals ---

  /**
   * Replaces the current entry, at most once every REPLACE_EVERY_MS (the browser throttles
   * history calls, and a drag shows many scenarios a second): the last one waits for the next
   * turn or for the next entry pushed.
   */
  replaceSoon(state, url) {
    this.pending = { state, url };
    if (this.replaceTimer) return;
    const since = performance.now() - (this.lastReplace ?? -Infinity);
    this.replaceTimer = setTimeout(() => this.flush(), Math.max(0, REPLACE_EVERY_MS - since));
  }

  flush() {
    clearTimeout(this.replaceTimer);
    this.replaceTimer = null;
    if (!this.pending) return;
    const { state, url } = this.pending;
    this.pending = null;
    this.lastReplace = performance.now();
    history.replaceState(state, '', url);
  }

  popped(entry) {
    if (!entry) return; // not the page's: the hashchange that follows reopens it
    this.index = entry.index;
    this.top = Math.max(this.top, this.index);
    this.dirty = false;
    this.pending = null;
    if (entry.scenario) this.restore(entry.scenario);
    else this.reopen();
    this.refresh();
  }

  key(event) {
    if (!(event.ctrlKey || event.metaKey) || event.altKey) return;
    const letter = event.key.toLowerCase();
    const redo = (letter === 'z' && event.shiftKey) || (letter === 'y' && !event.shiftKey);
    if (!redo && !(letter === 'z' && !event.shiftKey)) return;
    // Text boxes outside the scenario editor (the ensemble's JSON, the share link) keep their
    // own undo.
    const target = event.target;
    if (target instanceof Element && target.closest('textarea, #ensemble, #share-output-row')) return;
    event.preventDefault();
    if (redo) this.redo();
    else this.undo();
  }

  refresh() {
    this.buttons.undo.disabled = !(this.index > 0 || (this.dirty && history.state?.aeroprop?.scenario));
    this.buttons.redo.disabled = this.index >= this.top;
  }
}

function makeButtons(onUndo, onRedo) {
  const group = document.createElement('div');
  group.className = 'edit-history';
  group.setAttribute('role', 'group');
  group.setAttribute('aria-label', 'Edit history');
  const button = (id, text, title, onClick) => {
    const b = document.createElement('button');
    b.type = 'button';
    b.id = id;
    b.textContent = text;
    b.title = title;
    b.setAttribute('aria-keyshortcuts', id === 'undo' ? 'Control+Z' : 'Control+Shift+Z Control+Y');
    b.addEventListener('click', onClick);
    group.append(b);
    return b;
  };
  return {
    group,
    undo: button('undo', 'Undo', 'Undo the last edit (Ctrl+Z; the browser\'s Back does the same)', onUndo),
    redo: button('redo', 'Redo', 'Redo (Ctrl+Shift+Z or Ctrl+Y; the browser\'s Forward does the same)', onRedo),
  };
}

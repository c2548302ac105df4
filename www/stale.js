// The mark over the results while they do not belong to the scenario in the editor: a field
// is invalid (the editor's or the core's check), so the plots are the last good scenario's.
// A banner at the top of the results pane (sticky, so it stays in view over the plots), the
// pane dimmed (editing.css), and the pane described by the banner for assistive technology.

const MARK_ID = 'stale-mark';

function resultsPane() {
  const plots = document.getElementById('time-plots');
  return plots?.closest('.results') ?? plots?.parentElement ?? null;
}

/** Marks the results stale with `text` ("stale: fix the field Mach ..."). */
export function markStale(text) {
  const pane = resultsPane();
  if (!pane) return;
  let mark = document.getElementById(MARK_ID);
  if (!mark) {
    mark = document.createElement('p');
    mark.id = MARK_ID;
    mark.className = 'stale-mark';
    mark.setAttribute('role', 'status');
    pane.prepend(mark);
  }
  mark.textContent = text;
  mark.hidden = false;
  pane.classList.add('stale');
  pane.setAttribute('aria-describedby', MARK_ID);
}

/** The results are the editor's scenario's again. */
export function clearStale() {
  const pane = resultsPane();
  const mark = document.getElementById(MARK_ID);
  if (mark) {
    mark.hidden = true;
    mark.textContent = '';
  }
  pane?.classList.remove('stale');
  pane?.removeAttribute('aria-describedby');
}

/** Whether the results are marked stale, and the mark's text (for tests). */
export function staleState() {
  const mark = document.getElementById(MARK_ID);
  return { stale: Boolean(mark && !mark.hidden), text: mark && !mark.hidden ? mark.textContent : '' };
}

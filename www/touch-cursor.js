// A tap or a horizontal drag on a time plot moves its cursor on a touch screen, as the mouse
// does (uPlot follows only mouse events; the synchronised cursor then moves every plot and
// sets the page's instant, plots.js). Vertical drags still scroll the page: the plot's
// surface takes only horizontal panning for itself (editing.css, touch-action: pan-y).

/** Makes touches on uPlot chart `u` move its cursor. */
export function followTouch(u) {
  const move = (event) => {
    const touch = event.touches[0];
    if (!touch) return;
    const rect = u.over.getBoundingClientRect();
    const left = Math.min(rect.width, Math.max(0, touch.clientX - rect.left));
    const top = Math.min(rect.height, Math.max(0, touch.clientY - rect.top));
    u.setCursor({ left, top }, true, true);
  };
  u.over.addEventListener('touchstart', move, { passive: true });
  u.over.addEventListener('touchmove', move, { passive: true });
}

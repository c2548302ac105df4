// Sliders beside the editor's main numbers (the fuel steps' size and time, the disturbances'
// size and interval, phi1, Mach, altitude, the LQR weights): an <input type="range"> in the
// same `.field` as its number input, kept in step with it both ways. The slider carries no
// `data-path`, so the scenario is always read from the number input; moving the slider writes
// the number input and the editor runs the scenario at once (editor.js `handleInput`).
//
// A slider's span comes from its number input's `min` and `max` (the schema's limits, and the
// Mach range of the engine chosen, editor.js `syncDependentFields`), narrowed where the
// schema's range is far wider than the value:
// - a time (t, start, end of a row) ends at the scenario's duration, past which the core
//   refuses it;
// - where the range is more than RANGE_HUGE times the value's size (the LQR weights, 0 to 1e8;
//   R, 1e-8 to 1e10), a positive value gets a logarithmic slider over LOG_DECADES decades either
//   side of it and a zero (or negative) value a linear one over ZERO_SPAN above it; the span is
//   centred again on a value typed outside it, never while the slider itself is dragged.

/** The fields with a slider: their paths in the scenario JSON. */
const SLIDER_PATHS = [
  /^fuel_steps\[\d+\]\.(t_s|delta_phi)$/,
  /^elevator_disturbances\[\d+\]\.(start_s|end_s|delta_deg)$/,
  /^initial\.(phi1|mach|altitude_m)$/,
  /^controller\.(q_diag\[\d\]|r)$/,
];
const TIME_PATH = /\.(t_s|start_s|end_s)$/;
const RANGE_HUGE = 1e4;
const LOG_DECADES = 3;
const ZERO_SPAN = 10;
/** Positions of a logarithmic slider, and of a linear one whose input has no fixed step. */
const POSITIONS = 600;

export function hasSlider(path) {
  return SLIDER_PATHS.some((pattern) => pattern.test(path));
}

/** Gives every number input of `root` that should have one a slider (once). */
export function attachSliders(root) {
  for (const input of root.querySelectorAll('input[type="number"][data-path]')) {
    if (!hasSlider(input.dataset.path) || sliderOf(input)) continue;
    const slider = document.createElement('input');
    slider.type = 'range';
    slider.className = 'slider';
    slider.id = `${input.id}-slider`;
    slider.dataset.sliderFor = input.id;
    input.dataset.slider = slider.id;
    input.after(slider);
  }
}

/** The slider of a number input, or null. */
export function sliderOf(input) {
  return input.dataset.slider ? input.ownerDocument.getElementById(input.dataset.slider) : null;
}

/** The number input a slider moves, or null (not a slider). */
export function numberOf(slider) {
  return slider.dataset?.sliderFor ? slider.ownerDocument.getElementById(slider.dataset.sliderFor) : null;
}

/**
 * Puts every slider of `root` at its number input's value, its span made again (a new
 * duration, a new Mach range); with `only` (a number input), that input's slider alone.
 */
export function syncSliders(root, { durationS, only = null } = {}) {
  const sliders = only ? [sliderOf(only)] : root.querySelectorAll('input[type="range"][data-slider-for]');
  for (const slider of sliders) {
    const input = numberOf(slider);
    if (input) placeSlider(slider, input, durationS);
  }
}

/**
 * Writes the slider's value into its number input (rounded to what the field shows) and
 * returns that input.
 */
export function sliderMoved(slider) {
  const input = numberOf(slider);
  const span = JSON.parse(slider.dataset.span);
  const value = valueAt(span, Number(slider.value));
  input.value = String(value);
  slider.setAttribute('aria-valuetext', input.value);
  return input;
}

/** The span of a slider for its number input (exposed for tests): { lo, hi, log, step }. */
export function sliderSpan(input, durationS) {
  let lo = numberAttribute(input, 'min', -1e6);
  let hi = numberAttribute(input, 'max', 1e6);
  if (TIME_PATH.test(input.dataset.path) && Number.isFinite(durationS)) hi = Math.min(hi, durationS);
  const value = Number(input.value);
  const step = Number(input.step) > 0 ? Number(input.step) : null;
  const size = Number.isFinite(value) ? Math.max(Math.abs(value), 1) : 1;
  if (hi - lo <= RANGE_HUGE * size || !Number.isFinite(value)) return { lo, hi, log: false, step };
  if (value > 0) {
    lo = Math.max(lo, value / 10 ** LOG_DECADES);
    hi = Math.min(hi, value * 10 ** LOG_DECADES);
    return { lo, hi, log: lo > 0, step: null };
  }
  return { lo: Math.max(lo, value), hi: Math.min(hi, value + ZERO_SPAN), log: false, step };
}

// --- internals ---

function placeSlider(slider, input, durationS) {
  const value = Number(input.value);
  const current = slider.dataset.span ? JSON.parse(slider.dataset.span) : null;
  // A span is kept while the value is in it and its limits stand (no re-centring of a log
  // slider at each step of an arrow key).
  const fresh = sliderSpan(input, durationS);
  const keep = current?.log && fresh.log && value >= current.lo && value <= current.hi;
  const span = keep ? current : fresh;
  slider.dataset.span = JSON.stringify(span);
  slider.min = '0';
  slider.max = String(positions(span));
  slider.step = '1';
  slider.value = String(Number.isFinite(value) ? positionOf(span, value) : 0);
  slider.setAttribute('aria-valuetext', input.value);
  const label = input.closest('.field')?.querySelector(`label[for="${input.id}"]`)?.textContent.replace(/\s+/g, ' ').trim();
  slider.setAttribute('aria-label', `${label || input.dataset.path} (slider)`);
}

function positions(span) {
  if (span.log || !span.step) return POSITIONS;
  return Math.max(1, Math.round((span.hi - span.lo) / span.step));
}

function positionOf(span, value) {
  const clamped = Math.min(span.hi, Math.max(span.lo, value));
  const n = positions(span);
  const fraction = span.log
    ? Math.log(clamped / span.lo) / Math.log(span.hi / span.lo)
    : (clamped - span.lo) / (span.hi - span.lo || 1);
  return Math.round(fraction * n);
}

function valueAt(span, position) {
  const fraction = position / positions(span);
  if (span.log) return Number((span.lo * (span.hi / span.lo) ** fraction).toPrecision(3));
  const raw = span.lo + fraction * (span.hi - span.lo);
  if (span.step) return Number((span.lo + Math.round((raw - span.lo) / span.step) * span.step).toFixed(decimals(span.step)));
  return Number(raw.toPrecision(4));
}

function decimals(step) {
  const text = String(step);
  return text.includes('e-') ? Number(text.split('e-')[1]) : (text.split('.')[1]?.length ?? 0);
}

function numberAttribute(input, name, fallback) {
  const text = input.getAttribute(name);
  return text === null || text === '' || !Number.isFinite(Number(text)) ? fallback : Number(text);
}

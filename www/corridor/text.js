// The corridor in words: the legend (each reason a cell does not trim named, beside its
// hatching), the readout of one cell, and the summary the canvas is described by.
import { legendItem } from '../dom.js';
import { replaceChildren } from '../helpers.js';
import { formatNumber, modelStyle } from '../models.js';
import { cellValue, REASONS, reasonTile } from './painter.js';

export const READOUT_HINT = 'Point at the corridor, or Tab to it and use the arrow keys, to read a cell.';

/** What a richer φ1 than the largest acceleration's breaks (the core's `max_accel_bound`). */
const BOUND_WORDS = {
  margin: 'takes the margin below its minimum',
  'fuel-cap': 'is beyond the fuel cap φ1 max',
  peak: 'accelerates less',
  unstarted: 'unstarts the engine',
};

/** The legend: the value's meaning, each reason present hatched and in words, the lines and marks. */
export function fillLegend(list, { plane, choice, runs, instant }) {
  const reasons = [...new Set(plane.report.cells.flat().filter((c) => !c.trimmable).map((c) => (REASONS[c.reason] ? c.reason : 'no-trim')))];
  const t = instant[0]?.t_s;
  const value = choice === 'max_accel'
    ? `trimmable cells: the largest acceleration with the margin at least ${plane.report.margin_min} (colour bar, m/s²)`
    : 'trimmable cells: the engine\'s margin at the trim (colour bar; 0 at unstart)';
  const valueless = plane.report.cells.flat().some((c) => c.trimmable && cellValue(c, choice) === null);
  replaceChildren(list, [
    legendItem(`value ${choice}`, value),
    ...(valueless ? [legendItem('not-evaluated', 'trimmable, without this value (the Parker fit has no margin)')] : []),
    ...reasons.map((reason) => reasonItem(reason)),
    legendItem('boundary', 'boundary between trimmable and not (bisected)'),
    legendItem('iso', plane.height.field === 'q_pa' ? 'lines of constant altitude' : 'lines of constant dynamic pressure'),
    ...runs.map((model) => legendItem(`path model-${model}`, `${modelStyle(model).label} trajectory`, modelStyle(model).colour)),
    ...(runs.length ? [legendItem('instant', t === undefined ? 'the instant' : `the instant, t = ${t.toFixed(2)} s`, '#6b7280')] : []),
  ]);
}

function reasonItem(reason) {
  const li = document.createElement('li');
  li.dataset.reason = reason;
  const swatch = reasonTile(reason);
  swatch.className = 'key reason';
  swatch.setAttribute('aria-hidden', 'true');
  li.append(swatch, `not trimmable, ${REASONS[reason].text}`);
  return li;
}

/** One cell in words: where it is, whether it trims (or why not), its trim, margin, Tt4, acceleration. */
export function cellText(cell, marginMin) {
  const where = `Mach ${formatNumber(cell.mach, 4)}, q ${formatNumber(cell.q_pa / 1000, 4)} kPa, altitude ${formatNumber(cell.altitude_m / 1000, 4)} km`;
  const status = cell.trimmable ? 'trimmable' : `not trimmable: ${(REASONS[cell.reason] ?? REASONS['no-trim']).text}${cell.detail ? ` (${cell.detail})` : ''}`;
  const trim = cell.phi1 === null
    ? 'no trim'
    : `φ1 ${formatNumber(cell.phi1, 4)}, α ${formatNumber(cell.alpha_deg, 4)}°, elevator ${formatNumber(cell.delta_e_deg, 4)}°`;
  const margin = cell.margin === null ? 'margin –' : `margin ${formatNumber(cell.margin, 3)}${cell.margin_limit ? ` (${cell.margin_limit} limit)` : ''}`;
  const tt4 = `Tt4 ${cell.tt4_k === null ? '–' : `${formatNumber(cell.tt4_k, 4)} K`}`;
  const accel = cell.max_accel_m_s2 === null
    ? `no φ1 keeps the margin at least ${marginMin}`
    : `largest acceleration ${formatNumber(cell.max_accel_m_s2, 3)} m/s² at φ1 ${formatNumber(cell.max_accel_phi1, 3)}${cell.max_accel_bound ? ` (a richer φ1 ${BOUND_WORDS[cell.max_accel_bound] ?? `breaks: ${cell.max_accel_bound}`})` : ''}`;
  return `${where}: ${status}; ${trim}; ${margin}; ${tt4}; ${accel}.`;
}

/** The summary's sentences: what the corridor shows, its boundaries, each run at the instant. */
export function summarySentences(plane, corridorMs, instant) {
  const { report } = plane;
  const cells = report.cells.flat();
  const m = report.mach;
  const h = report[plane.height.field].map((v) => v * plane.height.scale);
  const first = `Flight corridor, ${report.law} flight: ${report.trimmable_cells} of ${cells.length} cells trim over Mach ${m[0]} to ${m[m.length - 1]} `
    + `and ${plane.height.symbol} ${formatNumber(h[0], 4)} to ${formatNumber(h[h.length - 1], 4)} ${plane.height.unit}.`;
  const counts = {};
  for (const c of cells) if (!c.trimmable) counts[c.reason] = (counts[c.reason] ?? 0) + 1;
  const why = Object.entries(counts).map(([reason, n]) => `${n} ${reason}`).join(', ');
  const sentences = [first];
  if (why) sentences.push(`Not trimmable: ${why}.`);
  sentences.push(`${report.boundaries.length} boundaries between trimmable and untrimmable neighbours, bisected; computed by the core in ${(corridorMs / 1000).toFixed(1)} s.`);
  for (const mark of instant) {
    if (!Number.isFinite(mark.x) || !Number.isFinite(mark.y)) continue;
    sentences.push(`The ${mark.model} run at t = ${mark.t_s.toFixed(2)} s: Mach ${formatNumber(mark.x, 4)}, ${plane.height.symbol} ${formatNumber(mark.y, 4)} ${plane.height.unit}.`);
  }
  return sentences;
}

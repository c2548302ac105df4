// The operability map in words: the flight condition it is drawn at, notes on what it leaves
// out, the legend, the text summary (the boundary at the trim point, where each path crosses,
// each run at the instant), the table of the bisected boundary, and the readout of the cell
// under the pointer. The canvas (painter.js) shows the same; this is its text alternative.
import { dataRow, legendItem } from '../dom.js';
import { replaceChildren } from '../helpers.js';
import { formatNumber, modelStyle } from '../models.js';
import { cellAt, inside } from './geometry.js';

const READOUT_HINT = 'Point at the map to read a cell\'s margin and mode.';

export class OperabilitySummary {
  constructor(section) {
    const $ = (selector) => section.querySelector(selector);
    this.condition = $('#operability-condition');
    this.note = $('#operability-note');
    this.legend = $('#operability-legend');
    this.readout = $('#operability-readout');
    this.summary = $('#operability-summary');
    this.boundaryTable = $('#operability-boundary-table');
  }

  /** The condition line while the map at `at` is being computed. */
  computing(at, result) {
    this.condition.textContent = `${conditionText(at, result)} Computing the map…`;
  }

  /** Nothing but the panel's message is shown. */
  clear() {
    this.note.hidden = true;
    this.condition.textContent = '';
    this.summary.textContent = '';
  }

  /**
   * Says what the map shows: { map, at, mapMs, trim, paths, instant, runs, result }. Returns
   * the summary's first sentence (the canvas's accessible name starts with it).
   */
  fill({ map, at, mapMs, trim, trimBoundary, paths, instant, result }) {
    this.condition.textContent = `${conditionText(at, result)} Computed by the core in ${Math.round(mapMs)} ms.`;
    const notes = mapNotes(map, trim);
    this.note.textContent = notes.join(' ');
    this.note.hidden = notes.length === 0;
    this.fillLegend(map, result.runs, instant);
    const sentences = summarySentences(map, at, trim, trimBoundary, paths, instant);
    this.summary.textContent = sentences.join(' ');
    this.fillBoundaryTable(map);
    return sentences[0];
  }

  /** The note shown, or null. */
  noteText() {
    return this.note.hidden ? null : this.note.textContent;
  }

  summaryText() {
    return this.summary.textContent;
  }

  /** The margin and mode of the cell at (px, py) with the painter's `scale`; null: the hint. */
  showReadout(scale, point) {
    const cell = point && scale ? cellAt(scale, point.x, point.y) : null;
    if (!cell) {
      this.readout.textContent = READOUT_HINT;
      return;
    }
    const { map } = scale;
    const { x, phi1, i, j } = cell;
    const margin = map.margin[i][j];
    const mode = map.mode[i][j];
    // The boundary the core bisected at the cell's x (the map's x axis is the boundary's).
    const boundary = map.boundary.phi1_unstart[j];
    // Which of the margin's two parts is the lower: the train's length or the pressure limit.
    const limit = map.margin_limit?.[i]?.[j];
    const governed = limit ? ` (${limit} limit)` : '';
    const text = mode === null ? 'not evaluated (grey: the engine model gave no finite margin here)' : `margin ${formatNumber(margin, 3)}${governed}, ${mode}`;
    const edge = boundary === null ? 'no unstart up to the top of the φ1 axis' : `boundary at φ1 ${formatNumber(boundary, 4)}`;
    const at = (v) => xText(map.plane, v);
    this.readout.textContent = `${at(x)}, φ1 ${formatNumber(phi1, 3)} — nearest cell (${at(map.x[j])}, φ1 ${formatNumber(map.phi1[i], 3)}): ${text}${edge ? `; ${edge}` : ''}.`;
  }

  // --- internals ---

  fillLegend(map, runs, instant) {
    const t = instant[0]?.t_s;
    replaceChildren(this.legend, [
      legendItem('boundary', 'unstart boundary (bisected)'),
      legendItem('trim', 'trim point'),
      ...runs.map((run) => legendItem(`path model-${run.model}`, `${modelStyle(run.model).label} path`, modelStyle(run.model).colour)),
      legendItem('instant', t === undefined ? 'the instant' : `the instant, t = ${t.toFixed(2)} s`, '#6b7280'),
      legendItem('unstarted', 'unstarted cells'),
      ...(map.failed_cells > 0 ? [legendItem('not-evaluated', 'cells not evaluated')] : []),
    ]);
    const step = (values) => formatNumber(values[1] - values[0], 2);
    const { symbol, unit } = map.plane;
    const grid = document.createElement('li');
    grid.className = 'grid-note';
    grid.textContent = `cells: the core's ${map.x.length} × ${map.phi1.length} grid (Δ${symbol} ${step(map.x)}${unit}, Δφ1 ${step(map.phi1)}); `
      + `the boundary is bisected to 1e-4 in φ1 at each ${symbol}`;
    this.legend.append(grid);
  }

  fillBoundaryTable(map) {
    const { symbol, unit } = map.plane;
    this.boundaryTable.tHead.rows[0].cells[0].textContent = unit ? `${symbol} (deg)` : `${symbol} (–)`;
    replaceChildren(this.boundaryTable.tBodies[0], map.boundary.x.map((a, k) => {
      const phi = map.boundary.phi1_unstart[k];
      return dataRow([formatNumber(a, 3), phi === null ? `above ${formatNumber(map.phi1[map.phi1.length - 1], 3)}` : phi.toFixed(4)]);
    }));
  }
}

/** What the map leaves out or cannot show. */
function mapNotes(map, trim) {
  const notes = [];
  if (!map.in_table) {
    notes.push(map.kind === 'alpha'
      ? 'Part of the α axis lies outside the inlet table at this Mach; there the table is evaluated at the nearest point of its domain.'
      : `The intake's α ${formatNumber(map.alpha_deg, 3)}° lies outside the inlet table at this Mach; the table is evaluated at the nearest point of its domain.`);
  }
  if (map.failed_cells > 0) notes.push(failedCellsNote(map));
  if (!inside(map, trim.x, trim.phi1)) notes.push(`The trim point (${xText(map.plane, trim.x)}, φ1 ${formatNumber(trim.phi1, 3)}) lies outside the map.`);
  return notes;
}

/**
 * Where the cells the core could not evaluate are (those with no mode), column by column, and
 * why as far as the map says: the core's map answer counts them (`failed_cells`) but carries no
 * reason per cell, only that the engine model returned an error or a margin that is not finite.
 */
export function failedCellsNote(map) {
  const { plane } = map;
  const columns = [];
  map.x.forEach((a, j) => {
    const rows = map.phi1.map((p, i) => (map.mode[i][j] === null ? p : null)).filter((p) => p !== null);
    if (rows.length) columns.push(`${xText(plane, a)} at φ1 ${rangeText(rows)}`);
  });
  const n = map.failed_cells;
  const shown = columns.length > 6 ? [...columns.slice(0, 6), `${columns.length - 6} more columns`] : columns;
  return `${n} cell${n > 1 ? 's' : ''} could not be evaluated (grey): ${shown.join('; ')}. There the engine model `
    + 'returned an error or a margin that is not finite; the core\'s map does not say which, cell by cell.';
}

/** A list of grid values as "a" or "a to b (n cells)". */
function rangeText(values) {
  if (values.length === 1) return formatNumber(values[0], 3);
  return `${formatNumber(values[0], 3)} to ${formatNumber(values[values.length - 1], 3)} (${values.length} cells)`;
}

/** `v` on the plane's x axis, said: "α 2.44°" or "φ2 0.1". */
function xText(plane, v) {
  return `${plane.symbol} ${formatNumber(v, plane.digits)}${plane.unit}`;
}

/** The text alternative: the boundary at the trim point's x and how far the trim point is from it. */
function summarySentences(map, at, trim, trimBoundary, paths, instant) {
  const sentences = [];
  const { plane } = map;
  const trimAt = map.kind === 'alpha' ? 'the trim angle of attack' : 'the trim stage-2 fuel';
  // The core's boundary at the trim point's x (api::map_paths): outside, no-unstart or phi1.
  const atTrim = trimBoundary.phi1;
  const where = at.kind === 'initial' ? 'On this map' : `On this map (the ${at.model} run at t = ${at.t_s.toFixed(2)} s)`;
  if (trimBoundary.kind === 'outside') {
    sentences.push(`${where} ${trimAt} ${xText(plane, trim.x)} lies outside the ${plane.symbol} axis.`);
  } else if (trimBoundary.kind === 'no-unstart') {
    sentences.push(`${where} the engine stays started up to φ1 = ${formatNumber(map.phi1[map.phi1.length - 1], 3)} at ${trimAt} ${xText(plane, trim.x)}.`);
  } else {
    const distance = atTrim - trim.phi1;
    sentences.push(`${where} the unstart boundary at ${trimAt} (${plane.symbol} = ${formatNumber(trim.x, 4)}${plane.unit}) is φ1 = ${formatNumber(atTrim, 4)}; `
      + `the trim point (φ1 = ${formatNumber(trim.phi1, 4)}) lies ${formatNumber(Math.abs(distance), 3)} ${distance >= 0 ? 'below it, inside the operable region' : 'above it, in the unstarted region'}.`);
  }
  for (const path of paths) {
    const label = modelStyle(path.model).label;
    sentences.push(path.firstAbove
      ? `The ${label} path rises above the boundary at t = ${path.firstAbove.t_s.toFixed(2)} s (${xText(plane, path.firstAbove.x)}, φ1 ${formatNumber(path.firstAbove.phi1, 3)}).`
      : `The ${label} path stays below the boundary.`);
  }
  for (const mark of instant) {
    if (!Number.isFinite(mark.x)) continue;
    const gap = mark.boundary_phi1 === null || mark.boundary_phi1 === undefined ? ''
      : `, ${formatNumber(Math.abs(mark.boundary_phi1 - mark.phi1), 2)} ${mark.phi1 <= mark.boundary_phi1 ? 'below' : 'above'} the boundary`;
    sentences.push(`At t = ${mark.t_s.toFixed(2)} s the ${modelStyle(mark.model).label} run is at ${xText(plane, mark.x)}, φ1 ${formatNumber(mark.phi1, 3)}${gap} (engine ${mark.mode}).`);
  }
  return sentences;
}

/** Where a map is, in a message. */
export function atText(at) {
  return `Mach ${formatNumber(at.mach, 4)}, h = ${formatNumber(at.altitude_m / 1000, 4)} km`;
}

/**
 * The flight condition of the map, said on the panel; the alpha map is at the instant's phi2,
 * the phi2 map at the intake's alpha (the paths move in the other one too).
 */
function conditionText(at, result) {
  const fixed = at.plane === 'phi2' ? `the intake's α = ${formatNumber(at.alpha_deg, 3)}°` : `φ2 = ${formatNumber(at.phi2, 3)}`;
  const where = `At Mach ${formatNumber(at.mach, 4)}, h = ${formatNumber(at.altitude_m / 1000, 4)} km, ${fixed}`;
  if (at.kind === 'initial') {
    const drift = result.runs.map((run) => {
      const mach = run.columns.mach;
      return `${modelStyle(run.model).label} ${formatNumber(mach[mach.length - 1], 4)}`;
    }).join(', ');
    return `${where}, the initial condition; the runs' Mach drifts as they accelerate (at the end: ${drift}), and a faster flight raises the boundary.`;
  }
  const others = result.runs.filter((run) => run.model !== at.model).map((run) => {
    const i = Math.min(at.sample, run.columns.t_s.length - 1);
    return `the ${modelStyle(run.model).label} run is at Mach ${formatNumber(run.columns.mach[i], 4)}`;
  });
  return `${where}: the ${at.model} run's flight condition at t = ${at.t_s.toFixed(2)} s, the instant${others.length ? ` (${others.join(', ')} then)` : ''}.`;
}

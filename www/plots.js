// The time histories: one uPlot chart per quantity, every model of the run overlaid in its own
// colour (models.js), cursors synchronised across charts (uPlot's cursor.sync) so that the
// cursor marks the same instant everywhere; moving it sets the page's instant (app.js,
// instant.js), which the engine view and the operability map follow.
//
// Zoom: drag across a plot to zoom its time axis in (every plot follows), double-click to see
// the whole run again. From the keyboard (each plot is a tab stop): + or = zooms in, - zooms
// out, the left and right arrows pan, 0 or Escape shows the whole run; every plot follows too.
// Legend entries are buttons: Enter or Space hides or shows a line, as a click does.
//
// Columns arrive from the core as Float64Arrays with NaN where a model does not compute a
// quantity; uPlot wants null there (a gap), and after the end of a run that stopped early.
import uPlot from './vendor/uPlot.esm.js';
import { formatNumber, modelDash, modelStyle, SHARED_COLOUR } from './models.js';
import { canvasPlugin, keyboardLegend, styledLegend, updateChart } from './plot-helpers.js';
import { followTouch } from './touch-cursor.js';

export const CURSOR_SYNC_KEY = 'aeroprop-time';

/**
 * What is plotted: the charts group the core's result columns, whose names, units and legend
 * symbols come from the core (`useColumns`, the module's `columns()`). `scale: 'k'` shows a
 * column in thousands of its unit; `shared` lines are the same for every model and drawn once;
 * `minSpan` keeps a nearly constant signal from being blown up into noise by autoscaling.
 */
export const TIME_CHARTS = [
  {
    // First: what the coupling decides (the inlet's safety margin), with its limits drawn.
    key: 'margin', title: 'Safety margin, unstart marked', minSpan: 0.02, markUnstart: true, references: true,
    lines: [{ column: 'margin' }],
  },
  { key: 'mach', title: 'Mach number', minSpan: 0.002, lines: [{ column: 'mach' }] },
  {
    key: 'altitude', title: 'Altitude and its reference', minSpan: 2,
    lines: [{ column: 'altitude_m' }, { column: 'altitude_ref_m', shared: true, dash: [6, 4] }],
  },
  {
    key: 'attitude', title: 'Angle of attack α and pitch angle θ', minSpan: 0.02,
    lines: [{ column: 'alpha_deg' }, { column: 'theta_deg', variant: 1 }],
  },
  { key: 'pitch-rate', title: 'Pitch rate q', minSpan: 0.02, lines: [{ column: 'q_deg_s' }] },
  { key: 'elevator', title: 'Elevator δe', minSpan: 0.02, lines: [{ column: 'delta_e_deg' }] },
  {
    // The demand, what the engine protection allowed (the command; the demand when it is off)
    // and what burns after the lag; the protection's active intervals shaded. Style tells the
    // three apart (dotted demand, solid or dashed command, dash-dot burning), the model's tint
    // the stage (stage 2 lighter), and the legend is a grid: a row per model and stage.
    key: 'fuel', title: 'Fuel equivalence ratio per stage: demanded, allowed and burning, protection shaded',
    minSpan: 0.02, markProtection: true, legendColumns: 3,
    lines: [
      { column: 'phi1_demand', variant: 1 },
      { column: 'phi1', variant: 0 },
      { column: 'phi1_effective', variant: 2 },
      { column: 'phi2_demand', variant: 1, tint: true },
      { column: 'phi2', variant: 0, tint: true },
      { column: 'phi2_effective', variant: 2, tint: true },
    ],
  },
  { key: 'thrust', title: 'Thrust', scale: 'k', minSpan: 0.2, lines: [{ column: 'thrust_N_per_m' }] },
  {
    key: 'moment', title: 'Pitching moment: thrust moment and total', scale: 'k', minSpan: 0.2,
    lines: [{ column: 'thrust_moment_Nm_per_m' }, { column: 'pitch_moment_Nm_per_m', variant: 1 }],
  },
  { key: 'drag', title: 'Drag', scale: 'k', minSpan: 0.2, lines: [{ column: 'drag_N_per_m' }] },
  { key: 'mass-flow', title: 'Air mass flow captured', minSpan: 0.2, lines: [{ column: 'mdot_air_kg_s_per_m' }] },
  {
    // A string column: its categories (the engine's modes, lowest first) are the core's.
    key: 'mode', title: 'Engine mode', markUnstart: true, categoryColumn: 'mode',
    lines: [{ label: 'mode', values: (run) => run.columns.mode }],
  },
];

/** The factor from a column's unit to the axis unit, and the prefix that says so. */
const SCALES = { k: { factor: 1e-3, prefix: 'k' } };

/**
 * The charts' lines with the core's symbol and the axis factor, each chart's axis unit (null
 * where the core's unit is "1", a ratio), a categorical chart's categories: TIME_CHARTS
 * completed from the core's numeric and string columns. A column the core does not list is an
 * error here rather than a silently empty plot.
 */
export function resolveCharts(columns, categoryColumns) {
  const byName = new Map(columns.map((c) => [c.name, c]));
  const categoriesOf = new Map(categoryColumns.map((c) => [c.name, c.categories]));
  return TIME_CHARTS.map((spec) => {
    if (spec.categoryColumn) {
      const categories = categoriesOf.get(spec.categoryColumn);
      if (!categories) throw new Error(`the core has no string column '${spec.categoryColumn}'`);
      return { ...spec, categories, unit: null };
    }
    const scale = SCALES[spec.scale] ?? { factor: 1, prefix: '' };
    const lines = spec.lines.map((line) => {
      if (!line.column) return line;
      const column = byName.get(line.column);
      if (!column) throw new Error(`the core has no result column '${line.column}'`);
      return { ...line, label: column.symbol, unit: column.unit, factor: scale.factor };
    });
    const units = [...new Set(lines.filter((l) => l.unit).map((l) => l.unit))];
    if (units.length > 1) throw new Error(`chart '${spec.key}' mixes the units ${units.join(', ')}`);
    const unit = units.length && units[0] !== '1' ? `${scale.prefix}${units[0]}` : null;
    return { ...spec, lines, unit };
  });
}

/**
 * A categorical chart plots each category at its index; the second model sits slightly lower
 * so that both stay visible where they agree.
 */
const CATEGORY_OFFSET = 0.08;

/** The plots' height: lower on a phone, so that the summary and the margin fit the first screen. */
function chartHeight() {
  return window.innerWidth < 600 ? 150 : 190;
}

/** The keys of the time axis (a plot focused): zoom factor, pan fraction of the view, or reset. */
const TIME_KEYS = {
  '+': { zoom: 0.5 }, '=': { zoom: 0.5 }, '-': { zoom: 2 }, _: { zoom: 2 },
  ArrowLeft: { pan: -0.25 }, ArrowRight: { pan: 0.25 }, 0: { reset: true }, Escape: { reset: true },
};
/** A zoom keeps at least this many sample intervals in view. */
const MIN_ZOOM_SAMPLES = 4;

export class TimePlots {
  /**
   * `onInstant(sampleIndex)` is called when the cursor is on a sample (the page's instant
   * ignores a sample it has already).
   */
  constructor(container, { onInstant }) {
    this.container = container;
    this.onInstant = onInstant;
    this.charts = new Map(); // key -> { spec, host, note, uplot, signature, markers, drawn }
    this.durationS = null;
    this.message = document.createElement('p');
    this.message.className = 'hint';
    this.message.hidden = true;
    container.before(this.message);
    new ResizeObserver(() => this.resize()).observe(container);
  }

  /** Builds the charts from the core's result columns (before the first `update`). */
  useColumns(columns, categoryColumns) {
    for (const spec of resolveCharts(columns, categoryColumns)) this.charts.set(spec.key, this.createCard(spec));
  }

  /**
   * Plots a simulation result (`result.runs` as the worker sends them) over the scenario's
   * whole duration, so that a run that stopped early visibly ends before the others.
   */
  update(result, { durationS, marginMin = null }) {
    this.message.hidden = true;
    this.durationS = durationS;
    this.marginMin = marginMin;
    const runs = result.runs;
    const signature = runs.map((run) => run.model).join('+');
    for (const entry of this.charts.values()) {
      const { data, series } = chartData(entry.spec, runs);
      entry.markers = markersFor(entry.spec, runs);
      entry.references = entry.spec.references ? marginReferences(marginMin) : [];
      entry.note.hidden = !series.every((_, i) => data[i + 1].every((v) => v === null));
      entry.note.textContent = 'not computed by this engine model';
      updateChart(entry, signature, data, () => this.createChart(entry, series, data));
    }
  }

  /** Says above the charts why they do not show the latest result (app.js: an error drawing it). */
  showMessage(text) {
    this.message.textContent = text;
    this.message.hidden = false;
  }

  /** What a chart shows, for tests and exports: its series labels and a copy of its data. */
  plotted(key) {
    const entry = this.charts.get(key);
    if (!entry?.uplot) return null;
    return {
      labels: entry.uplot.series.map((s) => s.label),
      data: entry.uplot.data.map((column) => Array.from(column)),
    };
  }

  /** The markers drawn on a chart at its last redraw: [{ kind, model, t_s, end_s, label }]. */
  markers(key) {
    return structuredClone(this.charts.get(key)?.drawn ?? []);
  }

  /** A chart's horizontal reference lines at its last redraw: [{ value, label, y }] (y in CSS px in the canvas). */
  references(key) {
    return structuredClone(this.charts.get(key)?.drawnReferences ?? []);
  }

  /** Where a chart's marker labels were written: [{ label, left, top, width }], CSS px in the canvas. */
  markerLabels(key) {
    const entry = this.charts.get(key);
    return entry?.uplot ? { labels: structuredClone(entry.drawnLabels ?? []), plot: plotBox(entry.uplot) } : null;
  }

  /** A chart's time axis in view ([min, max], s) and which series are shown, for tests. */
  view(key) {
    const u = this.charts.get(key)?.uplot;
    if (!u) return null;
    return { x: [u.scales.x.min, u.scales.x.max], shown: u.series.slice(1).map((s) => s.show !== false) };
  }

  /**
   * Zooms every chart's time axis by `factor` (below 1: in) about the middle of the view,
   * within the whole run; zooming out to the whole run or beyond shows the whole run.
   */
  zoomTime(factor) {
    const anchor = this.anchor();
    if (!anchor) return;
    const { min, max } = anchor.scales.x;
    const [lo, hi] = this.wholeTime(anchor);
    const t = anchor.data[0];
    const step = t.length > 1 ? t[1] - t[0] : 0;
    const span = Math.max((max - min) * factor, MIN_ZOOM_SAMPLES * step);
    if (span >= hi - lo) {
      this.resetTime();
      return;
    }
    this.showTime((min + max) / 2 - span / 2, span);
  }

  /** Moves every chart's time axis by `fraction` of the view (negative: earlier), within the run. */
  panTime(fraction) {
    const anchor = this.anchor();
    if (!anchor) return;
    const { min, max } = anchor.scales.x;
    const [lo, hi] = this.wholeTime(anchor);
    if (max - min >= hi - lo) return; // the whole run is in view
    this.showTime(min + fraction * (max - min), max - min);
  }

  /** Every chart shows the whole run again (what a double-click does). */
  resetTime() {
    for (const { uplot } of this.charts.values()) {
      if (!uplot) continue;
      const t = uplot.data[0];
      // The data's own ends: timeRange() widens them to the scenario's duration.
      uplot.setScale('x', { min: t[0], max: t[t.length - 1] });
    }
  }

  /** Moves the synchronised cursor to a sample (from the keyboard-driven instant slider). */
  moveCursorTo(sampleIndex) {
    const anchor = this.anchor();
    const t = anchor?.data[0][sampleIndex];
    // Outside a zoomed-in view the cursor would clamp to the edge and pick another instant.
    if (t === undefined || t < anchor.scales.x.min || t > anchor.scales.x.max) return;
    anchor.setCursor({ left: anchor.valToPos(t, 'x'), top: 8 }, true, true);
  }

  // --- internals ---

  anchor() {
    return this.charts.values().next().value?.uplot;
  }

  /** The time axis of the whole run: [0, the scenario's duration or the last sample]. */
  wholeTime(u) {
    const t = u.data[0];
    return [0, Math.max(t[t.length - 1], this.durationS ?? t[t.length - 1])];
  }

  /** Every chart's time axis from `start` over `span`, moved inside the whole run. */
  showTime(start, span) {
    const [lo, hi] = this.wholeTime(this.anchor());
    const min = Math.min(Math.max(start, lo), hi - span);
    for (const { uplot } of this.charts.values()) uplot?.setScale('x', { min, max: min + span });
  }

  timeKey(event) {
    const action = TIME_KEYS[event.key];
    if (!action || event.ctrlKey || event.metaKey || event.altKey) return;
    event.preventDefault();
    if (action.reset) this.resetTime();
    else if (action.zoom) this.zoomTime(action.zoom);
    else this.panTime(action.pan);
  }

  createCard(spec) {
    const card = document.createElement('figure');
    card.className = 'chart-card';
    card.dataset.chart = spec.key;
    const caption = document.createElement('figcaption');
    caption.innerHTML = `<span class="chart-title"></span> <span class="unit"></span>`;
    caption.querySelector('.chart-title').textContent = spec.title;
    caption.querySelector('.unit').textContent = spec.unit ? `(${spec.unit})` : '';
    const note = document.createElement('p');
    note.className = 'chart-note';
    note.hidden = true;
    const host = document.createElement('div');
    host.className = 'chart-host';
    // A tab stop for the keyboard's zoom (TIME_KEYS); its legend entries are tab stops too.
    host.tabIndex = 0;
    host.setAttribute('role', 'group');
    host.setAttribute('aria-label', `${spec.title}: time plot. Keys: + and − zoom the time axis, ← and → pan, 0 shows the whole run.`);
    host.addEventListener('keydown', (event) => this.timeKey(event));
    card.append(caption, note, host);
    this.container.append(card);
    return { spec, host, note, uplot: null, signature: null, markers: [], drawn: [], references: [], drawnReferences: [] };
  }

  createChart(entry, series, data) {
    const { spec } = entry;
    const isAnchor = entry === this.charts.values().next().value;
    const options = {
      width: Math.max(200, entry.host.clientWidth),
      height: chartHeight(),
      scales: {
        x: { time: false, range: (u, min, max) => this.timeRange(u, min, max) },
        y: {
          range: spec.categories
            ? () => [-0.5, spec.categories.length - 0.5]
            : (u, min, max) => paddedRange(...withReferences(min, max, entry.references), spec.minSpan),
        },
      },
      axes: [
        { label: 't (s)', labelSize: 16, size: 34 },
        spec.categories
          ? { size: 74, splits: () => spec.categories.map((_, i) => i), values: () => spec.categories }
          : { size: 62, values: (u, splits) => splits.map((v) => formatTick(v)) },
      ],
      series: [
        { label: 't (s)', value: (u, v) => (v == null ? '–' : v.toFixed(2)) },
        ...series.map((s) => ({
          label: s.label,
          stroke: s.colour,
          width: s.width ?? 1.6,
          dash: s.dash,
          class: s.model ? `model-${s.model}` : 'shared',
          spanGaps: false,
          points: { show: false },
          ...(spec.categories
            ? { paths: uPlot.paths.stepped({ align: 1 }), value: (u, v) => (v == null ? '–' : spec.categories[Math.round(v)]) }
            : { value: (u, v) => formatNumber(v, 6) }),
        })),
      ],
      cursor: {
        sync: { key: CURSOR_SYNC_KEY, scales: ['x', null] },
        y: false,
        points: { size: 6 },
      },
      legend: { live: true },
      plugins: [markerPlugin(entry)],
      hooks: isAnchor ? { setCursor: [(u) => this.cursorMoved(u.cursor.idx)] } : {},
    };
    const u = new uPlot(options, data, entry.host);
    keyboardLegend(u);
    styledLegend(u);
    if (spec.legendColumns) u.root.querySelector('.u-legend')?.classList.add(`legend-grid-${spec.legendColumns}`);
    followTouch(u);
    return u;
  }

  /** Autoscaling (min and max at the data's ends) shows the whole duration; a zoom is kept. */
  timeRange(u, min, max) {
    const t = u.data[0];
    const autoscaling = min === t[0] && max === t[t.length - 1];
    return autoscaling ? [0, Math.max(max, this.durationS ?? max)] : [min, max];
  }

  cursorMoved(index) {
    // The cursor leaving the plots is not a new instant: the views keep the last one.
    if (index === null || index === undefined) return;
    this.onInstant(index);
  }

  resize() {
    // A hidden pane (the phone's switch) has no width: the charts keep theirs until it is shown.
    if (this.container.clientWidth === 0) return;
    for (const entry of this.charts.values()) {
      const width = Math.max(200, entry.host.clientWidth);
      if (entry.uplot && (Math.abs(entry.uplot.width - width) > 1 || entry.uplot.height !== chartHeight())) {
        entry.uplot.setSize({ width, height: chartHeight() });
      }
    }
  }
}

/** uPlot's aligned data for one chart: [t, ...one array per series] and the series' styles. */
function chartData(spec, runs) {
  // All runs sample the same instants; a run that stopped early is a prefix of the longest.
  const longest = runs.reduce((a, b) => (b.columns.t_s.length > a.columns.t_s.length ? b : a), runs[0]);
  const length = longest.columns.t_s.length;
  const series = [];
  const data = [longest.columns.t_s];
  // The coupled model first, so that the uncoupled one (dashed, narrower) is drawn over it.
  const ordered = [...runs].sort((a, b) => modelStyle(a.model).order - modelStyle(b.model).order);
  for (const run of ordered) {
    const style = modelStyle(run.model);
    for (const line of spec.lines.filter((l) => !l.shared)) {
      series.push({
        label: `${line.label} ${style.label}`, model: run.model, colour: line.tint ? style.tint : style.colour,
        dash: modelDash(run.model, line.variant ?? 0), width: style.width,
      });
      data.push(spec.categories
        ? categoryValues(line.values(run), spec.categories, length, -CATEGORY_OFFSET * ordered.indexOf(run))
        : plotValues(run.columns[line.column], length, line.factor));
    }
  }
  for (const line of spec.lines.filter((l) => l.shared)) {
    series.push({ label: line.label, colour: SHARED_COLOUR, dash: line.dash, width: 1.4 });
    data.push(plotValues(longest.columns[line.column], length, line.factor));
  }
  return { data, series };
}

/** Values in the axis unit, null where the model gives NaN and past the end of the run. */
function plotValues(values, length, factor = 1) {
  const out = new Array(length).fill(null);
  if (!values) return out;
  for (let i = 0; i < values.length; i++) {
    const v = values[i];
    out[i] = Number.isFinite(v) ? v * factor : null;
  }
  return out;
}

/** Category names as their index (plus `offset`), null for names outside the categories. */
function categoryValues(names, categories, length, offset) {
  const out = new Array(length).fill(null);
  names.forEach((name, i) => {
    const level = categories.indexOf(name);
    out[i] = level < 0 ? null : level + offset;
  });
  return out;
}

/**
 * The marks of a chart: where a run stopped (every chart), on the margin chart the intervals
 * in which each model's inlet is unstarted, from the unstart event to a restart or the end of
 * the run, and on the fuel chart those in which the engine protection holds the fuel (its
 * `protection` column not `none`: one interval per limit, margin or temperature).
 */
function markersFor(spec, runs) {
  const marks = [];
  for (const run of runs) {
    const t = run.columns.t_s;
    const end = t[t.length - 1];
    if (spec.markUnstart) {
      run.events.forEach((event, i) => {
        if (event.kind !== 'unstart') return;
        const restart = run.events.slice(i + 1).find((e) => e.kind === 'restart');
        marks.push({
          kind: 'unstart', model: run.model, t_s: event.t_s, end_s: restart ? restart.t_s : end,
          label: `unstart (${run.model}) ${event.t_s.toFixed(2)} s`,
        });
      });
    }
    if (spec.markProtection) marks.push(...protectionIntervals(run));
    if (run.stopped) {
      marks.push({ kind: 'stopped', model: run.model, t_s: end, end_s: end, label: `${run.model} stopped` });
    }
  }
  return marks;
}

/** The intervals of a run's `protection` column that are not `none`, each with its limit. */
function protectionIntervals(run) {
  const t = run.columns.t_s;
  const limits = run.columns.protection ?? [];
  const marks = [];
  let start = null;
  for (let i = 0; i <= limits.length; i++) {
    const limit = limits[i];
    if (start !== null && limit !== limits[start]) {
      const end = t[Math.min(i, t.length - 1)];
      marks.push({
        kind: 'protection', limit: limits[start], model: run.model, t_s: t[start], end_s: end,
        label: `${limits[start]} limit (${run.model}) ${t[start].toFixed(2)} s`,
      });
      start = null;
    }
    if (start === null && limit !== undefined && limit !== 'none') start = i;
  }
  return marks;
}

/** The margin chart's reference lines: the unstart limit, and the protection's margin_min when it is on. */
function marginReferences(marginMin) {
  const lines = [{ value: 0, label: 'margin 0: unstart', dash: [] }];
  if (marginMin !== null && Number.isFinite(marginMin)) {
    lines.push({ value: marginMin, label: `protection margin_min ${formatNumber(marginMin, 3)}`, dash: [5, 3] });
  }
  return lines;
}

/** A data range widened to take in the reference lines (so that they are always drawn). */
function withReferences(min, max, references) {
  if (!references.length || min === null || max === null) return [min, max];
  const values = references.map((r) => r.value);
  return [Math.min(min, ...values), Math.max(max, ...values)];
}

const LABEL_LINE = 13;

/**
 * Where each marker's label goes: beside its line, inside the plot (to the left of the line
 * near the right edge, clamped at both edges), in the first row down where it overlaps no
 * label placed before it. Canvas pixels.
 */
function labelPlaces(ctx, marks, bbox, ratio) {
  const placed = [];
  const gap = 4 * ratio;
  const right = bbox.left + bbox.width;
  return marks.map((mark) => {
    const width = ctx.measureText(mark.label).width;
    const x = mark.x;
    let textX = x + gap + width > right ? x - gap - width : x + gap;
    textX = Math.max(bbox.left + gap, Math.min(textX, right - gap - width));
    let row = 0;
    const overlaps = (r) => placed.some((p) => p.row === r && textX < p.x1 + gap && textX + width > p.x0 - gap);
    while (overlaps(row)) row += 1;
    placed.push({ row, x0: textX, x1: textX + width });
    return { textX, textY: bbox.top + (LABEL_LINE + LABEL_LINE * row) * ratio };
  });
}

/** Draws an entry's markers: bands under the grid and series, lines and labels above them. */
function markerPlugin(entry) {
  const visible = (u) => {
    const { min, max } = u.scales.x;
    return entry.markers.filter((m) => m.end_s >= min && m.t_s <= max);
  };
  return canvasPlugin({
    under: (u, ctx, bbox) => {
      for (const mark of visible(u).filter((m) => m.kind === 'unstart' || m.kind === 'protection')) {
        const x0 = Math.max(bbox.left, u.valToPos(mark.t_s, 'x', true));
        const x1 = Math.min(bbox.left + bbox.width, u.valToPos(mark.end_s, 'x', true));
        ctx.fillStyle = modelStyle(mark.model).band;
        ctx.fillRect(x0, bbox.top, Math.max(x1 - x0, 1), bbox.height);
      }
    },
    over: (u, ctx, bbox, ratio) => {
      // uPlot leaves the context's alignment as its axes last set it (right-aligned on the y
      // axis): the labels' places below are their left ends.
      ctx.textAlign = 'left';
      ctx.textBaseline = 'alphabetic';
      drawReferences(entry, u, ctx, bbox, ratio);
      const shown = visible(u);
      ctx.font = `${11 * ratio}px system-ui, sans-serif`;
      // A band that began before the view is labelled at the view's left edge.
      const located = shown.map((mark) => ({ ...mark, x: Math.max(bbox.left, u.valToPos(mark.t_s, 'x', true)) }));
      const places = labelPlaces(ctx, located, bbox, ratio);
      located.forEach((mark, i) => {
        const colour = modelStyle(mark.model).colour;
        ctx.strokeStyle = colour;
        ctx.fillStyle = colour;
        ctx.lineWidth = 2 * ratio;
        ctx.setLineDash(mark.kind === 'stopped' ? [5 * ratio, 4 * ratio] : modelDash(mark.model).map((d) => d * ratio));
        if (mark.t_s >= u.scales.x.min) {
          ctx.beginPath();
          ctx.moveTo(mark.x, bbox.top);
          ctx.lineTo(mark.x, bbox.top + bbox.height);
          ctx.stroke();
        }
        ctx.fillText(mark.label, places[i].textX, places[i].textY);
      });
      entry.drawn = shown;
      entry.drawnLabels = located.map((mark, i) => ({ label: mark.label, left: places[i].textX / ratio, top: places[i].textY / ratio, width: ctx.measureText(mark.label).width / ratio }));
    },
  });
}

/** The horizontal reference lines (the margin's 0 and margin_min), labelled at the right. */
function drawReferences(entry, u, ctx, bbox, ratio) {
  entry.drawnReferences = [];
  ctx.font = `${11 * ratio}px system-ui, sans-serif`;
  for (const ref of entry.references) {
    const y = u.valToPos(ref.value, 'y', true);
    if (y < bbox.top - 0.5 || y > bbox.top + bbox.height + 0.5) continue;
    ctx.strokeStyle = '#374151';
    ctx.fillStyle = '#374151';
    ctx.lineWidth = 1.2 * ratio;
    ctx.setLineDash(ref.dash.map((d) => d * ratio));
    ctx.beginPath();
    ctx.moveTo(bbox.left, y);
    ctx.lineTo(bbox.left + bbox.width, y);
    ctx.stroke();
    const width = ctx.measureText(ref.label).width;
    const above = y - 3 * ratio > bbox.top + 10 * ratio;
    ctx.fillText(ref.label, bbox.left + bbox.width - width - 4 * ratio, above ? y - 3 * ratio : y + 11 * ratio);
    entry.drawnReferences.push({ value: ref.value, label: ref.label, y: y / ratio });
  }
}

/** A chart's plotting area in CSS pixels of its canvas. */
function plotBox(u) {
  const { left, top, width, height } = u.bbox;
  const r = uPlot.pxRatio;
  return { left: left / r, top: top / r, width: width / r, height: height / r };
}

/** Axis range with a little padding, at least `minSpan` wide around the data. */
export function paddedRange(min, max, minSpan) {
  if (min === null || max === null || !Number.isFinite(min) || !Number.isFinite(max)) return [0, 1];
  const span = Math.max(max - min, minSpan);
  const middle = (min + max) / 2;
  const [low, high] = uPlot.rangeNum(middle - span / 2, middle + span / 2, 0.08, true);
  return [low, high];
}

function formatTick(value) {
  if (value === null) return '';
  const magnitude = Math.abs(value);
  if (magnitude >= 1e5) return value.toExponential(2);
  return String(Number(value.toPrecision(6)));
}

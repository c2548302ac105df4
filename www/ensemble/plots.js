// The ensemble's plots, drawn from what the core computed (records, aggregates, bands):
// fan charts of margin, altitude, alpha and elevator over time (the core's percentile bands,
// both models overlaid in their colours), the distribution (CDF) of a chosen outcome, and the
// outcome against an input: a swept field's curve, a Monte Carlo's scatter (unstarted runs
// ringed), or a 2-D sweep's colour map with its unstart boundary (map.js). uPlot as
// in ../plots.js; every NaN of the core is null here (a gap), never drawn.
import uPlot from '../vendor/uPlot.esm.js';
import { formatNumber, modelDash, modelStyle } from '../models.js';
import { keyboardLegend, lineKey, pointKey, styledLegend } from '../plot-helpers.js';
import { replaceChildren } from '../helpers.js';
import { paddedRange } from '../plots.js';

const HEIGHT = 210;
export const MODELS = ['coupled', 'uncoupled'];
/** The fan charts: a trace signal (a result column) each, titled as the time plots are. */
const FANS = [
  { signal: 'margin', title: 'Safety margin', minSpan: 0.02 },
  { signal: 'altitude_m', title: 'Altitude', minSpan: 2 },
  { signal: 'alpha_deg', title: 'Angle of attack α', minSpan: 0.02 },
  { signal: 'delta_e_deg', title: 'Elevator δe', minSpan: 0.02 },
];

/** NaN (and anything not finite) as null, for uPlot. */
export function plotValues(values) {
  return Array.from(values, (v) => (Number.isFinite(v) ? v : null));
}

/**
 * An axis range at least 1e-4 of the values' magnitude wide: a sweep whose outcome
 * barely moves (the same to the last digits) would otherwise ask uPlot for ticks finer than
 * the values' decimals resolve, which it cannot lay out.
 */
function relativeRange(min, max, minSpan = 0) {
  const magnitude = Math.max(Math.abs(min ?? 0), Math.abs(max ?? 0));
  return paddedRange(min, max, Math.max(minSpan, 1e-4 * magnitude, 1e-9));
}

/** A uPlot chart in a captioned card appended to `container`; returns the chart. */
function chartCard(container, { key, title, unit, note, keyOf }, options, data) {
  const card = document.createElement('figure');
  card.className = 'chart-card';
  card.dataset.chart = key;
  const caption = document.createElement('figcaption');
  caption.textContent = `${title} `;
  const unitSpan = document.createElement('span');
  unitSpan.className = 'unit';
  unitSpan.textContent = unit && unit !== '1' ? `(${unit})` : '';
  caption.append(unitSpan);
  const host = document.createElement('div');
  host.className = 'chart-host';
  card.append(caption);
  if (note) {
    const p = document.createElement('p');
    p.className = 'hint';
    p.textContent = note;
    card.append(p);
  }
  card.append(host);
  container.append(card);
  const u = new uPlot({ width: Math.max(220, host.clientWidth || 360), height: HEIGHT, ...options }, data, host);
  keyboardLegend(u);
  styledLegend(u, keyOf);
  return u;
}

/**
 * Fan charts from the core's bands ({ t_s, percentiles, models: { model: { signal: { p,
 * flying } } } }), labelled from the core's columns. Returns { key: { labels, data } }.
 */
export function drawFans(container, bands, columns, totalRuns) {
  replaceChildren(container, []);
  const byName = new Map(columns.map((c) => [c.name, c]));
  const drawn = {};
  for (const fan of FANS) {
    const column = byName.get(fan.signal);
    const series = [{ label: 't (s)' }];
    const data = [Array.from(bands.t_s)];
    const fills = [];
    const flyingAtEnd = [];
    for (const model of MODELS) {
      const band = bands.models[model]?.[fan.signal];
      const flying = band ? band.flying : [];
      if (!band || !Array.from(flying).some((n) => n > 0)) continue;
      flyingAtEnd.push(`${model} ${flying[flying.length - 1]}`);
      const style = modelStyle(model);
      const first = data.length;
      // The coupled model's bands filled, the uncoupled model's outlined (its percentile
      // lines dashed and drawn over them): two fills over each other would blend into a
      // third colour that belongs to neither.
      const filled = model === 'coupled';
      bands.percentiles.forEach((p, j) => {
        const median = p === 50;
        series.push({
          label: `${column.symbol} ${model} p${p}`, stroke: style.colour,
          width: median ? style.width : filled ? 0.6 : 1, dash: median || !filled ? modelDash(model) : [3, 3],
          points: { show: false }, value: (u, v) => formatNumber(v, 5),
        });
        data.push(plotValues(band.p[j]));
      });
      // The 5-95 band lighter, the 25-75 band darker, in the model's colour.
      if (filled) fills.push({ series: [first + 4, first], fill: style.band }, { series: [first + 3, first + 1], fill: style.band });
    }
    const note = `Median (thick line), 25-75 % and 5-95 % per instant: coupled solid, its bands filled blue; uncoupled dashed orange, its bands outlined; over the runs still flying (at the end: ${flyingAtEnd.join(', ')} of ${totalRuns}).`;
    const u = chartCard(container, { key: fan.signal, title: fan.title, unit: column.unit, note }, {
      scales: { x: { time: false }, y: { range: (_, min, max) => relativeRange(min, max, fan.minSpan) } },
      axes: [{ label: 't (s)', size: 34 }, { size: 62 }],
      // Ten percentile lines would crowd a legend: the note above says what is what.
      series, bands: fills, legend: { show: false }, cursor: { y: false },
    }, data);
    drawn[fan.signal] = { labels: u.series.map((s) => s.label), data: u.data.map((c) => Array.from(c)) };
  }
  return drawn;
}

/** Each model's values of outcome `name` over the records (those that have it). */
export function outcomeValues(records, model, name) {
  const out = [];
  for (const r of records) {
    const v = name === 'unstarted' ? Number(r.outcomes?.[model]?.unstarted) : r.outcomes?.[model]?.[name];
    if (Number.isFinite(v)) out.push(v);
  }
  return out;
}

/**
 * The empirical CDF of outcome `outcome` ({ name, symbol, unit }) for both models, on the
 * union of their values (aligned data for uPlot: a step per value). Returns { labels, data }.
 */
export function drawCdf(container, records, outcome) {
  replaceChildren(container, []);
  const values = MODELS.map((m) => outcomeValues(records, m, outcome.name).sort((a, b) => a - b));
  const xs = [...new Set(values.flat())].sort((a, b) => a - b);
  const data = [xs];
  const series = [{ label: `${outcome.symbol}`, value: (u, v) => formatNumber(v, 5) }];
  MODELS.forEach((model, m) => {
    if (!values[m].length) return;
    const sorted = values[m];
    let k = 0;
    data.push(xs.map((x) => {
      while (k < sorted.length && sorted[k] <= x) k++;
      return k / sorted.length;
    }));
    series.push({
      label: `${model} (${sorted.length} runs)`, stroke: modelStyle(model).colour, width: modelStyle(model).width, dash: modelDash(model),
      paths: uPlot.paths.stepped({ align: 1 }), points: { show: false }, value: (u, v) => formatNumber(v, 3),
    });
  });
  const note = outcome.name === 'first_unstart_s' ? 'Over the runs that unstarted.' : 'Fraction of runs at or below each value.';
  const u = chartCard(container, { key: 'cdf', title: `Distribution of ${outcome.symbol}`, unit: outcome.unit, note }, {
    scales: { x: { time: false, range: (_, min, max) => relativeRange(min, max) }, y: { range: [0, 1] } },
    axes: [{ label: axisLabel(outcome), size: 40 }, { label: 'fraction of runs', size: 50 }],
    series, cursor: { y: false },
  }, data);
  return { labels: u.series.map((s) => s.label), data: u.data.map((c) => Array.from(c)) };
}

function axisLabel({ symbol, unit }) {
  return unit && unit !== '1' ? `${symbol} (${unit})` : symbol;
}

/**
 * Outcome against an input over the runs, sorted by the input: a line for a sweep, points
 * for a Monte Carlo, unstarted runs ringed in each model's colour. A click opens the run at
 * the cursor (`onPick(runIndex)`). Returns { labels, data, order } (order: run per point).
 */
export function drawVersus(container, records, { input, outcome, line, onPick, inputLabel = input.path }) {
  replaceChildren(container, []);
  const runs = records.filter((r) => Number.isFinite(r.inputs?.[input.path]))
    .sort((a, b) => a.inputs[input.path] - b.inputs[input.path] || a.index - b.index);
  const data = [runs.map((r) => r.inputs[input.path])];
  const series = [{ label: input.path, value: (u, v) => formatNumber(v, 5) }];
  for (const model of MODELS) {
    if (!runs.some((r) => r.outcomes?.[model])) continue;
    const style = modelStyle(model);
    const y = runs.map((r) => finiteOrNull(outcomeOf(r, model, outcome.name)));
    data.push(y, runs.map((r, i) => (r.outcomes?.[model]?.unstarted ? y[i] ?? 0 : null)));
    // Coupled points filled, uncoupled ones open (white inside), so that either shows where they meet.
    const open = model !== 'coupled';
    series.push({
      label: model, stroke: style.colour, width: line ? style.width : 0, dash: line ? modelDash(model) : undefined, spanGaps: false,
      points: { show: true, size: line ? 4 : open ? 6 : 5, width: 1.4, fill: open ? '#ffffff' : style.colour }, value: (u, v) => formatNumber(v, 5),
      ...(line ? {} : { paths: () => null }),
    }, {
      label: `${model} unstarted`, stroke: style.colour, width: 0, paths: () => null,
      points: { show: true, size: 11, width: 2, fill: 'rgba(255,255,255,0)' }, value: (u, v) => (v === null ? '–' : 'unstarted'),
    });
  }
  const title = `${outcome.symbol} against ${inputLabel}`;
  const note = 'Rings mark unstarted runs. Click a point to open its run in the main view.';
  // Legend keys as drawn: a ring for the unstarted marks, the line (a sweep) or the point (a Monte Carlo).
  const keyOf = (s) => {
    if (s.label.endsWith('unstarted')) return pointKey({ stroke: s._stroke, shape: 'circle', open: true });
    if (line) return lineKey({ stroke: s._stroke, width: s.width, dash: s.dash ?? [] });
    return pointKey({ stroke: s._stroke, shape: 'circle', open: !s.label.startsWith('coupled') });
  };
  const u = chartCard(container, { key: 'versus', title, unit: outcome.unit, note, keyOf }, {
    scales: { x: { time: false, range: (_, min, max) => relativeRange(min, max) }, y: { range: (_, min, max) => relativeRange(min, max) } },
    axes: [{ label: axisLabel({ symbol: inputLabel, unit: input.unit }), size: 40 }, { label: axisLabel(outcome), size: 62 }],
    series, cursor: { y: false, points: { size: 8 } },
  }, data);
  u.over.addEventListener('click', () => {
    const i = u.cursor.idx;
    if (i !== null && i !== undefined && runs[i]) onPick(runs[i].index);
  });
  return { labels: u.series.map((s) => s.label), data: u.data.map((c) => Array.from(c)), order: runs.map((r) => r.index) };
}

function outcomeOf(record, model, name) {
  const o = record.outcomes?.[model];
  if (!o) return null;
  return name === 'unstarted' ? Number(o.unstarted) : o[name];
}

function finiteOrNull(v) {
  return Number.isFinite(v) ? v : null;
}

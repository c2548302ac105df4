// The trimmed operating point and the LQR controller designed there: the trim values, the gain
// vector on [V, alpha, h, theta, q, w], the design model it was computed on, and in the complex
// plane the design model's open- and closed-loop poles beside the closed loops actually flown
// (coupled and uncoupled, docs/model.md section 7); the flown loops' margins at the elevator in
// a table and their Bode plots (magnitude and phase of the broken loop, the crossovers marked);
// with a gain schedule (`controller.schedule`), its designs' gains against Mach and each design
// point's flown margins (`schedule` of `aeroprop margins`). Every number is the core's (`handle.margins()`, `handle.loopResponses()` in the worker).
import uPlot from './vendor/uPlot.esm.js';
import { dataRow } from './dom.js';
import { replaceChildren } from './helpers.js';
import { formatNumber, modelDash, modelStyle } from './models.js';
import { canvasPlugin, keyboardLegend, pointKey, styledLegend } from './plot-helpers.js';

const TRIM_ROWS = [
  ['mach', 'Mach', 5], ['velocity_m_s', 'velocity (m/s)', 6], ['altitude_m', 'altitude (m)', 6],
  ['alpha_deg', 'α (deg)', 5], ['theta_deg', 'θ (deg)', 5], ['delta_e_deg', 'δe (deg)', 5],
  ['phi1', 'φ1', 4], ['phi2', 'φ2', 4], ['vdot_m_s2', 'V̇ left by the trim (m/s²)', 4],
  ['thrust_N_per_m', 'thrust (N/m)', 6], ['thrust_moment_Nm_per_m', 'thrust moment (N·m/m)', 6],
  ['margin', 'safety margin', 4], ['mode', 'engine mode', null],
];

/** The gain's entries: state, and the unit of K (elevator radians per unit of the state). */
const GAIN_STATES = [
  ['V', 'rad per m/s'], ['α', 'rad/rad'], ['h', 'rad/m'], ['θ', 'rad/rad'], ['q', 'rad per rad/s'], ['w', 'rad/(m·s)'],
];

const OPEN_LOOP_COLOUR = '#b3261e';
const CLOSED_LOOP_COLOUR = '#2e7d32';

/** The pole plot's sets: key, legend label, colour and marker (each drawn open, as the legend's key shows). */
const POLE_SETS = [
  ['open', 'design model, open loop ×', OPEN_LOOP_COLOUR, 'cross'],
  ['design', 'design model, closed loop ○', CLOSED_LOOP_COLOUR, 'circle'],
  ['coupled', 'flown coupled □', modelStyle('coupled').colour, 'square'],
  ['uncoupled', 'flown uncoupled △', modelStyle('uncoupled').colour, 'triangle'],
];

const DESIGN_MODEL_TEXT = {
  airframe: 'airframe only (the paper’s: thrust and thrust moment frozen at trim)',
  'with-engine': 'airframe with the engine (its thrust slopes in the design model)',
};

const BODE_HEIGHT = 170;

/** The scheduled gains plotted against Mach (index into K, label, colour); K_V is 0 by default. */
const SCHEDULE_GAINS = [
  [1, 'K α', '#1f77b4'], [2, 'K h', '#ff7f0e'], [3, 'K θ', '#2ca02c'], [4, 'K q', '#d62728'], [5, 'K w', '#9467bd'],
];
const SCHEDULE_HEIGHT = 200;

export class ControllerView {
  constructor(section) {
    this.trimTable = section.querySelector('#trim-table');
    this.gainTable = section.querySelector('#gain-table');
    this.polesTable = section.querySelector('#poles-table');
    this.riccatiNote = section.querySelector('#riccati-note');
    this.polesHost = section.querySelector('#poles-chart');
    this.polesChart = null;
    this.poles = { open: [], design: [], coupled: [], uncoupled: [] };
    this.designNote = section.querySelector('#design-model-note');
    this.marginsTable = section.querySelector('#margins-table');
    this.marginsNote = section.querySelector('#margins-note');
    this.bodeHosts = [section.querySelector('#bode-magnitude-chart'), section.querySelector('#bode-phase-chart')];
    this.bodeCharts = [null, null];
    this.bodeMarks = {};
    this.schedule = scheduleElements(section.querySelector('.controller-grid'));
    this.scheduleChart = null;
    this.message = document.createElement('p');
    this.message.className = 'hint';
    this.message.hidden = true;
    section.querySelector('h2').after(this.message);
    new ResizeObserver(() => this.resize()).observe(this.polesHost);
  }

  update(result) {
    this.message.hidden = true;
    const { trim, controller } = result;
    replaceChildren(this.trimTable.tBodies[0], TRIM_ROWS.map(([key, label, digits]) => {
      const value = trim[key];
      const text = digits === null ? String(value ?? '–') : formatNumber(value, digits);
      return tableRow(label, text, key);
    }));
    replaceChildren(this.gainTable.tBodies[0], GAIN_STATES.map(([state, unit], i) =>
      tableRow(`K ${state}`, formatNumber(controller.gain[i], 5), `gain-${i}`, unit)));
    this.riccatiNote.textContent =
      `Riccati equation solved to a relative residual of ${controller.riccati_relative_residual.toExponential(1)}.`;
    this.designNote.textContent = `Designed on: ${DESIGN_MODEL_TEXT[controller.design_model] ?? controller.design_model}.`;
    const loops = result.loops ?? { error: 'the loops were not analysed' };
    const margins = loops.margins;
    this.poles = {
      open: controller.open_loop_eigenvalues,
      design: margins?.design_poles ?? [],
      coupled: margins?.closed_loop.coupled.eigenvalues ?? [],
      uncoupled: margins?.closed_loop.uncoupled.eigenvalues ?? [],
    };
    this.fillPolesTable();
    this.drawPoles();
    this.fillMargins(margins, loops.error);
    this.drawBode(margins, loops.responses);
    this.showSchedule(margins?.schedule);
  }

  /** The schedule's designs: a table of gains and margins, and each gain against Mach relative to the first design's. */
  showSchedule(points) {
    const { box, table, note, host } = this.schedule;
    box.hidden = !points?.length;
    if (box.hidden) return;
    const cell = (v, digits = 5) => formatNumber(v ?? null, digits);
    replaceChildren(table.tBodies[0], points.map((p) => {
      const c = p.closed_loop.coupled;
      const u = p.closed_loop.uncoupled;
      return dataRow([cell(p.mach, 4), cell(p.altitude_m, 6), ...SCHEDULE_GAINS.map(([i]) => cell(p.gain[i])),
        cell(c.phase_margin_deg, 4), cell(c.delay_margin_s === null ? null : 1e3 * c.delay_margin_s, 4), cell(u.phase_margin_deg, 4)]);
    }));
    note.textContent = `${points.length} design point${points.length === 1 ? '' : 's'}, trimmed at ` +
      `${formatNumber(points[0].q_pa, 5)} Pa at the first; the gains are linear in Mach between them and held beyond ` +
      'the ends, flown in the velocity form (docs/controller.md, "Gain schedule").';
    const first = points[0].gain;
    const data = [points.map((p) => p.mach), ...SCHEDULE_GAINS.map(([i]) => points.map((p) => p.gain[i] / first[i]))];
    if (this.scheduleChart) {
      this.scheduleChart.setData(data);
      return;
    }
    this.scheduleChart = new uPlot({
      width: Math.max(220, host.clientWidth),
      height: SCHEDULE_HEIGHT,
      scales: { x: { time: false } },
      axes: [{ label: 'design Mach', labelSize: 16, size: 34 }, { label: 'K / K at the first design', labelSize: 16, size: 60 }],
      series: [{}, ...SCHEDULE_GAINS.map(([, label, stroke]) => ({ label, stroke, width: 1.5, points: { show: true, size: 6 } }))],
      cursor: { drag: { x: false, y: false } },
      legend: { live: false },
    }, data, host);
    keyboardLegend(this.scheduleChart);
  }

  fillMargins(margins, error) {
    const models = ['coupled', 'uncoupled'];
    const cell = (v, scale = 1) => formatNumber(v === null || v === undefined ? null : v * scale, 4);
    replaceChildren(this.marginsTable.tBodies[0], margins ? models.map((model) => {
      const m = margins.closed_loop[model];
      const row = dataRow([model, cell(m.gain_margin_db), cell(m.phase_margin_deg), cell(m.gain_crossover_rad_s),
        cell(m.phase_crossover_rad_s), cell(m.delay_margin_s, 1e3)]);
      row.dataset.model = model;
      return row;
    }) : []);
    if (!margins) {
      this.marginsNote.textContent = `Loop margins not available: ${error}`;
      return;
    }
    // An unstable flown loop is a result: name its eigenvalues on the right.
    const notes = models.flatMap((model) => {
      const unstable = margins.closed_loop[model].eigenvalues.filter((z) => z.re > 0);
      return unstable.length ? [`${model} loop unstable: λ = ${unstable.map(complexText).join(', ')} /s`] : [];
    });
    this.marginsNote.textContent = `${notes.length ? `${notes.join('; ')} (with K_V = 0 the speed mode is left to drift). ` : ''}` +
      'A negative gain margin is a lower one: the loop fails when its gain is reduced.';
  }

  drawBode(margins, responses) {
    const models = ['coupled', 'uncoupled'];
    if (!responses) {
      this.bodeCharts.forEach((chart) => chart?.setData([[], [], []]));
      return;
    }
    const omega = responses.coupled.omega_rad_s;
    this.bodeMarks = Object.fromEntries(models.map((model) => [model, margins?.closed_loop[model] ?? {}]));
    const data = [
      [omega, ...models.map((m) => responses[m].magnitude_db)],
      [omega, ...models.map((m) => responses[m].phase_deg)],
    ];
    data.forEach((d, i) => {
      const chart = this.bodeCharts[i];
      if (chart) {
        chart.setData(d);
        return;
      }
      const [label, reference, mark] = i === 0
        ? ['|L| (dB)', 0, 'gain_crossover_rad_s']
        : ['arg L (deg)', -180, 'phase_crossover_rad_s'];
      this.bodeCharts[i] = new uPlot({
        width: Math.max(220, this.bodeHosts[i].clientWidth),
        height: BODE_HEIGHT,
        scales: { x: { time: false, distr: 3, log: 10 } },
        axes: [
          { label: 'ω (rad/s)', labelSize: 16, size: 34 },
          { label, labelSize: 16, size: 56, ...(i === 1 ? { splits: (u) => phaseSplits(u.scales.y.min, u.scales.y.max) } : {}) },
        ],
        series: [
          {},
          ...models.map((m) => ({
            label: `${m} L(jω)`, stroke: modelStyle(m).colour, width: modelStyle(m).width, dash: modelDash(m), points: { show: false },
          })),
        ],
        cursor: { drag: { x: false, y: false } },
        legend: { live: false },
        plugins: [bodePlugin(reference, mark, () => this.bodeMarks, models)],
      }, d, this.bodeHosts[i]);
      keyboardLegend(this.bodeCharts[i]);
      styledLegend(this.bodeCharts[i]);
    });
  }

  /** Says under the title why the tables do not show the latest result (app.js: an error drawing it). */
  showMessage(text) {
    this.message.textContent = text;
    this.message.hidden = false;
  }

  fillPolesTable() {
    const sets = POLE_SETS.map(([key]) => this.poles[key]);
    const rows = Math.max(...sets.map((s) => s.length));
    const text = (z) => (z ? complexText(z) : '');
    replaceChildren(this.polesTable.tBodies[0], Array.from({ length: rows }, (_, i) => dataRow(sets.map((s) => text(s[i])))));
  }

  drawPoles() {
    // uPlot's mode 2: each series has its own x (real part) and y (imaginary part).
    const data = [null, ...POLE_SETS.map(([key]) => [this.poles[key].map((z) => z.re), this.poles[key].map((z) => z.im)])];
    if (this.polesChart) {
      this.polesChart.setData(data);
      return;
    }
    const hidden = { show: false };
    this.polesChart = new uPlot({
      mode: 2,
      width: Math.max(220, this.polesHost.clientWidth),
      height: 240,
      scales: {
        x: { time: false, range: (u, min, max) => includeZero(min, max) },
        y: { range: (u, min, max) => includeZero(min, max) },
      },
      axes: [{ label: 'Re (1/s)', labelSize: 16, size: 34 }, { label: 'Im (rad/s)', labelSize: 16, size: 56 }],
      series: [
        {},
        ...POLE_SETS.map(([, label, colour]) => ({ label, stroke: colour, fill: colour, paths: () => null, points: hidden, facets: facets() })),
      ],
      cursor: { show: false },
      legend: { live: false },
      plugins: [polesPlugin()],
    }, data, this.polesHost);
    keyboardLegend(this.polesChart);
    styledLegend(this.polesChart, (s, index) => {
      const [, , colour, marker] = POLE_SETS[index - 1];
      return pointKey({ stroke: colour, shape: marker, open: true });
    });
  }

  resize() {
    if (this.polesHost.clientWidth === 0) return; // hidden: the charts keep their size until shown
    const width = Math.max(220, this.polesHost.clientWidth);
    if (this.polesChart && Math.abs(this.polesChart.width - width) > 1) this.polesChart.setSize({ width, height: 240 });
    this.bodeCharts.forEach((chart, i) => {
      const w = Math.max(220, this.bodeHosts[i].clientWidth);
      if (chart && Math.abs(chart.width - w) > 1) chart.setSize({ width: w, height: BODE_HEIGHT });
    });
    const w = Math.max(220, this.schedule.host.clientWidth);
    if (this.scheduleChart && Math.abs(this.scheduleChart.width - w) > 1) this.scheduleChart.setSize({ width: w, height: SCHEDULE_HEIGHT });
  }
}

/** The gain schedule's block, added to the controller view's grid (hidden without a schedule). */
function scheduleElements(grid) {
  const box = document.createElement('div');
  box.className = 'schedule';
  box.id = 'schedule-view';
  box.hidden = true;
  const title = document.createElement('h3');
  title.textContent = 'Gain schedule ';
  const unit = document.createElement('span');
  unit.className = 'unit';
  unit.textContent = 'designs along the corridor, by Mach';
  title.append(unit);
  const note = document.createElement('p');
  note.className = 'hint';
  note.id = 'schedule-note';
  const host = document.createElement('div');
  host.id = 'schedule-chart';
  const table = document.createElement('table');
  table.id = 'schedule-table';
  table.className = 'compact';
  const head = ['Mach', 'altitude (m)', ...SCHEDULE_GAINS.map(([, label]) => label), 'PM coupled (deg)', 'delay coupled (ms)', 'PM uncoupled (deg)'];
  const headRow = document.createElement('tr');
  headRow.append(...head.map((text) => {
    const th = document.createElement('th');
    th.scope = 'col';
    th.textContent = text;
    return th;
  }));
  table.createTHead().append(headRow);
  table.createTBody();
  box.append(title, note, host, table);
  grid.append(box);
  return { box, table, note, host };
}

function facets() {
  return [{ scale: 'x', auto: true }, { scale: 'y', auto: true }];
}

/** Draws the axes through the origin, × for open-loop and ○ for closed-loop poles. */
function polesPlugin() {
  return canvasPlugin({
    over: (u, ctx, bbox, ratio) => {
      ctx.strokeStyle = '#9ca3af';
      ctx.lineWidth = ratio;
      const x0 = u.valToPos(0, 'x', true);
      const y0 = u.valToPos(0, 'y', true);
      ctx.beginPath();
      ctx.moveTo(x0, bbox.top);
      ctx.lineTo(x0, bbox.top + bbox.height);
      ctx.moveTo(bbox.left, y0);
      ctx.lineTo(bbox.left + bbox.width, y0);
      ctx.stroke();
      const size = 5 * ratio;
      ctx.lineWidth = 2 * ratio;
      POLE_SETS.forEach(([, , colour, marker], k) => {
        // A hidden series (its legend entry toggled off) is not drawn.
        if (!u.series[k + 1].show) return;
        const [re, im] = u.data[k + 1];
        ctx.strokeStyle = colour;
        re.forEach((r, n) => drawMarker(ctx, marker, u.valToPos(r, 'x', true), u.valToPos(im[n], 'y', true), size));
      });
    },
  });
}

/** One pole marker centred at (x, y), canvas pixels. */
function drawMarker(ctx, marker, x, y, size) {
  ctx.beginPath();
  if (marker === 'cross') {
    ctx.moveTo(x - size, y - size);
    ctx.lineTo(x + size, y + size);
    ctx.moveTo(x - size, y + size);
    ctx.lineTo(x + size, y - size);
  } else if (marker === 'circle') {
    ctx.arc(x, y, size, 0, 2 * Math.PI);
  } else if (marker === 'square') {
    ctx.rect(x - 0.8 * size, y - 0.8 * size, 1.6 * size, 1.6 * size);
  } else {
    ctx.moveTo(x, y - size);
    ctx.lineTo(x + size, y + 0.8 * size);
    ctx.lineTo(x - size, y + 0.8 * size);
    ctx.closePath();
  }
  ctx.stroke();
}

/**
 * The Bode chart's marks: the reference line (0 dB or -180 deg) and, for each model, a dashed
 * vertical line at its crossover (`mark`: gain crossover on the magnitude chart, phase
 * crossover on the phase chart) where the margin is read.
 */
function bodePlugin(reference, mark, marks, models) {
  return canvasPlugin({
    over: (u, ctx, bbox, ratio) => {
      ctx.lineWidth = ratio;
      ctx.strokeStyle = '#9ca3af';
      const y = u.valToPos(reference, 'y', true);
      if (y >= bbox.top && y <= bbox.top + bbox.height) {
        ctx.beginPath();
        ctx.moveTo(bbox.left, y);
        ctx.lineTo(bbox.left + bbox.width, y);
        ctx.stroke();
      }
      ctx.setLineDash([4 * ratio, 3 * ratio]);
      for (const model of models) {
        const w = marks()[model]?.[mark];
        if (!(w > 0)) continue;
        const x = u.valToPos(w, 'x', true);
        if (x < bbox.left || x > bbox.left + bbox.width) continue;
        ctx.strokeStyle = modelStyle(model).colour;
        ctx.beginPath();
        ctx.moveTo(x, bbox.top);
        ctx.lineTo(x, bbox.top + bbox.height);
        ctx.stroke();
      }
    },
  });
}

/**
 * The phase axis's ticks: multiples of 90 deg (of 45 on a narrow range, of 180 or 360 on a
 * wide one), about four to eight of them, so that -180 deg, where the phase margin is read,
 * is one when it is in view.
 */
export function phaseSplits(min, max) {
  if (!Number.isFinite(min) || !Number.isFinite(max) || max <= min) return [];
  const step = [45, 90, 180, 360, 720].find((s) => (max - min) / s <= 8) ?? 1440;
  const out = [];
  for (let v = Math.ceil(min / step) * step; v <= max + 1e-9; v += step) out.push(v);
  return out;
}

function complexText(z) {
  return `${formatNumber(z.re, 4)} ${z.im < 0 ? '−' : '+'} ${formatNumber(Math.abs(z.im), 4)}i`;
}

/** A range that shows the origin (the stability boundary) and a margin around the poles. */
function includeZero(min, max) {
  const low = Math.min(0, min ?? 0);
  const high = Math.max(0, max ?? 0);
  const pad = Math.max((high - low) * 0.12, 0.1);
  return [low - pad, high + pad];
}

function tableRow(label, text, key, unit) {
  const row = document.createElement('tr');
  const th = document.createElement('th');
  th.scope = 'row';
  th.textContent = label;
  const td = document.createElement('td');
  td.textContent = text;
  td.dataset.key = key;
  row.append(th, td);
  if (unit) {
    const unitCell = document.createElement('td');
    unitCell.className = 'unit';
    unitCell.textContent = unit;
    row.append(unitCell);
  }
  return row;
}

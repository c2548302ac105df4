// The trimmed operating point and the LQR controller designed there: the trim values, the gain
// vector on [V, alpha, h, theta, q, w] and the open- and closed-loop poles in the complex plane.
import uPlot from './vendor/uPlot.esm.js';
import { dataRow } from './dom.js';
import { replaceChildren } from './helpers.js';
import { formatNumber } from './models.js';
import { keyboardLegend } from './plot-helpers.js';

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

export class ControllerView {
  constructor(section) {
    this.trimTable = section.querySelector('#trim-table');
    this.gainTable = section.querySelector('#gain-table');
    this.polesTable = section.querySelector('#poles-table');
    this.riccatiNote = section.querySelector('#riccati-note');
    this.polesHost = section.querySelector('#poles-chart');
    this.polesChart = null;
    this.poles = { open: [], closed: [] };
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
    this.poles = { open: controller.open_loop_eigenvalues, closed: controller.closed_loop_eigenvalues };
    this.fillPolesTable();
    this.drawPoles();
  }

  /** Says under the title why the tables do not show the latest result (app.js: an error drawing it). */
  showMessage(text) {
    this.message.textContent = text;
    this.message.hidden = false;
  }

  fillPolesTable() {
    const { open, closed } = this.poles;
    const rows = Math.max(open.length, closed.length);
    const text = (z) => (z ? `${formatNumber(z.re, 4)} ${z.im < 0 ? '−' : '+'} ${formatNumber(Math.abs(z.im), 4)}i` : '');
    replaceChildren(this.polesTable.tBodies[0], Array.from({ length: rows }, (_, i) => dataRow([text(open[i]), text(closed[i])])));
  }

  drawPoles() {
    const { open, closed } = this.poles;
    // uPlot's mode 2: each series has its own x (real part) and y (imaginary part).
    const data = [null, [open.map((z) => z.re), open.map((z) => z.im)], [closed.map((z) => z.re), closed.map((z) => z.im)]];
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
        { label: 'open loop ×', stroke: OPEN_LOOP_COLOUR, fill: OPEN_LOOP_COLOUR, paths: () => null, points: hidden, facets: facets() },
        { label: 'closed loop ○', stroke: CLOSED_LOOP_COLOUR, fill: CLOSED_LOOP_COLOUR, paths: () => null, points: hidden, facets: facets() },
      ],
      cursor: { show: false },
      legend: { live: false },
      plugins: [polesPlugin()],
    }, data, this.polesHost);
    keyboardLegend(this.polesChart);
  }

  resize() {
    const width = Math.max(220, this.polesHost.clientWidth);
    if (this.polesChart && Math.abs(this.polesChart.width - width) > 1) this.polesChart.setSize({ width, height: 240 });
  }
}

function facets() {
  return [{ scale: 'x', auto: true }, { scale: 'y', auto: true }];
}

/** Draws the axes through the origin, × for open-loop and ○ for closed-loop poles. */
function polesPlugin() {
  return {
    hooks: {
      draw: [(u) => {
        const { ctx, bbox } = u;
        const ratio = uPlot.pxRatio;
        ctx.save();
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
        const [, open, closed] = u.data;
        ctx.strokeStyle = OPEN_LOOP_COLOUR;
        open[0].forEach((re, i) => {
          const x = u.valToPos(re, 'x', true);
          const y = u.valToPos(open[1][i], 'y', true);
          ctx.beginPath();
          ctx.moveTo(x - size, y - size);
          ctx.lineTo(x + size, y + size);
          ctx.moveTo(x - size, y + size);
          ctx.lineTo(x + size, y - size);
          ctx.stroke();
        });
        ctx.strokeStyle = CLOSED_LOOP_COLOUR;
        closed[0].forEach((re, i) => {
          ctx.beginPath();
          ctx.arc(u.valToPos(re, 'x', true), u.valToPos(closed[1][i], 'y', true), size, 0, 2 * Math.PI);
          ctx.stroke();
        });
        ctx.restore();
      }],
    },
  };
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

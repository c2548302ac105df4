// The corridor's canvas: the trimmable cells coloured by the value chosen (the margin, or the
// largest acceleration), the untrimmable ones each reason in a hatching of its own (the legend
// names them in words), the bisected boundaries, the lines of constant altitude (or q), each
// run's trajectory in its model's colour and line style with the instant marked, the cell the
// keyboard selected, the axes and the value's colour bar. It only draws what it is given
// (corridor-view.js decides what, geometry.js computes where).
import { modelDash, modelStyle } from '../models.js';
import { canvasContext, paintPlaneAxes, strokePolyline, tickText, ticks } from '../plot-helpers.js';

/** The margin's colour stops, 0 (at unstart) to 1, as the operability map's. */
const MARGIN_STOPS = [
  [0.0, [244, 170, 160]], [0.1, [248, 211, 170]], [0.3, [246, 239, 196]], [0.6, [214, 236, 210]], [1.0, [198, 222, 238]],
];
/** The acceleration's, over -1 (the most negative shown) to 1 (the most positive), 0 neutral. */
const ACCEL_STOPS = [
  [-1, [236, 150, 130]], [0, [246, 239, 196]], [0.5, [200, 230, 205]], [1, [150, 195, 228]],
];

/**
 * How each reason a cell does not trim is hatched: a dark fill and a line pattern of its own,
 * so that the reasons differ in more than colour. The words are the legend's.
 */
export const REASONS = {
  unstarted: { fill: '#3b4250', lines: 'diagonal', text: 'unstarted: the engine cannot run started at the trim' },
  'alpha-outside-inlet-table': { fill: '#5b4a6b', lines: 'cross', text: 'the trim\'s α (or Mach) lies outside the inlet table' },
  'insufficient-thrust': { fill: '#6b3f2f', lines: 'horizontal', text: 'insufficient thrust: no φ1 up to 2 holds the speed' },
  'elevator-limit': { fill: '#2f5a55', lines: 'vertical', text: 'the trim\'s elevator is beyond its 30° stop' },
  'alpha-outside-fits': { fill: '#4a5a2f', lines: 'dots', text: 'the trim\'s α lies outside the aerodynamic fits' },
  'no-trim': { fill: '#555b63', lines: 'none', text: 'no trim: the solver did not converge' },
};
const NO_VALUE_FILL = '#c9ced6';
const BOUNDARY_COLOUR = '#111827';
const ISO_COLOUR = 'rgba(17, 24, 39, 0.45)';
const AXIS_COLOUR = '#4b5563';
const PAD = { left: 56, right: 80, top: 14, bottom: 42 };

/** The value of a cell the colour shows, by the panel's choice (null: none). */
export function cellValue(cell, choice) {
  const v = choice === 'max_accel' ? cell.max_accel_m_s2 : cell.margin;
  return v === null || v === undefined || !Number.isFinite(v) ? null : v;
}

export class CorridorPainter {
  constructor(canvas, host) {
    this.canvas = canvas;
    this.host = host;
    this.patterns = new Map();
  }

  /**
   * Draws the corridor: { plane, view, choice, range (the value's colour range), segments,
   * iso, trajectories, instant, selected ({i, j} or null) }. Returns { geometry, scale }.
   */
  paint({ plane, view, choice, range, segments, iso, trajectories, instant, selected }) {
    const width = Math.max(280, Math.floor(this.host.clientWidth));
    const height = Math.round(Math.min(460, Math.max(300, width * 0.58)));
    const ctx = canvasContext(this.canvas, width, height);
    const box = { left: PAD.left, top: PAD.top, width: width - PAD.left - PAD.right, height: height - PAD.top - PAD.bottom };
    const x = (v) => box.left + ((v - view.x[0]) / (view.x[1] - view.x[0])) * box.width;
    const y = (v) => box.top + box.height - ((v - view.y[0]) / (view.y[1] - view.y[0])) * box.height;
    const invX = (px) => view.x[0] + ((px - box.left) / box.width) * (view.x[1] - view.x[0]);
    const invY = (py) => view.y[0] + ((box.top + box.height - py) / box.height) * (view.y[1] - view.y[0]);
    ctx.save();
    ctx.beginPath();
    ctx.rect(box.left, box.top, box.width, box.height);
    ctx.clip();
    this.paintCells(ctx, plane, choice, range, x, y);
    paintIso(ctx, iso, x, y);
    for (const [stroke, lineWidth] of [['rgba(255,255,255,0.85)', 5], [BOUNDARY_COLOUR, 2.4]]) {
      for (const segment of segments) strokePolyline(ctx, segment, x, y, stroke, lineWidth);
    }
    for (const path of trajectories) {
      const points = path.x.map((m, k) => [m, path.y[k]]);
      const style = modelStyle(path.model);
      strokePolyline(ctx, points, x, y, 'rgba(255,255,255,0.9)', style.width + 3);
      strokePolyline(ctx, points, x, y, style.colour, style.width, modelDash(path.model));
    }
    ctx.setLineDash([]);
    for (const mark of instant) {
      if (!Number.isFinite(mark.x) || !Number.isFinite(mark.y)) continue;
      ctx.beginPath();
      ctx.arc(x(mark.x), y(mark.y), 5.5, 0, 2 * Math.PI);
      ctx.fillStyle = modelStyle(mark.model).colour;
      ctx.strokeStyle = 'white';
      ctx.lineWidth = 2;
      ctx.fill();
      ctx.stroke();
    }
    if (selected) paintSelected(ctx, plane, selected, x, y);
    ctx.restore();
    paintAxes(ctx, box, view, x, y, plane.height.label);
    paintIsoLabels(ctx, iso, box, x, y);
    paintColourBar(ctx, box, choice, range);
    return { geometry: { box, width, height }, scale: { box, view, plane, x, y, invX, invY } };
  }

  describe(text) {
    this.canvas.setAttribute('aria-label', text);
  }

  /** A reason's pattern (cached), for the cells and the legend's swatches. */
  pattern(ctx, reason) {
    if (!this.patterns.has(reason)) this.patterns.set(reason, ctx.createPattern(reasonTile(reason), 'repeat'));
    return this.patterns.get(reason);
  }

  paintCells(ctx, plane, choice, range, x, y) {
    const { report, xEdges, yEdges } = plane;
    report.cells.forEach((row, i) => row.forEach((cell, j) => {
      const x0 = x(xEdges[j]);
      const y0 = y(yEdges[i + 1]);
      const rect = [x0, y0, x(xEdges[j + 1]) - x0 + 0.5, y(yEdges[i]) - y0 + 0.5];
      if (!cell.trimmable) {
        ctx.fillStyle = this.pattern(ctx, REASONS[cell.reason] ? cell.reason : 'no-trim');
      } else {
        const v = cellValue(cell, choice);
        ctx.fillStyle = v === null ? NO_VALUE_FILL : valueColour(v, choice, range);
      }
      ctx.fillRect(...rect);
    }));
  }
}

/** An 8 x 8 tile of a reason's fill and lines. */
export function reasonTile(reason) {
  const { fill, lines } = REASONS[reason] ?? REASONS['no-trim'];
  const tile = document.createElement('canvas');
  tile.width = 8;
  tile.height = 8;
  const t = tile.getContext('2d');
  t.fillStyle = fill;
  t.fillRect(0, 0, 8, 8);
  t.strokeStyle = 'rgba(255, 255, 255, 0.45)';
  t.fillStyle = 'rgba(255, 255, 255, 0.55)';
  t.lineWidth = 1.2;
  t.beginPath();
  const line = (a, b, c, d) => { t.moveTo(a, b); t.lineTo(c, d); };
  if (lines === 'diagonal' || lines === 'cross') { line(0, 8, 8, 0); line(-2, 2, 2, -2); line(6, 10, 10, 6); }
  if (lines === 'cross') { line(0, 0, 8, 8); line(-2, 6, 2, 10); line(6, -2, 10, 2); }
  if (lines === 'horizontal') { line(0, 2.5, 8, 2.5); line(0, 6.5, 8, 6.5); }
  if (lines === 'vertical') { line(2.5, 0, 2.5, 8); line(6.5, 0, 6.5, 8); }
  t.stroke();
  if (lines === 'dots') { t.fillRect(1, 1, 2, 2); t.fillRect(5, 5, 2, 2); }
  return tile;
}

function valueColour(v, choice, range) {
  if (choice === 'max_accel') {
    const span = Math.max(Math.abs(range[0]), Math.abs(range[1]), 1e-9);
    return stopColour(ACCEL_STOPS, Math.max(-1, Math.min(1, v / span)));
  }
  return stopColour(MARGIN_STOPS, Math.max(0, Math.min(1, v)));
}

function stopColour(stops, m) {
  let k = 0;
  while (k < stops.length - 2 && m > stops[k + 1][0]) k++;
  const [m0, c0] = stops[k];
  const [m1, c1] = stops[k + 1];
  const t = Math.max(0, Math.min(1, (m - m0) / (m1 - m0)));
  return `rgb(${c0.map((c, n) => Math.round(c + t * (c1[n] - c))).join(',')})`;
}

function paintIso(ctx, iso, x, y) {
  for (const line of iso) strokePolyline(ctx, line.points, x, y, ISO_COLOUR, 1, [3, 3]);
  ctx.setLineDash([]);
}

/** Each iso-line's label where it leaves the plot's right or top edge. */
function paintIsoLabels(ctx, iso, box, x, y) {
  ctx.save();
  ctx.font = '10px system-ui, sans-serif';
  ctx.fillStyle = '#374151';
  ctx.textBaseline = 'middle';
  ctx.textAlign = 'left';
  for (const line of iso) {
    const inside = line.points.filter(([, v]) => v !== null && y(v) >= box.top && y(v) <= box.top + box.height);
    if (!inside.length) continue;
    const [m, v] = inside[inside.length - 1];
    const px = Math.min(x(m), box.left + box.width) + 3;
    ctx.fillText(line.label, Math.min(px, box.left + box.width + 3), Math.max(box.top + 5, y(v)));
  }
  ctx.restore();
}

function paintSelected(ctx, plane, { i, j }, x, y) {
  const { xEdges, yEdges } = plane;
  const [x0, x1, y0, y1] = [x(xEdges[j]), x(xEdges[j + 1]), y(yEdges[i + 1]), y(yEdges[i])];
  for (const [stroke, lineWidth] of [['white', 4], ['#111827', 2]]) {
    ctx.strokeStyle = stroke;
    ctx.lineWidth = lineWidth;
    ctx.strokeRect(x0 + 1, y0 + 1, x1 - x0 - 2, y1 - y0 - 2);
  }
}

function paintAxes(ctx, box, view, x, y, yLabel) {
  paintPlaneAxes(ctx, box, view, {
    x, y, xLabel: 'flight Mach number M (–)', yLabel, xSpacing: 60, padBottom: PAD.bottom, colour: AXIS_COLOUR,
  });
}

function paintColourBar(ctx, box, choice, range) {
  const left = box.left + box.width + 40;
  const barWidth = 12;
  const top = box.top + 22;
  const barHeight = Math.max(60, box.height - 40);
  const [lo, hi] = choice === 'max_accel' ? symmetric(range) : [0, 1];
  const stops = choice === 'max_accel' ? ACCEL_STOPS : MARGIN_STOPS;
  ctx.save();
  const gradient = ctx.createLinearGradient(0, top + barHeight, 0, top);
  for (const [at, rgb] of stops) gradient.addColorStop(choice === 'max_accel' ? (at + 1) / 2 : at, `rgb(${rgb.join(',')})`);
  ctx.fillStyle = gradient;
  ctx.fillRect(left, top, barWidth, barHeight);
  ctx.strokeStyle = AXIS_COLOUR;
  ctx.strokeRect(left + 0.5, top + 0.5, barWidth - 1, barHeight - 1);
  ctx.fillStyle = AXIS_COLOUR;
  ctx.font = '11px system-ui, sans-serif';
  ctx.textAlign = 'left';
  ctx.textBaseline = 'bottom';
  ctx.fillText(choice === 'max_accel' ? 'm/s²' : 'margin', left - 4, top - 8);
  ctx.textBaseline = 'middle';
  const barTicks = ticks(lo, hi, 5);
  for (const v of barTicks) {
    const ty = top + barHeight - ((v - lo) / (hi - lo)) * barHeight;
    ctx.fillRect(left + barWidth, Math.round(ty), 3, 1);
    ctx.fillText(tickText(v, barTicks), left + barWidth + 4, ty);
  }
  ctx.restore();
}

/** [-s, s] around the range's largest magnitude (the acceleration's scale is centred on 0). */
export function symmetric(range) {
  const s = Math.max(Math.abs(range[0]), Math.abs(range[1]), 1e-9);
  return [-s, s];
}

// A 2-D sweep as a colour map: one cell per grid point (the first axis across, the second
// up), coloured by the chosen outcome of one model, unstarted cells hatched, and the unstart
// boundary drawn along the cell edges between unstarted and started points. A click opens
// the cell's run in the main view. Drawn on a canvas as the operability map is, with a colour
// scale (the outcome's values at its ticks) on the right and the swept fields' schema titles
// as the axes' labels.
import { canvasContext, tickText, ticks } from '../plot-helpers.js';
import { finiteExtent } from '../helpers.js';
import { formatNumber } from '../models.js';

const PAD = { left: 64, right: 96, top: 12, bottom: 40 };
/** The colour scale: its bar's width and its gap from the map (CSS px). */
const SCALE_BAR = { width: 14, gap: 14 };
const HEIGHT = 320;
/** Low to high: light yellow to dark blue, readable under the hatch and the boundary. */
const STOPS = [[255, 247, 188], [161, 218, 180], [65, 182, 196], [34, 94, 168]];

/** Draws the map; returns what it drew ({ cells: [{ index, value, unstarted }], boundary }). */
export function drawMap(canvas, records, { axes, labels = axes.map((a) => a.path), model, outcome, onPick }) {
  const [nx, ny] = [axes[0].steps, axes[1].steps];
  const width = Math.max(240, canvas.parentElement.clientWidth);
  const ctx = canvasContext(canvas, width, HEIGHT);
  const box = { left: PAD.left, top: PAD.top, width: width - PAD.left - PAD.right, height: HEIGHT - PAD.top - PAD.bottom };
  const cell = (i, j) => records[i * ny + j];
  const value = (r) => {
    const o = r?.outcomes?.[model];
    const v = outcome.name === 'unstarted' ? Number(o?.unstarted) : o?.[outcome.name];
    return Number.isFinite(v) ? v : null;
  };
  const extent = finiteExtent([records.map(value)]) ?? [0, 1];
  const [cw, ch] = [box.width / nx, box.height / ny];
  const at = (i, j) => [box.left + i * cw, box.top + box.height - (j + 1) * ch];
  const drawn = { cells: [], boundary: [] };
  for (let i = 0; i < nx; i++) {
    for (let j = 0; j < ny; j++) {
      const r = cell(i, j);
      const v = value(r);
      const [x, y] = at(i, j);
      ctx.fillStyle = v === null ? '#e5e7eb' : ramp((v - extent[0]) / (extent[1] - extent[0] || 1));
      ctx.fillRect(x, y, cw + 0.5, ch + 0.5);
      const unstarted = Boolean(r?.outcomes?.[model]?.unstarted);
      if (unstarted) hatch(ctx, x, y, cw, ch);
      drawn.cells.push({ index: r?.index, value: v, unstarted });
    }
  }
  // The boundary: every edge between a started and an unstarted neighbour.
  const unstartedAt = (i, j) => Boolean(cell(i, j)?.outcomes?.[model]?.unstarted);
  ctx.strokeStyle = '#111827';
  ctx.lineWidth = 2.5;
  ctx.beginPath();
  for (let i = 0; i < nx; i++) {
    for (let j = 0; j < ny; j++) {
      const [x, y] = at(i, j);
      if (i + 1 < nx && unstartedAt(i, j) !== unstartedAt(i + 1, j)) {
        ctx.moveTo(x + cw, y);
        ctx.lineTo(x + cw, y + ch);
        drawn.boundary.push([i, j, 'x']);
      }
      if (j + 1 < ny && unstartedAt(i, j) !== unstartedAt(i, j + 1)) {
        ctx.moveTo(x, y);
        ctx.lineTo(x + cw, y);
        drawn.boundary.push([i, j, 'y']);
      }
    }
  }
  ctx.stroke();
  axesOf(ctx, box, axes, labels);
  drawn.scale = colourScale(ctx, box, extent, outcome);
  drawn.labels = labels;
  canvas.onclick = (event) => {
    const rect = canvas.getBoundingClientRect();
    const i = Math.floor((event.clientX - rect.left - box.left) / cw);
    const j = Math.floor((box.top + box.height - (event.clientY - rect.top)) / ch);
    if (i >= 0 && i < nx && j >= 0 && j < ny && cell(i, j)) onPick(cell(i, j).index);
  };
  canvas.title = `${outcome.symbol} (${model}) from ${formatNumber(extent[0], 4)} (light) to ${formatNumber(extent[1], 4)} (dark); hatched: unstarted; click a cell to open its run`;
  return drawn;
}

function ramp(t) {
  const s = Math.max(0, Math.min(1, t)) * (STOPS.length - 1);
  const k = Math.min(STOPS.length - 2, Math.floor(s));
  const f = s - k;
  return `rgb(${STOPS[k].map((c, n) => Math.round(c + f * (STOPS[k + 1][n] - c))).join(',')})`;
}

function hatch(ctx, x, y, w, h) {
  ctx.save();
  ctx.beginPath();
  ctx.rect(x, y, w, h);
  ctx.clip();
  ctx.strokeStyle = 'rgba(17, 24, 39, 0.55)';
  ctx.lineWidth = 1;
  ctx.beginPath();
  for (let d = -h; d < w; d += 6) {
    ctx.moveTo(x + d, y + h);
    ctx.lineTo(x + d + h, y);
  }
  ctx.stroke();
  ctx.restore();
}

/**
 * The colour scale right of the map: the ramp from the lowest value (bottom) to the highest
 * (top), ticked with the outcome's values; returns the ticks drawn.
 */
function colourScale(ctx, box, extent, outcome) {
  const x = box.left + box.width + SCALE_BAR.gap;
  const [lo, hi] = extent;
  const steps = 48;
  for (let k = 0; k < steps; k++) {
    ctx.fillStyle = ramp((k + 0.5) / steps);
    ctx.fillRect(x, box.top + box.height - ((k + 1) * box.height) / steps, SCALE_BAR.width, box.height / steps + 0.5);
  }
  ctx.strokeStyle = '#6b7280';
  ctx.lineWidth = 1;
  ctx.strokeRect(x, box.top, SCALE_BAR.width, box.height);
  const values = hi > lo ? ticks(lo, hi, 5) : [lo];
  ctx.fillStyle = '#1d2733';
  ctx.font = '11px system-ui, sans-serif';
  ctx.textAlign = 'left';
  ctx.textBaseline = 'middle';
  const yOf = (v) => box.top + box.height - (hi > lo ? ((v - lo) / (hi - lo)) * box.height : box.height / 2);
  for (const v of values) {
    const y = yOf(v);
    ctx.beginPath();
    ctx.moveTo(x + SCALE_BAR.width, y);
    ctx.lineTo(x + SCALE_BAR.width + 3, y);
    ctx.stroke();
    ctx.fillText(hi > lo ? tickText(v, values) : formatNumber(v, 4), x + SCALE_BAR.width + 5, y);
  }
  ctx.save();
  ctx.translate(box.left + box.width + PAD.right - 6, box.top + box.height / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textAlign = 'center';
  ctx.textBaseline = 'bottom';
  ctx.fillText(outcome.unit && outcome.unit !== '1' ? `${outcome.symbol} (${outcome.unit})` : outcome.symbol, 0, 0);
  ctx.restore();
  return values;
}

/** Tick labels at the grid's values (round ones between the ends) and the axes' labels. */
function axesOf(ctx, box, axes, labels) {
  ctx.fillStyle = '#1d2733';
  ctx.font = '11px system-ui, sans-serif';
  const [ax, ay] = axes;
  const xAt = (v) => box.left + ((v - ax.from) / (ax.to - ax.from || 1)) * (box.width * (1 - 1 / ax.steps)) + box.width / ax.steps / 2;
  const yAt = (v) => box.top + box.height - ((v - ay.from) / (ay.to - ay.from || 1)) * (box.height * (1 - 1 / ay.steps)) - box.height / ay.steps / 2;
  const xt = ticks(Math.min(ax.from, ax.to), Math.max(ax.from, ax.to), 6);
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (const v of xt) ctx.fillText(tickText(v, xt), xAt(v), box.top + box.height + 4);
  ctx.fillText(labels[0], box.left + box.width / 2, box.top + box.height + 22);
  const yt = ticks(Math.min(ay.from, ay.to), Math.max(ay.from, ay.to), 5);
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const v of yt) ctx.fillText(tickText(v, yt), box.left - 4, yAt(v));
  ctx.save();
  ctx.translate(12, box.top + box.height / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textAlign = 'center';
  ctx.fillText(labels[1], 0, 0);
  ctx.restore();
}

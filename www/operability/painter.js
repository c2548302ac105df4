// The operability map's canvas: the margin cells in colour (unstarted ones hatched), the
// bisected unstart boundary, each run's path in its model's colour, the trim point, the instant
// on each path, the axes and the margin's colour bar. It only draws what it is given
// (operability-view.js decides what, geometry.js computes where).
//
// The cells are the core's coarse grid, the boundary is bisected finer (to 1e-4 in phi1 at each
// column's x): zoomed in, a cell straddles the boundary line. So that the picture never
// contradicts the line, the cells are painted as the boundary says wherever it is known: above
// the line (between the bisected points, joined by straight segments as the line is drawn)
// hatched as unstarted, below it in the colours of a started engine (an unstarted cell's part
// below the line in the colour of margin 0, the edge it is nearest). Cells the core could not
// evaluate are grey.
import { modelDash, modelStyle } from '../models.js';
import { canvasContext, paintPlaneAxes, strokePolyline, ticks } from '../plot-helpers.js';
import { edges } from './geometry.js';

/** Colour stops of the margin, 0 (at the edge) to 1: light, so that the paths stay readable. */
const MARGIN_STOPS = [
  [0.0, [244, 170, 160]],
  [0.1, [248, 211, 170]],
  [0.3, [246, 239, 196]],
  [0.6, [214, 236, 210]],
  [1.0, [198, 222, 238]],
];
const UNSTARTED_FILL = '#3b4250';
const UNSTARTED_HATCH = 'rgba(255, 255, 255, 0.28)';
export const NOT_EVALUATED_FILL = '#c9ced6';
const BOUNDARY_COLOUR = '#111827';
const TRIM_COLOUR = '#111827';
const AXIS_COLOUR = '#4b5563';
const GRID_COLOUR = 'rgba(17, 24, 39, 0.10)';
const PAD = { left: 54, right: 74, top: 14, bottom: 42 };

export class OperabilityPainter {
  constructor(canvas, host) {
    this.canvas = canvas;
    this.host = host;
    this.hatch = null;
  }

  /**
   * Draws the map (geometry.js planeOf's) over `view` ({ x: [lo, hi], phi1: [lo, hi] }) at the
   * host's width.
   * Returns the plot box (CSS px inside the canvas) and the scales the marks were placed with:
   * { geometry: { box, width, height }, scale: { box, view, map, x, y } }.
   */
  paint({ map, view, trim, paths, instant }) {
    const width = Math.max(260, Math.floor(this.host.clientWidth));
    const height = Math.round(Math.min(440, Math.max(280, width * 0.55)));
    const ctx = canvasContext(this.canvas, width, height);
    const box = { left: PAD.left, top: PAD.top, width: width - PAD.left - PAD.right, height: height - PAD.top - PAD.bottom };
    const x = (v) => box.left + ((v - view.x[0]) / (view.x[1] - view.x[0])) * box.width;
    const y = (phi1) => box.top + box.height - ((phi1 - view.phi1[0]) / (view.phi1[1] - view.phi1[0])) * box.height;

    ctx.save();
    ctx.beginPath();
    ctx.rect(box.left, box.top, box.width, box.height);
    ctx.clip();
    this.paintCells(ctx, map, x, y, box);
    paintGrid(ctx, box, view, x, y);
    // The boundary, with a light halo so that it reads on the dark cells too.
    for (const [stroke, lineWidth] of [['rgba(255,255,255,0.85)', 5], [BOUNDARY_COLOUR, 2.2]]) {
      strokePolyline(ctx, map.boundary.x.map((a, k) => [a, map.boundary.phi1_unstart[k]]), x, y, stroke, lineWidth);
    }
    for (const path of paths) {
      const points = path.x.map((a, k) => [a, path.phi1[k]]);
      const style = modelStyle(path.model);
      strokePolyline(ctx, points, x, y, 'rgba(255,255,255,0.9)', style.width + 3);
      strokePolyline(ctx, points, x, y, style.colour, style.width, modelDash(path.model));
    }
    diamond(ctx, x(trim.x), y(trim.phi1), 7, TRIM_COLOUR);
    for (const mark of instant) {
      if (!Number.isFinite(mark.x) || !Number.isFinite(mark.phi1)) continue;
      ctx.beginPath();
      ctx.arc(x(mark.x), y(mark.phi1), 5.5, 0, 2 * Math.PI);
      ctx.fillStyle = modelStyle(mark.model).colour;
      ctx.strokeStyle = 'white';
      ctx.lineWidth = 2;
      ctx.fill();
      ctx.stroke();
    }
    ctx.restore();
    paintAxes(ctx, box, view, x, y, map.plane.label);
    this.paintColourBar(ctx, box);
    return { geometry: { box, width, height }, scale: { box, view, map, x, y } };
  }

  /** The canvas's accessible name (the summary's first sentence says what the map shows). */
  describe(text) {
    this.canvas.setAttribute('aria-label', text);
  }

  // --- internals ---

  paintCells(ctx, map, x, y, box) {
    const cells = cellRects(map, x, y);
    for (const { rect, margin, mode } of cells) {
      if (mode === null || margin === null) continue; // not evaluated: grey, painted last
      ctx.fillStyle = mode === 'unstarted' ? this.hatchPattern(ctx) : marginColour(margin);
      ctx.fillRect(...rect);
    }
    for (const region of boundaryRegions(map, x, y, box)) {
      ctx.save();
      ctx.clip(region.above);
      ctx.fillStyle = this.hatchPattern(ctx);
      ctx.fillRect(box.left, box.top, box.width, box.height);
      ctx.restore();
      ctx.save();
      ctx.clip(region.below);
      ctx.fillStyle = marginColour(0);
      for (const { rect, mode } of cells) if (mode === 'unstarted') ctx.fillRect(...rect);
      ctx.restore();
    }
    ctx.fillStyle = NOT_EVALUATED_FILL;
    for (const { rect, margin, mode } of cells) if (mode === null || margin === null) ctx.fillRect(...rect);
  }

  hatchPattern(ctx) {
    if (!this.hatch) {
      const tile = document.createElement('canvas');
      tile.width = 8;
      tile.height = 8;
      const t = tile.getContext('2d');
      t.fillStyle = UNSTARTED_FILL;
      t.fillRect(0, 0, 8, 8);
      t.strokeStyle = UNSTARTED_HATCH;
      t.lineWidth = 1.2;
      t.beginPath();
      t.moveTo(0, 8);
      t.lineTo(8, 0);
      t.moveTo(-2, 2);
      t.lineTo(2, -2);
      t.moveTo(6, 10);
      t.lineTo(10, 6);
      t.stroke();
      this.hatch = ctx.createPattern(tile, 'repeat');
    }
    return this.hatch;
  }

  /** The margin's colour bar and the unstarted swatch, to the right of the plot. */
  paintColourBar(ctx, box) {
    const left = box.left + box.width + 12;
    const barWidth = 12;
    const top = box.top + 22;
    const swatch = 18;
    const barHeight = Math.max(60, box.height - 22 - swatch - 12);
    ctx.save();
    const gradient = ctx.createLinearGradient(0, top + barHeight, 0, top);
    for (const [at, rgb] of MARGIN_STOPS) gradient.addColorStop(at, `rgb(${rgb.join(',')})`);
    ctx.fillStyle = gradient;
    ctx.fillRect(left, top, barWidth, barHeight);
    ctx.strokeStyle = AXIS_COLOUR;
    ctx.lineWidth = 1;
    ctx.strokeRect(left + 0.5, top + 0.5, barWidth - 1, barHeight - 1);
    ctx.fillStyle = AXIS_COLOUR;
    ctx.font = '11px system-ui, sans-serif';
    ctx.textAlign = 'left';
    ctx.textBaseline = 'bottom';
    ctx.fillText('margin', left - 2, top - 8);
    ctx.textBaseline = 'middle';
    for (const m of [0, 0.25, 0.5, 0.75, 1]) {
      const ty = top + barHeight - m * barHeight;
      ctx.fillRect(left + barWidth, Math.round(ty), 3, 1);
      ctx.fillText(String(m), left + barWidth + 5, ty);
    }
    const sy = top + barHeight + 10;
    ctx.fillStyle = this.hatchPattern(ctx);
    ctx.fillRect(left, sy, barWidth, swatch);
    ctx.fillStyle = AXIS_COLOUR;
    ctx.textBaseline = 'top';
    ctx.fillText('un-', left + barWidth + 5, sy - 1);
    ctx.fillText('started', left + barWidth + 5, sy + 10);
    ctx.restore();
  }
}

/** Every cell's rectangle on the canvas ([x, y, w, h], half a pixel over to hide the seams), margin and mode. */
function cellRects(map, x, y) {
  const xEdges = edges(map.x);
  const phiEdges = edges(map.phi1);
  const cells = [];
  for (let i = 0; i < map.phi1.length; i++) {
    const y0 = y(phiEdges[i + 1]);
    const y1 = y(phiEdges[i]);
    for (let j = 0; j < map.x.length; j++) {
      const x0 = x(xEdges[j]);
      const x1 = x(xEdges[j + 1]);
      cells.push({ rect: [x0, y0, x1 - x0 + 0.5, y1 - y0 + 0.5], margin: map.margin[i][j], mode: map.mode[i][j] });
    }
  }
  return cells;
}

/**
 * The regions above and below the bisected boundary, as clip paths: one pair per run of
 * consecutive points where the boundary is known, between its first and last point (to the
 * cells' outer edge at the ends of the axis, where the first or last column's value holds).
 */
export function boundaryRegions(map, x, y, box) {
  const bx = map.boundary.x;
  const bphi = map.boundary.phi1_unstart;
  const xEdges = edges(map.x);
  const regions = [];
  let k = 0;
  while (k < bx.length) {
    if (!Number.isFinite(bphi[k])) {
      k += 1;
      continue;
    }
    const points = [];
    if (k === 0) points.push([x(xEdges[0]), y(bphi[0])]);
    while (k < bx.length && Number.isFinite(bphi[k])) {
      points.push([x(bx[k]), y(bphi[k])]);
      k += 1;
    }
    if (k === bx.length) points.push([x(xEdges[xEdges.length - 1]), y(bphi[bx.length - 1])]);
    const top = box.top - 1;
    const bottom = box.top + box.height + 1;
    regions.push({ above: regionPath(points, top), below: regionPath(points, bottom) });
  }
  return regions;
}

/** The polygon between the line through `points` and the horizontal line at `edgeY`. */
function regionPath(points, edgeY) {
  const path = new Path2D();
  path.moveTo(points[0][0], edgeY);
  for (const [px, py] of points) path.lineTo(px, py);
  path.lineTo(points[points.length - 1][0], edgeY);
  path.closePath();
  return path;
}

function paintGrid(ctx, box, view, x, y) {
  ctx.strokeStyle = GRID_COLOUR;
  ctx.lineWidth = 1;
  ctx.beginPath();
  for (const a of ticks(view.x[0], view.x[1], box.width / 70)) {
    ctx.moveTo(Math.round(x(a)) + 0.5, box.top);
    ctx.lineTo(Math.round(x(a)) + 0.5, box.top + box.height);
  }
  for (const p of ticks(view.phi1[0], view.phi1[1], box.height / 40)) {
    ctx.moveTo(box.left, Math.round(y(p)) + 0.5);
    ctx.lineTo(box.left + box.width, Math.round(y(p)) + 0.5);
  }
  ctx.stroke();
}

function paintAxes(ctx, box, view, x, y, xLabel) {
  paintPlaneAxes(ctx, box, { x: view.x, y: view.phi1 }, {
    x, y, xLabel, yLabel: 'stage-1 fuel burning φ1 (–)', xSpacing: 70, padBottom: PAD.bottom, colour: AXIS_COLOUR,
  });
}

function marginColour(margin) {
  const m = Math.max(0, Math.min(1, margin));
  let k = 0;
  while (k < MARGIN_STOPS.length - 2 && m > MARGIN_STOPS[k + 1][0]) k++;
  const [m0, c0] = MARGIN_STOPS[k];
  const [m1, c1] = MARGIN_STOPS[k + 1];
  const t = (m - m0) / (m1 - m0);
  return `rgb(${c0.map((v, n) => Math.round(v + t * (c1[n] - v))).join(',')})`;
}

function diamond(ctx, cx, cy, r, fill) {
  ctx.beginPath();
  ctx.moveTo(cx, cy - r);
  ctx.lineTo(cx + r, cy);
  ctx.lineTo(cx, cy + r);
  ctx.lineTo(cx - r, cy);
  ctx.closePath();
  ctx.fillStyle = fill;
  ctx.strokeStyle = 'white';
  ctx.lineWidth = 2;
  ctx.fill();
  ctx.stroke();
}

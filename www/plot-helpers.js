// Drawing helpers shared by the views that paint their own canvas (the operability map) and
// by the uPlot charts (the time plots, the engine's profiles, the controller's poles and Bode
// plots): a canvas sized for the screen's pixel ratio, round axis ticks, polylines with gaps,
// marks painted on a chart, new data for a chart, and the keyboard's way into uPlot's legend
// and zoom.
import uPlot from './vendor/uPlot.esm.js';

/**
 * Sizes `canvas` to `width` x `height` CSS pixels at the device's pixel ratio and returns its
 * 2-D context, cleared and scaled so that drawing is in CSS pixels.
 */
export function canvasContext(canvas, width, height) {
  const ratio = window.devicePixelRatio || 1;
  if (canvas.width !== Math.round(width * ratio) || canvas.height !== Math.round(height * ratio)) {
    canvas.width = Math.round(width * ratio);
    canvas.height = Math.round(height * ratio);
    canvas.style.width = `${width}px`;
    canvas.style.height = `${height}px`;
  }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.clearRect(0, 0, width, height);
  return ctx;
}

/** Round tick values between lo and hi, about `wanted` of them. */
export function ticks(lo, hi, wanted) {
  const raw = (hi - lo) / Math.max(2, Math.floor(wanted));
  const magnitude = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((f) => f * magnitude).find((s) => s >= raw) ?? 10 * magnitude;
  const out = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

/** A tick's label with as many decimals as the ticks' step needs. */
export function tickText(value, all) {
  const step = all.length > 1 ? Math.abs(all[1] - all[0]) : 1;
  const decimals = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return value.toFixed(decimals);
}

/** Strokes [a, b] points through the scales `x` and `y` (`dash` a canvas dash pattern); a null or non-finite point is a gap. */
export function strokePolyline(ctx, points, x, y, stroke, lineWidth, dash = []) {
  ctx.strokeStyle = stroke;
  ctx.lineWidth = lineWidth;
  ctx.lineJoin = 'round';
  ctx.lineCap = dash.length ? 'butt' : 'round';
  ctx.setLineDash(dash);
  ctx.beginPath();
  let open = false;
  for (const [a, p] of points) {
    if (a === null || p === null || !Number.isFinite(a) || !Number.isFinite(p)) {
      open = false;
      continue;
    }
    if (open) ctx.lineTo(x(a), y(p));
    else ctx.moveTo(x(a), y(p));
    open = true;
  }
  ctx.stroke();
}

/**
 * A uPlot plugin that paints on a chart's canvas: `under(u, ctx, bbox, ratio)` once the canvas
 * is cleared (below the grid and the series), `over(...)` once they are drawn; each between a
 * save and a restore of the context. `ratio` is canvas pixels per CSS pixel (uPlot.pxRatio),
 * `bbox` the plotting area in canvas pixels.
 */
export function canvasPlugin({ under = null, over = null }) {
  const hook = (paint) => [(u) => {
    const { ctx, bbox } = u;
    ctx.save();
    paint(u, ctx, bbox, uPlot.pxRatio);
    ctx.restore();
  }];
  return { hooks: { ...(under ? { drawClear: hook(under) } : {}), ...(over ? { draw: hook(over) } : {}) } };
}

/**
 * Shows `data` in `chart.uplot`, made anew by `create()` when there is none or its series
 * changed (`signature` names them: the models drawn).
 */
export function updateChart(chart, signature, data, create) {
  if (chart.uplot && chart.signature === signature) {
    chart.uplot.setData(data);
  } else {
    chart.uplot?.destroy();
    chart.uplot = create();
    chart.signature = signature;
  }
}

/**
 * Makes a uPlot chart's legend entries reachable from the keyboard: each series' entry (the
 * label uPlot toggles on a click) is a focusable toggle button, Enter or Space doing what a
 * click does (hide or show the line), aria-pressed saying whether the line is shown. Call it
 * after each `new uPlot(...)`.
 */
export function keyboardLegend(u) {
  const rows = [...u.root.querySelectorAll('.u-legend tr.u-series')];
  // The x series has a row only in a live legend of aligned data; the others always have one.
  const first = rows.length - (u.series.length - 1);
  rows.forEach((row, r) => {
    const index = r - first + 1;
    if (index < 1) return;
    const label = row.querySelector('th');
    if (!label) return;
    const sync = () => label.setAttribute('aria-pressed', String(u.series[index].show !== false));
    label.tabIndex = 0;
    label.setAttribute('role', 'button');
    label.title = 'Enter, Space or a click hides or shows this line';
    sync();
    label.addEventListener('click', sync); // after uPlot's own click handler
    label.addEventListener('keydown', (event) => {
      if (event.key !== 'Enter' && event.key !== ' ') return;
      event.preventDefault();
      label.click();
    });
  });
}

const SVG_NS = 'http://www.w3.org/2000/svg';

/**
 * A legend key that shows a line as drawn: its colour, width and dash pattern (uPlot's own
 * legend marker is a square with a border style, which cannot show a dash pattern). `dash` in
 * CSS pixels, [] for a solid line.
 */
export function lineKey({ stroke, width = 1.6, dash = [] }) {
  const svg = document.createElementNS(SVG_NS, 'svg');
  svg.setAttribute('class', 'line-key');
  svg.setAttribute('width', '28');
  svg.setAttribute('height', '10');
  svg.setAttribute('aria-hidden', 'true');
  const line = document.createElementNS(SVG_NS, 'line');
  for (const [name, value] of [['x1', 1], ['y1', 5], ['x2', 27], ['y2', 5], ['stroke', stroke], ['stroke-width', width]]) {
    line.setAttribute(name, String(value));
  }
  if (dash.length) line.setAttribute('stroke-dasharray', dash.join(' '));
  svg.append(line);
  return svg;
}

/**
 * A point key for a legend: `shape` 'square', 'triangle', 'circle' or 'cross', open (stroked)
 * or filled, as a scatter plot draws it.
 */
export function pointKey({ stroke, shape = 'square', open = false }) {
  const svg = document.createElementNS(SVG_NS, 'svg');
  svg.setAttribute('class', 'line-key');
  svg.setAttribute('width', '14');
  svg.setAttribute('height', '12');
  svg.setAttribute('aria-hidden', 'true');
  const paths = {
    square: 'M3 2h8v8H3z', triangle: 'M7 1.5L12 10.5H2z', circle: 'M7 2a4 4 0 1 0 0.01 0z', cross: 'M3 2l8 8M11 2l-8 8',
  };
  const path = document.createElementNS(SVG_NS, 'path');
  path.setAttribute('d', paths[shape] ?? paths.square);
  path.setAttribute('stroke', stroke);
  path.setAttribute('stroke-width', '1.6');
  path.setAttribute('fill', open || shape === 'cross' ? 'none' : stroke);
  svg.append(path);
  return svg;
}

/**
 * Replaces each series' square marker in a uPlot legend by a key from `keyOf(series, index)`
 * (lineKey, pointKey, or null to keep uPlot's). Call it after each `new uPlot(...)`; the
 * default key is the series' line as drawn.
 */
export function styledLegend(u, keyOf = (s) => lineKey({ stroke: s._stroke ?? s.stroke, width: s.width, dash: s.dash ?? [] })) {
  const rows = [...u.root.querySelectorAll('.u-legend tr.u-series')];
  const first = rows.length - (u.series.length - 1);
  rows.forEach((row, r) => {
    const index = r - first + 1;
    if (index < 1) return;
    const marker = row.querySelector('.u-marker');
    const series = u.series[index];
    const stroke = typeof series.stroke === 'function' ? series.stroke(u, index) : series.stroke;
    const key = marker && keyOf({ ...series, _stroke: stroke }, index);
    if (!key) return;
    marker.replaceWith(key);
  });
}

/**
 * The frame, the ticks and the axis titles of a canvas plane (the operability map, the
 * corridor): `view` is {x: [lo, hi], y: [lo, hi]} in the scales' units, `x` and `y` the
 * scales, ticks about every `xSpacing` px along x and 40 px along y; the x title sits in the
 * bottom padding `padBottom`.
 */
export function paintPlaneAxes(ctx, box, view, { x, y, xLabel, yLabel, xSpacing, padBottom, colour }) {
  ctx.save();
  ctx.strokeStyle = colour;
  ctx.fillStyle = colour;
  ctx.lineWidth = 1;
  ctx.strokeRect(box.left + 0.5, box.top + 0.5, box.width - 1, box.height - 1);
  ctx.font = '11px system-ui, sans-serif';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  const xTicks = ticks(view.x[0], view.x[1], box.width / xSpacing);
  for (const a of xTicks) {
    ctx.fillRect(Math.round(x(a)), box.top + box.height, 1, 4);
    ctx.fillText(tickText(a, xTicks), x(a), box.top + box.height + 6);
  }
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  const yTicks = ticks(view.y[0], view.y[1], box.height / 40);
  for (const v of yTicks) {
    ctx.fillRect(box.left - 4, Math.round(y(v)), 4, 1);
    ctx.fillText(tickText(v, yTicks), box.left - 6, y(v));
  }
  ctx.font = '12px system-ui, sans-serif';
  ctx.fillStyle = '#1d2733';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'bottom';
  ctx.fillText(xLabel, box.left + box.width / 2, box.top + box.height + padBottom - 4);
  ctx.translate(14, box.top + box.height / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = 'middle';
  ctx.fillText(yLabel, 0, 0);
  ctx.restore();
}

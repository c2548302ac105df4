// The corridor's layout, with no drawing and no DOM: its plane (flight Mach across, dynamic
// pressure in kPa or altitude in km up), the cells' edges, the bisected boundaries as short
// segments on the cell edges they cross, the lines of constant altitude (or of constant q on an
// altitude axis), each run's trajectory and the instant on it, and the cell under a point.
import { edges } from '../operability/geometry.js';

/** The height axis: which field of a cell and of a path it is, its scale to the axis, its label. */
const HEIGHT_AXES = {
  q_pa: { field: 'q_pa', scale: 1e-3, label: 'dynamic pressure q (kPa)', symbol: 'q', unit: 'kPa' },
  altitude_m: { field: 'altitude_m', scale: 1e-3, label: 'altitude h (km)', symbol: 'h', unit: 'km' },
};

/**
 * The plane of a corridor report: `x` the Mach axis, `y` the height axis (axis units), their
 * cell edges, and `height` the entry of HEIGHT_AXES.
 */
export function planeOf(report) {
  const height = HEIGHT_AXES[report.height_axis];
  const y = report[height.field].map((v) => v * height.scale);
  return { report, height, x: report.mach, y, xEdges: edges(report.mach), yEdges: edges(y) };
}

/** The view: the cells' outer edges. */
export function viewOf(plane) {
  const { xEdges, yEdges } = plane;
  return { x: [xEdges[0], xEdges[xEdges.length - 1]], y: [yEdges[0], yEdges[yEdges.length - 1]] };
}

/**
 * Each bisected boundary as a segment [[x0, y0], [x1, y1]] on the plane: a boundary along Mach
 * lies between two cells of a row, drawn across that row's height at the bisected Mach; one
 * along the height axis across its column's width at the bisected height.
 */
export function boundarySegments(plane) {
  const { report, height, xEdges, yEdges } = plane;
  return report.boundaries.map((b) => {
    const [i, j] = b.from;
    if (b.along === 'mach') return [[b.mach, yEdges[i]], [b.mach, yEdges[i + 1]]];
    const v = b[height.field] * height.scale;
    return [[xEdges[j], v], [xEdges[j + 1], v]];
  });
}

/**
 * q / M^2 against altitude from the cells (q = rho V^2 / 2 with V = M a, so that q / M^2 =
 * rho a^2 / 2 depends on the altitude alone): [{ h, logK }] sorted by altitude, for the lines
 * of constant altitude (or q) without the atmosphere in the page.
 */
function altitudeTable(report) {
  const points = report.cells.flat().map((c) => ({ h: c.altitude_m, logK: Math.log(c.q_pa / (c.mach * c.mach)) }))
    .filter((p) => Number.isFinite(p.h) && Number.isFinite(p.logK))
    .sort((a, b) => a.h - b.h);
  return points.filter((p, k) => k === 0 || p.h - points[k - 1].h > 1e-6);
}

/** Linear interpolation of `ys` over increasing `xs` at v (null outside). */
function interpolate(xs, ys, v) {
  if (!(v >= xs[0] && v <= xs[xs.length - 1])) return null;
  let k = 0;
  while (k < xs.length - 2 && v > xs[k + 1]) k++;
  const t = (v - xs[k]) / (xs[k + 1] - xs[k]);
  return ys[k] + t * (ys[k + 1] - ys[k]);
}

/**
 * The iso-lines the axes allow: on a q axis, lines of constant altitude every `step` km
 * (q = M^2 K(h), K interpolated in its logarithm between the cells' altitudes); on an altitude
 * axis, lines of constant q. [{ value, label, points: [[x, y]] }], inside the cells' altitudes.
 */
export function isoLines(plane, count = 24) {
  const table = altitudeTable(plane.report);
  if (table.length < 2) return [];
  const hs = table.map((p) => p.h);
  const logKs = table.map((p) => p.logK);
  const [x0, x1] = [plane.x[0], plane.x[plane.x.length - 1]];
  const machs = Array.from({ length: count + 1 }, (_, k) => x0 + ((x1 - x0) * k) / count);
  if (plane.height.field === 'q_pa') {
    return roundValues(hs[0] / 1000, hs[hs.length - 1] / 1000, 5).map((km) => {
      const logK = interpolate(hs, logKs, km * 1000);
      return { value: km, label: `${km} km`, points: machs.map((m) => [m, (m * m * Math.exp(logK)) / 1000]) };
    });
  }
  // Altitude axis: h where K(h) = q / M^2 (K falls with altitude: the table reversed).
  const rev = { logK: [...logKs].reverse(), h: [...hs].reverse() };
  const qs = plane.report.cells.flat().map((c) => c.q_pa / 1000);
  return roundValues(Math.min(...qs), Math.max(...qs), 20).map((kpa) => ({
    value: kpa,
    label: `${kpa} kPa`,
    points: machs.map((m) => {
      const h = interpolate(rev.logK, rev.h, Math.log((kpa * 1000) / (m * m)));
      return [m, h === null ? null : h / 1000];
    }),
  }));
}

/** Multiples of `step` in [lo, hi] (at most eight: a wider step beyond). */
function roundValues(lo, hi, step) {
  let s = step;
  while ((hi - lo) / s > 8) s *= 2;
  const out = [];
  for (let v = Math.ceil(lo / s) * s; v <= hi; v += s) out.push(v);
  return out;
}

/** A run's trajectory on the plane from the core's path ({model, t_s, mach, q_pa, altitude_m}). */
export function trajectoryOf(path, plane) {
  const { field, scale } = plane.height;
  const y = Array.from(path[field], (v) => (v === null || !Number.isFinite(v) ? null : v * scale));
  return { model: path.model, x: Array.from(path.mach, (v) => (Number.isFinite(v) ? v : null)), y };
}

/** Each run's point at `sample` (a sample of the longest run; a shorter run's last one). */
export function instantMarks(paths, trajectories, sample) {
  if (sample === null) return [];
  return paths.map((path, k) => {
    const i = Math.min(sample, path.t_s.length - 1);
    return { model: path.model, sample: i, t_s: path.t_s[i], x: trajectories[k].x[i], y: trajectories[k].y[i] };
  });
}

/** The cell under (px, py), CSS px in the canvas, with the painter's `scale`: { i, j }, or null outside. */
export function cellAt(scale, px, py) {
  const { box, plane } = scale;
  if (px < box.left || px > box.left + box.width || py < box.top || py > box.top + box.height) return null;
  const j = bin(plane.xEdges, scale.invX(px));
  const i = bin(plane.yEdges, scale.invY(py));
  return i === null || j === null ? null : { i, j };
}

function bin(edgeValues, v) {
  for (let k = 0; k < edgeValues.length - 1; k++) if (v >= edgeValues[k] && v <= edgeValues[k + 1]) return k;
  return null;
}

// The operability map's layout, with no drawing and no DOM: the plane a map covers (alpha x phi1
// or phi2 x phi1), each run's path through it with the core's findings against the boundary
// (api::map_paths), the instant on it, the views ("around the paths" or the whole map), and
// the cell under a point.
import { finiteExtent } from '../helpers.js';

/**
 * The two planes: which map field is the x axis, which result column a run's x coordinate
 * is, how the axis is said, and the smallest span of the view "around the paths" (so that a
 * steady run is not blown up; on the phi2 axis ten of the map's 41 columns over 0 to 1, so that
 * the boundary's slope in phi2 shows beside a path that moves by hundredths).
 */
export const PLANES = {
  alpha: {
    axis: 'alpha_deg', column: 'intake_alpha_deg', symbol: 'α', unit: '°', digits: 3,
    label: 'angle of attack at the intake α (deg)', minSpan: 1.5,
  },
  phi2: {
    axis: 'phi2', column: 'phi2_effective', symbol: 'φ2', unit: '', digits: 3,
    label: 'stage-2 fuel burning φ2 (–)', minSpan: 0.25,
  },
};
const MIN_PHI1_SPAN = 0.08;

/**
 * The core's map of either plane as the views draw it: `x` its x axis, `boundary.x` the
 * boundary's points on it, `plane` the entry of PLANES.
 */
export function planeOf(map) {
  const kind = map.x_axis === 'phi2' ? 'phi2' : 'alpha';
  const plane = PLANES[kind];
  return {
    ...map, kind, plane, x: map[plane.axis],
    boundary: { x: map.boundary[plane.axis], phi1_unstart: map.boundary.phi1_unstart },
  };
}

/** A number from the core, or null where it gives NaN (none). */
const numberOrNull = (v) => (Number.isFinite(v) ? v : null);

/**
 * A run's path through the plane with the core's findings against the map's boundary
 * (`corePath`, api::map_paths): the boundary's phi1 at each sample and the first sample above it.
 */
export function pathOf(run, corePath, plane) {
  const c = run.columns;
  const x = Array.from(c[plane.column] ?? [], numberOrNull);
  const phi1 = Array.from(c.phi1_effective ?? [], numberOrNull);
  const above = corePath.first_above;
  const firstAbove = above ? { sample: above.sample, t_s: above.t_s, x: above[plane.axis], phi1: above.phi1 } : null;
  return { model: run.model, x, phi1, firstAbove, boundaryPhi1: corePath.boundary_phi1 };
}

/** Each run's point at `sample` (a sample of the longest run; a shorter run's last one). */
export function instantMarks(runs, sample, paths, plane) {
  if (sample === null) return [];
  return runs.map((run, k) => {
    const i = Math.min(sample, run.columns.t_s.length - 1);
    return {
      model: run.model, sample: i, t_s: run.columns.t_s[i],
      x: run.columns[plane.column][i], phi1: run.columns.phi1_effective[i],
      boundary_phi1: numberOrNull(paths[k].boundaryPhi1[i]), mode: run.columns.mode[i],
    };
  });
}

/** Whether (x, phi1) lies on the plane `map` (planeOf's) covers. */
export function inside(map, x, phi1) {
  return x >= map.x[0] && x <= map.x[map.x.length - 1]
    && phi1 >= map.phi1[0] && phi1 <= map.phi1[map.phi1.length - 1];
}

export function wholeView(map) {
  return {
    kind: 'whole',
    x: [map.x[0], map.x[map.x.length - 1]],
    phi1: [map.phi1[0], map.phi1[map.phi1.length - 1]],
  };
}

/** A view around the paths, the trim point and the boundary over their x range. */
export function viewAround(map, paths, trim) {
  const whole = wholeView(map);
  const { minSpan } = map.plane;
  // The paths have a point per sample (up to 200 001): their extents by a loop (helpers.js).
  const x = spanAround(finiteExtent([[trim.x], ...paths.map((p) => p.x)]), minSpan, 0.25, whole.x);
  // The boundary's points near the view's x range (a third of its smallest span beyond it)
  // and its phi1 along the paths.
  const phis = [trim.phi1];
  const near = minSpan / 3;
  map.boundary.x.forEach((a, k) => {
    const b = map.boundary.phi1_unstart[k];
    if (b !== null && a >= x[0] - near && a <= x[1] + near) phis.push(b);
  });
  const phi1 = spanAround(finiteExtent([phis, ...paths.map((p) => p.phi1), ...paths.map((p) => p.boundaryPhi1)]),
    MIN_PHI1_SPAN, 0.2, whole.phi1);
  return { kind: 'around', x, phi1 };
}

/** The extent [lo, hi] padded by `pad` of its span, at least `minSpan` wide, inside `limits`. */
function spanAround(extent, minSpan, pad, limits) {
  if (!extent) return [...limits];
  const [lo, hi] = extent;
  const span = Math.max(hi - lo, minSpan / (1 + 2 * pad));
  const middle = (lo + hi) / 2;
  let a = middle - span * (0.5 + pad);
  let b = middle + span * (0.5 + pad);
  if (b - a >= limits[1] - limits[0]) return [...limits];
  if (a < limits[0]) [a, b] = [limits[0], limits[0] + (b - a)];
  if (b > limits[1]) [a, b] = [limits[1] - (b - a), limits[1]];
  return [a, b];
}

/** Cell edges: half-way between grid values, the outer ones half a step beyond the ends. */
export function edges(values) {
  const out = [values[0] - (values[1] - values[0]) / 2];
  for (let k = 0; k < values.length - 1; k++) out.push((values[k] + values[k + 1]) / 2);
  out.push(values[values.length - 1] + (values[values.length - 1] - values[values.length - 2]) / 2);
  return out;
}

/**
 * The plane's point under (px, py), CSS px inside the canvas, with the painter's `scale`, and
 * the grid cell nearest it: { x, phi1, i, j }, or null outside the plot box.
 */
export function cellAt(scale, px, py) {
  const { box, view, map } = scale;
  if (px < box.left || px > box.left + box.width || py < box.top || py > box.top + box.height) return null;
  const x = view.x[0] + ((px - box.left) / box.width) * (view.x[1] - view.x[0]);
  const phi1 = view.phi1[0] + ((box.top + box.height - py) / box.height) * (view.phi1[1] - view.phi1[0]);
  return { x, phi1, i: nearest(map.phi1, phi1), j: nearest(map.x, x) };
}

function nearest(values, v) {
  let best = 0;
  for (let k = 1; k < values.length; k++) if (Math.abs(values[k] - v) < Math.abs(values[best] - v)) best = k;
  return best;
}

// Which operability map to draw for a result: where it is (the initial condition, or one run's
// flight condition at the instant), on which plane, and the query the core computes it from
// (`aeroprop map` takes the same). Plain data in, plain data out: the view (operability-view.js)
// uses it to know whether the map it has is the one wanted, and the simulation worker
// (worker.js) to compute the map and the paths a new result is first drawn with.

/** The phi2 map's stage-1 axis: the alpha map's default (api::MapQuery). */
const PHI1_AXIS = [0, 1, 41];

/**
 * The map wanted: { at, query }, or null when there is nothing to map (the Parker fit has no
 * unstart boundary; a run's instant before there is one). `choice` is the panel's: `at`
 * 'initial' or a model (a model the result has no run of maps the initial condition, as the
 * panel's picker falls back), `plane` 'alpha' or 'phi2'; `sample` the instant.
 */
export function mapWanted(scenario, result, { at: choice, plane }, sample) {
  if (scenario.engine !== 'one-d') return null;
  const at = mapAt(scenario, result, mapChoiceFor(result, choice), plane, sample);
  if (!at) return null;
  const common = {
    mach: at.mach, altitude_m: at.altitude_m, atmosphere: scenario.atmosphere, atmosphere_params: scenario.atmosphere_params, engine_params: scenario.engine_params,
  };
  if (at.plane === 'alpha') return { at, query: { ...common, phi2: at.phi2 } };
  return { at, query: { ...common, x_axis: 'phi2', alpha_at_deg: at.alpha_deg, phi2_axis: phi2Axis(result), phi1: PHI1_AXIS } };
}

/** A map's key: equal for the same query. */
export function mapKey(query) {
  return JSON.stringify(query);
}

/** `choice` when the result has a run of that model (or it is 'initial'), else 'initial'. */
export function mapChoiceFor(result, choice) {
  return result.runs.some((run) => run.model === choice) ? choice : 'initial';
}

/**
 * Where the map is: the initial condition (the trim alpha, the scenario's phi2) or one run's
 * flight condition, intake alpha and phi2 at the instant; on which plane.
 */
function mapAt(scenario, result, choice, plane, sample) {
  if (choice === 'initial') {
    const { initial } = scenario;
    return { kind: 'initial', plane, mach: initial.mach, altitude_m: initial.altitude_m, phi2: initial.phi2, alpha_deg: result.trim.alpha_deg };
  }
  const run = result.runs.find((r) => r.model === choice);
  if (!run || sample === null) return null;
  const c = run.columns;
  const k = Math.min(sample, c.t_s.length - 1);
  const phi2 = Number.isFinite(c.phi2_effective?.[k]) ? c.phi2_effective[k] : scenario.initial.phi2;
  const alpha = c.intake_alpha_deg?.[k];
  return {
    kind: 'instant', plane, model: run.model, sample: k, t_s: c.t_s[k], mach: c.mach[k], altitude_m: c.altitude_m[k],
    phi2, alpha_deg: Number.isFinite(alpha) ? alpha : result.trim.alpha_deg,
  };
}

/**
 * The phi2 axis: 0 to 1, or to the largest phi2 the runs burn (and the trim's) with a fifth
 * more, rounded up to 0.25, within the core's 0 to 2; 41 points.
 */
function phi2Axis(result) {
  let top = result.trim.phi2;
  for (const run of result.runs) {
    for (const v of run.columns.phi2_effective ?? []) if (v > top) top = v;
  }
  const end = Math.min(2, Math.max(1, Math.ceil((top * 1.2) / 0.25) * 0.25));
  return [0, end, 41];
}

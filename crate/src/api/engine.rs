//! The engine alone: one evaluation at a flight condition with its sensitivities and closure
//! effects (`aeroprop engine`), the engine's duct from an isolator-entrance state
//! (`aeroprop engine-duct`), and the single-duct solver (`aeroprop duct`).

use crate::engine::sensitivity::{differentiate, Sensitivity};
use crate::engine::{self, Mode, ScramjetParams};
use crate::error::Error;
use crate::physics::atmosphere::{Air, Atmosphere, AtmosphereParams};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub use crate::engine::single_duct::{DuctProblem, DuctSolution};

/// `aeroprop engine` and the page's `engine`: one evaluation of the scramjet at a flight
/// condition. `{"mach", "altitude_m", "alpha_deg", "phi1", "phi2"?, "atmosphere"?,
/// "was_unstarted"?, "engine_params"?}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineQuery {
    /// Flight Mach number (the inlet table covers 4 to 7; outside it the nearest table point
    /// is used and the answer warns).
    pub mach: f64,
    pub altitude_m: f64,
    /// Angle of attack the intake sees, deg.
    pub alpha_deg: f64,
    pub phi1: f64,
    #[serde(default)]
    pub phi2: f64,
    #[serde(default)]
    pub atmosphere: Atmosphere,
    /// Departures from the atmosphere model, as a scenario's `atmosphere_params` (default none).
    #[serde(default)]
    pub atmosphere_params: AtmosphereParams,
    /// Whether the engine was unstarted just before (the restart hysteresis).
    #[serde(default)]
    pub was_unstarted: bool,
    #[serde(default)]
    pub engine_params: ScramjetParams,
    /// Add the margin's and the thrust's derivatives with respect to every input
    /// ([`engine_sensitivities`]).
    #[serde(default)]
    pub sensitivities: bool,
}

/// The answer to an [`EngineQuery`]: performance, the inlet, the duct's components and the
/// axial profile, with warnings (a condition outside the inlet's table).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct EngineReport {
    pub thrust_N_per_m: f64,
    pub thrust_moment_Nm_per_m: f64,
    pub mdot_air_kg_s_per_m: Option<f64>,
    pub margin: Option<f64>,
    pub mode: Mode,
    pub inlet: engine::InletState,
    pub capture_area_m2_per_m: f64,
    pub capture_area_ratio: f64,
    pub shock_train: engine::isolator::ShockTrain,
    pub combustor: engine::scramjet::CombustorSummary,
    pub exit: engine::scramjet::ExitState,
    pub stations: engine::scramjet::Stations,
    pub profile: engine::Profile,
    pub warnings: Vec<String>,
    /// With `sensitivities: true`: per input name, d margin and d thrust per unit of it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensitivities: Option<BTreeMap<String, Sensitivity>>,
}

/// The engine, flight condition and fuel an [`EngineQuery`] asks about, each checked.
fn engine_inputs(
    query: &EngineQuery,
) -> Result<(engine::Scramjet, engine::FlightCondition, engine::Fuel), Error> {
    let engine = engine::Scramjet::new(query.engine_params.clone())?;
    super::point::QUERY_MACH.check(query.mach)?;
    query.atmosphere_params.validate()?;
    let air = Air {
        model: query.atmosphere,
        params: query.atmosphere_params,
    };
    let flight = engine::FlightCondition::new(
        air,
        query.mach,
        query.altitude_m,
        query.alpha_deg.to_radians(),
    )?;
    let fuel = engine::Fuel {
        phi1: query.phi1,
        phi2: query.phi2,
    };
    Ok((engine, flight, fuel))
}

pub fn engine_report(query: &EngineQuery) -> Result<EngineReport, Error> {
    let (engine, flight, fuel) = engine_inputs(query)?;
    let (report, profile) =
        engine
            .prepare()?
            .evaluate_with_profile(&flight, fuel, query.was_unstarted)?;
    let mut warnings = Vec::new();
    if !report.inlet.in_table {
        warnings.push(format!(
            "Mach {} / alpha {} deg is outside the inlet's CFD table: M2 and sigma are those of \
             the nearest table point",
            query.mach, query.alpha_deg
        ));
    }
    let p = &report.propulsion;
    Ok(EngineReport {
        thrust_N_per_m: p.thrust_n_per_m,
        thrust_moment_Nm_per_m: p.thrust_moment_nm_per_m,
        mdot_air_kg_s_per_m: p.mdot_air_kg_s_per_m,
        margin: p.margin,
        mode: p.mode,
        inlet: report.inlet,
        capture_area_m2_per_m: report.capture_area_m2_per_m,
        capture_area_ratio: report.capture_area_ratio,
        shock_train: report.duct.shock_train,
        combustor: report.duct.combustor,
        exit: report.duct.exit,
        stations: report.duct.stations,
        profile,
        warnings,
        sensitivities: match query.sensitivities {
            true => Some(engine_sensitivities(query)?),
            false => None,
        },
    })
}

/// First steps of the sensitivities' differences, per unit of each flight input; an engine
/// parameter's is [`PARAM_STEP`] of its value.
const FLIGHT_STEPS: [(&str, f64); 5] = [
    ("mach", 0.01),
    ("alpha_deg", 0.05),
    ("altitude_m", 10.0),
    ("phi1", 1e-3),
    ("phi2", 1e-3),
];
/// An engine parameter's first step, relative to its value (absolute where the value is 0).
const PARAM_STEP: f64 = 1e-3;

/// d margin and d thrust of the started solution with respect to the flight inputs (`mach`,
/// `alpha_deg`, `altitude_m`, `phi1`, `phi2`) and every number of `engine_params`
/// (`engine_params.NAME`, `engine_params.NAME[i]` for a pair), per unit of each
/// ([`engine::sensitivity`]: never across the unstart boundary).
pub fn engine_sensitivities(query: &EngineQuery) -> Result<BTreeMap<String, Sensitivity>, Error> {
    let base = sensitivity_sample(query)?.ok_or_else(|| {
        Error::Internal("the engine query was checked before its sensitivities".into())
    })?;
    let mut out = BTreeMap::new();
    for (name, step) in FLIGHT_STEPS {
        let moved = |delta: f64| {
            let mut q = query.clone();
            let v = match name {
                "mach" => &mut q.mach,
                "alpha_deg" => &mut q.alpha_deg,
                "altitude_m" => &mut q.altitude_m,
                "phi1" => &mut q.phi1,
                _ => &mut q.phi2,
            };
            *v += delta;
            sensitivity_sample(&q)
        };
        // The inlet table's nodes, as offsets from the query's Mach or alpha.
        let kinks: Vec<f64> = match name {
            "mach" => engine::inlet::MACHS
                .iter()
                .map(|m| m - query.mach)
                .collect(),
            "alpha_deg" => engine::inlet::ALPHAS_DEG
                .iter()
                .map(|a| a - query.alpha_deg)
                .collect(),
            _ => Vec::new(),
        };
        out.insert(name.to_string(), differentiate(&base, step, &kinks, moved)?);
    }
    out.extend(
        params_sensitivities(query, &base)?
            .into_iter()
            .map(|(name, _, s)| (name, s)),
    );
    Ok(out)
}

/// d margin and d thrust with respect to every number of `engine_params`, at the base
/// evaluation `base` of `query`: (`engine_params.NAME`, the parameter's value, derivatives).
fn params_sensitivities(
    query: &EngineQuery,
    base: &engine::sensitivity::Sample,
) -> Result<Vec<(String, f64, Sensitivity)>, Error> {
    let mut out = Vec::new();
    let params = serde_json::to_value(&query.engine_params)
        .map_err(|e| Error::Internal(format!("engine parameters as JSON: {e}")))?;
    for (path, value) in numeric_leaves(&params) {
        let step = if value == 0.0 {
            PARAM_STEP
        } else {
            PARAM_STEP * value.abs()
        };
        let moved = |delta: f64| {
            let mut p = params.clone();
            set_leaf(&mut p, &path, value + delta);
            let Ok(engine_params) = serde_json::from_value::<ScramjetParams>(p) else {
                return Ok(None);
            };
            sensitivity_sample(&EngineQuery {
                engine_params,
                ..query.clone()
            })
        };
        out.push((
            format!("engine_params.{}", leaf_name(&path)),
            value,
            differentiate(base, step, &[], moved)?,
        ));
    }
    Ok(out)
}

/// How many of the largest closure effects the engine view shows.
const LARGEST_EFFECTS: usize = 3;

/// What 1 % of an engine parameter does to the margin at one evaluation: the page's engine
/// view shows the largest beside the margin (docs/engine.md, "How far to trust the margin").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosureEffect {
    /// `engine_params.NAME`.
    pub name: String,
    /// d margin per unit of the parameter times 1 % of its value.
    pub d_margin_per_percent: f64,
}

/// The [`LARGEST_EFFECTS`] engine parameters whose 1 % moves the margin most, largest first.
pub fn largest_closure_effects(query: &EngineQuery) -> Result<Vec<ClosureEffect>, Error> {
    let base = sensitivity_sample(query)?.ok_or_else(|| {
        Error::Internal("the engine query was checked before its sensitivities".into())
    })?;
    let mut effects: Vec<ClosureEffect> = params_sensitivities(query, &base)?
        .into_iter()
        .map(|(name, value, s)| ClosureEffect {
            name,
            d_margin_per_percent: s.d_margin * 0.01 * value.abs(),
        })
        .filter(|e| e.d_margin_per_percent.is_finite())
        .collect();
    effects.sort_by(|a, b| {
        b.d_margin_per_percent
            .abs()
            .total_cmp(&a.d_margin_per_percent.abs())
    });
    effects.truncate(LARGEST_EFFECTS);
    Ok(effects)
}

/// One evaluation for the differences: `None` for inputs outside their range.
fn sensitivity_sample(query: &EngineQuery) -> Result<Option<engine::sensitivity::Sample>, Error> {
    let evaluated = engine_inputs(query)
        .and_then(|(engine, flight, fuel)| engine.prepare()?.evaluate(&flight, fuel, false));
    match evaluated {
        Ok(r) => {
            let train = &r.duct.shock_train;
            Ok(Some(engine::sensitivity::Sample {
                margins: train.parts(),
                thrust_n_per_m: r.started.thrust_n_per_m,
                started: train.holds,
            }))
        }
        Err(e) if e.kind() == crate::error::ErrorKind::InvalidInput => Ok(None),
        Err(e) => Err(e),
    }
}

/// The floating-point numbers of a JSON object (one level, and the elements of arrays), by
/// path: (key, None) or (key, Some(index)). Integers (the march's cell count) and strings are
/// not inputs one differentiates by.
fn numeric_leaves(v: &serde_json::Value) -> Vec<((String, Option<usize>), f64)> {
    let mut out = Vec::new();
    let Some(object) = v.as_object() else {
        return out;
    };
    for (key, value) in object {
        match value {
            serde_json::Value::Number(n) if n.is_f64() => {
                out.push(((key.clone(), None), n.as_f64().unwrap_or(f64::NAN)));
            }
            serde_json::Value::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    if let Some(x) = item.as_f64().filter(|_| item.is_f64()) {
                        out.push(((key.clone(), Some(i)), x));
                    }
                }
            }
            _ => {}
        }
    }
    out
}

fn set_leaf(v: &mut serde_json::Value, (key, index): &(String, Option<usize>), x: f64) {
    let slot = match index {
        None => v.get_mut(key),
        Some(i) => v.get_mut(key).and_then(|a| a.get_mut(*i)),
    };
    if let Some(slot) = slot {
        *slot = serde_json::json!(x);
    }
}

fn leaf_name((key, index): &(String, Option<usize>)) -> String {
    match index {
        None => key.clone(),
        Some(i) => format!("{key}[{i}]"),
    }
}

/// `aeroprop engine-duct`: the engine's duct from a given isolator-entrance state (the paper's
/// validation condition is given so). `{"m2", "p2_Pa", "Tt2_K", "phi1", "phi2"?,
/// "was_unstarted"?, "engine_params"?}`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineDuctQuery {
    pub m2: f64,
    #[serde(rename = "p2_Pa")]
    pub p2_pa: f64,
    #[serde(rename = "Tt2_K")]
    pub tt2_k: f64,
    pub phi1: f64,
    #[serde(default)]
    pub phi2: f64,
    #[serde(default)]
    pub was_unstarted: bool,
    #[serde(default)]
    pub engine_params: ScramjetParams,
}

/// The answer to an [`EngineDuctQuery`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EngineDuctReport {
    pub mode: Mode,
    pub margin: f64,
    pub mdot_air_kg_s_per_m: f64,
    pub shock_train: engine::isolator::ShockTrain,
    pub combustor: engine::scramjet::CombustorSummary,
    pub exit: engine::scramjet::ExitState,
    pub stations: engine::scramjet::Stations,
    pub profile: engine::Profile,
}

pub fn engine_duct_report(query: &EngineDuctQuery) -> Result<EngineDuctReport, Error> {
    let engine = engine::Scramjet::new(query.engine_params.clone())?;
    let entrance = engine::IsolatorEntrance {
        mach: query.m2,
        p_pa: query.p2_pa,
        tt_k: query.tt2_k,
    };
    let fuel = engine::Fuel {
        phi1: query.phi1,
        phi2: query.phi2,
    };
    let (flow, profile) = engine
        .prepare()?
        .evaluate_duct(&entrance, fuel, query.was_unstarted)?;
    Ok(EngineDuctReport {
        mode: flow.mode,
        margin: flow.margin,
        mdot_air_kg_s_per_m: flow.mdot_air_kg_s_per_m,
        shock_train: flow.shock_train,
        combustor: flow.combustor,
        exit: flow.exit,
        stations: flow.stations,
        profile,
    })
}

/// `aeroprop duct`: the quasi-one-dimensional solver on a user's duct.
pub fn duct_report(problem: &DuctProblem) -> Result<DuctSolution, Error> {
    engine::single_duct::solve_duct(problem)
}

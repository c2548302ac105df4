//! The operations the command line and the page share, with their JSON shapes.
//!
//! Field names here are an interface other tools rely on: extend, never rename.
//! Angles are in degrees at this interface, everything else SI.

use crate::control::margins::{FrequencyResponse, LoopMargins};
use crate::control::{linearize_as, riccati, DesignModel, Linearization, ThrustView};
use crate::engine::sensitivity::{differentiate, Sensitivity};
use crate::engine::{self, EngineKind, Mode, ScramjetParams, ThrustModel};
use crate::error::{shown, Error};
use crate::physics::atmosphere::{Air, Atmosphere, AtmosphereParams};
use crate::sim::Model;
use crate::vehicle::{trim, Trim, TrimKind, TrimRequest, Vehicle};
use nalgebra::{Complex, DMatrix};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A level-flight operating point to trim about: `--mach` or `--velocity-m-s`, `--altitude-m`, ...
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingPointQuery {
    pub mach: Option<f64>,
    pub velocity_m_s: Option<f64>,
    pub altitude_m: f64,
    #[serde(default)]
    pub atmosphere: Atmosphere,
    /// Departures from the atmosphere model, as a scenario's `atmosphere_params` (default none).
    #[serde(default)]
    pub atmosphere_params: AtmosphereParams,
    #[serde(default)]
    pub engine: EngineKind,
    /// Given: a fixed-fuel trim at this phi1. Absent: a full trim solves for phi1.
    pub phi1: Option<f64>,
    #[serde(default)]
    pub phi2: f64,
}

/// `aeroprop trim`: the trimmed point, then what it was trimmed with.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimReport {
    #[serde(flatten)]
    pub point: TrimSummary,
    pub trim: TrimKind,
    pub engine: EngineKind,
    pub atmosphere: Atmosphere,
    /// The departures the point was trimmed in, when there are any.
    #[serde(skip_serializing_if = "AtmosphereParams::is_standard")]
    pub atmosphere_params: AtmosphereParams,
    /// What the answer rests on that the user should know: a trim outside the inlet's CFD
    /// table (the one-d engine then reads the table's nearest point, as `engine` says too).
    pub warnings: Vec<String>,
}

/// A trimmed point in the units of this interface (degrees), for reports.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct TrimSummary {
    pub mach: f64,
    pub velocity_m_s: f64,
    pub altitude_m: f64,
    pub alpha_deg: f64,
    pub theta_deg: f64,
    pub delta_e_deg: f64,
    pub phi1: f64,
    pub phi2: f64,
    pub vdot_m_s2: f64,
    pub thrust_N_per_m: f64,
    pub thrust_moment_Nm_per_m: f64,
    pub margin: Option<f64>,
    pub mode: Mode,
}

impl From<&Trim> for TrimSummary {
    fn from(t: &Trim) -> Self {
        TrimSummary {
            mach: t.mach,
            velocity_m_s: t.state.velocity_m_s,
            altitude_m: t.state.altitude_m,
            alpha_deg: t.state.alpha_rad.to_degrees(),
            theta_deg: t.state.theta_rad.to_degrees(),
            delta_e_deg: t.delta_e_rad.to_degrees(),
            phi1: t.fuel.phi1,
            phi2: t.fuel.phi2,
            vdot_m_s2: t.vdot_m_s2,
            thrust_N_per_m: t.propulsion.thrust_n_per_m,
            thrust_moment_Nm_per_m: t.propulsion.thrust_moment_nm_per_m,
            margin: t.propulsion.margin,
            mode: t.propulsion.mode,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ComplexNumber {
    pub re: f64,
    pub im: f64,
}

impl From<Complex<f64>> for ComplexNumber {
    fn from(z: Complex<f64>) -> Self {
        ComplexNumber { re: z.re, im: z.im }
    }
}

/// `aeroprop linearize`: an operating point, and which linear model of it. The design model
/// `airframe` freezes thrust and thrust moment at trim (`model` then changes nothing);
/// `with-engine` (the default here: the plant) puts the engine in as `model` says, coupled
/// (the default) or uncoupled (docs/model.md section 4).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearizeQuery {
    pub mach: Option<f64>,
    pub velocity_m_s: Option<f64>,
    pub altitude_m: f64,
    #[serde(default)]
    pub atmosphere: Atmosphere,
    /// Departures from the atmosphere model, as a scenario's `atmosphere_params` (default none).
    #[serde(default)]
    pub atmosphere_params: AtmosphereParams,
    #[serde(default)]
    pub engine: EngineKind,
    pub phi1: Option<f64>,
    #[serde(default)]
    pub phi2: f64,
    #[serde(default = "plant_design_model")]
    pub design_model: DesignModel,
    #[serde(default = "coupled")]
    pub model: Model,
}

fn plant_design_model() -> DesignModel {
    DesignModel::WithEngine
}

fn coupled() -> Model {
    Model::Coupled
}

impl From<OperatingPointQuery> for LinearizeQuery {
    /// The plant at that point: with the engine, coupled.
    fn from(q: OperatingPointQuery) -> Self {
        LinearizeQuery {
            mach: q.mach,
            velocity_m_s: q.velocity_m_s,
            altitude_m: q.altitude_m,
            atmosphere: q.atmosphere,
            atmosphere_params: q.atmosphere_params,
            engine: q.engine,
            phi1: q.phi1,
            phi2: q.phi2,
            design_model: plant_design_model(),
            model: coupled(),
        }
    }
}

impl LinearizeQuery {
    pub fn point(&self) -> OperatingPointQuery {
        OperatingPointQuery {
            mach: self.mach,
            velocity_m_s: self.velocity_m_s,
            altitude_m: self.altitude_m,
            atmosphere: self.atmosphere,
            atmosphere_params: self.atmosphere_params,
            engine: self.engine,
            phi1: self.phi1,
            phi2: self.phi2,
        }
    }

    /// The thrust the linear model sees.
    pub fn thrust_view(&self) -> ThrustView {
        match (self.design_model, self.model) {
            (DesignModel::Airframe, _) => ThrustView::Frozen,
            (DesignModel::WithEngine, Model::Coupled) => ThrustView::Coupled,
            (DesignModel::WithEngine, Model::Uncoupled) => ThrustView::Uncoupled,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct LinearizationReport {
    pub states: [&'static str; 5],
    pub inputs: [&'static str; 2],
    pub A: Vec<Vec<f64>>,
    pub B: Vec<Vec<f64>>,
    pub eigenvalues: Vec<ComplexNumber>,
    pub design_model: DesignModel,
    pub model: Model,
    /// The derivatives of the thrust and thrust moment the model sees.
    pub thrust_derivatives: ThrustDerivatives,
    pub trim: TrimReport,
}

/// d/d[V, alpha, h, theta, q, de, phi1] (SI, rad) of the thrust (N/m) and thrust moment
/// (N m/m) as the linear model sees them: all zero for the airframe design model.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct ThrustDerivatives {
    pub with_respect_to: [&'static str; 7],
    pub thrust_N_per_m: [f64; 7],
    pub thrust_moment_Nm_per_m: [f64; 7],
}

/// `aeroprop lqr` input: a general continuous-time LQR problem, matrices as rows.
///
/// Limits (checked by [`riccati::solve_care`], errors name the matrix): A is n x n, B n x m, Q
/// n x n, R m x m with 1 <= n, m <= [`riccati::MAX_DIMENSION`] (50); every entry finite with
/// magnitude at most [`riccati::MAX_ENTRY`] (1e12), and R's diagonal at least
/// [`riccati::MIN_R_DIAGONAL`] (1e-12).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct LqrProblem {
    pub A: Vec<Vec<f64>>,
    pub B: Vec<Vec<f64>>,
    pub Q: Vec<Vec<f64>>,
    pub R: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct LqrReport {
    pub K: Vec<Vec<f64>>,
    pub P: Vec<Vec<f64>>,
    pub closed_loop_eigenvalues: Vec<ComplexNumber>,
    pub residual: f64,
}

/// Vehicle, engine and trim request for an operating-point query.
pub struct OperatingPoint {
    pub vehicle: Vehicle,
    pub engine: Box<dyn ThrustModel>,
    pub request: TrimRequest,
}

impl OperatingPointQuery {
    pub fn resolve(&self) -> Result<OperatingPoint, Error> {
        self.atmosphere_params.validate()?;
        let vehicle = Vehicle {
            atmosphere: Air {
                model: self.atmosphere,
                params: self.atmosphere_params,
            },
            ..Vehicle::default()
        };
        let air = vehicle.atmosphere.at(self.altitude_m)?;
        let velocity_m_s = match (self.mach, self.velocity_m_s) {
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    "velocity_m_s",
                    "give --mach or --velocity-m-s, not both",
                ))
            }
            (None, Some(v)) => v,
            (Some(m), None) => Error::check_range("mach", m, 0.1, 30.0)? * air.speed_of_sound_m_s,
            (None, None) => return Err(Error::invalid("mach", "give --mach or --velocity-m-s")),
        };
        let request = TrimRequest {
            velocity_m_s,
            altitude_m: self.altitude_m,
            kind: self.trim_kind(),
            phi1: self.phi1.unwrap_or(0.3),
            phi2: self.phi2,
        };
        Ok(OperatingPoint {
            engine: engine::thrust_model(self.engine, &vehicle.params, &ScramjetParams::default())?,
            vehicle,
            request,
        })
    }

    pub fn trim(&self) -> Result<(OperatingPoint, Trim), Error> {
        let point = self.resolve()?;
        let t = trim(&point.vehicle, point.engine.as_ref(), &point.request)
            .map_err(|e| self.at_trim_field(e))?;
        Ok((point, t))
    }

    /// A trim's failure named at the field a user would change, as a scenario's are: the
    /// fuel of a fixed-fuel trim; for a full trim the speed when a quantity left the model
    /// (the gas data end above some total enthalpy), otherwise the altitude (no trim: too
    /// little dynamic pressure, an engine that cannot run there).
    fn at_trim_field(&self, e: Error) -> Error {
        let speed = if self.velocity_m_s.is_some() {
            "velocity_m_s"
        } else {
            "mach"
        };
        let field = match (&e, self.trim_kind()) {
            (_, TrimKind::FixedFuel) => "phi1",
            (Error::OutOfRange { .. }, TrimKind::Full) => speed,
            (_, TrimKind::Full) => "altitude_m",
        };
        e.at_field(field)
    }

    fn report(&self, t: &Trim) -> TrimReport {
        TrimReport {
            point: TrimSummary::from(t),
            trim: self.trim_kind(),
            engine: self.engine,
            atmosphere: self.atmosphere,
            atmosphere_params: self.atmosphere_params,
            warnings: self.trim_warnings(t),
        }
    }

    fn trim_warnings(&self, t: &Trim) -> Vec<String> {
        let outside = self.engine == EngineKind::OneD
            && engine::inlet::inlet_state(t.mach, t.state.alpha_rad)
                .is_ok_and(|inlet| !inlet.in_table);
        if !outside {
            return Vec::new();
        }
        vec![format!(
            "the trim (Mach {}, alpha {} deg) is outside the inlet's CFD table: M2 and sigma are \
             those of the nearest table point",
            shown(t.mach),
            shown((t.state.alpha_rad.to_degrees() * 1e3).round() / 1e3)
        )]
    }

    /// Fixed-fuel when phi1 is given, full otherwise.
    fn trim_kind(&self) -> TrimKind {
        if self.phi1.is_some() {
            TrimKind::FixedFuel
        } else {
            TrimKind::Full
        }
    }
}

pub fn trim_report(query: &OperatingPointQuery) -> Result<TrimReport, Error> {
    let (_, t) = query.trim()?;
    Ok(query.report(&t))
}

pub fn linearization_report(query: &LinearizeQuery) -> Result<LinearizationReport, Error> {
    let point_query = query.point();
    let (point, t) = point_query.trim()?;
    let lin: Linearization = linearize_as(
        &point.vehicle,
        point.engine.as_ref(),
        &t,
        query.thrust_view(),
    )
    .map_err(|e| point_query.at_trim_field(e))?;
    let states = crate::vehicle::State::NAMES;
    Ok(LinearizationReport {
        states,
        inputs: ["de", "phi1"],
        A: rows(&DMatrix::from_column_slice(5, 5, lin.a.as_slice())),
        B: rows(&DMatrix::from_column_slice(5, 2, lin.b.as_slice())),
        eigenvalues: lin.eigenvalues().into_iter().map(Into::into).collect(),
        design_model: query.design_model,
        model: query.model,
        thrust_derivatives: ThrustDerivatives {
            with_respect_to: [
                states[0], states[1], states[2], states[3], states[4], "de", "phi1",
            ],
            thrust_N_per_m: lin.thrust_derivatives[0],
            thrust_moment_Nm_per_m: lin.thrust_derivatives[1],
        },
        trim: point_query.report(&t),
    })
}

pub fn lqr_report(problem: &LqrProblem) -> Result<LqrReport, Error> {
    let a = matrix("A", &problem.A)?;
    let b = matrix("B", &problem.B)?;
    let q = matrix("Q", &problem.Q)?;
    let r = matrix("R", &problem.R)?;
    let solution = riccati::solve_care(&a, &b, &q, &r)?;
    Ok(LqrReport {
        K: rows(&solution.k),
        P: rows(&solution.p),
        closed_loop_eigenvalues: solution
            .closed_loop_eigenvalues
            .into_iter()
            .map(Into::into)
            .collect(),
        residual: solution.relative_residual,
    })
}

/// Row-major nested vectors from a matrix, as JSON writes matrices.
pub fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// A matrix from row-major nested vectors, checked rectangular and finite.
pub fn matrix(name: &str, rows: &[Vec<f64>]) -> Result<DMatrix<f64>, Error> {
    let ncols = rows.first().map_or(0, Vec::len);
    if rows.is_empty() || ncols == 0 {
        return Err(Error::invalid(name, "must be a non-empty matrix"));
    }
    if rows.iter().any(|r| r.len() != ncols) {
        return Err(Error::invalid(name, "rows have different lengths"));
    }
    if rows.iter().flatten().any(|v| !v.is_finite()) {
        return Err(Error::invalid(name, "has a non-finite entry"));
    }
    Ok(DMatrix::from_row_iterator(
        rows.len(),
        ncols,
        rows.iter().flatten().copied(),
    ))
}

/// An operability-map query as the page sends it: `{"mach", "altitude_m", "phi2"?,
/// "alpha_deg"?: [start, end, count], "phi1"?: [start, end, count], "atmosphere"?,
/// "engine_params"?}`. The ranges are those of [`engine::operability::MapRequest`], checked
/// before any evaluation; an error names the field and its range.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapQuery {
    /// Flight Mach number, 4 to 7 (the inlet table).
    pub mach: f64,
    /// Altitude, m, 0 to 86 000.
    pub altitude_m: f64,
    /// Stage-2 equivalence ratio, 0 to 2.
    #[serde(default)]
    pub phi2: f64,
    /// Angle-of-attack axis, deg: start < end within -10..20, count 2 to 201; default -2:8:21.
    pub alpha_deg: Option<(f64, f64, usize)>,
    /// Stage-1 equivalence-ratio axis: start < end within 0..2, count 2 to 201; default 0:1:41.
    /// At most 101 x 101 = 10 201 cells in all.
    pub phi1: Option<(f64, f64, usize)>,
    #[serde(default)]
    pub atmosphere: Atmosphere,
    /// Departures from the atmosphere model, as a scenario's `atmosphere_params` (default none).
    #[serde(default)]
    pub atmosphere_params: AtmosphereParams,
    #[serde(default)]
    pub engine_params: ScramjetParams,
    /// The map's x axis: `"alpha_deg"` (default: margin over alpha x phi1 at `phi2`) or
    /// `"phi2"` (margin over phi2 x phi1 at the intake alpha `alpha_at_deg`, on the axis
    /// `phi2_axis`; where the engine protection moves the engine).
    #[serde(default)]
    pub x_axis: MapXAxis,
    /// With `x_axis` `"phi2"`: the intake's alpha, deg, -10 to 20 (default 0).
    #[serde(default)]
    pub alpha_at_deg: f64,
    /// With `x_axis` `"phi2"`: the phi2 axis, start < end within 0..2, count 2 to 201; default
    /// 0:1:21.
    pub phi2_axis: Option<(f64, f64, usize)>,
}

impl MapQuery {
    fn air(&self) -> Air {
        Air {
            model: self.atmosphere,
            params: self.atmosphere_params,
        }
    }
}

/// Which plane a map covers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapXAxis {
    #[default]
    AlphaDeg,
    Phi2,
}

/// A map of either plane, as JSON writes it (a phi2 map says `"x_axis": "phi2"`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum MapAnswer {
    Alpha(engine::operability::OperabilityMap),
    Phi2(engine::operability::SplitMap),
}

/// `aeroprop map` and the page's map: the plane `query.x_axis` names.
pub fn map(query: &MapQuery) -> Result<MapAnswer, Error> {
    use engine::operability::{Axis, SplitMapRequest};
    if query.x_axis == MapXAxis::AlphaDeg {
        return operability_map(query).map(MapAnswer::Alpha);
    }
    let axis = |(start, end, count): (f64, f64, usize)| Axis { start, end, count };
    let request = SplitMapRequest {
        mach: query.mach,
        altitude_m: query.altitude_m,
        alpha_deg: query.alpha_at_deg,
        phi2: axis(query.phi2_axis.unwrap_or((0.0, 1.0, 21))),
        phi1: axis(query.phi1.unwrap_or((0.0, 1.0, 41))),
        atmosphere: query.air(),
    };
    let engine = engine::Scramjet::new(query.engine_params.clone())?;
    engine::operability::split_map(&engine, &request).map(MapAnswer::Phi2)
}

pub fn operability_map(query: &MapQuery) -> Result<engine::operability::OperabilityMap, Error> {
    use engine::operability::{Axis, MapRequest};
    let mut request = MapRequest::at(query.mach, query.altitude_m);
    request.phi2 = query.phi2;
    request.atmosphere = query.air();
    let axis = |(start, end, count): (f64, f64, usize)| Axis { start, end, count };
    if let Some(a) = query.alpha_deg {
        request.alpha_deg = axis(a);
    }
    if let Some(p) = query.phi1 {
        request.phi1 = axis(p);
    }
    let engine = engine::Scramjet::new(query.engine_params.clone())?;
    engine::operability::operability_map(&engine, &request)
}

// --- the engine -------------------------------------------------------------------------------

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
    Error::check_range("mach", query.mach, 0.1, 30.0)?;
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
    let (report, profile) = engine.evaluate_with_profile(&flight, fuel, query.was_unstarted)?;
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
        .and_then(|(engine, flight, fuel)| engine.evaluate(&flight, fuel, false));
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
    let (flow, profile) = engine.evaluate_duct(&entrance, fuel, query.was_unstarted)?;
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
pub fn duct_report(
    problem: &engine::single_duct::DuctProblem,
) -> Result<engine::single_duct::DuctSolution, Error> {
    engine::single_duct::solve_duct(problem)
}

// --- simulation -------------------------------------------------------------------------------

/// `aeroprop run` and the page's `simulate`: the scenario parsed, validated, trimmed, its
/// controller designed, and every model it asks for run (or only `model`).
pub fn simulate(
    scenario_json: &str,
    model: Option<crate::sim::Model>,
) -> Result<(crate::sim::Simulation, Vec<crate::sim::Run>), Error> {
    let scenario = crate::sim::Scenario::from_json(scenario_json)?;
    let simulation = crate::sim::Simulation::new(&scenario)?;
    let runs = match model {
        Some(model) => vec![simulation.run(model)],
        None => simulation.run_all(),
    };
    Ok((simulation, runs))
}

/// `aeroprop margins` and the page's `margins`: the controller's design and the linearised
/// closed loop of each model flown (docs/model.md section 7), with its classical margins at
/// the elevator. A flown loop that is unstable is a result (its eigenvalue with positive real
/// part first in `eigenvalues`), not an error.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginsReport {
    pub design_model: DesignModel,
    /// K on [V, alpha, h, theta, q, w] (SI, rad).
    pub gain: [f64; 6],
    /// The design model's closed loop, all six states.
    pub design_poles: Vec<ComplexNumber>,
    pub closed_loop: FlownLoops,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlownLoops {
    pub coupled: FlownLoopReport,
    pub uncoupled: FlownLoopReport,
}

/// One flown loop: closed-loop eigenvalues (decreasing real part) and the margins of the loop
/// broken at the elevator, null where one does not exist (control::margins has the
/// conventions: python-control's).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlownLoopReport {
    pub eigenvalues: Vec<ComplexNumber>,
    pub gain_margin_db: Option<f64>,
    pub phase_margin_deg: Option<f64>,
    pub gain_crossover_rad_s: Option<f64>,
    pub phase_crossover_rad_s: Option<f64>,
    pub delay_margin_s: Option<f64>,
}

impl From<&LoopMargins> for FlownLoopReport {
    fn from(m: &LoopMargins) -> Self {
        FlownLoopReport {
            eigenvalues: m.eigenvalues.iter().map(|&z| z.into()).collect(),
            gain_margin_db: m.gain_margin_db,
            phase_margin_deg: m.phase_margin_deg,
            gain_crossover_rad_s: m.gain_crossover_rad_s,
            phase_crossover_rad_s: m.phase_crossover_rad_s,
            delay_margin_s: m.delay_margin_s,
        }
    }
}

/// The margins of a simulation's loops.
pub fn margins_of(simulation: &crate::sim::Simulation) -> Result<MarginsReport, Error> {
    Ok(margins_from(simulation, &simulation.loop_analysis()?))
}

/// The margins report of a loop analysis already made.
pub fn margins_from(
    simulation: &crate::sim::Simulation,
    analysis: &crate::sim::loops::LoopAnalysis,
) -> MarginsReport {
    MarginsReport {
        design_model: simulation.scenario.controller.design_model,
        gain: simulation.design.controller.gain,
        design_poles: analysis.design_poles.iter().map(|&z| z.into()).collect(),
        closed_loop: FlownLoops {
            coupled: (&analysis.coupled.margins).into(),
            uncoupled: (&analysis.uncoupled.margins).into(),
        },
    }
}

/// [`margins_of`] the scenario's simulation (parsed, validated, trimmed, designed; not run).
pub fn margins_report(scenario_json: &str) -> Result<MarginsReport, Error> {
    let scenario = crate::sim::Scenario::from_json(scenario_json)?;
    margins_of(&crate::sim::Simulation::new(&scenario)?)
}

/// The broken loops' frequency responses, for a Bode plot: `{coupled, uncoupled}`, each
/// `{omega_rad_s, magnitude_db, phase_deg}` (sim::loops::RESPONSE_RANGE_RAD_S).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopResponses {
    pub coupled: FrequencyResponse,
    pub uncoupled: FrequencyResponse,
}

pub fn loop_responses_of(simulation: &crate::sim::Simulation) -> Result<LoopResponses, Error> {
    loop_responses_from(&simulation.loop_analysis()?)
}

pub fn loop_responses_from(
    analysis: &crate::sim::loops::LoopAnalysis,
) -> Result<LoopResponses, Error> {
    let (coupled, uncoupled) = analysis.responses()?;
    Ok(LoopResponses { coupled, uncoupled })
}

/// The engine's report and axial profile at one sample of a run: `aeroprop run
/// --profile-at` and the page's engine view.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileReport {
    pub model: crate::sim::Model,
    pub sample: usize,
    pub t_s: f64,
    pub report: engine::ScramjetReport,
    pub profile: engine::Profile,
}

pub fn profile_report(
    simulation: &crate::sim::Simulation,
    run: &crate::sim::Run,
    sample: usize,
) -> Result<ProfileReport, Error> {
    let (report, profile) = simulation.engine_profile(run, sample)?;
    Ok(ProfileReport {
        model: run.model,
        sample,
        t_s: run.columns.t_s[sample],
        report,
        profile,
    })
}

/// [`largest_closure_effects`] at one sample of a run (the page's engine view, asked apart
/// from the profiles: about 75 engine evaluations, where a profile takes one).
pub fn closure_effects_at(
    simulation: &crate::sim::Simulation,
    run: &crate::sim::Run,
    sample: usize,
) -> Result<Vec<ClosureEffect>, Error> {
    let input = run.engine_inputs.get(sample).ok_or_else(|| {
        Error::invalid(
            "sample",
            format!(
                "{sample} is beyond the run's {} samples",
                run.engine_inputs.len()
            ),
        )
    })?;
    let scenario = &simulation.scenario;
    largest_closure_effects(&EngineQuery {
        mach: input.flight.mach,
        altitude_m: input.flight.altitude_m,
        alpha_deg: input.flight.alpha_rad.to_degrees(),
        phi1: input.fuel.phi1,
        phi2: input.fuel.phi2,
        atmosphere: scenario.atmosphere,
        atmosphere_params: scenario.atmosphere_params,
        was_unstarted: false,
        engine_params: scenario.engine_params.clone(),
        sensitivities: false,
    })
}

/// The sample of `run` nearest to `t_s` (an error for a run with no samples).
pub fn sample_at(run: &crate::sim::Run, t_s: f64, field: &str) -> Result<usize, Error> {
    if !t_s.is_finite() {
        return Err(Error::invalid(field, "must be a finite time"));
    }
    run.sample_at(t_s)
        .ok_or_else(|| Error::invalid(field, "the run has no samples"))
}

/// The instant the page shows after a run: the sample of the longest run (the runs share their
/// sample times; one that stopped early is a prefix of it) nearest to the instant the user chose
/// before, `chosen_s`, or two thirds into the run when none was chosen yet.
pub fn instant_sample(runs: &[crate::sim::Run], chosen_s: Option<f64>) -> Result<usize, Error> {
    let longest = runs
        .iter()
        .max_by_key(|run| run.columns.len())
        .ok_or_else(|| Error::Internal("a result with no runs".into()))?;
    let end_s = longest.columns.t_s.last().copied().unwrap_or(0.0);
    sample_at(longest, chosen_s.unwrap_or(end_s * 2.0 / 3.0), "instant_s")
}

/// A run's path through an operability map's plane against the map's unstart boundary: where
/// the page's map marks and words come from. The plane is (intake_alpha_deg, phi1_effective)
/// for the alpha map and (phi2_effective, phi1_effective) for the phi2 map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapPath {
    pub model: crate::sim::Model,
    /// The boundary's phi1 at the path's point on the map's x axis, per sample (NaN outside the
    /// axis and where the engine stays started up to the top of the phi1 axis).
    pub boundary_phi1: Vec<f64>,
    /// The first sample whose phi1 lies above the boundary, if any.
    pub first_above: Option<PathPoint>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathPoint {
    pub sample: usize,
    pub t_s: f64,
    /// The intake's alpha, deg, at the sample (on either map).
    pub alpha_deg: f64,
    /// The stage-2 fuel burning at the sample (on either map).
    pub phi2: f64,
    pub phi1: f64,
    pub boundary_phi1: f64,
}

/// The runs' paths against `boundary`, and the boundary at the trim point (its alpha on the
/// alpha map, its phi2 on the phi2 map).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapPathsReport {
    pub trim: engine::operability::BoundaryAt,
    pub paths: Vec<MapPath>,
}

pub fn map_paths(
    simulation: &crate::sim::Simulation,
    runs: &[crate::sim::Run],
    boundary: &engine::operability::PlaneBoundary,
) -> Result<MapPathsReport, Error> {
    use engine::operability::PlaneBoundary;
    boundary.validate()?;
    let trim = &simulation.trim;
    // The plane's x coordinate: the trim point's, and each run's column.
    let (trim_x, x_of): (f64, fn(&crate::sim::Run) -> &[f64]) = match boundary {
        PlaneBoundary::Alpha(_) => (trim.state.alpha_rad.to_degrees(), |r| {
            &r.columns.intake_alpha_deg
        }),
        PlaneBoundary::Phi2(_) => (trim.fuel.phi2, |r| &r.columns.phi2_effective),
    };
    Ok(MapPathsReport {
        trim: boundary.phi1_at(trim_x),
        paths: runs
            .iter()
            .map(|run| map_path(run, x_of(run), boundary))
            .collect(),
    })
}

/// `run`'s path with `x` its coordinate on the map's x axis, per sample.
fn map_path(
    run: &crate::sim::Run,
    x: &[f64],
    boundary: &engine::operability::PlaneBoundary,
) -> MapPath {
    let c = &run.columns;
    let mut first_above = None;
    let boundary_phi1: Vec<f64> = x
        .iter()
        .zip(&c.phi1_effective)
        .enumerate()
        .map(|(k, (&x, &phi1))| {
            let b = boundary.phi1_at(x).phi1_or_nan();
            if first_above.is_none() && phi1 > b {
                first_above = Some(PathPoint {
                    sample: k,
                    t_s: c.t_s[k],
                    alpha_deg: c.intake_alpha_deg[k],
                    phi2: c.phi2_effective[k],
                    phi1,
                    boundary_phi1: b,
                });
            }
            b
        })
        .collect();
    MapPath {
        model: run.model,
        boundary_phi1,
        first_above,
    }
}

/// An ensemble spec checked and sized: what the page needs before handing runs to workers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnsemblePlan {
    pub total_runs: usize,
}

pub fn ensemble_plan(spec_json: &str) -> Result<EnsemblePlan, Error> {
    // The checks the runs will rest on: those of preparing the ensemble.
    let ensemble = crate::ensemble::PreparedEnsemble::from_json(spec_json)?;
    // The page runs the whole ensemble in one tab: the per-process work limit holds for it.
    ensemble.check_work(ensemble.total_runs())?;
    Ok(EnsemblePlan {
        total_runs: ensemble.total_runs(),
    })
}

/// Run `index` of an ensemble, as `aeroprop ensemble` runs it (its `runs[k]` for that index).
pub fn ensemble_run(spec_json: &str, index: usize) -> Result<crate::ensemble::RunRecord, Error> {
    let ensemble = crate::ensemble::PreparedEnsemble::from_json(spec_json)?;
    ensemble.check_index(index)?;
    Ok(ensemble.run(index))
}

/// The scenario of run `index` of an ensemble, normalised (every default filled in): what the
/// page opens in its main view when a run is clicked.
pub fn ensemble_run_scenario(spec_json: &str, index: usize) -> Result<String, Error> {
    let ensemble = crate::ensemble::PreparedEnsemble::from_json(spec_json)?;
    Ok(ensemble.scenario(index)?.to_json())
}

/// An ensemble's runs as CSV (each run as `ensemble_run` answers it, in any order), byte for
/// byte `aeroprop ensemble --format csv`.
pub fn ensemble_csv(runs_json: &str) -> Result<String, Error> {
    Ok(crate::ensemble::csv(&runs_in_order(runs_json)?))
}

fn runs_in_order(runs_json: &str) -> Result<Vec<crate::ensemble::RunRecord>, Error> {
    let mut runs: Vec<crate::ensemble::RunRecord> =
        serde_json::from_str(runs_json).map_err(|e| Error::invalid("runs", e.to_string()))?;
    runs.sort_by_key(|r| r.index);
    Ok(runs)
}

/// The aggregates of runs (each as `ensemble_run` answers it), in index order.
pub fn ensemble_aggregates(runs_json: &str) -> Result<crate::ensemble::Aggregates, Error> {
    Ok(crate::ensemble::aggregates(&runs_in_order(runs_json)?))
}

/// The aggregates of an ensemble's runs with every model it runs, even one no run has
/// outcomes for (as `aeroprop ensemble` gives them).
pub fn ensemble_aggregates_of(
    ensemble: &crate::ensemble::PreparedEnsemble,
    runs_json: &str,
) -> Result<crate::ensemble::Aggregates, Error> {
    let runs = runs_in_order(runs_json)?;
    Ok(crate::ensemble::aggregates_of(&runs, &ensemble.models()))
}

//! An operating point of the vehicle: `aeroprop trim` and `linearize` (the page's `trim` and
//! `linearize`), the trimmed point in the units of this interface and its linear model.

use super::args;
use super::shapes::{rows, ComplexNumber};
use crate::control::{linearize_as, DesignModel, Linearization, ThrustView};
use crate::engine::{self, EngineKind, Mode, Powerplant, ScramjetParams};
use crate::error::{shown, Error};
use crate::physics::atmosphere::{Air, Atmosphere, AtmosphereParams};
use crate::range::Range;
use crate::sim::Model;
use crate::vehicle::{trim, Trim, TrimKind, TrimRequest, Vehicle};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// A query at a level-flight operating point: the point's fields, declared here once for the
/// page (their JSON names are an interface) and the command line (their flags, which the
/// queries derive natively), then the query's own; `point()` gives the point alone and
/// `from_point` puts one back with the query's own fields.
macro_rules! operating_point_query {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $($(#[$field_meta:meta])* pub $field:ident: $ty:ty,)*
        }
    ) => {
        #[derive(clap::Args)]
        #[command(allow_negative_numbers = true)]
        $(#[$meta])*
        pub struct $name {
            /// Flight Mach number (or give --velocity-m-s).
            #[arg(long, value_parser = args::finite)]
            pub mach: Option<f64>,
            /// Flight speed, m/s.
            #[arg(long, value_parser = args::finite)]
            pub velocity_m_s: Option<f64>,
            /// Altitude, m.
            #[arg(long, value_parser = args::finite)]
            pub altitude_m: f64,
            /// us76 or exponential.
            #[serde(default)]
            #[arg(long, value_parser = args::choice::<Atmosphere>, default_value = "us76")]
            pub atmosphere: Atmosphere,
            /// Departures from the atmosphere as JSON, a scenario's atmosphere_params
            /// ({"density_scale", "temperature_offset_k"}).
            #[serde(default)]
            #[arg(long, value_parser = args::json_object::<AtmosphereParams>, default_value = "{}")]
            pub atmosphere_params: AtmosphereParams,
            /// one-d or parker-fit.
            #[serde(default)]
            #[arg(long, value_parser = args::choice::<EngineKind>, default_value = "one-d")]
            pub engine: EngineKind,
            /// Stage-1 equivalence ratio: given, a fixed-fuel trim; absent, a full trim solves
            /// for it.
            #[arg(long, value_parser = args::finite)]
            pub phi1: Option<f64>,
            /// Stage-2 equivalence ratio.
            #[serde(default)]
            #[arg(long, value_parser = args::finite, default_value_t = 0.0)]
            pub phi2: f64,
            $($(#[$field_meta])* pub $field: $ty,)*
        }

        impl $name {
            /// The operating point alone.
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

            /// The query at `point` with its own fields.
            pub fn from_point(point: OperatingPointQuery, $($field: $ty),*) -> $name {
                $name {
                    mach: point.mach,
                    velocity_m_s: point.velocity_m_s,
                    altitude_m: point.altitude_m,
                    atmosphere: point.atmosphere,
                    atmosphere_params: point.atmosphere_params,
                    engine: point.engine,
                    phi1: point.phi1,
                    phi2: point.phi2,
                    $($field,)*
                }
            }
        }
    };
}

operating_point_query! {
    /// A level-flight operating point to trim about: `--mach` or `--velocity-m-s`,
    /// `--altitude-m`, ...
    #[derive(Debug, Clone, PartialEq, Default, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct OperatingPointQuery {}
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

operating_point_query! {
    /// `aeroprop linearize`: an operating point, and which linear model of it. The design model
    /// `airframe` freezes thrust and thrust moment at trim (`model` then changes nothing);
    /// `with-engine` (the default here: the plant) puts the engine in as `model` says, coupled
    /// (the default) or uncoupled (docs/model.md section 4).
    #[derive(Debug, Clone, PartialEq, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct LinearizeQuery {
        #[serde(default = "plant_design_model")]
        /// airframe (thrust and thrust moment frozen at trim, as the paper's controller design
        /// sees the vehicle) or with-engine (the plant: the engine in the loop as --model
        /// says).
        #[arg(long, value_parser = args::choice::<DesignModel>, default_value = "with-engine")]
        pub design_model: DesignModel,
        #[serde(default = "coupled")]
        /// coupled (the engine sees the actual alpha, the vehicle feels its thrust moment) or
        /// uncoupled (intake at trim alpha, thrust moment at trim); with-engine only.
        #[arg(long, value_parser = args::choice::<Model>, default_value = "coupled")]
        pub model: Model,
    }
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
        LinearizeQuery::from_point(q, plant_design_model(), coupled())
    }
}

impl LinearizeQuery {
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

/// Vehicle, engine and trim request for an operating-point query.
pub struct OperatingPoint {
    pub vehicle: Vehicle,
    pub engine: Powerplant,
    pub request: TrimRequest,
}

/// The flight Mach number a query (`trim`, `linearize`, `engine`) may ask about.
pub const QUERY_MACH: Range = Range::new("mach", 0.1, 30.0, "");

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
            (Some(m), None) => QUERY_MACH.check(m)? * air.speed_of_sound_m_s,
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
            engine: Powerplant::new(self.engine, &ScramjetParams::default())?,
            vehicle,
            request,
        })
    }

    pub fn trim(&self) -> Result<(OperatingPoint, Trim), Error> {
        let point = self.resolve()?;
        let engine = point.engine.prepare()?;
        let t = trim(&point.vehicle, engine.as_ref(), &point.request)
            .map_err(|e| self.at_trim_field(e))?;
        drop(engine); // (it borrows the point's engine)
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
    let engine = point.engine.prepare()?;
    let lin: Linearization = linearize_as(&point.vehicle, engine.as_ref(), &t, query.thrust_view())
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

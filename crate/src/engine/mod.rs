//! Propulsion: what the engine gives the airframe (thrust and its moment along the body axis)
//! for a flight condition and a fuel schedule.
//!
//! Two models sit behind one interface, so the vehicle, trim and time loop do not care which
//! is in use:
//! - [`ParkerFit`], the zero-dimensional polynomial thrust of Parker et al. (2007), the published
//!   reference for the vehicle, which knows nothing of the engine's margin;
//! - the one-dimensional dual-mode scramjet ([`scramjet`]), which marches the flow through the
//!   duct and knows where its shock train stands.

pub mod combustor;
pub mod dual_mode;
pub mod flow_ode;
pub mod inlet;
pub mod isolator;
pub mod lag;
pub mod nozzle;
pub mod operability;
pub mod params;
pub mod parker;
pub mod report;
pub mod scramjet;
pub mod sensitivity;
pub mod single_duct;

pub use inlet::InletState;
pub use lag::FuelLag;
pub use params::ScramjetParams;
pub use parker::ParkerFit;
pub use scramjet::{IsolatorEntrance, PreparedScramjet, Profile, Scramjet, ScramjetReport};

use crate::error::Error;
use crate::physics::atmosphere::AirState;
use serde::{Deserialize, Serialize};

/// A quasi-steady engine as trim and linearisation see it: flight condition and fuel in,
/// thrust and thrust moment out, with the engine assumed started. The time loop, which must
/// carry the unstart latch from one evaluation to the next, sees the same models as
/// [`PropulsionModel`]s.
pub trait ThrustModel {
    fn propulsion(&self, flight: &FlightCondition, fuel: Fuel) -> Result<Propulsion, Error>;

    /// An error saying why, if the engine cannot run started at this condition (past the
    /// unstart boundary): trim iterates on the started solution and checks its answer so.
    fn check_started(&self, _flight: &FlightCondition, _fuel: Fuel) -> Result<(), Error> {
        Ok(())
    }
}

impl ThrustModel for ParkerFit {
    fn propulsion(&self, flight: &FlightCondition, fuel: Fuel) -> Result<Propulsion, Error> {
        Ok(self.evaluate(flight, fuel))
    }
}

/// What the time loop takes from one engine evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopEvaluation {
    /// Thrust, thrust moment, margin and mode as the vehicle is given them (those of the
    /// unstarted engine while the unstart latch holds).
    pub propulsion: Propulsion,
    /// Whether the flight condition lies in the inlet table ([`inlet::in_table`]).
    pub in_table: bool,
    /// The started solution's margin in its two parts, each clipped to [0, 1]: the lower
    /// decides an unstart and, while unstarted, a restart; `None` for a model without an
    /// isolator.
    pub started_margins: Option<isolator::MarginParts>,
    /// Combustor-exit total temperature of the started solution, K; `None` for a model
    /// without a combustor.
    pub tt4_k: Option<f64>,
}

/// An engine as the time loop drives it: a [`ThrustModel`] (what trim and linearisation see)
/// that also evaluates with the unstart latch carried from the last evaluation and says
/// whether a flight condition lies in its inlet table. Both engines implement it, so the loop
/// has no case for either.
pub trait PropulsionModel: ThrustModel {
    /// One quasi-steady evaluation; `was_unstarted` is the latch: the engine was unstarted at
    /// the last evaluation.
    fn evaluate_latched(
        &self,
        flight: &FlightCondition,
        fuel: Fuel,
        was_unstarted: bool,
    ) -> Result<LoopEvaluation, Error>;

    /// Whether the flight condition lies in the inlet table, which the loop watches at every
    /// step, between evaluations too.
    fn in_table(&self, flight: &FlightCondition) -> Result<bool, Error>;

    /// True for a model cheap enough (a closed form) to be evaluated at every step rather
    /// than held and extrapolated between evaluations.
    fn evaluates_every_step(&self) -> bool {
        false
    }
}

impl PropulsionModel for ParkerFit {
    /// The fit has no isolator (no margin, no latch) and no table: every condition is in it.
    fn evaluate_latched(
        &self,
        flight: &FlightCondition,
        fuel: Fuel,
        _was_unstarted: bool,
    ) -> Result<LoopEvaluation, Error> {
        Ok(LoopEvaluation {
            propulsion: self.evaluate(flight, fuel),
            in_table: true,
            started_margins: None,
            tt4_k: None,
        })
    }

    fn in_table(&self, _flight: &FlightCondition) -> Result<bool, Error> {
        Ok(true)
    }

    fn evaluates_every_step(&self) -> bool {
        true
    }
}

/// What the engine needs to know about the flight: the transfer variables of paper section 2.3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightCondition {
    pub mach: f64,
    pub velocity_m_s: f64,
    pub altitude_m: f64,
    /// Angle of attack the intake sees, rad (the trim value in the uncoupled model).
    pub alpha_rad: f64,
    pub air: AirState,
}

impl FlightCondition {
    /// The condition at flight Mach `mach` and altitude `altitude_m` in `atmosphere` (a model,
    /// or a model with departures), with the intake at `alpha_rad`.
    pub fn new(
        atmosphere: impl Into<crate::physics::atmosphere::Air>,
        mach: f64,
        altitude_m: f64,
        alpha_rad: f64,
    ) -> Result<Self, Error> {
        let air = atmosphere.into().at(altitude_m)?;
        Ok(FlightCondition {
            mach,
            velocity_m_s: mach * air.speed_of_sound_m_s,
            altitude_m,
            alpha_rad,
            air,
        })
    }
}

/// Equivalence ratios of the two injection stages (stage 1 upstream, stage 2 downstream).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Fuel {
    pub phi1: f64,
    pub phi2: f64,
}

impl Fuel {
    pub fn total(&self) -> f64 {
        self.phi1 + self.phi2
    }
}

/// Operating mode of the dual-mode engine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    Scram,
    Ram,
    Unstarted,
    /// The zero-dimensional fit has no notion of mode.
    Unmodelled,
}

/// The engine's answer to one quasi-steady evaluation, per metre of span.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Propulsion {
    /// Thrust along the body x axis, N/m.
    pub thrust_n_per_m: f64,
    /// Pitching moment of the thrust about the centre of gravity (z_T T), N m/m.
    pub thrust_moment_nm_per_m: f64,
    /// Captured air mass flow, kg/(s m); `None` where the model does not compute it.
    pub mdot_air_kg_s_per_m: Option<f64>,
    /// Safety margin 1 - s/L_iso in [0, 1]; `None` for models without an isolator.
    pub margin: Option<f64>,
    pub mode: Mode,
}

/// Which engine model a run uses; the names are those of the scenario format and the CLI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EngineKind {
    #[default]
    OneD,
    ParkerFit,
}

/// The engine of a given kind, as a simulation or a query owns it: the one factory. Both
/// kinds take the thrust moment arm from `thrust_moment_arm_m`.
#[derive(Debug, Clone)]
pub enum Powerplant {
    ParkerFit(ParkerFit),
    OneD(Scramjet),
}

impl Powerplant {
    /// The engine of `kind` with `params` (checked).
    pub fn new(kind: EngineKind, params: &ScramjetParams) -> Result<Powerplant, Error> {
        Ok(match kind {
            EngineKind::ParkerFit => {
                Powerplant::ParkerFit(ParkerFit::new(params.thrust_moment_arm_m))
            }
            EngineKind::OneD => Powerplant::OneD(Scramjet::new(params.clone())?),
        })
    }

    /// The engine ready for many evaluations (the one-d engine's march grid built once), as
    /// the one interface the time loop, trim and linearisation use.
    pub fn prepare(&self) -> Result<Box<dyn PropulsionModel + '_>, Error> {
        Ok(match self {
            Powerplant::ParkerFit(p) => Box::new(*p),
            Powerplant::OneD(s) => Box::new(s.prepare()?),
        })
    }
}

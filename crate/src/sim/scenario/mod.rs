//! The scenario file: what users write, the page edits and a share link carries.
//!
//! JSON, versioned; unknown fields are rejected, optional fields take the defaults below, and
//! every number is range-checked by [`Scenario::validate`] with a message naming the field.
//! The field names are an interface other tools rely on: extend, never rename.
//!
//! Every range is declared once, in [`SCENARIO_RANGES`] (and the engine's in
//! [`PARAM_RANGES`](crate::engine::params::PARAM_RANGES)): the checks (ranges.rs) read it, and so
//! does the JSON Schema of the format (`super::schema`, `aeroprop schema`), from which the
//! page takes its limits. The doc comments of the types are the schema's descriptions.

mod inputs;
mod json;
mod ranges;

use super::protection::EngineProtection;
use crate::control::LqrWeights;
use crate::engine::{EngineKind, ScramjetParams};
use crate::error::Error;
use crate::physics::atmosphere::{Air, Atmosphere, AtmosphereParams};
use crate::range::Range;
use crate::vehicle::TrimKind;
pub use inputs::{
    AltitudeCommand, CommandShaping, ElevatorDisturbance, FuelSchedule, FuelStep, FUEL_STAGES,
};
pub(crate) use json::{json_reason, syntax_error_field};
use ranges::*;
pub use ranges::{mach_range, INITIAL_ALTITUDE_RANGE_M, SCENARIO_RANGES};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The scenario format version this build reads and writes.
pub const SCENARIO_VERSION: u32 = 1;

/// A simulation scenario: an operating point to trim at, the models to run, the inputs over
/// time and the controller's weights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(title = "aeroprop scenario")]
pub struct Scenario {
    /// The format version: this build reads 1.
    #[schemars(title = "Version")]
    pub version: u32,
    /// Free text, shown with the results.
    #[serde(default)]
    #[schemars(title = "Name")]
    pub name: String,
    /// Length of the run.
    #[serde(default = "default_duration")]
    #[schemars(title = "Duration")]
    pub duration_s: f64,
    /// Fixed integration step of the vehicle (fourth-order Runge-Kutta).
    #[serde(default = "default_dt")]
    #[schemars(title = "Step dt")]
    pub dt_s: f64,
    /// Spacing of the output samples (rounded to a whole number of steps).
    #[serde(default = "default_sample")]
    #[schemars(title = "Output every")]
    pub sample_s: f64,
    /// The operating point the vehicle is trimmed at, where the run starts.
    pub initial: Initial,
    /// Which of the paper's two models to run: the engine coupled to the airframe's attitude,
    /// the uncoupled one, or both overlaid.
    #[serde(default)]
    #[schemars(title = "Coupling")]
    pub coupling: CouplingChoice,
    /// The engine model: the one-dimensional dual-mode scramjet, or Parker's thrust fit.
    #[serde(default)]
    #[schemars(title = "Engine")]
    pub engine: EngineKind,
    /// The atmosphere model.
    #[serde(default)]
    #[schemars(title = "Atmosphere")]
    pub atmosphere: Atmosphere,
    /// Departures of the air flown from the atmosphere model: a factor on the density and an
    /// offset of the temperature at every altitude (1 and 0 by default), as an ensemble
    /// disperses them.
    #[serde(default)]
    #[schemars(title = "Atmosphere departures")]
    pub atmosphere_params: AtmosphereParams,
    /// Changes of a stage's equivalence ratio during the run.
    #[serde(default)]
    #[schemars(title = "Fuel steps")]
    pub fuel_steps: Vec<FuelStep>,
    /// The pilot's fuel demand as a table over the flight Mach number, interpolated linearly
    /// between its points and held at the end values outside the table (the flight Mach at
    /// each step's start); the fuel steps are added to it. Absent: the demand is the trim's
    /// fuel plus the fuel steps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(title = "Fuel schedule in Mach")]
    pub fuel_schedule: Option<FuelSchedule>,
    /// Offsets added to the controller's elevator command.
    #[serde(default)]
    #[schemars(title = "Elevator disturbances")]
    pub elevator_disturbances: Vec<ElevatorDisturbance>,
    /// The altitude command: the reference model (`command_shaping`) turns it into the
    /// reference the controller tracks.
    #[serde(default)]
    #[schemars(title = "Altitude command")]
    pub altitude_command: AltitudeCommand,
    /// The reference model between the altitude command and the controller: its climb-rate
    /// and vertical-acceleration limits. A command already within them passes unchanged.
    #[serde(default)]
    #[schemars(title = "Command shaping")]
    pub command_shaping: CommandShaping,
    /// The LQR design's weights (eq. 8).
    #[serde(default)]
    #[schemars(title = "Controller weights (LQR)")]
    pub controller: LqrWeights,
    /// The one-dimensional scramjet's geometry and model parameters; any field may be given,
    /// the others keep their calibrated defaults.
    #[serde(default)]
    #[schemars(title = "Engine parameters")]
    pub engine_params: ScramjetParams,
    /// Scale factors on the airframe's aerodynamic fits, mass and pitch inertia, 1 by default:
    /// the model's uncertainty, as an ensemble disperses it.
    #[serde(default)]
    #[schemars(title = "Airframe scale factors")]
    pub vehicle_params: VehicleScales,
    /// The limit regulator between the fuel demand (the fuel above) and the valves: it keeps
    /// the margin and the combustor-exit total temperature within limits by shifting fuel
    /// from stage 1 to stage 2, and cutting it when that is not enough. Absent: off.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(title = "Engine protection")]
    pub engine_protection: Option<EngineProtection>,
}

/// Factors on the airframe model (docs/model.md section 1): each multiplies every coefficient
/// of its fit (lift, drag, pitching moment) or the mass or pitch inertia. 1 is the published
/// model; with every factor 1 the run is bit for bit the unscaled one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleScales {
    /// Factor on every lift coefficient (C_L^alpha, C_L^de, C_L^0).
    #[schemars(title = "Lift")]
    pub lift_scale: f64,
    /// Factor on every drag coefficient.
    #[schemars(title = "Drag")]
    pub drag_scale: f64,
    /// Factor on every pitching-moment coefficient, the elevator's included.
    #[schemars(title = "Pitching moment")]
    pub moment_scale: f64,
    /// Factor on the mass.
    #[schemars(title = "Mass")]
    pub mass_scale: f64,
    /// Factor on the pitch moment of inertia.
    #[schemars(title = "Pitch inertia")]
    pub inertia_scale: f64,
}

impl Default for VehicleScales {
    fn default() -> Self {
        VehicleScales {
            lift_scale: 1.0,
            drag_scale: 1.0,
            moment_scale: 1.0,
            mass_scale: 1.0,
            inertia_scale: 1.0,
        }
    }
}

impl VehicleScales {
    pub fn is_nominal(&self) -> bool {
        *self == VehicleScales::default()
    }

    /// The vehicle's parameters with the factors applied.
    pub fn apply(&self, p: &crate::vehicle::VehicleParams) -> crate::vehicle::VehicleParams {
        let mut p = *p;
        let a = &mut p.aero;
        for c in [&mut a.cl_alpha, &mut a.cl_de, &mut a.cl_0] {
            *c *= self.lift_scale;
        }
        for c in [
            &mut a.cd_alpha2,
            &mut a.cd_alpha,
            &mut a.cd_de2,
            &mut a.cd_de,
            &mut a.cd_0,
        ] {
            *c *= self.drag_scale;
        }
        for c in [&mut a.cm_alpha2, &mut a.cm_alpha, &mut a.cm_0, &mut a.cm_de] {
            *c *= self.moment_scale;
        }
        p.mass_kg_per_m *= self.mass_scale;
        p.iyy_kg_m2_per_m *= self.inertia_scale;
        p
    }

    fn values(&self) -> [(&'static Range, f64); 5] {
        [
            (&LIFT_SCALE, self.lift_scale),
            (&DRAG_SCALE, self.drag_scale),
            (&MOMENT_SCALE, self.moment_scale),
            (&MASS_SCALE, self.mass_scale),
            (&INERTIA_SCALE, self.inertia_scale),
        ]
    }
}

fn default_duration() -> f64 {
    30.0
}
fn default_dt() -> f64 {
    0.01
}
fn default_sample() -> f64 {
    0.05
}

/// The operating point the vehicle is trimmed at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// Flight Mach number.
    #[schemars(title = "Mach")]
    pub mach: f64,
    /// Geometric altitude.
    #[schemars(title = "Altitude")]
    pub altitude_m: f64,
    /// Stage-1 equivalence ratio. Fixed-fuel trim: held; full trim: the first guess (retried
    /// from 0.3 if it fails).
    #[serde(default = "default_phi1")]
    #[schemars(title = "φ1")]
    pub phi1: f64,
    /// Stage-2 equivalence ratio, held by the trim.
    #[serde(default)]
    #[schemars(title = "φ2")]
    pub phi2: f64,
    /// Full trim solves for phi1 (with the elevator and alpha); fixed-fuel trim keeps the
    /// given phi1 and lets the vehicle accelerate.
    #[serde(default)]
    #[schemars(title = "Trim")]
    pub trim: TrimKind,
}

fn default_phi1() -> f64 {
    0.33
}

/// Which models a run simulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum CouplingChoice {
    /// coupled only
    Coupled,
    /// uncoupled only
    Uncoupled,
    /// both, overlaid
    #[default]
    Both,
}

/// One model of the pair the paper compares (docs/model.md section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// The engine sees the actual alpha, Mach and altitude; the vehicle feels the actual thrust
    /// and thrust moment.
    Coupled,
    /// The intake sees the trim alpha (with the actual Mach and altitude) and the thrust moment
    /// is held at its trim value; the thrust still acts along the body axis.
    Uncoupled,
}

impl CouplingChoice {
    pub fn models(self) -> Vec<Model> {
        match self {
            CouplingChoice::Coupled => vec![Model::Coupled],
            CouplingChoice::Uncoupled => vec![Model::Uncoupled],
            CouplingChoice::Both => vec![Model::Coupled, Model::Uncoupled],
        }
    }
}

/// Largest number of integration steps one run may take (keeps a page responsive).
pub const MAX_STEPS: f64 = 200_000.0;

/// The work budget: integration steps x models x combustor cells. The time loop evaluates
/// the engine at most once per step and model, and an evaluation costs in proportion to its
/// cells, so this bounds a run's worst case (every step an evaluation: about 15 s natively in
/// ram mode at the budget); a typical run evaluates the engine at one step in five to twenty.
/// The budget admits the largest step count at the default 30 cells for both models.
pub const MAX_WORK: f64 = MAX_STEPS * 2.0 * 30.0;

/// Most entries in `fuel_steps` and in `elevator_disturbances` (each). Both lists are read
/// at every step of every model, so their length multiplies the run's cost outside the
/// budget; a few hundred entries is more than any schedule needs, and at this cap their share
/// of a run at the budget is small (docs/scenarios.md, the limits of a run).
pub const MAX_SCHEDULE_ENTRIES: usize = 200;

impl Scenario {
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scenario always serialises")
    }

    /// Range checks on every number, each error naming its field.
    pub fn validate(&self) -> Result<(), Error> {
        if self.version != SCENARIO_VERSION {
            return Err(Error::invalid(
                "version",
                format!(
                    "this build reads version {SCENARIO_VERSION}, not {}",
                    self.version
                ),
            ));
        }
        self.check(&DURATION, DURATION.path, self.duration_s, &[])?;
        self.check(&DT, DT.path, self.dt_s, &[])?;
        self.check(&SAMPLE, SAMPLE.path, self.sample_s, &[])?;
        if self.duration_s / self.dt_s > MAX_STEPS {
            return Err(Error::invalid(
                "dt_s",
                format!("duration_s / dt_s may be at most {MAX_STEPS} steps"),
            ));
        }
        self.validate_work()?;
        self.validate_initial()?;
        for (field, len) in [
            ("fuel_steps", self.fuel_steps.len()),
            ("elevator_disturbances", self.elevator_disturbances.len()),
        ] {
            if len > MAX_SCHEDULE_ENTRIES {
                return Err(Error::invalid(
                    field,
                    format!("{len} entries: at most {MAX_SCHEDULE_ENTRIES}"),
                ));
            }
        }
        for (i, step) in self.fuel_steps.iter().enumerate() {
            self.check(&FUEL_T, &FUEL_T.at(i), step.t_s, &[])?;
            self.check(&FUEL_RAMP, &FUEL_RAMP.at(i), step.ramp_s, &[])?;
            self.check(&FUEL_DELTA, &FUEL_DELTA.at(i), step.delta_phi, &[])?;
            if !FUEL_STAGES.contains(&step.stage) {
                return Err(Error::invalid(
                    format!("fuel_steps[{i}].stage"),
                    "must be 1 or 2",
                ));
            }
        }
        for (i, d) in self.elevator_disturbances.iter().enumerate() {
            let start = [("start_s", d.start_s)];
            self.check(&ELEVATOR_START, &ELEVATOR_START.at(i), d.start_s, &[])?;
            self.check(&ELEVATOR_END, &ELEVATOR_END.at(i), d.end_s, &start)?;
            self.check(&ELEVATOR_DELTA, &ELEVATOR_DELTA.at(i), d.delta_deg, &[])?;
        }
        self.validate_fuel_schedule()?;
        self.validate_altitude_command()?;
        for (range, value) in self.command_shaping.values() {
            self.check(range, range.path, value, &[])?;
        }
        for (range, value) in self.vehicle_params.values() {
            self.check(range, range.path, value, &[])?;
        }
        self.atmosphere_params.validate()?;
        self.controller.validate()?;
        if let Some(schedule) = &self.controller.schedule {
            schedule.validate(mach_range(self.engine))?;
        }
        self.engine_params.validate()?;
        self.validate_protection()
    }

    fn validate_fuel_schedule(&self) -> Result<(), Error> {
        let Some(table) = &self.fuel_schedule else {
            return Ok(());
        };
        let n = table.mach.len();
        if n == 0 {
            return Err(Error::invalid(
                "fuel_schedule.mach",
                "needs at least one point",
            ));
        }
        if n > MAX_SCHEDULE_ENTRIES {
            return Err(Error::invalid(
                "fuel_schedule.mach",
                format!("{n} entries: at most {MAX_SCHEDULE_ENTRIES}"),
            ));
        }
        for (field, len) in [
            ("fuel_schedule.phi1", table.phi1.len()),
            ("fuel_schedule.phi2", table.phi2.len()),
        ] {
            if len != n {
                return Err(Error::invalid(
                    field,
                    format!("{len} entries: one for each of the {n} Mach numbers"),
                ));
            }
        }
        for i in 0..n {
            self.check(&SCHEDULE_MACH, &SCHEDULE_MACH.at(i), table.mach[i], &[])?;
            self.check(&SCHEDULE_PHI1, &SCHEDULE_PHI1.at(i), table.phi1[i], &[])?;
            self.check(&SCHEDULE_PHI2, &SCHEDULE_PHI2.at(i), table.phi2[i], &[])?;
            if i > 0 && table.mach[i] <= table.mach[i - 1] {
                return Err(Error::invalid(
                    SCHEDULE_MACH.at(i),
                    format!(
                        "{} is not above the Mach before it ({}): the table's Mach numbers \
                         increase strictly",
                        table.mach[i],
                        table.mach[i - 1]
                    ),
                ));
            }
        }
        Ok(())
    }

    fn validate_protection(&self) -> Result<(), Error> {
        let Some(p) = &self.engine_protection else {
            return Ok(());
        };
        for (range, value) in [
            (&PROTECTION_MARGIN, p.margin_min),
            (&PROTECTION_TT4, p.tt4_max_k),
            (&PROTECTION_PHI2, p.phi2_max),
            (&PROTECTION_RATE1, p.stage1_rate_per_s),
            (&PROTECTION_RATE2, p.stage2_rate_per_s),
        ] {
            self.check(range, range.path, value, &[])?;
        }
        if self.engine != EngineKind::OneD {
            return Err(Error::invalid(
                "engine_protection",
                "needs the one-d engine: the Parker fit has no margin or combustor temperature \
                 to protect",
            ));
        }
        p.validate_against_inlet(self.inlet_total_temperature_k()?)
    }

    /// The air the run flies in: the atmosphere model with the scenario's departures.
    pub fn air(&self) -> Air {
        Air {
            model: self.atmosphere,
            params: self.atmosphere_params,
        }
    }

    /// The free stream's total temperature at the initial condition (the engine's air, an
    /// adiabatic inlet): the least temperature the combustor's exit can have.
    pub fn inlet_total_temperature_k(&self) -> Result<f64, Error> {
        let air = self.air().at(self.initial.altitude_m)?;
        let v = self.initial.mach * air.speed_of_sound_m_s;
        let gas = self.engine_params.thermo().air();
        gas.temperature_from_enthalpy(gas.enthalpy(air.temperature_k) + 0.5 * v * v, 1000.0)
    }

    /// Steps x models x combustor cells, the measure [`MAX_WORK`] bounds.
    pub fn work(&self) -> f64 {
        let steps = (self.duration_s / self.dt_s).round();
        let models = self.coupling.models().len() as f64;
        let cells = match self.engine {
            EngineKind::OneD => self.engine_params.combustor_cells as f64,
            // The fit costs about what one combustor cell does.
            EngineKind::ParkerFit => 1.0,
        };
        steps * models * cells
    }

    /// This scenario when its [`work`](Self::work) is within `budget`; otherwise a copy cut
    /// short to fit it, every time (fuel steps and ramps, disturbances, the altitude command)
    /// clamped into the shorter run. `None` when even 0.1 s is over the budget or the copy does
    /// not validate. For bounded checks that run many scenarios (property tests, fuzzing).
    pub fn cut_to_work(&self, budget: f64) -> Option<Scenario> {
        let work = self.work();
        if work <= budget {
            return Some(self.clone());
        }
        let duration = (self.duration_s * budget / work).max(0.1);
        let mut b = self.clone();
        b.duration_s = duration;
        b.sample_s = b.sample_s.min(duration);
        let clamp = |t: &mut f64| *t = t.clamp(0.0, duration);
        for step in &mut b.fuel_steps {
            clamp(&mut step.t_s);
            clamp(&mut step.ramp_s);
        }
        for d in &mut b.elevator_disturbances {
            clamp(&mut d.start_s);
            clamp(&mut d.end_s);
        }
        match &mut b.altitude_command {
            AltitudeCommand::Hold {} => {}
            AltitudeCommand::Step { t_s, .. } => clamp(t_s),
            AltitudeCommand::Ramp { start_s, end_s, .. }
            | AltitudeCommand::ConstantQClimb { start_s, end_s, .. } => {
                clamp(start_s);
                clamp(end_s);
            }
        }
        (b.work() <= budget && b.validate().is_ok()).then_some(b)
    }

    fn validate_work(&self) -> Result<(), Error> {
        let work = self.work();
        if work <= MAX_WORK {
            return Ok(());
        }
        let steps = (self.duration_s / self.dt_s).round();
        Err(Error::invalid(
            "dt_s",
            format!(
                "the run would take {steps} steps x {} model(s) x {} combustor cells = {work:.3e}, \
                 above the work budget of {MAX_WORK:.3e}: raise dt_s, shorten duration_s, \
                 lower engine_params.combustor_cells or run one model (coupling)",
                self.coupling.models().len(),
                self.engine_params.combustor_cells
            ),
        ))
    }
}

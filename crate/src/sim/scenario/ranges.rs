//! The scenario's declared ranges: each field's bounds and unit ([`SCENARIO_RANGES`]), the
//! initial Mach's by engine, and the range at a concrete path ([`Scenario::range_at`]).

use super::{AltitudeCommand, Scenario};
use crate::control::lqr::{Q_WEIGHT, R_WEIGHT};
use crate::control::schedule::DESIGN_MACH;
use crate::engine::EngineKind;
use crate::error::Error;
use crate::physics::atmosphere;

use crate::range::{self, Bound, Range};

pub(super) const DURATION: Range = Range::new("duration_s", 0.1, 600.0, "s");
pub(super) const DT: Range = Range::new("dt_s", 1e-4, 0.05, "s");
pub(super) const SAMPLE: Range = Range::between(
    "sample_s",
    Bound::Field("dt_s"),
    Bound::Field("duration_s"),
    "s",
);
/// Above 50 km no trim exists for this vehicle at Mach 4-7 (too little dynamic pressure for
/// any elevator), and below 5 km the dynamic pressure is far outside anything the airframe or
/// the inlet table describe.
pub(super) const ALTITUDE: Range = Range::new("initial.altitude_m", 5_000.0, 50_000.0, "m");
pub(super) const PHI1: Range = Range::new("initial.phi1", 0.0, 2.0, "");
pub(super) const PHI2: Range = Range::new("initial.phi2", 0.0, 2.0, "");
/// A time within the run.
const fn in_run(path: &'static str) -> Range {
    Range::between(path, Bound::At(0.0), Bound::Field("duration_s"), "s")
}
/// An end time: after its start, within the run.
const fn end_of(path: &'static str) -> Range {
    Range::between(
        path,
        Bound::Field("start_s"),
        Bound::Field("duration_s"),
        "s",
    )
}
pub(super) const FUEL_T: Range = in_run("fuel_steps[].t_s");
pub(super) const FUEL_RAMP: Range = in_run("fuel_steps[].ramp_s");
pub(super) const FUEL_DELTA: Range = Range::new("fuel_steps[].delta_phi", -2.0, 2.0, "");
/// The fuel schedule's Mach numbers: the fit's flight Mach range (the one-d engine's inlet
/// table is narrower; a schedule may reach past it, held flat).
pub(super) const SCHEDULE_MACH: Range = Range::new("fuel_schedule.mach[]", 1.0, 15.0, "");
pub(super) const SCHEDULE_PHI1: Range = Range::new("fuel_schedule.phi1[]", 0.0, 2.0, "");
pub(super) const SCHEDULE_PHI2: Range = Range::new("fuel_schedule.phi2[]", 0.0, 2.0, "");
pub(super) const ELEVATOR_START: Range = in_run("elevator_disturbances[].start_s");
pub(super) const ELEVATOR_END: Range = end_of("elevator_disturbances[].end_s");
pub(super) const ELEVATOR_DELTA: Range =
    Range::new("elevator_disturbances[].delta_deg", -10.0, 10.0, "deg");
pub(super) const COMMAND_T: Range = in_run("altitude_command.t_s");
pub(super) const COMMAND_DELTA: Range =
    Range::new("altitude_command.delta_m", -5000.0, 5000.0, "m");
pub(super) const COMMAND_START: Range = in_run("altitude_command.start_s");
pub(super) const COMMAND_END: Range = end_of("altitude_command.end_s");
pub(super) const COMMAND_RATE: Range =
    Range::new("altitude_command.rate_m_s", -200.0, 200.0, "m/s");
pub(super) const COMMAND_ACCELERATION: Range =
    Range::new("altitude_command.acceleration_m_s2", -20.0, 20.0, "m/s²");
/// A climb rate from a walk (0.1 m/s) to the fastest ramp the command takes.
pub(super) const SHAPING_RATE: Range =
    Range::new("command_shaping.climb_rate_max_m_s", 0.1, 200.0, "m/s");
/// From a hundredth of a g to 5 g, beyond anything this airframe's lift gives.
pub(super) const SHAPING_ACCEL: Range = Range::new(
    "command_shaping.vertical_accel_max_m_s2",
    0.01,
    50.0,
    "m/s²",
);
/// 0: every corner of the command is shaped; 400 m/s passes any the command can have.
pub(super) const SHAPING_RATE_CHANGE: Range =
    Range::new("command_shaping.rate_change_max_m_s", 0.0, 400.0, "m/s");
/// Airframe factors: half to twice the published model, far wider than any fit's uncertainty.
pub(super) const LIFT_SCALE: Range = Range::new("vehicle_params.lift_scale", 0.5, 2.0, "");
pub(super) const DRAG_SCALE: Range = Range::new("vehicle_params.drag_scale", 0.5, 2.0, "");
pub(super) const MOMENT_SCALE: Range = Range::new("vehicle_params.moment_scale", 0.5, 2.0, "");
pub(super) const MASS_SCALE: Range = Range::new("vehicle_params.mass_scale", 0.5, 2.0, "");
pub(super) const INERTIA_SCALE: Range = Range::new("vehicle_params.inertia_scale", 0.5, 2.0, "");
pub(super) const PROTECTION_MARGIN: Range =
    Range::new("engine_protection.margin_min", 0.0, 0.9, "");
/// The upper end is beyond any fuel this engine burns; the lower one a floor below every
/// inlet total temperature of the flight envelope's Mach 4 (the check against the actual
/// inlet is [`EngineProtection::validate_against_inlet`]).
pub(super) const PROTECTION_TT4: Range =
    Range::new("engine_protection.tt4_max_k", 500.0, 4000.0, "K");
pub(super) const PROTECTION_PHI2: Range = Range::new("engine_protection.phi2_max", 0.0, 2.0, "");
/// Rates above zero: a valve that cannot move is no regulator.
pub(super) const PROTECTION_RATE1: Range =
    Range::new("engine_protection.stage1_rate_per_s", 0.01, 100.0, "1/s");
pub(super) const PROTECTION_RATE2: Range =
    Range::new("engine_protection.stage2_rate_per_s", 0.01, 100.0, "1/s");

/// Every declared range of the scenario's own fields, in the order they are checked (each
/// written once: the controller's weights are `LqrWeights::validate`'s, the air's departures
/// `AtmosphereParams::validate`'s); the
/// initial Mach's range depends on the engine ([`mach_range`]); the engine parameters'
/// ranges are [`PARAM_RANGES`](crate::engine::params::PARAM_RANGES).
pub const SCENARIO_RANGES: [Range; 38] = [
    DURATION,
    DT,
    SAMPLE,
    ALTITUDE,
    PHI1,
    PHI2,
    FUEL_T,
    FUEL_RAMP,
    FUEL_DELTA,
    SCHEDULE_MACH,
    SCHEDULE_PHI1,
    SCHEDULE_PHI2,
    ELEVATOR_START,
    ELEVATOR_END,
    ELEVATOR_DELTA,
    COMMAND_T,
    COMMAND_DELTA,
    COMMAND_START,
    COMMAND_END,
    COMMAND_RATE,
    COMMAND_ACCELERATION,
    SHAPING_RATE,
    SHAPING_ACCEL,
    SHAPING_RATE_CHANGE,
    Q_WEIGHT,
    R_WEIGHT,
    LIFT_SCALE,
    DRAG_SCALE,
    MOMENT_SCALE,
    MASS_SCALE,
    INERTIA_SCALE,
    atmosphere::DENSITY_SCALE,
    atmosphere::TEMPERATURE_OFFSET,
    PROTECTION_MARGIN,
    PROTECTION_TT4,
    PROTECTION_PHI2,
    PROTECTION_RATE1,
    PROTECTION_RATE2,
];

/// The range of the initial Mach number with each engine: the one-dimensional engine is
/// defined over its inlet table; the fit reaches further.
pub fn mach_range(engine: EngineKind) -> (f64, f64) {
    match engine {
        EngineKind::OneD => crate::engine::inlet::TABLE_MACH_RANGE,
        EngineKind::ParkerFit => (1.0, 15.0),
    }
}

impl Scenario {
    /// The declared range of the number at `path` (a concrete path such as `fuel_steps[1].t_s`
    /// or `engine_params.injector_stations_m[0]`), a bound that names another field resolved in
    /// this scenario (the run's duration, an end's start); `None` for a field with no declared
    /// range. What a dispersed field is truncated to (crate::ensemble).
    pub fn range_at(&self, path: &str) -> Option<(f64, f64)> {
        if path == "initial.mach" || generic_path(path) == DESIGN_MACH.path {
            return Some(mach_range(self.engine));
        }
        let generic = generic_path(path);
        let value = serde_json::to_value(self).ok()?;
        let parent = path.rsplit_once('.').map(|(p, _)| p);
        let resolve = |bound: Bound| match bound {
            Bound::At(v) => Some(v),
            Bound::Field(name) => {
                let sibling = parent.map(|p| format!("{p}.{name}"));
                sibling
                    .and_then(|s| crate::sim::paths::get(&value, &s, &s).ok())
                    .or_else(|| crate::sim::paths::get(&value, name, name).ok())
            }
        };
        let params = crate::engine::params::PARAM_RANGES.iter().map(|p| &p.range);
        let r = SCENARIO_RANGES
            .iter()
            .chain(params)
            .find(|r| r.path == generic)?;
        Some((resolve(r.min)?, resolve(r.max)?))
    }
}

/// `a[3].b[0]` -> `a[].b[]`: a concrete path as the range tables write it.
fn generic_path(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    let mut in_index = false;
    for c in path.chars() {
        match c {
            '[' => {
                in_index = true;
                out.push('[');
            }
            ']' => {
                in_index = false;
                out.push(']');
            }
            _ if in_index => {}
            _ => out.push(c),
        }
    }
    out
}

/// The range of the initial altitude, m ([`SCENARIO_RANGES`]' `initial.altitude_m`).
pub const INITIAL_ALTITUDE_RANGE_M: (f64, f64) = ALTITUDE.bounds();

/// The checks of the scenario's numbers against their ranges.
impl Scenario {
    /// Checks `value` against a declared range; `siblings` are the fields of the same object
    /// a bound may name (top-level fields are looked up here).
    pub(super) fn check(
        &self,
        range: &Range,
        field: &str,
        value: f64,
        siblings: &[(&str, f64)],
    ) -> Result<f64, Error> {
        let resolve = |bound: Bound| match bound {
            Bound::At(v) => v,
            Bound::Field(name) => siblings
                .iter()
                .find(|(n, _)| *n == name)
                .map(|&(_, v)| v)
                .unwrap_or(match name {
                    "duration_s" => self.duration_s,
                    "dt_s" => self.dt_s,
                    // An unknown name refuses every value (the tests check each bound resolves).
                    _ => f64::NAN,
                }),
        };
        range.check_within(field, value, resolve(range.min), resolve(range.max))
    }

    pub(super) fn validate_initial(&self) -> Result<(), Error> {
        let (mach_min, mach_max) = mach_range(self.engine);
        let init = &self.initial;
        range::check("initial.mach", init.mach, mach_min, mach_max, "")?;
        self.check(&ALTITUDE, ALTITUDE.path, init.altitude_m, &[])?;
        self.check(&PHI1, PHI1.path, init.phi1, &[])?;
        self.check(&PHI2, PHI2.path, init.phi2, &[])?;
        Ok(())
    }

    /// The start and end of a ramp or climb (the end's bound may name the start).
    fn check_command_window(&self, start_s: f64, end_s: f64) -> Result<f64, Error> {
        self.check(&COMMAND_START, COMMAND_START.path, start_s, &[])?;
        let start = [("start_s", start_s)];
        self.check(&COMMAND_END, COMMAND_END.path, end_s, &start)
    }

    pub(super) fn validate_altitude_command(&self) -> Result<(), Error> {
        match self.altitude_command {
            AltitudeCommand::Hold {} => Ok(()),
            AltitudeCommand::Step { t_s, delta_m } => {
                self.check(&COMMAND_T, COMMAND_T.path, t_s, &[])?;
                self.check(&COMMAND_DELTA, COMMAND_DELTA.path, delta_m, &[])
                    .map(drop)
            }
            AltitudeCommand::Ramp {
                start_s,
                end_s,
                rate_m_s,
            } => {
                self.check_command_window(start_s, end_s)?;
                self.check(&COMMAND_RATE, COMMAND_RATE.path, rate_m_s, &[])
                    .map(drop)
            }
            AltitudeCommand::ConstantQClimb {
                start_s,
                end_s,
                acceleration_m_s2,
            } => {
                self.check_command_window(start_s, end_s)?;
                if let Some(a) = acceleration_m_s2 {
                    let range = &COMMAND_ACCELERATION;
                    self.check(range, range.path, a, &[])?;
                }
                Ok(())
            }
        }
    }
}

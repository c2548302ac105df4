//! The paper's four cases (docs/model.md section 9), each run with both models side by side,
//! and three cases of the engine protection (docs/model.md section 11): an acceleration
//! without and with it, and the paper's critical case with it.
//!
//! All four use the same engine geometry and controller weights (the defaults); nothing is
//! tuned per case. Where the paper cruises at a given phi1 the trim is fixed-fuel: alpha and de
//! are trimmed, and the vehicle is left with the acceleration that fuel gives.

use super::protection::EngineProtection;
use super::scenario::{
    AltitudeCommand, CommandShaping, CouplingChoice, ElevatorDisturbance, FuelSchedule, FuelStep,
    Initial, Scenario, VehicleScales, SCENARIO_VERSION,
};
use crate::control::schedule::{DesignAltitude, GainSchedule};
use crate::control::LqrWeights;
use crate::engine::{EngineKind, ScramjetParams};
use crate::physics::atmosphere::{Atmosphere, AtmosphereParams};
use crate::vehicle::TrimKind;

/// Every preset: the paper's four cases ([`PAPER_CASES`]), then the engine protection's, then
/// the ascents through the flight corridor.
pub const NAMES: [&str; 9] = [
    "controller-check",
    "fuel-step",
    "elevator-disturbance",
    "critical-engine",
    "acceleration",
    "acceleration-protected",
    "critical-engine-protected",
    "ascent",
    "ascent-protected",
];

/// The paper's four cases (its Fig. 7, 9, 10, 11), the first of [`NAMES`].
pub const PAPER_CASES: [&str; 4] = [NAMES[0], NAMES[1], NAMES[2], NAMES[3]];

pub fn preset(name: &str) -> Option<Scenario> {
    let base = |name: &str, mach: f64, altitude_m: f64, phi1: f64| Scenario {
        version: SCENARIO_VERSION,
        name: name.to_string(),
        duration_s: 30.0,
        dt_s: 0.01,
        sample_s: 0.05,
        initial: Initial {
            mach,
            altitude_m,
            phi1,
            phi2: 0.0,
            trim: TrimKind::FixedFuel,
        },
        coupling: CouplingChoice::Both,
        engine: EngineKind::OneD,
        atmosphere: Atmosphere::Us76,
        atmosphere_params: AtmosphereParams::default(),
        fuel_steps: Vec::new(),
        fuel_schedule: None,
        elevator_disturbances: Vec::new(),
        altitude_command: AltitudeCommand::Hold {},
        command_shaping: CommandShaping::default(),
        controller: LqrWeights::default(),
        engine_params: ScramjetParams::default(),
        vehicle_params: VehicleScales::default(),
        engine_protection: None,
    };
    let disturbance = |delta_deg: f64| {
        vec![ElevatorDisturbance {
            start_s: 15.0,
            end_s: 25.0,
            delta_deg,
        }]
    };
    Some(match name {
        // Fig. 7: climb at constant dynamic pressure for 20 s, then hold for 10 s.
        "controller-check" => Scenario {
            altitude_command: AltitudeCommand::ConstantQClimb {
                start_s: 0.0,
                end_s: 20.0,
                acceleration_m_s2: None,
            },
            ..base(name, 5.0, 22_030.0, 0.33)
        },
        // Fig. 9: phi1 +0.25 at 15 s and back at 25 s.
        "fuel-step" => Scenario {
            fuel_steps: vec![
                FuelStep::step(15.0, 1, 0.25),
                FuelStep::step(25.0, 1, -0.25),
            ],
            ..base(name, 6.0, 24_000.0, 0.33)
        },
        // Fig. 10: de disturbed by +0.2 deg from 15 to 25 s.
        "elevator-disturbance" => Scenario {
            elevator_disturbances: disturbance(0.2),
            ..base(name, 5.0, 22_000.0, 0.33)
        },
        // Fig. 11: the engine near its limit, de disturbed by +0.25 deg from 15 to 25 s.
        "critical-engine" => Scenario {
            elevator_disturbances: disturbance(0.25),
            ..base(name, 5.0, 22_000.0, 0.56)
        },
        // An acceleration from Mach 5 at 22 km at constant dynamic pressure, the stage-1
        // demand scheduled in Mach, rising by 0.3 to Mach 5.28: past the critical fuel the
        // inlet unstarts.
        "acceleration" => acceleration(base(name, 5.0, 22_000.0, 0.45)),
        // The same with the protection at its defaults: stage 1 shifted to stage 2, then
        // the total cut at the temperature limit.
        "acceleration-protected" => Scenario {
            engine_protection: Some(EngineProtection::default()),
            ..acceleration(base(name, 5.0, 22_000.0, 0.45))
        },
        // Fig. 11's case with the protection: the trim's margin (0.04) is below the
        // protection's, which shifts fuel to stage 2 from the start.
        "critical-engine-protected" => Scenario {
            elevator_disturbances: disturbance(0.25),
            engine_protection: Some(EngineProtection::default()),
            ..base(name, 5.0, 22_000.0, 0.56)
        },
        // An ascent from Mach 4.5 at the acceleration cases' dynamic pressure (70 kPa) towards
        // Mach 6.5, the gains scheduled in Mach and the stage-1 demand scheduled in Mach a
        // little past the unstart boundary near Mach 5.25: the unprotected engine unstarts.
        "ascent" => ascent(base(name, ASCENT_MACH.0, ASCENT_ALTITUDE_M, ASCENT_PHI1[0])),
        // The same with the protection at its defaults: the margin held at its minimum, then
        // the total cut at the temperature limit.
        "ascent-protected" => Scenario {
            engine_protection: Some(EngineProtection::default()),
            ..ascent(base(name, ASCENT_MACH.0, ASCENT_ALTITUDE_M, ASCENT_PHI1[0]))
        },
        _ => return None,
    })
}

/// The ascents' start and goal Mach.
pub const ASCENT_MACH: (f64, f64) = (4.5, 6.5);
/// The ascents' initial altitude, m: where Mach 4.5 has the dynamic pressure of Mach 5 at
/// 22 km (70.0 kPa), the acceleration cases' corridor.
pub const ASCENT_ALTITUDE_M: f64 = 20_656.0;
/// Duration of the ascents, s.
pub const ASCENT_S: f64 = 400.0;
/// The acceleration the ascents' constant-q climb assumes, m/s^2: below the vehicle's own at
/// the higher Mach numbers and above it at the start, so that the vehicle, ahead of the
/// schedule late in the climb, flies a little below the corridor rather than above it.
pub const ASCENT_ACCELERATION_M_S2: f64 = 1.6;
/// The design Mach numbers of the ascents' gain schedule.
pub const ASCENT_DESIGN_MACH: [f64; 5] = [4.5, 5.0, 5.5, 6.0, 6.5];
/// The ascents' stage-1 demand over the flight Mach: about 0.9 of the level trim's unstart
/// phi1 on the corridor (0.395 at Mach 4.5, 0.564 at 5, 0.650 at 5.25, 0.744 at 5.5, 0.952
/// at 6, 1.181 at 6.5), except at Mach 5.25, where it is 0.665, past the boundary; cut back
/// to a cruise above Mach 6.5.
pub const ASCENT_SCHEDULE_MACH: [f64; 7] = [4.5, 5.0, 5.25, 5.5, 6.0, 6.5, 6.6];
pub const ASCENT_PHI1: [f64; 7] = [0.355, 0.51, 0.665, 0.67, 0.855, 1.06, 0.45];

fn ascent(base: Scenario) -> Scenario {
    Scenario {
        duration_s: ASCENT_S,
        dt_s: ACCELERATION_DT_S,
        sample_s: 0.25,
        altitude_command: AltitudeCommand::ConstantQClimb {
            start_s: 0.0,
            end_s: ASCENT_S,
            acceleration_m_s2: Some(ASCENT_ACCELERATION_M_S2),
        },
        fuel_schedule: Some(FuelSchedule {
            mach: ASCENT_SCHEDULE_MACH.to_vec(),
            phi1: ASCENT_PHI1.to_vec(),
            phi2: vec![0.0; ASCENT_PHI1.len()],
        }),
        controller: LqrWeights {
            schedule: Some(GainSchedule {
                mach: ASCENT_DESIGN_MACH.to_vec(),
                altitude: DesignAltitude::ConstantQ,
            }),
            ..LqrWeights::default()
        },
        ..base
    }
}

/// Duration of the acceleration cases, s.
pub const ACCELERATION_S: f64 = 45.0;
/// Integration step of the acceleration cases, s.
pub const ACCELERATION_DT_S: f64 = 0.02;
/// The stage-1 demand of the acceleration cases over the flight Mach: the trim's 0.45 at its
/// Mach 5, rising by 0.3 to Mach 5.28, held beyond.
pub const ACCELERATION_SCHEDULE: ([f64; 2], [f64; 2]) = ([5.0, 5.28], [0.45, 0.75]);

fn acceleration(base: Scenario) -> Scenario {
    let duration_s = ACCELERATION_S;
    let (mach, phi1) = ACCELERATION_SCHEDULE;
    Scenario {
        duration_s,
        // The engine is evaluated at every step while the demand moves: a coarser step keeps
        // the run's cost near the paper's cases'.
        dt_s: ACCELERATION_DT_S,
        altitude_command: AltitudeCommand::ConstantQClimb {
            start_s: 0.0,
            end_s: duration_s,
            acceleration_m_s2: None,
        },
        fuel_schedule: Some(FuelSchedule {
            mach: mach.to_vec(),
            phi1: phi1.to_vec(),
            phi2: vec![0.0; 2],
        }),
        ..base
    }
}

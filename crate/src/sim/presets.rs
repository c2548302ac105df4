//! The paper's four cases (docs/model.md section 9), each run with both models side by side.
//!
//! All four use the same engine geometry and controller weights (the defaults); nothing is
//! tuned per case. Where the paper cruises at a given phi1 the trim is fixed-fuel: alpha and de
//! are trimmed, and the vehicle is left with the acceleration that fuel gives.

use super::scenario::{
    AltitudeCommand, CouplingChoice, ElevatorDisturbance, FuelStep, Initial, Scenario,
    VehicleScales, SCENARIO_VERSION,
};
use crate::atmosphere::Atmosphere;
use crate::control::LqrWeights;
use crate::engine::{EngineKind, ScramjetParams};
use crate::vehicle::TrimKind;

pub const NAMES: [&str; 4] = [
    "controller-check",
    "fuel-step",
    "elevator-disturbance",
    "critical-engine",
];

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
        fuel_steps: Vec::new(),
        elevator_disturbances: Vec::new(),
        altitude_command: AltitudeCommand::Hold {},
        controller: LqrWeights::default(),
        engine_params: ScramjetParams::default(),
        vehicle_params: VehicleScales::default(),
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
                FuelStep {
                    t_s: 15.0,
                    stage: 1,
                    delta_phi: 0.25,
                    ramp_s: 0.0,
                },
                FuelStep {
                    t_s: 25.0,
                    stage: 1,
                    delta_phi: -0.25,
                    ramp_s: 0.0,
                },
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
        _ => return None,
    })
}

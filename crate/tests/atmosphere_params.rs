//! The scenario's departures from the atmosphere (`atmosphere_params`) reach every part of the
//! model that sees the air, checked against similarity laws the model must obey rather than
//! against its own numbers:
//! - a temperature offset changes the speed of sound, so the trim at the scenario's Mach flies
//!   at M sqrt(gamma R (T + dT));
//! - a density factor s, with the temperature kept, scales the pressure, every aerodynamic and
//!   engine force and moment by s (the forces are q times coefficients, the engine's flow is
//!   homogeneous in pressure at a given Mach and temperature), so the motion is that of the
//!   vehicle with mass and pitch inertia divided by s in the standard air;
//! - the one exception in the engine is the shock train's length, which goes as the momentum
//!   thickness Reynolds number to the -1/4 (Waltrup and Billig): at the same flow the margin
//!   obeys 1 - m' = (1 - m) s^(-1/4) (exactly without wall friction, which moves the train).

use aeroprop::physics::atmosphere::{Atmosphere, AtmosphereParams};
use aeroprop::physics::gas::{GAMMA_AIR, R_AIR};
use aeroprop::sim::{presets, Model, Run, Scenario, Simulation};

fn run(scenario: &Scenario, model: Model) -> Run {
    Simulation::new(scenario).unwrap().run(model)
}

fn with_air(name: &str, density_scale: f64, temperature_offset_k: f64) -> Scenario {
    let mut s = presets::preset(name).unwrap();
    s.atmosphere_params = AtmosphereParams {
        density_scale,
        temperature_offset_k,
    };
    s
}

mod common;

#[test]
fn a_temperature_offset_sets_the_speed_of_sound_the_trim_flies_at() {
    let scenario = with_air("fuel-step", 1.0, 20.0);
    let first = run(&scenario, Model::Coupled);
    let t = Atmosphere::Us76
        .at(scenario.initial.altitude_m)
        .unwrap()
        .temperature_k;
    let expected = scenario.initial.mach * (GAMMA_AIR * R_AIR * (t + 20.0)).sqrt();
    let v0 = first.columns.velocity_m_s[0];
    assert!((v0 / expected - 1.0).abs() < 1e-12, "{v0} vs {expected}");
    assert_eq!(first.columns.mach[0], scenario.initial.mach);
}

#[test]
fn a_density_factor_flies_as_the_vehicle_lightened_by_it() {
    // With the one-d engine only: Parker's thrust fit is in absolute units at its own
    // condition, not a coefficient times q, so it does not scale with the density.
    // critical-engine: a shock train in the isolator throughout (fuel-step's scramjet has
    // none). Without wall friction, so that the attached flow ahead of the train is the same
    // wherever the train starts, and the length law holds exactly at every sample (friction
    // moves the train's start, and with it the state the correlation reads, by a few per cent
    // of the margin).
    let s = 1.25;
    let mut dense = with_air("critical-engine", s, 0.0);
    let mut light = with_air("critical-engine", 1.0, 0.0);
    light.vehicle_params.mass_scale = 1.0 / s;
    light.vehicle_params.inertia_scale = 1.0 / s;
    for scenario in [&mut dense, &mut light] {
        scenario.engine_params.skin_friction_coefficient = 0.0;
    }
    for model in [Model::Coupled, Model::Uncoupled] {
        let (a, b) = (run(&dense, model), run(&light, model));
        let (ca, cb) = (&a.columns, &b.columns);
        let highest = cb.margin_length.iter().cloned().fold(0.0, f64::max);
        assert!(
            highest < 0.9,
            "a shock train throughout: margin up to {highest}"
        );
        // The forces per unit span scale with the density: thrust s times the lighter
        // vehicle's. The shock train is shorter in the denser air, by Re_theta^(-1/4).
        let thrust: Vec<f64> = cb.thrust_n_per_m.iter().map(|t| t * s).collect();
        // The length part only: the pressure part is a ratio of pressures, which all scale
        // with the density, so it is the same in both.
        let margin_length: Vec<f64> = cb
            .margin_length
            .iter()
            .map(|m| 1.0 - (1.0 - m) * s.powf(-0.25))
            .collect();
        for (name, x, y, floor) in [
            ("altitude_m", &ca.altitude_m, &cb.altitude_m, 1.0),
            ("velocity_m_s", &ca.velocity_m_s, &cb.velocity_m_s, 1.0),
            ("alpha_deg", &ca.alpha_deg, &cb.alpha_deg, 1.0),
            ("delta_e_deg", &ca.delta_e_deg, &cb.delta_e_deg, 1.0),
            ("thrust_n_per_m", &ca.thrust_n_per_m, &thrust, 1.0),
            ("margin_length", &ca.margin_length, &margin_length, 1e-3),
            (
                "margin_pressure",
                &ca.margin_pressure,
                &cb.margin_pressure,
                1e-3,
            ),
        ] {
            let d = common::largest_relative_difference(x, y, floor);
            assert!(d < 1e-9, "{model:?} {name}: {d:e}");
        }
    }
}

#[test]
fn the_engine_and_trim_queries_fly_in_the_same_air() {
    use aeroprop::api::{self, EngineQuery, MapQuery, OperatingPointQuery};
    // The critical point's engine and the fuel-step trim point, in the air `air`.
    let engine_in = |air: serde_json::Value| -> EngineQuery {
        serde_json::from_value(serde_json::json!({
            "mach": 5.0, "altitude_m": 22000.0, "alpha_deg": 2.44, "phi1": 0.5,
            "atmosphere_params": air}))
        .unwrap()
    };
    let point_in = |air: serde_json::Value| -> OperatingPointQuery {
        serde_json::from_value(serde_json::json!({
            "mach": 6.0, "altitude_m": 24000.0, "atmosphere_params": air}))
        .unwrap()
    };
    let engine_at = |density_scale: f64| {
        api::engine_report(&engine_in(
            serde_json::json!({"density_scale": density_scale}),
        ))
        .unwrap()
    };
    // The engine's flow is homogeneous in pressure at a given Mach and temperature.
    let (standard, dense) = (engine_at(1.0), engine_at(1.3));
    let ratio = dense.thrust_N_per_m / standard.thrust_N_per_m;
    assert!((ratio / 1.3 - 1.0).abs() < 1e-12, "thrust ratio {ratio}");
    // The trim at Mach 6 on a day 20 K warm flies at the warmer air's speed of sound.
    let (_, trim) = point_in(serde_json::json!({"temperature_offset_k": 20.0}))
        .trim()
        .unwrap();
    let t = Atmosphere::Us76.at(24_000.0).unwrap().temperature_k;
    let expected = 6.0 * (GAMMA_AIR * R_AIR * (t + 20.0)).sqrt();
    assert!((trim.state.velocity_m_s / expected - 1.0).abs() < 1e-12);
    // Out of range: refused at the field, by every query.
    let bad = serde_json::json!({"density_scale": 3.0});
    let map: MapQuery = serde_json::from_value(serde_json::json!({
        "mach": 5.0, "altitude_m": 22000.0, "atmosphere_params": bad}))
    .unwrap();
    for e in [
        api::engine_report(&engine_in(bad.clone())).unwrap_err(),
        api::map(&map).unwrap_err(),
        point_in(bad).trim().err().expect("refused"),
    ] {
        assert_eq!(e.field(), Some("atmosphere_params.density_scale"), "{e}");
    }
}

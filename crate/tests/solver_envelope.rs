//! Scenarios inside every range the schema declares whose runs once stopped early on a solver
//! failure ("normal shock in the combustor did not converge") rather than on the physics: a
//! heavy, warm atmosphere, each vehicle factor at its range's end (2.0) alone and all together,
//! and the engine protection asked for a margin it cannot reach. Each must run its whole
//! duration in both models with every column finite; the engine may unstart, be protected or
//! saturate, but no run may end because a solver gave up.

use aeroprop::physics::atmosphere::AtmosphereParams;
use aeroprop::sim::{presets, Model, Scenario, Simulation};

/// Runs both models and requires each to reach `duration_s` with finite samples.
fn assert_runs_to_the_end(label: &str, scenario: &Scenario) {
    let simulation = Simulation::new(scenario).unwrap_or_else(|e| panic!("{label}: {e}"));
    for model in [Model::Coupled, Model::Uncoupled] {
        let run = simulation.run(model);
        assert_eq!(run.stopped, None, "{label}, {model:?}");
        let last = *run.columns.t_s.last().expect("samples");
        assert!(
            (last - scenario.duration_s).abs() <= scenario.sample_s,
            "{label}, {model:?}: ends at {last} s of {} s",
            scenario.duration_s
        );
        for (name, column) in run.columns.numeric() {
            assert!(
                column.iter().all(|v| v.is_finite()),
                "{label}, {model:?}: {name} has a non-finite sample"
            );
        }
    }
}

#[test]
fn the_fuel_step_flies_in_air_twice_as_dense_and_50_k_warmer() {
    let mut scenario = presets::preset("fuel-step").unwrap();
    scenario.atmosphere_params = AtmosphereParams {
        density_scale: 2.0,
        temperature_offset_k: 50.0,
    };
    assert_runs_to_the_end("density 2, +50 K", &scenario);
}

#[test]
fn the_fuel_step_flies_with_each_vehicle_factor_at_2_and_all_of_them() {
    type Factor = fn(&mut aeroprop::sim::scenario::VehicleScales) -> &mut f64;
    let factors: [(&str, Factor); 5] = [
        ("lift_scale", |v| &mut v.lift_scale),
        ("drag_scale", |v| &mut v.drag_scale),
        ("moment_scale", |v| &mut v.moment_scale),
        ("mass_scale", |v| &mut v.mass_scale),
        ("inertia_scale", |v| &mut v.inertia_scale),
    ];
    let base = presets::preset("fuel-step").unwrap();
    let mut all = base.clone();
    for (name, factor) in factors {
        let mut one = base.clone();
        *factor(&mut one.vehicle_params) = 2.0;
        assert_runs_to_the_end(name, &one);
        *factor(&mut all.vehicle_params) = 2.0;
    }
    assert_runs_to_the_end("every factor at 2", &all);
}

#[test]
fn the_protected_acceleration_runs_when_asked_for_a_margin_of_0_9() {
    let mut scenario = presets::preset("acceleration-protected").unwrap();
    let protection = scenario
        .engine_protection
        .as_mut()
        .expect("the preset is protected");
    protection.margin_min = 0.9;
    assert_runs_to_the_end("margin_min 0.9", &scenario);
}

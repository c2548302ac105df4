//! The operability map against the time simulation (issue 7): where a run unstarts, its
//! operating point (intake alpha, burning phi1) lies on the map's unstart boundary.

use aeroprop::engine::operability::{operability_map, unstart_phi1, Axis, MapRequest};
use aeroprop::engine::{Mode, Scramjet};
use aeroprop::sim::scenario::FuelStep;
use aeroprop::sim::{presets, EventKind, Model, Simulation};

#[test]
fn a_runs_unstart_point_lies_on_the_boundary() {
    // critical-engine with stage-1 fuel ramped up slowly, so the coupled engine walks into the
    // boundary (the preset alone does not unstart in this model; see README).
    let mut scenario = presets::preset("critical-engine").unwrap();
    scenario.sample_s = scenario.dt_s;
    scenario.fuel_steps.push(FuelStep {
        t_s: 5.0,
        stage: 1,
        delta_phi: 0.2,
        ramp_s: 20.0,
    });
    let sim = Simulation::new(&scenario).unwrap();
    let run = sim.run(Model::Coupled);
    let t = run
        .first(EventKind::Unstart)
        .expect("the ramp unstarts the engine");
    let i = run.sample_at(t).unwrap();
    assert_eq!(run.columns.mode[i], Mode::Unstarted);
    assert_ne!(run.columns.mode[i - 1], Mode::Unstarted);

    let input = run.engine_inputs[i];
    let boundary = unstart_phi1(&Scramjet::default(), &input.flight, input.fuel.phi2, 1.0)
        .expect("a boundary below phi1 = 1");
    // Unstart is detected at the first step whose burning phi1 is past the boundary: the point
    // lies within one step's fuel increment (~1e-4 here) plus the bisection tolerance (1e-4).
    let phi1 = input.fuel.phi1;
    let before = run.engine_inputs[i - 1].fuel.phi1;
    assert!(
        before < boundary + 1e-4 && phi1 > boundary - 1e-4,
        "{before} .. {phi1} vs {boundary}"
    );
    assert!(
        (phi1 - boundary).abs() < 3e-4,
        "unstart at phi1 {phi1}, boundary {boundary}"
    );

    // The map of that flight condition has the same boundary at that alpha.
    let alpha = input.flight.alpha_rad.to_degrees();
    let mut request = MapRequest::at(input.flight.mach, input.flight.altitude_m);
    request.alpha_deg = Axis {
        start: alpha - 1.0,
        end: alpha + 1.0,
        count: 3,
    };
    let map = operability_map(&Scramjet::default(), &request).unwrap();
    let on_map = map.boundary.phi1_unstart[1].unwrap();
    assert!((on_map - boundary).abs() < 2e-4, "{on_map} vs {boundary}");
    eprintln!(
        "unstart at t = {t:.2} s, alpha {alpha:.3} deg, phi1 {phi1:.4}; boundary {boundary:.4}"
    );
}

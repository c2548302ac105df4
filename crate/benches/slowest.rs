//! The slowest case `./build.sh bench` knows of at the scenario's limits, timed once natively
//! (docs/scenarios.md, the limits of a run): `critical-engine` in ram mode with a fuel ramp over the whole run (the
//! engine evaluated at every step), 200 000 steps of both models at the default 30 combustor
//! cells (the work budget), and both schedule lists at their cap. From it, the worst case of
//! the largest ensemble one process accepts (`MAX_ENSEMBLE_WORK` of such runs) is estimated,
//! not run: it would take hours.
//!
//! Not a criterion benchmark: one run takes many seconds. Prints one `name: value` line per
//! figure; the time is wall time, so it holds for an otherwise idle machine (on a loaded one it
//! is up to the CPU time times the load).

use aeroprop::ensemble::MAX_ENSEMBLE_WORK;
use aeroprop::sim::scenario::{
    ElevatorDisturbance, FuelStep, MAX_SCHEDULE_ENTRIES, MAX_STEPS, MAX_WORK,
};
use aeroprop::sim::{presets, Scenario, Simulation};
use std::time::Instant;

/// The scenario: accepted, at the work budget, the engine at every step.
fn slowest() -> Scenario {
    let mut s = presets::preset("critical-engine").expect("the preset");
    s.duration_s = 30.0;
    // One ulp above duration / MAX_STEPS: the quotient is then just below MAX_STEPS (the
    // check) and rounds to it (the work).
    s.dt_s = s.duration_s / MAX_STEPS * (1.0 + f64::EPSILON);
    s.sample_s = s.duration_s;
    let ramp = FuelStep {
        t_s: 0.0,
        stage: 1,
        delta_phi: 0.02,
        ramp_s: s.duration_s,
    };
    let nothing = FuelStep {
        t_s: 1.0,
        stage: 2,
        delta_phi: 0.0,
        ramp_s: 0.0,
    };
    s.fuel_steps = std::iter::once(ramp)
        .chain(std::iter::repeat_n(nothing, MAX_SCHEDULE_ENTRIES - 1))
        .collect();
    let zero = ElevatorDisturbance {
        start_s: 1.0,
        end_s: 2.0,
        delta_deg: 0.0,
    };
    let missing = MAX_SCHEDULE_ENTRIES - s.elevator_disturbances.len();
    s.elevator_disturbances
        .extend(std::iter::repeat_n(zero, missing));
    s.validate().expect("the slowest scenario is accepted");
    assert_eq!(s.work(), MAX_WORK, "at the work budget");
    s
}

fn main() {
    // `cargo bench` passes --bench (and any filter); this benchmark takes none.
    let scenario = slowest();
    let started = Instant::now();
    let runs = Simulation::new(&scenario)
        .expect("the slowest scenario trims")
        .run_all();
    let wall_s = started.elapsed().as_secs_f64();
    assert!(
        runs.iter().all(|r| r.stopped.is_none()),
        "the runs reach the end"
    );
    println!("slowest accepted scenario (work budget, engine at every step, lists at their cap): {wall_s:.1} s");
    let per_process = MAX_ENSEMBLE_WORK / MAX_WORK;
    println!(
        "largest ensemble per process ({per_process} such runs), estimated: {:.1} core-hours",
        per_process * wall_s / 3600.0
    );
}

//! The reference model between the altitude command and the controller (docs/model.md
//! section 9, `command_shaping`): altitude steps flown inside the envelope within the time the
//! limits imply, the shaped reference within its limits (checked from the columns), the
//! paper's cases passing through it unchanged, and every command kind the page offers flown
//! from every preset's trim.

use aeroprop::engine::inlet::TABLE_ALPHA_RANGE_DEG;
use aeroprop::sim::presets::{self, PAPER_CASES};
use aeroprop::sim::scenario::{AltitudeCommand, CommandShaping, FuelStep};
use aeroprop::sim::{Model, Run, Scenario, Simulation};
use aeroprop::vehicle::ALPHA_ENVELOPE_DEG;

/// The loop's lag behind the shaped reference: the altitude reaches 95 % of a step at most this
/// long after the reference does (measured: 1.9 to 2.3 s for every step here).
const LAG_S: f64 = 3.0;
/// Overshoot of the altitude past a step, m: at most this, or 0.2 % of the step if larger
/// (measured: below 0.05 m, 1.6 m for the uncoupled 5000 m climb with too little fuel, not
/// flown here).
const OVERSHOOT_M: f64 = 1.0;
const OVERSHOOT_FRACTION: f64 = 0.002;

fn runs(scenario: &Scenario) -> Vec<Run> {
    let sim = Simulation::new(scenario).expect("the scenario trims");
    vec![sim.run(Model::Coupled), sim.run(Model::Uncoupled)]
}

/// The time a move of `delta` takes at the default limits to reach `fraction` of it: the
/// reference accelerates at the acceleration limit to the lower of the rate limit and the
/// triangle's peak, cruises, and brakes to stop on the command.
fn reference_time(delta: f64, fraction: f64) -> f64 {
    let l = CommandShaping::default();
    let (v_max, a) = (l.climb_rate_max_m_s, l.vertical_accel_max_m_s2);
    let d = delta.abs();
    let peak = v_max.min((a * d).sqrt());
    let total = d / peak + peak / a;
    let left = (1.0 - fraction) * d;
    let braking = peak * peak / (2.0 * a);
    if left <= braking {
        total - (2.0 * left / a).sqrt()
    } else {
        total - peak / a - (left - braking) / peak
    }
}

/// Every sample inside the envelope: alpha within the aerodynamic fits, the intake's alpha
/// within the inlet table, and the run not stopped.
fn assert_inside(run: &Run, what: &str) {
    assert_eq!(run.stopped, None, "{what} {:?}", run.model);
    let c = &run.columns;
    for (a, ia) in c.alpha_deg.iter().zip(&c.intake_alpha_deg) {
        assert!(
            (ALPHA_ENVELOPE_DEG.0..=ALPHA_ENVELOPE_DEG.1).contains(a),
            "{what}: {a}"
        );
        assert!(
            (TABLE_ALPHA_RANGE_DEG.0..=TABLE_ALPHA_RANGE_DEG.1).contains(ia),
            "{what}: {ia}"
        );
    }
}

/// The shaped reference's rate and acceleration from the columns, within the limits (the
/// sampled differences are means of the per-step ones).
fn assert_reference_within_limits(run: &Run, what: &str) {
    let l = CommandShaping::default();
    let c = &run.columns;
    let dt = c.t_s[1] - c.t_s[0];
    let rates: Vec<f64> = c
        .altitude_ref_m
        .windows(2)
        .map(|w| (w[1] - w[0]) / dt)
        .collect();
    for r in &rates {
        assert!(r.abs() <= l.climb_rate_max_m_s + 1e-6, "{what}: rate {r}");
    }
    for w in rates.windows(2) {
        let accel = (w[1] - w[0]) / dt;
        assert!(
            accel.abs() <= l.vertical_accel_max_m_s2 + 1e-4,
            "{what}: acceleration {accel}"
        );
    }
}

/// A step of `delta_m` at 5 s from a preset's trim (its own inputs removed), long enough for
/// the move and the lag, with `fuel` added to stage 1 over the move.
fn step_scenario(preset: &str, delta_m: f64, fuel: f64) -> Scenario {
    let mut s = presets::preset(preset).unwrap();
    let move_s = reference_time(delta_m, 1.0);
    s.duration_s = (5.0 + move_s + 20.0).ceil();
    // (a coarser step keeps the long climbs' cost down; the loop is the same)
    s.dt_s = 0.02;
    s.fuel_steps = if fuel == 0.0 {
        Vec::new()
    } else {
        vec![FuelStep::ramp(5.0, 1, fuel, move_s)]
    };
    s.elevator_disturbances = Vec::new();
    s.altitude_command = AltitudeCommand::Step { t_s: 5.0, delta_m };
    s
}

fn check_step(preset: &str, delta_m: f64, fuel: f64) {
    let s = step_scenario(preset, delta_m, fuel);
    for run in runs(&s) {
        let what = format!("{preset} {delta_m} m {:?}", run.model);
        assert_inside(&run, &what);
        assert_reference_within_limits(&run, &what);
        let c = &run.columns;
        let h0 = c.altitude_m[0];
        let rise: Vec<f64> = c.altitude_m.iter().map(|h| (h - h0) / delta_m).collect();
        let reached = c.t_s[rise.iter().position(|r| *r >= 0.95).expect("reaches 95 %")];
        let limit = 5.0 + reference_time(delta_m, 0.95) + LAG_S;
        assert!(
            reached <= limit,
            "{what}: 95 % at {reached} s, after {limit} s"
        );
        let overshoot = rise.iter().fold(f64::MIN, |a, &b| a.max(b)) - 1.0;
        let bound = (OVERSHOOT_M / delta_m.abs()).max(OVERSHOOT_FRACTION);
        assert!(overshoot <= bound, "{what}: overshoot {overshoot}");
        let peak_alpha = c.alpha_deg.iter().fold(f64::MIN, |a, &b| a.max(b));
        let peak_de = c.delta_e_deg.iter().fold(f64::MIN, |a, &b| a.max(b));
        println!("{what}: 95 % at {reached:.2} s (limit {limit:.2}), overshoot {overshoot:.2e}, peak alpha {peak_alpha:.2} deg, peak de {peak_de:.2} deg");
    }
}

/// docs/model.md section 9's times of a shaped step at the default limits.
#[test]
fn the_shaped_steps_take_the_times_the_docs_print() {
    for (delta, printed) in [(200.0, "20.0"), (500.0, "31.7"), (5000.0, "181.7")] {
        assert_eq!(format!("{:.1}", reference_time(delta, 1.0)), printed);
    }
}

#[test]
fn steps_of_200_and_500_m_fly_inside_the_envelope_from_both_trims() {
    for preset in ["controller-check", "fuel-step"] {
        for delta in [200.0, 500.0, -200.0, -500.0] {
            check_step(preset, delta, 0.0);
        }
    }
}

/// 5000 m: a climb of 5 km at the trim's fixed fuel loses the speed and the engine's air a
/// trim at the new altitude needs, so the climbs add stage-1 fuel over the move, the descent
/// from Mach 6 removes some (without, it reaches Mach 7, the inlet table's end) and the
/// descent from Mach 5 flies at the trim's own fuel. (From Mach 5 the 5 km climb leaves the
/// inlet table near 27 km whatever the fuel: docs/model.md section 9.)
#[test]
fn steps_of_5000_m_fly_inside_the_envelope() {
    check_step("fuel-step", 5000.0, 0.3);
    check_step("fuel-step", -5000.0, -0.2);
    check_step("controller-check", -5000.0, 0.0);
}

#[test]
fn the_paper_cases_pass_through_the_reference_model_unchanged() {
    for name in PAPER_CASES {
        let s = presets::preset(name).unwrap();
        for run in runs(&s) {
            let c = &run.columns;
            assert_eq!(c.altitude_ref_m, c.altitude_cmd_m, "{name}");
        }
    }
    // The constant-dynamic-pressure climb does move: the identity is not a held reference.
    let s = presets::preset("controller-check").unwrap();
    let run = &runs(&s)[0];
    let climbed = run.columns.altitude_ref_m.last().unwrap() - run.columns.altitude_ref_m[0];
    assert!(climbed > 50.0, "{climbed}");
}

/// The page's defaults for each command kind (www/editor.js COMMAND_DEFAULTS) and the
/// schema's fastest ramps, from every preset's trim with the preset's own inputs.
#[test]
fn every_command_kind_with_the_page_defaults_flies_from_every_preset() {
    let commands = [
        AltitudeCommand::Hold {},
        AltitudeCommand::Step {
            t_s: 5.0,
            delta_m: 200.0,
        },
        AltitudeCommand::Ramp {
            start_s: 5.0,
            end_s: 15.0,
            rate_m_s: 20.0,
        },
        AltitudeCommand::ConstantQClimb {
            start_s: 0.0,
            end_s: 20.0,
            acceleration_m_s2: None,
        },
    ];
    for name in presets::NAMES {
        for command in commands {
            let mut s = presets::preset(name).unwrap();
            s.altitude_command = command;
            for run in runs(&s) {
                let what = format!("{name} {command:?} {:?}", run.model);
                assert_eq!(run.stopped, None, "{what}");
                assert_reference_within_limits_or_followed(&run, &what);
            }
        }
    }
}

/// Shaped samples obey the limits; followed ones are the command itself.
fn assert_reference_within_limits_or_followed(run: &Run, what: &str) {
    let c = &run.columns;
    if c.altitude_ref_m != c.altitude_cmd_m {
        let l = CommandShaping::default();
        let dt = c.t_s[1] - c.t_s[0];
        for w in c.altitude_ref_m.windows(2) {
            let rate = (w[1] - w[0]) / dt;
            assert!(rate.abs() <= l.climb_rate_max_m_s + 1e-6, "{what}: {rate}");
        }
    }
}

#[test]
fn the_fastest_ramps_are_shaped_and_flown() {
    for rate_m_s in [200.0, -200.0] {
        let mut s = presets::preset("controller-check").unwrap();
        s.duration_s = 90.0;
        s.altitude_command = AltitudeCommand::Ramp {
            start_s: 5.0,
            end_s: 15.0,
            rate_m_s,
        };
        for run in runs(&s) {
            let what = format!("ramp {rate_m_s} m/s {:?}", run.model);
            assert_inside(&run, &what);
            assert_reference_within_limits(&run, &what);
            let c = &run.columns;
            let end = c.altitude_ref_m.last().unwrap() - c.altitude_ref_m[0];
            assert!((end - 10.0 * rate_m_s).abs() < 1e-6, "{what}: {end}");
            assert!(c.altitude_ref_m != c.altitude_cmd_m, "{what}: shaped");
        }
    }
}

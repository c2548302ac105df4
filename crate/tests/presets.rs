//! The paper's four cases (MODEL.md section 5, issue 4): each preset is run with both models and
//! the behaviour the paper reports is asserted with numbers taken from the runs. The engine and
//! controller are calibrated once; where the model does not show the paper's behaviour, the
//! test of the paper's claim is kept, marked `#[ignore]` as a known divergence with its reason,
//! and a test beside it pins down what the model does instead (README "The paper's cases").

use aeroprop::engine::{FlightCondition, Fuel, Mode, Scramjet};
use aeroprop::sim::{presets, EventKind, Model, Run, Simulation};
use aeroprop::vehicle::Vehicle;

fn run_preset(name: &str) -> (Simulation, Run, Run) {
    let scenario = presets::preset(name).expect("a preset");
    let sim = Simulation::new(&scenario).expect("the preset trims and its controller exists");
    let coupled = sim.run(Model::Coupled);
    let uncoupled = sim.run(Model::Uncoupled);
    for run in [&coupled, &uncoupled] {
        assert_eq!(run.stopped, None, "{name} {:?} stopped", run.model);
        assert_eq!(run.columns.len(), 601, "30 s at 0.05 s spacing");
    }
    (sim, coupled, uncoupled)
}

/// Value of a column at time t (nearest sample).
fn at(run: &Run, column: &[f64], t: f64) -> f64 {
    column[run.sample_at(t).unwrap()]
}

/// Largest |column - column(t0)| over [t0, t1].
fn excursion(run: &Run, column: &[f64], t0: f64, t1: f64) -> f64 {
    let base = at(run, column, t0);
    run.columns
        .t_s
        .iter()
        .zip(column)
        .filter(|(t, _)| **t >= t0 && **t <= t1)
        .map(|(_, v)| (v - base).abs())
        .fold(0.0, f64::max)
}

#[test]
fn controller_check_follows_the_climb_with_about_two_seconds_of_lag() {
    let (_, run, _) = run_preset("controller-check");
    let c = &run.columns;
    // Climb rate of the reference late in the climb, and the lag behind it at its end.
    let rate = (at(&run, &c.altitude_ref_m, 19.0) - at(&run, &c.altitude_ref_m, 17.0)) / 2.0;
    let lag = (at(&run, &c.altitude_ref_m, 20.0) - at(&run, &c.altitude_m, 20.0)) / rate;
    assert!(
        rate > 1.0,
        "the fixed-fuel trim accelerates, so the reference climbs: {rate}"
    );
    assert!((1.5..2.5).contains(&lag), "lag {lag:.2} s");
    // Level again by the end, without overshoot.
    let final_ref = at(&run, &c.altitude_ref_m, 30.0);
    let highest = c.altitude_m.iter().cloned().fold(f64::MIN, f64::max);
    assert!((at(&run, &c.altitude_m, 30.0) - final_ref).abs() < 0.5);
    assert!(
        highest - final_ref < 0.5,
        "overshoot {:.2} m",
        highest - final_ref
    );
    // Attitude steady while the climb rate is steady.
    assert!(excursion(&run, &c.alpha_deg, 8.0, 19.0) < 0.01);
    assert!(excursion(&run, &c.theta_deg, 8.0, 19.0) < 0.01);
}

#[test]
fn fuel_step_moves_thrust_in_both_models_and_attitude_only_when_coupled() {
    let (_, coupled, uncoupled) = run_preset("fuel-step");
    for run in [&coupled, &uncoupled] {
        let c = &run.columns;
        let before = at(run, &c.thrust_n_per_m, 14.9);
        let during = at(run, &c.thrust_n_per_m, 20.0);
        let after = at(run, &c.thrust_n_per_m, 29.9);
        assert!(
            during > 1.5 * before,
            "{:?}: thrust {before} -> {during}",
            run.model
        );
        assert!(
            (after / before - 1.0).abs() < 0.03,
            "{:?}: thrust back to {after}",
            run.model
        );
    }
    let (cc, uc) = (&coupled.columns, &uncoupled.columns);
    // Thrust moment: follows thrust when coupled, held at trim when not.
    assert!(excursion(&coupled, &cc.thrust_moment_nm_per_m, 14.9, 25.0) > 5e4);
    assert_eq!(
        excursion(&uncoupled, &uc.thrust_moment_nm_per_m, 0.0, 30.0),
        0.0
    );
    // The controller re-trims de against the thrust moment only when coupled.
    let de_coupled = excursion(&coupled, &cc.delta_e_deg, 14.9, 25.0);
    let de_uncoupled = excursion(&uncoupled, &uc.delta_e_deg, 14.9, 25.0);
    assert!(
        de_coupled > 1.0 && de_coupled > 5.0 * de_uncoupled,
        "{de_coupled} vs {de_uncoupled}"
    );
    // alpha and theta move slightly when coupled, (almost) not when uncoupled.
    for (name, col_c, col_u) in [
        ("alpha", &cc.alpha_deg, &uc.alpha_deg),
        ("theta", &cc.theta_deg, &uc.theta_deg),
    ] {
        let moved_c = excursion(&coupled, col_c, 14.9, 25.0);
        let moved_u = excursion(&uncoupled, col_u, 14.9, 25.0);
        assert!(
            moved_c > 0.1 && moved_c < 1.0,
            "{name} coupled moved {moved_c} deg"
        );
        assert!(
            moved_c > 3.0 * moved_u,
            "{name}: coupled {moved_c} vs uncoupled {moved_u}"
        );
    }
    // Coupled air flow is lower: the coupled alpha drops while the thrust moment is re-trimmed.
    let mean = |run: &Run, col: &[f64]| {
        let v: Vec<f64> = run
            .columns
            .t_s
            .iter()
            .zip(col)
            .filter(|(t, _)| **t > 15.5)
            .map(|(_, v)| *v)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    assert!(mean(&coupled, &cc.mdot_air_kg_s_per_m) < mean(&uncoupled, &uc.mdot_air_kg_s_per_m));
}

#[test]
fn elevator_disturbance_is_rejected_and_the_moment_balance_restored() {
    let (_, coupled, uncoupled) = run_preset("elevator-disturbance");
    for run in [&coupled, &uncoupled] {
        let c = &run.columns;
        // de returns quickly: the controller takes over the offset within a couple of seconds.
        let de_before = at(run, &c.delta_e_deg, 14.9);
        assert!(
            (at(run, &c.delta_e_deg, 17.0) - de_before).abs() < 0.05,
            "{:?}",
            run.model
        );
        // The moment balance is broken at the step and restored.
        let kick = excursion(run, &c.pitch_moment_nm_per_m, 14.9, 15.5);
        let settled = at(run, &c.pitch_moment_nm_per_m, 20.0).abs();
        assert!(
            kick > 10.0 * settled,
            "{:?}: {kick} vs {settled}",
            run.model
        );
    }
    // Thrust follows the attitude only when the intake sees it: the coupled-minus-uncoupled
    // thrust moves with the alpha dip after 15 s and recovers as the attitude settles.
    let gap: Vec<f64> = coupled
        .columns
        .thrust_n_per_m
        .iter()
        .zip(&uncoupled.columns.thrust_n_per_m)
        .map(|(c, u)| c - u)
        .collect();
    let dip = excursion(&coupled, &gap, 14.9, 16.0);
    let alpha_dip = excursion(&coupled, &coupled.columns.alpha_deg, 14.9, 16.0);
    assert!(
        dip > 1.0,
        "thrust gap moved {dip} N/m for an alpha dip of {alpha_dip} deg"
    );
    let recovered = (at(&coupled, &gap, 16.0) - at(&coupled, &gap, 14.9)).abs();
    assert!(recovered < 0.5 * dip, "{recovered} of {dip}");
}

#[test]
fn critical_engine_uncoupled_does_not_unstart_and_its_margin_rises() {
    let (_, _, uncoupled) = run_preset("critical-engine");
    let c = &uncoupled.columns;
    assert_eq!(uncoupled.first(EventKind::Unstart), None);
    assert!(c.mode.iter().all(|m| *m != Mode::Unstarted));
    let (m0, m15, m30) = (
        at(&uncoupled, &c.margin, 0.0),
        at(&uncoupled, &c.margin, 15.0),
        at(&uncoupled, &c.margin, 30.0),
    );
    assert!(m0 < 0.2, "the preset starts near the limit: margin {m0}");
    assert!(m15 > m0 && m30 > m15, "margin {m0} -> {m15} -> {m30}");
}

#[test]
#[ignore = "known divergence: the LQR loop rejects the +0.25 deg disturbance within ~0.5 s, so \
            alpha dips by < 0.01 deg; at +0.028 margin per deg of alpha that costs ~3e-4 of a \
            0.085 margin while acceleration adds ~2e-3 per second; see README 'The paper's cases'"]
fn critical_engine_coupled_unstarts_soon_after_15_s() {
    let (_, coupled, _) = run_preset("critical-engine");
    let t = coupled
        .first(EventKind::Unstart)
        .expect("the coupled engine unstarts");
    assert!((15.0..17.0).contains(&t), "unstart at {t} s");
}

/// What the model does instead in `critical-engine`, with the numbers that explain it.
#[test]
fn critical_engine_coupled_margin_moves_with_alpha_as_the_inlet_table_says() {
    let (sim, coupled, uncoupled) = run_preset("critical-engine");
    let (cc, uc) = (&coupled.columns, &uncoupled.columns);
    // The disturbance changes alpha by hundredths of a degree: the LQR loop rejects it.
    let alpha_step = at(&coupled, &cc.alpha_deg, 15.5) - at(&coupled, &cc.alpha_deg, 14.9);
    assert!(
        alpha_step < 0.0 && alpha_step > -0.05,
        "alpha step {alpha_step}"
    );
    // Margin sensitivity at the trim point, from the engine alone.
    let engine = Scramjet::default();
    let vehicle = Vehicle::default();
    let trim = &sim.trim;
    let margin = |mach_scale: f64, dalpha_deg: f64| {
        let mut x = trim.state;
        x.velocity_m_s *= mach_scale;
        let flight: FlightCondition = vehicle
            .flight_condition(&x, x.alpha_rad + dalpha_deg.to_radians())
            .unwrap();
        engine
            .evaluate(
                &flight,
                Fuel {
                    phi1: 0.56,
                    phi2: 0.0,
                },
                false,
            )
            .unwrap()
            .propulsion
            .margin
            .unwrap()
    };
    let per_deg_alpha = (margin(1.0, 0.5) - margin(1.0, -0.5)) / 1.0;
    let per_mach = (margin(1.02, 0.0) - margin(0.98, 0.0)) / (0.04 * trim.mach);
    eprintln!(
        "critical-engine: margin at trim {:.4}, d margin / d alpha = {per_deg_alpha:.4} per deg, \
         d margin / d Mach = {per_mach:.4} per unit Mach, alpha step {alpha_step:.4} deg",
        trim.propulsion.margin.unwrap()
    );
    // The paper's mechanism has the paper's sign here: less alpha, less air, less margin...
    assert!(
        per_deg_alpha > 0.0,
        "more alpha, more margin: {per_deg_alpha}"
    );
    assert!(per_mach > 0.0, "faster, more margin: {per_mach}");
    // ...but the dip is too small to matter: the coupled margin trails the uncoupled one by
    // about what alpha_step * per_deg_alpha predicts, and both keep rising.
    let gap = at(&uncoupled, &uc.margin, 16.0) - at(&coupled, &cc.margin, 16.0);
    assert!(
        gap > 0.0 && gap < 0.01,
        "uncoupled - coupled margin at 16 s: {gap}"
    );
    assert!(at(&coupled, &cc.margin, 29.9) > at(&coupled, &cc.margin, 14.9));
    assert_eq!(coupled.first(EventKind::Unstart), None);
}

//! The paper's four cases (docs/model.md section 9): each preset is run with both models and
//! the behaviour the paper reports is asserted with numbers taken from the runs. The engine and
//! controller are calibrated once; where the model does not show the paper's behaviour, the
//! test of the paper's claim is kept, marked `#[ignore]` as a known divergence with its reason,
//! and a test beside it pins down what the model does instead (README "The paper's cases").

use aeroprop::engine::{FlightCondition, Mode, Scramjet};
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
}

/// The engine re-evaluated exactly at a run's recorded inputs at time t (the columns hold what
/// the vehicle was given, on the time loop's first-order hold, within its tolerance of 1e-4 of
/// the thrust: too coarse to measure a response of a few newtons).
fn engine_at(run: &Run, t: f64) -> aeroprop::engine::ScramjetReport {
    let input = run.engine_inputs[run.sample_at(t).unwrap()];
    Scramjet::default()
        .prepare()
        .unwrap()
        .evaluate(&input.flight, input.fuel, input.was_unstarted)
        .unwrap()
}

/// The disturbance's effect on thrust, against the same scenario without it, with its sign:
/// +0.2 deg of elevator pitches the nose down (docs/model.md section 2), alpha dips by a couple
/// of thousandths of a degree before the controller takes the offset over, and the coupled
/// intake, which sees that alpha, swallows less air: the thrust falls by what the engine's
/// own slope dT/dalpha predicts (to 10 %). The uncoupled intake sees the trim alpha: its
/// thrust moves by less than 5 % of that (only through Mach and altitude).
#[test]
fn elevator_disturbance_moves_thrust_through_the_intake_only_when_coupled() {
    let scenario = presets::preset("elevator-disturbance").unwrap();
    let mut quiet = scenario.clone();
    quiet.elevator_disturbances.clear();
    let sim = Simulation::new(&scenario).unwrap();
    let calm = Simulation::new(&quiet).unwrap();
    let t = 15.2;
    let thrust = |run: &Run| engine_at(run, t).propulsion.thrust_n_per_m;
    let alpha = |run: &Run| run.columns.alpha_deg[run.sample_at(t).unwrap()];
    let (c, c0) = (sim.run(Model::Coupled), calm.run(Model::Coupled));
    let (u, u0) = (sim.run(Model::Uncoupled), calm.run(Model::Uncoupled));
    let d_alpha = alpha(&c) - alpha(&c0);
    let d_thrust = thrust(&c) - thrust(&c0);
    let d_thrust_uncoupled = thrust(&u) - thrust(&u0);
    // dT/dalpha of the engine at the trim, by central difference.
    let engine = Scramjet::default();
    let vehicle = Vehicle::default();
    let x = sim.trim.state;
    let t_at = |d: f64| {
        let f: FlightCondition = vehicle
            .flight_condition(&x, x.alpha_rad + d.to_radians())
            .unwrap();
        engine
            .prepare()
            .unwrap()
            .evaluate(&f, sim.trim.fuel, false)
            .unwrap()
            .propulsion
            .thrust_n_per_m
    };
    let slope = (t_at(0.05) - t_at(-0.05)) / 0.1;
    println!(
        "at {t} s: alpha {d_alpha:+.5} deg, thrust {d_thrust:+.3} N/m coupled \
         ({:+.3} predicted by dT/dalpha = {slope:.0} N/m per deg), {d_thrust_uncoupled:+.4} uncoupled",
        slope * d_alpha
    );
    // README "The paper's cases" prints these.
    assert_eq!(
        [
            format!("{:.3}", -d_alpha),
            format!("{d_thrust:.1}"),
            format!("{d_thrust_uncoupled:.2}")
        ],
        ["0.002", "-2.4", "-0.04"]
    );
    assert!(d_alpha < 0.0, "nose down: alpha dips");
    assert!(d_thrust < 0.0, "less air, less thrust");
    assert!(
        (d_thrust / (slope * d_alpha) - 1.0).abs() < 0.1,
        "the intake's slope explains it"
    );
    assert!(d_thrust_uncoupled.abs() < 0.05 * d_thrust.abs());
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
#[ignore = "known divergence: by 15 s acceleration has raised the margin from 0.038 to over \
            0.3; the nose-down disturbance lowers alpha by hundredths of a degree, and with d \
            margin/d alpha = -0.13 per deg that raises the margin; see README 'The paper's cases'"]
fn critical_engine_coupled_unstarts_soon_after_15_s() {
    let (_, coupled, _) = run_preset("critical-engine");
    let t = coupled
        .first(EventKind::Unstart)
        .expect("the coupled engine unstarts");
    assert!((15.0..17.0).contains(&t), "unstart at {t} s");
}

/// What the model does instead in `critical-engine`, with the numbers that explain it (a
/// characterisation of this model, not the paper's claim). By 15 s the vehicle has
/// accelerated by a tenth of a Mach number and the margin has risen from 0.038 to over 0.3 (at
/// 1.8 per unit Mach). The coupled intake sees the actual alpha, which falls as the vehicle
/// accelerates (by 0.14 deg by 16 s), the uncoupled one the trim alpha; with the critical
/// point's d margin/d alpha of -0.13 per degree the coupled margin is the higher. The +0.25 deg
/// disturbance pitches the nose down by hundredths of a degree (-0.007), which adds about
/// 0.001 of margin: the opposite of the paper's coupled unstart, in sign and size.
#[test]
fn critical_engine_coupled_margin_moves_with_alpha_as_the_inlet_table_says() {
    let (sim, coupled, uncoupled) = run_preset("critical-engine");
    let cc = &coupled.columns;
    let alpha_step = at(&coupled, &cc.alpha_deg, 15.5) - at(&coupled, &cc.alpha_deg, 14.9);
    let margin = |run: &Run, t: f64| engine_at(run, t).started.margin.unwrap();
    let (m0, m15) = (sim.trim.propulsion.margin.unwrap(), margin(&coupled, 14.9));
    let gap = margin(&coupled, 16.0) - margin(&uncoupled, 16.0);
    let intake_gap = at(&coupled, &cc.intake_alpha_deg, 16.0)
        - at(&uncoupled, &uncoupled.columns.intake_alpha_deg, 16.0);
    println!(
        "critical-engine: margin {m0:.4} at trim, {m15:.4} at 14.9 s; alpha step {alpha_step:.4} \
         deg; coupled - uncoupled margin at 16 s {gap:+.4} (intake alpha {intake_gap:+.4} deg)"
    );
    assert!(m0 < 0.1, "the preset starts critical");
    // README "The paper's cases" prints these.
    assert_eq!(
        [
            format!("{:.3}", -alpha_step),
            format!("{gap:.3}"),
            format!("{:.2}", -intake_gap)
        ],
        ["0.007", "0.008", "0.14"]
    );
    assert!(
        m15 > 0.3,
        "acceleration raised the margin before the disturbance: {m15}"
    );
    assert!(
        alpha_step < 0.0 && alpha_step > -0.05,
        "alpha step {alpha_step}"
    );
    // The coupled intake sees a lower alpha than the uncoupled one's trim alpha, and with
    // d margin/d alpha < 0 it has the larger margin.
    assert!(
        intake_gap < 0.0 && gap > 0.0 && gap < 0.05,
        "{intake_gap} {gap}"
    );
    assert!(margin(&coupled, 29.9) > m15);
    assert_eq!(coupled.first(EventKind::Unstart), None);
}

/// The numbers README "The paper's cases" prints, to their precision (taken from the runs).
#[test]
fn the_readme_numbers_of_the_papers_cases() {
    let shown = |v: f64, d: usize| format!("{v:.d$}");
    let mut got = Vec::new();

    let (_, run, _) = run_preset("controller-check");
    let c = &run.columns;
    let rate = (at(&run, &c.altitude_ref_m, 19.0) - at(&run, &c.altitude_ref_m, 17.0)) / 2.0;
    let lag = (at(&run, &c.altitude_ref_m, 20.0) - at(&run, &c.altitude_m, 20.0)) / rate;
    got.push(("controller-check climb, m/s", shown(rate, 2)));
    got.push(("controller-check lag, s", shown(lag, 2)));

    let (_, coupled, uncoupled) = run_preset("fuel-step");
    for (name, run) in [("coupled", &coupled), ("uncoupled", &uncoupled)] {
        let c = &run.columns;
        got.push((
            if name == "coupled" {
                "fuel-step coupled thrust, kN/m"
            } else {
                "fuel-step uncoupled thrust, kN/m"
            },
            format!(
                "{} -> {}",
                shown(at(run, &c.thrust_n_per_m, 14.9) / 1e3, 1),
                shown(at(run, &c.thrust_n_per_m, 20.0) / 1e3, 1)
            ),
        ));
    }
    let (cc, uc) = (&coupled.columns, &uncoupled.columns);
    got.push((
        "fuel-step coupled moment, kN m/m",
        shown(
            excursion(&coupled, &cc.thrust_moment_nm_per_m, 14.9, 25.0) / 1e3,
            1,
        ),
    ));
    got.push((
        "fuel-step de, coupled / uncoupled, deg",
        format!(
            "{} / {}",
            shown(excursion(&coupled, &cc.delta_e_deg, 14.9, 25.0), 2),
            shown(excursion(&uncoupled, &uc.delta_e_deg, 14.9, 25.0), 2)
        ),
    ));
    got.push((
        "fuel-step alpha, coupled / uncoupled, deg",
        format!(
            "{} / {}",
            shown(excursion(&coupled, &cc.alpha_deg, 14.9, 25.0), 2),
            shown(excursion(&uncoupled, &uc.alpha_deg, 14.9, 25.0), 2)
        ),
    ));

    let (_, coupled, _) = run_preset("elevator-disturbance");
    got.push((
        "elevator-disturbance moment kick, kN m/m",
        shown(
            excursion(&coupled, &coupled.columns.pitch_moment_nm_per_m, 14.9, 15.5) / 1e3,
            1,
        ),
    ));

    let (_, coupled, uncoupled) = run_preset("critical-engine");
    for (name, run) in [("coupled", &coupled), ("uncoupled", &uncoupled)] {
        let m = |t: f64| engine_at(run, t).started.margin.unwrap();
        got.push((
            if name == "coupled" {
                "critical-engine coupled margin"
            } else {
                "critical-engine uncoupled margin"
            },
            format!(
                "{} -> {} -> {}",
                shown(m(0.0), 3),
                shown(m(15.0), 2),
                shown(m(29.9), 2)
            ),
        ));
    }

    // The critical engine in a gentle climb (5 m/s from 2 to 12 s): the pull-up raises alpha,
    // which only the coupled intake sees.
    let mut climb = presets::preset("critical-engine").unwrap();
    climb.altitude_command = aeroprop::sim::scenario::AltitudeCommand::Ramp {
        start_s: 2.0,
        end_s: 12.0,
        rate_m_s: 5.0,
    };
    let sim = Simulation::new(&climb).unwrap();
    let (c, u) = (sim.run(Model::Coupled), sim.run(Model::Uncoupled));
    got.push((
        "climb: coupled unstart at, s",
        shown(c.first(EventKind::Unstart).unwrap(), 2),
    ));
    assert_eq!(
        u.first(EventKind::Unstart),
        None,
        "the uncoupled inlet stays started"
    );

    for (what, value) in &got {
        println!("{what}: {value}");
    }
    let expected = [
        "3.79",
        "1.96",
        "29.0 -> 55.1",
        "29.0 -> 55.3",
        "67.5",
        "2.62 / 0.22",
        "0.31 / 0.09",
        "8.6",
        "0.038 -> 0.32 -> 0.45",
        "0.038 -> 0.32 -> 0.44",
        "3.09",
    ];
    let values: Vec<&str> = got.iter().map(|(_, v)| v.as_str()).collect();
    assert_eq!(values, expected);
}

/// The page's instant after a run (api::instant_sample): nearest the chosen time on the
/// longest run, two thirds into it by default, and never past a run that stopped early.
#[test]
fn the_instant_after_a_run_is_the_longest_runs_sample_nearest_the_chosen_time() {
    let (_, coupled, uncoupled) = run_preset("controller-check");
    let mut stopped_early = coupled.clone();
    stopped_early.columns.t_s.truncate(100);
    let runs = [stopped_early, uncoupled];
    // 0.05 s samples over 30 s: 20 s is sample 400; 12.34 s is nearest 12.35 s, sample 247.
    assert_eq!(aeroprop::api::instant_sample(&runs, None).unwrap(), 400);
    assert_eq!(
        aeroprop::api::instant_sample(&runs, Some(12.34)).unwrap(),
        247
    );
    assert_eq!(
        aeroprop::api::instant_sample(&runs, Some(99.0)).unwrap(),
        600
    );
    assert!(aeroprop::api::instant_sample(&runs, Some(f64::NAN)).is_err());
    assert!(aeroprop::api::instant_sample(&[], None).is_err());
}

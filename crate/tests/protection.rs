//! The engine protection (docs/model.md section 11): the lever it pulls, its linearised loop,
//! the acceleration presets, and its settings' errors. Each number docs/protection.md prints about it
//! is asserted here to the precision printed there.

use aeroprop::engine::{FlightCondition, Fuel, Mode, Scramjet, ScramjetReport};
use aeroprop::physics::atmosphere::Atmosphere;
use aeroprop::sim::protection::{
    closed_loop_matrix, EngineProtection, Limiter, Loops, MARGIN_SLOPE_PER_PHI, TT4_SLOPE_K_PER_PHI,
};
use aeroprop::sim::scenario::{AltitudeCommand, FuelStep};
use aeroprop::sim::{export, presets, EventKind, Model, Run, Scenario, Simulation};

/// One evaluation of the default engine at Mach 5 / 22 km, alpha 2.44 deg (the phi1 = 0.33
/// trim's), started before.
fn evaluate(phi1: f64, phi2: f64) -> ScramjetReport {
    let flight =
        FlightCondition::new(Atmosphere::Us76, 5.0, 22_000.0, 2.44f64.to_radians()).unwrap();
    Scramjet::default()
        .prepare()
        .unwrap()
        .evaluate(&flight, Fuel { phi1, phi2 }, false)
        .unwrap()
}

/// `value` printed with `decimals` decimals is `printed`.
fn assert_printed(what: &str, value: f64, decimals: usize, printed: &str) {
    let shown = format!("{value:.decimals$}");
    assert_eq!(shown, printed, "{what}: {value}");
}

/// docs/protection.md's "lever": moving 0.10 of phi from stage 1 to stage 2 at the critical point
/// (`aeroprop engine --mach 5 --altitude-m 22000 --alpha-deg 2.44 --phi1 0.46 --phi2 0.10`
/// against `--phi1 0.56`).
#[test]
fn shifting_a_tenth_of_phi_to_stage_two_buys_margin_for_a_little_thrust() {
    let single = evaluate(0.56, 0.0);
    let split = evaluate(0.46, 0.10);
    assert_printed(
        "margin, phi1 0.56",
        single.propulsion.margin.unwrap(),
        3,
        "0.009",
    );
    assert_printed(
        "margin, 0.46 + 0.10",
        split.propulsion.margin.unwrap(),
        3,
        "0.507",
    );
    let (t1, t2) = (
        single.propulsion.thrust_n_per_m,
        split.propulsion.thrust_n_per_m,
    );
    assert_printed("thrust, phi1 0.56, kN/m", t1 / 1e3, 2, "60.69");
    assert_printed("thrust, 0.46 + 0.10, kN/m", t2 / 1e3, 2, "57.98");
    assert_printed("thrust cost, %", 100.0 * (1.0 - t2 / t1), 1, "4.5");
    // The same fuel burns by the combustor's exit, so the exit's total temperature hardly
    // moves: the split is a margin lever, not a temperature one.
    let (tt_single, tt_split) = (single.duct.combustor.tt4_k, split.duct.combustor.tt4_k);
    assert_printed("Tt4, phi1 0.56, K", tt_single, 0, "2270");
    assert_printed("Tt4, 0.46 + 0.10, K", tt_split, 0, "2271");
}

fn flight_at_critical_point() -> FlightCondition {
    FlightCondition::new(Atmosphere::Us76, 5.0, 22_000.0, 2.44f64.to_radians()).unwrap()
}

/// [[d margin / d phi1, d margin / d phi2], [d Tt4 / d phi1, d Tt4 / d phi2]] of the started
/// solution by central differences of step `h`.
fn jacobian(flight: &FlightCondition, fuel: Fuel, h: f64) -> [[f64; 2]; 2] {
    let engine = Scramjet::default();
    let at = |d1: f64, d2: f64| {
        let r = engine
            .prepare()
            .unwrap()
            .evaluate(
                flight,
                Fuel {
                    phi1: fuel.phi1 + d1,
                    phi2: fuel.phi2 + d2,
                },
                false,
            )
            .unwrap();
        [r.duct.shock_train.margin, r.duct.combustor.tt4_k]
    };
    let (p1, m1) = (at(h, 0.0), at(-h, 0.0));
    // At phi2 = 0 the second-order one-sided difference (phi2 cannot be negative).
    let d2: [f64; 2] = if fuel.phi2 >= h {
        let (p2, m2) = (at(0.0, h), at(0.0, -h));
        std::array::from_fn(|i| (p2[i] - m2[i]) / (2.0 * h))
    } else {
        let (f0, f1, f2) = (at(0.0, 0.0), at(0.0, h), at(0.0, 2.0 * h));
        std::array::from_fn(|i| (-3.0 * f0[i] + 4.0 * f1[i] - f2[i]) / (2.0 * h))
    };
    std::array::from_fn(|i| [(p1[i] - m1[i]) / (2.0 * h), d2[i]])
}

/// The jacobian at the critical point with phi1 0.55 (steps of 0.005).
fn jacobian_at_critical_point() -> [[f64; 2]; 2] {
    let fuel = Fuel {
        phi1: 0.55,
        phi2: 0.0,
    };
    jacobian(&flight_at_critical_point(), fuel, 0.005)
}

/// The design slopes are what the engine gives at the critical point (docs/model.md section
/// 11), to the 10 % a design slope needs (the loop is monotone up to 20 times it).
#[test]
fn the_design_slopes_are_the_engines_at_the_critical_point() {
    let j = jacobian_at_critical_point();
    println!("jacobian at the critical point: {j:?}");
    assert!(
        (-j[0][0] / MARGIN_SLOPE_PER_PHI - 1.0).abs() < 0.1,
        "d margin / d phi1 = {}",
        j[0][0]
    );
    assert!(
        (j[1][0] / TT4_SLOPE_K_PER_PHI - 1.0).abs() < 0.1,
        "d Tt4 / d phi1 = {}",
        j[1][0]
    );
    // Stage 2 hardly moves the margin and heats as much as stage 1: the split is the margin's
    // lever, the total the temperature's.
    assert!(j[0][1].abs() < 0.05 * j[0][0].abs(), "{j:?}");
    assert!((j[1][1] / j[1][0] - 1.0).abs() < 0.1, "{j:?}");
}

/// Both eigenvalues of a 2 x 2 matrix, if real.
fn real_eigenvalues(m: [[f64; 2]; 2]) -> Option<(f64, f64)> {
    let trace = m[0][0] + m[1][1];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let disc = trace * trace / 4.0 - det;
    (disc >= 0.0).then(|| (trace / 2.0 - disc.sqrt(), trace / 2.0 + disc.sqrt()))
}

fn run_of(scenario: &Scenario, model: Model) -> (Simulation, Run) {
    let sim = Simulation::new(scenario).unwrap();
    let run = sim.run(model);
    assert_eq!(run.stopped, None, "{}", scenario.name);
    (sim, run)
}

/// The linearised loop (docs/model.md section 11) at the points where the protected
/// acceleration regulates, with the engine's own Jacobian there: both eigenvalues real and in
/// (0, 1), so stable and free of overshoot; and at the design point, each loop's pole the
/// lag's own within the slope's mismatch.
#[test]
fn the_linearised_loop_is_stable_without_overshoot_where_the_protection_regulates() {
    let scenario = presets::preset("acceleration-protected").unwrap();
    let (_, run) = run_of(&scenario, Model::Coupled);
    let tau = scenario.engine_params.fuel_lag_time_constant_s;
    let a = (-scenario.dt_s / tau).exp();
    let c = &run.columns;
    let mut checked = 0;
    for (t, loops) in [
        (26.0, Loops::Margin),
        (27.75, Loops::Both),
        (40.0, Loops::Temperature),
    ] {
        let i = run.sample_at(t).unwrap();
        let input = run.engine_inputs[i];
        let j = jacobian(&input.flight, input.fuel, 0.002);
        let m = closed_loop_matrix(j, a, loops);
        let (low, high) = real_eigenvalues(m).unwrap_or_else(|| panic!("{t} s: {m:?}"));
        println!(
            "{t} s ({:?}, protection {:?}): eigenvalues {low:.4}, {high:.4}",
            loops, c.protection[i]
        );
        assert!(low > 0.0 && high < 1.0, "{t} s {loops:?}: {low}, {high}");
        // docs/protection.md's "(0.90, 0.92)": as slow as the lag (a = 0.905), hardly slower.
        assert!(low > 0.90 && high < 0.92, "{t} s {loops:?}: {low}, {high}");
        checked += 1;
    }
    assert_eq!(checked, 3);
    let j = jacobian_at_critical_point();
    // An engine ten times steeper than the design slope (g = 10, about 1 / (1 - a) at dt
    // 0.02 s): still real, positive, inside the unit circle.
    let steep = [[10.0 * j[0][0], j[0][1]], [10.0 * j[1][0], 10.0 * j[1][1]]];
    for loops in [Loops::Margin, Loops::Temperature, Loops::Both] {
        let (low, high) = real_eigenvalues(closed_loop_matrix(steep, a, loops)).unwrap();
        assert!(low > 0.0 && high < 1.0, "g = 10, {loops:?}: {low}, {high}");
    }
    for loops in [Loops::Margin, Loops::Temperature] {
        let (low, high) = real_eigenvalues(closed_loop_matrix(j, a, loops)).unwrap();
        // One pole is the loop's, 1 - (1 - a) g with g within 10 % of 1; the other the
        // stage the loop does not move (a, or 1 for the shift, which keeps the total).
        let pole = if (low - a).abs() < (high - a).abs() && loops == Loops::Margin {
            low
        } else {
            low.min(high)
        };
        assert!(
            (pole - a).abs() < 0.1 * (1.0 - a),
            "{loops:?}: {low}, {high}, a = {a}"
        );
    }
}

/// How far the protected runs may pass the limits: the margin's tolerance is the undershoot
/// of a step of the demand across the limit at the default rates (measured 0.0 here and
/// below), the temperature's the lag of the loop behind a temperature that rises with the
/// Mach number (0.6 K measured).
const MARGIN_TOLERANCE: f64 = 0.005;
const TT4_TOLERANCE_K: f64 = 1.0;

fn protection_of(scenario: &Scenario) -> EngineProtection {
    scenario.engine_protection.expect("a protected scenario")
}

fn lowest_margin(run: &Run) -> f64 {
    run.columns.margin.iter().cloned().fold(f64::MAX, f64::min)
}

fn highest_tt4(run: &Run) -> f64 {
    run.columns.tt4_k.iter().cloned().fold(f64::MIN, f64::max)
}

/// The protected acceleration run with `model`: no unstart, the margin and Tt4 within the
/// preset's limits. Returns the run, its lowest margin and its highest Tt4.
fn protected_acceleration(model: Model) -> (Run, f64, f64) {
    let protected = presets::preset("acceleration-protected").unwrap();
    let limits = protection_of(&protected);
    let (_, run) = run_of(&protected, model);
    assert_eq!(run.first(EventKind::Unstart), None);
    let (m, tt4) = (lowest_margin(&run), highest_tt4(&run));
    assert!(m >= limits.margin_min - MARGIN_TOLERANCE, "{m}");
    assert!(tt4 <= limits.tt4_max_k + TT4_TOLERANCE_K, "{tt4}");
    (run, m, tt4)
}

#[test]
fn the_unprotected_acceleration_unstarts_and_the_protected_one_keeps_its_limits() {
    let scenario = presets::preset("acceleration").unwrap();
    let (_, bare) = run_of(&scenario, Model::Coupled);
    let unstart = bare.first(EventKind::Unstart).expect("the inlet unstarts");
    assert_printed("unprotected unstart, s", unstart, 1, "28.7");
    let (run, m, tt4) = protected_acceleration(Model::Coupled);
    assert!(run.columns.mode.iter().all(|m| *m != Mode::Unstarted));
    println!("protected: margin at least {m:.4}, Tt4 at most {tt4:.2} K");
    // Both loops took hold, margin first.
    let active: Vec<&str> = run
        .events
        .iter()
        .filter(|e| e.kind == EventKind::ProtectionActive)
        .map(|e| e.detail.as_str())
        .collect();
    assert_eq!(
        active,
        [
            "protection active: margin",
            "protection active: temperature"
        ]
    );
    assert_printed(
        "margin loop from, s",
        run.first(EventKind::ProtectionActive).unwrap(),
        1,
        "25.1",
    );
    // What it costs: thrust just before the unprotected inlet unstarts, and the Mach number
    // reached at the end (the unprotected vehicle decelerates after its unstart).
    let c = |r: &Run, column: &[f64], t: f64| column[r.sample_at(t).unwrap()];
    let thrust = |r: &Run| c(r, &r.columns.thrust_n_per_m, 28.5);
    assert_printed(
        "thrust at 28.5 s, unprotected, kN/m",
        thrust(&bare) / 1e3,
        1,
        "66.0",
    );
    assert_printed(
        "thrust at 28.5 s, protected, kN/m",
        thrust(&run) / 1e3,
        1,
        "65.1",
    );
    assert_printed(
        "thrust cost at 28.5 s, %",
        100.0 * (1.0 - thrust(&run) / thrust(&bare)),
        1,
        "1.4",
    );
    let mach = |r: &Run| *r.columns.mach.last().unwrap();
    assert_printed("Mach at 45 s, unprotected", mach(&bare), 3, "5.103");
    assert_printed("Mach at 45 s, protected", mach(&run), 3, "5.282");
    let thrust_end = |r: &Run| *r.columns.thrust_n_per_m.last().unwrap() / 1e3;
    assert_printed(
        "thrust at 45 s, unprotected, kN/m",
        thrust_end(&bare),
        1,
        "11.7",
    );
    assert_printed(
        "thrust at 45 s, protected, kN/m",
        thrust_end(&run),
        1,
        "62.8",
    );
}

#[test]
fn the_uncoupled_model_unstarts_unprotected_and_keeps_its_limits_protected() {
    // The uncoupled intake sees the trim alpha throughout (docs/protection.md, the acceleration presets): its inlet
    // unstarts at 27.6 s, before the coupled one, and restarts at 40.6 s as the vehicle slows
    // and the schedule in Mach lowers the demand; the same regulator holds it started.
    let (_, bare) = run_of(&presets::preset("acceleration").unwrap(), Model::Uncoupled);
    let unstart = bare.first(EventKind::Unstart).expect("the inlet unstarts");
    assert_printed("uncoupled unprotected unstart, s", unstart, 1, "27.6");
    let restart = bare.first(EventKind::Restart).expect("the inlet restarts");
    assert_printed("uncoupled unprotected restart, s", restart, 1, "40.6");
    protected_acceleration(Model::Uncoupled);
}

#[test]
fn the_protected_critical_case_shifts_fuel_at_once_and_lets_go_as_the_vehicle_speeds_up() {
    let scenario = presets::preset("critical-engine-protected").unwrap();
    let limits = protection_of(&scenario);
    let (_, run) = run_of(&scenario, Model::Coupled);
    let c = &run.columns;
    // The trim's margin (0.038) is below the limit: the margin loop acts from the start.
    assert_eq!(run.events[0].detail, "protection active: margin");
    assert_eq!(run.events[0].t_s, 0.0);
    let after = run.sample_at(1.0).unwrap();
    let m = c.margin[after..].iter().cloned().fold(f64::MAX, f64::min);
    assert!(m >= limits.margin_min - MARGIN_TOLERANCE, "{m}");
    // Shifted, not cut: the total stays the demand's while the stage-2 room lasts.
    for i in 0..c.len() {
        let total = c.phi1[i] + c.phi2[i];
        assert!((total - c.phi1_demand[i]).abs() < 1e-12, "{i}");
    }
    let released = run
        .first(EventKind::ProtectionInactive)
        .expect("it lets go");
    assert_printed("released at, s", released, 1, "5.1");
    assert_eq!(c.phi2[c.len() - 1], 0.0);
}

/// With the limits out of reach the protection changes nothing, bit for bit: every column of
/// three of the paper's cases (margin above 0.2 throughout) is the unprotected one's.
#[test]
fn far_limits_leave_the_run_exactly_as_it_was() {
    for name in ["controller-check", "fuel-step", "elevator-disturbance"] {
        let bare = presets::preset(name).unwrap();
        let mut far = bare.clone();
        far.engine_protection = Some(EngineProtection {
            margin_min: 0.0,
            tt4_max_k: 4000.0,
            ..EngineProtection::default()
        });
        for model in [Model::Coupled, Model::Uncoupled] {
            let (_, a) = run_of(&bare, model);
            let (_, b) = run_of(&far, model);
            assert!(lowest_margin(&a) > 0.2, "{name}: the margin stays far");
            assert_eq!(
                export::csv(std::slice::from_ref(&a)),
                export::csv(std::slice::from_ref(&b)),
                "{name}"
            );
            assert_eq!(a.events, b.events);
            assert_eq!(a.engine_evaluations, b.engine_evaluations);
        }
    }
}

/// A step of the stage-1 demand from 0.45 to 0.65 at 2 s, past the unstart (phi1 0.56 at this
/// alpha): the coupled vehicle at Mach 5 / 22 km, altitude held, sampled at every step.
fn demand_step(protection: Option<EngineProtection>) -> Scenario {
    let mut s = presets::preset("acceleration").unwrap();
    s.name = "demand step".into();
    s.duration_s = 12.0;
    s.dt_s = 0.01;
    s.sample_s = 0.01;
    s.coupling = aeroprop::sim::CouplingChoice::Coupled;
    s.altitude_command = AltitudeCommand::Hold {};
    // The demand is the trim's fuel and the step alone, not the preset's schedule in Mach.
    s.fuel_schedule = None;
    with_stage_one_step(s, 2.0, 0.2, 0.0, protection)
}

/// `s` with one stage-1 fuel step (a ramp of `ramp_s`; 0: a step) and the given protection.
fn with_stage_one_step(
    mut s: Scenario,
    t_s: f64,
    delta_phi: f64,
    ramp_s: f64,
    protection: Option<EngineProtection>,
) -> Scenario {
    s.fuel_steps = vec![FuelStep {
        t_s,
        stage: 1,
        delta_phi,
        ramp_s,
    }];
    s.engine_protection = protection;
    s
}

/// The spread (max - min) of a column over the last `seconds` of a run.
fn spread_at_end(run: &Run, column: &[f64], seconds: f64) -> f64 {
    let from = run
        .sample_at(run.columns.t_s.last().unwrap() - seconds)
        .unwrap();
    let tail = &column[from..];
    tail.iter().cloned().fold(f64::MIN, f64::max) - tail.iter().cloned().fold(f64::MAX, f64::min)
}

/// How often a column turns (its increments change sign) over the last `seconds` of a run.
fn reversals_at_end(run: &Run, column: &[f64], seconds: f64) -> usize {
    let from = run
        .sample_at(run.columns.t_s.last().unwrap() - seconds)
        .unwrap();
    let steps: Vec<f64> = column[from..]
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d != 0.0)
        .collect();
    steps.windows(2).filter(|w| w[0] * w[1] < 0.0).count()
}

#[test]
fn a_demand_step_across_a_limit_settles_on_it_without_overshoot_or_limit_cycle() {
    let (_, bare) = run_of(&demand_step(None), Model::Coupled);
    assert!(
        bare.first(EventKind::Unstart).is_some(),
        "the step crosses the unstart"
    );
    // The margin limit alone (the temperature far).
    let margin_only = EngineProtection {
        tt4_max_k: 4000.0,
        ..EngineProtection::default()
    };
    // The temperature limit below what the step burns (2330 K), above the trim's (2090 K).
    let temperature = EngineProtection {
        tt4_max_k: 2250.0,
        ..EngineProtection::default()
    };
    for limits in [margin_only, temperature] {
        let (_, run) = run_of(&demand_step(Some(limits)), Model::Coupled);
        let c = &run.columns;
        assert!(c.mode.iter().all(|m| *m != Mode::Unstarted), "{limits:?}");
        let (m, tt4) = (lowest_margin(&run), highest_tt4(&run));
        println!("{limits:?}: margin at least {m:.4}, Tt4 at most {tt4:.2} K");
        assert!(m >= limits.margin_min - MARGIN_TOLERANCE, "{m}");
        assert!(tt4 <= limits.tt4_max_k + TT4_TOLERANCE_K, "{tt4}");
        // Settled on its limit, no cycle: over the last 3 s the limited quantity moves by
        // less than a thousandth of its scale, and the allowed fuel follows the limit's slow
        // drift (the vehicle accelerates) without a single reversal.
        let (held, spread, scale) = if limits.tt4_max_k < 3000.0 {
            (
                Limiter::Temperature,
                spread_at_end(&run, &c.tt4_k, 3.0),
                limits.tt4_max_k,
            )
        } else {
            (Limiter::Margin, spread_at_end(&run, &c.margin, 3.0), 1.0)
        };
        let reversals = reversals_at_end(&run, &c.phi1, 3.0) + reversals_at_end(&run, &c.phi2, 3.0);
        println!("last 3 s: limited quantity spread {spread:.2e}, fuel reversals {reversals}");
        assert_eq!(reversals, 0);
        assert!(spread < 1e-3 * scale, "{spread}");
        let from = run.sample_at(9.0).unwrap();
        assert!(c.protection[from..].iter().all(|l| *l == held));
        let on_limit = match held {
            Limiter::Margin => c.margin[c.len() - 1] - limits.margin_min,
            _ => (c.tt4_k[c.len() - 1] - limits.tt4_max_k) / 1000.0,
        };
        assert!(on_limit.abs() < 0.01, "settles on the limit: {on_limit}");
    }
}

fn refusal(scenario: &Scenario) -> (String, String) {
    match Simulation::new(scenario) {
        Err(aeroprop::Error::InvalidInput { field, reason }) => (field, reason),
        other => panic!("not refused with a field: {other:?}"),
    }
}

#[test]
fn bad_settings_are_refused_with_their_field_named() {
    let base = presets::preset("acceleration-protected").unwrap();
    let with = |p: EngineProtection| Scenario {
        engine_protection: Some(p),
        ..base.clone()
    };
    let d = EngineProtection::default();
    let cases = [
        (
            with(EngineProtection {
                margin_min: -0.1,
                ..d
            }),
            "engine_protection.margin_min",
        ),
        (
            with(EngineProtection {
                stage1_rate_per_s: 0.0,
                ..d
            }),
            "engine_protection.stage1_rate_per_s",
        ),
        (
            with(EngineProtection {
                stage2_rate_per_s: -1.0,
                ..d
            }),
            "engine_protection.stage2_rate_per_s",
        ),
        (
            with(EngineProtection {
                phi2_max: f64::NAN,
                ..d
            }),
            "engine_protection.phi2_max",
        ),
    ];
    for (scenario, field) in cases {
        assert_eq!(refusal(&scenario).0, field);
    }
    // Below the inlet's total temperature (1233 K at Mach 5 / 22 km) but within the declared
    // range.
    let inlet = base.inlet_total_temperature_k().unwrap();
    assert_printed("inlet total temperature, K", inlet, 0, "1233");
    let (field, reason) = refusal(&with(EngineProtection {
        tt4_max_k: 1200.0,
        ..d
    }));
    assert_eq!(field, "engine_protection.tt4_max_k");
    assert!(reason.contains("inlet's total temperature"), "{reason}");
    // The Parker fit has nothing to protect.
    let mut fit = base.clone();
    fit.engine = aeroprop::engine::EngineKind::ParkerFit;
    assert_eq!(refusal(&fit).0, "engine_protection");
    // The same refusals from JSON, as a share link brings them.
    let mut json: serde_json::Value = serde_json::from_str(&base.to_json()).unwrap();
    json["engine_protection"]["margin_min"] = serde_json::json!(-0.05);
    let err = Scenario::from_json(&json.to_string()).unwrap_err();
    assert!(
        matches!(&err, aeroprop::Error::InvalidInput { field, .. } if field == "engine_protection.margin_min"),
        "{err:?}"
    );
}

/// Mach 4 / 18 km, fixed fuel phi1 0.22, stage 1 ramped by +0.10 over 10 s from 2 s: where the
/// pressure part of the margin governs (low Mach), the case that unstarted protected and then
/// cycled unstart/restart while the margin showed only the train's length.
fn pressure_limited_ramp(protection: Option<EngineProtection>) -> Scenario {
    let s = Scenario::from_json(
        r#"{"version": 1, "duration_s": 20.0, "dt_s": 0.01, "sample_s": 0.02,
            "initial": {"mach": 4.0, "altitude_m": 18000.0, "phi1": 0.22, "trim": "fixed-fuel"},
            "altitude_command": {"kind": "hold"}}"#,
    )
    .unwrap();
    with_stage_one_step(s, 2.0, 0.10, 10.0, protection)
}

#[test]
fn where_the_pressure_limit_governs_the_protection_holds_and_the_bare_engine_unstarts_once() {
    let protected = pressure_limited_ramp(Some(EngineProtection::default()));
    let limits = protection_of(&protected);
    for model in [Model::Coupled, Model::Uncoupled] {
        let (_, run) = run_of(&protected, model);
        assert_eq!(run.stopped, None, "{model:?}");
        assert!(run.columns.mode.iter().all(|m| *m != Mode::Unstarted));
        let m = lowest_margin(&run);
        assert!(m >= limits.margin_min - MARGIN_TOLERANCE, "{model:?}: {m}");
        assert_printed("lowest margin on the Mach 4 ramp", m, 3, "0.151");
        // It is the pressure part the regulator held, not the length part.
        let i = (0..run.columns.len())
            .min_by(|&a, &b| run.columns.margin[a].total_cmp(&run.columns.margin[b]))
            .unwrap();
        assert_eq!(
            run.columns.margin_limit[i],
            Some(aeroprop::engine::isolator::MarginLimit::Pressure)
        );
        assert!(run.columns.margin_length[i] > m + 0.1, "{model:?}");

        // Unprotected, the unstarted engine's thrust is a fifth of the started one's: the
        // vehicle decelerates and leaves the inlet table below Mach 4, some 3 s after the
        // unstart, which ends the run.
        let bare = Simulation::new(&pressure_limited_ramp(None))
            .unwrap()
            .run(model);
        let unstart = bare
            .first(EventKind::Unstart)
            .expect("the bare engine unstarts");
        let left = bare
            .first(EventKind::LeftInletTable)
            .expect("it stops below Mach 4");
        assert!(left > unstart + 1.0, "{model:?}: {unstart} {left}");
        let unstarts = bare
            .events
            .iter()
            .filter(|e| e.kind == EventKind::Unstart)
            .count();
        assert_eq!(unstarts, 1, "{model:?}: {:?}", bare.events);
        assert_eq!(bare.first(EventKind::Restart), None, "{model:?}");
    }
}

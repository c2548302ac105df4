//! The gain schedule (`controller.schedule`, docs/controller.md "Gain schedule"): absent, the
//! law is the unscheduled one; one design point at the initial Mach flies the unscheduled run
//! (the velocity form against the position form); a run across design points is bumpless;
//! each design's gains are those of a design made directly at its trim; each design point's
//! flown margins are reported; and the table of docs/controller.md is the code's.
#![cfg(not(target_arch = "wasm32"))]

use aeroprop::api;
use aeroprop::control::lqr;
use aeroprop::control::{linearize_as, DesignAltitude, GainSchedule};
use aeroprop::sim::{presets, Model, Run, Scenario, Simulation};
use aeroprop::vehicle::{trim, TrimRequest};

#[path = "common/bisection.rs"]
mod bisection;
use bisection::{bisect, midpoint, Stop};
#[path = "common/doc_tables.rs"]
mod doc_tables;
use doc_tables::{assert_shown, table};

const CONTROLLER: &str = include_str!("../../docs/controller.md");
const SCENARIOS: &str = include_str!("../../docs/scenarios.md");

/// The preset whose corridor the schedule is tried on: Mach 5 to 5.28 at constant dynamic
/// pressure, started all the way (the unprotected one unstarts at Mach 5.14).
const ACCELERATION: &str = "acceleration-protected";
/// The design Mach numbers of its schedule: every 0.1 from its start.
const ACCELERATION_DESIGNS: [f64; 4] = [5.0, 5.1, 5.2, 5.3];

fn with_schedule(mut scenario: Scenario, mach: &[f64], altitude: DesignAltitude) -> Scenario {
    scenario.controller.schedule = Some(GainSchedule {
        mach: mach.to_vec(),
        altitude,
    });
    scenario
}

fn scheduled_acceleration() -> Scenario {
    with_schedule(
        presets::preset(ACCELERATION).unwrap(),
        &ACCELERATION_DESIGNS,
        DesignAltitude::ConstantQ,
    )
}

#[test]
fn without_a_schedule_the_gains_are_the_initial_designs_held() {
    let scenario = presets::preset("elevator-disturbance").unwrap();
    assert!(
        !scenario.to_json().contains("schedule"),
        "an absent schedule is not written"
    );
    let sim = Simulation::new(&scenario).unwrap();
    assert!(sim.schedule.is_none());
    let run = sim.run(Model::Coupled);
    let k_h = sim.design.controller.gain[2];
    assert!(run.columns.k_h_rad_per_m.iter().all(|&k| k == k_h));
}

/// The largest |a - b| of two columns.
fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn one_design_point_at_the_initial_mach_flies_the_unscheduled_run() {
    // The velocity form integrates the derivative of the position form's law: in exact
    // arithmetic the two are the same run, and RK4 keeps the linear invariant u + K x - K_w w
    // to rounding. What differs is rounding, which the engine's adaptive evaluation
    // intervals may amplify to the extrapolation tolerance (1e-4 of the thrust).
    let base = presets::preset("controller-check").unwrap();
    let scheduled = with_schedule(
        base.clone(),
        &[base.initial.mach],
        DesignAltitude::ConstantQ,
    );
    let (plain, sched) = (
        Simulation::new(&base).unwrap(),
        Simulation::new(&scheduled).unwrap(),
    );
    let point = &sched.schedule.as_ref().unwrap().points[0];
    assert_eq!(point.design.controller.gain, plain.design.controller.gain);
    assert_eq!(point.trim, plain.trim);
    for model in [Model::Coupled, Model::Uncoupled] {
        let (a, b) = (plain.run(model), sched.run(model));
        assert_eq!(a.stopped, None);
        assert_eq!(b.stopped, None);
        let de = largest_difference(&a.columns.delta_e_deg, &b.columns.delta_e_deg);
        let h = largest_difference(&a.columns.altitude_m, &b.columns.altitude_m);
        let alpha = largest_difference(&a.columns.alpha_deg, &b.columns.alpha_deg);
        // docs/controller.md, "Gain schedule": within 1e-8 deg and 1e-9 m.
        assert!(de < 1e-8, "{model:?}: elevator differs by {de:e} deg");
        assert!(h < 1e-9, "{model:?}: altitude differs by {h:e} m");
        assert!(alpha < 1e-8, "{model:?}: alpha differs by {alpha:e} deg");
        assert_eq!(a.columns.k_h_rad_per_m, b.columns.k_h_rad_per_m);
    }
}

/// The sample index after which the run's Mach first passes `mach`.
fn crossing(run: &Run, mach: f64) -> Option<usize> {
    run.columns
        .mach
        .windows(2)
        .position(|w| w[0] < mach && w[1] >= mach)
}

/// |column[i+1] - column[i]| at the crossing `i`, and the largest of the same over the
/// `around` samples on each side of it.
fn step_at_and_around(column: &[f64], i: usize, around: usize) -> (f64, f64) {
    let step = |j: usize| (column[j + 1] - column[j]).abs();
    let neighbours = (i - around..i + around)
        .filter(|&j| j != i)
        .map(step)
        .fold(0.0, f64::max);
    (step(i), neighbours)
}

#[test]
fn a_run_across_design_points_has_continuous_gains_and_elevator() {
    let sim = Simulation::new(&scheduled_acceleration()).unwrap();
    let plain = Simulation::new(&presets::preset(ACCELERATION).unwrap()).unwrap();
    for model in [Model::Coupled, Model::Uncoupled] {
        let run = sim.run(model);
        let c = &run.columns;
        let mut crossed = 0;
        for &design in &ACCELERATION_DESIGNS[1..] {
            let Some(i) = crossing(&run, design) else {
                continue;
            };
            crossed += 1;
            for (name, column) in [("delta_e_deg", &c.delta_e_deg), ("k_h", &c.k_h_rad_per_m)] {
                let (at, around) = step_at_and_around(column, i, 20);
                assert!(
                    at <= around,
                    "{model:?} crossing Mach {design}: {name} moves {at:e} in the sample \
                     across it, at most {around:e} in those around"
                );
            }
        }
        assert!(crossed >= 2, "{model:?} crosses {crossed} design points");
        // The K_h in use is the designs' interpolated linearly at the sample's Mach.
        let points = &sim.schedule.as_ref().unwrap().points;
        for (&mach, &k_h) in c.mach.iter().zip(&c.k_h_rad_per_m) {
            let j = points.iter().rposition(|p| p.mach <= mach).unwrap();
            let (lo, hi) = (&points[j], &points[(j + 1).min(points.len() - 1)]);
            let (k0, k1) = (lo.design.controller.gain[2], hi.design.controller.gain[2]);
            let s = if j + 1 < points.len() {
                (mach - lo.mach) / (hi.mach - lo.mach)
            } else {
                0.0
            };
            let want = k0 + s * (k1 - k0);
            assert!(
                (k_h - want).abs() <= 1e-12 * want.abs(),
                "Mach {mach}: {k_h} vs {want}"
            );
        }
        // The gains move with Mach, so the law differs from the unscheduled one, smoothly.
        let unscheduled = plain.run(model);
        let n = c.t_s.len().min(unscheduled.columns.t_s.len());
        assert_ne!(
            c.k_h_rad_per_m[n - 1],
            unscheduled.columns.k_h_rad_per_m[n - 1]
        );
    }
}

/// The altitude at which `mach` has dynamic pressure `q0`, bisected on its own.
fn constant_q_altitude(sim: &Simulation, mach: f64, q0: f64) -> f64 {
    let air = sim.vehicle.atmosphere;
    let q = |h: f64| {
        let s = air.at(h).unwrap();
        0.5 * s.density_kg_m3 * (mach * s.speed_of_sound_m_s).powi(2)
    };
    midpoint(bisect(5_000.0, 50_000.0, Stop::Steps(100), |h| q(h) > q0))
}

#[test]
fn each_designs_gains_are_a_direct_design_at_its_trim() {
    let scenario = scheduled_acceleration();
    let sim = Simulation::new(&scenario).unwrap();
    let init = sim.trim.state;
    let air0 = sim.vehicle.atmosphere.at(init.altitude_m).unwrap();
    let q0 = 0.5 * air0.density_kg_m3 * init.velocity_m_s.powi(2);
    let engine = sim.powerplant.prepare().unwrap();
    for p in &sim.schedule.as_ref().unwrap().points {
        let altitude_m = constant_q_altitude(&sim, p.mach, q0);
        assert!((p.trim.state.altitude_m - altitude_m).abs() < 1e-6);
        assert!((p.q_pa / q0 - 1.0).abs() < 1e-12, "{} Pa", p.q_pa);
        assert!((p.trim.mach - p.mach).abs() < 1e-12);
        let a = sim.vehicle.atmosphere.at(altitude_m).unwrap();
        let request = TrimRequest {
            velocity_m_s: p.mach * a.speed_of_sound_m_s,
            altitude_m,
            kind: scenario.initial.trim,
            phi1: scenario.initial.phi1,
            phi2: scenario.initial.phi2,
        };
        let t = trim(&sim.vehicle, engine.as_ref(), &request).unwrap();
        let view = scenario.controller.design_model.thrust_view();
        let lin = linearize_as(&sim.vehicle, engine.as_ref(), &t, view).unwrap();
        let direct = lqr::design(&lin, &t, &scenario.controller, 0.5).unwrap();
        for (k, (got, want)) in p
            .design
            .controller
            .gain
            .iter()
            .zip(direct.controller.gain)
            .enumerate()
        {
            let tolerance = 1e-7 * want.abs().max(1e-3);
            assert!(
                (got - want).abs() <= tolerance,
                "Mach {}: gain {k} {got} against {want}",
                p.mach
            );
        }
    }
}

#[test]
fn each_design_points_margins_are_reported_and_positive() {
    let report = api::margins_report(&scheduled_acceleration().to_json()).unwrap();
    let points = report.schedule.as_ref().expect("a schedule's margins");
    assert_eq!(points.len(), ACCELERATION_DESIGNS.len());
    for (p, &mach) in points.iter().zip(&ACCELERATION_DESIGNS) {
        assert_eq!(p.mach, mach);
        for (name, l) in [
            ("coupled", &p.closed_loop.coupled),
            ("uncoupled", &p.closed_loop.uncoupled),
        ] {
            let what = format!("Mach {mach} {name}");
            assert!(l.phase_margin_deg.unwrap() > 30.0, "{what}: {l:?}");
            assert!(l.delay_margin_s.unwrap() > 0.05, "{what}: {l:?}");
            assert!(l.gain_margin_db.unwrap().abs() > 6.0, "{what}: {l:?}");
        }
    }
    // The first design point is the initial trim: its margins are the report's own.
    assert_eq!(points[0].closed_loop, report.closed_loop);
    assert_eq!(points[0].gain, report.gain);
    // Without a schedule the report has none (and its JSON no `schedule`).
    let plain = api::margins_report(&presets::preset("acceleration").unwrap().to_json()).unwrap();
    assert!(plain.schedule.is_none());
    assert!(!serde_json::to_string(&plain).unwrap().contains("schedule"));
}

#[test]
fn designs_at_the_initial_altitude_keep_it_and_the_dynamic_pressure_rises_with_mach() {
    let scenario = with_schedule(
        presets::preset(ACCELERATION).unwrap(),
        &[5.0, 5.2],
        DesignAltitude::Initial,
    );
    let sim = Simulation::new(&scenario).unwrap();
    let points = &sim.schedule.as_ref().unwrap().points;
    for p in points {
        assert_eq!(p.trim.state.altitude_m, scenario.initial.altitude_m);
        assert!((p.trim.mach - p.mach).abs() < 1e-12);
    }
    // At one altitude q goes as Mach squared.
    let ratio = points[1].q_pa / points[0].q_pa;
    assert!((ratio - (5.2f64 / 5.0).powi(2)).abs() < 1e-12, "{ratio}");
}

fn refusal(scenario: &Scenario) -> (String, String) {
    match Simulation::new(scenario) {
        Err(e) => {
            let r = e.report();
            (r.field.unwrap_or_default(), r.message)
        }
        Ok(_) => panic!("the scenario was accepted"),
    }
}

#[test]
fn bad_design_points_are_refused_naming_the_field_and_the_mach() {
    let base = presets::preset("acceleration").unwrap();
    let at = |mach: &[f64]| {
        refusal(&with_schedule(
            base.clone(),
            mach,
            DesignAltitude::ConstantQ,
        ))
    };
    assert_eq!(at(&[5.0, 4.9]).0, "controller.schedule.mach[1]");
    assert_eq!(at(&[5.0, 7.5]).0, "controller.schedule.mach[1]");
    assert_eq!(at(&[]).0, "controller.schedule.mach");
    let too_many: Vec<f64> = (0..51).map(|i| 4.0 + 0.05 * i as f64).collect();
    assert_eq!(at(&too_many).0, "controller.schedule.mach");
    // A design point where no trim exists: the critical engine's fuel at Mach 4 unstarts.
    let critical = presets::preset("critical-engine").unwrap();
    let (field, message) = refusal(&with_schedule(
        critical,
        &[4.0, 5.0],
        DesignAltitude::ConstantQ,
    ));
    assert_eq!(field, "controller.schedule.mach[0]");
    assert!(message.contains("Mach 4"), "{message}");
    // The JSON form is refused by name too.
    let json = base.to_json().replace(
        "\"design_model\": \"airframe\"",
        "\"design_model\": \"airframe\", \"schedule\": {\"mach\": [5.0, 5.0]}",
    );
    assert!(json.contains("schedule"));
    match Scenario::from_json(&json).and_then(|s| Simulation::new(&s).map(drop)) {
        Err(e) => assert_eq!(
            e.report().field.as_deref(),
            Some("controller.schedule.mach[1]")
        ),
        Ok(()) => panic!("accepted"),
    }
}

/// The gains of the acceleration schedule's designs and their flown loops' margins, as
/// docs/controller.md prints them.
#[test]
fn the_schedule_table_in_the_docs_is_the_codes() {
    let report = api::margins_report(&scheduled_acceleration().to_json()).unwrap();
    let points = report.schedule.unwrap();
    let t = table(CONTROLLER, &["design Mach", "altitude (m)"]);
    assert_eq!(t.rows.len(), points.len());
    for (row, p) in t.rows.iter().zip(&points) {
        let what = format!("docs/controller.md, Mach {}", row[0]);
        assert_shown(&row[0], p.mach, &what);
        assert_shown(&row[1], p.altitude_m, &what);
        assert_shown(&row[2], p.alpha_deg, &what);
        assert_shown(&row[3], p.delta_e_deg, &what);
        assert_shown(&row[4], p.gain[1], &what);
        assert_shown(&row[5], p.gain[2], &what);
        assert_shown(&row[6], p.gain[3], &what);
        assert_shown(&row[7], p.gain[4], &what);
        assert_shown(&row[8], p.gain[5], &what);
        let c = &p.closed_loop.coupled;
        assert_shown(&row[9], c.gain_margin_db.unwrap(), &what);
        assert_shown(&row[10], c.phase_margin_deg.unwrap(), &what);
        assert_shown(&row[11], 1e3 * c.delay_margin_s.unwrap(), &what);
        let u = &p.closed_loop.uncoupled;
        assert_shown(&row[12], u.phase_margin_deg.unwrap(), &what);
    }
    // The field table's count of design points is the code's.
    let fields = table(SCENARIOS, &["field", "meaning"]);
    let mach = fields.row(&["`controller.schedule.mach`"]);
    let limit = format!("1 to {}", aeroprop::control::schedule::MAX_DESIGN_POINTS);
    assert!(mach[1].ends_with(&limit), "{:?}", mach[1]);
    assert!(CONTROLLER.contains(&format!("{limit} of them")));
}

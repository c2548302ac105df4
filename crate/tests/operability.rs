//! The operability map against the time simulation: where a run unstarts, its
//! operating point (intake alpha, burning phi1) lies on the map's unstart boundary; and the map
//! against the engine alone: the bisected boundary separates started from unstarted
//! evaluations, and the axes parse as the command line writes them.

use aeroprop::engine::operability::{
    operability_map, split_map, unstart_phi1, Axis, MapRequest, PlaneBoundary, SplitMapRequest,
};
use aeroprop::engine::{FlightCondition, Fuel, Mode, Scramjet};
use aeroprop::physics::atmosphere::Atmosphere;
use aeroprop::sim::scenario::FuelStep;
use aeroprop::sim::{presets, EventKind, Model, Simulation};
use aeroprop::vehicle::ALPHA_ENVELOPE_DEG;

/// critical-engine with stage-1 fuel ramped up slowly, so that the coupled engine walks into
/// the boundary (the preset alone does not unstart in this model; see the README's paper's cases).
fn critical_engine_with_a_fuel_ramp() -> aeroprop::sim::Scenario {
    let mut scenario = presets::preset("critical-engine").unwrap();
    scenario.fuel_steps.push(FuelStep {
        t_s: 5.0,
        stage: 1,
        delta_phi: 0.2,
        ramp_s: 20.0,
    });
    scenario
}

#[test]
fn a_runs_unstart_point_lies_on_the_boundary() {
    let mut scenario = critical_engine_with_a_fuel_ramp();
    scenario.sample_s = scenario.dt_s;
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
    let mut request = MapRequest::at(
        input.flight.mach,
        input.flight.altitude_m,
        ALPHA_ENVELOPE_DEG,
    );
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

/// The page's query (the wasm `operabilityMap` runs `api::operability_map`): out-of-range
/// fields are errors naming the field and the range. Before, phi2 = -1 or 1e308 gave a map of
/// nulls with phi1_unstart 0.0, and an alpha axis of +-1e308 null axes with in_table true.
#[test]
fn map_queries_outside_the_ranges_are_errors_naming_the_field() {
    use aeroprop::api::{operability_map as map_of, MapQuery};
    let refused = |json: &str| -> (String, String) {
        let query: MapQuery = serde_json::from_str(json).unwrap();
        match map_of(&query) {
            Err(aeroprop::Error::InvalidInput { field, reason }) => (field, reason),
            other => panic!("{json}: expected InvalidInput, got {other:?}"),
        }
    };
    let (field, reason) = refused(r#"{"mach": 5, "altitude_m": 22000, "phi2": -1}"#);
    assert_eq!(field, "phi2");
    assert!(reason.contains("[0, 2]"), "{reason}");
    let (field, _) = refused(r#"{"mach": 5, "altitude_m": 22000, "phi2": 1e308}"#);
    assert_eq!(field, "phi2");
    let (field, reason) =
        refused(r#"{"mach": 5, "altitude_m": 22000, "alpha_deg": [-1e308, 1e308, 3]}"#);
    assert_eq!(field, "alpha_deg");
    assert!(reason.contains("[-10, 20]"), "{reason}");
    let (field, _) = refused(r#"{"mach": 5, "altitude_m": 22000, "alpha_deg": [4, 2, 3]}"#);
    assert_eq!(field, "alpha_deg");
    let (field, reason) = refused(r#"{"mach": 5, "altitude_m": 22000, "phi1": [0, 1, 1000]}"#);
    assert_eq!(field, "phi1");
    assert!(reason.contains("2 to 201"), "{reason}");
    let (field, reason) = refused(
        r#"{"mach": 5, "altitude_m": 22000, "alpha_deg": [-2, 8, 102], "phi1": [0, 1, 101]}"#,
    );
    assert_eq!(field, "alpha_deg, phi1");
    assert!(reason.contains("at most 10201"), "{reason}");
    // At the caps: answered.
    let query: MapQuery = serde_json::from_str(
        r#"{"mach": 5, "altitude_m": 22000, "alpha_deg": [-2, 8, 101], "phi1": [0, 2, 101], "phi2": 0.2}"#,
    )
    .unwrap();
    let map = map_of(&query).unwrap();
    assert_eq!((map.alpha_deg.len(), map.phi1.len()), (101, 101));
    assert!(map.alpha_deg.iter().chain(&map.phi1).all(|v| v.is_finite()));
}

/// `in_table` is a property of the inlet table at the map's Mach, not of whichever cells
/// evaluated: the table covers -2..8 deg, and at Mach 4 not 6..8 deg (6 deg itself reads as
/// just outside there: 6.0.to_radians().to_degrees() is 6.000000000000001).
#[test]
fn in_table_says_whether_the_alpha_axis_lies_in_the_inlet_table() {
    let engine = Scramjet::default();
    let map_at = |mach: f64, start: f64, end: f64| {
        let mut request = MapRequest::at(mach, 22_000.0, ALPHA_ENVELOPE_DEG);
        request.alpha_deg = Axis {
            start,
            end,
            count: 3,
        };
        request.phi1 = Axis {
            start: 0.0,
            end: 0.5,
            count: 2,
        };
        operability_map(&engine, &request).unwrap()
    };
    assert!(map_at(5.0, -2.0, 8.0).in_table);
    assert!(!map_at(5.0, -2.0, 9.0).in_table);
    assert!(!map_at(5.0, -10.0, 0.0).in_table);
    assert!(map_at(4.0, -2.0, 5.0).in_table);
    assert!(!map_at(4.0, -2.0, 8.0).in_table);
}

#[test]
fn the_boundary_between_its_bisected_points_is_linear_and_says_where_it_has_none() {
    use aeroprop::engine::operability::{Boundary, BoundaryAt};
    let b = Boundary {
        alpha_deg: vec![0.0, 2.0, 4.0, 6.0],
        phi1_unstart: vec![Some(0.5), Some(0.7), None, Some(0.9)],
    };
    let phi1 = |alpha: f64| match b.phi1_at(alpha) {
        BoundaryAt::Phi1 { phi1 } => phi1,
        other => panic!("{alpha}: {other:?}"),
    };
    assert_eq!(phi1(0.0), 0.5);
    assert!((phi1(0.5) - 0.55).abs() < 1e-15);
    assert_eq!(phi1(2.0), 0.7);
    assert_eq!(b.phi1_at(3.0), BoundaryAt::NoUnstart);
    assert_eq!(
        b.phi1_at(6.0),
        BoundaryAt::NoUnstart,
        "its neighbour at 4 deg has none"
    );
    assert_eq!(b.phi1_at(-0.1), BoundaryAt::Outside);
    assert_eq!(b.phi1_at(6.1), BoundaryAt::Outside);
    assert_eq!(b.phi1_at(f64::NAN), BoundaryAt::Outside);
    let bad = Boundary {
        alpha_deg: vec![0.0, 0.0],
        phi1_unstart: vec![None, None],
    };
    assert!(bad.validate().is_err());
}

/// The ramped critical-engine's coupled run, the time of its unstart and the sample there.
fn ramp_unstart() -> (Simulation, aeroprop::sim::Run, f64, usize) {
    let sim = Simulation::new(&critical_engine_with_a_fuel_ramp()).unwrap();
    let run = sim.run(Model::Coupled);
    let t = run.first(EventKind::Unstart).expect("the ramp unstarts it");
    let i = run.sample_at(t).unwrap();
    (sim, run, t, i)
}

/// The run's path against `boundary`, its first point above it asserted within 0.1 s of the
/// unstart at `t`:
/// bisection (1e-4) and interpolation between the map's points put the crossing within a
/// sample (0.05 s) or two of the unstart the run detects with its own engine.
fn first_crossing(
    sim: &Simulation,
    run: &aeroprop::sim::Run,
    boundary: &PlaneBoundary,
    t: f64,
) -> aeroprop::api::MapPathsReport {
    let report = aeroprop::api::map_paths(sim, std::slice::from_ref(run), boundary).unwrap();
    assert_eq!(report.paths[0].boundary_phi1.len(), run.columns.len());
    let first = report.paths[0]
        .first_above
        .expect("the path crosses the boundary");
    assert!(
        (first.t_s - t).abs() <= 0.1 + 1e-9,
        "crossing at {} s, unstart at {t} s",
        first.t_s
    );
    assert!(first.phi1 > first.boundary_phi1);
    report
}

#[test]
fn a_runs_path_first_rises_above_the_maps_boundary_where_its_engine_unstarts() {
    // The ramp against the map of the run's own flight condition at the unstart (the boundary
    // moves with Mach and altitude).
    let (sim, run, t, i) = ramp_unstart();
    let mut req = MapRequest::at(
        run.columns.mach[i],
        run.columns.altitude_m[i],
        ALPHA_ENVELOPE_DEG,
    );
    req.phi2 = run.columns.phi2_effective[i];
    req.alpha_deg = Axis {
        start: 0.0,
        end: 5.0,
        count: 51,
    };
    let map = operability_map(&Scramjet::default(), &req).unwrap();
    first_crossing(&sim, &run, &PlaneBoundary::Alpha(map.boundary), t);
}

#[test]
fn on_the_phi2_map_a_runs_path_first_rises_above_the_boundary_where_its_engine_unstarts() {
    // The same ramp on the other plane, (phi2_effective, phi1_effective), drawn at the run's
    // flight condition and intake alpha at the unstart.
    let (sim, run, t, i) = ramp_unstart();
    let c = &run.columns;
    let zero_to_one = Axis {
        start: 0.0,
        end: 1.0,
        count: 41,
    };
    let req = SplitMapRequest {
        mach: c.mach[i],
        altitude_m: c.altitude_m[i],
        alpha_deg: c.intake_alpha_deg[i],
        phi2: zero_to_one,
        phi1: zero_to_one,
        atmosphere: Atmosphere::Us76.into(),
        alpha_envelope_deg: ALPHA_ENVELOPE_DEG,
    };
    let map = split_map(&Scramjet::default(), &req).unwrap();
    let boundary = PlaneBoundary::Phi2(map.boundary);
    let report = first_crossing(&sim, &run, &boundary, t);
    let first = report.paths[0].first_above.unwrap();
    assert_eq!(first.phi2, c.phi2_effective[first.sample]);
    assert_eq!(first.alpha_deg, c.intake_alpha_deg[first.sample]);
    // The trim point's boundary is read at the trim phi2 on this plane.
    assert_eq!(report.trim, boundary.phi1_at(sim.trim.fuel.phi2));
}

/// The map's phi2 plane (`"x_axis": "phi2"`, `aeroprop map --x-axis phi2`): at the critical
/// point (Mach 5 / 22 km, alpha 2.44 deg) every cell is the engine's own evaluation, the
/// boundary at each phi2 separates started from unstarted cells, and moving fuel to stage 2
/// raises the phi1 the engine tolerates little, as the protection's lever says (the unstart
/// phi1 hardly moves with phi2 up to 0.2: stage 2 burns behind the throat stage 1 drives).
#[test]
fn the_phi2_plane_is_the_engines_own_and_its_boundary_separates_the_cells() {
    use aeroprop::api::{map, MapAnswer, MapQuery};
    let query: MapQuery = serde_json::from_str(
        r#"{"mach": 5, "altitude_m": 22000, "x_axis": "phi2", "alpha_at_deg": 2.44,
            "phi2_axis": [0, 0.3, 4], "phi1": [0.4, 0.7, 7]}"#,
    )
    .unwrap();
    let MapAnswer::Phi2(m) = map(&query).unwrap() else {
        panic!("a phi2 map")
    };
    assert_eq!(m.x_axis, "phi2");
    assert_eq!((m.phi2.len(), m.phi1.len()), (4, 7));
    let engine = Scramjet::default();
    let flight =
        FlightCondition::new(Atmosphere::Us76, 5.0, 22_000.0, 2.44f64.to_radians()).unwrap();
    for (j, &phi2) in m.phi2.iter().enumerate() {
        let boundary = m.boundary.phi1_unstart[j].expect("it unstarts below phi1 0.7");
        for (i, &phi1) in m.phi1.iter().enumerate() {
            let r = engine
                .prepare()
                .unwrap()
                .evaluate(&flight, Fuel { phi1, phi2 }, false)
                .unwrap();
            assert_eq!(
                m.cells.margin[i][j], r.propulsion.margin,
                "phi1 {phi1}, phi2 {phi2}"
            );
            assert_eq!(m.cells.mode[i][j], Some(r.propulsion.mode));
            if (phi1 - boundary).abs() > 1e-3 {
                assert_eq!(r.propulsion.mode == Mode::Unstarted, phi1 > boundary);
            }
        }
        // The boundary at phi2 = 0 is the critical point's (phi1 0.56 to 0.58).
        if j == 0 {
            assert!((0.56..0.58).contains(&boundary), "{boundary}");
        }
    }
    // Errors name the plane's fields.
    for (json, field) in [
        (
            r#"{"mach": 5, "altitude_m": 22000, "x_axis": "phi2", "alpha_at_deg": 30}"#,
            "alpha_deg",
        ),
        (
            r#"{"mach": 5, "altitude_m": 22000, "x_axis": "phi2", "phi2_axis": [0, 3, 4]}"#,
            "phi2",
        ),
    ] {
        let query: MapQuery = serde_json::from_str(json).unwrap();
        match map(&query) {
            Err(aeroprop::Error::InvalidInput { field: f, .. }) => assert_eq!(f, field, "{json}"),
            other => panic!("{json}: {other:?}"),
        }
    }
}

fn flight(mach: f64, altitude_m: f64, alpha_deg: f64) -> FlightCondition {
    let us76 = Atmosphere::Us76;
    FlightCondition::new(us76, mach, altitude_m, alpha_deg.to_radians()).unwrap()
}

#[test]
fn the_boundary_separates_started_from_unstarted_evaluations() {
    let engine = Scramjet::default();
    let map = operability_map(&engine, &MapRequest::at(5.0, 22_000.0, ALPHA_ENVELOPE_DEG)).unwrap();
    let mut found = 0;
    for (a, phi) in map
        .boundary
        .alpha_deg
        .iter()
        .zip(&map.boundary.phi1_unstart)
    {
        let Some(phi) = phi else { continue };
        found += 1;
        let f = flight(5.0, 22_000.0, *a);
        let mode = |p: f64| {
            engine
                .prepare()
                .unwrap()
                .evaluate(&f, Fuel { phi1: p, phi2: 0.0 }, false)
                .unwrap()
                .propulsion
                .mode
        };
        assert_ne!(
            mode(phi - 2e-3),
            Mode::Unstarted,
            "alpha {a}: started just below {phi}"
        );
        assert_eq!(
            mode(phi + 2e-3),
            Mode::Unstarted,
            "alpha {a}: unstarted just above {phi}"
        );
    }
    assert!(
        found >= 10,
        "the boundary lies inside phi1 0..1 over most of the alpha range"
    );
    // The grid agrees with the boundary: below it started, above it unstarted.
    for (j, a) in map.alpha_deg.iter().enumerate() {
        let Some(b) = map.boundary.phi1_unstart[j] else {
            continue;
        };
        for (i, p) in map.phi1.iter().enumerate() {
            let started = map.cells.mode[i][j].map(|m| m != Mode::Unstarted);
            if (p - b).abs() > 1e-3 {
                assert_eq!(started, Some(*p < b), "alpha {a}, phi1 {p}, boundary {b}");
            }
        }
    }
}

#[test]
fn axes_parse_and_reject_nonsense() {
    let a = Axis::parse("alpha_deg", "-2:8:6").unwrap();
    assert_eq!(a.values(), vec![-2.0, 0.0, 2.0, 4.0, 6.0, 8.0]);
    assert!(Axis::parse("alpha_deg", "8:-2:6").is_err());
    assert!(Axis::parse("alpha_deg", "0:1").is_err());
    assert!(Axis::parse("alpha_deg", "0:1:1").is_err());
    assert!(Axis::parse("alpha_deg", "a:1:3").is_err());
}

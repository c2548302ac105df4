//! The default engine, sized once against the operating points the paper describes (the targets of
//! docs/engine.md, "Calibration"), and the numbers of the calibration and sensitivity tables of
//! docs/engine.md, each asserted here to the precision printed there:
//! - Mach 5 / 22 km, phi1 0.33: started with a high margin (the paper: "higher safety margin
//!   at low fuel equivalent ratio");
//! - Mach 5 / 22 km, phi1 0.56: the paper's "lower-margin", critical state: started, margin
//!   below 0.10;
//! - Mach 6 / 24 km level flight at phi1 0.28-0.40;
//! - the validation condition started (tests/engine_scramjet.rs).
//!
//! Trim is the vehicle's own (aeroprop::vehicle::trim) with the one-dimensional engine as its
//! thrust model, US76 atmosphere.

use aeroprop::api;
use aeroprop::engine::{FlightCondition, Fuel, Mode, Scramjet, ScramjetReport};
use aeroprop::vehicle::{trim, Trim, TrimKind, Vehicle};

#[path = "common/bisection.rs"]
mod bisection;
use bisection::{bisect, midpoint, Stop};
#[path = "common/trim_request.rs"]
mod trim_request;
use trim_request::trim_request;

fn trimmed(mach: f64, altitude_m: f64, kind: TrimKind, phi1: f64) -> Trim {
    let req = trim_request(mach, altitude_m, kind, phi1);
    trim(&Vehicle::default(), &Scramjet::default(), &req).unwrap()
}

/// `value` printed with `decimals` decimals is `printed`.
fn assert_printed(what: &str, value: f64, decimals: usize, printed: &str) {
    let shown = format!("{value:.decimals$}");
    println!("{what}: {shown}");
    if std::env::var("CALIBRATION_PRINT").is_err() {
        assert_eq!(shown, printed, "{what}: {value}");
    }
}

/// A trim's row of the calibration table, to the two decimals printed there: alpha and de in
/// degrees, vdot in m/s^2 (`None` for a full trim, which holds it at zero), thrust in kN/m.
fn assert_trim_row(label: &str, t: &Trim, alpha: &str, de: &str, vdot: Option<&str>, thrust: &str) {
    let alpha_deg = t.state.alpha_rad.to_degrees();
    assert_printed(&format!("{label} alpha, deg"), alpha_deg, 2, alpha);
    let de_deg = t.delta_e_rad.to_degrees();
    assert_printed(&format!("{label} de, deg"), de_deg, 2, de);
    if let Some(vdot) = vdot {
        assert_printed(&format!("{label} vdot, m/s^2"), t.vdot_m_s2, 2, vdot);
    }
    let thrust_kn = t.propulsion.thrust_n_per_m / 1e3;
    assert_printed(&format!("{label} thrust, kN/m"), thrust_kn, 2, thrust);
}

/// `engine`'s report (no profiles) at a flight condition and fuel, prepared for the call.
fn evaluate(engine: &Scramjet, f: &FlightCondition, fuel: Fuel) -> ScramjetReport {
    engine.prepare().unwrap().evaluate(f, fuel, false).unwrap()
}

fn flight_at(t: &Trim, d_alpha_deg: f64, d_mach: f64) -> FlightCondition {
    let vehicle = Vehicle::default();
    let mut x = t.state;
    x.alpha_rad += d_alpha_deg.to_radians();
    let a = vehicle
        .atmosphere
        .at(x.altitude_m)
        .unwrap()
        .speed_of_sound_m_s;
    x.velocity_m_s += d_mach * a;
    vehicle.flight_condition(&x, x.alpha_rad).unwrap()
}

/// The first phi1 (by bisection to 1e-5) at which `test` holds, between lo (false) and hi
/// (true), at a trim's flight condition.
fn threshold(t: &Trim, lo: f64, hi: f64, test: impl Fn(&ScramjetReport) -> bool) -> f64 {
    let engine = Scramjet::default();
    let f = flight_at(t, 0.0, 0.0);
    let at = |phi1: f64| test(&evaluate(&engine, &f, Fuel { phi1, phi2: 0.0 }));
    assert!(!at(lo) && at(hi));
    midpoint(bisect(lo, hi, Stop::Width(1e-5), |phi1| !at(phi1)))
}

/// The calibration table: the four operating points.
#[test]
fn the_calibration_points() {
    let engine = Scramjet::default();
    let vehicle = Vehicle::default();

    let m6 = trimmed(6.0, 24_000.0, TrimKind::Full, 0.33);
    assert!(
        (0.28..=0.40).contains(&m6.fuel.phi1),
        "the calibration window"
    );
    assert_printed("Mach 6 trim phi1", m6.fuel.phi1, 3, "0.307");
    assert_trim_row("Mach 6 trim", &m6, "2.32", "14.23", None, "26.61");
    assert_eq!(m6.propulsion.mode, Mode::Scram);
    assert_printed(
        "Mach 6 trim margin",
        m6.propulsion.margin.unwrap(),
        2,
        "1.00",
    );
    // The paper's fuel step (+0.25) keeps the engine attached at Mach 6.
    let f = vehicle
        .flight_condition(&m6.state, m6.state.alpha_rad)
        .unwrap();
    let stepped = evaluate(
        &engine,
        &f,
        Fuel {
            phi1: m6.fuel.phi1 + 0.25,
            phi2: 0.0,
        },
    );
    assert_eq!(stepped.propulsion.mode, Mode::Scram);
    assert_printed(
        "Mach 6 stepped thrust, kN/m",
        stepped.propulsion.thrust_n_per_m / 1e3,
        2,
        "52.44",
    );
    assert_printed(
        "Mach 6 stepped margin",
        stepped.propulsion.margin.unwrap(),
        2,
        "1.00",
    );

    let cruise = trimmed(5.0, 22_000.0, TrimKind::FixedFuel, 0.33);
    assert!(cruise.propulsion.margin.unwrap() >= 0.5, "a high margin");
    assert_trim_row(
        "Mach 5 phi1 0.33",
        &cruise,
        "2.44",
        "15.00",
        Some("0.46"),
        "34.20",
    );
    assert_eq!(cruise.propulsion.mode, Mode::Scram);
    assert_printed(
        "Mach 5 phi1 0.33 margin",
        cruise.propulsion.margin.unwrap(),
        2,
        "1.00",
    );

    let critical = trimmed(5.0, 22_000.0, TrimKind::FixedFuel, 0.56);
    let margin = critical.propulsion.margin.unwrap();
    assert!(
        margin > 0.0 && margin < 0.10,
        "critical: started, margin below 0.10"
    );
    assert_trim_row(
        "Mach 5 phi1 0.56",
        &critical,
        "2.23",
        "16.12",
        Some("2.09"),
        "60.23",
    );
    assert_eq!(critical.propulsion.mode, Mode::Ram);
    assert_printed("Mach 5 phi1 0.56 margin", margin, 3, "0.038");
}

/// Where the engine changes regime along phi1 at the Mach 5 / 22 km trims (at their alpha):
/// the attached flow no longer passes (a thermal throat governs, the flow behind a shock
/// train), the separated core reattaches subsonic (ram), the train no longer fits (unstart).
#[test]
fn the_regime_boundaries_at_mach_5() {
    for (label, phi1, expected) in [
        ("phi1 0.33 trim", 0.33, ["0.331", "0.420", "0.561"]),
        ("phi1 0.56 trim", 0.56, ["0.333", "0.423", "0.564"]),
    ] {
        let t = trimmed(5.0, 22_000.0, TrimKind::FixedFuel, phi1);
        let train = threshold(&t, 0.2, 0.5, |r| r.duct.stations.thermal_throat_m.is_some());
        let ram = threshold(&t, 0.36, 0.55, |r| r.propulsion.mode != Mode::Scram);
        let unstart = threshold(&t, 0.5, 0.7, |r| r.propulsion.mode == Mode::Unstarted);
        assert_printed(
            &format!("{label}: a shock train from phi1"),
            train,
            3,
            expected[0],
        );
        assert_printed(&format!("{label}: ram from phi1"), ram, 3, expected[1]);
        assert_printed(
            &format!("{label}: unstart at phi1"),
            unstart,
            3,
            expected[2],
        );
    }
}

/// The sensitivity table: how the margin moves with alpha and flight Mach at the trimmed
/// states, fuel held, from `aeroprop engine --sensitivities` (the governing part, never
/// differenced across the unstart boundary), and the air flow's central difference.
#[test]
fn the_margin_sensitivities() {
    let engine = Scramjet::default();
    let cases = [
        (
            "Mach 5, phi1 0.45 (separated ram)",
            5.0,
            22_000.0,
            0.45,
            ["-0.04", "0.75", "3.1"],
            ["0.685", "0.539"],
        ),
        (
            "Mach 5, phi1 0.56 (critical)",
            5.0,
            22_000.0,
            0.56,
            ["-0.13", "3.21", "3.1"],
            ["0.038", "0.192"],
        ),
        (
            "Mach 6, phi1 0.70 (separated scram)",
            6.0,
            24_000.0,
            0.70,
            ["-0.03", "0.46", "1.7"],
            ["0.786", "0.685"],
        ),
    ];
    for (label, mach, alt, phi1, expected, parts) in cases {
        let t = trimmed(mach, alt, TrimKind::FixedFuel, phi1);
        let query = query_at(&t, phi1);
        let sensitivities = api::engine_sensitivities(&query).unwrap();
        // docs/engine.md, "The safety margin": the length and pressure parts there.
        let train = api::engine_report(&query).unwrap().shock_train;
        let shown = [train.margin_length, train.margin_pressure].map(|m| format!("{m:.3}"));
        assert_eq!(shown, parts, "{label}: margin parts");
        if label.contains("critical") {
            // The parts' slopes against phi1 (about -10 and -4 per unit).
            let d = sensitivities["phi1"];
            let slopes = [d.d_margin_length, d.d_margin_pressure].map(|v| format!("{v:.0}"));
            assert_eq!(slopes, ["-10", "-4"], "{label}: d margin parts / d phi1");
        }
        let fuel = Fuel { phi1, phi2: 0.0 };
        let mdot = |da: f64| {
            evaluate(&engine, &flight_at(&t, da, 0.0), fuel)
                .started
                .mdot_air_kg_s_per_m
                .unwrap()
        };
        let air = (mdot(0.1) - mdot(-0.1)) / 0.2 / mdot(0.0) * 100.0;
        assert_printed(
            &format!("{label}: d margin/d alpha per deg"),
            sensitivities["alpha_deg"].d_margin,
            2,
            expected[0],
        );
        assert_printed(
            &format!("{label}: d margin/d Mach"),
            sensitivities["mach"].d_margin,
            2,
            expected[1],
        );
        assert_printed(
            &format!("{label}: d mdot/d alpha, % per deg"),
            air,
            1,
            expected[2],
        );
    }
}

/// The engine query at a trimmed state (its Mach, altitude and alpha) and phi1.
fn query_at(t: &Trim, phi1: f64) -> api::EngineQuery {
    let vehicle = Vehicle::default();
    let f = vehicle
        .flight_condition(&t.state, t.state.alpha_rad)
        .unwrap();
    serde_json::from_value(serde_json::json!({
        "mach": f.mach, "altitude_m": t.state.altitude_m,
        "alpha_deg": t.state.alpha_rad.to_degrees(), "phi1": phi1}))
    .unwrap()
}

/// d margin / d Mach at the critical trim from the sensitivities against a forward difference
/// of the unclipped margin with a step ten times smaller (on the started side: the margin
/// rises with Mach), within 1 %; the thrust's likewise.
#[test]
fn the_mach_sensitivity_at_the_critical_point_is_the_local_slope() {
    let t = trimmed(5.0, 22_000.0, TrimKind::FixedFuel, 0.56);
    let query = query_at(&t, 0.56);
    let s = api::engine_sensitivities(&query).unwrap()["mach"];
    let at = |dm: f64| {
        let r = api::engine_report(&api::EngineQuery {
            mach: query.mach + dm,
            ..query.clone()
        })
        .unwrap();
        (r.shock_train.margin_unclipped, r.thrust_N_per_m)
    };
    let h = 1e-3;
    let ((m0, t0), (m1, t1)) = (at(0.0), at(h));
    // Mach 5 is a node of the inlet table: the slope below it differs (docs/engine.md).
    let backward = (m0 - at(-h).0) / h;
    assert_eq!(format!("{backward:.2}"), "3.56", "{backward}");
    let (dm, dt) = ((m1 - m0) / h, (t1 - t0) / h);
    println!(
        "d margin/d Mach {:.4} (forward {dm:.4}), d thrust {:.1} ({dt:.1})",
        s.d_margin, s.d_thrust_N_per_m
    );
    assert!(
        (s.d_margin - dm).abs() < 0.01 * dm.abs(),
        "{} {dm}",
        s.d_margin
    );
    assert!(
        (s.d_thrust_N_per_m - dt).abs() < 0.01 * dt.abs(),
        "{} {dt}",
        s.d_thrust_N_per_m
    );
}

/// At the critical point the margin falls as alpha rises, and a nose-up excursion of a few
/// tenths of a degree unstarts the engine; no nose-down excursion up to 4 deg does. A
/// characterisation of this model (the paper's critical case unstarts on a nose-down
/// elevator disturbance, in a model whose margin we do not have).
#[test]
fn the_critical_point_unstarts_nose_up() {
    let engine = Scramjet::default();
    let critical = trimmed(5.0, 22_000.0, TrimKind::FixedFuel, 0.56);
    let fuel = Fuel {
        phi1: 0.56,
        phi2: 0.0,
    };
    let unstarted = |d: f64| {
        evaluate(&engine, &flight_at(&critical, d, 0.0), fuel)
            .propulsion
            .mode
            == Mode::Unstarted
    };
    let up = (1..400).map(|i| 0.01 * i as f64).find(|&d| unstarted(d));
    let down = (1..400).map(|i| -0.01 * i as f64).find(|&d| unstarted(d));
    assert_printed(
        "critical: unstarts with alpha up by, deg",
        up.unwrap(),
        2,
        "0.28",
    );
    assert_eq!(down, None, "no nose-down excursion up to 4 deg unstarts it");
}

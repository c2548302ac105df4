//! The command-line forms other tools rely on: field names and exit codes (extend, never rename).

mod common;

use common::run_text as run;
use serde_json::Value;

/// `engine` at Mach 5 and 22 km with this alpha and phi1, then `extra`.
fn engine_args<'a>(alpha_deg: &'a str, phi1: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "engine",
        "--mach",
        "5",
        "--altitude-m",
        "22000",
        "--alpha-deg",
        alpha_deg,
        "--phi1",
        phi1,
    ];
    args.extend_from_slice(extra);
    args
}

#[test]
fn engine_prints_the_documented_fields() {
    let (ok, out, err) = run(&engine_args("2.2", "0.56", &[]), "");
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    for key in [
        "thrust_N_per_m",
        "thrust_moment_Nm_per_m",
        "mdot_air_kg_s_per_m",
        "margin",
    ] {
        assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key}");
    }
    assert_eq!(v["mode"], "ram");
    assert!(v["inlet"]["m2"].is_number() && v["inlet"]["sigma"].is_number());
    assert_eq!(v["inlet"]["in_table"], true);
    let n = v["profile"]["x_m"].as_array().unwrap().len();
    assert!(n > 20);
    for key in ["p_Pa", "mach", "T_K", "Tt_K"] {
        assert_eq!(v["profile"][key].as_array().unwrap().len(), n, "{key}");
    }
    let (t, m) = (
        v["thrust_N_per_m"].as_f64().unwrap(),
        v["thrust_moment_Nm_per_m"].as_f64().unwrap(),
    );
    assert!((m / t - 2.5481).abs() < 1e-9, "moment = z_T T");
}

#[test]
fn duct_reads_stdin_and_reports_choking() {
    let problem = r#"{"gamma": 1.4, "inflow": {"mach": 2.5, "p_Pa": 5e4, "T_K": 600},
        "x_m": [0, 0.5, 1.0], "area_m2": [0.1, 0.1, 0.1], "Tt_K": [1350, 1700, 2100]}"#;
    let (ok, out, err) = run(&["duct"], problem);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["choked"], true);
    for key in ["x_m", "mach", "p_Pa", "T_K", "pt_Pa"] {
        assert!(v[key].is_array(), "{key}");
    }
}

#[test]
fn bad_input_goes_to_stderr_with_a_failing_exit() {
    let (ok, out, err) = run(&engine_args("2", "-1", &[]), "");
    assert!(!ok && out.is_empty() && err.contains("phi1"));
    let (ok, _, err) = run(&["duct"], r#"{"gamma": 1.4}"#);
    assert!(!ok && err.contains("duct input"));
    let (ok, _, err) = run(&engine_args("2", "0.3", &["--phi3", "1"]), "");
    assert!(!ok && err.contains("phi3"));
}

/// The reported reproducers answered NaN arrays (null in JSON) with exit 0; now each input has a
/// range and the error names the field, the value and the range.
#[test]
fn duct_refuses_inputs_outside_their_ranges_naming_the_field() {
    let base: Value = serde_json::from_str(
        r#"{"gamma":1.4,"inflow":{"mach":2,"p_Pa":50000,"T_K":600},"x_m":[0,1],"area_m2":[0.1,0.2]}"#,
    )
    .unwrap();
    let (ok, out, err) = run(&["duct"], &base.to_string());
    assert!(ok, "{err}");
    assert!(!out.contains("null"), "{out}");
    let with = |key: &str, value: Value| {
        let mut problem = base.clone();
        problem[key] = value;
        problem.to_string()
    };
    for (problem, needles) in [
        (
            with("area_m2", serde_json::json!([1e-300, 1e300])),
            ["invalid area_m2[0]", "1e-300", "[1e-6, 10000] m^2"],
        ),
        (
            with("x_m", serde_json::json!([-1e308, 1e308])),
            ["invalid x_m[0]", "-1e308", "[-1000, 1000] m"],
        ),
        (
            with("Tt_K", serde_json::json!([1080, 1e-300])),
            ["invalid Tt_K[1]", "1e-300", "[200, 1e6] K"],
        ),
        (
            with("hydraulic_diameter_m", serde_json::json!([0.2, 1e9])),
            ["invalid hydraulic_diameter_m[1]", "1e9", "[1e-6, 1000] m"],
        ),
        (
            with("x_m", serde_json::json!([0, 1e-9])),
            ["invalid x_m[1]", "at least 1e-6 m", "x_m[0] = 0"],
        ),
        (
            with("x_m", serde_json::json!((0..10_002).collect::<Vec<u32>>())),
            ["invalid x_m", "10002 stations", "2 to 10001"],
        ),
    ] {
        let (ok, out, err) = run(&["duct"], &problem);
        assert!(!ok && out.is_empty(), "{problem}");
        assert!(!err.contains("panicked"), "{err}");
        for needle in needles {
            assert!(err.contains(needle), "{err:?} lacks {needle:?}");
        }
    }
    // A flow cooled until its static temperature leaves the march's range: an error that says
    // where, not a Mach number computed with the temperature held at 200 K.
    let (ok, out, err) = run(&["duct"], &with("Tt_K", serde_json::json!([1080, 300])));
    assert!(!ok && out.is_empty());
    assert!(
        err.contains("static temperature") && err.contains("[200, 6000]"),
        "{err}"
    );
}

/// `--was-unstarted true|false` takes a value (the restart hysteresis): at a point whose
/// margin is started but below the restart margin (Mach 5, 22 km, alpha 2.44 deg, phi1 0.56:
/// margin about 0.09 < 0.3), an engine that was unstarted stays so.
#[test]
fn was_unstarted_takes_true_or_false() {
    let mode = |value: &str| {
        let (ok, out, err) = run(
            &engine_args("2.44", "0.56", &["--was-unstarted", value]),
            "",
        );
        assert!(ok, "{value}: {err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        (
            v["mode"].as_str().unwrap().to_string(),
            v["margin"].as_f64().unwrap(),
        )
    };
    let (started, margin) = mode("false");
    assert_ne!(started, "unstarted");
    assert!(margin > 0.0 && margin < 0.3, "{margin}");
    assert_eq!(mode("true").0, "unstarted");
    let (ok, _, err) = run(
        &engine_args("2.44", "0.56", &["--was-unstarted", "maybe"]),
        "",
    );
    assert!(!ok && err.contains("maybe"), "{err}");
}

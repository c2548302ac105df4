//! Bad scenario input: every refusal names the field to change and its range, and
//! what validates also trims and designs (so a share link that passes the check runs).

use aeroprop::error::Error;
use aeroprop::sim::{presets, Scenario, Simulation};
use serde_json::{json, Value};

/// A preset as one-line JSON (a share link's form), modified.
fn preset_json(name: &str, edit: impl FnOnce(&mut Value)) -> String {
    let mut value: Value = serde_json::from_str(&presets::preset(name).unwrap().to_json()).unwrap();
    edit(&mut value);
    serde_json::to_string(&value).unwrap()
}

/// The field and reason of the refusal of `text`.
fn refusal(text: &str) -> (String, String) {
    match Simulation::check(text) {
        Err(e @ (Error::InvalidInput { .. } | Error::AtField { .. })) => {
            (e.field().unwrap().to_string(), e.reason())
        }
        Err(other) => panic!("refused without naming a field: {other}"),
        Ok(_) => panic!("accepted: {text}"),
    }
}

#[test]
fn malformed_numbers_name_their_field_in_a_one_line_link() {
    let text = preset_json("fuel-step", |_| {});
    let cases = [
        (
            "\"duration_s\":30.0",
            "\"duration_s\":NaN",
            "duration_s",
            "expected value",
        ),
        (
            "\"duration_s\":30.0",
            "\"duration_s\":1e309",
            "duration_s",
            "out of range",
        ),
        ("\"dt_s\":0.01", "\"dt_s\":\"x\"", "dt_s", "invalid type"),
        (
            "\"mach\":6.0",
            "\"mach\":Infinity",
            "initial.mach",
            "expected value",
        ),
        // A syntax error after a value: the member whose key comes last before it.
        (
            "\"r\":1.0",
            "\"r\":0x10",
            "controller.r",
            "expected `,` or `}`",
        ),
        (
            "\"coupling\":\"both\"",
            "\"coupling\":0x10",
            "coupling",
            "expected `,` or `}`",
        ),
    ];
    for (from, to, field, reason) in cases {
        assert!(text.contains(from), "{from}");
        let (f, r) = refusal(&text.replacen(from, to, 1));
        assert_eq!(f, field, "{to}");
        assert!(r.contains(reason), "{to}: {r}");
    }
}

#[test]
fn shapes_serde_would_otherwise_accept_are_refused() {
    let hold = preset_json("fuel-step", |s| {
        s["altitude_command"] = json!({"kind": "hold", "anything": 1});
    });
    let (field, reason) = refusal(&hold);
    assert_eq!(field, "altitude_command");
    assert!(reason.contains("unknown field `anything`"), "{reason}");

    let sequence = preset_json("fuel-step", |s| s["initial"] = json!([5, 22000]));
    assert_eq!(refusal(&sequence).0, "initial");
    let step = preset_json("fuel-step", |s| s["fuel_steps"] = json!([[15, 1, 0.25]]));
    assert_eq!(refusal(&step).0, "fuel_steps[0]");
    let scalar = preset_json("fuel-step", |s| s["duration_s"] = json!([30]));
    assert_eq!(refusal(&scalar).0, "duration_s");
    // The arrays the format has are still arrays.
    let fine = preset_json("fuel-step", |s| {
        s["engine_params"]["mixing_lengths_m"] = json!([0.5, 0.7])
    });
    assert!(Simulation::check(&fine).is_ok());
}

#[test]
fn the_work_budget_refuses_the_issues_slow_scenario_and_admits_the_largest_default_run() {
    // This scenario took 91 s natively before the work budget existed.
    let slow = preset_json("fuel-step", |s| {
        s["duration_s"] = json!(20.0);
        s["dt_s"] = json!(1e-4);
        s["sample_s"] = json!(1e-4);
        s["engine_params"]["combustor_cells"] = json!(400);
    });
    let (field, reason) = refusal(&slow);
    assert_eq!(field, "dt_s");
    assert!(
        reason.contains("200000 steps x 2 model(s) x 400 combustor cells = 1.600e8"),
        "{reason}"
    );
    assert!(reason.contains("engine_params.combustor_cells"), "{reason}");
    // One model halves the work: still above.
    let one = preset_json("fuel-step", |s| {
        s["duration_s"] = json!(20.0);
        s["dt_s"] = json!(1e-4);
        s["sample_s"] = json!(1e-4);
        s["fuel_steps"] = json!([]);
        s["engine_params"]["combustor_cells"] = json!(60);
        s["coupling"] = json!("coupled");
    });
    if let Err(e) = Scenario::from_json(&one) {
        panic!("200000 x 1 x 60 = 1.2e7 is within: {e}");
    }
    let largest = preset_json("fuel-step", |s| {
        s["duration_s"] = json!(600.0);
        s["dt_s"] = json!(0.003);
        s["sample_s"] = json!(0.003);
    });
    let scenario = Scenario::from_json(&largest).expect("at the budget");
    assert_eq!(scenario.work(), aeroprop::sim::scenario::MAX_WORK);
}

#[test]
fn engine_parameters_have_physical_ranges() {
    for (key, value, range) in [
        ("stoichiometric_fuel_air_ratio", json!(1e200), "[0.02, 0.1]"),
        ("gamma", json!(3.0), "[1.1, 1.67]"),
        (
            "fuel_lower_heating_value_j_kg",
            json!(1.0),
            "[1e7, 1.3e8] J/kg",
        ),
        ("isolator_height_m", json!(0.0), "[0.03, 0.6] m"),
        ("combustor_cells", json!(2000), "[4, 400]"),
    ] {
        let text = preset_json("fuel-step", |s| s["engine_params"][key] = value.clone());
        let (field, reason) = refusal(&text);
        assert_eq!(field, format!("engine_params.{key}"));
        assert!(reason.contains(range), "{key}: {reason}");
    }
    let thick = preset_json("fuel-step", |s| {
        s["engine_params"]["momentum_thickness_m"] = json!(0.02);
        s["engine_params"]["isolator_height_m"] = json!(0.03);
    });
    assert_eq!(refusal(&thick).0, "engine_params.momentum_thickness_m");
}

#[test]
fn controller_weights_have_ranges() {
    let huge = preset_json("fuel-step", |s| s["controller"]["q_diag"][2] = json!(1e308));
    let (field, reason) = refusal(&huge);
    assert_eq!(field, "controller.q_diag[2]");
    assert!(reason.contains("[0, 1e8]"), "{reason}");
    let zero_r = preset_json("fuel-step", |s| s["controller"]["r"] = json!(0.0));
    assert_eq!(
        refusal(&zero_r),
        (
            "controller.r".into(),
            "0 is outside the allowed range [1e-8, 1e10]".into()
        )
    );
    // No weight on any state: the design's own reason, at the controller.
    let none = preset_json("fuel-step", |s| {
        s["controller"]["q_diag"] = json!([0, 0, 0, 0, 0, 0])
    });
    let (field, reason) = refusal(&none);
    assert_eq!(field, "controller");
    assert!(reason.contains("not detectable"), "{reason}");
}

#[test]
fn what_validates_runs_or_is_refused_at_the_field_to_change() {
    // Below the range: refused by validation with it.
    let ground = preset_json("fuel-step", |s| s["initial"]["altitude_m"] = json!(0.0));
    let (field, reason) = refusal(&ground);
    assert_eq!(field, "initial.altitude_m");
    assert!(reason.contains("[5000, 50000]"), "{reason}");

    // At the edge of phi1's range the linearisation takes one-sided differences.
    let no_fuel = preset_json("fuel-step", |s| {
        s["initial"]["trim"] = json!("fixed-fuel");
        s["initial"]["phi1"] = json!(0.0);
        s["fuel_steps"] = json!([]);
    });
    let scenario = Simulation::check(&no_fuel).expect("phi1 = 0 trims");
    let sim = Simulation::new(&scenario).unwrap();
    assert!(sim.trim.vdot_m_s2 < 0.0, "no fuel: the vehicle decelerates");
    assert!(sim.design.controller.gain.iter().all(|k| k.is_finite()));

    // Fixed fuel past the unstart boundary: at initial.phi1, saying why.
    let flooded = preset_json("fuel-step", |s| {
        s["initial"] =
            json!({"mach": 7.0, "altitude_m": 24000.0, "phi1": 2.0, "trim": "fixed-fuel"});
    });
    let (field, reason) = refusal(&flooded);
    assert_eq!(field, "initial.phi1");
    assert!(
        reason.contains("the engine unstarts at this operating point"),
        "{reason}"
    );

    // A full trim's phi1 is a first guess: a bad one is retried from the default.
    let guess = preset_json("fuel-step", |s| {
        s["initial"] = json!({"mach": 7.0, "altitude_m": 24000.0, "phi1": 2.0, "trim": "full"});
    });
    let scenario = Simulation::check(&guess).expect("full trim from a bad first guess");
    let trimmed = Simulation::new(&scenario).unwrap().trim;
    assert!(
        trimmed.fuel.phi1 < 1.0 && trimmed.vdot_m_s2.abs() < 1e-6,
        "{:?}",
        trimmed.fuel
    );

    // Stage 2 alone more than balances the drag: no full trim, and the message says so.
    let second = preset_json("fuel-step", |s| {
        s["initial"]["phi2"] = json!(0.5);
        s["initial"]["trim"] = json!("full");
    });
    let (field, reason) = refusal(&second);
    assert_eq!(field, "initial");
    assert!(
        reason.contains("with phi2 = 0.5 alone the engine's thrust exceeds the drag"),
        "{reason}"
    );
}

/// serde names a missing field only in its message; the refusal names it as a path.
#[test]
fn a_missing_field_is_named_by_its_path() {
    type Edit = fn(&mut Value);
    let cases: [(&str, Edit); 2] = [
        ("initial", |v| {
            v.as_object_mut().unwrap().remove("initial");
        }),
        ("initial.mach", |v| {
            v["initial"].as_object_mut().unwrap().remove("mach");
        }),
    ];
    for (field, edit) in cases {
        let (named, reason) = refusal(&preset_json("fuel-step", edit));
        assert_eq!(named, field, "{reason}");
        assert!(reason.contains("missing field"), "{reason}");
    }
}

/// Weights at the far ends of their ranges (Q = 1e8 I, R = 1e-8) spread the closed loop's time
/// scales over nine decades: the design exists but double precision cannot compute it. The
/// refusal names the controller and says so; it used to call a stable mode of the aircraft
/// uncontrollable ("(A, B) is not stabilisable: the open-loop eigenvalue -1.046e-5").
#[test]
fn extreme_weights_are_refused_as_a_numerical_limit_not_as_an_unstabilisable_plant() {
    let text = preset_json("fuel-step", |v| {
        v["controller"] = json!({"q_diag": vec![1e8; 6], "r": 1e-8});
    });
    let (field, reason) = refusal(&text);
    assert_eq!(field, "controller");
    assert!(
        reason.contains("the stabilising solution should exist")
            && !reason.contains("not stabilisable"),
        "{reason}"
    );
}

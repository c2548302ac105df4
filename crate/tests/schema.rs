//! The scenario schema (`aeroprop::sim::scenario_schema`) and the validator agree, field by
//! field: every preset conforms to the schema (a standard JSON Schema validator, then the
//! schema's own extensions: the Mach range by engine and the bounds that are other fields), every
//! number in the schema has a range, and a value just outside each range the schema declares is
//! refused by `Scenario::validate` with that very field named.

use aeroprop::sim::protection::EngineProtection;
use aeroprop::sim::{presets, scenario_schema, Scenario};
use aeroprop::Error;
use serde_json::{json, Value};

fn schema() -> Value {
    scenario_schema()
}

fn preset_json(name: &str) -> Value {
    let scenario = presets::preset(name).expect("a preset");
    serde_json::from_str(&scenario.to_json()).expect("a preset's JSON")
}

/// The field a refusal names, or None when the scenario is accepted.
fn refusal(value: &Value) -> Option<(String, String)> {
    match Scenario::from_json(&value.to_string()) {
        Ok(_) => None,
        Err(Error::InvalidInput { field, reason }) => Some((field, reason)),
        Err(other) => Some(("<not a field>".into(), other.to_string())),
    }
}

#[test]
fn the_schema_is_a_valid_draft_2020_12_schema_and_every_preset_conforms() {
    let schema = schema();
    let validator = jsonschema::draft202012::new(&schema).expect("a valid schema");
    for name in presets::NAMES {
        let scenario = preset_json(name);
        let problems: Vec<String> = validator
            .iter_errors(&scenario)
            .map(|e| e.to_string())
            .collect();
        assert!(problems.is_empty(), "{name}: {problems:?}");
        check_extensions(&schema, &scenario, &scenario, name);
    }
}

#[test]
fn the_standard_validator_refuses_what_the_ranges_refuse() {
    let validator = jsonschema::draft202012::new(&schema()).expect("a valid schema");
    let mut scenario = preset_json("fuel-step");
    scenario["duration_s"] = json!(601.0);
    assert!(!validator.is_valid(&scenario));
    let mut scenario = preset_json("fuel-step");
    scenario["engine"] = json!("two-d");
    assert!(!validator.is_valid(&scenario));
    let mut scenario = preset_json("fuel-step");
    scenario["fuel_steps"][0]["stage"] = json!(3);
    assert!(!validator.is_valid(&scenario));
}

/// The extensions a standard validator does not know: `x-range-by` (the Mach range with the
/// scenario's engine) and `x-minimum-field` / `x-maximum-field` (a sibling's value, else a
/// top-level field's).
fn check_extensions(schema: &Value, value: &Value, root: &Value, at: &str) {
    if let Some(by) = schema.get("x-range-by") {
        let field = by["field"].as_str().expect("a field name");
        let choice = root
            .get(field)
            .and_then(Value::as_str)
            .expect("the preset names its engine");
        let range = &by["ranges"][choice];
        let v = value.as_f64().expect("a number");
        assert!(
            range[0].as_f64().unwrap() <= v && v <= range[1].as_f64().unwrap(),
            "{at} = {v} outside {range} with {choice}"
        );
    }
    match value {
        Value::Object(map) => {
            let properties = properties_of(schema, value);
            for (key, v) in map {
                let Some(child) = properties.iter().find_map(|p| p.get(key)) else {
                    continue;
                };
                for (ext, is_min) in [("x-minimum-field", true), ("x-maximum-field", false)] {
                    let Some(other) = child.get(ext).and_then(Value::as_str) else {
                        continue;
                    };
                    let bound = map
                        .get(other)
                        .or_else(|| root.get(other))
                        .and_then(Value::as_f64)
                        .unwrap_or_else(|| panic!("{at}.{key}: {other} resolves"));
                    let x = v.as_f64().expect("a number");
                    assert!(
                        if is_min { x >= bound } else { x <= bound },
                        "{at}.{key} = {x} against {other} = {bound}"
                    );
                }
                check_extensions(child, v, root, &format!("{at}.{key}"));
            }
        }
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let item_schema = schema
                    .get("prefixItems")
                    .and_then(|p| p.get(i))
                    .or_else(|| schema.get("items").filter(|s| s.is_object()));
                if let Some(s) = item_schema {
                    check_extensions(s, item, root, &format!("{at}[{i}]"));
                }
            }
        }
        _ => {}
    }
}

/// The `properties` of a schema node, and of its `oneOf` branch that matches `value`'s `kind`.
fn properties_of<'a>(schema: &'a Value, value: &Value) -> Vec<&'a Value> {
    let mut found: Vec<&Value> = schema.get("properties").into_iter().collect();
    if let Some(Value::Array(branches)) = schema.get("oneOf") {
        for branch in branches {
            let kind = branch.pointer("/properties/kind/const");
            if kind.is_some() && kind == value.get("kind") {
                found.extend(branch.get("properties"));
            }
        }
    }
    found
}

/// Every number the schema describes, as (path with `[]` for list elements, node); for the
/// altitude command, with the kind whose branch it is in.
fn numbers(schema: &Value, path: &str, kind: Option<&str>, out: &mut Vec<Leaf>) {
    let kind_here = schema
        .pointer("/properties/kind/const")
        .and_then(Value::as_str)
        .or(kind);
    match schema.get("type").and_then(Value::as_str) {
        Some("number") | Some("integer") => out.push(Leaf {
            path: path.to_string(),
            kind: kind_here.map(str::to_string),
            node: schema.clone(),
        }),
        _ => {}
    }
    if schema.get("type") == Some(&json!(["number", "null"])) {
        out.push(Leaf {
            path: path.to_string(),
            kind: kind_here.map(str::to_string),
            node: schema.clone(),
        });
    }
    if let Some(Value::Object(properties)) = schema.get("properties") {
        for (key, child) in properties {
            let p = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            numbers(child, &p, kind_here, out);
        }
    }
    if let Some(Value::Array(branches)) = schema.get("oneOf") {
        for branch in branches {
            numbers(branch, path, kind, out);
        }
    }
    if let Some(Value::Array(items)) = schema.get("prefixItems") {
        for (i, item) in items.iter().enumerate() {
            numbers(item, &format!("{path}[{i}]"), kind_here, out);
        }
    }
    if let Some(item @ Value::Object(_)) = schema.get("items") {
        numbers(item, &format!("{path}[]"), kind_here, out);
    }
}

struct Leaf {
    path: String,
    kind: Option<String>,
    node: Value,
}

fn leaves() -> Vec<Leaf> {
    let mut out = Vec::new();
    numbers(&schema(), "", None, &mut out);
    out
}

#[test]
fn every_number_in_the_schema_has_a_range_a_description_and_a_title() {
    let leaves = leaves();
    assert!(leaves.len() > 40, "{} numbers", leaves.len());
    for leaf in &leaves {
        if leaf.path == "version" {
            assert_eq!(leaf.node["const"], json!(1));
            continue;
        }
        for key in ["minimum", "maximum"] {
            assert!(leaf.node.get(key).is_some(), "{} has no {key}", leaf.path);
        }
        // An engine parameter's array element is titled by its array.
        if !leaf.path.ends_with("[]") {
            assert!(
                leaf.node.get("title").is_some(),
                "{} has no title",
                leaf.path
            );
        }
        let is_element = leaf.path.ends_with(']') || leaf.path.contains("[]");
        if !is_element || leaf.path.starts_with("controller") {
            assert!(
                leaf.node.get("description").is_some(),
                "{} has no description",
                leaf.path
            );
        }
        let (min, max) = (
            leaf.node["minimum"].as_f64().unwrap(),
            leaf.node["maximum"].as_f64().unwrap(),
        );
        assert!(
            min.is_finite() && max.is_finite() && min < max,
            "{}",
            leaf.path
        );
    }
}

/// A scenario in which `leaf` exists: the fuel-step preset, with an elevator disturbance, the
/// engine protection at its defaults, a one-point fuel schedule and the altitude command of the leaf's kind.
fn base_for(leaf: &Leaf) -> Value {
    let mut scenario = preset_json("fuel-step");
    scenario["elevator_disturbances"] =
        json!([{ "start_s": 5.0, "end_s": 10.0, "delta_deg": 0.2 }]);
    scenario["engine_protection"] = serde_json::to_value(EngineProtection::default()).unwrap();
    scenario["fuel_schedule"] = json!({ "mach": [6.0], "phi1": [0.33], "phi2": [0.0] });
    scenario["controller"]["schedule"] = json!({ "mach": [6.0] });
    scenario["altitude_command"] = match leaf.kind.as_deref() {
        Some("step") => json!({ "kind": "step", "t_s": 5.0, "delta_m": 100.0 }),
        Some("ramp") => json!({ "kind": "ramp", "start_s": 5.0, "end_s": 10.0, "rate_m_s": 10.0 }),
        Some("constant-q-climb") => json!({
            "kind": "constant-q-climb", "start_s": 0.0, "end_s": 10.0, "acceleration_m_s2": 1.0
        }),
        _ => json!({ "kind": "hold" }),
    };
    assert_eq!(refusal(&scenario), None, "the base scenario is valid");
    scenario
}

/// `a.b[].c` with the first element of each list: (JSON pointer, the field a refusal names).
fn concrete(path: &str) -> (String, String) {
    let field = path.replace("[]", "[0]");
    let pointer = format!(
        "/{}",
        field
            .replace("[", ".")
            .replace("]", "")
            .split('.')
            .collect::<Vec<_>>()
            .join("/")
    );
    (pointer, field)
}

/// Just outside a bound: the next whole number for integers, else a relative step (absolute
/// at 0).
fn outside(bound: f64, below: bool, integer: bool) -> f64 {
    let step = if integer {
        1.0
    } else {
        (bound.abs() * 1e-6).max(1e-9)
    };
    if below {
        bound - step
    } else {
        bound + step
    }
}

#[test]
fn a_value_just_outside_each_declared_range_is_refused_with_its_field_named() {
    let mut checked = 0;
    for leaf in leaves() {
        if leaf.path == "version" {
            continue;
        }
        let integer = leaf.node["type"] == json!("integer");
        let mut cases: Vec<(String, Value, f64)> = Vec::new();
        let base = base_for(&leaf);
        if let Some(by) = leaf.node.get("x-range-by") {
            // The Mach range with each engine.
            for (engine, range) in by["ranges"].as_object().unwrap() {
                let mut with_engine = base.clone();
                with_engine["engine"] = json!(engine);
                for (i, below) in [(0, true), (1, false)] {
                    let v = outside(range[i].as_f64().unwrap(), below, integer);
                    cases.push((format!("with {engine}"), with_engine.clone(), v));
                }
            }
        } else {
            for (key, below) in [("minimum", true), ("maximum", false)] {
                let v = outside(leaf.node[key].as_f64().unwrap(), below, integer);
                cases.push((key.to_string(), base.clone(), v));
            }
        }
        // A bound that is another field: just past that field's value in the base scenario.
        let (pointer, field) = concrete(&leaf.path);
        for (ext, below) in [("x-minimum-field", true), ("x-maximum-field", false)] {
            let Some(other) = leaf.node.get(ext).and_then(Value::as_str) else {
                continue;
            };
            // The object holding the field (an array's element: the object holding the array).
            let (mut parent, last) = pointer.rsplit_once('/').unwrap();
            if last.parse::<usize>().is_ok() {
                parent = parent.rsplit_once('/').unwrap().0;
            }
            let bound = base
                .pointer(&format!("{parent}/{other}"))
                .or_else(|| base.get(other))
                .and_then(Value::as_f64)
                .unwrap_or_else(|| panic!("{field}: {other} resolves"));
            cases.push((
                format!("{ext} {other}"),
                base.clone(),
                outside(bound, below, integer),
            ));
        }
        for (what, mut scenario, v) in cases {
            *scenario
                .pointer_mut(&pointer)
                .unwrap_or_else(|| panic!("{pointer} in the base scenario")) =
                if integer { json!(v as i64) } else { json!(v) };
            let refused = refusal(&scenario);
            assert!(
                matches!(&refused, Some((f, _)) if *f == field),
                "{field} = {v} ({what}): {refused:?}"
            );
            checked += 1;
        }
    }
    assert!(checked > 80, "{checked} cases");
}

#[test]
fn the_refusals_keep_their_wording() {
    // (the keys to the value set in the fuel-step preset, the value, the field, the reason)
    let cases: [(&[&str], Value, &str, &str); 4] = [
        (
            &["controller", "r"],
            json!(0.0),
            "controller.r",
            "0 is outside the allowed range [1e-8, 1e10]",
        ),
        (
            &["engine_params"],
            json!({ "gamma": 3.0 }),
            "engine_params.gamma",
            "3 is outside the allowed range [1.1, 1.67]",
        ),
        (
            &["engine_params"],
            json!({ "combustor_cells": 401 }),
            "engine_params.combustor_cells",
            "401 is outside the allowed range [4, 400]",
        ),
        (
            &["duration_s"],
            json!(20.0),
            "fuel_steps[1].t_s",
            "25 is outside the allowed range [0, 20] s",
        ),
    ];
    for (keys, value, field, reason) in cases {
        let mut scenario = preset_json("fuel-step");
        let slot = keys.iter().fold(&mut scenario, |v, k| &mut v[*k]);
        *slot = value;
        assert_eq!(
            refusal(&scenario),
            Some((field.into(), reason.into())),
            "{keys:?}"
        );
    }
}

#[test]
fn choices_and_defaults_are_those_serde_reads() {
    let schema = schema();
    let names = |pointer: &str| -> Vec<String> {
        schema.pointer(pointer).unwrap()["oneOf"]
            .as_array()
            .unwrap()
            .iter()
            .map(|b| b["const"].as_str().unwrap().to_string())
            .collect()
    };
    for (pointer, field) in [
        ("/properties/engine", "/engine"),
        ("/properties/coupling", "/coupling"),
        ("/properties/atmosphere", "/atmosphere"),
        ("/properties/initial/properties/trim", "/initial/trim"),
        (
            "/properties/engine_params/properties/gas_model",
            "/engine_params/gas_model",
        ),
    ] {
        for choice in names(pointer) {
            let mut scenario = preset_json("fuel-step");
            *scenario.pointer_mut(field).unwrap() = json!(choice);
            // Accepted by serde (a range may still depend on the choice, as the Mach's does).
            assert!(
                !matches!(refusal(&scenario), Some((f, _)) if f == field[1..].replace('/', ".")),
                "{field} = {choice}"
            );
        }
        let default = &schema.pointer(pointer).unwrap()["default"];
        assert!(names(pointer).contains(&default.as_str().unwrap().to_string()));
    }
    // The defaults the schema states are the ones a scenario without the field gets.
    let minimal = json!({ "version": 1, "initial": { "mach": 5.0, "altitude_m": 25000.0 } });
    let filled: Value =
        serde_json::from_str(&Scenario::from_json(&minimal.to_string()).unwrap().to_json())
            .unwrap();
    let properties = schema["properties"].as_object().unwrap();
    for (key, node) in properties {
        if let Some(default) = node.get("default") {
            assert_eq!(&filled[key], default, "{key}");
        }
    }
    assert_eq!(
        filled["initial"]["phi1"],
        schema
            .pointer("/properties/initial/properties/phi1/default")
            .cloned()
            .unwrap()
    );
}

#[test]
fn aeroprop_schema_prints_the_schema() {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_aeroprop"))
        .arg("schema")
        .output()
        .expect("aeroprop runs");
    assert!(output.status.success());
    let printed: Value = serde_json::from_slice(&output.stdout).expect("JSON");
    assert_eq!(printed, schema());
    let refused = std::process::Command::new(env!("CARGO_BIN_EXE_aeroprop"))
        .args(["schema", "--x", "1"])
        .output()
        .expect("aeroprop runs");
    assert!(!refused.status.success());
}

/// The page's schema is the committed docs/scenario.schema.json (the wasm module carries the
/// text, not the generator): it must be what the declarations generate now.
#[test]
fn the_committed_schema_is_current() {
    let committed: serde_json::Value =
        serde_json::from_str(aeroprop::sim::SCENARIO_SCHEMA_JSON).expect("the file is JSON");
    assert!(
        committed == aeroprop::sim::scenario_schema(),
        "docs/scenario.schema.json is stale: run `aeroprop schema > docs/scenario.schema.json`"
    );
}

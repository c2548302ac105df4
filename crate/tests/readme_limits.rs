//! The limits and defaults the docs print in tables are the code's: docs/scenarios.md's field
//! table (each default and range against a parsed scenario and `Scenario::range_at`) and its
//! per-run budget, docs/cli.md's limits of the requests (against the constants the checks of
//! engine::duct, engine::operability, the atmosphere and the LQR problem use) and
//! docs/ensembles.md's limits. Every row is read and every number in the checked columns is
//! compared at the precision printed, so the wording around them is free. The checks
//! themselves are exercised at and past each limit in engine_cli.rs, operability.rs,
//! riccati.rs, schema.rs and ensemble.rs.

use aeroprop::engine::operability::{AXIS_COUNT, MACH_RANGE, MAX_CELLS, PHI_RANGE};
use aeroprop::engine::single_duct::{
    AREA_RANGE_M2, CF_RANGE, INFLOW_MACH_RANGE, MAX_NODES, MIN_CELL_M, TT_RANGE_K, X_RANGE_M,
};
use aeroprop::physics::atmosphere::MAX_ALTITUDE_M;
use aeroprop::physics::thermo::{T_MAX_K, T_MIN_K};
use aeroprop::vehicle::ALPHA_ENVELOPE_DEG;

use aeroprop::control::riccati::{MAX_DIMENSION, MAX_ENTRY, MIN_R_DIAGONAL};
use aeroprop::engine::single_duct::HYDRAULIC_DIAMETER_RANGE_M;
use aeroprop::ensemble::spec::{MAX_RUNS, MAX_SEED, MAX_SWEEP_STEPS, MIN_MASS_IN_RANGE};
use aeroprop::ensemble::MAX_ENSEMBLE_WORK;
use aeroprop::sim::scenario::{MAX_SCHEDULE_ENTRIES, MAX_STEPS, MAX_WORK};
use aeroprop::sim::Scenario;
use serde_json::{json, Value};

#[path = "common/doc_tables.rs"]
mod doc_tables;
use doc_tables::{assert_number, code_spans, has_digit, leading_number, table};

const SCENARIOS: &str = include_str!("../../docs/scenarios.md");
const CLI: &str = include_str!("../../docs/cli.md");
const ENSEMBLES: &str = include_str!("../../docs/ensembles.md");

/// One end of a printed range: a number (its text, for the precision) or a field's name.
#[derive(Debug, Clone, PartialEq)]
enum End {
    Number(String),
    Field(String),
}

/// A printed range: `A to B`, `at most B`, `at least A` or a single `A`, a unit after the
/// number, and words after a comma that hold no number.
#[derive(Debug)]
struct Printed {
    low: Option<End>,
    high: Option<End>,
    unit: String,
}

fn end(text: &str) -> (End, String) {
    let t = text.trim();
    if let Some(name) = t.strip_prefix('`') {
        let (name, rest) = name.split_once('`').expect("a closed field name");
        return (End::Field(name.to_string()), rest.trim().to_string());
    }
    let (n, unit) = leading_number(t);
    (End::Number(n), unit)
}

fn printed(cell: &str) -> Printed {
    let (main, words) = cell.split_once(", ").unwrap_or((cell, ""));
    assert!(!has_digit(words), "only words after the range: {cell:?}");
    let main = main.trim().strip_prefix("each ").unwrap_or(main.trim());
    if let Some(rest) = main.strip_prefix("at most ") {
        let (high, unit) = end(rest);
        return Printed {
            low: None,
            high: Some(high),
            unit,
        };
    }
    if let Some(rest) = main.strip_prefix("at least ") {
        let (low, unit) = end(rest);
        return Printed {
            low: Some(low),
            high: None,
            unit,
        };
    }
    if let Some((a, b)) = main.split_once(" to ") {
        let (low, inner) = end(a);
        assert!(inner.is_empty(), "the unit after the range's end: {cell:?}");
        let (high, unit) = end(b);
        return Printed {
            low: Some(low),
            high: Some(high),
            unit,
        };
    }
    let (single, unit) = end(main);
    Printed {
        low: Some(single.clone()),
        high: Some(single),
        unit,
    }
}

/// Asserts a printed end is the number `value` (printed in `unit_scale`s of the code's unit).
fn assert_end(e: &Option<End>, value: f64, unit_scale: f64, what: &str) {
    match e {
        Some(End::Number(n)) => assert_number(n, value / unit_scale, what),
        other => panic!("{what}: expected the number {value}, printed {other:?}"),
    }
}

/// Asserts a request's printed limits: `(low, high)` where given, and the unit.
fn assert_limits(cell: &str, low: Option<f64>, high: Option<f64>, unit: &str, what: &str) {
    let p = printed(cell);
    assert_eq!(p.unit, unit, "{what}: the unit");
    match low {
        Some(v) => assert_end(&p.low, v, 1.0, what),
        None => assert_eq!(p.low, None, "{what}: no lower limit"),
    }
    match high {
        Some(v) => assert_end(&p.high, v, 1.0, what),
        None => assert_eq!(p.high, None, "{what}: no upper limit"),
    }
}

// ---- docs/scenarios.md ----

/// The scenario every row is checked on: required fields only, and one entry in each list
/// (so that an entry's fields have a value and a range).
fn minimal() -> Value {
    json!({
        "version": 1,
        "initial": {"mach": 5, "altitude_m": 22000},
        "fuel_steps": [{"t_s": 1, "stage": 1, "delta_phi": 0.1}],
        "elevator_disturbances": [{"start_s": 1, "end_s": 2, "delta_deg": 1}],
        "engine_protection": {},
        "fuel_schedule": {"mach": [5], "phi1": [0.4], "phi2": [0]},
        "altitude_command": {"kind": "constant-q-climb", "end_s": 10},
        "controller": {"schedule": {"mach": [5]}}
    })
}

/// An altitude command of each kind with its required fields.
fn command(kind: &str) -> Value {
    match kind {
        "step" => json!({"kind": "step", "t_s": 3, "delta_m": 100}),
        "ramp" => json!({"kind": "ramp", "start_s": 2, "end_s": 12, "rate_m_s": 5}),
        "constant-q-climb" => json!({"kind": "constant-q-climb", "end_s": 10}),
        other => panic!("no altitude command kind {other}"),
    }
}

/// `fuel_steps[].t_s` -> `fuel_steps[0].t_s`.
fn concrete(path: &str) -> String {
    path.replace("[]", "[0]")
}

/// The JSON pointer of a concrete path: `fuel_steps[0].t_s` -> `/fuel_steps/0/t_s`.
fn pointer(path: &str) -> String {
    path.replace("[", ".")
        .replace(']', "")
        .split('.')
        .fold(String::new(), |p, s| p + "/" + s)
}

fn parse(v: &Value) -> Result<Scenario, aeroprop::Error> {
    Scenario::from_json(&v.to_string())
}

/// The paths a field cell names: `a.b`, then siblings written by their last part only; and
/// the choices in its parenthesis (an engine, an altitude command's kind).
fn paths_and_qualifier(cell: &str) -> (Vec<String>, Vec<String>) {
    let (names, qualifier) = cell.split_once('(').unwrap_or((cell, ""));
    let spans = code_spans(names);
    let first = spans[0].clone();
    let parent = first.rsplit_once('.').map(|(p, _)| p.to_string());
    let mut paths = vec![first];
    for s in &spans[1..] {
        let parent = parent.as_ref().expect("siblings of a nested field");
        paths.push(format!("{parent}.{s}"));
    }
    (paths, code_spans(qualifier))
}

/// The value a printed bound names: the field beside the path's, or a top-level one.
fn field_value(scenario: &Value, path: &str, name: &str) -> f64 {
    let sibling = path
        .rsplit_once('.')
        .map(|(p, _)| pointer(&format!("{p}.{name}")));
    sibling
        .and_then(|p| scenario.pointer(&p))
        .or_else(|| scenario.pointer(&pointer(name)))
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("{path}: no field {name}"))
}

fn check_field_row(row: &[String]) {
    let (field, default, range) = (&row[0], &row[3], &row[4]);
    let (paths, qualifier) = paths_and_qualifier(field);
    if paths[0].contains('*') {
        assert!(
            !has_digit(default) && !has_digit(range),
            "{field}: a row for every field holds no number"
        );
        return;
    }
    let mut base = minimal();
    for q in &qualifier {
        match q.as_str() {
            "one-d" => base["engine"] = json!(q),
            "parker-fit" => {
                // The protection needs the one-dimensional engine.
                base["engine"] = json!(q);
                base.as_object_mut().unwrap().remove("engine_protection");
            }
            kind => base["altitude_command"] = command(kind),
        }
    }
    let scenario = parse(&base).unwrap_or_else(|e| panic!("{field}: {e}"));
    let value: Value = serde_json::from_str(&scenario.to_json()).unwrap();
    for path in &paths {
        let what = format!("docs/scenarios.md, {path}");
        let at = concrete(path);
        // The default: what the scenario holds when the field is left out.
        let mut without = base.clone();
        let ptr = pointer(&at);
        let (parent, last) = ptr.rsplit_once('/').expect("a pointer");
        if let Some(object) = without.pointer_mut(parent).and_then(Value::as_object_mut) {
            object.remove(last);
        }
        let defaulted = parse(&without);
        if default == "required" {
            assert!(defaulted.is_err(), "{what} is required");
        } else {
            let defaulted: Value = serde_json::from_str(
                &defaulted
                    .unwrap_or_else(|e| panic!("{what} is optional: {e}"))
                    .to_json(),
            )
            .unwrap();
            let holds = defaulted.pointer(&ptr);
            if let Some(list) = default.strip_prefix('[').and_then(|d| d.strip_suffix(']')) {
                let items = holds.and_then(Value::as_array).expect("a list default");
                let printed: Vec<&str> = list.split(", ").collect();
                assert_eq!(printed.len(), items.len(), "{what}: the default's length");
                for (p, v) in printed.iter().zip(items) {
                    assert_number(p, v.as_f64().unwrap(), &what);
                }
            } else if let [choice] = code_spans(default).as_slice() {
                let choice = serde_json::from_str(choice).unwrap_or_else(|_| json!(choice));
                assert_eq!(holds, Some(&choice), "{what}: the default");
            } else if has_digit(default) {
                let v = holds
                    .and_then(Value::as_f64)
                    .unwrap_or_else(|| panic!("{what}: a number"));
                assert_number(default, v, &what);
            }
        }
        // The range.
        if let Some(entries) = range
            .strip_prefix("at most ")
            .and_then(|r| r.strip_suffix(" entries"))
        {
            assert_number(entries, MAX_SCHEDULE_ENTRIES as f64, &what);
            assert!(
                value.pointer(&ptr).is_some_and(Value::is_array),
                "{what} is a list"
            );
            continue;
        }
        if path == "version" {
            let p = printed(range);
            let version = scenario.version as f64;
            assert_end(&p.low, version, 1.0, &what);
            assert_end(&p.high, version, 1.0, &what);
            continue;
        }
        if !has_digit(range) && code_spans(range).is_empty() {
            assert_eq!(
                scenario.range_at(&at),
                None,
                "{what}: no range printed, none declared"
            );
            continue;
        }
        // "each A to B": every element of the list.
        let elements = match value.pointer(&ptr) {
            Some(Value::Array(items)) if range.starts_with("each ") => {
                (0..items.len()).map(|i| format!("{at}[{i}]")).collect()
            }
            _ => vec![at.clone()],
        };
        let p = printed(range);
        for element in elements {
            let (low, high) = scenario
                .range_at(&element)
                .unwrap_or_else(|| panic!("{what}: a declared range at {element}"));
            for (printed_end, v, side) in [(&p.low, low, "low"), (&p.high, high, "high")] {
                match printed_end {
                    Some(End::Number(n)) => assert_number(n, v, &format!("{what}, {side} end")),
                    Some(End::Field(name)) => assert_eq!(
                        v,
                        field_value(&value, &element, name),
                        "{what}: the {side} end is {name}"
                    ),
                    None => panic!("{what}: both ends printed"),
                }
            }
        }
    }
}

#[test]
fn the_scenario_fields_defaults_and_ranges_in_the_docs_are_the_codes() {
    let t = table(SCENARIOS, &["field", "meaning", "unit", "default", "range"]);
    assert!(t.rows.len() > 40, "the field table has its rows");
    for row in &t.rows {
        check_field_row(row);
    }
    // The rows of the lists and of the factors are there.
    for key in [
        "`fuel_steps`",
        "`elevator_disturbances`",
        "`atmosphere_params.density_scale`",
        "`atmosphere_params.temperature_offset_k`",
    ] {
        t.row(&[key]);
    }
}

#[test]
fn the_run_budget_in_the_docs_is_the_codes() {
    let t = table(SCENARIOS, &["per run", "at most"]);
    assert_eq!(t.rows.len(), 2);
    let steps = t.row(&["integration steps, `duration_s / dt_s`"]);
    assert_number(&steps[1], MAX_STEPS, "steps per run");
    let work = t.row(&["work: steps x models x combustor cells"]);
    assert_number(&work[1], MAX_WORK, "work per run");
    // 200 000 steps of both models at the default 30 cells.
    let cells = Scenario::from_json(&minimal().to_string())
        .unwrap()
        .engine_params
        .combustor_cells;
    assert_eq!(MAX_WORK, MAX_STEPS * 2.0 * cells as f64);
}

// ---- docs/cli.md ----

#[test]
fn the_request_limits_in_the_docs_are_the_checks() {
    let side = (MAX_CELLS as f64).sqrt() as usize;
    assert_eq!(side * side, MAX_CELLS, "the cap is a square grid");
    let counts = |r: (usize, usize)| (Some(r.0 as f64), Some(r.1 as f64));
    let expected: Vec<(&str, &str, Limits, &str)> = vec![
        (
            "`lqr`",
            "n (states) and m (inputs): A n x n, B n x m, Q n x n, R m x m",
            counts((1, MAX_DIMENSION)),
            "",
        ),
        (
            "`lqr`",
            "every entry of A, B, Q, R, finite and in size",
            (None, Some(MAX_ENTRY)),
            "",
        ),
        ("`lqr`", "R's diagonal", (Some(MIN_R_DIAGONAL), None), ""),
        ("`map`", "flight Mach", lo_hi(MACH_RANGE), ""),
        ("`map`", "altitude", (Some(0.0), Some(MAX_ALTITUDE_M)), "m"),
        ("`map`", "`phi2`, and the phi2 axis", lo_hi(PHI_RANGE), ""),
        (
            "`map`",
            "the alpha axis, and `alpha_at_deg`",
            lo_hi(ALPHA_ENVELOPE_DEG),
            "deg",
        ),
        ("`map`", "the phi1 axis", lo_hi(PHI_RANGE), ""),
        ("`map`", "points an axis", counts(AXIS_COUNT), ""),
        ("`map`", "cells", (None, Some(MAX_CELLS as f64)), ""),
        ("`duct`", "stations", counts((2, MAX_NODES)), ""),
        ("`duct`", "station positions", lo_hi(X_RANGE_M), "m"),
        (
            "`duct`",
            "spacing of the stations",
            (Some(MIN_CELL_M), None),
            "m",
        ),
        ("`duct`", "areas", lo_hi(AREA_RANGE_M2), "m^2"),
        (
            "`duct`",
            "`hydraulic_diameter_m`",
            lo_hi(HYDRAULIC_DIAMETER_RANGE_M),
            "m",
        ),
        ("`duct`", "`Tt_K`", lo_hi(TT_RANGE_K), "K"),
        ("`duct`", "`cf`", lo_hi(CF_RANGE), ""),
        ("`duct`", "inflow Mach", lo_hi(INFLOW_MACH_RANGE), ""),
        (
            "`duct`",
            "inflow `T_K`, and the static temperature along the duct",
            (Some(T_MIN_K), Some(T_MAX_K)),
            "K",
        ),
    ];
    let t = table(CLI, &["request", "input", "allowed"]);
    assert_eq!(
        t.rows.len(),
        expected.len(),
        "every row of the table is checked"
    );
    for (request, input, (low, high), unit) in expected {
        let row = t.row(&[request, input]);
        assert_limits(&row[2], low, high, unit, &format!("{request} {input}"));
    }
    let cells = &t.row(&["`map`", "cells"])[2];
    assert_eq!(cells, &format!("at most {side} x {side}"));
}

/// A request's lower and upper limits, where it has them.
type Limits = (Option<f64>, Option<f64>);

fn lo_hi(r: (f64, f64)) -> Limits {
    (Some(r.0), Some(r.1))
}

// ---- docs/ensembles.md ----

#[test]
fn the_ensemble_limits_in_the_docs_are_the_checks() {
    let t = table(ENSEMBLES, &["limit", "allowed"]);
    assert_eq!(t.rows.len(), 5, "every row of the table is checked");
    let seed = &t.row(&["`monte_carlo.seed`"])[1];
    assert_limits(seed, Some(0.0), Some(MAX_SEED as f64), "", "seed");
    assert_eq!(
        MAX_SEED as f64 as u64, MAX_SEED,
        "the seed's cap is exact as a double"
    );
    let runs = &t.row(&["runs"])[1];
    assert_limits(runs, None, Some(MAX_RUNS as f64), "", "runs");
    let steps = &t.row(&["steps per sweep axis"])[1];
    assert_limits(steps, None, Some(MAX_SWEEP_STEPS as f64), "", "sweep steps");
    let work =
        &t.row(&["work per process: runs x each run's work (the scenario's budget measure)"])[1];
    assert_limits(work, None, Some(MAX_ENSEMBLE_WORK), "", "ensemble work");
    let mass = &t.row(&["a dispersion's probability mass inside its field's range"])[1];
    let p = printed(mass);
    assert_eq!(p.unit, "%");
    assert_end(&p.low, MIN_MASS_IN_RANGE, 0.01, "mass in range");
    assert_eq!(p.high, None);
    // The prose: 2 000 runs at the scenario's budget.
    assert_eq!(MAX_ENSEMBLE_WORK, 2000.0 * MAX_WORK);
}

//! Bounded property tests of every input path a user, the page or a share link reaches:
//! the scenario (as JSON text and as a struct), the `lqr` problem and the `duct`
//! problem. A few hundred cheap cases each, seconds in all (`cargo test --test properties`).
//!
//! The properties:
//! - nothing panics;
//! - a scenario is either refused by `Scenario::from_json` / `validate` with an error that
//!   names a field of the input (its path, `fuel_steps[0].t_s`, as the page's editor looks it
//!   up: a field the input has or a known field it lacks, or an engine parameter's bare name),
//!   or it is valid, and then `Simulation::new` either refuses it with an error or trims it,
//!   with finite trim and controller numbers, and every run records finite columns (but
//!   where the Parker fit documents NaN) up to its end or says why it stopped;
//! - an `lqr` problem is answered with finite K and P, a stable closed loop and a small
//!   residual, or refused with an error that names the matrix, or found to have no
//!   stabilising solution;
//! - a `duct` problem is answered with finite, positive states on the user's grid (up to the
//!   sonic point when choked), or refused with an error that names the field.
//!
//! Cases are mutations of the four paper cases, with and without the engine protection (any
//! field: in range, at and beyond its limits,
//! extreme, NaN/Infinity tokens, 1e309, wrong types, removed, unknown fields, a struct written
//! as an array), cut to at most [`WORK_BUDGET`] so that each case runs in milliseconds. The
//! seed is fixed so that a failure is reproducible by name; `PROPTEST_RNG_SEED=N` explores
//! other cases and `PROPTEST_CASES=N` changes the count.
#![cfg(not(target_arch = "wasm32"))]

use aeroprop::api::{self, LqrProblem, LqrReport};
use aeroprop::engine::single_duct::{solve_duct, DuctProblem, DuctSolution, Inflow};
use aeroprop::engine::EngineKind;
use aeroprop::sim::protection::EngineProtection;
use aeroprop::sim::scenario::AltitudeCommand;
use aeroprop::sim::{presets, Run, Scenario, Simulation};
use aeroprop::Error;
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, RngSeed, TestCaseError};
use serde_json::Value;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Work (`Scenario::work`: steps x models x combustor cells) one case may run, 300 steps of
/// one model with the default 30 cells; a scenario over it runs a copy cut short
/// (`Scenario::cut_to_work`).
const WORK_BUDGET: f64 = 300.0 * 30.0;

/// Largest relative residual a success answer of `lqr` may have (the solver reaches about
/// 1e-15 on well-posed problems).
const LQR_RESIDUAL_LIMIT: f64 = 1e-6;

fn config(cases: u32) -> Config {
    let base = Config::default();
    Config {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            base.cases
        } else {
            cases
        },
        rng_seed: if std::env::var_os("PROPTEST_RNG_SEED").is_some() {
            base.rng_seed
        } else {
            RngSeed::Fixed(11)
        },
        // A failure prints its input; no regression files appear beside the sources.
        failure_persistence: None,
        max_shrink_iters: 200,
        ..base
    }
}

/// Runs `f`, turning a panic into a test failure that shows `input`.
fn no_panic<T>(what: &str, input: &str, f: impl FnOnce() -> T) -> Result<T, TestCaseError> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|panic| {
        let message = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        TestCaseError::fail(format!("{what} panicked ({message}) on:\n{input}"))
    })
}

// --- field paths --------------------------------------------------------------------------

enum Segment {
    Key(String),
    Index(usize),
}

/// `fuel_steps[0].t_s` as segments; `None` for anything that is not such a path (the empty
/// string, `.`, `scenario (line 1 column 9)`).
fn parse_path(field: &str) -> Option<Vec<Segment>> {
    let mut out = Vec::new();
    for part in field.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return None;
        }
        out.push(Segment::Key(name.to_string()));
        while !rest.is_empty() {
            let close = rest.find(']')?;
            out.push(Segment::Index(rest.get(1..close)?.parse().ok()?));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return None;
            }
        }
    }
    Some(out)
}

fn lookup<'a>(doc: &'a Value, path: &[Segment]) -> Option<&'a Value> {
    path.iter().try_fold(doc, |v, s| match s {
        Segment::Key(k) => v.as_object()?.get(k),
        Segment::Index(i) => v.as_array()?.get(*i),
    })
}

/// Whether `field` names a place in the input (`doc`) or a known field the input lacks (one
/// `known` has), as is or as the bare name of an engine parameter (the editor looks up
/// `engine_params.<field>` too).
fn names_a_field(field: &str, doc: &Value, known: &Value) -> bool {
    [field.to_string(), format!("engine_params.{field}")]
        .iter()
        .filter_map(|f| parse_path(f))
        .any(|p| lookup(doc, &p).is_some() || lookup(known, &p).is_some())
}

/// The field an error names: InvalidInput's and AtField's `field`, OutOfRange's `what`.
fn error_field(e: &Error) -> Option<&str> {
    match e {
        Error::InvalidInput { field, .. } | Error::AtField { field, .. } => Some(field),
        Error::OutOfRange { what, .. } => Some(what),
        _ => None,
    }
}

fn require_field(e: &Error, doc: &Value, known: &Value, input: &str) -> Result<(), TestCaseError> {
    match error_field(e) {
        Some(field) if names_a_field(field, doc, known) => Ok(()),
        Some(field) => Err(TestCaseError::fail(format!(
            "refused with an error whose field '{field}' is no field of the input \
             ({e:?}: \"{e}\") on:\n{input}"
        ))),
        None => Err(TestCaseError::fail(format!(
            "refused with an error that names no field ({e:?}: \"{e}\") on:\n{input}"
        ))),
    }
}

// --- scenarios ------------------------------------------------------------------------------

/// The fields a scenario may have: those of `base`, with every altitude command variant's
/// fields (a mutation that changes the command's kind is refused for a field `base` lacks).
fn known_fields(base: &Scenario) -> Value {
    let mut known = serde_json::to_value(base).unwrap();
    let command = known["altitude_command"].as_object_mut().unwrap();
    for field in [
        "t_s",
        "delta_m",
        "start_s",
        "end_s",
        "rate_m_s",
        "acceleration_m_s2",
    ] {
        command.entry(field).or_insert(Value::from(0.0));
    }
    known
}

/// A paper case (`index` modulo 4) with every time scaled by `duration_s / 30` (the presets
/// last 30 s) and the step `dt_s`, so that it keeps its events and runs in a few hundred
/// steps; from `index` 4 on, with the engine protection on at its default settings (so that
/// its fields are mutated too).
fn compressed_preset(index: usize, duration_s: f64, dt_s: f64) -> Scenario {
    let mut s = presets::preset(presets::PAPER_CASES[index % presets::PAPER_CASES.len()])
        .expect("a preset");
    if index >= presets::PAPER_CASES.len() {
        s.engine_protection = Some(EngineProtection::default());
    }
    let k = duration_s / s.duration_s;
    s.duration_s = duration_s;
    s.dt_s = dt_s;
    s.sample_s = (s.sample_s * k).max(dt_s).min(duration_s);
    for step in &mut s.fuel_steps {
        step.t_s *= k;
        step.ramp_s *= k;
    }
    for d in &mut s.elevator_disturbances {
        d.start_s *= k;
        d.end_s *= k;
    }
    match &mut s.altitude_command {
        AltitudeCommand::Hold { .. } => {}
        AltitudeCommand::Step { t_s, .. } => *t_s *= k,
        AltitudeCommand::Ramp { start_s, end_s, .. }
        | AltitudeCommand::ConstantQClimb { start_s, end_s, .. } => {
            *start_s *= k;
            *end_s *= k;
        }
    }
    s
}

/// The numbers a simulation reports besides the columns: the trim and the controller.
fn check_design(sim: &Simulation, input: &str) -> Result<(), TestCaseError> {
    let trim = api::TrimSummary::from(&sim.trim);
    let c = api::controller_summary(sim);
    let mut named: Vec<(&str, f64)> = vec![
        ("trim.mach", trim.mach),
        ("trim.velocity_m_s", trim.velocity_m_s),
        ("trim.altitude_m", trim.altitude_m),
        ("trim.alpha_deg", trim.alpha_deg),
        ("trim.theta_deg", trim.theta_deg),
        ("trim.delta_e_deg", trim.delta_e_deg),
        ("trim.phi1", trim.phi1),
        ("trim.phi2", trim.phi2),
        ("trim.vdot_m_s2", trim.vdot_m_s2),
        ("trim.thrust_N_per_m", trim.thrust_N_per_m),
        ("trim.thrust_moment_Nm_per_m", trim.thrust_moment_Nm_per_m),
        (
            "controller.riccati_relative_residual",
            c.riccati_relative_residual,
        ),
    ];
    if let Some(m) = trim.margin {
        named.push(("trim.margin", m));
    }
    named.extend(c.gain.iter().map(|&g| ("controller.gain", g)));
    for z in c
        .open_loop_eigenvalues
        .iter()
        .chain(&c.closed_loop_eigenvalues)
    {
        named.push(("controller eigenvalue (re)", z.re));
        named.push(("controller eigenvalue (im)", z.im));
    }
    if let Some((name, v)) = named.iter().find(|(_, v)| !v.is_finite()) {
        return Err(TestCaseError::fail(format!(
            "Simulation::new succeeded with {name} = {v} on:\n{input}"
        )));
    }
    Ok(())
}

fn check_runs(sim: &Simulation, runs: &[Run]) -> Result<(), TestCaseError> {
    let s = &sim.scenario;
    let parker = s.engine == EngineKind::ParkerFit;
    let fail = |why: String| {
        Err(TestCaseError::fail(format!(
            "{why}; scenario run:\n{}",
            s.to_json()
        )))
    };
    for run in runs {
        let c = &run.columns;
        let n = c.len();
        for (name, values) in c.numeric() {
            if values.len() != n {
                return fail(format!(
                    "{:?}: column {name} has {} of {n} samples",
                    run.model,
                    values.len()
                ));
            }
            // The Parker fit computes neither the margin, the air mass flow nor Tt4 (NaN,
            // documented).
            let not_computed = parker
                && matches!(
                    name,
                    "margin"
                        | "margin_length"
                        | "margin_pressure"
                        | "mdot_air_kg_s_per_m"
                        | "tt4_k"
                );
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                if !not_computed {
                    return fail(format!(
                        "{:?}: {name}[{i}] = {} at t = {} s",
                        run.model, values[i], c.t_s[i]
                    ));
                }
            }
        }
        if !c.t_s.windows(2).all(|w| w[1] > w[0]) || c.t_s.first().is_some_and(|&t| t != 0.0) {
            return fail(format!("{:?}: t_s does not increase from 0", run.model));
        }
        let tolerance = 0.5 * s.dt_s + 1e-9;
        match (&run.stopped, c.t_s.last()) {
            (_, Some(&last)) if last > s.duration_s + tolerance => {
                return fail(format!(
                    "{:?}: a sample at {last} s past the duration",
                    run.model
                ));
            }
            (None, Some(&last)) if last < s.duration_s - tolerance => {
                return fail(format!(
                    "{:?}: ends at {last} s and does not say why",
                    run.model
                ));
            }
            (None, None) => return fail(format!("{:?}: no sample and no reason", run.model)),
            _ => {}
        }
        if let Some(e) = run.events.iter().find(|e| !e.t_s.is_finite()) {
            return fail(format!("{:?}: an event at t = {}", run.model, e.t_s));
        }
    }
    Ok(())
}

/// A valid scenario: `Simulation::new` refuses it (an error) or trims it, and then it runs
/// (cut to the work budget) with finite columns.
fn check_valid(scenario: &Scenario, input: &str) -> Result<(), TestCaseError> {
    let sim = match no_panic("Simulation::new", input, || Simulation::new(scenario))? {
        Ok(s) => s,
        // Refused before running: allowed, with an error that names the field to change.
        Err(e) => {
            let doc = serde_json::to_value(scenario).unwrap();
            return require_field(&e, &doc, &known_fields(scenario), input);
        }
    };
    check_design(&sim, input)?;
    let Some(short) = scenario.cut_to_work(WORK_BUDGET) else {
        return Ok(());
    };
    let sim = if short == *scenario {
        sim
    } else {
        match no_panic("Simulation::new", input, || Simulation::new(&short))? {
            Ok(s) => s,
            Err(e) => {
                return Err(TestCaseError::fail(format!(
                    "trims, but not when cut to {} s (same initial condition): {e}; on:\n{input}",
                    short.duration_s
                )))
            }
        }
    };
    let runs = no_panic("Simulation::run_all", &short.to_json(), || sim.run_all())?;
    check_runs(&sim, &runs)
}

/// What a mutation puts in place of a value of the scenario's JSON.
#[derive(Debug, Clone)]
enum Replacement {
    Number(f64),
    /// The number in place times this factor.
    Scale(f64),
    /// Written into the text as is: tokens JSON does not have or cannot hold in an f64.
    Raw(&'static str),
    Json(Value),
    /// Removes the key (from an object) or the element (from an array).
    Remove,
    /// Adds a key no struct of the scenario has, beside this value.
    UnknownSibling,
}

const RAW_TOKENS: [&str; 9] = [
    "NaN",
    "Infinity",
    "-Infinity",
    "1e309",
    "-1e309",
    "1e-400",
    "nan",
    "+1",
    "0x10",
];

const WORDS: [&str; 18] = [
    "one-d",
    "parker-fit",
    "both",
    "coupled",
    "uncoupled",
    "us76",
    "exponential",
    "full",
    "fixed-fuel",
    "hold",
    "step",
    "ramp",
    "constant-q-climb",
    "thermally-perfect",
    "calorically-perfect",
    "",
    "NaN",
    "One-D",
];

fn extreme() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![
        0.0,
        -0.0,
        -1.0,
        1e-300,
        -1e-300,
        1e300,
        -1e300,
        f64::MAX,
        f64::MIN,
        f64::MIN_POSITIVE,
        f64::EPSILON,
        1e155,
        1e308,
        1e-8,
        4294967296.0,
        9007199254740993.0,
    ])
}

fn replacement() -> impl Strategy<Value = Replacement> {
    prop_oneof![
        4 => (-3.0f64..3.0).prop_map(Replacement::Scale),
        3 => extreme().prop_map(Replacement::Number),
        3 => (-1e5f64..1e5).prop_map(Replacement::Number),
        2 => prop::sample::select(RAW_TOKENS.to_vec()).prop_map(Replacement::Raw),
        1 => prop::sample::select(WORDS.to_vec()).prop_map(|w| Replacement::Json(Value::from(w))),
        1 => prop::sample::select(vec![
            Value::Null,
            Value::Bool(true),
            serde_json::json!([]),
            serde_json::json!({}),
            serde_json::json!([5, 22000]),
            serde_json::json!("1.5"),
            serde_json::json!(1.5),
            serde_json::json!(-1),
            serde_json::json!({"kind": "hold", "anything": 1}),
        ])
        .prop_map(Replacement::Json),
        1 => Just(Replacement::Remove),
        1 => Just(Replacement::UnknownSibling),
    ]
}

/// Every path of a JSON document (objects and arrays too, not the root), depth first.
fn paths(doc: &Value) -> Vec<Vec<PathKey>> {
    fn walk(v: &Value, prefix: &mut Vec<PathKey>, out: &mut Vec<Vec<PathKey>>) {
        match v {
            Value::Object(map) => {
                for (k, child) in map {
                    prefix.push(PathKey::Key(k.clone()));
                    out.push(prefix.clone());
                    walk(child, prefix, out);
                    prefix.pop();
                }
            }
            Value::Array(items) => {
                for (i, child) in items.iter().enumerate() {
                    prefix.push(PathKey::Index(i));
                    out.push(prefix.clone());
                    walk(child, prefix, out);
                    prefix.pop();
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(doc, &mut Vec::new(), &mut out);
    out
}

#[derive(Debug, Clone)]
enum PathKey {
    Key(String),
    Index(usize),
}

/// Applies one mutation; raw tokens go in as placeholder strings, replaced in the text.
fn apply(doc: &mut Value, path: &[PathKey], r: &Replacement, raws: &mut Vec<&'static str>) {
    let Some((last, parent_path)) = path.split_last() else {
        return;
    };
    let Some(parent) = parent_path.iter().try_fold(&mut *doc, |v, k| match k {
        PathKey::Key(k) => v.get_mut(k.as_str()),
        PathKey::Index(i) => v.get_mut(*i),
    }) else {
        return;
    };
    let slot = match last {
        PathKey::Key(k) => parent.get_mut(k.as_str()),
        PathKey::Index(i) => parent.get_mut(*i),
    };
    let Some(slot) = slot else { return };
    match r {
        Replacement::Number(x) => {
            *slot = serde_json::Number::from_f64(*x).map_or(Value::Null, Value::Number);
        }
        Replacement::Scale(k) => {
            if let Some(old) = slot.as_f64() {
                *slot = serde_json::Number::from_f64(old * k).map_or(Value::Null, Value::Number);
            }
        }
        Replacement::Raw(token) => {
            *slot = Value::from(format!("@@raw{}@@", raws.len()));
            raws.push(token);
        }
        Replacement::Json(v) => *slot = v.clone(),
        Replacement::Remove => match (parent, last) {
            (Value::Object(map), PathKey::Key(k)) => {
                map.remove(k);
            }
            (Value::Array(items), PathKey::Index(i)) => {
                items.remove(*i);
            }
            _ => {}
        },
        Replacement::UnknownSibling => {
            if let Value::Object(map) = parent {
                map.insert("unexpected_field".into(), Value::from(1));
            }
        }
    }
}

fn text_of(doc: &Value, raws: &[&str]) -> String {
    let mut text = serde_json::to_string(doc).expect("a JSON document");
    for (i, token) in raws.iter().enumerate() {
        text = text.replace(&format!("\"@@raw{i}@@\""), token);
    }
    text
}

fn scenario_case() -> impl Strategy<Value = (usize, f64, f64, Vec<(Index, Replacement)>)> {
    (
        0usize..8,
        0.2f64..1.5,
        prop::sample::select(vec![0.005, 0.01, 0.02, 0.05]),
        prop::collection::vec((any::<Index>(), replacement()), 0..=3),
    )
}

proptest! {
    #![proptest_config(config(250))]

    /// A mutated preset as JSON text, as `aeroprop run`, the page and a share link hand it in.
    #[test]
    fn scenario_json_is_refused_with_a_field_or_runs((preset, duration, dt, mutations) in scenario_case()) {
        let base = compressed_preset(preset, duration, dt);
        let known = known_fields(&base);
        let (doc, text) = mutated_json(&base, &mutations);
        match no_panic("Scenario::from_json", &text, || Scenario::from_json(&text))? {
            Err(e) => require_field(&e, &doc, &known, &text)?,
            Ok(scenario) => {
                prop_assert!(scenario.validate().is_ok(), "from_json accepted what validate refuses:\n{}", text);
                check_valid(&scenario, &text)?;
            }
        }
    }
}

/// `base` as JSON with `mutations` applied: the document and its text (with any raw tokens).
fn mutated_json(base: &Scenario, mutations: &[(Index, Replacement)]) -> (Value, String) {
    mutated(serde_json::to_value(base).unwrap(), mutations)
}

/// `doc` with `mutations` applied, and its text.
fn mutated(mut doc: Value, mutations: &[(Index, Replacement)]) -> (Value, String) {
    let mut raws = Vec::new();
    for (index, r) in mutations {
        let all = paths(&doc);
        if all.is_empty() {
            break;
        }
        let path = all[index.index(all.len())].clone();
        apply(&mut doc, &path, r, &mut raws);
    }
    let text = text_of(&doc, &raws);
    (doc, text)
}

/// The JSON property above is worth only as much as the cases it runs: a quarter of them have
/// no mutation, so at least a fifth must be accepted and simulated. (It once mutated a
/// document with fields the base lacks, and every case was refused at once.)
#[test]
fn most_json_cases_reach_the_simulation() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::new(config(250));
    let cases = 250;
    let accepted = (0..cases)
        .filter(|_| {
            let (preset, duration, dt, mutations) =
                scenario_case().new_tree(&mut runner).unwrap().current();
            let (_, text) = mutated_json(&compressed_preset(preset, duration, dt), &mutations);
            Scenario::from_json(&text).is_ok()
        })
        .count();
    assert!(accepted * 5 >= cases, "{accepted} of {cases} accepted");
}

/// Every number of a scenario with its path, for mutation as a struct (NaN and infinities
/// too, which JSON cannot carry but a library caller can).
fn number_slots(s: &mut Scenario) -> Vec<(String, &mut f64)> {
    let mut out: Vec<(String, &mut f64)> = vec![
        ("duration_s".into(), &mut s.duration_s),
        ("dt_s".into(), &mut s.dt_s),
        ("sample_s".into(), &mut s.sample_s),
        ("initial.mach".into(), &mut s.initial.mach),
        ("initial.altitude_m".into(), &mut s.initial.altitude_m),
        ("initial.phi1".into(), &mut s.initial.phi1),
        ("initial.phi2".into(), &mut s.initial.phi2),
        ("controller.r".into(), &mut s.controller.r),
    ];
    for (i, q) in s.controller.q_diag.iter_mut().enumerate() {
        out.push((format!("controller.q_diag[{i}]"), q));
    }
    for (i, f) in s.fuel_steps.iter_mut().enumerate() {
        let fields = [
            ("t_s", &mut f.t_s),
            ("delta_phi", &mut f.delta_phi),
            ("ramp_s", &mut f.ramp_s),
        ];
        push_fields(&mut out, &format!("fuel_steps[{i}]"), fields);
    }
    for (i, d) in s.elevator_disturbances.iter_mut().enumerate() {
        let fields = [
            ("start_s", &mut d.start_s),
            ("end_s", &mut d.end_s),
            ("delta_deg", &mut d.delta_deg),
        ];
        push_fields(&mut out, &format!("elevator_disturbances[{i}]"), fields);
    }
    let command = "altitude_command";
    match &mut s.altitude_command {
        AltitudeCommand::Hold { .. } => {}
        AltitudeCommand::Step { t_s, delta_m } => {
            push_fields(&mut out, command, [("t_s", t_s), ("delta_m", delta_m)]);
        }
        AltitudeCommand::Ramp {
            start_s,
            end_s,
            rate_m_s,
        } => {
            let fields = [
                ("start_s", start_s),
                ("end_s", end_s),
                ("rate_m_s", rate_m_s),
            ];
            push_fields(&mut out, command, fields);
        }
        AltitudeCommand::ConstantQClimb {
            start_s,
            end_s,
            acceleration_m_s2,
        } => {
            push_fields(&mut out, command, [("start_s", start_s), ("end_s", end_s)]);
            if let Some(a) = acceleration_m_s2 {
                push_fields(&mut out, command, [("acceleration_m_s2", a)]);
            }
        }
    }
    let v = &mut s.vehicle_params;
    let scales = [
        ("lift_scale", &mut v.lift_scale),
        ("drag_scale", &mut v.drag_scale),
        ("moment_scale", &mut v.moment_scale),
        ("mass_scale", &mut v.mass_scale),
        ("inertia_scale", &mut v.inertia_scale),
    ];
    push_fields(&mut out, "vehicle_params", scales);
    let c = &mut s.command_shaping;
    let limits = [
        ("climb_rate_max_m_s", &mut c.climb_rate_max_m_s),
        ("vertical_accel_max_m_s2", &mut c.vertical_accel_max_m_s2),
        ("rate_change_max_m_s", &mut c.rate_change_max_m_s),
    ];
    push_fields(&mut out, "command_shaping", limits);
    if let Some(p) = &mut s.engine_protection {
        let limits = [
            ("margin_min", &mut p.margin_min),
            ("tt4_max_k", &mut p.tt4_max_k),
            ("phi2_max", &mut p.phi2_max),
            ("stage1_rate_per_s", &mut p.stage1_rate_per_s),
            ("stage2_rate_per_s", &mut p.stage2_rate_per_s),
        ];
        push_fields(&mut out, "engine_protection", limits);
    }
    let p = &mut s.engine_params;
    let [inj1, inj2] = &mut p.injector_stations_m;
    let [mix1, mix2] = &mut p.mixing_lengths_m;
    let params: Vec<(&str, &mut f64)> = vec![
        ("gamma", &mut p.gamma),
        ("gas_constant_j_kg_k", &mut p.gas_constant_j_kg_k),
        ("isolator_height_m", &mut p.isolator_height_m),
        ("isolator_length_m", &mut p.isolator_length_m),
        ("momentum_thickness_m", &mut p.momentum_thickness_m),
        ("combustor_length_m", &mut p.combustor_length_m),
        ("combustor_area_ratio", &mut p.combustor_area_ratio),
        ("injector_stations_m[0]", inj1),
        ("injector_stations_m[1]", inj2),
        ("mixing_lengths_m[0]", mix1),
        ("mixing_lengths_m[1]", mix2),
        ("mixing_exponent", &mut p.mixing_exponent),
        (
            "fuel_axial_velocity_ratio",
            &mut p.fuel_axial_velocity_ratio,
        ),
        (
            "stoichiometric_fuel_air_ratio",
            &mut p.stoichiometric_fuel_air_ratio,
        ),
        (
            "fuel_lower_heating_value_j_kg",
            &mut p.fuel_lower_heating_value_j_kg,
        ),
        ("combustion_efficiency", &mut p.combustion_efficiency),
        ("fuel_temperature_k", &mut p.fuel_temperature_k),
        (
            "skin_friction_coefficient",
            &mut p.skin_friction_coefficient,
        ),
        ("wall_temperature_k", &mut p.wall_temperature_k),
        ("reynolds_analogy_factor", &mut p.reynolds_analogy_factor),
        ("nozzle_area_ratio", &mut p.nozzle_area_ratio),
        ("nozzle_length_m", &mut p.nozzle_length_m),
        ("nozzle_efficiency", &mut p.nozzle_efficiency),
        ("thrust_moment_arm_m", &mut p.thrust_moment_arm_m),
        ("restart_margin", &mut p.restart_margin),
        ("unstart_capture_fraction", &mut p.unstart_capture_fraction),
        ("unstart_thrust_fraction", &mut p.unstart_thrust_fraction),
        ("fuel_lag_time_constant_s", &mut p.fuel_lag_time_constant_s),
    ];
    push_fields(&mut out, "engine_params", params);
    out
}

/// `fields` as slots named `prefix.name`, in their order.
fn push_fields<'a>(
    out: &mut Vec<(String, &'a mut f64)>,
    prefix: &str,
    fields: impl IntoIterator<Item = (&'static str, &'a mut f64)>,
) {
    out.extend(
        fields
            .into_iter()
            .map(|(name, v)| (format!("{prefix}.{name}"), v)),
    );
}

/// A new value for a number of the scenario struct: a factor on it, or a value.
#[derive(Debug, Clone, Copy)]
enum StructValue {
    Scale(f64),
    Set(f64),
}

fn struct_value() -> impl Strategy<Value = StructValue> {
    prop_oneof![
        3 => (0.0f64..2.0).prop_map(StructValue::Scale),
        3 => extreme().prop_map(StructValue::Set),
        2 => prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN])
            .prop_map(StructValue::Set),
        2 => (-100.0f64..100.0).prop_map(StructValue::Set),
    ]
}

proptest! {
    #![proptest_config(config(150))]

    /// A mutated preset as a struct: `validate` and `Simulation::new` directly, with NaN and
    /// infinities a library caller can build.
    #[test]
    fn scenario_struct_is_refused_with_a_field_or_runs(
        (preset, duration, dt, _) in scenario_case(),
        mutations in prop::collection::vec((any::<Index>(), struct_value()), 1..=3),
        engine in prop::sample::select(vec![EngineKind::OneD, EngineKind::OneD, EngineKind::ParkerFit]),
    ) {
        let mut scenario = compressed_preset(preset, duration, dt);
        scenario.engine = engine;
        let known = known_fields(&scenario);
        let mut changed = Vec::new();
        for (index, x) in &mutations {
            let mut slots = number_slots(&mut scenario);
            let i = index.index(slots.len());
            let (name, slot) = &mut slots[i];
            **slot = match *x {
                StructValue::Scale(k) => **slot * k,
                StructValue::Set(v) => v,
            };
            changed.push(format!("{name} = {}", **slot));
        }
        let protected = if preset >= 4 { " (protected)" } else { "" };
        let input = format!("{}{protected} with {}", presets::PAPER_CASES[preset % 4], changed.join(", "));
        let doc = serde_json::to_value(&scenario).unwrap();
        match no_panic("Scenario::validate", &input, || scenario.validate())? {
            Err(e) => {
                require_field(&e, &doc, &known, &input)?;
                // Simulation::new validates first: it must refuse the same way.
                let again = no_panic("Simulation::new", &input, || Simulation::new(&scenario))?;
                prop_assert_eq!(again.err(), Some(e), "Simulation::new and validate disagree on {}", input);
            }
            Ok(()) => check_valid(&scenario, &input)?,
        }
    }
}

// --- lqr ------------------------------------------------------------------------------------

fn entry() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -10.0f64..10.0,
        2 => Just(0.0),
        1 => extreme(),
        1 => prop::sample::select(vec![1e154, 1e156, -1e160, 1e-160, 1e100, 1e200]),
    ]
}

fn matrix(rows: usize, cols: usize) -> impl Strategy<Value = Vec<Vec<f64>>> {
    prop::collection::vec(prop::collection::vec(entry(), cols), rows)
}

/// Q = M' M (positive semidefinite) or as drawn; R = diagonal positive or as drawn.
fn lqr_problem() -> impl Strategy<Value = LqrProblem> {
    (1usize..=4, 1usize..=2)
        .prop_flat_map(|(n, m)| {
            (
                matrix(n, n),
                matrix(n, m),
                matrix(n, n),
                prop::bool::weighted(0.8),
                prop::collection::vec(prop_oneof![4 => 0.01f64..100.0, 1 => extreme()], m),
                prop::bool::weighted(0.85),
                matrix(m, m),
                // Shape damage: none, or a matrix / row index and what to do to it.
                prop_oneof![8 => Just(None), 1 => (0usize..4, 0usize..4, 0usize..3).prop_map(Some)],
            )
        })
        .prop_map(|(a, b, mq, psd_q, r_diag, diag_r, r_any, damage)| {
            let n = a.len();
            let q = if psd_q {
                (0..n)
                    .map(|i| {
                        (0..n)
                            .map(|j| (0..n).map(|k| mq[k][i] * mq[k][j]).sum())
                            .collect()
                    })
                    .collect()
            } else {
                mq
            };
            let m = r_diag.len();
            let r = if diag_r {
                (0..m)
                    .map(|i| {
                        (0..m)
                            .map(|j| if i == j { r_diag[i] } else { 0.0 })
                            .collect()
                    })
                    .collect()
            } else {
                r_any
            };
            let mut p = LqrProblem {
                A: a,
                B: b,
                Q: q,
                R: r,
            };
            if let Some((which, row, what)) = damage {
                let target = match which {
                    0 => &mut p.A,
                    1 => &mut p.B,
                    2 => &mut p.Q,
                    _ => &mut p.R,
                };
                let len = target.len();
                let row = &mut target[row % len];
                match what {
                    0 => {
                        row.pop();
                    }
                    1 => row.push(1.0),
                    _ => row.clear(),
                }
            }
            p
        })
}

fn check_lqr(
    problem: &LqrProblem,
    input: &str,
    answer: Result<LqrReport, Error>,
) -> Result<(), TestCaseError> {
    let fail = |why: String| Err(TestCaseError::fail(format!("{why}; problem:\n{input}")));
    match answer {
        Ok(r) => {
            let n = problem.A.len();
            let numbers =
                r.K.iter()
                    .chain(&r.P)
                    .flatten()
                    .copied()
                    .chain(r.closed_loop_eigenvalues.iter().flat_map(|z| [z.re, z.im]))
                    .chain([r.residual]);
            if let Some(v) = numbers.into_iter().find(|v| !v.is_finite()) {
                return fail(format!(
                    "lqr answered with success and a non-finite number {v}"
                ));
            }
            if r.P.len() != n || r.closed_loop_eigenvalues.len() != n {
                return fail("P or the eigenvalues have the wrong size".into());
            }
            if let Some(z) = r.closed_loop_eigenvalues.iter().find(|z| z.re >= 0.0) {
                return fail(format!(
                    "a closed-loop eigenvalue {} {:+}i is not stable",
                    z.re, z.im
                ));
            }
            if r.residual > LQR_RESIDUAL_LIMIT {
                return fail(format!(
                    "lqr answered with success and a residual of {}",
                    r.residual
                ));
            }
            Ok(())
        }
        Err(Error::NoStabilisingSolution(_)) | Err(Error::NoConvergence { .. }) => Ok(()),
        Err(e) => match error_field(&e) {
            Some(f)
                if ["A", "B", "Q", "R"].iter().any(|m| {
                    f == *m || f.starts_with(&format!("{m}[")) || f.starts_with(&format!("{m} "))
                }) =>
            {
                Ok(())
            }
            _ => fail(format!(
                "refused with an error that names no matrix ({e:?}: \"{e}\")"
            )),
        },
    }
}

proptest! {
    #![proptest_config(config(300))]

    /// `aeroprop lqr` / `api::lqr_report` on small problems, well posed and not.
    #[test]
    fn lqr_answers_finite_or_names_the_matrix(problem in lqr_problem()) {
        // Through JSON, as the command line reads it (serde_json may round the last digit),
        // when every entry is finite (M' M of large entries may overflow).
        let all_finite = [&problem.A, &problem.B, &problem.Q, &problem.R]
            .iter()
            .all(|m| m.iter().flatten().all(|v| v.is_finite()));
        let (problem, input) = if all_finite {
            let input = serde_json::to_string(&serde_json::json!({
                "A": problem.A, "B": problem.B, "Q": problem.Q, "R": problem.R
            })).unwrap();
            (serde_json::from_str(&input).expect("finite numbers read back"), input)
        } else {
            let input = format!("{problem:?}");
            (problem, input)
        };
        let answer = no_panic("lqr_report", &input, || api::lqr_report(&problem))?;
        check_lqr(&problem, &input, answer)?;
    }

    /// Non-finite entries, which a library caller can pass: refused, naming the matrix.
    #[test]
    fn lqr_refuses_non_finite_entries(
        problem in lqr_problem(),
        which in 0usize..4,
        at in any::<Index>(),
        v in prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
    ) {
        let mut problem = problem;
        let target = match which {
            0 => &mut problem.A,
            1 => &mut problem.B,
            2 => &mut problem.Q,
            _ => &mut problem.R,
        };
        let cells: Vec<(usize, usize)> = target.iter().enumerate()
            .flat_map(|(i, row)| (0..row.len()).map(move |j| (i, j))).collect();
        prop_assume!(!cells.is_empty());
        let (i, j) = cells[at.index(cells.len())];
        target[i][j] = v;
        let input = format!("{problem:?}");
        let answer = no_panic("lqr_report", &input, || api::lqr_report(&problem))?;
        match answer {
            Ok(_) => prop_assert!(false, "a non-finite entry was answered: {}", input),
            Err(e) => check_lqr(&problem, &input, Err(e))?,
        }
    }
}

// --- duct -----------------------------------------------------------------------------------

fn duct_number(typical: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => typical,
        1 => extreme(),
        1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, -1e-300, 1e-300, 1e300]),
    ]
}

fn duct_problem() -> impl Strategy<Value = DuctProblem> {
    (2usize..=5)
        .prop_flat_map(|n| {
            (
                prop_oneof![4 => Just(1.4), 2 => 1.05f64..1.7, 1 => duct_number(0.9..2.0)],
                prop_oneof![3 => 1.2f64..4.0, 2 => 0.1f64..0.9, 1 => duct_number(0.0..25.0)],
                duct_number(1e3..1e6),
                duct_number(200.0..2000.0),
                // x: increasing steps, or as drawn.
                prop::collection::vec(duct_number(0.01..1.0), n),
                prop::bool::weighted(0.85),
                prop::collection::vec(duct_number(0.05..0.5), n),
                // Tt: absent, or the inflow's then ratios of it.
                prop::option::weighted(0.4, prop::collection::vec(duct_number(0.5..2.5), n - 1)),
                prop_oneof![3 => Just(0.0), 2 => 0.0f64..0.01, 1 => duct_number(0.0..0.2)],
                prop::option::weighted(0.2, prop::collection::vec(duct_number(0.05..1.0), n)),
            )
        })
        .prop_map(|(gamma, mach, p, t, dx, cumulative, area, tt, cf, dh)| {
            let x_m = if cumulative {
                dx.iter()
                    .scan(0.0, |x, d| {
                        let at = *x;
                        *x += d;
                        Some(at)
                    })
                    .collect()
            } else {
                dx
            };
            let inflow_tt = t * (1.0 + 0.5 * (gamma - 1.0) * mach * mach);
            DuctProblem {
                gamma,
                inflow: Inflow {
                    mach,
                    p_pa: p,
                    t_k: t,
                },
                x_m,
                area_m2: area,
                tt_k: tt.map(|ratios| {
                    std::iter::once(inflow_tt)
                        .chain(ratios.iter().map(|k| k * inflow_tt))
                        .collect()
                }),
                cf,
                hydraulic_diameter_m: dh,
            }
        })
}

const DUCT_FIELDS: [&str; 9] = [
    "gamma",
    "inflow.mach",
    "inflow.p_Pa",
    "inflow.T_K",
    "x_m",
    "area_m2",
    "Tt_K",
    "cf",
    "hydraulic_diameter_m",
];

fn check_duct(
    p: &DuctProblem,
    input: &str,
    answer: Result<DuctSolution, Error>,
) -> Result<(), TestCaseError> {
    let fail = |why: String| Err(TestCaseError::fail(format!("{why}; problem:\n{input}")));
    let s = match answer {
        Ok(s) => s,
        Err(e) => {
            return match error_field(&e) {
                Some(f)
                    if DUCT_FIELDS
                        .iter()
                        .any(|d| f == *d || f.starts_with(&format!("{d}["))) =>
                {
                    Ok(())
                }
                _ => fail(format!(
                    "refused with an error that names no field of the problem ({e:?}: \"{e}\")"
                )),
            }
        }
    };
    let n = s.x_m.len();
    let columns = [
        ("x_m", &s.x_m),
        ("mach", &s.mach),
        ("p_Pa", &s.p_pa),
        ("T_K", &s.t_k),
        ("pt_Pa", &s.pt_pa),
    ];
    for (name, v) in columns {
        if v.len() != n {
            return fail(format!("{name} has {} values, x_m {n}", v.len()));
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return fail(format!("answered with success and {name}[{i}] = {}", v[i]));
        }
    }
    if n == 0 {
        return fail("an answer with no station".into());
    }
    if !s.choked && s.x_m != p.x_m {
        return fail("not choked, yet not on the user's grid".into());
    }
    let (x0, x1) = (p.x_m[0], p.x_m[p.x_m.len() - 1]);
    if s.choked && !s.x_m.iter().all(|x| (x0..=x1).contains(x)) {
        return fail("choked at a station outside the duct".into());
    }
    for i in 0..n {
        if !(s.mach[i] > 0.0
            && s.p_pa[i] > 0.0
            && s.t_k[i] > 0.0
            && s.pt_pa[i] >= s.p_pa[i] * (1.0 - 1e-12))
        {
            return fail(format!(
                "an unphysical state at x = {}: M {}, p {} Pa, T {} K, pt {} Pa",
                s.x_m[i], s.mach[i], s.p_pa[i], s.t_k[i], s.pt_pa[i]
            ));
        }
    }
    Ok(())
}

fn duct_json(p: &DuctProblem) -> String {
    // serde_json writes a non-finite number as null; the problem's Debug shows it as it is.
    let num = |v: f64| {
        if v.is_finite() {
            serde_json::json!(v)
        } else {
            Value::from(format!("{v}"))
        }
    };
    let list = |v: &[f64]| Value::Array(v.iter().map(|&x| num(x)).collect());
    let mut doc = serde_json::json!({
        "gamma": num(p.gamma),
        "inflow": {"mach": num(p.inflow.mach), "p_Pa": num(p.inflow.p_pa), "T_K": num(p.inflow.t_k)},
        "x_m": list(&p.x_m),
        "area_m2": list(&p.area_m2),
        "cf": num(p.cf),
    });
    if let Some(tt) = &p.tt_k {
        doc["Tt_K"] = list(tt);
    }
    if let Some(dh) = &p.hydraulic_diameter_m {
        doc["hydraulic_diameter_m"] = list(dh);
    }
    serde_json::to_string(&doc).unwrap()
}

proptest! {
    #![proptest_config(config(300))]

    /// `aeroprop duct` / `solve_duct` on small ducts, well posed and not.
    #[test]
    fn duct_answers_finite_or_names_the_field(problem in duct_problem()) {
        let input = duct_json(&problem);
        let answer = no_panic("solve_duct", &input, || solve_duct(&problem))?;
        check_duct(&problem, &input, answer)?;
    }
}

// --- the path rules themselves ----------------------------------------------------------------

#[test]
fn field_paths_resolve_as_the_editor_finds_them() {
    let known = serde_json::to_value(presets::preset("fuel-step").unwrap()).unwrap();
    let mut doc = known.clone();
    doc["initial"] = serde_json::json!([5, 22000]);
    for good in [
        "initial",
        "fuel_steps[1].t_s",
        "controller.q_diag[2]",
        "engine_params.gamma",
        "gamma",
        "injector_stations_m[1]",
        "initial.mach",
        "dt_s",
    ] {
        assert!(names_a_field(good, &doc, &known), "{good}");
    }
    for bad in [
        "",
        ".",
        "scenario",
        "Q",
        "fuel_steps[2].t_s",
        "initial.mach.x",
        "scenario (line 1 column 9)",
        "fuel_steps[0",
        "duct input",
    ] {
        assert!(!names_a_field(bad, &doc, &known), "{bad}");
    }
}

// --- ensemble specs ---------------------------------------------------------------------------

/// The specs mutated: a Monte Carlo over three kinds of field and a 2-D sweep, as
/// docs/ensembles.md writes them.
fn ensemble_specs() -> [Value; 2] {
    [
        serde_json::json!({"version": 1, "base": {"preset": "critical-engine"},
            "monte_carlo": {"runs": 20, "seed": 1, "dispersions": [
                {"path": "initial.phi1", "normal": {"mean": 0.56, "sd": 0.02}},
                {"path": "vehicle_params.moment_scale", "uniform": {"low": 0.9, "high": 1.1}},
                {"path": "atmosphere_params.temperature_offset_k", "log_normal": {"median": 5.0, "sigma": 0.3}}]}}),
        serde_json::json!({"version": 1, "base": {"preset": "elevator-disturbance"},
            "sweep": [{"path": "elevator_disturbances[0].delta_deg", "from": -5, "to": 5, "steps": 11},
                      {"path": "initial.phi1", "from": 0.3, "to": 0.4, "steps": 3}]}),
    ]
}

proptest! {
    #![proptest_config(config(400))]

    /// A mutated ensemble spec, as the page's JSON box and a share link hand it in: refused
    /// with an error that names a field, or prepared, and then the first runs' inputs are
    /// finite and within each field's range (or that run is refused with its reason). Nothing
    /// panics; no member is simulated (that is the scenario properties' part).
    #[test]
    fn ensemble_specs_are_refused_with_a_field_or_give_inputs_in_range(
        which in 0usize..2,
        mutations in prop::collection::vec((any::<Index>(), replacement()), 0..=3),
    ) {
        let (_, text) = mutated(ensemble_specs()[which].clone(), &mutations);
        let prepared = no_panic("PreparedEnsemble::from_json", &text, || {
            aeroprop::ensemble::PreparedEnsemble::from_json(&text)
        })?;
        let prepared = match prepared {
            Ok(p) => p,
            Err(e) => {
                prop_assert!(error_field(&e).is_some_and(|f| !f.is_empty()), "refused without a field: {e:?} on:\n{text}");
                return Ok(());
            }
        };
        prop_assert!((1..=aeroprop::ensemble::spec::MAX_RUNS).contains(&prepared.total_runs()));
        let base = prepared.scenario(0).ok();
        for index in 0..prepared.total_runs().min(3) {
            let inputs = no_panic("PreparedEnsemble::inputs", &text, || prepared.inputs(index))?;
            let Ok(inputs) = inputs else { continue };
            for (path, value) in &inputs {
                prop_assert!(value.is_finite(), "{path} = {value} on:\n{text}");
                let range = base.as_ref().and_then(|s| s.range_at(path));
                if let Some((lo, hi)) = range {
                    prop_assert!((lo..=hi).contains(value), "{path} = {value} outside [{lo}, {hi}] on:\n{text}");
                }
            }
        }
    }
}

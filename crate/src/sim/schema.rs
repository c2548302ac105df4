//! The scenario format's JSON Schema (draft 2020-12), made from the serde types themselves: the
//! types, defaults and choices by `schemars` from the derives and serde attributes, the
//! descriptions from the doc comments, and the ranges and units from the tables validation
//! reads ([`SCENARIO_RANGES`], [`PARAM_RANGES`], [`mach_range`]). A range changed there
//! changes both the checks and this schema; `aeroprop schema` prints it and the page builds
//! its editor's limits, choices and labels from it.
//!
//! Besides the standard keywords, each ranged number carries:
//! - `x-unit`: its unit, when it has one;
//! - `x-minimum-field` / `x-maximum-field`: the field whose value bounds it (the schema's
//!   `minimum` / `maximum` is then that field's own outer bound; the core checks the tighter
//!   one, and the description says so);
//! - `initial.mach`'s `x-range-by`: `{ field: "engine", ranges: { "one-d": [4, 7], ... } }`.
//!
//! Choices are `enum` (numbers) or `oneOf` of `{ const, title }` (names), the titles being
//! what the page shows.

use super::scenario::{
    mach_range, Scenario, FUEL_STAGES, MAX_SCHEDULE_ENTRIES, MAX_STEPS, MAX_WORK, SCENARIO_RANGES,
    SCENARIO_VERSION,
};
use crate::control::schedule::MAX_DESIGN_POINTS;
use crate::control::{DesignAltitude, DesignModel, LqrWeights};
use crate::engine::params::PARAM_RANGES;
use crate::engine::EngineKind;
use crate::error::shown;
use crate::physics::atmosphere::Atmosphere;
use crate::physics::thermo::GasModel;
use crate::range::{Bound, Range};
use crate::vehicle::TrimKind;
use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde_json::{json, Value};
use std::borrow::Cow;

/// The schema [`scenario_schema`] generates, as committed in docs/scenario.schema.json (the
/// text `aeroprop schema` prints): what the wasm module hands the page, so that it need not
/// carry the generator. The test `the_committed_schema_is_current` (tests/schema.rs) fails
/// when a declaration changes without `aeroprop schema > docs/scenario.schema.json`.
pub const SCENARIO_SCHEMA_JSON: &str = include_str!("../../../docs/scenario.schema.json");

/// The JSON Schema of a scenario, with every declared range, unit, default and choice.
pub fn scenario_schema() -> Value {
    let generator = schemars::generate::SchemaSettings::draft2020_12()
        .with(|s| s.inline_subschemas = true)
        .into_generator();
    let mut schema = generator.into_root_schema_for::<Scenario>().to_value();
    for range in declared() {
        let described = Declared {
            min: outer_bound(range.min, range.path, End::Min),
            max: outer_bound(range.max, range.path, End::Max),
            min_field: field_of(range.min),
            max_field: field_of(range.max),
            unit: range.unit,
            integer: range.integer,
        };
        apply(&mut schema, range.path, |node| described.write(node));
    }
    // The engine parameters are named by their fields.
    if let Some(Value::Object(params)) = schema.pointer_mut("/properties/engine_params/properties")
    {
        for (name, node) in params.iter_mut() {
            if node.get("title").is_none() {
                set(node, "title", json!(title_of(name)));
            }
        }
    }
    let (ranges, (min, max)) = mach_ranges_by_engine();
    apply(&mut schema, "initial.mach", |node| {
        set(node, "minimum", json!(min));
        set(node, "maximum", json!(max));
        set(
            node,
            "x-range-by",
            json!({ "field": "engine", "ranges": ranges }),
        );
        let list: Vec<String> = ranges
            .iter()
            .map(|(name, r)| format!("{} to {} with {name}", r[0], r[1]))
            .collect();
        append(
            node,
            &format!("The range depends on the engine: {}.", list.join(", ")),
        );
    });
    apply(&mut schema, "version", |node| {
        strip_integer_bounds(node);
        set(node, "const", json!(SCENARIO_VERSION));
    });
    apply(&mut schema, "fuel_steps[].stage", |node| {
        strip_integer_bounds(node);
        set(node, "minimum", json!(FUEL_STAGES[0]));
        set(node, "maximum", json!(FUEL_STAGES[FUEL_STAGES.len() - 1]));
    });
    for list in ["fuel_steps", "elevator_disturbances"] {
        let found = apply(&mut schema, list, |node| {
            set(node, "maxItems", json!(MAX_SCHEDULE_ENTRIES));
            append(node, &format!("At most {MAX_SCHEDULE_ENTRIES} entries."));
        });
        debug_assert_eq!(found, 1, "{list} is in the schema");
    }
    apply(&mut schema, "dt_s", |node| {
        append(
            node,
            &format!(
                "At most {MAX_STEPS} steps (duration_s / dt_s); and the work budget: steps x \
                 models (coupling) x combustor cells (engine_params.combustor_cells, 1 for the \
                 Parker fit) at most {}.",
                shown(MAX_WORK)
            ),
        );
    });
    tidy(&mut schema);
    schema
}

/// Doc comments' line breaks out of the descriptions (a paragraph break stays), and a title
/// for every choice (a variant's doc comment when it has none).
fn tidy(node: &mut Value) {
    match node {
        Value::Object(map) => {
            if let Some(Value::String(text)) = map.get_mut("description") {
                *text = text
                    .split("\n\n")
                    .map(|paragraph| paragraph.replace('\n', " "))
                    .collect::<Vec<_>>()
                    .join("\n\n");
            }
            if map.contains_key("const") && !map.contains_key("title") {
                if let Some(description) = map.remove("description") {
                    map.insert("title".into(), description);
                }
            }
            map.values_mut().for_each(tidy);
        }
        Value::Array(items) => items.iter_mut().for_each(tidy),
        _ => {}
    }
}

/// A range as the schema writes it.
struct Declared {
    min: f64,
    max: f64,
    min_field: Option<&'static str>,
    max_field: Option<&'static str>,
    unit: &'static str,
    /// Bounds written as whole numbers.
    integer: bool,
}

impl Declared {
    fn write(&self, node: &mut Value) {
        let number = |v: f64| {
            if self.integer {
                json!(v as i64)
            } else {
                json!(v)
            }
        };
        set(node, "minimum", number(self.min));
        set(node, "maximum", number(self.max));
        if !self.unit.is_empty() {
            set(node, "x-unit", json!(self.unit));
        }
        let mut limits = Vec::new();
        if let Some(field) = self.min_field {
            set(node, "x-minimum-field", json!(field));
            limits.push(format!("at least {field}"));
        }
        if let Some(field) = self.max_field {
            set(node, "x-maximum-field", json!(field));
            limits.push(format!("at most {field}"));
        }
        if !limits.is_empty() {
            append(node, &format!("Also {}.", limits.join(" and ")));
        }
    }
}

fn field_of(bound: Bound) -> Option<&'static str> {
    match bound {
        Bound::At(_) => None,
        Bound::Field(name) => Some(name),
    }
}

/// Which end of a range a bound is.
#[derive(Clone, Copy)]
enum End {
    Min,
    Max,
}

fn end_of(range_min: Bound, range_max: Bound, end: End) -> Bound {
    match end {
        End::Min => range_min,
        End::Max => range_max,
    }
}

/// The outer value of a scenario bound: a number, or the same end of the range of the field
/// it names (a sibling of `path`, else a top-level field). NaN for a name with no range (the
/// tests check that every bound resolves).
fn outer_bound(bound: Bound, path: &str, end: End) -> f64 {
    let name = match bound {
        Bound::At(v) => return v,
        Bound::Field(name) => name,
    };
    let sibling = match path.rsplit_once('.') {
        Some((parent, _)) => format!("{parent}.{name}"),
        None => name.to_string(),
    };
    let named = |p: &str| declared().find(|r| r.path == p);
    match named(&sibling).or_else(|| named(name)) {
        Some(range) => outer_bound(end_of(range.min, range.max, end), range.path, end),
        None => f64::NAN,
    }
}

/// Every declared range: the scenario's own fields', then the engine parameters'.
fn declared() -> impl Iterator<Item = &'static Range> {
    SCENARIO_RANGES
        .iter()
        .chain(PARAM_RANGES.iter().map(|p| &p.range))
}

/// `"isolator_height_m"` -> `"isolator height"`: the name without its unit suffix.
fn title_of(name: &str) -> String {
    let name = name.trim_end_matches("[]");
    let stem = ["_j_kg_k", "_j_kg", "_m2", "_m", "_k", "_s"]
        .iter()
        .find_map(|suffix| name.strip_suffix(suffix))
        .unwrap_or(name);
    stem.replace('_', " ")
}

/// Applies `f` to every schema node at `path` (`a.b[].c`), through the branches of `oneOf`,
/// `anyOf` and `allOf` and through `items` and `prefixItems`. Answers how many it found.
fn apply(schema: &mut Value, path: &str, mut f: impl FnMut(&mut Value)) -> usize {
    let parts: Vec<&str> = path.split('.').collect();
    visit(schema, &parts, &mut f)
}

fn visit(node: &mut Value, path: &[&str], f: &mut dyn FnMut(&mut Value)) -> usize {
    let Some((first, rest)) = path.split_first() else {
        f(node);
        return 1;
    };
    let mut found = 0;
    for key in ["oneOf", "anyOf", "allOf"] {
        if let Some(Value::Array(branches)) = node.get_mut(key) {
            for branch in branches {
                found += visit(branch, path, f);
            }
        }
    }
    let (name, items) = match first.strip_suffix("[]") {
        Some(stem) => (stem, true),
        None => (*first, false),
    };
    let Some(child) = node.get_mut("properties").and_then(|p| p.get_mut(name)) else {
        return found;
    };
    if !items {
        return found + visit(child, rest, f);
    }
    if let Some(Value::Array(each)) = child.get_mut("prefixItems") {
        for item in each {
            found += visit(item, rest, f);
        }
    }
    if let Some(item @ Value::Object(_)) = child.get_mut("items") {
        found += visit(item, rest, f);
    }
    found
}

fn set(node: &mut Value, key: &str, value: Value) {
    if let Value::Object(map) = node {
        map.insert(key.to_string(), value);
    }
}

/// Adds a sentence to a node's description.
fn append(node: &mut Value, sentence: &str) {
    let text = match node.get("description").and_then(Value::as_str) {
        Some(text) => format!("{text} {sentence}"),
        None => sentence.to_string(),
    };
    set(node, "description", json!(text));
}

/// schemars bounds an unsigned integer by its type (0..255 for a u8); the declared choices
/// replace that.
fn strip_integer_bounds(node: &mut Value) {
    if let Value::Object(map) = node {
        map.remove("minimum");
        map.remove("maximum");
    }
}

/// A schema of named choices: `oneOf` of `{ const, title }`, with the default.
fn choices<T: serde::Serialize + Default>(description: &str, titled: &[(T, &str)]) -> Schema {
    let one_of: Vec<Value> = titled
        .iter()
        .map(|(value, title)| json!({ "const": crate::names::name(value), "title": title }))
        .collect();
    json_schema!({
        "type": "string",
        "description": description,
        "oneOf": one_of,
        "default": crate::names::name(&T::default()),
    })
}

// The choices of the core's enums defined outside the scenario (their modules carry no
// schema derive). Each list is guarded by a match: a new variant fails to compile here until
// it is listed.

fn engine_kinds() -> [EngineKind; 2] {
    let all = [EngineKind::OneD, EngineKind::ParkerFit];
    for kind in all {
        match kind {
            EngineKind::OneD | EngineKind::ParkerFit => {}
        }
    }
    all
}

impl JsonSchema for EngineKind {
    fn schema_name() -> Cow<'static, str> {
        "EngineKind".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        let [one_d, fit] = engine_kinds();
        choices(
            "The engine model.",
            &[
                (one_d, "one-dimensional scramjet"),
                (fit, "Parker thrust fit"),
            ],
        )
    }
}

impl JsonSchema for Atmosphere {
    fn schema_name() -> Cow<'static, str> {
        "Atmosphere".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        for a in [Atmosphere::Us76, Atmosphere::Exponential] {
            match a {
                Atmosphere::Us76 | Atmosphere::Exponential => {}
            }
        }
        choices(
            "The atmosphere model: U.S. Standard Atmosphere 1976 (0-86 km), or an exponential \
             density law with the US76 temperature.",
            &[
                (Atmosphere::Us76, "US Standard 1976"),
                (Atmosphere::Exponential, "exponential density"),
            ],
        )
    }
}

impl JsonSchema for TrimKind {
    fn schema_name() -> Cow<'static, str> {
        "TrimKind".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        for k in [TrimKind::Full, TrimKind::FixedFuel] {
            match k {
                TrimKind::Full | TrimKind::FixedFuel => {}
            }
        }
        choices(
            "How the operating point is trimmed.",
            &[
                (TrimKind::FixedFuel, "fixed fuel (given φ1)"),
                (TrimKind::Full, "full (solve φ1)"),
            ],
        )
    }
}

impl JsonSchema for GasModel {
    fn schema_name() -> Cow<'static, str> {
        "GasModel".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        for g in [GasModel::ThermallyPerfect, GasModel::CaloricallyPerfect] {
            match g {
                GasModel::ThermallyPerfect | GasModel::CaloricallyPerfect => {}
            }
        }
        choices(
            "The gas the engine is computed with.",
            &[
                (GasModel::ThermallyPerfect, "thermally perfect"),
                (GasModel::CaloricallyPerfect, "calorically perfect"),
            ],
        )
    }
}

/// The controller's state, in the order of `q_diag`: (symbol, meaning).
const Q_STATES: [(&str, &str); 6] = [
    ("V", "velocity, m/s"),
    ("α", "angle of attack, rad"),
    ("h", "altitude, m"),
    ("θ", "pitch angle, rad"),
    ("q", "pitch rate, rad/s"),
    ("w", "altitude-error integral, m·s"),
];

/// The choice of the LQR design model, titled as the page shows it.
fn design_model_schema() -> Value {
    for d in [DesignModel::Airframe, DesignModel::WithEngine] {
        match d {
            DesignModel::Airframe | DesignModel::WithEngine => {}
        }
    }
    let mut schema = choices(
        "The linear model the gains are designed on. airframe (the paper's, section 3.1): \
         thrust and thrust moment frozen at trim, the controller knows none of the engine's \
         slopes; with-engine: the engine's dT/dV, dT/dα, dT/dh and thrust moment in the \
         design model. Either design is flown on both the coupled and uncoupled vehicle.",
        &[
            (DesignModel::Airframe, "airframe only (paper)"),
            (DesignModel::WithEngine, "airframe with engine"),
        ],
    )
    .to_value();
    set(&mut schema, "title", json!("Design model"));
    schema
}

/// The initial Mach's range per engine, by the engine's name, and the widest of them.
fn mach_ranges_by_engine() -> (serde_json::Map<String, Value>, (f64, f64)) {
    let engines = engine_kinds();
    let ranges = engines
        .iter()
        .map(|&engine| {
            let (min, max) = mach_range(engine);
            (crate::names::name(&engine), json!([min, max]))
        })
        .collect();
    let widest = engines
        .iter()
        .map(|&e| mach_range(e))
        .fold((f64::MAX, f64::MIN), |(lo, hi), (a, b)| {
            (lo.min(a), hi.max(b))
        });
    (ranges, widest)
}

/// `controller.schedule`: the design Mach numbers (each within the initial Mach's range with
/// the scenario's engine) and the altitude law of their trims.
fn schedule_schema() -> Value {
    let (ranges, (min, max)) = mach_ranges_by_engine();
    // Every altitude law is listed below: a new one fails to compile here until it is.
    for a in [DesignAltitude::ConstantQ, DesignAltitude::Initial] {
        match a {
            DesignAltitude::ConstantQ | DesignAltitude::Initial => {}
        }
    }
    let mut altitude = choices(
        "The altitude of each design's trim: where the design Mach has the initial trim's \
         dynamic pressure (the corridor of a constant-q climb), or the initial altitude.",
        &[
            (DesignAltitude::ConstantQ, "constant dynamic pressure"),
            (DesignAltitude::Initial, "the initial altitude"),
        ],
    )
    .to_value();
    set(&mut altitude, "title", json!("Design altitude"));
    json!({
        "type": "object",
        "title": "Gain schedule",
        "description": "LQR designs at trims along the corridor, one per design Mach (trimmed as \
                        the initial point is: its kind and fuel), the gains interpolated \
                        linearly in the flight Mach and held beyond the first and last design; \
                        flown in the velocity form (docs/controller.md). Absent: the gains of \
                        the initial trim, held.",
        "additionalProperties": false,
        "required": ["mach"],
        "properties": {
            "mach": {
                "type": "array",
                "title": "Design Mach numbers",
                "description": format!(
                    "Strictly ascending, {MAX_DESIGN_POINTS} at most; each within the initial \
                     Mach's range with the engine."
                ),
                "minItems": 1,
                "maxItems": MAX_DESIGN_POINTS,
                "items": {
                    "type": "number",
                    "title": "Design Mach",
                    "description": "A design point's flight Mach number. The range depends on \
                                    the engine, as the initial Mach's does.",
                    "minimum": min,
                    "maximum": max,
                    "x-range-by": { "field": "engine", "ranges": ranges },
                },
            },
            "altitude": altitude,
        },
    })
}

impl JsonSchema for LqrWeights {
    fn schema_name() -> Cow<'static, str> {
        "LqrWeights".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        let defaults = LqrWeights::default();
        let states: Vec<Value> = Q_STATES
            .iter()
            .zip(defaults.q_diag)
            .map(|((symbol, meaning), default)| {
                json!({
                    "type": "number",
                    "title": format!("Q {symbol}"),
                    "description": format!("weight on {meaning}"),
                    "default": default,
                })
            })
            .collect();
        json_schema!({
            "type": "object",
            "description": "Diagonal state weights Q on [V, alpha, h, theta, q, w] (SI units, \
                            rad; w is the integral of the altitude error) and the elevator \
                            weight R (per rad^2), eq. (8). Weights with no stabilising solution \
                            are refused at `controller`.",
            "additionalProperties": false,
            "properties": {
                "q_diag": {
                    "type": "array",
                    "title": "Q",
                    "prefixItems": states,
                    "items": false,
                    "minItems": 6,
                    "maxItems": 6,
                    "default": defaults.q_diag,
                },
                "r": {
                    "type": "number",
                    "title": "R",
                    "description": "weight on the elevator deflection δe",
                    "default": defaults.r,
                },
                "design_model": design_model_schema(),
                "schedule": schedule_schema(),
            },
            "default": defaults,
        })
    }
}

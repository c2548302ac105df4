//! The browser binding: a thin skin over the core's one door, [`crate::api`] (it imports
//! nothing else of the crate).
//!
//! Inputs cross as JSON text, parsed by serde_json exactly as the command line parses them, so
//! unknown or misspelt fields are rejected the same way (serde-wasm-bindgen's object reader
//! skips fields it does not know). Outputs cross as plain JS objects (serde-wasm-bindgen).
//! Every function returns `{ ok: value }` or `{ error: message }`: errors are values across the
//! boundary, never traps or exceptions the page could forget to catch.

use crate::api::{self, Error, Run, Simulation};
use js_sys::{Array, Float64Array, Object, Reflect};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// The success shape `{ ok: value }`; failures are built by [`error_value`].
#[derive(Serialize)]
struct Answer<T: Serialize> {
    ok: T,
}

/// The answer to `json` parsed as a `Q` (named `what` in errors), by `report`.
fn answer_query<Q: serde::de::DeserializeOwned, T: Serialize>(
    what: &str,
    json: &str,
    report: impl FnOnce(&Q) -> Result<T, Error>,
) -> JsValue {
    answer(api::parse::<Q>(what, json).and_then(|q| report(&q)))
}

fn answer<T: Serialize>(result: Result<T, Error>) -> JsValue {
    match result {
        Ok(value) => Answer { ok: value }
            .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
            .unwrap_or_else(|e| {
                error_value(&Error::Internal(format!("serialising the answer: {e}")))
            }),
        Err(e) => error_value(&e),
    }
}

/// `{ error: message, kind, field?, reason }` ([`api::ErrorAnswer`], the object
/// `aeroprop --error-format json` prints): the field, when the error names one, lets the page
/// put the reason next to the input it concerns; the kind sorts it (invalid-input, infeasible,
/// did-not-converge, internal) without reading the message.
fn error_value(e: &Error) -> JsValue {
    let answer = e.answer();
    answer
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        // Serialising four strings cannot fail; if it ever did, the message alone still says what.
        .unwrap_or_else(|_| {
            let out = Object::new();
            set(&out, "error", &JsValue::from_str(&answer.error));
            out.into()
        })
}

/// `{ ok: value }` for a value built by hand.
fn ok_value(value: JsValue) -> JsValue {
    let out = Object::new();
    set(&out, "ok", &value);
    out.into()
}

fn set(target: &Object, key: &str, value: &JsValue) {
    // Reflect::set only fails on a frozen or non-object target, never on a fresh Object.
    let _ = Reflect::set(target, &JsValue::from_str(key), value);
}

/// `trim` as on the command line; `query` has the fields of [`api::OperatingPointQuery`].
#[wasm_bindgen]
pub fn trim(query_json: &str) -> JsValue {
    answer_query("trim query", query_json, api::trim_report)
}

/// `linearize` as on the command line.
#[wasm_bindgen]
pub fn linearize(query_json: &str) -> JsValue {
    answer_query("linearize query", query_json, api::linearization_report)
}

/// The crate version, so the page can show which core it runs.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// The numeric result columns (`{name, unit, symbol, description}` in output order), so that
/// the page reads names and units from the core.
#[wasm_bindgen]
pub fn columns() -> JsValue {
    answer(Ok(api::COLUMNS))
}

/// The string result columns (`{name, description, categories}`, `mode` and `protection`),
/// their categories in the order a plot stacks them.
#[wasm_bindgen(js_name = categoryColumns)]
pub fn category_columns() -> JsValue {
    answer(Ok(api::CATEGORY_COLUMNS))
}

/// The names of the paper's cases.
#[wasm_bindgen(js_name = presetNames)]
pub fn preset_names() -> JsValue {
    answer(Ok(api::PRESET_NAMES))
}

/// A preset's scenario, as the JSON text a user would write (`aeroprop preset NAME`).
#[wasm_bindgen]
pub fn preset(name: &str) -> JsValue {
    answer(
        api::preset(name)
            .map(|s| s.to_json())
            .ok_or_else(|| Error::invalid("preset", format!("'{name}' is not one"))),
    )
}

/// Parses and range-checks scenario JSON, and trims and designs the controller as a run would
/// ([`api::check_scenario`]); answers the normalised scenario (defaults filled in).
#[wasm_bindgen(js_name = checkScenario)]
pub fn check_scenario(scenario_json: &str) -> JsValue {
    answer(api::check_scenario(scenario_json))
}

/// A scenario that has been run: its result stays here so the page can ask for an engine
/// profile at any sample, or for the CSV, without running it again.
#[wasm_bindgen]
pub struct SimulationHandle {
    simulation: Simulation,
    runs: Vec<Run>,
    /// The flown loops, analysed on the first ask (margins and responses share it).
    loops: std::cell::OnceCell<Result<api::LoopAnalysis, Error>>,
}

/// Trims, designs the controller and runs every model the scenario asks for. Answers
/// `{ ok: SimulationHandle }` or `{ error, field? }`.
#[wasm_bindgen]
pub fn simulate(scenario_json: &str) -> JsValue {
    match SimulationHandle::from_json(scenario_json) {
        Ok(handle) => ok_value(handle.into()),
        Err(e) => error_value(&e),
    }
}

impl SimulationHandle {
    /// What `simulate` does, as a Rust result (for the binding's own tests).
    pub fn from_json(scenario_json: &str) -> Result<SimulationHandle, Error> {
        let (simulation, runs) = api::simulate(scenario_json, None)?;
        Ok(SimulationHandle {
            simulation,
            runs,
            loops: std::cell::OnceCell::new(),
        })
    }
}

impl SimulationHandle {
    fn loop_analysis(&self) -> Result<&api::LoopAnalysis, Error> {
        self.loops
            .get_or_init(|| self.simulation.loop_analysis())
            .as_ref()
            .map_err(Clone::clone)
    }
}

#[wasm_bindgen]
impl SimulationHandle {
    /// `{ name, trim, controller, runs }`, the shape of `aeroprop run --format json`, each
    /// run as [`run_to_js`] builds it.
    pub fn result(&self) -> JsValue {
        let report = api::run_report(&self.simulation, &[]);
        let out = match report.serialize(&serde_wasm_bindgen::Serializer::json_compatible()) {
            Ok(v) => Object::from(v),
            Err(e) => return error_value(&Error::Internal(format!("serialising the answer: {e}"))),
        };
        let runs = Array::new();
        for run in &self.runs {
            runs.push(&run_to_js(run));
        }
        set(&out, "runs", &runs);
        out.into()
    }

    /// The engine's report and axial profile (x_m, p_Pa, mach, T_K, Tt_K) at sample `sample`
    /// of run `run` (0-based, in the order of `result().runs`).
    pub fn profile(&self, run: usize, sample: usize) -> JsValue {
        let Some(r) = self.runs.get(run) else {
            return error_value(&Error::invalid("run", format!("{run} is not a run index")));
        };
        answer(api::profile_report(&self.simulation, r, sample))
    }

    /// The three engine parameters whose 1 % moves the margin most at sample `sample` of run
    /// `run` ([`api::closure_effects_at`]), `[{name, d_margin_per_percent}]`.
    #[wasm_bindgen(js_name = closureEffects)]
    pub fn closure_effects(&self, run: usize, sample: usize) -> JsValue {
        let Some(r) = self.runs.get(run) else {
            return error_value(&Error::invalid("run", format!("{run} is not a run index")));
        };
        answer(api::closure_effects_at(&self.simulation, r, sample))
    }

    /// The controller and the flown loops' margins (`aeroprop margins` of the scenario).
    pub fn margins(&self) -> JsValue {
        answer(
            self.loop_analysis()
                .map(|a| api::margins_from(&self.simulation, a)),
        )
    }

    /// The flown loops' frequency responses for a Bode plot, `{coupled, uncoupled}`, each
    /// `{omega_rad_s, magnitude_db, phase_deg}`.
    #[wasm_bindgen(js_name = loopResponses)]
    pub fn loop_responses(&self) -> JsValue {
        answer(self.loop_analysis().and_then(api::loop_responses_from))
    }

    /// The sample the views show after this run (an index into the longest run): the one
    /// nearest to `chosen_s` (the instant chosen before, kept across edits), or two thirds into
    /// the run for `undefined` ([`api::instant_sample`]).
    #[wasm_bindgen(js_name = instantSample)]
    pub fn instant_sample(&self, chosen_s: Option<f64>) -> JsValue {
        answer(api::instant_sample(&self.runs, chosen_s))
    }

    /// Each run's trajectory on the corridor's plane, `[{model, t_s, mach, q_pa,
    /// altitude_m}]` ([`api::corridor_paths`]).
    #[wasm_bindgen(js_name = corridorPaths)]
    pub fn corridor_paths(&self) -> JsValue {
        answer(Ok(api::corridor_paths(&self.simulation, &self.runs)))
    }

    /// Each run's path against an operability map's unstart boundary (`{alpha_deg,
    /// phi1_unstart}` or `{phi2, phi1_unstart}`, as the map gives it) and the boundary at the
    /// trim point ([`api::map_paths`]); `boundary_phi1` crosses as a Float64Array (NaN: none).
    #[wasm_bindgen(js_name = mapPaths)]
    pub fn map_paths(&self, boundary_json: &str) -> JsValue {
        let report = api::parse("boundary", boundary_json)
            .and_then(|b| api::map_paths(&self.simulation, &self.runs, &b));
        let report = match report {
            Ok(report) => report,
            Err(e) => return error_value(&e),
        };
        let paths = Array::new();
        for path in &report.paths {
            let meta = serde_json::json!({ "model": path.model, "first_above": path.first_above });
            let out = match meta.serialize(&serde_wasm_bindgen::Serializer::json_compatible()) {
                Ok(v) => Object::from(v),
                Err(e) => return error_value(&Error::Internal(format!("serialising: {e}"))),
            };
            set(
                &out,
                "boundary_phi1",
                &Float64Array::from(&path.boundary_phi1[..]).into(),
            );
            paths.push(&out);
        }
        let trim = match report
            .trim
            .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        {
            Ok(v) => v,
            Err(e) => return error_value(&Error::Internal(format!("serialising: {e}"))),
        };
        let out = Object::new();
        set(&out, "trim", &trim);
        set(&out, "paths", &paths);
        ok_value(out.into())
    }

    /// The runs as CSV, byte for byte what `aeroprop run --format csv` prints.
    pub fn csv(&self) -> String {
        api::runs_csv(&self.runs)
    }
}

/// `aeroprop margins`: the scenario's controller and the margins of each flown loop.
#[wasm_bindgen]
pub fn margins(scenario_json: &str) -> JsValue {
    answer(api::margins_report(scenario_json))
}

/// One evaluation of the scramjet (`aeroprop engine`): query as [`api::EngineQuery`].
#[wasm_bindgen]
pub fn engine(query_json: &str) -> JsValue {
    answer_query("engine query", query_json, api::engine_report)
}

/// The engine's duct from an isolator-entrance state (`aeroprop engine-duct`).
#[wasm_bindgen(js_name = engineDuct)]
pub fn engine_duct(query_json: &str) -> JsValue {
    answer_query("engine-duct query", query_json, api::engine_duct_report)
}

/// The quasi-one-dimensional solver on a user's duct (`aeroprop duct`).
#[wasm_bindgen]
pub fn duct(problem_json: &str) -> JsValue {
    answer_query("duct input", problem_json, api::duct_report)
}

/// A general continuous-time LQR problem (`aeroprop lqr`).
#[wasm_bindgen]
pub fn lqr(problem_json: &str) -> JsValue {
    answer_query("lqr input", problem_json, api::lqr_report)
}

/// The flight corridor (`aeroprop corridor`): a [`api::CorridorQuery`] as JSON (`{}`: the
/// default corridor), computed one cell after another (a worker runs it off the page's thread).
#[wasm_bindgen]
pub fn corridor(query_json: &str) -> JsValue {
    answer_query("corridor query", query_json, |q| api::corridor(q, None))
}

/// A corridor's cells as CSV, byte for byte `aeroprop corridor --format csv`.
#[wasm_bindgen(js_name = corridorCsv)]
pub fn corridor_csv(query_json: &str) -> JsValue {
    answer_query("corridor query", query_json, |q| {
        api::corridor(q, None).map(|r| api::corridor_csv(&r))
    })
}

/// The engine's operability map over (alpha, phi1) at one flight condition (`aeroprop map`):
/// query `{mach, altitude_m, phi2?, alpha_deg?: [a0, a1, n], phi1?: [p0, p1, n],
/// engine_params?}`; answer `{alpha_deg, phi1, margin: [[..]] (rows of phi1), mode,
/// boundary: {alpha_deg, phi1_unstart}, in_table, failed_cells}`.
#[wasm_bindgen(js_name = operabilityMap)]
pub fn operability_map(query_json: &str) -> JsValue {
    answer_query("map query", query_json, api::map)
}

/// A run in the shape `aeroprop run --format json` writes it (`{model, columns, events,
/// stopped, engine_evaluations}`, `mode` a column of strings), the numeric columns as
/// Float64Arrays (NaN where the model does not compute a quantity; JSON writes null).
fn run_to_js(run: &Run) -> JsValue {
    let out = Object::new();
    let meta = serde_json::json!({
        "model": run.model,
        "events": run.events,
        "stopped": run.stopped,
        "engine_evaluations": run.engine_evaluations,
    });
    if let Ok(v) = meta.serialize(&serde_wasm_bindgen::Serializer::json_compatible()) {
        let meta = Object::from(v);
        for key in ["model", "events", "stopped", "engine_evaluations"] {
            set(
                &out,
                key,
                &Reflect::get(&meta, &JsValue::from_str(key)).unwrap_or(JsValue::NULL),
            );
        }
    }
    let columns = Object::new();
    for (name, values) in run.columns.numeric() {
        set(&columns, name, &Float64Array::from(values).into());
    }
    for (name, texts) in run.columns.categories() {
        let names = Array::new();
        for text in texts {
            names.push(&text.map_or(JsValue::NULL, |t| JsValue::from_str(&t)));
        }
        set(&columns, name, &names);
    }
    set(&out, "columns", &columns);
    out.into()
}

/// The scenario format's JSON Schema (`aeroprop schema`): every field's type, range, unit,
/// default, choices and description, from which the page builds its editor.
///
/// The module carries the schema as the JSON `aeroprop schema` prints, committed as
/// docs/scenario.schema.json (a native test keeps it current), rather than the generator:
/// schemars' builder would be most of the module's size for one call at start-up. It is
/// carried without the indentation ([`SCHEMA_TEXT`]): the same value parsed, 35 % fewer bytes.
#[wasm_bindgen(js_name = scenarioSchema)]
pub fn scenario_schema() -> JsValue {
    let text = std::str::from_utf8(&SCHEMA_TEXT).unwrap_or_default();
    match js_sys::JSON::parse(text) {
        Ok(schema) => ok_value(schema),
        Err(_) => error_value(&Error::Internal(
            "the committed scenario schema is not JSON".into(),
        )),
    }
}

/// [`api::SCENARIO_SCHEMA_JSON`] without the whitespace between its tokens, made when the
/// module is compiled.
static SCHEMA_TEXT: [u8; SCHEMA_LEN] = without_whitespace(api::SCENARIO_SCHEMA_JSON.as_bytes());
const SCHEMA_LEN: usize = length_without_whitespace(api::SCENARIO_SCHEMA_JSON.as_bytes());

/// Whether JSON text's byte `b` is kept, and the string state after it: (inside a string, the
/// byte after a backslash).
const fn json_byte(b: u8, state: (bool, bool)) -> (bool, (bool, bool)) {
    let (in_string, escaped) = state;
    let kept = in_string || !matches!(b, b' ' | b'\n' | b'\r' | b'\t');
    let next = if !in_string {
        (b == b'"', false)
    } else if escaped {
        (true, false)
    } else {
        (b != b'"', b == b'\\')
    };
    (kept, next)
}

const fn length_without_whitespace(text: &[u8]) -> usize {
    let (mut i, mut n, mut state) = (0, 0, (false, false));
    while i < text.len() {
        let (kept, next) = json_byte(text[i], state);
        n += kept as usize;
        state = next;
        i += 1;
    }
    n
}

const fn without_whitespace<const N: usize>(text: &[u8]) -> [u8; N] {
    let (mut out, mut i, mut n, mut state) = ([0u8; N], 0, 0, (false, false));
    while i < text.len() {
        let (kept, next) = json_byte(text[i], state);
        if kept {
            out[n] = text[i];
            n += 1;
        }
        state = next;
        i += 1;
    }
    out
}

/// The binding's one ensemble API: an ensemble prepared once per worker
/// ([`api::PreparedEnsemble`]), the spec parsed and checked and the base scenario resolved when
/// it is made (by [`ensemble_prepare`]), not for every run; what needs no spec (the outcomes'
/// table, the CSV of records) is its static functions.
#[wasm_bindgen(js_name = Ensemble)]
pub struct EnsembleHandle(api::PreparedEnsemble);

/// `{ ok: Ensemble }`, or the spec's error `{ error, kind, field?, reason }`: the page's check
/// of a spec, with the handle to run it.
#[wasm_bindgen(js_name = ensemblePrepare)]
pub fn ensemble_prepare(spec_json: &str) -> JsValue {
    match api::prepare_ensemble(spec_json) {
        Ok(prepared) => ok_value(EnsembleHandle(prepared).into()),
        Err(e) => error_value(&e),
    }
}

#[wasm_bindgen(js_class = Ensemble)]
impl EnsembleHandle {
    #[wasm_bindgen(js_name = totalRuns)]
    pub fn total_runs(&self) -> usize {
        self.0.total_runs()
    }

    /// The aggregates of this ensemble's runs (a JSON array of records), every model it runs
    /// included, as `aeroprop ensemble` computes them.
    pub fn aggregates(&self, runs_json: &str) -> JsValue {
        answer(api::ensemble_aggregates_of(&self.0, runs_json))
    }

    /// The fan charts' time grid (s), shared by every run's traces.
    #[wasm_bindgen(js_name = traceTimes)]
    pub fn trace_times(&self) -> Float64Array {
        Float64Array::from(self.0.trace_times())
    }

    /// How a run's traces are laid out: `{ models, signals, points }`, values `[model][signal]
    /// [point]` (the signals are result column names).
    #[wasm_bindgen(js_name = traceLayout)]
    pub fn trace_layout(&self) -> JsValue {
        let models: Vec<String> = api::TRACE_MODELS.iter().map(|&m| api::name(&m)).collect();
        answer(Ok(serde_json::json!({
            "models": models, "signals": api::TRACE_SIGNALS, "points": api::TRACE_POINTS,
        })))
    }

    /// Run `index`: `{ ok: record }`, `{ index, inputs, outcomes, error? }` as in `aeroprop
    /// ensemble`.
    pub fn run(&self, index: usize) -> JsValue {
        answer(self.0.check_index(index).map(|()| self.0.run(index)))
    }

    /// Runs `from..to`: `{ ok: { records, traces } }`, the records as `run` answers them,
    /// and with `traced` their traces one run after another (`traceLayout`) in one
    /// Float64Array (null without).
    #[wasm_bindgen(js_name = runChunk)]
    pub fn run_chunk(&self, from: usize, to: usize, traced: bool) -> JsValue {
        if let Err(e) = self.0.check_index(to.saturating_sub(1)).and_then(|()| {
            (from < to).then_some(()).ok_or_else(|| {
                Error::invalid("from", format!("{from}..{to} is not a range of runs"))
            })
        }) {
            return error_value(&e);
        }
        let mut records = Vec::with_capacity(to - from);
        let mut traces = Vec::with_capacity(if traced {
            (to - from) * api::TRACE_LEN
        } else {
            0
        });
        for index in from..to {
            if traced {
                let (record, trace) = self.0.run_traced(index);
                records.push(record);
                traces.extend_from_slice(&trace);
            } else {
                records.push(self.0.run(index));
            }
        }
        let records = match records.serialize(&serde_wasm_bindgen::Serializer::json_compatible()) {
            Ok(v) => v,
            Err(e) => return error_value(&Error::Internal(format!("serialising: {e}"))),
        };
        let out = Object::new();
        set(&out, "records", &records);
        let traces: JsValue = if traced {
            Float64Array::from(&traces[..]).into()
        } else {
            JsValue::NULL
        };
        set(&out, "traces", &traces);
        ok_value(out.into())
    }

    /// Run `index`'s scenario, normalised (`{ ok: scenario JSON text }`): the page opens it in
    /// its main view when a run is clicked.
    pub fn scenario(&self, index: usize) -> JsValue {
        answer(self.0.scenario(index).map(|s| s.to_json()))
    }

    /// The percentile bands of `runs` runs' traces (one after another, as `runChunk` gives
    /// them): `{ ok: { t_s, percentiles, models: { coupled: { margin: { p: [Float64Array per
    /// percentile], flying: Float64Array } ... } } } }`, NaN where no run is flying.
    pub fn bands(&self, traces: &[f64], runs: usize) -> JsValue {
        let bands = match api::bands(traces, runs) {
            Ok(bands) => bands,
            Err(e) => return error_value(&e),
        };
        let models = Object::new();
        for (m, model) in api::TRACE_MODELS.iter().enumerate() {
            let signals = Object::new();
            for (s, signal) in api::TRACE_SIGNALS.iter().enumerate() {
                let band = &bands[m][s];
                let p = Array::new();
                for values in &band.percentiles {
                    p.push(&Float64Array::from(&values[..]));
                }
                let flying: Vec<f64> = band.flying.iter().map(|&n| n as f64).collect();
                let entry = Object::new();
                set(&entry, "p", &p);
                set(&entry, "flying", &Float64Array::from(&flying[..]));
                set(&signals, signal, &entry);
            }
            set(&models, &api::name(model), &signals);
        }
        let percentiles = Array::new();
        for p in api::BAND_PERCENTILES {
            percentiles.push(&JsValue::from_f64((p * 100.0).round()));
        }
        let out = Object::new();
        set(&out, "t_s", &self.trace_times());
        set(&out, "percentiles", &percentiles);
        set(&out, "models", &models);
        ok_value(out.into())
    }

    /// The ensemble's numeric outcomes (`{name, unit, symbol, description}` in the order of the
    /// CSV and the aggregates), so that the page labels them from the core.
    pub fn outcomes() -> JsValue {
        answer(Ok(api::OUTCOME_COLUMNS))
    }

    /// Records (a JSON array of `run` answers, any order) as CSV, byte for byte `aeroprop
    /// ensemble --format csv` (without its final newline).
    pub fn csv(runs_json: &str) -> JsValue {
        answer(api::ensemble_csv(runs_json))
    }
}

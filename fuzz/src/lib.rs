//! The bodies of the fuzz targets, one function per target, so that the libFuzzer
//! binaries in `fuzz_targets/` are one line each and the committed corpus can be replayed on
//! stable Rust by `tests/corpus.rs`.
//!
//! Every target feeds its bytes to the core exactly as the command line or the page does and
//! asserts, by panicking (which libFuzzer reports as a crash, with the input saved):
//! - nothing panics inside the core;
//! - an answer given with success holds only finite numbers (every `f64` in it, walked by
//!   [`numbers`], not through serde_json, which writes NaN as `null`), and the checks listed at
//!   each target that make a finite answer a right one;
//! - a refusal is an [`aeroprop::Error`] that says something ([`check_error`]).
//!
//! Each iteration stays cheap: inputs are at most a few KiB (`-max_len` in build.sh), and a
//! valid scenario is run only up to a work bound (`Scenario::cut_to_work`).

pub mod engine_input;
pub mod numbers;

use aeroprop::api::{self, LqrProblem, LqrReport};
use aeroprop::engine::single_duct::{self, DuctProblem, DuctSolution};
use aeroprop::engine::EngineKind;
use aeroprop::sim::{Run, Scenario, Simulation};
use aeroprop::Error;
use serde::Serialize;

/// The page's cap on a scenario from a share link (www/share.js `MAX_LINK_BYTES`).
pub const MAX_LINK_BYTES: usize = 64 * 1024;

/// Work (`Scenario::work`: steps x models x combustor cells) one fuzzed scenario may run,
/// 2000 steps of one model with the default 30 cells, about 0.1 s natively. Longer scenarios
/// run a copy cut short (`Scenario::cut_to_work`).
pub const FUZZ_WORK_BUDGET: f64 = 2_000.0 * 30.0;

/// What every refusal must be: a value of the core's error type (the signature sees to that)
/// with a message, and a non-empty field or quantity when it names one.
pub fn check_error(context: &str, e: &Error) {
    assert!(
        !e.to_string().trim().is_empty(),
        "{context}: an error with no message: {e:?}"
    );
    match e {
        Error::InvalidInput { field, reason } => {
            // A key of blanks is named as it is (the user's own key); an empty name is none.
            assert!(
                !field.is_empty(),
                "{context}: InvalidInput names no field: {e:?}"
            );
            assert!(
                !reason.trim().is_empty(),
                "{context}: InvalidInput gives no reason: {e:?}"
            );
        }
        Error::OutOfRange { what, min, max, .. } => {
            assert!(
                !what.trim().is_empty(),
                "{context}: OutOfRange names nothing: {e:?}"
            );
            assert!(
                min <= max,
                "{context}: OutOfRange with an empty range: {e:?}"
            );
        }
        Error::NoConvergence { what, .. } => {
            assert!(
                !what.trim().is_empty(),
                "{context}: NoConvergence names nothing: {e:?}"
            );
        }
        Error::NoStabilisingSolution(_)
        | Error::Infeasible(_)
        | Error::UnstartedAtOperatingPoint(_) => {}
        Error::AtField { field, cause } => {
            assert!(
                !field.is_empty(),
                "{context}: AtField names no field: {e:?}"
            );
            check_error(context, cause);
        }
        // Nothing a user's input may provoke: serialising an answer, reading a stream.
        Error::Internal(why) => panic!("{context}: an internal error: {why}"),
    }
}

/// Panics, naming the paths, when `value` holds a NaN or an infinity, except at paths for
/// which `allowed` says the core documents a NaN ("not computed by this model").
pub fn assert_finite<T: Serialize + ?Sized>(what: &str, value: &T, allowed: &dyn Fn(&str) -> bool) {
    let bad: Vec<(String, f64)> = numbers::non_finite(value)
        .into_iter()
        .filter(|(path, _)| !allowed(path))
        .collect();
    if !bad.is_empty() {
        let shown: Vec<String> = bad
            .iter()
            .take(8)
            .map(|(path, v)| format!("{path} = {v}"))
            .collect();
        panic!(
            "{what}: a success answer with {} non-finite number(s): {}",
            bad.len(),
            shown.join(", ")
        );
    }
}

fn nothing_allowed(path: &str) -> bool {
    std::env::var("EXPLORE_ALLOW")
        .is_ok_and(|v| v.split(',').any(|a| !a.is_empty() && path.ends_with(a)))
    // EXPLORE-TEMP
}

fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// The message of a caught panic (`panic!` with a literal or a format), empty for any other
/// payload: what the corpus replay and the replay example report.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_default()
}

/// A target whose input is a command's JSON query: the bytes as text, read by serde_json (a
/// refusal there is the command line's too: "invalid lqr input: ..."), then `answer`, whose
/// success `check` asserts on and whose refusal must be an error that says something.
fn json_query<Q: serde::de::DeserializeOwned, A>(
    data: &[u8],
    what: &str,
    answer: impl Fn(&Q) -> Result<A, Error>,
    check: impl Fn(&Q, &A),
) {
    let Some(query) = text(data).and_then(|t| serde_json::from_str(t).ok()) else {
        return;
    };
    match answer(&query) {
        Ok(a) => check(&query, &a),
        Err(e) => check_error(what, &e),
    }
}

/// (a) The scenario parser and validator, then the simulation: `Scenario::from_json` (as
/// `aeroprop run` and the page's `simulate` call it); when valid, `Simulation::new` (trim,
/// linearisation, controller design) and the runs, cut to [`FUZZ_WORK_BUDGET`].
///
/// Asserts: a scenario that parses also validates again and `Simulation::new` either refuses
/// it with an error or gives finite trim and controller numbers; every run's columns are
/// finite (except where the Parker fit documents NaN: `margin`, `mdot_air_kg_s_per_m`), of
/// equal length, in increasing time within the duration, and reach the end unless the run
/// says why it stopped.
pub fn scenario(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let scenario = match Scenario::from_json(text) {
        Ok(s) => s,
        Err(e) => return check_error("Scenario::from_json", &e),
    };
    if let Err(e) = scenario.validate() {
        panic!("Scenario::from_json accepted a scenario that validate() refuses: {e}");
    }
    let simulation = match Simulation::new(&scenario) {
        Ok(s) => s,
        Err(e) => return check_error("Simulation::new", &e),
    };
    assert_finite(
        "Simulation::new (trim, controller)",
        &api::run_report(&simulation, &[]),
        &nothing_allowed,
    );
    let Some(bounded) = scenario.cut_to_work(FUZZ_WORK_BUDGET) else {
        return;
    };
    let simulation = if bounded == scenario {
        simulation
    } else {
        // The same initial condition, engine and controller: it trims as the original did.
        match Simulation::new(&bounded) {
            Ok(s) => s,
            Err(e) => panic!(
                "the scenario trimmed, but its copy cut to {} s (same initial condition) \
                 does not: {e}",
                bounded.duration_s
            ),
        }
    };
    let runs = simulation.run_all();
    check_runs(&simulation, &runs);
}

/// The checks on a simulation's runs (see [`scenario`]).
pub fn check_runs(simulation: &Simulation, runs: &[Run]) {
    let s = &simulation.scenario;
    let models = s.coupling.models();
    assert_eq!(runs.len(), models.len(), "one run per model");
    let parker = s.engine == EngineKind::ParkerFit;
    let allowed = |path: &str| {
        parker
            && [".columns.margin", ".columns.mdot_air_kg_s_per_m["]
                .iter()
                .any(|column| path.contains(column))
    };
    assert_finite("the runs", &api::run_report(simulation, runs), &allowed);
    for (run, model) in runs.iter().zip(models) {
        assert_eq!(run.model, model);
        let c = &run.columns;
        let n = c.len();
        for (name, values) in c.numeric() {
            assert_eq!(
                values.len(),
                n,
                "{model:?}: column {name} has {} of {n} samples",
                values.len()
            );
        }
        assert_eq!(c.mode.len(), n, "{model:?}: the mode column's length");
        if run.stopped.is_none() {
            assert!(
                n > 0,
                "{model:?}: a run that did not stop recorded no sample"
            );
        }
        assert!(
            c.t_s.windows(2).all(|w| w[1] > w[0]),
            "{model:?}: t_s is not increasing"
        );
        if let (Some(first), Some(last)) = (c.t_s.first(), c.t_s.last()) {
            assert_eq!(*first, 0.0, "{model:?}: the first sample is not at t = 0");
            let tolerance = 0.5 * s.dt_s + 1e-9;
            assert!(
                *last <= s.duration_s + tolerance,
                "{model:?}: a sample at t = {last} s after duration_s = {} s",
                s.duration_s
            );
            if run.stopped.is_none() {
                assert!(
                    *last >= s.duration_s - tolerance,
                    "{model:?}: the run ends at t = {last} s of {} s and does not say why",
                    s.duration_s
                );
            }
        }
        if let Some(why) = &run.stopped {
            assert!(!why.trim().is_empty(), "{model:?}: stopped with no reason");
        }
        for e in &run.events {
            assert!(e.t_s.is_finite() && e.t_s >= 0.0 && e.t_s <= s.duration_s + 1e-9);
        }
        if parker {
            // The Parker fit computes neither; a number there would be made up.
            assert!(
                c.margin.iter().all(|m| m.is_nan()),
                "a Parker-fit margin that is a number"
            );
        }
    }
}

/// (b) The share link's Rust side. The page decodes `#s=1.<base64url(deflate-raw(JSON))>` in
/// JS (www/share.js: at most [`MAX_LINK_BYTES`], UTF-8, JSON) and hands the text to the wasm
/// `checkScenario`, which answers `Simulation::check(text).map(|s| s.to_json())` (parse,
/// validate, trim and design, without running); the page then reads `JSON.parse(answer).name`
/// and simulates the answer's text.
///
/// Asserts: `to_json` does not panic, its text is JSON with a string `name`, holds only
/// finite numbers, and is a fixed point: it passes the check again as the same scenario and
/// prints the same text (what a link, the editor and a re-shared link all rely on).
pub fn share_link(data: &[u8]) {
    if data.len() > MAX_LINK_BYTES {
        return;
    }
    let Some(text) = text(data) else { return };
    let scenario = match Simulation::check(text) {
        Ok(s) => s,
        Err(e) => return check_error("checkScenario", &e),
    };
    let normalised = scenario.to_json();
    assert_finite("checkScenario", &scenario, &nothing_allowed);
    let value: serde_json::Value = serde_json::from_str(&normalised).unwrap_or_else(|e| {
        panic!("checkScenario answered text that is not JSON ({e}):\n{normalised}")
    });
    assert!(
        value["name"].is_string(),
        "the normalised scenario has no string name"
    );
    let again = Simulation::check(&normalised)
        .unwrap_or_else(|e| panic!("the normalised scenario is refused: {e}\n{normalised}"));
    assert_eq!(
        again, scenario,
        "the normalised scenario reads back as another scenario"
    );
    assert_eq!(
        again.to_json(),
        normalised,
        "normalising twice changes the text"
    );
}

/// (c) `aeroprop lqr`: `LqrProblem` JSON, then `api::lqr_report`.
///
/// Asserts on success: finite K (m x n), P (n x n, symmetric to rounding), n closed-loop
/// eigenvalues all in the open left half plane (the defining property of the stabilising
/// solution), and a relative residual at most [`LQR_RESIDUAL_LIMIT`]: an answer that does not
/// solve the equation is a wrong answer, not a success.
pub fn lqr(data: &[u8]) {
    json_query(data, "lqr_report", api::lqr_report, check_lqr_report);
}

/// Largest relative residual a success answer of `lqr` may have (the solver reaches rounding
/// level, about 1e-15, on well-posed problems).
pub const LQR_RESIDUAL_LIMIT: f64 = 1e-6;

pub fn check_lqr_report(problem: &LqrProblem, report: &LqrReport) {
    assert_finite("lqr_report", report, &nothing_allowed);
    let n = problem.A.len();
    let m = problem.B.first().map_or(0, Vec::len);
    assert_eq!(
        report.K.len(),
        m,
        "K has {} rows, B has {m} columns",
        report.K.len()
    );
    assert!(report.K.iter().all(|r| r.len() == n), "K is not m x n");
    assert_eq!(report.P.len(), n, "P is not n x n");
    assert!(report.P.iter().all(|r| r.len() == n), "P is not n x n");
    let scale = report
        .P
        .iter()
        .flatten()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    for i in 0..n {
        for j in 0..i {
            let d = (report.P[i][j] - report.P[j][i]).abs();
            assert!(
                d <= 1e-8 * scale.max(f64::MIN_POSITIVE),
                "P is not symmetric: ({i}, {j})"
            );
        }
    }
    assert_eq!(
        report.closed_loop_eigenvalues.len(),
        n,
        "closed-loop eigenvalue count"
    );
    for z in &report.closed_loop_eigenvalues {
        assert!(
            z.re < 0.0,
            "a closed-loop eigenvalue {} {:+}i not in the left half plane",
            z.re,
            z.im
        );
    }
    assert!(
        report.residual <= LQR_RESIDUAL_LIMIT,
        "lqr answered with success but a relative residual of {}",
        report.residual
    );
}

/// (d) `aeroprop duct`: `DuctProblem` JSON on stdin, then `solve_duct`.
///
/// Asserts on success: finite arrays of one length; on the user's grid when not choked
/// (ending at the sonic point, inside the duct, when choked); Mach, p, T > 0 and pt >= p.
pub fn duct(data: &[u8]) {
    json_query(
        data,
        "solve_duct",
        single_duct::solve_duct,
        check_duct_solution,
    );
}

pub fn check_duct_solution(problem: &DuctProblem, s: &DuctSolution) {
    assert_finite("solve_duct", s, &nothing_allowed);
    let n = s.x_m.len();
    for (name, v) in [
        ("mach", &s.mach),
        ("p_Pa", &s.p_pa),
        ("T_K", &s.t_k),
        ("pt_Pa", &s.pt_pa),
    ] {
        assert_eq!(v.len(), n, "{name} has {} values, x_m {n}", v.len());
    }
    assert!(n >= 1, "an answer with no station");
    let (x0, x1) = (problem.x_m[0], problem.x_m[problem.x_m.len() - 1]);
    if s.choked {
        assert!(n <= problem.x_m.len() + 1, "more stations than the grid");
        assert!(
            s.x_m.iter().all(|x| (x0..=x1).contains(x)),
            "a station outside the duct"
        );
        assert!(s.x_m.windows(2).all(|w| w[1] >= w[0]), "x_m goes backwards");
    } else {
        assert_eq!(s.x_m, problem.x_m, "not choked, yet not on the user's grid");
    }
    for i in 0..n {
        assert!(s.mach[i] > 0.0, "Mach {} at x = {}", s.mach[i], s.x_m[i]);
        assert!(s.p_pa[i] > 0.0, "p = {} Pa at x = {}", s.p_pa[i], s.x_m[i]);
        assert!(s.t_k[i] > 0.0, "T = {} K at x = {}", s.t_k[i], s.x_m[i]);
        assert!(
            s.pt_pa[i] >= s.p_pa[i] * (1.0 - 1e-12),
            "pt {} below p {} at x = {}",
            s.pt_pa[i],
            s.p_pa[i],
            s.x_m[i]
        );
    }
}

/// Magnitude above which a number in an engine answer is not a physical result of any
/// engine (pressures of 1e8 Pa and thrusts of 1e7 N/m are already beyond this vehicle): the
/// symptom of parameters accepted outside their physical range.
pub const ENGINE_PLAUSIBLE_MAGNITUDE: f64 = 1e12;

/// (e) One engine evaluation over its parameter space: [`engine_input::EngineCase`] (the
/// query of `aeroprop engine`) decoded from the bytes (JSON `{"mach", "altitude_m",
/// "alpha_deg", "phi1", ...}` when they start with `{`, a compact binary form otherwise), then
/// [`api::engine_report`], as `aeroprop engine` and the page's engine view call it.
///
/// Asserts on success: every number of the report and the profile finite and below
/// [`ENGINE_PLAUSIBLE_MAGNITUDE`], margin in [0, 1], a positive air mass flow, and profile
/// columns of one length.
pub fn engine(data: &[u8]) {
    let Some(case) = engine_input::decode(data) else {
        return;
    };
    let report = match api::engine_report(&case) {
        Ok(r) => r,
        Err(e) => return check_error("api::engine_report", &e),
    };
    assert_finite("api::engine_report", &report, &nothing_allowed);
    let mut implausible = Vec::new();
    numbers::for_each_number(&report, &mut |path, v| {
        if v.abs() > ENGINE_PLAUSIBLE_MAGNITUDE {
            implausible.push(format!("{path} = {v:e}"));
        }
    });
    assert!(
        implausible.is_empty(),
        "an engine answer with implausible magnitudes: {}",
        implausible
            .iter()
            .take(8)
            .cloned()
            .collect::<Vec<_>>()
            .join(", ")
    );
    if let Some(m) = report.margin {
        assert!((0.0..=1.0).contains(&m), "margin {m} outside [0, 1]");
    }
    if let Some(mdot) = report.mdot_air_kg_s_per_m {
        assert!(mdot > 0.0, "air mass flow {mdot}");
    }
    let profile = &report.profile;
    let n = profile.x_m.len();
    for v in [
        &profile.p_pa,
        &profile.mach,
        &profile.t_k,
        &profile.tt_k,
        &profile.core_area_fraction,
    ] {
        assert_eq!(v.len(), n, "profile columns of different lengths");
    }
}

/// (f) An ensemble spec, as `aeroprop ensemble` and the page's ensemble panel read it:
/// `EnsembleSpec::from_json`, then `PreparedEnsemble::new` (the spec's checks, the base's
/// trim); when prepared, the first and last runs' inputs and scenarios, and run 0 itself when
/// a run's work is within [`FUZZ_WORK_BUDGET`].
///
/// Asserts: a prepared ensemble has 1 to `MAX_RUNS` runs and a finite, positive work per run
/// within the scenario's budget; a run's inputs are finite and its scenario validates (or is
/// refused with an error); run 0's record has outcomes for every model or says why not, and
/// its numbers are finite.
pub fn ensemble_spec(data: &[u8]) {
    use aeroprop::ensemble::{spec::MAX_RUNS, EnsembleSpec, PreparedEnsemble};
    let Some(text) = text(data) else { return };
    let spec = match EnsembleSpec::from_json(text) {
        Ok(s) => s,
        Err(e) => return check_error("EnsembleSpec::from_json", &e),
    };
    let prepared = match PreparedEnsemble::new(spec) {
        Ok(p) => p,
        Err(e) => return check_error("PreparedEnsemble::new", &e),
    };
    let total = prepared.total_runs();
    assert!((1..=MAX_RUNS).contains(&total), "{total} runs prepared");
    let work = prepared.work_per_run();
    let budget = aeroprop::sim::scenario::MAX_WORK;
    assert!(work > 0.0 && work <= budget, "work per run {work}");
    for index in [0, total - 1] {
        match prepared.inputs(index) {
            Ok(inputs) => assert!(inputs.values().all(|v| v.is_finite()), "{inputs:?}"),
            Err(e) => check_error("PreparedEnsemble::inputs", &e),
        }
        match prepared.scenario(index) {
            Ok(s) => assert!(
                s.validate().is_ok(),
                "run {index}'s scenario does not validate"
            ),
            Err(e) => check_error("PreparedEnsemble::scenario", &e),
        }
    }
    if work <= FUZZ_WORK_BUDGET {
        let record = prepared.run(0);
        let models = prepared.models();
        let complete = record.outcomes.len() == models.len();
        assert!(complete || record.error.is_some(), "run 0: {record:?}");
        assert_finite("run 0's outcomes", &record.outcomes, &nothing_allowed);
    }
}

/// (g) `aeroprop ensemble-merge` on up to four report files, given as one input with the
/// files separated by NUL bytes (each parsed as the command reads a file; one that does not
/// parse is refused there, by serde, before the merge).
///
/// Asserts: a merge either refuses with an error or answers every run of the ensemble once,
/// in index order, with the aggregates of those runs (as one process computes them) and only
/// finite numbers in them.
pub fn ensemble_merge(data: &[u8]) {
    use aeroprop::ensemble::{self, aggregates_of, EnsembleReport, PreparedEnsemble};
    let Some(text) = text(data) else { return };
    let mut reports = Vec::new();
    for (k, file) in text.split('\0').take(4).enumerate() {
        match serde_json::from_str::<EnsembleReport>(file) {
            Ok(r) => reports.push((format!("file{k}.json"), r)),
            Err(_) => return,
        }
    }
    let merged = match ensemble::merge(reports) {
        Ok(m) => m,
        Err(e) => return check_error("ensemble::merge", &e),
    };
    let indices: Vec<usize> = merged.runs.iter().map(|r| r.index).collect();
    assert!(
        indices.iter().copied().eq(0..merged.total_runs),
        "merged runs {indices:?} of {}",
        merged.total_runs
    );
    assert!(merged.shard.is_none());
    let prepared = PreparedEnsemble::new(merged.spec.clone())
        .unwrap_or_else(|e| panic!("a merged report's spec is refused: {e}"));
    assert_eq!(
        merged.aggregates,
        aggregates_of(&merged.runs, &prepared.models())
    );
    assert_finite("merged aggregates", &merged.aggregates, &nothing_allowed);
}

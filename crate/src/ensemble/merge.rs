//! Shards' reports combined into the report one process gives (`aeroprop ensemble-merge`).
//! A report says which ensemble it is a part of (its normalised spec) and which part (its
//! `shard`), so that every run can be checked to belong there: reports of different
//! ensembles, a run outside its shard or the ensemble, a model the ensemble does not run,
//! inputs that are not the run's, aggregates that are not the runs', a run twice or missing,
//! are refused naming the report and the field.

use super::{aggregates_of, EnsembleReport, PreparedEnsemble, RunRecord, Shard};
use crate::error::Error;

/// The reports, each with the name it is known by (its file), combined: every run once, in
/// index order, and the aggregates computed from them alone.
pub fn merge(reports: Vec<(String, EnsembleReport)>) -> Result<EnsembleReport, Error> {
    let Some((first_name, first)) = reports.first() else {
        return Err(Error::invalid("reports", "give at least one report"));
    };
    let at = |k: usize, name: &str, field: &str, why: String| {
        Error::invalid(format!("reports[{k}].{field}"), format!("{name}: {why}"))
    };
    let prepared = PreparedEnsemble::new(first.spec.clone())
        .map_err(|e| at(0, first_name, "spec", e.to_string()))?;
    if prepared.spec() != &first.spec {
        let why = "is not normalised (its base the full scenario) as `aeroprop ensemble` writes it";
        return Err(at(0, first_name, "spec", why.into()));
    }
    let total = prepared.total_runs();
    // Which report holds each run, to name both when a run is given twice.
    let mut holder: Vec<Option<usize>> = vec![None; total];
    let mut runs: Vec<RunRecord> = Vec::with_capacity(total);
    for (k, (name, report)) in reports.into_iter().enumerate() {
        let bad = |field: &str, why: String| at(k, &name, field, why);
        if report.spec != *prepared.spec() {
            return Err(bad(
                "spec",
                "is a part of another ensemble than reports[0]".into(),
            ));
        }
        check_report(&prepared, &report).map_err(|(field, why)| bad(&field, why))?;
        for (i, run) in report.runs.iter().enumerate() {
            if let Some(j) = holder[run.index].replace(k) {
                let why = format!("run {} is also in reports[{j}]", run.index);
                return Err(bad(&format!("runs[{i}].index"), why));
            }
        }
        runs.extend(report.runs);
    }
    if let Some(missing) = holder.iter().position(Option::is_none) {
        return Err(Error::invalid(
            "reports",
            format!(
                "hold {} of the ensemble's {total} runs (run {missing} is in none): give every \
                 shard",
                runs.len()
            ),
        ));
    }
    runs.sort_by_key(|r| r.index);
    Ok(EnsembleReport {
        aggregates: aggregates_of(&runs, &prepared.models()),
        runs,
        shard: None,
        total_runs: total,
        spec: prepared.spec().clone(),
    })
}

/// One report against its ensemble: `(field, why)` of the first thing that is not as the
/// ensemble's shard gives it.
fn check_report(
    prepared: &PreparedEnsemble,
    report: &EnsembleReport,
) -> Result<(), (String, String)> {
    let total = prepared.total_runs();
    if report.total_runs != total {
        let why = format!(
            "{} where the spec's ensemble has {total} runs",
            report.total_runs
        );
        return Err(("total_runs".into(), why));
    }
    let shard = match &report.shard {
        None => Shard::WHOLE,
        Some(text) => Shard::parse(text).map_err(|e| ("shard".to_string(), e.reason()))?,
    };
    let expected = shard.len_of(total);
    if report.runs.len() != expected {
        let part = shard
            .label()
            .map_or("the whole ensemble".into(), |l| format!("shard {l}"));
        let why = format!("{} runs where {part} has {expected}", report.runs.len());
        return Err(("runs".into(), why));
    }
    let models = prepared.models();
    for (i, run) in report.runs.iter().enumerate() {
        check_run(prepared, shard, &models, run)
            .map_err(|(f, why)| (format!("runs[{i}].{f}"), why))?;
    }
    if report.aggregates != aggregates_of(&report.runs, &models) {
        return Err((
            "aggregates".into(),
            "are not those of the report's runs".into(),
        ));
    }
    Ok(())
}

fn check_run(
    prepared: &PreparedEnsemble,
    shard: Shard,
    models: &[String],
    run: &RunRecord,
) -> Result<(), (String, String)> {
    let index = run.index;
    if index >= prepared.total_runs() {
        let why = format!(
            "{index} is not a run of this ensemble of {}",
            prepared.total_runs()
        );
        return Err(("index".into(), why));
    }
    if !shard.holds(index) {
        let label = shard.label().unwrap_or_default();
        return Err((
            "index".into(),
            format!("run {index} is not in shard {label}"),
        ));
    }
    if let Some(model) = run.outcomes.keys().find(|m| !models.contains(m)) {
        let why = format!(
            "'{model}' is not a model this ensemble runs ({})",
            models.join(", ")
        );
        return Err((format!("outcomes.{model}"), why));
    }
    let complete = run.outcomes.len() == models.len();
    if !(complete || run.outcomes.is_empty() && run.error.is_some()) {
        let why = "has some of the ensemble's models but not all, or none and no error";
        return Err(("outcomes".into(), why.into()));
    }
    // A run whose draws failed has no inputs (and says why).
    if let Ok(inputs) = prepared.inputs(index) {
        if run.inputs != inputs {
            let why = format!("are not those this ensemble gives run {index}");
            return Err(("inputs".into(), why));
        }
    }
    Ok(())
}

//! `ensemble SPEC [--format json|csv] [--jobs N] [--shard K/N]` and `ensemble-merge A B ...`:
//! the runs over a rayon pool (collected in index order, so the report does not depend on the
//! number of threads), a progress bar on stderr when it is a terminal.

use aeroprop::ensemble::{self, EnsembleReport, EnsembleSpec, RunRecord, Shard, OUTCOME_NAMES};
use aeroprop::Error;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;

fn read(source: &str, what: &str) -> Result<String, Error> {
    if source == "-" {
        crate::read_stdin()
    } else {
        std::fs::read_to_string(source).map_err(|e| Error::invalid(what, format!("{source}: {e}")))
    }
}

pub fn run(
    source: &str,
    format: &str,
    jobs: Option<usize>,
    shard: Option<&str>,
) -> Result<String, Error> {
    let spec = EnsembleSpec::from_json(&read(source, "ensemble file")?)?;
    let shard = shard.map(Shard::parse).transpose()?.unwrap_or(Shard::WHOLE);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(|e| Error::Internal(format!("starting the thread pool: {e}")))?;
    let report = ensemble::run_ensemble(&spec, shard, |indices, run_one| {
        let bar = progress_bar(indices.len());
        let runs = pool.install(|| {
            indices
                .par_iter()
                .map(|&i| {
                    let record = run_one(i);
                    bar.inc(1);
                    record
                })
                .collect()
        });
        bar.finish_and_clear();
        runs
    })?;
    output(&report, format)
}

pub fn merge(sources: &[String], format: &str) -> Result<String, Error> {
    let reports = sources
        .iter()
        .enumerate()
        .map(|(k, source)| {
            let text = read(source, "report file")?;
            serde_json::from_str::<EnsembleReport>(&text)
                .map_err(|e| Error::invalid(format!("reports[{k}]"), format!("{source}: {e}")))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    output(&ensemble::merge(reports)?, format)
}

fn output(report: &EnsembleReport, format: &str) -> Result<String, Error> {
    match format {
        "csv" => Ok(csv(&report.runs)),
        _ => crate::json(report),
    }
}

/// A bar on stderr for a terminal; hidden (draws nothing) otherwise.
fn progress_bar(len: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len as u64);
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {per_sec}, {eta} left")
    {
        bar.set_style(style);
    }
    bar
}

/// One row per run and model: the index, the inputs (one column per path), the model, then
/// every outcome; empty cells where an outcome does not exist.
fn csv(runs: &[RunRecord]) -> String {
    let inputs: Vec<&String> = runs
        .first()
        .map(|r| r.inputs.keys().collect())
        .unwrap_or_default();
    let mut out = String::from("index");
    for path in &inputs {
        out.push(',');
        out.push_str(path);
    }
    out.push_str(",model,unstarted");
    for name in OUTCOME_NAMES {
        out.push(',');
        out.push_str(name);
    }
    out.push_str(",stopped,error\n");
    let number = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for run in runs {
        let head = std::iter::once(run.index.to_string())
            .chain(inputs.iter().map(|p| number(run.inputs.get(*p).copied())))
            .collect::<Vec<_>>()
            .join(",");
        if run.outcomes.is_empty() {
            let blanks = ",".repeat(OUTCOME_NAMES.len() + 2);
            out.push_str(&format!(
                "{head},{blanks},\"{}\"\n",
                run.error.clone().unwrap_or_default().replace('"', "'")
            ));
            continue;
        }
        for (model, o) in &run.outcomes {
            let values: Vec<String> = OUTCOME_NAMES.iter().map(|n| number(o.value(n))).collect();
            let stopped = o.stopped.clone().unwrap_or_default().replace('"', "'");
            out.push_str(&format!(
                "{head},{model},{},{},\"{stopped}\",\n",
                o.unstarted,
                values.join(",")
            ));
        }
    }
    out.trim_end().to_string()
}

//! `ensemble SPEC [--format json|csv] [--jobs N] [--shard K/N]` and `ensemble-merge A B ...`:
//! the runs over a rayon pool (collected in index order, so the report does not depend on the
//! number of threads), a progress bar on stderr when it is a terminal.

use aeroprop::api::{self, EnsembleReport, Error, RunRecord};

fn read(source: &str, what: &str) -> Result<String, Error> {
    if source == "-" {
        crate::read_stdin()
    } else {
        std::fs::read_to_string(source).map_err(|e| Error::invalid(what, format!("{source}: {e}")))
    }
}

/// Most threads `--jobs` may ask for: more than any machine's cores, far fewer than would
/// cost more to start than the runs take.
pub const MAX_JOBS: usize = 256;

pub fn run(
    source: &str,
    format: &str,
    jobs: Option<usize>,
    shard: Option<&str>,
) -> Result<String, Error> {
    // The input is read first, so that a writer on stdin is not cut off.
    let text = read(source, "ensemble file")?;
    if let Some(n) = jobs.filter(|n| !(1..=MAX_JOBS).contains(n)) {
        return Err(Error::invalid(
            "--jobs",
            format!("{n} threads: give 1 to {MAX_JOBS}, or leave it out for one per core"),
        ));
    }
    let mut failure = None;
    let report = api::run_ensemble(&text, shard, |indices, run_one| {
        match run_all(jobs, indices, run_one) {
            Ok(runs) => runs,
            Err(e) => {
                failure = Some(e);
                Vec::new()
            }
        }
    })?;
    if let Some(e) = failure {
        return Err(e);
    }
    output(&report, format)
}

/// Reads each report (naming the file and the field of a malformed one) and merges them.
pub fn merge(sources: &[String], format: &str) -> Result<String, Error> {
    let reports = sources
        .iter()
        .enumerate()
        .map(|(k, source)| {
            let text = read(source, "report file")?;
            let mut de = serde_json::Deserializer::from_str(&text);
            let report: EnsembleReport =
                serde_path_to_error::deserialize(&mut de).map_err(|e| {
                    let path = e.path().to_string();
                    let field = match path.as_str() {
                        "." => format!("reports[{k}]"),
                        _ => format!("reports[{k}].{path}"),
                    };
                    Error::invalid(field, format!("{source}: {}", e.into_inner()))
                })?;
            Ok((source.clone(), report))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    output(&api::merge_ensembles(reports)?, format)
}

fn output(report: &EnsembleReport, format: &str) -> Result<String, Error> {
    match format {
        "csv" => Ok(api::records_csv(&report.runs)),
        _ => crate::json(report),
    }
}

/// The runs over a rayon pool of `jobs` threads (default: one per core), collected in index
/// order, with a bar on stderr when it is a terminal.
#[cfg(not(target_arch = "wasm32"))]
fn run_all(
    jobs: Option<usize>,
    indices: &[usize],
    run_one: &(dyn Fn(usize) -> RunRecord + Sync),
) -> Result<Vec<RunRecord>, Error> {
    use rayon::prelude::*;
    // No more threads than runs (0: rayon's one per core).
    let threads = jobs.map_or(0, |n| n.min(indices.len().max(1)));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::Internal(format!("starting the thread pool: {e}")))?;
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
    Ok(runs)
}

/// The binary is built for wasm32 only by `cargo test --target wasm32-unknown-unknown` (it is
/// never run there): the runs in order, without threads or a terminal.
#[cfg(target_arch = "wasm32")]
fn run_all(
    _jobs: Option<usize>,
    indices: &[usize],
    run_one: &(dyn Fn(usize) -> RunRecord + Sync),
) -> Result<Vec<RunRecord>, Error> {
    Ok(indices.iter().map(|&i| run_one(i)).collect())
}

/// A bar on stderr for a terminal; hidden (draws nothing) otherwise.
#[cfg(not(target_arch = "wasm32"))]
fn progress_bar(len: usize) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len as u64);
    let template = "{bar:40} {pos}/{len} runs, {per_sec}, {eta} left";
    if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar
}

//! Ensembles: sweeps and Monte Carlo over a scenario. `aeroprop ensemble` runs one with
//! [`run_ensemble`] (its shards merged with [`merge_ensembles`]); the page holds one
//! [`PreparedEnsemble`] per worker and asks it for runs, aggregates and the fan charts' bands.

use crate::ensemble::{self, Aggregates};
use crate::error::Error;

pub use crate::ensemble::outcomes::OUTCOME_COLUMNS;
pub use crate::ensemble::traces::{
    bands, BAND_PERCENTILES, TRACE_LEN, TRACE_MODELS, TRACE_POINTS, TRACE_SIGNALS,
};
pub use crate::ensemble::{EnsembleReport, EnsembleSpec, PreparedEnsemble, RunRecord, Shard};

/// The ensemble a page's worker holds: the spec parsed and checked, the base resolved, and the
/// whole ensemble held to the per-process work limit, since one tab runs all of it (a larger
/// one is for the command line's `--shard`).
pub fn prepare_ensemble(spec_json: &str) -> Result<PreparedEnsemble, Error> {
    let ensemble = PreparedEnsemble::from_json(spec_json)?;
    ensemble.check_work(ensemble.total_runs())?;
    Ok(ensemble)
}

/// `aeroprop ensemble`: the spec parsed, the runs of `shard` (`K/N`; none: all of them) run
/// with `run_all(indices)` deciding how (in order, or in parallel; it returns the records in
/// the order given), and aggregated.
pub fn run_ensemble(
    spec_json: &str,
    shard: Option<&str>,
    run_all: impl FnOnce(&[usize], &(dyn Fn(usize) -> RunRecord + Sync)) -> Vec<RunRecord>,
) -> Result<EnsembleReport, Error> {
    let spec = EnsembleSpec::from_json(spec_json)?;
    let shard = shard.map(Shard::parse).transpose()?.unwrap_or(Shard::WHOLE);
    ensemble::run_ensemble(&spec, shard, run_all)
}

/// `aeroprop ensemble-merge`: the reports of an ensemble's shards (each with the name of its
/// source, for the errors) combined into the report one process gives.
pub fn merge_ensembles(reports: Vec<(String, EnsembleReport)>) -> Result<EnsembleReport, Error> {
    ensemble::merge(reports)
}

/// Records as CSV (`aeroprop ensemble --format csv`): one row per run and model.
pub fn records_csv(runs: &[RunRecord]) -> String {
    ensemble::csv(runs)
}

/// An ensemble's runs as CSV (a JSON array of records, in any order), byte for byte
/// `aeroprop ensemble --format csv`.
pub fn ensemble_csv(runs_json: &str) -> Result<String, Error> {
    Ok(ensemble::csv(&runs_in_order(runs_json)?))
}

fn runs_in_order(runs_json: &str) -> Result<Vec<RunRecord>, Error> {
    let mut runs: Vec<RunRecord> =
        serde_json::from_str(runs_json).map_err(|e| Error::invalid("runs", e.to_string()))?;
    runs.sort_by_key(|r| r.index);
    Ok(runs)
}

/// The aggregates of an ensemble's runs (a JSON array of records) with every model it runs,
/// even one no run has outcomes for (as `aeroprop ensemble` gives them).
pub fn ensemble_aggregates_of(
    ensemble: &PreparedEnsemble,
    runs_json: &str,
) -> Result<Aggregates, Error> {
    let runs = runs_in_order(runs_json)?;
    Ok(ensemble::aggregates_of(&runs, &ensemble.models()))
}

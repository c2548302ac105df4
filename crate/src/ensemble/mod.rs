//! Ensembles: many runs of one scenario, either a sweep of one or two fields over a grid or a
//! Monte Carlo of dispersed fields, with each run's outcomes per model and their aggregates
//! (docs/model.md section 12).
//!
//! Every run is a plain scenario built from the base by setting fields by path (`sim::paths`), so
//! it is validated as any scenario is, and a sweep point equals the single run of that scenario
//! exactly. A Monte Carlo run's draws depend only on (seed, run index, dispersion index)
//! (`sampling`), so results do not depend on how runs are split between threads, workers or
//! shards; aggregates are computed from the runs in index order (`aggregate`), so merged shards
//! give exactly what one process gives.

pub mod aggregate;
pub mod outcomes;
pub mod prepared;
pub mod sampling;
pub mod spec;
pub mod traces;

pub use aggregate::{aggregates, Aggregates, ModelAggregates};
pub use outcomes::{Outcomes, OUTCOME_NAMES};
pub use prepared::PreparedEnsemble;
pub use spec::{Dispersion, Distribution, EnsembleSpec, MonteCarlo, SweepAxis};

use crate::error::Error;
use crate::sim::Model;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One run of an ensemble: its index, the values its fields were given, and each model's
/// outcomes (or the reason the scenario could not be run: a trim that does not exist, ...).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub index: usize,
    pub inputs: BTreeMap<String, f64>,
    pub outcomes: BTreeMap<String, Outcomes>,
    /// Why this run has no outcomes, when it has none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// What `aeroprop ensemble` answers (and a shard of it): the runs and their aggregates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnsembleReport {
    pub runs: Vec<RunRecord>,
    pub aggregates: Aggregates,
    /// `K/N` when this report holds only the runs whose index is K modulo N.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// How many runs the whole ensemble has (all shards).
    pub total_runs: usize,
}

/// A part of the ensemble: the runs whose index is `index` modulo `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N` (0 <= K < N).
    pub fn parse(text: &str) -> Result<Shard, Error> {
        let bad = || Error::invalid("shard", format!("'{text}' is not K/N with 0 <= K < N"));
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    fn holds(self, run: usize) -> bool {
        run % self.count == self.index
    }
}

pub fn model_name(model: Model) -> String {
    match model {
        Model::Coupled => "coupled".into(),
        Model::Uncoupled => "uncoupled".into(),
    }
}

/// Runs the ensemble's runs of `shard` with `run_all(indices)` deciding how (in order, or in
/// parallel), and aggregates them. `run_all` must return the records in the order given.
pub fn run_ensemble(
    spec: &EnsembleSpec,
    shard: Shard,
    run_all: impl FnOnce(&[usize], &(dyn Fn(usize) -> RunRecord + Sync)) -> Vec<RunRecord>,
) -> Result<EnsembleReport, Error> {
    // The spec's own checks (paths that exist, distributions that make sense) before any run.
    let prepared = PreparedEnsemble::new(spec.clone())?;
    let total_runs = prepared.total_runs();
    let indices: Vec<usize> = (0..total_runs).filter(|&i| shard.holds(i)).collect();
    let runs = run_all(&indices, &|i| prepared.run(i));
    let aggregates = aggregates(&runs);
    Ok(EnsembleReport {
        runs,
        aggregates,
        shard: (shard != Shard::WHOLE).then(|| format!("{}/{}", shard.index, shard.count)),
        total_runs,
    })
}

/// Shards' reports combined: every run once, in index order, and the aggregates one process
/// would give (they are computed from the runs alone, in index order). Refuses reports of
/// different ensembles' sizes, a run given twice and a run missing.
pub fn merge(reports: Vec<EnsembleReport>) -> Result<EnsembleReport, Error> {
    let Some(total_runs) = reports.first().map(|r| r.total_runs) else {
        return Err(Error::invalid("reports", "give at least one report"));
    };
    let mut runs: Vec<RunRecord> = Vec::new();
    for (k, report) in reports.into_iter().enumerate() {
        if report.total_runs != total_runs {
            return Err(Error::invalid(
                format!("reports[{k}]"),
                format!(
                    "holds a part of an ensemble of {} runs, the first one of {total_runs}",
                    report.total_runs
                ),
            ));
        }
        runs.extend(report.runs);
    }
    runs.sort_by_key(|r| r.index);
    if let Some(w) = runs.windows(2).find(|w| w[0].index == w[1].index) {
        return Err(Error::invalid(
            "reports",
            format!("run {} is in more than one report", w[0].index),
        ));
    }
    if runs.len() != total_runs {
        return Err(Error::invalid(
            "reports",
            format!(
                "hold {} of the ensemble's {total_runs} runs: give every shard",
                runs.len()
            ),
        ));
    }
    let aggregates = aggregates(&runs);
    Ok(EnsembleReport {
        runs,
        aggregates,
        shard: None,
        total_runs,
    })
}

/// The runs as CSV (`aeroprop ensemble --format csv`), one row per run and model: the index, the inputs (one column per path), the model, then
/// every outcome; empty cells where an outcome does not exist.
pub fn csv(runs: &[RunRecord]) -> String {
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

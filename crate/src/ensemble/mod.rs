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
pub mod merge;
pub mod outcomes;
pub mod prepared;
pub mod sampling;
pub mod spec;
pub mod traces;

pub use aggregate::{aggregates, aggregates_of, Aggregates, ModelAggregates};
pub use merge::merge;
pub use outcomes::{Outcomes, OUTCOME_NAMES};
pub use prepared::{PreparedEnsemble, MAX_ENSEMBLE_WORK};
pub use spec::{Dispersion, Distribution, EnsembleSpec, MonteCarlo, SweepAxis};

use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One run of an ensemble: its index, the values its fields were given, and each model's
/// outcomes (or the reason the scenario could not be run: a trim that does not exist, ...).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
#[serde(deny_unknown_fields)]
pub struct EnsembleReport {
    pub runs: Vec<RunRecord>,
    pub aggregates: Aggregates,
    /// `K/N` when this report holds only the runs whose index is K modulo N.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// How many runs the whole ensemble has (all shards).
    pub total_runs: usize,
    /// The ensemble's spec, normalised (its base the full scenario): what identifies the
    /// ensemble, so that `ensemble-merge` refuses shards of different ones.
    pub spec: EnsembleSpec,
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

    pub fn holds(self, run: usize) -> bool {
        run % self.count == self.index
    }

    /// How many of runs 0..total this shard holds.
    pub fn len_of(self, total: usize) -> usize {
        (total + self.count - 1 - self.index) / self.count
    }

    /// `K/N`, or none for the whole ensemble.
    pub fn label(self) -> Option<String> {
        (self != Shard::WHOLE).then(|| format!("{}/{}", self.index, self.count))
    }
}

/// Runs the ensemble's runs of `shard` with `run_all(indices)` deciding how (in order, or in
/// parallel), and aggregates them. `run_all` must return the records in the order given.
pub fn run_ensemble(
    spec: &EnsembleSpec,
    shard: Shard,
    run_all: impl FnOnce(&[usize], &(dyn Fn(usize) -> RunRecord + Sync)) -> Vec<RunRecord>,
) -> Result<EnsembleReport, Error> {
    // The spec's own checks (paths that exist, distributions that make sense) before any run,
    // and the work of this process's runs within the limit.
    let prepared = PreparedEnsemble::new(spec.clone())?;
    let total_runs = prepared.total_runs();
    prepared.check_work(shard.len_of(total_runs))?;
    let indices: Vec<usize> = (0..total_runs).filter(|&i| shard.holds(i)).collect();
    let runs = run_all(&indices, &|i| prepared.run(i));
    Ok(EnsembleReport {
        aggregates: aggregates_of(&runs, &prepared.models()),
        runs,
        shard: shard.label(),
        total_runs,
        spec: prepared.spec().clone(),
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

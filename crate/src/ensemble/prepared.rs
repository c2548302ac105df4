//! An ensemble read once and run many times: the spec parsed and checked, the base scenario
//! resolved (a preset looked up, defaults filled in) and read as a scenario for the dispersed
//! fields' ranges. A page worker holds one for the whole ensemble and runs the members it is
//! handed; `aeroprop ensemble` runs through one too, so both run each member by the same code.

use super::traces::{self, TRACE_LEN};
use super::{EnsembleSpec, Outcomes, RunRecord};
use crate::error::{shown, Error};
use crate::names::name;
use crate::sim::{paths, Run, Scenario, Simulation};
use serde_json::Value;
use std::collections::BTreeMap;

/// Most work (runs x [`Scenario::work`] each) one process runs of an ensemble: 2 000 runs
/// at the scenario's budget, or 20 000 of a 1.2e6 one (the presets' 40 s at 2 ms, both
/// models). A larger ensemble runs as shards in several processes.
pub const MAX_ENSEMBLE_WORK: f64 = 2_000.0 * crate::sim::scenario::MAX_WORK;

#[derive(Debug, Clone)]
pub struct PreparedEnsemble {
    spec: EnsembleSpec,
    /// The base scenario's JSON form, every default filled in (fields are set on it by path).
    base: Value,
    /// The same base as a scenario: the ranges that truncate the draws.
    base_scenario: Scenario,
    total_runs: usize,
    /// The fan charts' time grid, over the base scenario's duration.
    grid: Vec<f64>,
}

impl PreparedEnsemble {
    /// Checks the spec as `aeroprop ensemble` does before any run: the spec's own checks, and
    /// a base that trims and gets a controller (otherwise every run of it would fail alike).
    /// The spec kept is normalised: its base the full scenario, as [`Self::spec`] answers.
    pub fn new(spec: EnsembleSpec) -> Result<PreparedEnsemble, Error> {
        let base = spec.base_value()?;
        spec.validate(&base)?;
        let base_scenario: Scenario = serde_json::from_value(base.clone())
            .map_err(|e| Error::Internal(format!("the base scenario: {e}")))?;
        Simulation::new(&base_scenario).map_err(|e| e.within("base"))?;
        Ok(PreparedEnsemble {
            total_runs: spec.run_count(),
            grid: traces::grid(base_scenario.duration_s),
            spec: EnsembleSpec {
                base: base.clone(),
                ..spec
            },
            base,
            base_scenario,
        })
    }

    /// The models each run runs, by their names in the outcomes.
    pub fn models(&self) -> Vec<String> {
        let models = self.base_scenario.coupling.models();
        models.iter().map(name).collect()
    }

    /// The most work ([`Scenario::work`]) one run may take: the base's, or, when a run's
    /// duration or step is swept, the largest over the sweep's ends (work grows with the
    /// duration and shrinks with the step); a dispersed duration or step may reach the
    /// scenario's budget.
    pub fn work_per_run(&self) -> f64 {
        let affects_work = |path: &str| path == "duration_s" || path == "dt_s";
        if let Some(mc) = &self.spec.monte_carlo {
            if mc.dispersions.iter().any(|d| affects_work(&d.path)) {
                return crate::sim::scenario::MAX_WORK;
            }
        }
        let axes = self.spec.sweep.as_deref().unwrap_or_default();
        let mut scenario = self.base_scenario.clone();
        for axis in axes.iter().filter(|a| affects_work(&a.path)) {
            let (lo, hi) = (axis.from.min(axis.to), axis.from.max(axis.to));
            match axis.path.as_str() {
                "duration_s" => scenario.duration_s = hi,
                _ => scenario.dt_s = lo,
            }
        }
        scenario.work()
    }

    /// Refuses running `runs` of this ensemble in one process when their work together
    /// exceeds [`MAX_ENSEMBLE_WORK`] (the CLI's `--shard` splits an ensemble across processes).
    pub fn check_work(&self, runs: usize) -> Result<(), Error> {
        let each = self.work_per_run();
        let total = runs as f64 * each;
        if total <= MAX_ENSEMBLE_WORK {
            return Ok(());
        }
        Err(Error::invalid(
            if self.spec.sweep.is_some() {
                "sweep"
            } else {
                "monte_carlo.runs"
            },
            format!(
                "{runs} runs x {} work each = {} is above the limit of {} per process: run \
                 fewer or cheaper runs (dt_s, duration_s, engine_params.combustor_cells, \
                 coupling), or split the ensemble across processes with `aeroprop ensemble \
                 --shard K/N` (the limit holds for each shard)",
                shown(each),
                shown(total),
                shown(MAX_ENSEMBLE_WORK)
            ),
        ))
    }

    pub fn from_json(spec_json: &str) -> Result<PreparedEnsemble, Error> {
        PreparedEnsemble::new(EnsembleSpec::from_json(spec_json)?)
    }

    pub fn spec(&self) -> &EnsembleSpec {
        &self.spec
    }

    pub fn total_runs(&self) -> usize {
        self.total_runs
    }

    /// The fan charts' time grid ([`traces::grid`] of the base scenario's duration): a run
    /// whose duration is swept is cut at it, or ends before it.
    pub fn trace_times(&self) -> &[f64] {
        &self.grid
    }

    /// The values run `index` gives its fields.
    pub fn inputs(&self, index: usize) -> Result<BTreeMap<String, f64>, Error> {
        self.spec.inputs_in(&self.base_scenario, index)
    }

    /// The scenario of run `index` (validated as any scenario), an error for an index past
    /// the ensemble's end.
    pub fn scenario(&self, index: usize) -> Result<Scenario, Error> {
        self.check_index(index)?;
        self.scenario_with(&self.inputs(index)?)
    }

    fn scenario_with(&self, inputs: &BTreeMap<String, f64>) -> Result<Scenario, Error> {
        let mut value = self.base.clone();
        for (path, v) in inputs {
            paths::set(&mut value, path, *v)?;
        }
        Scenario::from_json(&value.to_string())
    }

    pub fn check_index(&self, index: usize) -> Result<(), Error> {
        if index < self.total_runs {
            return Ok(());
        }
        Err(Error::invalid(
            "index",
            format!(
                "{index} is not a run of this ensemble of {}",
                self.total_runs
            ),
        ))
    }

    /// Run `index` reduced to its record, as `aeroprop ensemble` reports it.
    pub fn run(&self, index: usize) -> RunRecord {
        self.run_observed(index, |_| {})
    }

    /// Run `index`'s record and its traces on [`Self::trace_times`] (`TRACE_LEN` values, NaN
    /// for a model not run and for a run that could not be run).
    pub fn run_traced(&self, index: usize) -> (RunRecord, Vec<f64>) {
        let mut out = vec![f64::NAN; TRACE_LEN];
        let record = self.run_observed(index, |runs| out = traces::run_traces(runs, &self.grid));
        (record, out)
    }

    /// Runs member `index`, shows its model runs to `observe`, and reduces them to outcomes. A
    /// member that cannot be run (its draws, its scenario, its trim or controller) has no
    /// outcomes and says why; one whose engine is unstarted at the operating point is an
    /// unstart at t = 0 ([`Outcomes::unstarted_at_trim`]).
    fn run_observed(&self, index: usize, observe: impl FnOnce(&[Run])) -> RunRecord {
        let mut record = RunRecord {
            index,
            inputs: BTreeMap::new(),
            outcomes: BTreeMap::new(),
            error: None,
        };
        let inputs = match self.inputs(index) {
            Ok(inputs) => inputs,
            Err(e) => {
                record.error = Some(e.to_string());
                return record;
            }
        };
        // The inputs are worth showing beside the reason when the scenario fails.
        record.inputs = inputs;
        let scenario = match self.scenario_with(&record.inputs) {
            Ok(scenario) => scenario,
            Err(e) => {
                record.error = Some(e.to_string());
                return record;
            }
        };
        match Simulation::new(&scenario) {
            Ok(sim) => {
                let runs = sim.run_all();
                observe(&runs);
                for run in &runs {
                    record.outcomes.insert(name(&run.model), Outcomes::of(run));
                }
            }
            // The draw's engine is past its unstart boundary: an unstart at t = 0.
            Err(e) if e.is_unstarted_at_operating_point() => {
                for model in self.models() {
                    let outcomes = Outcomes::unstarted_at_trim(scenario.initial.mach, &e.reason());
                    record.outcomes.insert(model, outcomes);
                }
            }
            Err(e) => record.error = Some(e.to_string()),
        }
        record
    }
}

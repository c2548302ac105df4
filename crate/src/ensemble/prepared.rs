//! An ensemble read once and run many times: the spec parsed and checked, the base scenario
//! resolved (a preset looked up, defaults filled in) and read as a scenario for the dispersed
//! fields' ranges. A page worker holds one for the whole ensemble and runs the members it is
//! handed; `aeroprop ensemble` runs through one too, so both run each member by the same code.

use super::traces::{self, TRACE_LEN};
use super::{model_name, EnsembleSpec, Outcomes, RunRecord};
use crate::error::Error;
use crate::sim::{paths, Run, Scenario, Simulation};
use serde_json::Value;
use std::collections::BTreeMap;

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
    /// Checks the spec as `aeroprop ensemble` does before any run.
    pub fn new(spec: EnsembleSpec) -> Result<PreparedEnsemble, Error> {
        let base = spec.base_value()?;
        spec.validate(&base)?;
        let base_scenario: Scenario = serde_json::from_value(base.clone())
            .map_err(|e| Error::Internal(format!("the base scenario: {e}")))?;
        Ok(PreparedEnsemble {
            total_runs: spec.run_count(),
            grid: traces::grid(base_scenario.duration_s),
            spec,
            base,
            base_scenario,
        })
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
    /// outcomes and says why.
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
        let simulation = self
            .scenario_with(&record.inputs)
            .and_then(|scenario| Simulation::new(&scenario));
        match simulation {
            Ok(sim) => {
                let runs = sim.run_all();
                observe(&runs);
                for run in &runs {
                    record
                        .outcomes
                        .insert(model_name(run.model), Outcomes::of(run));
                }
            }
            Err(e) => record.error = Some(e.to_string()),
        }
        record
    }
}

//! A scenario run: `aeroprop run` and the page's `simulate`, the run report (`--format json`),
//! the CSV, and the engine at one sample of a run (`--profile-at`, the page's engine view).

use super::engine::{largest_closure_effects, ClosureEffect, EngineQuery};
use super::point::TrimSummary;
use super::shapes::ComplexNumber;
use crate::engine;
use crate::error::Error;
use serde::Serialize;

pub use crate::sim::loops::LoopAnalysis;
pub use crate::sim::presets::{preset, NAMES as PRESET_NAMES};
pub use crate::sim::result::{CATEGORY_COLUMNS, COLUMNS};
pub use crate::sim::{scenario_schema, Model, Run, Scenario, Simulation, SCENARIO_SCHEMA_JSON};

/// `aeroprop run` and the page's `simulate`: the scenario parsed, validated, trimmed, its
/// controller designed, and every model it asks for run (or only `model`).
pub fn simulate(
    scenario_json: &str,
    model: Option<Model>,
) -> Result<(Simulation, Vec<Run>), Error> {
    let scenario = Scenario::from_json(scenario_json)?;
    let simulation = Simulation::new(&scenario)?;
    let runs = match model {
        Some(model) => vec![simulation.run(model)],
        None => simulation.run_all(),
    };
    Ok((simulation, runs))
}

/// The engine's report and axial profile at one sample of a run: `aeroprop run
/// --profile-at` and the page's engine view.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileReport {
    pub model: Model,
    pub sample: usize,
    pub t_s: f64,
    pub report: engine::ScramjetReport,
    pub profile: engine::Profile,
}

pub fn profile_report(
    simulation: &Simulation,
    run: &Run,
    sample: usize,
) -> Result<ProfileReport, Error> {
    let (report, profile) = simulation.engine_profile(run, sample)?;
    Ok(ProfileReport {
        model: run.model,
        sample,
        t_s: run.columns.t_s[sample],
        report,
        profile,
    })
}

/// [`largest_closure_effects`] at one sample of a run (the page's engine view, asked apart
/// from the profiles: about 75 engine evaluations, where a profile takes one).
pub fn closure_effects_at(
    simulation: &Simulation,
    run: &Run,
    sample: usize,
) -> Result<Vec<ClosureEffect>, Error> {
    let input = run.engine_inputs.get(sample).ok_or_else(|| {
        Error::invalid(
            "sample",
            format!(
                "{sample} is beyond the run's {} samples",
                run.engine_inputs.len()
            ),
        )
    })?;
    let scenario = &simulation.scenario;
    largest_closure_effects(&EngineQuery {
        mach: input.flight.mach,
        altitude_m: input.flight.altitude_m,
        alpha_deg: input.flight.alpha_rad.to_degrees(),
        phi1: input.fuel.phi1,
        phi2: input.fuel.phi2,
        atmosphere: scenario.atmosphere,
        atmosphere_params: scenario.atmosphere_params,
        was_unstarted: false,
        engine_params: scenario.engine_params.clone(),
        sensitivities: false,
    })
}

/// The sample of `run` nearest to `t_s` (an error for a run with no samples).
pub fn sample_at(run: &Run, t_s: f64, field: &str) -> Result<usize, Error> {
    if !t_s.is_finite() {
        return Err(Error::invalid(field, "must be a finite time"));
    }
    run.sample_at(t_s)
        .ok_or_else(|| Error::invalid(field, "the run has no samples"))
}

/// The instant the page shows after a run: the sample of the longest run (the runs share their
/// sample times; one that stopped early is a prefix of it) nearest to the instant the user chose
/// before, `chosen_s`, or two thirds into the run when none was chosen yet.
pub fn instant_sample(runs: &[Run], chosen_s: Option<f64>) -> Result<usize, Error> {
    let longest = runs
        .iter()
        .max_by_key(|run| run.columns.len())
        .ok_or_else(|| Error::Internal("a result with no runs".into()))?;
    let end_s = longest.columns.t_s.last().copied().unwrap_or(0.0);
    sample_at(longest, chosen_s.unwrap_or(end_s * 2.0 / 3.0), "instant_s")
}

/// The controller as designed at the initial condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControllerSummary {
    /// The linear model the gain was designed on.
    pub design_model: crate::control::DesignModel,
    /// K on [V, alpha, h, theta, q, w] (SI, rad).
    pub gain: [f64; 6],
    /// The design model's open loop (eigenvalues of its 5-state A).
    pub open_loop_eigenvalues: Vec<ComplexNumber>,
    /// The Riccati design's closed loop, on the states it kept (V dropped when unweighted).
    pub closed_loop_eigenvalues: Vec<ComplexNumber>,
    pub riccati_relative_residual: f64,
}

/// `aeroprop run --format json`: `{"runs": [{"model", "columns", "events"}]}` plus the trim and
/// the controller.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport<'a> {
    pub name: &'a str,
    pub trim: TrimSummary,
    pub controller: ControllerSummary,
    pub runs: &'a [Run],
}

/// The controller `simulation` designed, for its report.
pub fn controller_summary(simulation: &Simulation) -> ControllerSummary {
    let r = &simulation.design.riccati;
    ControllerSummary {
        design_model: simulation.scenario.controller.design_model,
        gain: simulation.design.controller.gain,
        open_loop_eigenvalues: simulation
            .open_loop_eigenvalues
            .iter()
            .map(|&z| z.into())
            .collect(),
        closed_loop_eigenvalues: r
            .closed_loop_eigenvalues
            .iter()
            .map(|&z| z.into())
            .collect(),
        riccati_relative_residual: r.relative_residual,
    }
}

/// The report of `simulation` with `runs` (none: the page adds its runs as typed arrays).
pub fn run_report<'a>(simulation: &'a Simulation, runs: &'a [Run]) -> RunReport<'a> {
    RunReport {
        name: &simulation.scenario.name,
        trim: TrimSummary::from(&simulation.trim),
        controller: controller_summary(simulation),
        runs,
    }
}

/// The runs as CSV without the final newline: `aeroprop run --format csv` and the page's
/// export, byte for byte.
pub fn runs_csv(runs: &[Run]) -> String {
    crate::sim::export::csv(runs).trim_end().to_string()
}

/// Scenario JSON parsed, range-checked, trimmed and its controller designed as a run would
/// ([`Simulation::check`]): the normalised scenario (every default filled in).
pub fn check_scenario(scenario_json: &str) -> Result<String, Error> {
    Simulation::check(scenario_json).map(|s| s.to_json())
}

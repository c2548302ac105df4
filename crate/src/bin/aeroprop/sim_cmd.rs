//! `presets`, `preset NAME` and `run FILE|-`: the scenario commands.

use aeroprop::api::{self, Error, Model, Run, Simulation};

pub fn list_presets() -> Result<String, Error> {
    crate::json(&api::PRESET_NAMES)
}

pub fn preset(name: &str) -> Result<String, Error> {
    let scenario = api::preset(name).ok_or_else(|| {
        Error::invalid(
            "preset",
            format!("'{name}' is not one of {}", api::PRESET_NAMES.join(", ")),
        )
    })?;
    Ok(scenario.to_json())
}

/// The scenario text of a file, or of stdin for `-`.
pub fn read_scenario(source: &str) -> Result<String, Error> {
    if source == "-" {
        crate::read_stdin()
    } else {
        std::fs::read_to_string(source)
            .map_err(|e| Error::invalid("scenario file", format!("{source}: {e}")))
    }
}

/// `run SOURCE [--format json|csv] [--model M] [--profile-at T]`.
pub fn run(
    source: &str,
    format: &str,
    model: Option<Model>,
    profile_at: Option<f64>,
) -> Result<String, Error> {
    let text = read_scenario(source)?;
    let (simulation, runs) = api::simulate(&text, model)?;
    if let Some(t) = profile_at {
        return profiles_at(&simulation, &runs, t);
    }
    match format {
        "csv" => Ok(api::runs_csv(&runs)),
        _ => crate::json(&api::run_report(&simulation, &runs)),
    }
}

/// `run FILE --profile-at T`: the engine's report and axial profile at the sample nearest T,
/// for each model: `{"profiles": [{"model", "sample", "t_s", "report", "profile"}]}`.
fn profiles_at(simulation: &Simulation, runs: &[Run], t: f64) -> Result<String, Error> {
    let profiles = runs
        .iter()
        .map(|run| api::profile_report(simulation, run, api::sample_at(run, t, "--profile-at")?))
        .collect::<Result<Vec<_>, Error>>()?;
    crate::json(&serde_json::json!({ "profiles": profiles }))
}

//! `presets`, `preset NAME` and `run FILE|-`: the scenario commands.

use crate::args::Flags;
use aeroprop::api;
use aeroprop::sim::{presets, Model, Simulation};
use aeroprop::Error;

pub fn list_presets() -> Result<String, Error> {
    crate::json(&presets::NAMES)
}

pub fn preset(args: &[String]) -> Result<String, Error> {
    let name = args.first().ok_or_else(|| {
        Error::invalid(
            "preset",
            format!("name one of {}", presets::NAMES.join(", ")),
        )
    })?;
    let scenario = presets::preset(name).ok_or_else(|| {
        Error::invalid(
            "preset",
            format!("'{name}' is not one of {}", presets::NAMES.join(", ")),
        )
    })?;
    Ok(scenario.to_json())
}

pub fn run(args: &[String]) -> Result<String, Error> {
    let (source, rest) = args
        .split_first()
        .ok_or_else(|| Error::invalid("run", "give a scenario file, or - for stdin"))?;
    let flags = Flags::parse(rest, &["format", "model", "profile-at"])?;
    let text = if source == "-" {
        crate::read_stdin()?
    } else {
        std::fs::read_to_string(source)
            .map_err(|e| Error::invalid("scenario file", format!("{source}: {e}")))?
    };
    let (simulation, runs) = api::simulate(&text, flags.choice::<Model>("model")?)?;
    if let Some(t) = flags.number("profile-at")? {
        return profiles_at(&simulation, &runs, t);
    }
    match flags.text("format").unwrap_or("json") {
        "json" => crate::json(&simulation.report(&runs)),
        "csv" => Ok(aeroprop::sim::export::csv(&runs).trim_end().to_string()),
        other => Err(Error::invalid(
            "--format",
            format!("'{other}' is not csv or json"),
        )),
    }
}

/// `run FILE --profile-at T`: the engine's report and axial profile at the sample nearest T,
/// for each model: `{"profiles": [{"model", "t_s", "report", "profile"}]}`.
fn profiles_at(
    simulation: &Simulation,
    runs: &[aeroprop::sim::Run],
    t: f64,
) -> Result<String, Error> {
    let profiles = runs
        .iter()
        .map(|run| api::profile_report(simulation, run, api::sample_at(run, t, "--profile-at")?))
        .collect::<Result<Vec<_>, Error>>()?;
    crate::json(&serde_json::json!({ "profiles": profiles }))
}

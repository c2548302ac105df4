//! `presets`, `preset NAME` and `run FILE|-`: the scenario commands.

use crate::args::Flags;
use aeroprop::sim::{presets, Model, Scenario, Simulation};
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
    let flags = Flags::parse(rest, &["format", "model"])?;
    let text = if source == "-" {
        crate::read_stdin()?
    } else {
        std::fs::read_to_string(source)
            .map_err(|e| Error::invalid("scenario file", format!("{source}: {e}")))?
    };
    let scenario = Scenario::from_json(&text)?;
    let simulation = Simulation::new(&scenario)?;
    let runs = match flags.choice::<Model>("model")? {
        Some(model) => vec![simulation.run(model)],
        None => simulation.run_all(),
    };
    match flags.text("format").unwrap_or("json") {
        "json" => crate::json(&simulation.report(&runs)),
        "csv" => Ok(aeroprop::sim::export::csv(&runs).trim_end().to_string()),
        other => Err(Error::invalid(
            "--format",
            format!("'{other}' is not csv or json"),
        )),
    }
}

//! `engine` and `duct`: the one-dimensional scramjet at one flight condition, and the
//! quasi-1-D solver on a user's duct. Thin wrappers over `aeroprop::engine`.

use crate::args::Flags;
use aeroprop::api::{self, EngineDuctQuery, EngineDuctReport, EngineQuery, EngineReport};
use aeroprop::engine::ScramjetParams;
use aeroprop::Error;

const ENGINE_FLAGS: [&str; 8] = [
    "mach",
    "altitude-m",
    "alpha-deg",
    "phi1",
    "phi2",
    "atmosphere",
    "was-unstarted",
    "engine-params",
];

/// `aeroprop engine --mach M --altitude-m H --alpha-deg A --phi1 X [--phi2 Y]
/// [--atmosphere us76|exponential] [--was-unstarted true|false] [--engine-params JSON]`.
pub fn engine(args: &[String]) -> Result<EngineReport, Error> {
    let flags = Flags::parse(args, &ENGINE_FLAGS)?;
    api::engine_report(&EngineQuery {
        mach: flags.required_number("mach")?,
        altitude_m: flags.required_number("altitude-m")?,
        alpha_deg: flags.required_number("alpha-deg")?,
        phi1: flags.required_number("phi1")?,
        phi2: flags.number("phi2")?.unwrap_or(0.0),
        atmosphere: flags.choice("atmosphere")?.unwrap_or_default(),
        was_unstarted: was_unstarted(&flags)?,
        engine_params: engine_params(&flags)?,
    })
}

const ENGINE_DUCT_FLAGS: [&str; 7] = [
    "m2",
    "p2-pa",
    "tt2-k",
    "phi1",
    "phi2",
    "was-unstarted",
    "engine-params",
];

/// `aeroprop engine-duct --m2 M --p2-pa P --tt2-k T --phi1 X [--phi2 Y]`: the engine's duct
/// from a given isolator-entrance state (the paper's validation condition is given so).
pub fn engine_duct(args: &[String]) -> Result<EngineDuctReport, Error> {
    let flags = Flags::parse(args, &ENGINE_DUCT_FLAGS)?;
    api::engine_duct_report(&EngineDuctQuery {
        m2: flags.required_number("m2")?,
        p2_pa: flags.required_number("p2-pa")?,
        tt2_k: flags.required_number("tt2-k")?,
        phi1: flags.required_number("phi1")?,
        phi2: flags.number("phi2")?.unwrap_or(0.0),
        was_unstarted: was_unstarted(&flags)?,
        engine_params: engine_params(&flags)?,
    })
}

fn was_unstarted(flags: &Flags) -> Result<bool, Error> {
    match flags.text("was-unstarted") {
        None | Some("false") => Ok(false),
        Some("true") => Ok(true),
        Some(other) => Err(Error::invalid(
            "--was-unstarted",
            format!("'{other}' is not true or false"),
        )),
    }
}

pub fn engine_params(flags: &Flags) -> Result<ScramjetParams, Error> {
    match flags.text("engine-params") {
        Some(text) => {
            serde_json::from_str(text).map_err(|e| Error::invalid("--engine-params", e.to_string()))
        }
        None => Ok(ScramjetParams::default()),
    }
}

/// `aeroprop duct` with the problem as JSON on stdin.
pub fn duct(stdin: &str) -> Result<aeroprop::engine::duct::DuctSolution, Error> {
    api::duct_report(&crate::parse_input("duct input", stdin)?)
}

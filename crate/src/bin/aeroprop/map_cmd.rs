//! `map`: the engine's operability map over (alpha, phi1) at one flight condition.

use crate::args::Flags;
use aeroprop::engine::operability::{operability_map, Axis, MapRequest};
use aeroprop::engine::Scramjet;
use aeroprop::Error;

pub fn map(args: &[String]) -> Result<String, Error> {
    let flags = Flags::parse(
        args,
        &[
            "mach",
            "altitude-m",
            "phi2",
            "alpha-deg",
            "phi1",
            "atmosphere",
        ],
    )?;
    let mut request = MapRequest::at(
        flags.required_number("mach")?,
        flags.required_number("altitude-m")?,
    );
    request.phi2 = flags.number("phi2")?.unwrap_or(0.0);
    if let Some(text) = flags.text("alpha-deg") {
        request.alpha_deg = Axis::parse("--alpha-deg", text)?;
    }
    if let Some(text) = flags.text("phi1") {
        request.phi1 = Axis::parse("--phi1", text)?;
    }
    if let Some(atmosphere) = flags.choice("atmosphere")? {
        request.atmosphere = atmosphere;
    }
    crate::json(&operability_map(&Scramjet::default(), &request)?)
}

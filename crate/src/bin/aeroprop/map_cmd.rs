//! `map`: the engine's operability map over (alpha, phi1) at one flight condition.

use crate::args::Flags;
use aeroprop::api::{self, MapQuery};
use aeroprop::engine::operability::Axis;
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
            "engine-params",
        ],
    )?;
    let axis = |name: &str| -> Result<Option<(f64, f64, usize)>, Error> {
        flags
            .text(name)
            .map(|text| Axis::parse(&format!("--{name}"), text).map(|a| (a.start, a.end, a.count)))
            .transpose()
    };
    let query = MapQuery {
        mach: flags.required_number("mach")?,
        altitude_m: flags.required_number("altitude-m")?,
        phi2: flags.number("phi2")?.unwrap_or(0.0),
        alpha_deg: axis("alpha-deg")?,
        phi1: axis("phi1")?,
        atmosphere: flags.choice("atmosphere")?.unwrap_or_default(),
        engine_params: crate::engine_cmd::engine_params(&flags)?,
    };
    crate::json(&api::operability_map(&query)?)
}

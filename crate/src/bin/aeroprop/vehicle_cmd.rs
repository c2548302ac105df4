//! `trim`, `linearize` and `lqr`: thin wrappers over `aeroprop::api`.

use crate::args::Flags;
use aeroprop::api::{
    self, LinearizationReport, LqrProblem, LqrReport, OperatingPointQuery, TrimReport,
};
use aeroprop::Error;

const OPERATING_POINT_FLAGS: [&str; 7] = [
    "mach",
    "velocity-m-s",
    "altitude-m",
    "atmosphere",
    "engine",
    "phi1",
    "phi2",
];

fn operating_point(args: &[String]) -> Result<OperatingPointQuery, Error> {
    let flags = Flags::parse(args, &OPERATING_POINT_FLAGS)?;
    Ok(OperatingPointQuery {
        mach: flags.number("mach")?,
        velocity_m_s: flags.number("velocity-m-s")?,
        altitude_m: flags.required_number("altitude-m")?,
        atmosphere: flags.choice("atmosphere")?.unwrap_or_default(),
        engine: flags.choice("engine")?.unwrap_or_default(),
        phi1: flags.number("phi1")?,
        phi2: flags.number("phi2")?.unwrap_or(0.0),
    })
}

pub fn trim(args: &[String]) -> Result<TrimReport, Error> {
    api::trim_report(&operating_point(args)?)
}

pub fn linearize(args: &[String]) -> Result<LinearizationReport, Error> {
    api::linearization_report(&operating_point(args)?)
}

pub fn lqr(stdin: &str) -> Result<LqrReport, Error> {
    let problem: LqrProblem = crate::parse_input("lqr input", stdin)?;
    api::lqr_report(&problem)
}

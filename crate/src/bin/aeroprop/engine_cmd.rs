//! `engine` and `duct`: the one-dimensional scramjet at one flight condition, and the
//! quasi-1-D solver on a user's duct. Thin wrappers over `aeroprop::engine`.

use crate::args::Flags;
use aeroprop::atmosphere::Atmosphere;
use aeroprop::engine::duct::{solve_duct, DuctProblem};
use aeroprop::engine::{FlightCondition, Fuel, IsolatorEntrance, Scramjet, ScramjetParams};
use aeroprop::Error;
use serde_json::{json, Value};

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
pub fn engine(args: &[String]) -> Result<Value, Error> {
    let flags = Flags::parse(args, &ENGINE_FLAGS)?;
    let mach = flags.required_number("mach")?;
    let altitude_m = flags.required_number("altitude-m")?;
    let alpha_deg = flags.required_number("alpha-deg")?;
    let fuel = Fuel {
        phi1: flags.required_number("phi1")?,
        phi2: flags.number("phi2")?.unwrap_or(0.0),
    };
    let atmosphere: Atmosphere = flags.choice("atmosphere")?.unwrap_or_default();
    let was_unstarted = was_unstarted(&flags)?;
    let engine = Scramjet::new(engine_params(&flags)?)?;
    let air = atmosphere.at(altitude_m)?;
    Error::check_range("mach", mach, 0.1, 30.0)?;
    let flight = FlightCondition {
        mach,
        velocity_m_s: mach * air.speed_of_sound_m_s,
        altitude_m,
        alpha_rad: alpha_deg.to_radians(),
        air,
    };
    let (report, profile) = engine.evaluate_with_profile(&flight, fuel, was_unstarted)?;
    let p = &report.propulsion;
    let mut warnings = Vec::new();
    if !report.inlet.in_table {
        warnings.push(format!(
            "Mach {mach} / alpha {alpha_deg} deg is outside the inlet's CFD table: M2 and sigma \
             are those of the nearest table point"
        ));
    }
    Ok(json!({
        "thrust_N_per_m": p.thrust_n_per_m,
        "thrust_moment_Nm_per_m": p.thrust_moment_nm_per_m,
        "mdot_air_kg_s_per_m": p.mdot_air_kg_s_per_m,
        "margin": p.margin,
        "mode": p.mode,
        "inlet": report.inlet,
        "capture_area_m2_per_m": report.capture_area_m2_per_m,
        "capture_area_ratio": report.capture_area_ratio,
        "shock_train": report.duct.shock_train,
        "combustor": report.duct.combustor,
        "exit": report.duct.exit,
        "stations": report.duct.stations,
        "profile": profile,
        "warnings": warnings,
    }))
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
pub fn engine_duct(args: &[String]) -> Result<Value, Error> {
    let flags = Flags::parse(args, &ENGINE_DUCT_FLAGS)?;
    let entrance = IsolatorEntrance {
        mach: flags.required_number("m2")?,
        p_pa: flags.required_number("p2-pa")?,
        tt_k: flags.required_number("tt2-k")?,
    };
    let fuel = Fuel {
        phi1: flags.required_number("phi1")?,
        phi2: flags.number("phi2")?.unwrap_or(0.0),
    };
    let engine = Scramjet::new(engine_params(&flags)?)?;
    let (flow, profile) = engine.evaluate_duct(&entrance, fuel, was_unstarted(&flags)?)?;
    Ok(json!({
        "mode": flow.mode,
        "margin": flow.margin,
        "mdot_air_kg_s_per_m": flow.mdot_air_kg_s_per_m,
        "shock_train": flow.shock_train,
        "combustor": flow.combustor,
        "exit": flow.exit,
        "stations": flow.stations,
        "profile": profile,
    }))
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

fn engine_params(flags: &Flags) -> Result<ScramjetParams, Error> {
    match flags.text("engine-params") {
        Some(text) => {
            serde_json::from_str(text).map_err(|e| Error::invalid("--engine-params", e.to_string()))
        }
        None => Ok(ScramjetParams::default()),
    }
}

/// `aeroprop duct` with the problem as JSON on stdin.
pub fn duct(stdin: &str) -> Result<Value, Error> {
    let problem: DuctProblem =
        serde_json::from_str(stdin).map_err(|e| Error::invalid("duct input", e.to_string()))?;
    let solution = solve_duct(&problem)?;
    serde_json::to_value(solution).map_err(|e| Error::invalid("duct output", e.to_string()))
}

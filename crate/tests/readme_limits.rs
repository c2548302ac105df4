//! The README's "Limits of the other commands" are the code's: each sentence is rebuilt here
//! from the constants the checks use (engine::single_duct, engine::operability, the vehicle's
//! alpha envelope, the atmosphere, the LQR problem's caps) and must appear in the README as
//! written. The checks themselves are exercised at and past each limit in engine_cli.rs,
//! operability.rs and riccati.rs.

use aeroprop::engine::operability::{AXIS_COUNT, MACH_RANGE, MAX_CELLS, PHI_RANGE};
use aeroprop::engine::single_duct::{
    AREA_RANGE_M2, CF_RANGE, INFLOW_MACH_RANGE, MAX_NODES, MIN_CELL_M, TT_RANGE_K, X_RANGE_M,
};
use aeroprop::physics::atmosphere::MAX_ALTITUDE_M;
use aeroprop::physics::thermo::{T_MAX_K, T_MIN_K};
use aeroprop::vehicle::ALPHA_ENVELOPE_DEG;

const README: &str = include_str!("../../README.md");

/// The README's text with line breaks as spaces (its paragraphs wrap anywhere).
fn readme() -> String {
    README.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// "10 001" as the README writes counts over 9 999.
fn count(n: usize) -> String {
    if n < 10_000 {
        return n.to_string();
    }
    format!("{} {:03}", n / 1000, n % 1000)
}

fn assert_in_readme(sentence: &str) {
    assert!(readme().contains(sentence), "the README lacks: {sentence}");
}

#[test]
fn the_map_limits_in_the_readme_are_the_checks() {
    let side = (MAX_CELLS as f64).sqrt() as usize;
    assert_eq!(side * side, MAX_CELLS, "the cap is a square grid");
    assert_in_readme(&format!(
        "`map` (and the page's operability map): Mach {}-{}, altitude 0-{} km, `phi2` {}-{}, \
         the alpha axis within {}..{} deg, the phi1 axis within {}..{}, {} to {} points an axis \
         and at most {side} x {side} cells",
        MACH_RANGE.0,
        MACH_RANGE.1,
        MAX_ALTITUDE_M / 1000.0,
        PHI_RANGE.0,
        PHI_RANGE.1,
        ALPHA_ENVELOPE_DEG.0,
        ALPHA_ENVELOPE_DEG.1,
        PHI_RANGE.0,
        PHI_RANGE.1,
        AXIS_COUNT.0,
        AXIS_COUNT.1,
    ));
}

#[test]
fn the_duct_limits_in_the_readme_are_the_checks() {
    assert_in_readme(&format!(
        "`duct`: 2 to {} stations within {}..{} m, at least {:e} m apart, areas {:e} to {:e} \
         m^2, `Tt_K` {} K to {:e} K, `cf` {}-{}, inflow Mach {}-{} and `T_K` {}-{} K.",
        count(MAX_NODES),
        X_RANGE_M.0,
        X_RANGE_M.1,
        MIN_CELL_M,
        AREA_RANGE_M2.0,
        AREA_RANGE_M2.1,
        TT_RANGE_K.0,
        TT_RANGE_K.1,
        CF_RANGE.0,
        CF_RANGE.1,
        INFLOW_MACH_RANGE.0,
        INFLOW_MACH_RANGE.1,
        T_MIN_K,
        T_MAX_K,
    ));
}

#[test]
fn the_lqr_limits_in_the_readme_are_the_checks() {
    use aeroprop::control::riccati::{MAX_DIMENSION, MAX_ENTRY, MIN_R_DIAGONAL};
    assert_in_readme(&format!(
        "`lqr`: A n x n, B n x m, Q n x n, R m x m with n and m from 1 to {MAX_DIMENSION}"
    ));
    assert_in_readme(&format!(
        "every entry finite and at most {MAX_ENTRY:e} in size, R's diagonal at least \
         {MIN_R_DIAGONAL:e}."
    ));
}

#[test]
fn the_airframe_factor_range_in_the_readme_is_the_scenarios() {
    let scenario = aeroprop::sim::presets::preset("fuel-step").unwrap();
    let fields = [
        "lift_scale",
        "drag_scale",
        "moment_scale",
        "mass_scale",
        "inertia_scale",
    ];
    let ranges: Vec<(f64, f64)> = fields
        .iter()
        .map(|f| scenario.range_at(&format!("vehicle_params.{f}")).unwrap())
        .collect();
    assert!(
        ranges.windows(2).all(|w| w[0] == w[1]),
        "one range for every factor"
    );
    let (lo, hi) = ranges[0];
    assert_in_readme(&format!(
        "`vehicle_params.lift_scale`, `drag_scale`, `moment_scale`, `mass_scale`, \
         `inertia_scale`, 1 by default, {lo} to {hi};"
    ));
    assert_eq!(scenario.vehicle_params.lift_scale, 1.0);
}

#[test]
fn the_atmosphere_departure_ranges_in_the_readme_are_the_scenarios() {
    let scenario = aeroprop::sim::presets::preset("fuel-step").unwrap();
    let range = |f: &str| {
        scenario
            .range_at(&format!("atmosphere_params.{f}"))
            .unwrap()
    };
    let (lo, hi) = range("density_scale");
    let (cold, hot) = range("temperature_offset_k");
    assert_in_readme(&format!(
        "`atmosphere_params.density_scale`, 1 by default, {lo} to {hi}, and \
         `atmosphere_params.temperature_offset_k`, 0 by default, {cold} to {hot} K"
    ));
    let air = scenario.atmosphere_params;
    assert_eq!((air.density_scale, air.temperature_offset_k), (1.0, 0.0));
}

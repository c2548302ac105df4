//! The engine protection (docs/model.md section 11): the lever it pulls, its linearised loop,
//! the acceleration presets, and its settings' errors. Each number the README prints about it
//! is asserted here to the precision printed there.

use aeroprop::atmosphere::Atmosphere;
use aeroprop::engine::{FlightCondition, Fuel, Scramjet, ScramjetReport};

/// One evaluation of the default engine at Mach 5 / 22 km, alpha 2.44 deg (the phi1 = 0.33
/// trim's), started before.
fn evaluate(phi1: f64, phi2: f64) -> ScramjetReport {
    let flight =
        FlightCondition::new(Atmosphere::Us76, 5.0, 22_000.0, 2.44f64.to_radians()).unwrap();
    Scramjet::default()
        .evaluate(&flight, Fuel { phi1, phi2 }, false)
        .unwrap()
}

/// `value` printed with `decimals` decimals is `printed`.
fn assert_printed(what: &str, value: f64, decimals: usize, printed: &str) {
    let shown = format!("{value:.decimals$}");
    assert_eq!(shown, printed, "{what}: {value}");
}

/// The README's "lever": moving 0.10 of phi from stage 1 to stage 2 at the critical point
/// (`aeroprop engine --mach 5 --altitude-m 22000 --alpha-deg 2.44 --phi1 0.46 --phi2 0.10`
/// against `--phi1 0.56`).
#[test]
fn shifting_a_tenth_of_phi_to_stage_two_buys_margin_for_a_little_thrust() {
    let single = evaluate(0.56, 0.0);
    let split = evaluate(0.46, 0.10);
    assert_printed(
        "margin, phi1 0.56",
        single.propulsion.margin.unwrap(),
        3,
        "0.009",
    );
    assert_printed(
        "margin, 0.46 + 0.10",
        split.propulsion.margin.unwrap(),
        3,
        "0.644",
    );
    let (t1, t2) = (
        single.propulsion.thrust_n_per_m,
        split.propulsion.thrust_n_per_m,
    );
    assert_printed("thrust, phi1 0.56, kN/m", t1 / 1e3, 2, "60.69");
    assert_printed("thrust, 0.46 + 0.10, kN/m", t2 / 1e3, 2, "57.98");
    assert_printed("thrust cost, %", 100.0 * (1.0 - t2 / t1), 1, "4.5");
    // The same fuel burns by the combustor's exit, so the exit's total temperature hardly
    // moves: the split is a margin lever, not a temperature one.
    let (tt_single, tt_split) = (single.duct.combustor.tt4_k, split.duct.combustor.tt4_k);
    assert_printed("Tt4, phi1 0.56, K", tt_single, 0, "2270");
    assert_printed("Tt4, 0.46 + 0.10, K", tt_split, 0, "2271");
}

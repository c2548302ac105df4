//! The default engine sized once against the paper's operating points (MODEL.md section 5):
//! the vehicle trims in level flight at Mach 6 / 24 km with phi1 near 0.33, and at Mach 5 /
//! 22 km the engine runs with a comfortable margin at phi1 = 0.33 and close to its limit, still
//! started, at phi1 = 0.56. Trim is the vehicle's own (aeroprop::vehicle::trim) with the
//! one-dimensional engine as its thrust model.

use aeroprop::engine::{Fuel, Mode, Scramjet};
use aeroprop::vehicle::{trim, Trim, TrimKind, TrimRequest, Vehicle};

fn trimmed(mach: f64, altitude_m: f64, kind: TrimKind, phi1: f64) -> Trim {
    let vehicle = Vehicle::default();
    let a = vehicle
        .atmosphere
        .at(altitude_m)
        .unwrap()
        .speed_of_sound_m_s;
    let req = TrimRequest {
        velocity_m_s: mach * a,
        altitude_m,
        kind,
        phi1,
        phi2: 0.0,
    };
    trim(&vehicle, &Scramjet::default(), &req).unwrap()
}

fn describe(label: &str, t: &Trim) {
    let p = &t.propulsion;
    println!(
        "{label}: alpha {:.3} deg, de {:.3} deg, phi1 {:.4}, thrust {:.0} N/m, vdot {:.3} m/s^2, \
         mode {:?}, margin {:.3}, mdot {:.1} kg/(s m)",
        t.state.alpha_rad.to_degrees(),
        t.delta_e_rad.to_degrees(),
        t.fuel.phi1,
        p.thrust_n_per_m,
        t.vdot_m_s2,
        p.mode,
        p.margin.unwrap(),
        p.mdot_air_kg_s_per_m.unwrap()
    );
}

#[test]
fn level_flight_at_mach_6_and_24_km_trims_near_phi1_0_33() {
    let t = trimmed(6.0, 24_000.0, TrimKind::Full, 0.33);
    describe("Mach 6 / 24 km, full trim", &t);
    assert!(
        (0.28..=0.38).contains(&t.fuel.phi1),
        "trim phi1 {}",
        t.fuel.phi1
    );
    assert_ne!(t.propulsion.mode, Mode::Unstarted);
    assert!(t.propulsion.margin.unwrap() > 0.5);
    // The paper's fuel step (+0.25) must not unstart the engine at this point.
    let engine = Scramjet::default();
    let vehicle = Vehicle::default();
    let flight = vehicle
        .flight_condition(&t.state, t.state.alpha_rad)
        .unwrap();
    let stepped = engine
        .evaluate(
            &flight,
            Fuel {
                phi1: t.fuel.phi1 + 0.25,
                phi2: 0.0,
            },
            false,
        )
        .unwrap();
    println!(
        "  phi1 + 0.25: thrust {:.0} N/m, mode {:?}, margin {:.3}",
        stepped.propulsion.thrust_n_per_m,
        stepped.propulsion.mode,
        stepped.propulsion.margin.unwrap()
    );
    assert_ne!(stepped.propulsion.mode, Mode::Unstarted);
    assert!(stepped.propulsion.thrust_n_per_m > 1.3 * t.propulsion.thrust_n_per_m);
}

#[test]
fn mach_5_at_22_km_is_comfortable_at_phi1_0_33_and_critical_at_0_56() {
    let cruise = trimmed(5.0, 22_000.0, TrimKind::FixedFuel, 0.33);
    describe("Mach 5 / 22 km, phi1 = 0.33", &cruise);
    assert_ne!(cruise.propulsion.mode, Mode::Unstarted);
    assert!(cruise.propulsion.margin.unwrap() >= 0.5);

    let critical = trimmed(5.0, 22_000.0, TrimKind::FixedFuel, 0.56);
    describe("Mach 5 / 22 km, phi1 = 0.56", &critical);
    assert_ne!(critical.propulsion.mode, Mode::Unstarted);
    let margin = critical.propulsion.margin.unwrap();
    assert!(
        margin > 0.0 && margin < 0.25,
        "close to the limit: {margin}"
    );
}

/// How the margin moves with alpha and flight Mach at the critical point (phi1 = 0.56), the
/// numbers of docs/engine.md. In ram mode the thermal throat alone fixes M3, so the demand
/// p3/p2 = (M2/M3) sqrt(psi2/psi3) grows with M2: lower alpha (higher M2, from the table)
/// lengthens the train faster than the (M2^2 - 1) of Waltrup-Billig shortens it, and the margin
/// falls; higher alpha lowers M2 and with it the normal-shock limit, which p3/p2 then meets.
/// Higher flight Mach raises Tt2 (less relative heat release moves the throat downstream and
/// raises M3), so the margin grows, as the paper describes for the accelerating vehicle.
#[test]
fn critical_engine_margin_against_alpha_and_flight_mach() {
    let engine = Scramjet::default();
    let vehicle = Vehicle::default();
    let critical = trimmed(5.0, 22_000.0, TrimKind::FixedFuel, 0.56);
    let fuel = Fuel {
        phi1: 0.56,
        phi2: 0.0,
    };
    let at = |d_alpha_deg: f64, d_mach: f64| {
        let mut x = critical.state;
        x.alpha_rad += d_alpha_deg.to_radians();
        let a = vehicle
            .atmosphere
            .at(x.altitude_m)
            .unwrap()
            .speed_of_sound_m_s;
        x.velocity_m_s += d_mach * a;
        let f = vehicle.flight_condition(&x, x.alpha_rad).unwrap();
        engine.evaluate(&f, fuel, false).unwrap()
    };
    let margin = |da: f64, dm: f64| at(da, dm).propulsion.margin.unwrap();
    let base = at(0.0, 0.0);
    let per_deg = (margin(0.1, 0.0) - margin(-0.1, 0.0)) / 0.2;
    let per_mach = (margin(0.0, 0.05) - margin(0.0, -0.05)) / 0.1;
    println!(
        "critical point: margin {:.4}, p3/p2 {:.3} of limit {:.3}; d margin/d alpha = {per_deg:.4} /deg, d margin/d Mach = {per_mach:.4} /Mach",
        base.propulsion.margin.unwrap(),
        base.duct.shock_train.pressure_ratio,
        base.duct.shock_train.pressure_ratio_limit
    );
    let first_unstart = |step: f64| {
        (1..400)
            .map(|i| step * i as f64)
            .find(|&d| at(d, 0.0).propulsion.mode == Mode::Unstarted)
    };
    let (down, up) = (first_unstart(-0.01), first_unstart(0.01));
    println!("unstarts when alpha changes by {down:?} deg (down) or {up:?} deg (up)");
    assert!(per_deg > 0.0 && per_mach > 0.0);
    assert!(
        down.is_some_and(|d| d > -4.0),
        "a nose-down excursion unstarts the critical engine"
    );
}

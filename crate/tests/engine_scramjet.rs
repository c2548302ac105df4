//! The dual-mode scramjet as a whole: conservation along the march, the map over the paper's
//! envelope (finite numbers or a clear error, never NaN or a panic), the trends the paper's
//! coupling rests on, unstart hysteresis, and the paper's validation condition.

use aeroprop::atmosphere::Atmosphere;
use aeroprop::engine::combustor::{Combustor, FlowPoint, ScramOutcome};
use aeroprop::engine::{FlightCondition, Fuel, IsolatorEntrance, Mode, Scramjet, ScramjetParams};
use aeroprop::gas;

fn flight(mach: f64, altitude_m: f64, alpha_deg: f64) -> FlightCondition {
    FlightCondition::new(Atmosphere::Us76, mach, altitude_m, alpha_deg.to_radians()).unwrap()
}

fn fuel(phi1: f64, phi2: f64) -> Fuel {
    Fuel { phi1, phi2 }
}

// ------------------------------------------------------------------ conservation

/// Station-3 conditions of Mach 5 / 22 km flight at alpha 2.7 deg (a representative entrance).
fn combustor_entrance() -> (f64, f64, f64, f64) {
    let (m3, p3, tt3) = (2.0, 1.3e5, 1311.0);
    let t3 = tt3 / gas::psi(1.4, m3);
    let p = ScramjetParams::default();
    let mdot = p3 * p.isolator_height_m * m3 * (1.4 / (p.gas_constant_j_kg_k * t3)).sqrt();
    (m3, p3, tt3, mdot)
}

/// Mass: p A M sqrt(g / (R T)) at every node against air + mixed fuel. Pressure comes from the
/// marched impulse function, so this is a check of the march, not an identity.
fn worst_mass_error(points: &[FlowPoint], r: f64) -> f64 {
    points
        .iter()
        .map(|q| {
            let mdot = q.p_pa * q.area_m2 * q.mach * (1.4 / (r * q.t_k)).sqrt();
            (mdot / q.mdot_kg_s - 1.0).abs()
        })
        .fold(0.0, f64::max)
}

/// Energy: (1+f4) cp Tt4 = cp Tt3 + f4 cp T_fuel + eta_c LHV f4 - integral of the wall loss,
/// with the wall loss integrated independently (trapezoid on 4000 points).
fn energy_error(c: &Combustor, p: &ScramjetParams, tt3: f64) -> f64 {
    let len = p.combustor_length_m;
    let n = 4000;
    let h = len / n as f64;
    let wall = |x: f64| (1.0 + c.fuel_air_ratio(x)) * c.wall_loss_rate(x, c.total_temperature(x));
    let loss: f64 = (0..n)
        .map(|i| 0.5 * h * (wall(i as f64 * h) + wall((i + 1) as f64 * h)))
        .sum();
    let f4 = c.fuel_air_ratio(len);
    let release = p.combustion_efficiency * p.fuel_lower_heating_value_j_kg / p.cp();
    let expected = tt3 + f4 * p.fuel_temperature_k + release * f4 - loss;
    let got = (1.0 + f4) * c.total_temperature(len);
    (got - expected).abs() / (release * f4)
}

/// Momentum: I4 - I3 = integral of p dA - integral of tau_w P dx (fuel injected normally), both
/// integrated by the trapezoid rule on the march nodes; P = 2 per metre of span.
fn momentum_error(points: &[FlowPoint], cf: f64) -> f64 {
    let impulse = |q: &FlowPoint| q.p_pa * q.area_m2 * (1.0 + 1.4 * q.mach * q.mach);
    let mut integral = 0.0;
    for w in points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        integral += 0.5 * (a.p_pa + b.p_pa) * (b.area_m2 - a.area_m2);
        let shear = |q: &FlowPoint| cf * 1.4 * q.p_pa * q.mach * q.mach;
        integral -= 0.5 * (shear(a) + shear(b)) * (b.x - a.x);
    }
    let (first, last) = (&points[0], points.last().unwrap());
    (impulse(last) - impulse(first) - integral).abs() / impulse(first)
}

#[test]
fn scram_march_conserves_mass_momentum_and_energy() {
    let p = ScramjetParams::default();
    let (m3, p3, tt3, mdot) = combustor_entrance();
    let c = Combustor::new(&p, fuel(0.2, 0.1), tt3);
    let ScramOutcome::Passed(flow) = c.scram(mdot, m3, p3, true) else {
        panic!("supersonic throughout expected");
    };
    let (mass, mom, energy) = (
        worst_mass_error(&flow.points, p.gas_constant_j_kg_k),
        momentum_error(&flow.points, p.skin_friction_coefficient),
        energy_error(&c, &p, tt3),
    );
    println!("scram: mass {mass:.1e}, momentum {mom:.1e}, energy {energy:.1e}");
    assert!(mass < 1e-6, "mass {mass}");
    assert!(mom < 2e-4, "momentum {mom}");
    assert!(energy < 1e-8, "energy {energy}");
}

#[test]
fn ram_march_conserves_mass_and_momentum_through_the_thermal_throat() {
    let p = ScramjetParams::default();
    let (m3, p3, tt3, mdot) = combustor_entrance();
    let c = Combustor::new(&p, fuel(0.56, 0.0), tt3);
    let ScramOutcome::Choked(entry) = c.scram(mdot, m3, p3, false) else {
        panic!("phi1 = 0.56 should choke the supersonic flow");
    };
    let flow = c.ram(mdot, &entry, true).unwrap();
    assert!(flow.shock.is_none(), "shock train in the isolator");
    assert!(flow.entrance.mach < 1.0 && flow.exit.mach > 1.0);
    let xt = flow.throat_m.unwrap();
    assert!(xt > 0.0 && xt < p.combustor_length_m);
    let (mass, mom, energy) = (
        worst_mass_error(&flow.points, p.gas_constant_j_kg_k),
        momentum_error(&flow.points, p.skin_friction_coefficient),
        energy_error(&c, &p, tt3),
    );
    println!("ram: throat at {xt:.3} m, mass {mass:.1e}, momentum {mom:.1e}, energy {energy:.1e}");
    assert!(mass < 5e-5, "mass {mass}");
    assert!(mom < 2e-4, "momentum {mom}");
    assert!(energy < 1e-8, "energy {energy}");
    // M passes 1 once and smoothly: no NaN, no jump larger than a cell's worth.
    let crossings = flow
        .points
        .windows(2)
        .filter(|w| (w[0].mach - 1.0) * (w[1].mach - 1.0) <= 0.0);
    assert_eq!(crossings.count(), 1);
    for w in flow.points.windows(2) {
        assert!(
            (w[1].mach - w[0].mach).abs() < 0.1,
            "smooth: {} -> {}",
            w[0].mach,
            w[1].mach
        );
    }
}

/// Regression: Mach 5.5 / 32 km, alpha -2 deg, phi1 = phi2 = 0.25 once failed with "ram-mode
/// shock position did not converge". The supersonic entrance flow chokes just upstream of the
/// thermal throat, so the normal shock that matches the subsonic branch is weak and stands in
/// the last, partial step before the choke, which the scan over the stations did not reach.
/// The bracket is now closed at the choke (where the shock vanishes): a weak shock just
/// upstream of the throat, conservation holding, and thrust continuous with the scram-mode
/// points on either side of the scram-ram transition.
#[test]
fn near_critical_stage_two_fuelling_places_a_weak_shock_before_the_throat() {
    let engine = Scramjet::default();
    let p = ScramjetParams::default();
    let f = flight(5.5, 32_000.0, -2.0);
    let (r, prof) = engine
        .evaluate_with_profile(&f, fuel(0.25, 0.25), false)
        .unwrap();
    let pr = &r.propulsion;
    assert_eq!(pr.mode, Mode::Ram);
    assert!(pr.thrust_n_per_m.is_finite() && pr.thrust_n_per_m > 0.0);
    assert!((0.0..=1.0).contains(&pr.margin.unwrap()));
    for v in [&prof.x_m, &prof.p_pa, &prof.mach, &prof.t_k, &prof.tt_k] {
        assert!(v.iter().all(|x| x.is_finite() && *x >= 0.0));
    }
    // The regime boundary: scram just below phi2 = 0.25, ram above; thrust continuous.
    let thrust = |phi2: f64| {
        let r = engine.evaluate(&f, fuel(0.25, phi2), false).unwrap();
        (r.propulsion.thrust_n_per_m, r.propulsion.mode)
    };
    let ((below, mode_below), (above, mode_above)) = (thrust(0.245), thrust(0.255));
    assert_eq!((mode_below, mode_above), (Mode::Scram, Mode::Ram));
    let mid = 0.5 * (below + above);
    println!(
        "near-critical: thrust {:.1} N/m, neighbours {below:.1} / {above:.1}",
        pr.thrust_n_per_m
    );
    assert!(
        (pr.thrust_n_per_m - mid).abs() < 2e-3 * mid,
        "thrust continuous across the scram-ram transition: {} vs {mid}",
        pr.thrust_n_per_m
    );

    // The combustor on its own, from the engine's station-3 state.
    let (m3, p3, tt3) = (r.duct.combustor.m3, r.duct.combustor.p3_pa, prof.tt_k[0]);
    let mdot = r.duct.mdot_air_kg_s_per_m;
    let c = Combustor::new(&p, fuel(0.25, 0.25), tt3);
    let ScramOutcome::Choked(entry) = c.scram(mdot, m3, p3, false) else {
        panic!("the supersonic entrance flow should choke");
    };
    let flow = c.ram(mdot, &entry, true).unwrap();
    let shock = flow.shock.expect("a normal shock in the combustor");
    let xt = flow.throat_m.unwrap();
    println!(
        "near-critical: shock at {:.4} m (M {:.4}, p ratio {:.4}), throat at {xt:.4} m",
        shock.x,
        shock.mach_before,
        shock.p_after_pa / shock.p_before_pa
    );
    assert!(shock.x > 0.0 && shock.x <= xt);
    assert!(
        shock.mach_before > 1.0 && shock.mach_before < 1.2,
        "a weak shock"
    );
    assert!(shock.p_after_pa > shock.p_before_pa);
    let (mass, mom, energy) = (
        worst_mass_error(&flow.points, p.gas_constant_j_kg_k),
        momentum_error(&flow.points, p.skin_friction_coefficient),
        energy_error(&c, &p, tt3),
    );
    println!("near-critical: mass {mass:.1e}, momentum {mom:.1e}, energy {energy:.1e}");
    assert!(mass < 5e-5, "mass {mass}");
    assert!(mom < 2e-4, "momentum {mom}");
    assert!(energy < 1e-8, "energy {energy}");
    assert!(
        flow.points.windows(2).all(|w| w[1].x >= w[0].x),
        "profile ordered along x"
    );
}

// ------------------------------------------------------------------ the map

#[test]
fn every_point_of_the_envelope_is_finite_or_a_clear_error() {
    let engine = Scramjet::default();
    let (mut ok, mut errors) = (0, Vec::new());
    for mach in [4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0] {
        for alt in [20_000.0, 26_000.0, 32_000.0] {
            for alpha in [-2.0, 0.0, 2.0, 4.0, 6.0, 8.0] {
                for phi1 in [0.0, 0.25, 0.5, 0.75, 1.0] {
                    for phi2 in [0.0, 0.25, 0.5] {
                        for was_unstarted in [false, true] {
                            let f = flight(mach, alt, alpha);
                            match engine.evaluate_with_profile(&f, fuel(phi1, phi2), was_unstarted)
                            {
                                Ok((r, prof)) => {
                                    let pr = &r.propulsion;
                                    let margin = pr.margin.unwrap();
                                    assert!(pr.thrust_n_per_m.is_finite());
                                    assert!(pr.thrust_moment_nm_per_m.is_finite());
                                    assert!(pr.mdot_air_kg_s_per_m.unwrap() > 0.0);
                                    assert!((0.0..=1.0).contains(&margin));
                                    assert_eq!(margin == 0.0, pr.mode == Mode::Unstarted);
                                    assert!(r.inlet.m2.is_finite() && r.inlet.sigma.is_finite());
                                    assert!(r.capture_area_m2_per_m.is_finite());
                                    for v in
                                        [&prof.x_m, &prof.p_pa, &prof.mach, &prof.t_k, &prof.tt_k]
                                    {
                                        assert!(v.iter().all(|x| x.is_finite() && *x >= 0.0));
                                    }
                                    ok += 1;
                                }
                                Err(e) => errors
                                    .push(format!("M{mach} h{alt} a{alpha} {phi1}/{phi2}: {e}")),
                            }
                        }
                    }
                }
            }
        }
    }
    println!("{ok} evaluations finite, {} errors", errors.len());
    for e in errors.iter().take(10) {
        println!("  {e}");
    }
    assert!(errors.iter().all(|e| !e.contains("NaN")));
    assert!(
        errors.len() * 50 < ok,
        "errors should be exceptions: {}",
        errors.len()
    );
}

#[test]
fn margin_falls_and_thrust_rises_with_phi1_while_started() {
    let engine = Scramjet::default();
    for (mach, alt, alpha) in [(5.0, 22_000.0, 2.7), (6.0, 24_000.0, 2.6)] {
        let f = flight(mach, alt, alpha);
        let mut last: Option<(f64, f64)> = None;
        let mut started = 0;
        for i in 0..=50 {
            let phi1 = 0.02 * i as f64;
            let r = engine.evaluate(&f, fuel(phi1, 0.0), false).unwrap();
            if r.propulsion.mode == Mode::Unstarted {
                break;
            }
            started += 1;
            let (margin, thrust) = (r.propulsion.margin.unwrap(), r.propulsion.thrust_n_per_m);
            if let Some((m0, t0)) = last {
                assert!(
                    margin <= m0,
                    "M{mach} phi1 {phi1}: margin {margin} after {m0}"
                );
                assert!(
                    thrust > t0,
                    "M{mach} phi1 {phi1}: thrust {thrust} after {t0}"
                );
            }
            last = Some((margin, thrust));
        }
        assert!(started > 10, "M{mach}: started over a useful range");
    }
}

#[test]
fn air_mass_flow_rises_with_alpha() {
    // Over the table mdot ~ sigma MFP(M2) rises with alpha at Mach 4-6. At Mach 7 it does not:
    // sigma falls faster (0.442 -> 0.228) than M2 lowers the area ratio (MODEL.md's claim is
    // about Mach 5), so Mach 7 is left out.
    let engine = Scramjet::default();
    for mach in [4.0, 5.0, 5.5, 6.0] {
        let mut last = 0.0;
        for i in 0..=20 {
            let alpha = -2.0 + 0.5 * i as f64;
            if mach < 5.0 && alpha > 6.0 {
                break; // the missing corner of the table
            }
            let r = engine
                .evaluate(&flight(mach, 24_000.0, alpha), fuel(0.3, 0.0), false)
                .unwrap();
            let mdot = r.propulsion.mdot_air_kg_s_per_m.unwrap();
            if r.propulsion.mode != Mode::Unstarted {
                assert!(mdot > last, "M{mach} alpha {alpha}: {mdot} after {last}");
                last = mdot;
            }
        }
    }
}

#[test]
fn capture_area_is_the_plausible_contraction_model_md_quotes() {
    let engine = Scramjet::default();
    for (mach, alt, want) in [(5.0, 22_000.0, 7.5), (6.0, 24_000.0, 9.6)] {
        let r = engine
            .evaluate(&flight(mach, alt, 2.0), fuel(0.0, 0.0), false)
            .unwrap();
        assert!(
            (r.capture_area_ratio / want - 1.0).abs() < 0.03,
            "{}",
            r.capture_area_ratio
        );
    }
}

#[test]
fn outside_the_inlet_table_is_flagged() {
    let engine = Scramjet::default();
    let r = engine
        .evaluate(&flight(7.5, 30_000.0, 2.0), fuel(0.3, 0.0), false)
        .unwrap();
    assert!(!r.inlet.in_table);
    let r = engine
        .evaluate(&flight(6.0, 24_000.0, 2.0), fuel(0.3, 0.0), false)
        .unwrap();
    assert!(r.inlet.in_table);
}

// ------------------------------------------------------------------ unstart and restart

#[test]
fn unstart_latches_until_fuel_is_cut_back_to_the_restart_margin() {
    let engine = Scramjet::default();
    let f = flight(5.0, 22_000.0, 2.7);
    let eval = |phi1: f64, was: bool| engine.evaluate(&f, fuel(phi1, 0.0), was).unwrap();
    // Find the unstart point by bisection on phi1.
    let (mut lo, mut hi) = (0.3, 1.0);
    assert_ne!(eval(lo, false).propulsion.mode, Mode::Unstarted);
    assert_eq!(eval(hi, false).propulsion.mode, Mode::Unstarted);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if eval(mid, false).propulsion.mode == Mode::Unstarted {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let just_below = eval(lo - 1e-3, false);
    assert!(just_below.propulsion.margin.unwrap() < engine.params.restart_margin);
    // Just below the unstart point: started if it was, still unstarted if it was not.
    assert_ne!(just_below.propulsion.mode, Mode::Unstarted);
    let latched = eval(lo - 1e-3, true);
    assert_eq!(latched.propulsion.mode, Mode::Unstarted);
    assert_eq!(latched.propulsion.margin, Some(0.0));
    // An unstarted engine loses most of its thrust and spills air.
    assert!(latched.propulsion.thrust_n_per_m < 0.5 * just_below.propulsion.thrust_n_per_m);
    assert!(latched.propulsion.mdot_air_kg_s_per_m < just_below.propulsion.mdot_air_kg_s_per_m);
    // Cutting fuel back far enough restarts it.
    let restarted = eval(0.2, true);
    assert_ne!(restarted.propulsion.mode, Mode::Unstarted);
    assert!(restarted.propulsion.margin.unwrap() >= engine.params.restart_margin);
    println!("unstart at phi1 = {lo:.4}");
}

// ------------------------------------------------------------------ validation condition

#[test]
fn the_papers_validation_condition_runs_and_raises_the_pressure() {
    let engine = Scramjet::default();
    let entrance = IsolatorEntrance {
        mach: 2.0,
        p_pa: 0.059e6,
        tt_k: 1480.0,
    };
    let (flow, prof) = engine
        .evaluate_duct(&entrance, fuel(0.74 * 0.65, 0.74 * 0.35), false)
        .unwrap();
    println!(
        "validation: mode {:?}, margin {:.3}, p3/p2 {:.2}",
        flow.mode, flow.margin, flow.shock_train.pressure_ratio
    );
    assert!((prof.p_pa[0] - 0.059e6).abs() < 1.0);
    let peak = prof.p_pa.iter().cloned().fold(0.0, f64::max);
    assert!(
        peak > 1.5 * 0.059e6,
        "combustion raises the pressure: peak {peak}"
    );
    assert!(
        prof.x_m.windows(2).all(|w| w[1] >= w[0]),
        "profile ordered along x"
    );
    assert!(prof.tt_k.last().unwrap() > &1480.0);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let engine = Scramjet::default();
    let f = flight(5.0, 22_000.0, 2.0);
    assert!(engine.evaluate(&f, fuel(-0.1, 0.0), false).is_err());
    assert!(engine.evaluate(&f, fuel(f64::NAN, 0.0), false).is_err());
    let mut nan = f;
    nan.mach = f64::NAN;
    assert!(engine.evaluate(&nan, fuel(0.3, 0.0), false).is_err());
    let broken = Scramjet {
        params: ScramjetParams {
            isolator_height_m: -1.0,
            ..Default::default()
        },
    };
    assert!(broken.evaluate(&f, fuel(0.3, 0.0), false).is_err());
    let params: Result<ScramjetParams, _> = serde_json::from_str(r#"{"isolator_hieght_m": 0.1}"#);
    assert!(params.is_err(), "unknown fields are refused");
    let params: ScramjetParams = serde_json::from_str(r#"{"isolator_length_m": 0.9}"#).unwrap();
    assert_eq!(params.isolator_length_m, 0.9);
    assert_eq!(
        params.combustor_area_ratio,
        ScramjetParams::default().combustor_area_ratio
    );
}

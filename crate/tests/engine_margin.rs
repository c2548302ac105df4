//! The safety margin as a distance to unstart (docs/engine.md, "The safety margin"): its two
//! parts against textbook gas dynamics, its consistency with the unstart criteria, and its
//! value at the unstart boundary over the envelope, bisected, whichever criterion governs.

use aeroprop::engine::isolator::MarginLimit;
use aeroprop::engine::{
    FlightCondition, Fuel, IsolatorEntrance, Mode, PreparedScramjet, Scramjet, ScramjetParams,
    ScramjetReport,
};
use aeroprop::physics::atmosphere::Atmosphere;
use aeroprop::physics::gas;

mod common;
use common::bisection::{bisect, midpoint, Stop};

fn flight(mach: f64, altitude_m: f64, alpha_deg: f64) -> FlightCondition {
    FlightCondition::new(Atmosphere::Us76, mach, altitude_m, alpha_deg.to_radians()).unwrap()
}

fn fuel(phi1: f64) -> Fuel {
    Fuel { phi1, phi2: 0.0 }
}

/// The altitude at which flight Mach `mach` has the dynamic pressure of Mach 5 at 22 km (the
/// paper's cruise point): the constant-q corridor, by bisection on the standard atmosphere's
/// pressure (q = gamma p M^2 / 2, gamma 1.4 of the free stream).
fn corridor_altitude(mach: f64) -> f64 {
    let pressure = |h: f64| Atmosphere::Us76.at(h).unwrap().pressure_pa;
    let target = pressure(22_000.0) * 25.0 / (mach * mach);
    midpoint(bisect(10_000.0, 40_000.0, Stop::Width(0.1), |h| {
        pressure(h) > target
    }))
}

/// The last started and the first unstarted evaluation along phi1 at one flight condition,
/// phi1 bisected to 1e-5 from [0, 2] (the stage's range); `None` if phi1 2 is still started.
/// Every evaluation on the way must succeed.
fn unstart_along_phi1(
    engine: &PreparedScramjet,
    f: &FlightCondition,
) -> Option<(f64, ScramjetReport, ScramjetReport)> {
    let eval = |phi1: f64| {
        engine
            .evaluate(f, fuel(phi1), false)
            .unwrap_or_else(|e| panic!("Mach {} phi1 {phi1}: {e}", f.mach))
    };
    let (mut lo, mut hi) = (0.0, 2.0);
    let (mut started, mut unstarted) = (eval(lo), eval(hi));
    assert_ne!(started.propulsion.mode, Mode::Unstarted, "Mach {}", f.mach);
    if unstarted.propulsion.mode != Mode::Unstarted {
        return None;
    }
    while hi - lo > 1e-5 {
        let mid = 0.5 * (lo + hi);
        let r = eval(mid);
        if r.propulsion.mode == Mode::Unstarted {
            (hi, unstarted) = (mid, r);
        } else {
            (lo, started) = (mid, r);
        }
    }
    Some((lo, started, unstarted))
}

/// Over Mach 4 to 7 along the constant-q corridor and alpha -2 to 8 deg, the margin at the
/// last started point before unstart is at most 0.01 and the unclipped margin at the first
/// unstarted point at least -0.01: the margin reaches zero at the boundary, whether the
/// train's length or the isolator's pressure limit governs (the length part alone read up to
/// 0.55 there at Mach 4). Both criteria govern somewhere in this grid.
#[test]
fn the_margin_reaches_zero_at_unstart_over_the_envelope() {
    let prepared = common::default_engine();
    let mut governing = Vec::new();
    let mut worst: (f64, String) = (0.0, String::new());
    // The length part's largest value at a boundary the pressure part governs.
    let mut length_part_at_pressure_limit: f64 = 0.0;
    for mach in [4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0] {
        let altitude = corridor_altitude(mach);
        for alpha in [-2.0, 0.0, 2.0, 4.0, 6.0, 8.0] {
            let f = flight(mach, altitude, alpha);
            let Some((phi1, started, unstarted)) = unstart_along_phi1(&prepared, &f) else {
                // Mach 7 at low alpha: the stoichiometric cap holds the heat below what
                // unstarts the engine up to the stage's range.
                assert!(mach >= 7.0 && alpha <= 2.0, "Mach {mach} alpha {alpha}");
                continue;
            };
            let last = started.duct.shock_train;
            let first = unstarted.duct.shock_train;
            let here = format!(
                "Mach {mach} ({altitude:.0} m) alpha {alpha}: phi1 {phi1:.5}, margin {:.4} \
                 ({:?}; length {:.4}, pressure {:.4}) -> {:.4}",
                last.margin,
                last.margin_limit,
                last.margin_length,
                last.margin_pressure,
                first.margin_unclipped
            );
            println!("{here}");
            assert!(last.margin <= 0.01, "{here}");
            assert!(first.margin_unclipped >= -0.01, "{here}");
            if last.margin > worst.0 {
                worst = (last.margin, here);
            }
            governing.push(last.margin_limit);
            if last.margin_limit == MarginLimit::Pressure {
                length_part_at_pressure_limit =
                    length_part_at_pressure_limit.max(last.margin_length);
            }
        }
    }
    println!("largest margin at the last started point: {}", worst.1);
    // docs/engine.md: what a margin of the length part alone would read at the boundary.
    assert_eq!(format!("{length_part_at_pressure_limit:.2}"), "0.52");
    assert!(governing.contains(&MarginLimit::Length));
    assert!(governing.contains(&MarginLimit::Pressure));
}

/// The margin is the lower part, `holds` is the margin not negative, and the engine is
/// unstarted exactly where it does not hold; the pressure part is negative exactly where the
/// separated core would be wider than the isolator's exit (the two statements of the
/// normal-shock limit). Along phi1 across the boundary at three conditions.
#[test]
fn the_margin_is_the_lower_part_and_unstart_is_where_it_is_negative() {
    let prepared = common::default_engine();
    for (mach, altitude, alpha) in [
        (4.0, 18_000.0, 2.0),
        (5.0, 22_000.0, 2.44),
        (6.0, 24_000.0, 4.0),
    ] {
        let f = flight(mach, altitude, alpha);
        for i in 0..=120 {
            let phi1 = 0.01 * i as f64;
            let r = prepared.evaluate(&f, fuel(phi1), false).unwrap();
            let t = r.duct.shock_train;
            let lower = t.margin_length.min(t.margin_pressure);
            assert_eq!(t.margin_unclipped, lower);
            assert_eq!(t.margin, lower.clamp(0.0, 1.0));
            let limit = if t.margin_pressure < t.margin_length {
                MarginLimit::Pressure
            } else {
                MarginLimit::Length
            };
            assert_eq!(t.margin_limit, limit);
            assert_eq!(t.holds, lower >= 0.0, "Mach {mach} phi1 {phi1}");
            assert_eq!(r.propulsion.mode == Mode::Unstarted, !t.holds);
            assert!(t.margin_length <= 1.0 && t.margin_pressure <= 1.0 + 1e-12);
            if let Some(fraction) = t.core_area_fraction.filter(|_| r.stations_in_isolator()) {
                assert_eq!(
                    t.margin_pressure < 0.0,
                    fraction > 1.0 + 1e-9,
                    "Mach {mach} phi1 {phi1}: pressure part {} core fraction {fraction}",
                    t.margin_pressure
                );
            }
        }
    }
}

trait TrainInIsolator {
    /// The train ends at the isolator exit (not at a shock in the combustor).
    fn stations_in_isolator(&self) -> bool;
}

impl TrainInIsolator for ScramjetReport {
    fn stations_in_isolator(&self) -> bool {
        self.duct.stations.combustor_shocks_m.is_empty()
    }
}

/// With a calorically perfect gas and no friction the train's leading edge has the entrance
/// state whatever it stands, so the pressure part is the textbook one:
/// (p_ns/p2 - p3/p2) / (p_ns/p2 - 1), p_ns/p2 = 1 + 2 gamma (M2^2 - 1)/(gamma + 1).
#[test]
fn the_pressure_part_is_the_normal_shocks_unused_pressure_rise() {
    let params = ScramjetParams {
        gas_model: aeroprop::physics::thermo::GasModel::CaloricallyPerfect,
        skin_friction_coefficient: 0.0,
        ..ScramjetParams::default()
    };
    let gamma = params.gamma;
    let engine = Scramjet::new(params).unwrap();
    let m2 = 2.2;
    let ns = gas::normal_shock(gamma, m2).unwrap().p2_p1;
    let mut trains = 0;
    for i in 0..=40 {
        let phi1 = 0.02 * i as f64;
        let entrance = IsolatorEntrance {
            mach: m2,
            p_pa: 50e3,
            tt_k: 1300.0,
        };
        let (flow, _) = engine
            .prepare()
            .unwrap()
            .evaluate_duct(&entrance, fuel(phi1), false)
            .unwrap();
        let t = flow.shock_train;
        if !flow.stations.combustor_shocks_m.is_empty() {
            continue;
        }
        assert!((t.pressure_ratio_limit - ns).abs() < 1e-9 * ns, "{phi1}");
        let textbook = (ns - t.pressure_ratio) / (ns - 1.0);
        assert!(
            (t.margin_pressure - textbook).abs() < 1e-9,
            "phi1 {phi1}: {} against {textbook}",
            t.margin_pressure
        );
        trains += usize::from(t.pressure_ratio > 1.0 + 1e-9);
    }
    assert!(trains >= 5, "{trains} evaluations with a train");
}

//! The quasi-1-D march (through the `duct` component solver) against the classical flows it
//! must reduce to, each computed by closed-form relations in physics/gas.rs (themselves checked against
//! pygasflow in engine_gas.rs): isentropic area change, Rayleigh heat addition including
//! choking, and Fanno friction.

use aeroprop::engine::single_duct::{solve_duct, DuctProblem, Inflow};
use aeroprop::physics::gas::{self, Branch};

const G: f64 = 1.4;

fn grid(n: usize, len: f64) -> Vec<f64> {
    (0..=n).map(|i| len * i as f64 / n as f64).collect()
}

fn problem(mach: f64, x: Vec<f64>, area: Vec<f64>) -> DuctProblem {
    DuctProblem {
        gamma: G,
        inflow: Inflow {
            mach,
            p_pa: 1.0e5,
            t_k: 300.0,
        },
        x_m: x,
        area_m2: area,
        tt_k: None,
        cf: 0.0,
        hydraulic_diameter_m: None,
    }
}

mod common;

/// The branch a flow at Mach `m` is on.
fn branch_of(m: f64) -> Branch {
    if m < 1.0 {
        Branch::Subsonic
    } else {
        Branch::Supersonic
    }
}

#[test]
fn area_change_reproduces_the_area_mach_relation_on_both_branches() {
    for (m0, branch) in [(0.3, Branch::Subsonic), (2.5, Branch::Supersonic)] {
        let x = grid(10, 1.0);
        let area: Vec<f64> = x.iter().map(|x| 1.0 + 0.8 * x).collect();
        let sol = solve_duct(&problem(m0, x, area.clone())).unwrap();
        let a_star = area[0] / gas::area_ratio(G, m0);
        let pt0 = sol.pt_pa[0];
        for (i, &m) in sol.mach.iter().enumerate() {
            let want = gas::mach_from_area_ratio(G, area[i] / a_star, branch).unwrap();
            assert!(common::relative_error(m, want) < 1e-8, "M {m} vs {want}");
            // No losses: total pressure stays put.
            assert!(common::relative_error(sol.pt_pa[i], pt0) < 1e-8);
        }
        assert!(!sol.choked);
    }
}

/// Tt(x) rising linearly in a constant-area frictionless duct is Rayleigh flow: the exit Mach
/// follows from Tt/Tt* alone, and p/p* from it.
#[test]
fn heat_addition_follows_rayleigh_flow() {
    for m0 in [0.3, 3.0] {
        let branch = branch_of(m0);
        let tt0 = 300.0 * gas::psi(G, m0);
        let r0 = gas::rayleigh(G, m0);
        let tt_star = tt0 / r0.tt_ttstar;
        let tt1 = 0.9 * tt_star;
        let x = grid(8, 2.0);
        let tt: Vec<f64> = x.iter().map(|x| tt0 + (tt1 - tt0) * x / 2.0).collect();
        let mut p = problem(m0, x.clone(), vec![0.1; x.len()]);
        p.tt_k = Some(tt.clone());
        let sol = solve_duct(&p).unwrap();
        let mut worst: f64 = 0.0;
        for (i, &tt_i) in tt.iter().enumerate() {
            let want = gas::rayleigh_mach_from_tt_ratio(G, tt_i / tt_star, branch).unwrap();
            worst = worst.max(common::relative_error(sol.mach[i], want));
            let p_want = 1.0e5 * gas::rayleigh(G, want).p_pstar / r0.p_pstar;
            worst = worst.max(common::relative_error(sol.p_pa[i], p_want));
        }
        println!("Rayleigh from M {m0}: worst relative error {worst:.1e}");
        assert!(worst < 1e-7, "{worst}");
        assert!(!sol.choked);
    }
}

#[test]
fn too_much_heat_chokes_where_rayleigh_says() {
    let m0 = 0.4;
    let tt0 = 300.0 * gas::psi(G, m0);
    let tt_star = tt0 / gas::rayleigh(G, m0).tt_ttstar;
    // Heat up to 1.2 Tt* over 1 m: sonic where Tt = Tt*.
    let x = grid(20, 1.0);
    let tt: Vec<f64> = x.iter().map(|x| tt0 + (1.2 * tt_star - tt0) * x).collect();
    let mut p = problem(m0, x, vec![0.1; 21]);
    p.tt_k = Some(tt);
    let sol = solve_duct(&p).unwrap();
    assert!(sol.choked);
    let x_choke = *sol.x_m.last().unwrap();
    let want = (tt_star - tt0) / (1.2 * tt_star - tt0);
    // Near M = 1, w = (M^2-1)^2 is linear in x: the last resolved state is within a hair of it.
    assert!((x_choke - want).abs() < 1e-3, "{x_choke} vs {want}");
    assert!(*sol.mach.last().unwrap() > 0.95);
    assert!(sol.mach.iter().all(|m| m.is_finite() && *m < 1.0));
}

#[test]
fn friction_follows_fanno_flow() {
    for m0 in [0.4, 2.5] {
        let branch = branch_of(m0);
        let (cf, dh) = (0.003, 0.1);
        let f0 = gas::fanno(G, m0);
        // Duct at 80 % of the choking length.
        let len = 0.8 * f0.four_cf_l_d * dh / (4.0 * cf);
        let x = grid(10, len);
        let mut p = problem(m0, x.clone(), vec![0.05; 11]);
        p.cf = cf;
        p.hydraulic_diameter_m = Some(vec![dh; 11]);
        let sol = solve_duct(&p).unwrap();
        for (i, &xi) in x.iter().enumerate() {
            let fld = f0.four_cf_l_d - 4.0 * cf * xi / dh;
            let want = gas::fanno_mach_from_friction(G, fld, branch).unwrap();
            assert!(
                common::relative_error(sol.mach[i], want) < 1e-7,
                "M {} vs {want}",
                sol.mach[i]
            );
            let p_want = 1.0e5 * gas::fanno(G, want).p_pstar / f0.p_pstar;
            assert!(common::relative_error(sol.p_pa[i], p_want) < 1e-7);
        }
    }
}

#[test]
fn bad_problems_are_errors() {
    let good = problem(2.0, vec![0.0, 1.0], vec![1.0, 1.0]);
    assert!(solve_duct(&good).is_ok());
    let mut p = good.clone();
    p.x_m = vec![0.0, 0.0];
    assert!(solve_duct(&p).is_err());
    let mut p = good.clone();
    p.area_m2 = vec![1.0, -1.0];
    assert!(solve_duct(&p).is_err());
    let mut p = good.clone();
    p.tt_k = Some(vec![100.0, 200.0]);
    assert!(
        solve_duct(&p).is_err(),
        "Tt_K[0] inconsistent with the inflow"
    );
    let mut p = good;
    p.inflow.mach = f64::NAN;
    assert!(solve_duct(&p).is_err());
}

/// Cooling a supersonic flow speeds it up and cools it further. While the static temperature
/// stays inside the march's range (200-6000 K) the march follows Rayleigh flow; once it would
/// leave it the duct is refused. Before, the march held the temperature at 200 K and answered a
/// wrong Mach number (4.77 for Rayleigh's 5.01 at 70 % of the inflow's Tt).
#[test]
fn cooling_follows_rayleigh_flow_until_the_temperature_leaves_the_range_then_is_refused() {
    let (m0, t0) = (2.0, 600.0);
    let tt0 = t0 * gas::psi(G, m0);
    let tt_star = tt0 / gas::rayleigh(G, m0).tt_ttstar;
    let cooled = |fraction: f64| {
        let x = grid(8, 1.0);
        let tt: Vec<f64> = x
            .iter()
            .map(|x| tt0 * (1.0 - (1.0 - fraction) * x))
            .collect();
        let mut p = problem(m0, x, vec![0.1; 9]);
        p.inflow.t_k = t0;
        p.tt_k = Some(tt);
        solve_duct(&p)
    };
    let sol = cooled(0.8).unwrap();
    let want =
        gas::rayleigh_mach_from_tt_ratio(G, 0.8 * tt0 / tt_star, Branch::Supersonic).unwrap();
    let last = *sol.mach.last().unwrap();
    assert!(
        common::relative_error(last, want) < 1e-7,
        "M {last} vs Rayleigh {want}"
    );
    assert!(sol.t_k.iter().all(|t| *t >= 200.0), "{:?}", sol.t_k);
    match cooled(0.7) {
        // Named at the station whose cooling takes the temperature out of the range; the
        // cause keeps its kind (a quantity out of the model's range).
        Err(aeroprop::Error::AtField { field, cause }) => {
            let reason = cause.to_string();
            assert!(
                matches!(*cause, aeroprop::Error::OutOfRange { .. }),
                "{cause:?}"
            );
            assert!(field.starts_with("Tt_K["), "{field}");
            assert!(reason.contains("static temperature"), "{reason}");
            assert!(reason.contains("[200, 6000]"), "{reason}");
        }
        other => panic!("expected the temperature refused, got {other:?}"),
    }
}

/// Friction so strong that the flow chokes within one Runge-Kutta step used to be reported as
/// `choked` at M = 2 (the march's failure taken for the sonic point); it is an error unless
/// the grid resolves it, and then the choking length is Fanno's.
#[test]
fn choking_the_grid_cannot_resolve_is_an_error_and_a_finer_grid_resolves_it() {
    let (cf, dh) = (0.1, 1e-6);
    let l_star = gas::fanno(G, 2.0).four_cf_l_d * dh / (4.0 * cf);
    let coarse = |x: Vec<f64>| {
        let n = x.len();
        let mut p = problem(2.0, x, vec![0.1; n]);
        p.cf = cf;
        p.hydraulic_diameter_m = Some(vec![dh; n]);
        solve_duct(&p)
    };
    match coarse(vec![0.0, 1.0]) {
        Err(aeroprop::Error::InvalidInput { field, reason }) => {
            assert_eq!(field, "x_m[1]");
            assert!(reason.contains("more stations"), "{reason}")
        }
        other => panic!("expected an error, got {other:?}"),
    }
    let sol = coarse(vec![0.0, 2e-6, 1.0]).unwrap();
    assert!(sol.choked);
    assert!(*sol.mach.last().unwrap() < 1.05);
    let x_choke = *sol.x_m.last().unwrap();
    assert!(
        (x_choke / l_star - 1.0).abs() < 1e-2,
        "{x_choke} vs Fanno {l_star}"
    );
}

/// Every combination of the ranges' edges (and sonic inflow): an error, or a solution whose
/// every number is finite, with p, pt > 0 and T inside the march's range.
#[test]
fn inputs_at_the_edges_of_their_ranges_answer_finite_numbers_or_an_error() {
    let (mut solved, mut refused) = (0, 0);
    for gamma in [1.01, 1.8] {
        for mach in [1e-3, 0.999, 1.0, 1.001, 20.0] {
            for (p_pa, t_k) in [(1e-6, 200.0), (1e9, 6000.0), (1e5, 300.0)] {
                for area in [[1e-6, 1e4], [1e4, 1e-6], [1.0, 1.0]] {
                    for (cf, dh) in [
                        (0.0, None),
                        (0.1, Some([1e-6, 1e3])),
                        (0.1, Some([1e3, 1e3])),
                    ] {
                        for x in [[-1e3, 1e3], [0.0, 1e-6]] {
                            let p = DuctProblem {
                                gamma,
                                inflow: Inflow { mach, p_pa, t_k },
                                x_m: x.to_vec(),
                                area_m2: area.to_vec(),
                                tt_k: None,
                                cf,
                                hydraulic_diameter_m: dh.map(|d| d.to_vec()),
                            };
                            let Ok(sol) = solve_duct(&p) else {
                                refused += 1;
                                continue;
                            };
                            solved += 1;
                            let all = [&sol.x_m, &sol.mach, &sol.p_pa, &sol.t_k, &sol.pt_pa];
                            assert!(all.iter().all(|c| c.iter().all(|v| v.is_finite())), "{p:?}");
                            assert!(sol.p_pa.iter().chain(&sol.pt_pa).all(|v| *v > 0.0), "{p:?}");
                            assert!(
                                sol.t_k.iter().all(|t| (199.9..=6000.1).contains(t)),
                                "{p:?}: {:?}",
                                sol.t_k
                            );
                        }
                    }
                }
            }
        }
    }
    println!("{solved} solved, {refused} refused");
    assert!(
        solved > 50 && refused > 50,
        "{solved} solved, {refused} refused"
    );
}

//! The quasi-1-D march (through the `duct` component solver) against the classical flows it
//! must reduce to, each computed by closed-form relations in gas.rs (themselves checked against
//! pygasflow in engine_gas.rs): isentropic area change, Rayleigh heat addition including
//! choking, and Fanno friction.

use aeroprop::engine::duct::{solve_duct, DuctProblem, Inflow};
use aeroprop::gas::{self, Branch};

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

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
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
            assert!(rel(m, want) < 1e-8, "M {m} vs {want}");
            // No losses: total pressure stays put.
            assert!(rel(sol.pt_pa[i], pt0) < 1e-8);
        }
        assert!(!sol.choked);
    }
}

/// Tt(x) rising linearly in a constant-area frictionless duct is Rayleigh flow: the exit Mach
/// follows from Tt/Tt* alone, and p/p* from it.
#[test]
fn heat_addition_follows_rayleigh_flow() {
    for m0 in [0.3, 3.0] {
        let branch = if m0 < 1.0 {
            Branch::Subsonic
        } else {
            Branch::Supersonic
        };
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
            worst = worst.max(rel(sol.mach[i], want));
            let p_want = 1.0e5 * gas::rayleigh(G, want).p_pstar / r0.p_pstar;
            worst = worst.max(rel(sol.p_pa[i], p_want));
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
        let branch = if m0 < 1.0 {
            Branch::Subsonic
        } else {
            Branch::Supersonic
        };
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
            assert!(rel(sol.mach[i], want) < 1e-7, "M {} vs {want}", sol.mach[i]);
            let p_want = 1.0e5 * gas::fanno(G, want).p_pstar / f0.p_pstar;
            assert!(rel(sol.p_pa[i], p_want) < 1e-7);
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

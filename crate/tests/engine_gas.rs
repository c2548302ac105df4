//! physics/gas.rs against reference values computed by pygasflow (tools/fixtures/make_gasdynamics.py).
//! The fixture is compiled in: this test needs no Python.

use aeroprop::physics::gas::{self, Branch};
use serde_json::Value;

const FIXTURE: &str = include_str!("../../tools/fixtures/gasdynamics.json");
/// pygasflow evaluates the same closed forms; the inverses are iterative on both sides.
const REL_TOL: f64 = 1e-9;

fn cases() -> Vec<Value> {
    let doc: Value = serde_json::from_str(FIXTURE).expect("fixture parses");
    doc["cases"].as_array().expect("cases").clone()
}

fn num(row: &Value, key: &str) -> f64 {
    row[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} in {row}"))
}

mod common;

/// Compares and returns the relative error, so each table can print its worst case.
fn check(what: &str, got: f64, want: f64, tol: f64) -> f64 {
    let err = common::relative_error(got, want);
    assert!(
        err <= tol,
        "{what}: got {got}, want {want} (rel err {err:.2e})"
    );
    err
}

/// p/p*, T/T*, pt/pt* and V/V*, the ratios to the sonic state Rayleigh and Fanno flow share,
/// against a fixture row.
fn check_star_ratios(r: &Value, [p, t, pt, v]: [f64; 4]) {
    check("p/p*", p, num(r, "p_pstar"), REL_TOL);
    check("T/T*", t, num(r, "t_tstar"), REL_TOL);
    check("pt/pt*", pt, num(r, "pt_ptstar"), REL_TOL);
    check("V/V*", v, num(r, "v_vstar"), REL_TOL);
}

/// An inverse's two solutions, `mach(branch)`, against a fixture row's `mach_sub` (to 1e-8)
/// and `mach_super` (to `supersonic_tol`); `ratio` names what was inverted.
fn check_both_branches(ratio: &str, r: &Value, supersonic_tol: f64, mach: impl Fn(Branch) -> f64) {
    let sub = mach(Branch::Subsonic);
    let sup = mach(Branch::Supersonic);
    check(
        &format!("subsonic M({ratio})"),
        sub,
        num(r, "mach_sub"),
        1e-8,
    );
    check(
        &format!("supersonic M({ratio})"),
        sup,
        num(r, "mach_super"),
        supersonic_tol,
    );
}

fn rows<'a>(case: &'a Value, table: &str) -> &'a Vec<Value> {
    case[table].as_array().expect(table)
}

/// `check_row(gamma, row)` for each row of `table` in every gamma's case.
fn each_row(table: &str, mut check_row: impl FnMut(f64, &Value)) {
    for case in cases() {
        let g = num(&case, "gamma");
        for r in rows(&case, table) {
            check_row(g, r);
        }
    }
}

#[test]
fn isentropic_ratios_match_pygasflow() {
    for case in cases() {
        let g = num(&case, "gamma");
        let mut worst: f64 = 0.0;
        for r in rows(&case, "isentropic") {
            let m = num(r, "mach");
            worst = worst.max(check("p/pt", gas::p_over_pt(g, m), num(r, "p_pt"), REL_TOL));
            worst = worst.max(check("T/Tt", gas::t_over_tt(g, m), num(r, "t_tt"), REL_TOL));
            worst = worst.max(check(
                "rho/rhot",
                gas::rho_over_rhot(g, m),
                num(r, "rho_rhot"),
                REL_TOL,
            ));
            worst = worst.max(check(
                "A/A*",
                gas::area_ratio(g, m),
                num(r, "a_astar"),
                REL_TOL,
            ));
        }
        println!("isentropic, gamma {g}: worst relative error {worst:.1e}");
    }
}

#[test]
fn area_mach_inverse_matches_on_both_branches() {
    each_row("area_inverse", |g, r| {
        let ar = num(r, "a_astar");
        check_both_branches("A/A*", r, 1e-8, |branch| {
            gas::mach_from_area_ratio(g, ar, branch).unwrap()
        });
    });
}

#[test]
fn normal_shock_matches_pygasflow() {
    each_row("normal_shock", |g, r| {
        let s = gas::normal_shock(g, num(r, "mach")).unwrap();
        check("M2", s.mach2, num(r, "mach2"), REL_TOL);
        check("p2/p1", s.p2_p1, num(r, "p2_p1"), REL_TOL);
        check("rho2/rho1", s.rho2_rho1, num(r, "rho2_rho1"), REL_TOL);
        check("T2/T1", s.t2_t1, num(r, "t2_t1"), REL_TOL);
        check("pt2/pt1", s.pt2_pt1, num(r, "pt2_pt1"), REL_TOL);
    });
}

#[test]
fn oblique_shock_weak_branch_matches_pygasflow() {
    each_row("oblique_shock", |g, r| {
        let theta = num(r, "theta_deg").to_radians();
        let s = gas::oblique_shock(g, num(r, "mach"), theta).unwrap();
        // pygasflow solves the wave angle iteratively too: compare to 1e-7.
        check("beta", s.beta_rad.to_degrees(), num(r, "beta_deg"), 1e-7);
        check("M2", s.mach2, num(r, "mach2"), 1e-7);
        check("p2/p1", s.p2_p1, num(r, "p2_p1"), 1e-7);
        check("pt2/pt1", s.pt2_pt1, num(r, "pt2_pt1"), 1e-7);
    });
}

#[test]
fn rayleigh_flow_matches_pygasflow_including_choking() {
    for case in cases() {
        let g = num(&case, "gamma");
        for r in rows(&case, "rayleigh") {
            let s = gas::rayleigh(g, num(r, "mach"));
            check_star_ratios(r, [s.p_pstar, s.t_tstar, s.pt_ptstar, s.v_vstar]);
            check("Tt/Tt*", s.tt_ttstar, num(r, "tt_ttstar"), REL_TOL);
        }
        // Choking: Tt/Tt* = 1 only at M = 1, and both branches meet there.
        let sonic = gas::rayleigh(g, 1.0);
        check("Tt/Tt* at M = 1", sonic.tt_ttstar, 1.0, 1e-15);
        for r in rows(&case, "rayleigh_inverse") {
            let tt = num(r, "tt_ttstar");
            let sub = gas::rayleigh_mach_from_tt_ratio(g, tt, Branch::Subsonic).unwrap();
            check("subsonic M(Tt/Tt*)", sub, num(r, "mach_sub"), 1e-8);
            let sup = gas::rayleigh_mach_from_tt_ratio(g, tt, Branch::Supersonic);
            match r["mach_super"].as_f64() {
                Some(want) => {
                    check("supersonic M(Tt/Tt*)", sup.unwrap(), want, 1e-7);
                }
                None => assert!(sup.is_err(), "Tt/Tt* {tt} has no supersonic solution"),
            }
        }
    }
}

#[test]
fn fanno_flow_matches_pygasflow() {
    each_row("fanno", |g, r| {
        let s = gas::fanno(g, num(r, "mach"));
        check_star_ratios(r, [s.p_pstar, s.t_tstar, s.pt_ptstar, s.v_vstar]);
        // 4 cf L*/D vanishes at M = 1: compare absolutely near there.
        let want = num(r, "four_cf_l_d");
        assert!(
            (s.four_cf_l_d - want).abs() < 1e-9 * (1.0 + want),
            "4cfL*/D"
        );
    });
    each_row("fanno_inverse", |g, r| {
        let f = num(r, "four_cf_l_d");
        check_both_branches("4cfL*/D", r, 1e-7, |branch| {
            gas::fanno_mach_from_friction(g, f, branch).unwrap()
        });
    });
}

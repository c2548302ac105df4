//! Loop margins against python-control's `stability_margins` on the same matrices
//! (tools/fixtures/make_margins.py, tools/fixtures/margins.json): textbook loops, random loops
//! of order 3 to 6, and the aircraft's flown loops at the four presets' operating points with
//! both design models' gains. Every margin, crossover frequency and every crossover found must
//! agree to 1e-6 relative (python-control's polynomial roots against the state-space bisection
//! here: two independent methods); a margin that one reports as absent the other must too.
#![cfg(not(target_arch = "wasm32"))]

use aeroprop::control::margins::{BrokenLoop, LoopMargins};
use serde::Deserialize;

#[derive(Deserialize)]
struct Fixture {
    cases: Vec<Case>,
}

#[derive(Deserialize)]
#[allow(non_snake_case)]
struct Case {
    name: String,
    A: Vec<Vec<f64>>,
    B: Vec<Vec<f64>>,
    K: Vec<Vec<f64>>,
    python_control: Expected,
}

#[derive(Deserialize, Debug)]
struct Expected {
    gain_margin_db: Option<f64>,
    phase_margin_deg: Option<f64>,
    gain_crossover_rad_s: Option<f64>,
    phase_crossover_rad_s: Option<f64>,
    delay_margin_s: Option<f64>,
    gain_crossovers_rad_s: Vec<f64>,
    phase_crossovers_rad_s: Vec<f64>,
    stable: bool,
}

mod common;
use common::matrix;

/// Relative agreement, absolute (TOLERANCE times FLOOR) near zero (a crossover at w = 0).
const TOLERANCE: f64 = 1e-6;
const FLOOR: f64 = 1e-3;

fn same(what: &str, got: Option<f64>, want: Option<f64>, problems: &mut Vec<String>) {
    let ok = match (got, want) {
        (Some(g), Some(w)) => common::close(g, w, TOLERANCE, FLOOR),
        (None, None) => true,
        _ => false,
    };
    if !ok {
        problems.push(format!("{what}: {got:?} vs python-control {want:?}"));
    }
}

fn compare(m: &LoopMargins, e: &Expected) -> Vec<String> {
    let mut problems = Vec::new();
    same(
        "gain margin dB",
        m.gain_margin_db,
        e.gain_margin_db,
        &mut problems,
    );
    same(
        "phase margin",
        m.phase_margin_deg,
        e.phase_margin_deg,
        &mut problems,
    );
    same(
        "gain crossover",
        m.gain_crossover_rad_s,
        e.gain_crossover_rad_s,
        &mut problems,
    );
    same(
        "phase crossover",
        m.phase_crossover_rad_s,
        e.phase_crossover_rad_s,
        &mut problems,
    );
    same(
        "delay margin",
        m.delay_margin_s,
        e.delay_margin_s,
        &mut problems,
    );
    for (what, got, want) in [
        (
            "gain crossovers",
            &m.gain_crossovers_rad_s,
            &e.gain_crossovers_rad_s,
        ),
        (
            "phase crossovers",
            &m.phase_crossovers_rad_s,
            &e.phase_crossovers_rad_s,
        ),
    ] {
        if got.len() != want.len()
            || got
                .iter()
                .zip(want)
                .any(|(&g, &w)| !common::close(g, w, TOLERANCE, FLOOR))
        {
            problems.push(format!("{what}: {got:?} vs python-control {want:?}"));
        }
    }
    if m.stable != e.stable {
        problems.push(format!("stable: {} vs {}", m.stable, e.stable));
    }
    problems
}

#[test]
fn margins_agree_with_python_control() {
    let fixture: Fixture =
        serde_json::from_str(include_str!("../../tools/fixtures/margins.json")).unwrap();
    assert!(fixture.cases.len() >= 29);
    let mut failures = Vec::new();
    for case in &fixture.cases {
        let l = BrokenLoop::new(matrix(&case.A), matrix(&case.B), matrix(&case.K), "loop").unwrap();
        let m = l.margins().unwrap();
        let problems = compare(&m, &case.python_control);
        println!(
            "{:<55} GM {:>10} dB  PM {:>10} deg  DM {:>9} s  {}",
            case.name,
            shown(m.gain_margin_db),
            shown(m.phase_margin_deg),
            shown(m.delay_margin_s),
            if problems.is_empty() { "ok" } else { "DIFFERS" }
        );
        if !problems.is_empty() {
            failures.push(format!("{}: {}", case.name, problems.join("; ")));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn shown(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{v:.4}"))
}

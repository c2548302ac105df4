//! The engine's match is a numerical solution of the model, not of its grid: the unstart
//! boundary at the default combustor grid is the grid-converged one, no evaluation fails on
//! fine sweeps through the regime switches, and the isolator-exit state is continuous through
//! the choking switch and past the unstart boundary (issue 21, items 2 to 5). Each test
//! measures at the hard point itself: bisected to the boundary, or swept in steps of 2e-5 in
//! phi1 where the answer changes fastest, and no sample is dropped.

use aeroprop::engine::{FlightCondition, Fuel, Mode, PreparedScramjet, Scramjet, ScramjetParams};
use aeroprop::physics::atmosphere::Atmosphere;

mod common;

fn flight(mach: f64, altitude_m: f64, alpha_deg: f64) -> FlightCondition {
    FlightCondition::new(Atmosphere::Us76, mach, altitude_m, alpha_deg.to_radians()).unwrap()
}

fn fuel(phi1: f64) -> Fuel {
    Fuel { phi1, phi2: 0.0 }
}

fn engine(cells: usize) -> Scramjet {
    Scramjet::new(ScramjetParams {
        combustor_cells: cells,
        ..ScramjetParams::default()
    })
    .unwrap()
}

/// Altitudes near the constant-q corridor.
fn altitude(mach: f64) -> f64 {
    match (2.0 * mach).round() as i64 {
        8 => 18_000.0,
        9 => 20_000.0,
        10 => 22_000.0,
        11 => 23_000.0,
        12 => 24_000.0,
        _ => 25_000.0,
    }
}

/// Where `past` turns true between lo (false) and hi (true), by bisection to `tol`; every
/// evaluation on the way must succeed.
fn bisect(mut past: impl FnMut(f64) -> bool, lo: f64, hi: f64, tol: f64) -> f64 {
    assert!(!past(lo) && past(hi), "no bracket on [{lo}, {hi}]");
    let (mut lo, mut hi) = (lo, hi);
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if past(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    lo
}

fn unstarted(prepared: &PreparedScramjet, f: &FlightCondition, phi1: f64) -> bool {
    let r = prepared
        .evaluate(f, fuel(phi1), false)
        .unwrap_or_else(|e| panic!("phi1 {phi1}: {e}"));
    r.propulsion.mode == Mode::Unstarted
}

/// Mach 5 / 22 km, phi1 0.45: the unstart alpha at the default 30 cells against 120. Before
/// the reattachment was refined on the march's partial steps it was 7.785 deg at 30 cells and
/// 7.601 at 24 against 7.8728 at 36 to 120 (the root jumped between cells as the
/// reattachment passed the injector's node); now 7.8723 against 7.8728.
#[test]
fn the_unstart_alpha_does_not_depend_on_the_grid() {
    let mut boundary = Vec::new();
    for cells in [30, 120] {
        let e = engine(cells);
        let prepared = e.prepare().unwrap();
        let alpha = bisect(
            |a| unstarted(&prepared, &flight(5.0, 22_000.0, a), 0.45),
            7.0,
            8.5,
            1e-4,
        );
        println!("{cells} cells: unstart at alpha {alpha:.4} deg");
        boundary.push(alpha);
    }
    assert!((boundary[0] - boundary[1]).abs() <= 0.01, "{boundary:?}");
}

/// The unstart phi1 where the pressure limit governs (Mach 4, alpha 2; Mach 4.5, alpha 4)
/// and where the length does (Mach 5, alpha 2.44): at 30 cells within 1e-4 of 120 cells.
#[test]
fn the_unstart_phi1_does_not_depend_on_the_grid() {
    for (mach, alpha, lo, hi) in [
        (4.0, 2.0, 0.2, 0.3),
        (4.5, 4.0, 0.3, 0.4),
        (5.0, 2.44, 0.5, 0.6),
    ] {
        let f = flight(mach, altitude(mach), alpha);
        let at = |cells| {
            let e = engine(cells);
            let prepared = e.prepare().unwrap();
            bisect(|phi| unstarted(&prepared, &f, phi), lo, hi, 1e-6)
        };
        let (coarse, fine) = (at(30), at(120));
        println!(
            "Mach {mach}, alpha {alpha}: unstart at phi1 {coarse:.6} (30 cells), {fine:.6} (120)"
        );
        assert!((coarse - fine).abs() <= 1e-4, "Mach {mach}, alpha {alpha}");
    }
}

/// Whether the attached flow passes the combustor (no separated core, no shock).
fn attached(prepared: &PreparedScramjet, f: &FlightCondition, phi1: f64) -> bool {
    let r = prepared
        .evaluate(f, fuel(phi1), false)
        .unwrap_or_else(|e| panic!("phi1 {phi1}: {e}"));
    r.propulsion.mode == Mode::Scram
        && r.duct.stations.reattachment_m.is_none()
        && r.duct.stations.combustor_shocks_m.is_empty()
}

/// Fine sweeps (2e-5 in phi1) through the choking switch (attached to shock in the combustor
/// or separated core) and the unstart switch at Mach 4.5 to 6.5, alpha 0, 2, 4: every
/// evaluation succeeds. Before, 1 to 3 points failed near the choking switch at most of these
/// conditions ("normal shock in the combustor did not converge"). The four bands found on
/// wider sweeps (+-0.003 around each switch, 5e4 points) are swept too.
#[test]
fn no_evaluation_fails_through_the_regime_switches() {
    let prepared = common::default_engine();
    let mut evaluated = 0;
    let mut sweep = |f: &FlightCondition, centre: f64, half: f64| {
        let n = (2.0 * half / 2e-5).round() as usize;
        for i in 0..=n {
            let phi1 = centre - half + 2e-5 * i as f64;
            if let Err(err) = prepared.evaluate(f, fuel(phi1), false) {
                panic!("Mach {}, phi1 {phi1:.5}: {err}", f.mach);
            }
            evaluated += 1;
        }
    };
    for mach in [4.5, 5.0, 5.5, 6.0, 6.5] {
        for alpha in [0.0, 2.0, 4.0] {
            let f = flight(mach, altitude(mach), alpha);
            let choking = bisect(|phi| !attached(&prepared, &f, phi), 0.05, 1.0, 1e-6);
            sweep(&f, choking, 1.5e-3);
            if unstarted(&prepared, &f, 1.3) {
                let unstart = bisect(|phi| unstarted(&prepared, &f, phi), choking, 1.3, 1e-6);
                sweep(&f, unstart, 5e-4);
            }
        }
    }
    for (mach, alpha, phi1) in [
        (6.0, 2.0, 0.59199),
        (5.5, 2.0, 0.45138),
        (6.0, 3.0, 0.57852),
        (6.5, 4.0, 0.69008),
    ] {
        sweep(&flight(mach, altitude(mach), alpha), phi1, 1e-4);
    }
    println!("{evaluated} evaluations");
}

/// The isolator-exit state at one phi1: p3, M3 and the core's area fraction there.
fn exit_state(
    prepared: &PreparedScramjet,
    f: &FlightCondition,
    phi1: f64,
) -> (f64, f64, f64, Mode) {
    let r = prepared
        .evaluate(f, fuel(phi1), false)
        .unwrap_or_else(|e| panic!("phi1 {phi1}: {e}"));
    let c = &r.duct.combustor;
    (c.p3_pa, c.m3, c.core_area_fraction3, r.propulsion.mode)
}

/// Mach 5, alpha 2.44 deg, through the choking switch in steps of 1e-4 and 2e-5: p3 steps
/// by at most 1 % per 1e-4 of phi1, M3 and the core's area fraction at most 0.01 (before:
/// p3/p2 1.050 -> 1.112, M3 2.059 -> 2.023, core fraction 1.000 -> 0.969 between 0.3314 and
/// 0.3315, a spurious reattachment). The modes: attached scram, then a weak shock in the
/// combustor (ram: 0.33104-0.33246 at 30 cells, 0.33088-0.33232 at 120, a band of the model,
/// not of its grid, where the attached flow chokes and no separated core yet has a back
/// pressure above the attached flow's), then the separated core (scram, then ram), then
/// unstart, each entered once.
#[test]
fn the_isolator_exit_state_is_continuous_through_the_choking_switch() {
    let prepared = common::default_engine();
    let f = flight(5.0, 22_000.0, 2.44);
    for step in [1e-4_f64, 2e-5] {
        let n = (0.004 / step).round() as usize;
        let mut previous = exit_state(&prepared, &f, 0.3295);
        for i in 1..=n {
            let phi1 = 0.3295 + step * i as f64;
            let here = exit_state(&prepared, &f, phi1);
            let dp = (here.0 - previous.0).abs() / previous.0 * (1e-4 / step);
            assert!(dp <= 0.01, "phi1 {phi1:.5}: p3 step {dp:.3e} per 1e-4");
            assert!((here.1 - previous.1).abs() <= 0.01, "phi1 {phi1:.5}: M3");
            assert!((here.2 - previous.2).abs() <= 0.01, "phi1 {phi1:.5}: core");
            previous = here;
        }
    }
    let mut sequence: Vec<&str> = Vec::new();
    let mut record = |phi1: f64| {
        let r = prepared.evaluate(&f, fuel(phi1), false).unwrap();
        let s = &r.duct.stations;
        let label = match (
            r.propulsion.mode,
            s.reattachment_m,
            s.combustor_shocks_m.len(),
        ) {
            (Mode::Unstarted, _, _) => "unstarted",
            (Mode::Scram, None, 0) => "attached scram",
            (Mode::Ram, None, 1) => "combustor shock",
            (Mode::Scram, Some(_), 0) => "separated scram",
            (Mode::Ram, Some(_), 0) => "separated ram",
            _ => "other",
        };
        if sequence.last() != Some(&label) {
            sequence.push(label);
        }
    };
    for i in 0..=300 {
        record(0.30 + 1e-4 * i as f64);
    }
    for i in 0..=300 {
        record(0.33 + 1e-3 * i as f64);
    }
    assert_eq!(
        sequence,
        [
            "attached scram",
            "combustor shock",
            "separated scram",
            "separated ram",
            "unstarted"
        ]
    );
}

/// Past the unstart boundary the started solution is continued (trim and the restart rule
/// read it): at Mach 5, alpha 2.44 deg, p3 steps by at most 1 % per 1e-4 of phi1 from the last
/// started point to phi1 0.65, unstarted points included. Before, the continuation jumped
/// where the separated core's reattachment reached the injector (0.5840 -> 0.5845: p3/p2
/// 5.222 -> 5.140); it now starts from that point.
#[test]
fn the_continuation_past_the_unstart_boundary_is_continuous() {
    let prepared = common::default_engine();
    let f = flight(5.0, 22_000.0, 2.44);
    let check = |lo: f64, hi: f64, step: f64| {
        let n = ((hi - lo) / step).round() as usize;
        let mut previous = exit_state(&prepared, &f, lo);
        let mut unstarted = 0;
        for i in 1..=n {
            let phi1 = lo + step * i as f64;
            let here = exit_state(&prepared, &f, phi1);
            let dp = (here.0 - previous.0).abs() / previous.0 * (1e-4 / step);
            assert!(dp <= 0.01, "phi1 {phi1:.5}: p3 step {dp:.3e} per 1e-4");
            unstarted += usize::from(here.3 == Mode::Unstarted);
            previous = here;
        }
        unstarted
    };
    let unstarted = check(0.55, 0.65, 1e-4);
    assert!(
        unstarted > 800,
        "the sweep crosses the boundary ({unstarted})"
    );
    check(0.583, 0.586, 2e-5);
}

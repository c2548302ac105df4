//! The ascent presets (docs/protection.md, "The ascent presets"): from Mach 4.5 towards 6.5
//! at the acceleration cases' dynamic pressure, gains and fuel scheduled in Mach. The fuel
//! schedule crosses the level trim's unstart boundary between Mach 5 and 5.25 (checked here
//! against trims on the corridor, an evaluation independent of the run); the unprotected
//! engine unstarts there in both models, the protected one stays started at its margin limit.
//! Each number the docs page prints about them is asserted to its precision.
#![cfg(not(target_arch = "wasm32"))]

use aeroprop::api::{self, OperatingPointQuery};
use aeroprop::engine::Mode;
use aeroprop::physics::atmosphere::Atmosphere;
use aeroprop::sim::presets::{self, ASCENT_PHI1, ASCENT_SCHEDULE_MACH};
use aeroprop::sim::protection::EngineProtection;
use aeroprop::sim::{Model, Run, Simulation};

#[path = "common/bisection.rs"]
mod bisection;
use bisection::{bisect, midpoint, Stop};
#[path = "common/doc_tables.rs"]
mod doc_tables;
use doc_tables::{assert_shown, table};

const PROTECTION: &str = include_str!("../../docs/protection.md");

fn runs(name: &str) -> [Run; 2] {
    let scenario = presets::preset(name).expect("a preset");
    let sim = Simulation::new(&scenario).expect("the ascent trims and its schedule designs");
    [sim.run(Model::Coupled), sim.run(Model::Uncoupled)]
}

/// The first sample at which the inlet is unstarted.
fn first_unstart(run: &Run) -> Option<usize> {
    run.columns.mode.iter().position(|&m| m == Mode::Unstarted)
}

/// The finite values of a column (the extremes below pass over the others).
fn finite(column: &[f64]) -> impl Iterator<Item = f64> + '_ {
    column.iter().copied().filter(|x| x.is_finite())
}

fn largest(column: &[f64]) -> f64 {
    finite(column).fold(f64::MIN, f64::max)
}

fn smallest(column: &[f64]) -> f64 {
    finite(column).fold(f64::MAX, f64::min)
}

/// The columns a docs/protection.md row shares for every ascent (from the fifth): the largest
/// Mach, the smallest margin, the largest Tt4, and the time and Mach at the run's end.
fn assert_extremes_and_end_shown(row: &[String], run: &Run, what: &str) {
    let c = &run.columns;
    assert_shown(&row[4], largest(&c.mach), what);
    assert_shown(&row[5], smallest(&c.margin), what);
    assert_shown(&row[6], largest(&c.tt4_k), what);
    let end = c.t_s.len() - 1;
    assert_shown(&row[7], c.t_s[end], what);
    assert_shown(&row[8], c.mach[end], what);
}

/// The altitude at which `mach` has the dynamic pressure of Mach 5 at 22 km (US 1976).
fn corridor_altitude(mach: f64) -> f64 {
    let q = |m: f64, h: f64| {
        let air = Atmosphere::Us76.at(h).unwrap();
        0.5 * air.density_kg_m3 * (m * air.speed_of_sound_m_s).powi(2)
    };
    let target = q(5.0, 22_000.0);
    midpoint(bisect(15_000.0, 32_000.0, Stop::Steps(50), |h| {
        q(mach, h) > target
    }))
}

/// The largest phi1 at which the level fixed-fuel trim at `mach` on the corridor stays
/// started, bisected to 1e-4.
fn trim_unstart_phi1(mach: f64) -> f64 {
    let altitude_m = corridor_altitude(mach);
    let started = |phi1: f64| match api::trim_report(&OperatingPointQuery {
        mach: Some(mach),
        altitude_m,
        phi1: Some(phi1),
        ..Default::default()
    }) {
        Ok(_) => true,
        Err(e) if e.is_unstarted_at_operating_point() => false,
        Err(e) => panic!("Mach {mach}, phi1 {phi1}: {e}"),
    };
    let (lo, hi) = (0.2, 1.2);
    assert!(started(lo) && !started(hi));
    bisect(lo, hi, Stop::Width(1e-4), started).0
}

/// The schedule's demand passes the level trim's unstart boundary between its points at
/// Mach 5 and 5.25, and nowhere at a design Mach (the gains are designed on started trims).
#[test]
fn the_ascents_fuel_schedule_crosses_the_unstart_boundary_between_mach_5_and_5_25() {
    let at = |m: f64| {
        let i = ASCENT_SCHEDULE_MACH.iter().position(|&x| x == m).unwrap();
        ASCENT_PHI1[i]
    };
    let (b5, b525) = (trim_unstart_phi1(5.0), trim_unstart_phi1(5.25));
    assert!(at(5.0) < b5, "below at Mach 5: {} vs {b5}", at(5.0));
    assert!(
        at(5.25) > b525,
        "above at Mach 5.25: {} vs {b525}",
        at(5.25)
    );
    for mach in [4.5, 5.5, 6.0, 6.5] {
        let boundary = trim_unstart_phi1(mach);
        assert!(
            at(mach) < 0.95 * boundary,
            "Mach {mach}: {} vs {boundary}",
            at(mach)
        );
    }
}

/// Unprotected: both models unstart where the schedule passes the boundary, then the coupled
/// vehicle, slowing with its inlet unstarted, leaves the inlet table; each number as
/// docs/protection.md prints it.
#[test]
fn the_unprotected_ascent_unstarts_where_the_demand_passes_the_boundary() {
    let doc = table(PROTECTION, &["preset", "model"]);
    for run in runs("ascent") {
        let c = &run.columns;
        let model = format!("{:?}", run.model).to_lowercase();
        let row = doc.row(&["ascent", &model]);
        let i = first_unstart(&run).expect("the inlet unstarts");
        let what = format!("ascent, {model}");
        assert!(
            (5.0..5.25).contains(&c.mach[i]),
            "{what}: Mach {}",
            c.mach[i]
        );
        assert_shown(&row[2], c.t_s[i], &what);
        assert_shown(&row[3], c.mach[i], &what);
        assert_extremes_and_end_shown(row, &run, &what);
        match run.model {
            Model::Coupled => assert!(
                run.stopped
                    .as_deref()
                    .is_some_and(|s| s.contains("outside the inlet table")),
                "{what}: {:?}",
                run.stopped
            ),
            Model::Uncoupled => assert_eq!(run.stopped, None, "{what}"),
        }
    }
}

/// Protected: the inlet stays started in both models with the margin at its minimum less
/// 0.005 and Tt4 within 1 K of its limit; the temperature limit then holds the vehicle well
/// below Mach 6.5 in the 400 s.
#[test]
fn the_protected_ascent_stays_started_and_is_held_by_the_temperature_limit() {
    let doc = table(PROTECTION, &["preset", "model"]);
    let limits = EngineProtection::default();
    for run in runs("ascent-protected") {
        let c = &run.columns;
        let model = format!("{:?}", run.model).to_lowercase();
        let what = format!("ascent-protected, {model}");
        let row = doc.row(&["ascent-protected", &model]);
        assert_eq!(first_unstart(&run), None, "{what}");
        assert_eq!(row[2], "none", "{what}");
        assert_eq!(run.stopped, None, "{what}");
        assert!(smallest(&c.margin) >= limits.margin_min - 0.005, "{what}");
        assert!(largest(&c.tt4_k) <= limits.tt4_max_k + 1.0, "{what}");
        assert_extremes_and_end_shown(row, &run, &what);
        assert!(c.mach[c.t_s.len() - 1] < 6.5, "{what}");
    }
}

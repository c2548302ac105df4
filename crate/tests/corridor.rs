//! The flight corridor against the commands it is made of: its cells against `aeroprop trim`
//! at the same points, its boundaries against direct trims on both sides, its largest
//! acceleration against fixed-fuel trims at and just past its phi1; its queries' refusals
//! and its independence of the number of threads.

use aeroprop::api::{
    self, corridor, CorridorQuery, CorridorReport, ErrorKind, OperatingPointQuery, TrimReport,
};
use aeroprop::physics::atmosphere::Atmosphere;
use aeroprop::vehicle::corridor::{BoundaryAlong, CorridorCell, CorridorPoint, Reason};

/// A corridor small enough for a debug build, with trimmable, unstarted, out-of-table and
/// thrust-limited cells: Mach 4, 5, 6, 7 by 30, 50, 70 kPa.
fn small() -> CorridorQuery {
    CorridorQuery {
        mach: Some((4.0, 7.0, 4)),
        q_pa: Some((30_000.0, 70_000.0, 3)),
        ..CorridorQuery::default()
    }
}

fn run(query: &CorridorQuery) -> CorridorReport {
    corridor(query, Some(2)).expect("the corridor")
}

fn cells(report: &CorridorReport) -> impl Iterator<Item = &CorridorCell> {
    report.corridor.cells.iter().flatten()
}

/// `aeroprop trim` at a point, fixed-fuel at `phi1` when given.
fn trim_at(mach: f64, altitude_m: f64, phi1: Option<f64>) -> Result<TrimReport, api::Error> {
    api::trim_report(&OperatingPointQuery {
        mach: Some(mach),
        altitude_m,
        phi1,
        ..OperatingPointQuery::default()
    })
}

/// Trimmable as the corridor counts it, from `aeroprop trim`: a trim, inside the inlet table.
/// At the table's Mach 4 and 7 the trim's Mach (V/a of V = M a) may land an ulp outside it and
/// `trim` warns; the corridor reads the Mach asked for.
fn trim_trims(report: &Result<TrimReport, api::Error>) -> bool {
    report
        .as_ref()
        .is_ok_and(|r| r.warnings.is_empty() || at_table_edge(r.point.mach))
}

fn at_table_edge(mach: f64) -> bool {
    [4.0, 7.0]
        .iter()
        .any(|edge| (mach - edge).abs() < 1e-12 * edge)
}

/// The trim's own tolerance on its unknowns, with room: the same solve gives the same bits.
const TRIM_TOLERANCE: f64 = 1e-9;

fn assert_same_trim(cell: &CorridorCell, t: &TrimReport) {
    let pairs = [
        (cell.phi1, t.point.phi1, "phi1"),
        (cell.alpha_deg, t.point.alpha_deg, "alpha_deg"),
        (cell.delta_e_deg, t.point.delta_e_deg, "delta_e_deg"),
        (cell.vdot_m_s2, t.point.vdot_m_s2, "vdot_m_s2"),
        (cell.margin, t.point.margin.unwrap(), "margin"),
    ];
    for (got, want, name) in pairs {
        let got = got.unwrap_or_else(|| panic!("{name} of {cell:?}"));
        assert!(
            (got - want).abs() < TRIM_TOLERANCE,
            "{name}: {got} vs {want}"
        );
    }
    assert_eq!(cell.mode, Some(t.point.mode));
}

#[test]
fn the_cells_agree_with_aeroprop_trim_at_the_same_points() {
    let report = run(&small());
    let mut seen = std::collections::BTreeSet::new();
    for cell in cells(&report) {
        let t = trim_at(cell.mach, cell.altitude_m, None);
        assert_eq!(cell.trimmable, trim_trims(&t), "{cell:?} vs {t:?}");
        // `trim` refuses an elevator beyond its stop first, then an unstarted engine, and only
        // warns outside the inlet table.
        let has = |r: Reason| cell.reasons.contains(&r);
        match &t {
            Ok(t) if cell.trimmable || cell.reasons == [Reason::AlphaOutsideInletTable] => {
                assert_same_trim(cell, t)
            }
            Err(e) if has(Reason::ElevatorLimit) => assert_eq!(e.kind(), ErrorKind::Infeasible),
            Err(e) if has(Reason::Unstarted) => assert!(e.is_unstarted_at_operating_point()),
            Err(e) if has(Reason::InsufficientThrust) || has(Reason::NoTrim) => {
                assert!(!e.is_unstarted_at_operating_point(), "{e}")
            }
            other => panic!("{cell:?}: {other:?}"),
        }
        seen.insert(format!("{:?}", cell.reason));
    }
    // The small corridor holds the kinds of cell the default one does.
    for kind in [
        "None",
        "Some(Unstarted)",
        "Some(AlphaOutsideInletTable)",
        "Some(InsufficientThrust)",
    ] {
        assert!(seen.contains(kind), "{kind} in {seen:?}");
    }
}

#[test]
fn a_fixed_fuel_corridor_agrees_with_fixed_fuel_trims() {
    let query = CorridorQuery {
        phi1: Some(0.4),
        ..small()
    };
    let report = run(&query);
    assert_eq!(report.law, "fixed-fuel");
    for cell in cells(&report) {
        let t = trim_at(cell.mach, cell.altitude_m, Some(0.4));
        assert_eq!(cell.trimmable, trim_trims(&t), "{cell:?} vs {t:?}");
        if let Ok(t) = &t {
            assert_same_trim(cell, t);
        }
    }
}

#[test]
fn an_accelerating_corridor_trims_at_its_acceleration() {
    let query = CorridorQuery {
        accel_m_s2: Some(1.0),
        mach: Some((5.0, 6.0, 2)),
        q_pa: Some((60_000.0, 70_000.0, 2)),
        ..CorridorQuery::default()
    };
    let report = run(&query);
    assert_eq!(report.law, "acceleration");
    for cell in cells(&report).filter(|c| c.trimmable) {
        assert!((cell.vdot_m_s2.unwrap() - 1.0).abs() < 1e-6, "{cell:?}");
        // The fixed-fuel trim at its phi1 is the same point.
        let t = trim_at(cell.mach, cell.altitude_m, cell.phi1).unwrap();
        assert_same_trim(cell, &t);
    }
    assert!(report.trimmable_cells > 0);
}

/// The bracket's ends as trim points: the corridor's point at the bisected coordinate.
fn ends(b: &aeroprop::vehicle::corridor::CorridorBoundary) -> [(f64, f64); 2] {
    let air = Atmosphere::Us76.into();
    [b.trimmable_at, b.untrimmable_at].map(|x| {
        let p = match b.along {
            BoundaryAlong::Mach => CorridorPoint::at_dynamic_pressure(&air, x, b.q_pa),
            BoundaryAlong::QPa => CorridorPoint::at_dynamic_pressure(&air, b.mach, x),
            BoundaryAlong::AltitudeM => CorridorPoint::at_altitude(&air, b.mach, x),
        }
        .unwrap();
        (p.mach, p.altitude_m)
    })
}

#[test]
fn each_boundary_agrees_with_direct_trims_on_both_sides() {
    let report = run(&small());
    assert!(!report.corridor.boundaries.is_empty());
    for b in &report.corridor.boundaries {
        let [(m0, h0), (m1, h1)] = ends(b);
        assert!(trim_trims(&trim_at(m0, h0, None)), "trimmable end of {b:?}");
        let beyond = trim_at(m1, h1, None);
        assert!(!trim_trims(&beyond), "untrimmable end of {b:?}");
        if b.reason == Reason::Unstarted {
            assert!(beyond.unwrap_err().is_unstarted_at_operating_point());
        }
        // As sharp as the bisection's tolerance.
        let width = (b.trimmable_at - b.untrimmable_at).abs();
        let tolerance = match b.along {
            BoundaryAlong::Mach => 1e-4,
            BoundaryAlong::QPa => 1e-4 * b.q_pa,
            BoundaryAlong::AltitudeM => 0.5,
        };
        assert!(width <= tolerance, "{b:?}");
    }
}

#[test]
fn the_boundaries_lie_between_the_cells_they_join() {
    let report = run(&small());
    let grid = &report.corridor.cells;
    for b in &report.corridor.boundaries {
        let (from, to) = (&grid[b.from[0]][b.from[1]], &grid[b.to[0]][b.to[1]]);
        assert_ne!(from.trimmable, to.trimmable, "{b:?}");
        let (lo, hi) = match b.along {
            BoundaryAlong::Mach => (from.mach, to.mach),
            _ => (from.q_pa, to.q_pa),
        };
        for x in [b.trimmable_at, b.untrimmable_at] {
            assert!((lo..=hi).contains(&x), "{x} outside {lo}..{hi}: {b:?}");
        }
    }
}

#[test]
fn the_largest_acceleration_is_at_the_margin_limit() {
    let report = run(&small());
    let m = report.margin_min;
    let mut at_the_margin = 0;
    for cell in cells(&report) {
        let (Some(accel), Some(phi1)) = (cell.max_accel_m_s2, cell.max_accel_phi1) else {
            continue;
        };
        let at = trim_at(cell.mach, cell.altitude_m, Some(phi1));
        assert!(trim_trims(&at), "{cell:?}");
        let at = at.unwrap();
        assert!(at.point.margin.unwrap() >= m, "{cell:?}");
        assert!(
            (at.point.vdot_m_s2 - accel).abs() < TRIM_TOLERANCE,
            "{cell:?}"
        );
        // A slightly richer phi1 (twice the bisection's tolerance) breaks what bounds it.
        let richer = trim_at(cell.mach, cell.altitude_m, Some(phi1 + 2e-4));
        match cell.max_accel_bound {
            Some(Reason::Margin) => {
                at_the_margin += 1;
                assert!(richer.unwrap().point.margin.unwrap() < m, "{cell:?}");
            }
            Some(Reason::Unstarted) => {
                assert!(richer.unwrap_err().is_unstarted_at_operating_point())
            }
            Some(Reason::FuelCap) => assert_eq!(phi1, report.phi1_max),
            other => panic!("{cell:?}: bound {other:?}"),
        }
    }
    assert!(at_the_margin >= 4, "{at_the_margin} cells at the margin");
}

#[test]
fn a_larger_margin_min_leaves_less_acceleration() {
    let query = |margin_min| CorridorQuery {
        mach: Some((4.5, 5.5, 2)),
        q_pa: Some((60_000.0, 70_000.0, 2)),
        margin_min: Some(margin_min),
        ..CorridorQuery::default()
    };
    let (loose, tight) = (run(&query(0.05)), run(&query(0.5)));
    for (a, b) in cells(&loose).zip(cells(&tight)) {
        assert!(
            a.max_accel_m_s2.unwrap() > b.max_accel_m_s2.unwrap(),
            "{a:?} {b:?}"
        );
        assert!(a.max_accel_phi1.unwrap() > b.max_accel_phi1.unwrap());
    }
}

#[test]
fn the_answer_does_not_depend_on_the_number_of_threads() {
    let one = corridor(&small(), Some(1)).unwrap();
    let three = corridor(&small(), Some(3)).unwrap();
    assert_eq!(
        serde_json::to_string(&one).unwrap(),
        serde_json::to_string(&three).unwrap()
    );
}

#[test]
fn an_altitude_axis_gives_the_dynamic_pressure_of_each_cell() {
    let query = CorridorQuery {
        mach: Some((5.0, 6.0, 2)),
        q_pa: None,
        altitude_m: Some((22_000.0, 24_000.0, 2)),
        ..CorridorQuery::default()
    };
    let report = run(&query);
    assert_eq!(report.height_axis, "altitude_m");
    for cell in cells(&report) {
        let air = Atmosphere::Us76.at(cell.altitude_m).unwrap();
        let v = cell.mach * air.speed_of_sound_m_s;
        assert_eq!(cell.velocity_m_s, v);
        let q = 0.5 * air.density_kg_m3 * v * v;
        assert!((cell.q_pa - q).abs() < 1e-9 * q, "{cell:?}");
    }
    // The paper's points: Mach 5 at 22 km and Mach 6 at 24 km trim, started.
    let paper = [&report.corridor.cells[0][0], &report.corridor.cells[1][1]];
    assert!(paper.iter().all(|c| c.trimmable), "{paper:?}");
}

#[test]
fn a_dynamic_pressure_cell_flies_at_that_pressure() {
    let report = run(&small());
    for cell in cells(&report) {
        let air = Atmosphere::Us76.at(cell.altitude_m).unwrap();
        let q = 0.5 * air.density_kg_m3 * cell.velocity_m_s * cell.velocity_m_s;
        assert!((q - cell.q_pa).abs() < 1e-6 * cell.q_pa, "{cell:?}: {q}");
    }
}

fn refused(query: CorridorQuery, field: &str, needle: &str) {
    let err = corridor(&query, Some(1)).unwrap_err();
    assert_eq!(err.kind(), ErrorKind::InvalidInput, "{err}");
    assert_eq!(err.field(), Some(field), "{err}");
    assert!(err.to_string().contains(needle), "{err}");
}

#[test]
fn bad_queries_are_refused_naming_their_field() {
    let q = CorridorQuery::default;
    refused(
        CorridorQuery {
            mach: Some((3.0, 7.0, 4)),
            ..q()
        },
        "mach",
        "[4, 7]",
    );
    refused(
        CorridorQuery {
            mach: Some((5.0, 4.5, 4)),
            ..q()
        },
        "mach",
        "START < END",
    );
    refused(
        CorridorQuery {
            q_pa: Some((1_000.0, 70_000.0, 4)),
            ..q()
        },
        "q_pa",
        "Pa",
    );
    refused(
        CorridorQuery {
            q_pa: Some((30_000.0, 70_000.0, 50)),
            ..q()
        },
        "q_pa",
        "COUNT",
    );
    refused(
        CorridorQuery {
            mach: Some((4.0, 7.0, 41)),
            q_pa: Some((30_000.0, 70_000.0, 41)),
            ..q()
        },
        "mach",
        "cells",
    );
    refused(
        CorridorQuery {
            q_pa: Some((30_000.0, 70_000.0, 4)),
            altitude_m: Some((20_000.0, 30_000.0, 4)),
            ..q()
        },
        "altitude_m",
        "not both",
    );
    refused(
        CorridorQuery {
            phi1: Some(0.4),
            accel_m_s2: Some(1.0),
            ..q()
        },
        "accel_m_s2",
        "not both",
    );
    for (query, field) in [
        (
            CorridorQuery {
                phi1: Some(2.5),
                ..q()
            },
            "phi1",
        ),
        (
            CorridorQuery {
                margin_min: Some(1.5),
                ..q()
            },
            "margin_min",
        ),
        (
            CorridorQuery {
                phi1_max: Some(0.0),
                ..q()
            },
            "phi1_max",
        ),
        (CorridorQuery { phi2: -1.0, ..q() }, "phi2"),
        (
            CorridorQuery {
                accel_m_s2: Some(f64::NAN),
                ..q()
            },
            "accel_m_s2",
        ),
    ] {
        refused(query, field, "outside the allowed range");
    }
}

#[test]
fn a_query_reads_as_the_page_sends_it() {
    let query: CorridorQuery = api::parse(
        "corridor query",
        r#"{"mach": [4, 7, 7], "q_pa": [40000, 80000, 3], "margin_min": 0.2}"#,
    )
    .unwrap();
    assert_eq!(query.mach, Some((4.0, 7.0, 7)));
    assert_eq!(query.margin_min, Some(0.2));
    let err = api::parse::<CorridorQuery>("corridor query", r#"{"machs": [4, 7, 7]}"#).unwrap_err();
    assert!(err.to_string().contains("machs"), "{err}");
}

#[path = "common/doc_tables.rs"]
mod doc_tables;

#[test]
fn the_limits_in_docs_corridor_are_the_checks() {
    use aeroprop::api::corridor as c;
    let doc = include_str!("../../docs/corridor.md");
    let t = doc_tables::table(doc, &["input", "flag", "allowed"]);
    let ranges = [
        ("`mach`", c::MACH),
        ("`q_pa`", c::Q_PA),
        ("`altitude_m`", c::ALTITUDE_M),
        ("`phi1`", c::PHI1),
        ("`accel_m_s2`", c::ACCEL_M_S2),
        ("`phi2`", c::PHI2),
        ("`margin_min`", c::MARGIN_MIN),
        ("`phi1_max`", c::PHI1_MAX),
    ];
    let range_text = |(lo, hi): (f64, f64), unit: &str| {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        format!("{lo} to {hi}{unit}")
    };
    for (input, range) in ranges {
        let row = t.row(&[input]);
        assert_eq!(row[2], range_text(range.bounds(), range.unit), "{input}");
    }
    let (lo, hi) = c::AXIS_COUNT;
    assert_eq!(t.row(&["points an axis"])[2], format!("{lo} to {hi}"));
    assert_eq!(t.row(&["cells"])[2], format!("at most {}", c::MAX_CELLS));
    assert_eq!(t.row(&["threads"])[2], "1 to 256");
    assert_eq!(t.rows.len(), ranges.len() + 3, "every row is checked");
}

#[test]
fn a_runs_trajectory_on_the_corridor_is_its_columns() {
    let scenario = api::preset("fuel-step").unwrap().to_json();
    let (simulation, runs) = api::simulate(&scenario, None).unwrap();
    let paths = api::corridor_paths(&simulation, &runs);
    assert_eq!(paths.len(), runs.len());
    for (path, run) in paths.iter().zip(&runs) {
        let c = &run.columns;
        assert_eq!(path.model, run.model);
        assert_eq!((&path.t_s, &path.mach), (&c.t_s, &c.mach));
        assert_eq!(path.altitude_m, c.altitude_m);
        for k in 0..c.t_s.len() {
            let air = Atmosphere::Us76.at(c.altitude_m[k]).unwrap();
            let q = 0.5 * air.density_kg_m3 * c.velocity_m_s[k].powi(2);
            assert!((path.q_pa[k] - q).abs() <= 1e-12 * q, "sample {k}");
        }
    }
    // The run starts at its trim, which is the corridor's cell at its first sample.
    let trim = &simulation.trim;
    let (m0, h0) = (paths[0].mach[0], paths[0].altitude_m[0]);
    let query = CorridorQuery {
        mach: Some((m0, m0 + 0.01, 2)),
        q_pa: None,
        altitude_m: Some((h0, h0 + 1.0, 2)),
        phi1: Some(trim.fuel.phi1),
        ..CorridorQuery::default()
    };
    let cell = &run(&query).corridor.cells[0][0];
    assert!(cell.trimmable, "{cell:?}");
    assert!((cell.q_pa - paths[0].q_pa[0]).abs() < 1e-9 * cell.q_pa);
    let alpha = trim.state.alpha_rad.to_degrees();
    assert!(
        (cell.alpha_deg.unwrap() - alpha).abs() < 1e-7,
        "{cell:?} vs {alpha}"
    );
}

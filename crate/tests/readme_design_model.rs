//! The design-model tables of docs/controller.md, recomputed: every number printed there
//! (gains, margins, crossovers, the design's and the flown loops' poles, the trajectory
//! differences between the designs) is regenerated here from the core (designs, flown loops,
//! margins, runs) and compared, row by row, at the precision printed; the claims of the prose
//! under the tables are checked on the same numbers. On a mismatch the test prints the tables
//! it expects, in the page's format (to paste after checking what moved).
#![cfg(not(target_arch = "wasm32"))]

use aeroprop::api::{self, ComplexNumber};
use aeroprop::control::DesignModel;
use aeroprop::sim::{presets, Model, Run, Simulation};

#[path = "common/doc_tables.rs"]
mod doc_tables;
use doc_tables::{assert_shown, table};

const CONTROLLER: &str = include_str!("../../docs/controller.md");

fn design_name(d: DesignModel) -> &'static str {
    match d {
        DesignModel::Airframe => "airframe",
        DesignModel::WithEngine => "with-engine",
    }
}

/// Real poles to 3 decimals (to 2 significant digits below 0.01), a complex pair once as
/// "a ± bi" to 2 decimals: the format the page prints them in.
fn poles(eig: &[ComplexNumber]) -> String {
    let mut out = Vec::new();
    for z in eig {
        if z.im == 0.0 && z.re.abs() < 0.01 {
            out.push(format!("{:.1e}", z.re));
        } else if z.im == 0.0 {
            out.push(format!("{:.3}", z.re));
        } else if z.im > 0.0 {
            out.push(format!("{:.2} ± {:.2}i", z.re, z.im));
        }
    }
    out.join(", ")
}

fn opt(v: Option<f64>, d: usize, scale: f64) -> String {
    v.map_or("–".into(), |v| format!("{:.d$}", v * scale))
}

/// Largest |a - b| over the samples both runs have.
fn max_gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The claims of the prose under the tables, checked on the same numbers.
#[derive(Default)]
struct Claims {
    /// Largest relative gain difference between the designs, per preset.
    gain_gap: Vec<f64>,
    /// Largest change of GM (dB), PM (deg), delay margin (ms) from one design model to the
    /// other (same flown model) or from coupled to uncoupled (same design).
    margin_moves: [f64; 3],
    /// The right-hand (speed) poles: flown loops, design models (min, max).
    flown_speed: (f64, f64),
    design_speed: (f64, f64),
}

/// One preset and design model: its margins report.
struct Design {
    preset: &'static str,
    design: DesignModel,
    report: api::MarginsReport,
}

/// One preset and flown model: the largest differences between the two designs' runs, of
/// altitude (m), alpha (deg), elevator (deg) and thrust (N/m).
struct Gaps {
    preset: &'static str,
    model: &'static str,
    gaps: [f64; 4],
}

fn compute() -> (Vec<Design>, Vec<Gaps>, Claims) {
    let mut claims = Claims {
        flown_speed: (f64::MAX, 0.0),
        design_speed: (f64::MAX, 0.0),
        ..Claims::default()
    };
    let widen = |range: &mut (f64, f64), v: f64| *range = (range.0.min(v), range.1.max(v));
    let (mut designs, mut gaps) = (Vec::new(), Vec::new());
    for name in presets::PAPER_CASES {
        let mut runs: Vec<Vec<Run>> = Vec::new();
        let mut reports = Vec::new();
        for design in [DesignModel::Airframe, DesignModel::WithEngine] {
            let mut scenario = presets::preset(name).unwrap();
            scenario.controller.design_model = design;
            let sim = Simulation::new(&scenario).unwrap();
            let r = api::margins_of(&sim).unwrap();
            let (c, u) = (&r.closed_loop.coupled, &r.closed_loop.uncoupled);
            runs.push(vec![sim.run(Model::Coupled), sim.run(Model::Uncoupled)]);
            // Exactly one pole on the right in every loop, real (the speed mode).
            for (eig, design) in [
                (&r.design_poles, true),
                (&c.eigenvalues, false),
                (&u.eigenvalues, false),
            ] {
                assert!(
                    eig[0].re > 0.0 && eig[0].im == 0.0 && eig[1].re < 0.0,
                    "{name}"
                );
                let range = if design {
                    &mut claims.design_speed
                } else {
                    &mut claims.flown_speed
                };
                widen(range, eig[0].re);
            }
            assert_eq!(r.gain[0], 0.0, "K_V");
            reports.push(r.clone());
            designs.push(Design {
                preset: name,
                design,
                report: r,
            });
        }
        let (a, b) = (&reports[0], &reports[1]);
        claims.gain_gap.push(
            (1..6)
                .map(|i| ((a.gain[i] - b.gain[i]) / b.gain[i]).abs())
                .fold(0.0, f64::max),
        );
        let loops = |r: &api::MarginsReport| {
            [
                r.closed_loop.coupled.clone(),
                r.closed_loop.uncoupled.clone(),
            ]
        };
        let (la, lb) = (loops(a), loops(b));
        let pairs = [
            (&la[0], &lb[0]),
            (&la[1], &lb[1]),
            (&la[0], &la[1]),
            (&lb[0], &lb[1]),
        ];
        for (x, y) in pairs {
            let moves = [
                (x.gain_margin_db.unwrap() - y.gain_margin_db.unwrap()).abs(),
                (x.phase_margin_deg.unwrap() - y.phase_margin_deg.unwrap()).abs(),
                1e3 * (x.delay_margin_s.unwrap() - y.delay_margin_s.unwrap()).abs(),
            ];
            for (m, v) in claims.margin_moves.iter_mut().zip(moves) {
                *m = m.max(v);
            }
        }
        for (i, model) in ["coupled", "uncoupled"].into_iter().enumerate() {
            let (a, b) = (&runs[0][i].columns, &runs[1][i].columns);
            gaps.push(Gaps {
                preset: name,
                model,
                gaps: [
                    max_gap(&a.altitude_m, &b.altitude_m),
                    max_gap(&a.alpha_deg, &b.alpha_deg),
                    max_gap(&a.delta_e_deg, &b.delta_e_deg),
                    max_gap(&a.thrust_n_per_m, &b.thrust_n_per_m),
                ],
            });
        }
    }
    (designs, gaps, claims)
}

/// The three tables as the page prints them, from the core's numbers.
fn expected_tables(designs: &[Design], gaps: &[Gaps]) -> String {
    let mut gains = String::from(
        "| preset | design model | K_α | K_h (rad/m) | K_θ | K_q (s) | gain margin, dB (coupled / uncoupled) | phase margin, deg | delay margin, ms | gain crossover, rad/s |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut pole_table = String::from(
        "| preset | design model | design poles | flown coupled | flown uncoupled |\n|---|---|---|---|---|\n",
    );
    for d in designs {
        let (k, c, u) = (
            &d.report.gain,
            &d.report.closed_loop.coupled,
            &d.report.closed_loop.uncoupled,
        );
        gains.push_str(&format!(
            "| {} | {} | {:.1} | {:.4} | {:.1} | {:.2} | {} / {} | {} / {} | {} / {} | {} / {} |\n",
            d.preset,
            design_name(d.design),
            k[1],
            k[2],
            k[3],
            k[4],
            opt(c.gain_margin_db, 2, 1.0),
            opt(u.gain_margin_db, 2, 1.0),
            opt(c.phase_margin_deg, 2, 1.0),
            opt(u.phase_margin_deg, 2, 1.0),
            opt(c.delay_margin_s, 2, 1e3),
            opt(u.delay_margin_s, 2, 1e3),
            opt(c.gain_crossover_rad_s, 3, 1.0),
            opt(u.gain_crossover_rad_s, 3, 1.0),
        ));
        pole_table.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            d.preset,
            design_name(d.design),
            poles(&d.report.design_poles),
            poles(&c.eigenvalues),
            poles(&u.eigenvalues)
        ));
    }
    let mut runs_table = String::from(
        "| preset | model | max \\|Δh\\|, m | max \\|Δα\\|, deg | max \\|Δδe\\|, deg | max \\|ΔT\\|, N/m |\n|---|---|---|---|---|---|\n",
    );
    for g in gaps {
        runs_table.push_str(&format!(
            "| {} | {} | {:.1e} | {:.1e} | {:.1e} | {:.1e} |\n",
            g.preset, g.model, g.gaps[0], g.gaps[1], g.gaps[2], g.gaps[3],
        ));
    }
    format!("{gains}\n{pole_table}\n{runs_table}")
}

/// A printed margin, `–` where the core has none.
fn assert_margin(shown: &str, v: Option<f64>, scale: f64, what: &str) {
    match v {
        Some(v) => assert_shown(shown, v * scale, what),
        None => assert_eq!(shown, "–", "{what}: no margin"),
    }
}

/// A printed pole list: the real poles and one of each complex pair, in the core's order.
fn assert_poles(cell: &str, eig: &[ComplexNumber], what: &str) {
    let shown: Vec<&ComplexNumber> = eig.iter().filter(|z| z.im >= 0.0).collect();
    let printed: Vec<&str> = cell.split(", ").collect();
    assert_eq!(printed.len(), shown.len(), "{what}: {cell}");
    for (p, z) in printed.iter().zip(shown) {
        match p.split_once(" ± ") {
            Some((re, im)) => {
                assert!(z.im > 0.0, "{what}: {p} is a complex pair");
                assert_shown(re, z.re, what);
                assert_shown(im.strip_suffix('i').expect("a ± bi"), z.im, what);
            }
            None => {
                assert_eq!(z.im, 0.0, "{what}: {p} is real");
                assert_shown(p, z.re, what);
            }
        }
    }
}

#[test]
fn the_design_model_tables_in_the_docs_are_the_cores_numbers() {
    let (designs, gaps, claims) = compute();
    println!(
        "The tables docs/controller.md should print:\n\n{}",
        expected_tables(&designs, &gaps)
    );

    // The prose: gains within a percent, the most at critical-engine and the least at
    // fuel-step; margins moved by less than 0.2 dB, 0.2 deg and 0.4 ms; the speed poles' ranges.
    let g = &claims.gain_gap;
    assert!(g.iter().all(|&x| x < 0.01), "{g:?}");
    let most = g.iter().copied().fold(0.0, f64::max);
    let least = g.iter().copied().fold(1.0, f64::min);
    assert_eq!(most, g[3], "{g:?}");
    assert_eq!(least, g[1], "{g:?}");
    let [gm, pm, dm] = claims.margin_moves;
    assert!(gm < 0.2 && pm < 0.2 && dm < 0.4, "{gm} {pm} {dm}");
    let e = |v: f64| format!("{v:.1e}");
    assert_eq!(
        (e(claims.flown_speed.0), e(claims.flown_speed.1)),
        ("9.6e-4".into(), "3.9e-3".into())
    );
    assert_eq!(
        (e(claims.design_speed.0), e(claims.design_speed.1)),
        ("3.2e-4".into(), "2.9e-3".into())
    );

    let gains = table(CONTROLLER, &["preset", "design model", "K_α"]);
    let pole_table = table(CONTROLLER, &["preset", "design model", "design poles"]);
    assert_eq!(gains.rows.len(), designs.len(), "a gain row per design");
    assert_eq!(
        pole_table.rows.len(),
        designs.len(),
        "a pole row per design"
    );
    for d in &designs {
        let key = [d.preset, design_name(d.design)];
        let what = format!("{} / {}", key[0], key[1]);
        let (k, c, u) = (
            &d.report.gain,
            &d.report.closed_loop.coupled,
            &d.report.closed_loop.uncoupled,
        );
        let row = gains.row(&key);
        for (cell, i) in row[2..6].iter().zip(1..5) {
            assert_shown(cell, k[i], &format!("{what}: {}", gains.header[i + 1]));
        }
        let margins = [
            (c.gain_margin_db, u.gain_margin_db, 1.0),
            (c.phase_margin_deg, u.phase_margin_deg, 1.0),
            (c.delay_margin_s, u.delay_margin_s, 1e3),
            (c.gain_crossover_rad_s, u.gain_crossover_rad_s, 1.0),
        ];
        for (j, (cell, (coupled, uncoupled, scale))) in row[6..10].iter().zip(margins).enumerate() {
            let what = format!("{what}: {}", gains.header[6 + j]);
            let (a, b) = cell.split_once(" / ").expect("coupled / uncoupled");
            assert_margin(a, coupled, scale, &format!("{what}, coupled"));
            assert_margin(b, uncoupled, scale, &format!("{what}, uncoupled"));
        }
        let row = pole_table.row(&key);
        assert_poles(
            &row[2],
            &d.report.design_poles,
            &format!("{what}: design poles"),
        );
        assert_poles(&row[3], &c.eigenvalues, &format!("{what}: flown coupled"));
        assert_poles(&row[4], &u.eigenvalues, &format!("{what}: flown uncoupled"));
    }

    let runs_table = table(CONTROLLER, &["preset", "model", "max |Δh|, m"]);
    assert_eq!(
        runs_table.rows.len(),
        gaps.len(),
        "a row per preset and model"
    );
    for g in &gaps {
        let row = runs_table.row(&[g.preset, g.model]);
        for (j, (cell, v)) in row[2..6].iter().zip(g.gaps).enumerate() {
            let what = format!("{} / {}: {}", g.preset, g.model, runs_table.header[2 + j]);
            assert_shown(cell, v, &what);
        }
    }
}

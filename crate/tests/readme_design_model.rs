//! The tables of README "Design model and loop margins", recomputed: every number printed there
//! is regenerated here from the core (designs, flown loops, margins, runs) at the precision
//! printed, and the README block between the markers must equal the regenerated text. On a
//! mismatch the test prints the block it expects (to paste after checking what moved).
#![cfg(not(target_arch = "wasm32"))]

use aeroprop::api::{self, ComplexNumber};
use aeroprop::control::DesignModel;
use aeroprop::sim::{presets, Model, Run, Simulation};

const BEGIN: &str = "<!-- design-model tables: crate/tests/readme_design_model.rs -->";
const END: &str = "<!-- end of design-model tables -->";

fn design_name(d: DesignModel) -> &'static str {
    match d {
        DesignModel::Airframe => "airframe",
        DesignModel::WithEngine => "with-engine",
    }
}

/// Real poles to 3 decimals (to 2 significant digits below 0.01), a complex pair once as
/// "a ± bi" to 2 decimals.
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

fn tables_and_claims() -> (String, Claims) {
    let mut claims = Claims {
        flown_speed: (f64::MAX, 0.0),
        design_speed: (f64::MAX, 0.0),
        ..Claims::default()
    };
    let widen = |range: &mut (f64, f64), v: f64| *range = (range.0.min(v), range.1.max(v));
    let mut gains = String::from(
        "| preset | design model | K_α | K_h (rad/m) | K_θ | K_q (s) | gain margin, dB (coupled / uncoupled) | phase margin, deg | delay margin, ms | gain crossover, rad/s |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut pole_table = String::from(
        "| preset | design model | design poles | flown coupled | flown uncoupled |\n|---|---|---|---|---|\n",
    );
    let mut runs_table = String::from(
        "| preset | model | max \\|Δh\\|, m | max \\|Δα\\|, deg | max \\|Δδe\\|, deg | max \\|ΔT\\|, N/m |\n|---|---|---|---|---|---|\n",
    );
    for name in presets::PAPER_CASES {
        let mut runs: Vec<Vec<Run>> = Vec::new();
        let mut reports = Vec::new();
        for design in [DesignModel::Airframe, DesignModel::WithEngine] {
            let mut scenario = presets::preset(name).unwrap();
            scenario.controller.design_model = design;
            let sim = Simulation::new(&scenario).unwrap();
            let r = api::margins_of(&sim).unwrap();
            let k = r.gain;
            let (c, u) = (&r.closed_loop.coupled, &r.closed_loop.uncoupled);
            gains.push_str(&format!(
                "| {name} | {} | {:.1} | {:.4} | {:.1} | {:.2} | {} / {} | {} / {} | {} / {} | {} / {} |\n",
                design_name(design),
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
                "| {name} | {} | {} | {} | {} |\n",
                design_name(design),
                poles(&r.design_poles),
                poles(&c.eigenvalues),
                poles(&u.eigenvalues)
            ));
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
            assert_eq!(k[0], 0.0, "K_V");
            reports.push(r);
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
        for (i, model) in ["coupled", "uncoupled"].iter().enumerate() {
            let (a, b) = (&runs[0][i].columns, &runs[1][i].columns);
            runs_table.push_str(&format!(
                "| {name} | {model} | {:.1e} | {:.1e} | {:.1e} | {:.1e} |\n",
                max_gap(&a.altitude_m, &b.altitude_m),
                max_gap(&a.alpha_deg, &b.alpha_deg),
                max_gap(&a.delta_e_deg, &b.delta_e_deg),
                max_gap(&a.thrust_n_per_m, &b.thrust_n_per_m),
            ));
        }
    }
    (format!("{gains}\n{pole_table}\n{runs_table}"), claims)
}

#[test]
fn the_readme_design_model_tables_are_the_cores_numbers() {
    let readme = include_str!("../../README.md");
    let start = readme
        .find(BEGIN)
        .expect("README has the design-model tables")
        + BEGIN.len();
    let end = readme[start..].find(END).expect("and their end marker") + start;
    let shown = readme[start..end].trim();
    let (expected, claims) = tables_and_claims();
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
    if shown != expected.trim() {
        println!("{BEGIN}\n{}\n{END}", expected.trim());
        panic!(
            "README's design-model tables differ from the core's numbers (expected block above)"
        );
    }
}

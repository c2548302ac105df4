//! The command line's interface (issues 2 and 4): exact JSON field names, exit codes, and the
//! messages of bad input. Other tools rely on these forms.

mod common;

use common::{aeroprop, spawn};
use serde_json::Value;
use std::io::Write;

fn json_of(args: &[&str], stdin: Option<&str>) -> Value {
    let out = aeroprop(args, stdin);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

fn fails_with(args: &[&str], stdin: Option<&str>, needle: &str) {
    let out = aeroprop(args, stdin);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(needle),
        "{args:?}: stderr {err:?} lacks {needle:?}"
    );
}

#[test]
fn trim_reports_the_documented_fields() {
    let v = json_of(
        &[
            "trim",
            "--mach",
            "6",
            "--altitude-m",
            "24000",
            "--engine",
            "parker-fit",
        ],
        None,
    );
    for key in [
        "mach",
        "velocity_m_s",
        "altitude_m",
        "alpha_deg",
        "theta_deg",
        "delta_e_deg",
        "phi1",
        "vdot_m_s2",
        "thrust_N_per_m",
    ] {
        assert!(v[key].is_number(), "{key} in {v}");
    }
    assert_eq!(v["alpha_deg"], v["theta_deg"]);
    // --velocity-m-s replaces --mach; --phi1 asks for a fixed-fuel trim.
    let by_speed = json_of(
        &[
            "trim",
            "--velocity-m-s",
            "1786.3208904987362",
            "--altitude-m",
            "24000",
            "--engine",
            "parker-fit",
        ],
        None,
    );
    assert!((by_speed["mach"].as_f64().unwrap() - 6.0).abs() < 1e-9);
    let fixed = json_of(
        &[
            "trim",
            "--mach",
            "5",
            "--altitude-m",
            "22000",
            "--phi1",
            "0.56",
        ],
        None,
    );
    assert_eq!(fixed["phi1"], 0.56);
    assert!(fixed["vdot_m_s2"].as_f64().unwrap() > 0.5, "{fixed}");
}

#[test]
fn linearize_reports_states_matrices_and_eigenvalues() {
    let v = json_of(
        &[
            "linearize",
            "--velocity-m-s",
            "2347.59",
            "--altitude-m",
            "25908",
            "--atmosphere",
            "exponential",
            "--engine",
            "parker-fit",
        ],
        None,
    );
    assert_eq!(
        v["states"],
        serde_json::json!(["V", "alpha", "h", "theta", "q"])
    );
    assert_eq!(v["A"].as_array().unwrap().len(), 5);
    assert_eq!(v["B"][0].as_array().unwrap().len(), 2);
    let eig = v["eigenvalues"].as_array().unwrap();
    assert_eq!(eig.len(), 5);
    let unstable = eig
        .iter()
        .map(|z| z["re"].as_f64().unwrap())
        .fold(f64::MIN, f64::max);
    // Short period of the statically unstable vehicle (standard gravity here, not 32.17 ft/s^2).
    assert!((unstable - 1.69).abs() < 0.02, "{unstable}");
}

#[test]
fn lqr_solves_a_double_integrator_in_closed_form() {
    // x'' = u, Q = I, R = 1: P = [[sqrt3, 1], [1, sqrt3]], K = [1, sqrt3].
    let problem = r#"{"A": [[0,1],[0,0]], "B": [[0],[1]], "Q": [[1,0],[0,1]], "R": [[1]]}"#;
    let v = json_of(&["lqr"], Some(problem));
    let k = v["K"][0].as_array().unwrap();
    assert!((k[0].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!((k[1].as_f64().unwrap() - 3f64.sqrt()).abs() < 1e-12);
    assert!((v["P"][0][0].as_f64().unwrap() - 3f64.sqrt()).abs() < 1e-12);
    assert!(v["residual"].as_f64().unwrap() < 1e-12);
    assert_eq!(v["closed_loop_eigenvalues"].as_array().unwrap().len(), 2);
}

#[test]
fn bad_input_is_a_message_and_a_failure_exit() {
    let usage: [(&[&str], &str); 5] = [
        (&["trim", "--altitude-m", "24000"], "--mach"),
        (
            &["trim", "--mach", "six", "--altitude-m", "24000"],
            "not a finite number",
        ),
        (
            &[
                "trim",
                "--mach",
                "6",
                "--altitude-m",
                "24000",
                "--engin",
                "x",
            ],
            "unexpected argument '--engin' found\n\n  tip: a similar argument exists: '--engine'",
        ),
        (
            &["trim", "--mach", "6", "--altitude-m", "95000"],
            "altitude_m",
        ),
        (
            &[
                "trim",
                "--mach",
                "6",
                "--altitude-m",
                "24000",
                "--atmosphere",
                "mars",
            ],
            "unknown variant",
        ),
    ];
    for (args, needle) in usage {
        fails_with(args, None, needle);
    }
    fails_with(
        &["lqr"],
        Some("{\"A\": [[1]], \"B\": [[0]], \"Q\": [[1]], \"R\": [[1]]}"),
        "not stabilisable",
    );
    fails_with(&["lqr"], Some("not json"), "lqr input");
    fails_with(
        &["frobnicate"],
        None,
        "unrecognized subcommand 'frobnicate'",
    );
}

#[test]
fn presets_are_listed_and_printed_as_scenarios() {
    let names = json_of(&["presets"], None);
    assert_eq!(
        names,
        serde_json::json!([
            "controller-check",
            "fuel-step",
            "elevator-disturbance",
            "critical-engine",
            "acceleration",
            "acceleration-protected",
            "critical-engine-protected",
            "ascent",
            "ascent-protected"
        ])
    );
    let protected = json_of(&["preset", "acceleration-protected"], None);
    assert_eq!(protected["engine_protection"]["margin_min"], 0.15);
    let s = json_of(&["preset", "fuel-step"], None);
    assert_eq!(s["version"], 1);
    assert_eq!(s["coupling"], "both");
    assert_eq!(s["initial"]["mach"], 6.0);
    assert_eq!(s["fuel_steps"][0]["delta_phi"], 0.25);
    fails_with(&["preset", "nope"], None, "not one of");
}

/// The result columns in their published order (an interface: extend, never rename).
const RESULT_COLUMNS: [&str; 18] = [
    "t_s",
    "mach",
    "velocity_m_s",
    "altitude_m",
    "altitude_ref_m",
    "alpha_deg",
    "theta_deg",
    "q_deg_s",
    "delta_e_deg",
    "phi1",
    "phi2",
    "thrust_N_per_m",
    "thrust_moment_Nm_per_m",
    "pitch_moment_Nm_per_m",
    "drag_N_per_m",
    "mdot_air_kg_s_per_m",
    "margin",
    "mode",
];

#[test]
fn run_writes_json_runs_and_csv_with_the_documented_columns() {
    let scenario =
        String::from_utf8(aeroprop(&["preset", "elevator-disturbance"], None).stdout).unwrap();
    let v = json_of(&["run", "-"], Some(&scenario));
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["model"], "coupled");
    assert_eq!(runs[1]["model"], "uncoupled");
    let columns = runs[0]["columns"].as_object().unwrap();
    for name in RESULT_COLUMNS {
        assert_eq!(columns[name].as_array().map(Vec::len), Some(601), "{name}");
    }
    assert!(runs[0]["events"].is_array());

    let one = json_of(&["run", "-", "--model", "uncoupled"], Some(&scenario));
    assert_eq!(one["runs"].as_array().unwrap().len(), 1);
    assert_eq!(one["runs"][0]["model"], "uncoupled");

    let csv = String::from_utf8(aeroprop(&["run", "-", "--format", "csv"], Some(&scenario)).stdout)
        .unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..18], &RESULT_COLUMNS);
    assert_eq!(header[18], "model");
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 2 * 601);
    assert!(rows[0].ends_with(",coupled") || rows[0].contains(",coupled,"));
    // The CSV's numbers are the JSON's.
    let first: Vec<&str> = rows[0].split(',').collect();
    let alpha: f64 = first[5].parse().unwrap();
    assert_eq!(alpha, runs[0]["columns"]["alpha_deg"][0].as_f64().unwrap());
}

#[test]
fn a_bad_scenario_names_the_field() {
    fails_with(
        &["run", "-"],
        Some(r#"{"version": 1, "initial": {"mach": 5, "altitude_m": 22000}, "duraton_s": 3}"#),
        "duraton_s",
    );
    fails_with(
        &["run", "-"],
        Some(r#"{"version": 2, "initial": {"mach": 5, "altitude_m": 22000}}"#),
        "version",
    );
    fails_with(
        &["run", "-"],
        Some(r#"{"version": 1, "initial": {"mach": 3.5, "altitude_m": 22000}}"#),
        "initial.mach",
    );
    fails_with(
        &["run", "-"],
        Some(
            r#"{"version": 1, "duration_s": 10, "initial": {"mach": 5, "altitude_m": 22000}, "fuel_steps": [{"t_s": 12, "stage": 1, "delta_phi": 0.1}]}"#,
        ),
        "fuel_steps[0].t_s",
    );
    fails_with(
        &["run", "/nonexistent/scenario.json"],
        None,
        "scenario file",
    );
}

#[test]
fn map_reports_the_margin_field_and_the_boundary() {
    let v = json_of(
        &[
            "map",
            "--mach",
            "5",
            "--altitude-m",
            "22000",
            "--alpha-deg",
            "0:4:5",
            "--phi1",
            "0.3:0.8:11",
        ],
        None,
    );
    assert_eq!(v["alpha_deg"].as_array().unwrap().len(), 5);
    assert_eq!(v["phi1"].as_array().unwrap().len(), 11);
    assert_eq!(v["margin"].as_array().unwrap().len(), 11, "rows of phi1");
    assert_eq!(
        v["margin"][0].as_array().unwrap().len(),
        5,
        "columns of alpha"
    );
    assert_eq!(v["mode"][0][0], "scram");
    assert_eq!(v["mode"][10][0], "unstarted");
    let boundary = v["boundary"]["phi1_unstart"].as_array().unwrap();
    assert_eq!(boundary.len(), 5);
    assert_eq!(v["boundary"]["alpha_deg"], v["alpha_deg"]);
    // More alpha, a lower isolator-entrance Mach number: a longer train for the same
    // pressure ratio and a lower normal-shock limit, so the boundary falls as alpha rises
    // (docs/engine.md, the margin's sensitivities).
    let b: Vec<f64> = boundary.iter().map(|p| p.as_f64().unwrap()).collect();
    assert!(b.windows(2).all(|w| w[1] < w[0]), "{b:?}");
    fails_with(
        &[
            "map",
            "--mach",
            "5",
            "--altitude-m",
            "22000",
            "--phi1",
            "0:1",
        ],
        None,
        "START:END:COUNT",
    );
    fails_with(
        &["map", "--mach", "8", "--altitude-m", "22000"],
        None,
        "mach",
    );
}

#[test]
fn run_gives_the_engine_profile_at_any_instant() {
    let scenario = String::from_utf8(aeroprop(&["preset", "fuel-step"], None).stdout).unwrap();
    let v = json_of(&["run", "-", "--profile-at", "20.02"], Some(&scenario));
    let profiles = v["profiles"].as_array().unwrap();
    assert_eq!(profiles.len(), 2);
    for p in profiles {
        assert_eq!(p["t_s"], 20.0);
        let x = p["profile"]["x_m"].as_array().unwrap();
        assert!(x.len() > 20);
        for key in ["p_Pa", "mach", "T_K", "Tt_K"] {
            assert_eq!(
                p["profile"][key].as_array().unwrap().len(),
                x.len(),
                "{key}"
            );
        }
        assert_eq!(p["report"]["propulsion"]["mode"], "scram");
    }
}

/// A preset with some fields replaced, as JSON text.
fn modified_preset(name: &str, edit: impl FnOnce(&mut Value)) -> String {
    let mut s: Value = json_of(&["preset", name], None);
    edit(&mut s);
    s.to_string()
}

#[test]
fn a_run_that_leaves_the_envelope_stops_with_the_reason_and_keeps_its_columns() {
    let scenario = modified_preset("fuel-step", |s| {
        s["altitude_command"] = serde_json::json!({"kind": "step", "t_s": 2, "delta_m": 3000});
        // The reference model at the widest limits the schema allows (its defaults fly it).
        s["command_shaping"] = serde_json::json!({
            "climb_rate_max_m_s": 200, "vertical_accel_max_m_s2": 50, "rate_change_max_m_s": 400
        });
    });
    let v = json_of(&["run", "-"], Some(&scenario));
    for run in v["runs"].as_array().unwrap() {
        let stopped = run["stopped"].as_str().expect("the run stops");
        assert!(
            stopped.contains("inlet table") || stopped.contains("envelope"),
            "{stopped}"
        );
        let n = run["columns"]["t_s"].as_array().unwrap().len();
        assert!(n > 40 && n < 601, "{n} samples kept");
        let last = run["events"].as_array().unwrap().last().unwrap().clone();
        assert!(["left-inlet-table", "left-envelope"].contains(&last["kind"].as_str().unwrap()));
        assert!(run["columns"]["alpha_deg"]
            .as_array()
            .unwrap()
            .iter()
            .all(Value::is_number));
    }
}

#[test]
fn weights_without_a_stabilising_solution_are_refused_with_the_reason() {
    let scenario = modified_preset("fuel-step", |s| {
        s["controller"] = serde_json::json!({"q_diag": [0, 0, 0, 0, 0, 0], "r": 1});
    });
    fails_with(&["run", "-"], Some(&scenario), "not detectable");
}

/// Refused the ordinary way: exit code 1 (not 101, a panic), nothing on stdout, and a message
/// on stderr with every one of `needles`.
fn refused_with(args: &[&str], stdin: Option<&str>, needles: &[&str]) {
    let out = aeroprop(args, stdin);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for needle in needles {
        assert!(
            err.contains(needle),
            "{args:?}: stderr {err:?} lacks {needle:?}"
        );
    }
}

#[test]
fn lqr_refuses_absurd_entries_and_sizes_naming_the_matrix_and_the_range() {
    // The reported reproducer: exit 101, "Singular value was NaN", before the magnitude cap.
    refused_with(
        &["lqr"],
        Some(r#"{"A":[[1e300,1],[0,1]],"B":[[0],[1]],"Q":[[1,0],[0,1]],"R":[[1]]}"#),
        &["invalid A", "entry (1, 1) = 1e300", "[-1e12, 1e12]"],
    );
    refused_with(
        &["lqr"],
        Some(r#"{"A":[[0,1],[0,0]],"B":[[0],[1]],"Q":[[1,0],[0,-2e13]],"R":[[1]]}"#),
        &["invalid Q", "entry (2, 2)", "[-1e12, 1e12]"],
    );
    refused_with(
        &["lqr"],
        Some(r#"{"A":[[0,1],[0,0]],"B":[[0],[1]],"Q":[[1,0],[0,1]],"R":[[1e-300]]}"#),
        &["invalid R", "[1e-12, 1e12]"],
    );
    // Within the caps but overflowing inside (P ~ A R / B^2 = 1e312): an error, not a panic.
    refused_with(
        &["lqr"],
        Some(r#"{"A":[[1e12]],"B":[[1e-150]],"Q":[[1]],"R":[[1]]}"#),
        &["too badly scaled"],
    );
    // 51 states (n = 400 took 54 s before the size cap).
    let n = 51;
    let identity = |n: usize| -> Vec<Vec<f64>> {
        (0..n)
            .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
            .collect()
    };
    let problem = serde_json::json!({
        "A": identity(n), "B": vec![vec![1.0]; n], "Q": identity(n), "R": [[1.0]],
    });
    refused_with(
        &["lqr"],
        Some(&problem.to_string()),
        &["invalid A", "51 states", "at most 50"],
    );
    // At the size cap it answers (a stable A, so the weights alone set P).
    let a: Vec<Vec<f64>> = identity(50)
        .into_iter()
        .map(|r| r.into_iter().map(|v| -v).collect())
        .collect();
    let problem = serde_json::json!({
        "A": a, "B": vec![vec![1.0]; 50], "Q": identity(50), "R": [[1.0]],
    });
    let v = json_of(&["lqr"], Some(&problem.to_string()));
    assert_eq!(v["K"][0].as_array().unwrap().len(), 50);
    assert!(v["residual"].as_f64().unwrap() < 1e-12);
}

/// A reader that stops reading (`| head -1`) ends the output: exit 0, no panic message
/// ("failed printing to stdout" and exit 101 before). The pipe is closed before the command
/// writes, so the write always meets a broken pipe.
#[test]
fn a_closed_stdout_ends_the_output_quietly() {
    let scenario = String::from_utf8(aeroprop(&["preset", "fuel-step"], None).stdout).unwrap();
    for (args, stdin) in [
        (vec!["run", "-", "--format", "csv"], Some(scenario.as_str())),
        (vec!["preset", "fuel-step"], None),
        (vec!["help"], None),
        (
            vec!["lqr"],
            Some(r#"{"A": [[0,1],[0,0]], "B": [[0],[1]], "Q": [[1,0],[0,1]], "R": [[1]]}"#),
        ),
    ] {
        let mut child = spawn(&args);
        drop(child.stdout.take()); // the reader has gone
        let mut input = child.stdin.take().unwrap();
        if let Some(text) = stdin {
            input.write_all(text.as_bytes()).unwrap();
        }
        drop(input);
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
        assert!(err.is_empty(), "{args:?}: {err}");
    }
}

#[test]
fn map_refuses_queries_outside_the_engines_ranges_naming_the_field() {
    fn map<'a>(extra: &[&'a str]) -> Vec<&'a str> {
        let mut args = vec!["map", "--mach", "5", "--altitude-m", "22000"];
        args.extend_from_slice(extra);
        args
    }
    let refused: [(&[&str], &[&str]); 6] = [
        // Every cell null and phi1_unstart 0.0 with exit 0, before.
        (&["--phi2", "-1"], &["invalid phi2", "-1", "[0, 2]"]),
        (&["--phi2", "1e308"], &["invalid phi2", "1e308", "[0, 2]"]),
        // Null axes and in_table true, before.
        (
            &["--alpha-deg", "-1e308:1e308:3"],
            &["invalid alpha_deg", "-1e308..1e308", "[-10, 20]"],
        ),
        (&["--phi1", "0:2.5:11"], &["invalid phi1", "[0, 2]"]),
        (
            &["--alpha-deg", "-2:8:201", "--phi1", "0:1:201"],
            &["201 x 201 = 40401 cells", "at most 10201"],
        ),
        (&["--phi1", "0:1:500"], &["--phi1", "2 to 201"]),
    ];
    for (extra, needles) in refused {
        refused_with(&map(extra), None, needles);
    }
    refused_with(
        &["map", "--mach", "5", "--altitude-m", "-5"],
        None,
        &["altitude_m", "[0, 86000]"],
    );
    // At the edges of the ranges it answers, and in_table says the axis leaves the table.
    let v = json_of(
        &map(&["--alpha-deg", "-10:20:4", "--phi1", "0:2:3", "--phi2", "2"]),
        None,
    );
    assert_eq!(v["in_table"], false);
    assert_eq!(v["alpha_deg"], serde_json::json!([-10.0, 0.0, 10.0, 20.0]));
    let v = json_of(&map(&["--alpha-deg", "0:4:3", "--phi1", "0:1:3"]), None);
    assert_eq!(v["in_table"], true);
    assert!(v["margin"][0]
        .as_array()
        .unwrap()
        .iter()
        .all(Value::is_number));
}

#[test]
fn margins_answers_exactly_the_documented_fields_from_a_file_or_stdin() {
    let scenario =
        String::from_utf8(aeroprop(&["preset", "elevator-disturbance"], None).stdout).unwrap();
    let v = json_of(&["margins", "-"], Some(&scenario));
    let keys = |v: &Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(
        keys(&v),
        ["closed_loop", "design_model", "design_poles", "gain"]
    );
    assert_eq!(v["design_model"], "airframe");
    assert_eq!(v["gain"].as_array().unwrap().len(), 6);
    assert_eq!(v["design_poles"].as_array().unwrap().len(), 6);
    assert_eq!(keys(&v["closed_loop"]), ["coupled", "uncoupled"]);
    for model in ["coupled", "uncoupled"] {
        let l = &v["closed_loop"][model];
        assert_eq!(
            keys(l),
            [
                "delay_margin_s",
                "eigenvalues",
                "gain_crossover_rad_s",
                "gain_margin_db",
                "phase_crossover_rad_s",
                "phase_margin_deg"
            ]
        );
        assert_eq!(l["eigenvalues"].as_array().unwrap().len(), 6);
        for key in ["gain_margin_db", "phase_margin_deg", "delay_margin_s"] {
            assert!(l[key].is_number(), "{model} {key}: {l}");
        }
    }
    // The same answer from a file, and the gain is the one `run` designed.
    let dir = std::env::temp_dir().join(format!("aeroprop-margins-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.json");
    std::fs::write(&file, &scenario).unwrap();
    assert_eq!(json_of(&["margins", file.to_str().unwrap()], None), v);
    let run = json_of(&["run", file.to_str().unwrap()], None);
    assert_eq!(run["controller"]["gain"], v["gain"]);
    assert_eq!(run["controller"]["design_model"], "airframe");
    fails_with(&["margins", "/nonexistent/s.json"], None, "scenario file");
}

#[test]
fn linearize_takes_the_design_model_and_the_flown_model() {
    let point = ["--mach", "5", "--altitude-m", "22000", "--phi1", "0.33"];
    let with = |extra: &[&str]| {
        let args: Vec<&str> = ["linearize"]
            .iter()
            .chain(point.iter())
            .chain(extra.iter())
            .copied()
            .collect();
        json_of(&args, None)
    };
    let plant = with(&[]);
    assert_eq!(plant["design_model"], "with-engine");
    assert_eq!(plant["model"], "coupled");
    assert_eq!(
        with(&["--design-model", "with-engine", "--model", "coupled"]),
        plant
    );
    let airframe = with(&["--design-model", "airframe"]);
    let zeros = serde_json::json!([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(airframe["thrust_derivatives"]["thrust_N_per_m"], zeros);
    assert_eq!(
        airframe["thrust_derivatives"]["thrust_moment_Nm_per_m"],
        zeros
    );
    assert_ne!(plant["thrust_derivatives"]["thrust_N_per_m"], zeros);
    // Uncoupled: the intake at trim alpha (dT/dalpha = 0), the thrust moment at trim (all of
    // its derivatives 0), while dT/dV stays.
    let uncoupled = with(&["--model", "uncoupled"]);
    let d = &uncoupled["thrust_derivatives"];
    assert_eq!(d["thrust_moment_Nm_per_m"], zeros);
    assert_eq!(d["thrust_N_per_m"][1], 0.0);
    assert_ne!(d["thrust_N_per_m"][0], 0.0);
    assert_eq!(
        d["with_respect_to"],
        serde_json::json!(["V", "alpha", "h", "theta", "q", "de", "phi1"])
    );
    let out = aeroprop(
        &[
            "linearize",
            "--mach",
            "5",
            "--altitude-m",
            "22000",
            "--design-model",
            "engine",
        ],
        None,
    );
    assert_eq!(out.status.code(), Some(2));
}

/// A trim outside the inlet's CFD table (Mach 4-7) is answered with the table's nearest point,
/// and says so, as `aeroprop engine` does; inside it, no warning. The Parker fit has no table.
#[test]
fn a_trim_outside_the_inlet_table_says_so() {
    let warnings = |args: &[&str]| -> Vec<String> {
        let out = aeroprop(args, None);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        serde_json::from_value(v["warnings"].clone()).unwrap()
    };
    let outside = warnings(&["trim", "--mach", "9", "--altitude-m", "22000"]);
    assert_eq!(outside.len(), 1);
    assert!(outside[0].contains("Mach 9") && outside[0].contains("inlet's CFD table"));
    assert!(warnings(&["trim", "--mach", "6", "--altitude-m", "24000"]).is_empty());
    let parker = [
        "trim",
        "--mach",
        "9",
        "--altitude-m",
        "22000",
        "--engine",
        "parker-fit",
    ];
    assert!(warnings(&parker).is_empty());
    let out = aeroprop(&["linearize", "--mach", "9", "--altitude-m", "22000"], None);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["trim"]["warnings"].as_array().unwrap().len(), 1);
}

/// A schedule's lists are read at every step of every model, so their length is capped: the
/// reproducer (the controller-check preset at the work budget with 50 000 zero-effect fuel
/// steps, which ran 107 s) is refused at the list, and the cap itself is accepted.
#[test]
fn schedules_longer_than_the_cap_are_refused_naming_the_list() {
    use aeroprop::sim::scenario::MAX_SCHEDULE_ENTRIES;
    let with = |list: &str, n: usize| {
        modified_preset("controller-check", |s| {
            s["duration_s"] = serde_json::json!(20);
            s["dt_s"] = serde_json::json!(1e-4);
            s["sample_s"] = serde_json::json!(20);
            let entry = match list {
                "fuel_steps" => serde_json::json!({"t_s": 1, "stage": 1, "delta_phi": 0}),
                _ => serde_json::json!({"start_s": 1, "end_s": 2, "delta_deg": 0}),
            };
            s[list] = Value::Array(vec![entry; n]);
        })
    };
    refused_with(
        &["run", "-"],
        Some(&with("fuel_steps", 50_000)),
        &["invalid fuel_steps:", "50000 entries: at most"],
    );
    for list in ["fuel_steps", "elevator_disturbances"] {
        let over = with(list, MAX_SCHEDULE_ENTRIES + 1);
        let e = aeroprop::sim::Scenario::from_json(&over).unwrap_err();
        assert_eq!(e.field(), Some(list), "{e}");
        aeroprop::sim::Scenario::from_json(&with(list, MAX_SCHEDULE_ENTRIES))
            .unwrap_or_else(|e| panic!("{list} at the cap: {e}"));
    }
    let schema = json_of(&["schema"], None);
    for list in ["fuel_steps", "elevator_disturbances"] {
        assert_eq!(
            schema["properties"][list]["maxItems"], MAX_SCHEDULE_ENTRIES,
            "{list}"
        );
    }
}

/// `--error-format json`'s answer of a refusal: (exit code, field, kind).
fn refusal(args: &[&str], stdin: Option<&str>) -> (Option<i32>, String, String) {
    let mut all = vec!["--error-format", "json"];
    all.extend_from_slice(args);
    let out = aeroprop(&all, stdin);
    assert!(out.stdout.is_empty(), "{args:?} answered");
    let e: Value = serde_json::from_slice(&out.stderr).expect("a JSON error");
    (
        out.status.code(),
        e["field"].as_str().unwrap_or_default().to_string(),
        e["kind"].as_str().unwrap().to_string(),
    )
}

/// Refusals name the field to change: the trim's (not a gas-table quantity, not none), and a
/// truncated or trailing scenario's or ensemble spec's.
#[test]
fn refusals_name_the_field_to_change() {
    let point = |extra: &[&'static str]| {
        let mut args = vec!["trim", "--mach", "6", "--altitude-m", "24000"];
        args.extend_from_slice(extra);
        args
    };
    let case = |args: &[&str]| refusal(args, None);
    assert_eq!(
        case(&["trim", "--mach", "30", "--altitude-m", "24000"]),
        (Some(1), "mach".into(), "invalid-input".into())
    );
    for command in ["trim", "linearize"] {
        let (_, field, kind) = case(&[command, "--mach", "6", "--altitude-m", "86000"]);
        assert_eq!(
            (field.as_str(), kind.as_str()),
            ("altitude_m", "infeasible")
        );
    }
    assert_eq!(case(&point(&["--phi1", "1.9"])).1, "phi1");
    let spec = |text: &str| refusal(&["ensemble", "-"], Some(text)).1;
    assert_eq!(
        spec(r#"{"version":1,"base":{"preset":"fuel-step"},"swe"#),
        "ensemble"
    );
    assert_eq!(
        spec(r#"{"version":1,"base":{"initial":{"mach":5},"dur"#),
        "base"
    );
    assert_eq!(
        spec(r#"{"version":1,"base":{"initial":{"ma"#),
        "base.initial"
    );
    // A scenario cut short names the object it was cut in, not the previous object's member.
    let scenario = |text: &str| refusal(&["run", "-"], Some(text)).1;
    assert_eq!(
        scenario(r#"{"version":1,"initial":{"mach":5},"dur"#),
        "scenario"
    );
    assert_eq!(scenario(r#"{"version":1,"initial":{"ma"#), "initial");
    assert_eq!(
        scenario(r#"{"version":1,"initial":{"mach":5"#),
        "initial.mach"
    );
    assert_eq!(
        scenario(r#"{"version":1,"fuel_steps":[{"t_s":1},{"t_"#),
        "fuel_steps[1]"
    );
    assert_eq!(
        scenario(r#"{"version":1,"initial":{"mach":NaN}}"#),
        "initial.mach"
    );
    let whole = r#"{"version":1,"base":{"preset":"fuel-step"},"sweep":[{"path":"initial.mach","from":5,"to":6,"steps":2}]}"#;
    assert_eq!(spec(&format!("{whole} x")), "ensemble");
    assert_eq!(
        spec(
            r#"{"version":1,"base":{"version":1,"initial":{"mach":9,"altitude_m":24000,"phi1":0.3}},"sweep":[{"path":"initial.mach","from":5,"to":6,"steps":2}]}"#
        ),
        "base.initial.mach"
    );
}

/// Flags that do not apply are refused with the flag named, not ignored.
#[test]
fn flags_that_do_not_apply_are_refused() {
    let usage = |args: &[&str], flag: &str| {
        let out = aeroprop(args, None);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(flag) && err.contains("not a JSON object"),
            "{err}"
        );
    };
    let trim = ["trim", "--mach", "6", "--altitude-m", "24000"];
    usage(
        &[&trim[..], &["--atmosphere-params", "[0.5]"]].concat(),
        "--atmosphere-params",
    );
    let engine = [
        "engine",
        "--mach",
        "6",
        "--altitude-m",
        "24000",
        "--alpha-deg",
        "2",
        "--phi1",
        "0.3",
    ];
    usage(
        &[&engine[..], &["--engine-params", "[]"]].concat(),
        "--engine-params",
    );
    let map = ["map", "--mach", "6", "--altitude-m", "24000"];
    for (extra, flag) in [
        (&["--x-axis", "phi2", "--phi2", "3"][..], "--phi2"),
        (
            &["--x-axis", "phi2", "--alpha-deg", "0:4:3"][..],
            "--alpha-deg",
        ),
        (&["--alpha-at-deg", "2"][..], "--alpha-at-deg"),
        (&["--phi2-axis", "0:1:3"][..], "--phi2-axis"),
    ] {
        let (code, field, kind) = refusal(&[&map[..], extra].concat(), None);
        assert_eq!(
            (code, field.as_str(), kind.as_str()),
            (Some(1), flag, "invalid-input")
        );
    }
    let both = [&trim[..], &["--velocity-m-s", "1500"]].concat();
    assert_eq!(refusal(&both, None).1, "velocity_m_s");
}

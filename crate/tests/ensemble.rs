//! Ensembles: the statistics against SciPy and NumPy (tools/fixtures/make_ensemble_stats.py),
//! a sweep point equal to the single run of its scenario, zero-width dispersions giving
//! identical runs, and the same report for any number of threads and for shards merged.

mod common;

use aeroprop::ensemble::aggregate::{percentile, spearman, wilson};
use aeroprop::ensemble::{self, EnsembleSpec, Outcomes, Shard};
use aeroprop::sim::{presets, Model, Simulation};
use common::aeroprop;
use serde_json::Value;

const STATS: &str = include_str!("../../tools/fixtures/ensemble_stats.json");

fn stats() -> Value {
    serde_json::from_str(STATS).unwrap()
}

#[test]
fn wilson_intervals_are_scipys() {
    for case in stats()["wilson"].as_array().unwrap() {
        let (k, n) = (
            case["k"].as_u64().unwrap() as usize,
            case["n"].as_u64().unwrap() as usize,
        );
        let (p, [low, high]) = wilson(k, n);
        assert_eq!(p, k as f64 / n as f64);
        for (ours, theirs) in [(low, &case["low"]), (high, &case["high"])] {
            let theirs = theirs.as_f64().unwrap();
            assert!(
                (ours - theirs).abs() < 1e-12,
                "k {k} n {n}: {ours} vs {theirs}"
            );
        }
    }
}

#[test]
fn percentiles_are_numpys_linear_ones() {
    for case in stats()["percentiles"].as_array().unwrap() {
        let mut x: Vec<f64> = serde_json::from_value(case["values"].clone()).unwrap();
        x.sort_by(f64::total_cmp);
        for (key, p) in [("5", 0.05), ("50", 0.5), ("95", 0.95)] {
            let theirs = case[key].as_f64().unwrap();
            let ours = percentile(&x, p);
            assert!(
                common::close(ours, theirs, 1e-12, 1e-300) || ours == theirs,
                "n {} p{key}: {ours} vs {theirs}",
                x.len()
            );
        }
    }
}

#[test]
fn rank_correlations_are_scipys_spearmanr_ties_included() {
    for case in stats()["spearman"].as_array().unwrap() {
        let x: Vec<f64> = serde_json::from_value(case["x"].clone()).unwrap();
        let y: Vec<f64> = serde_json::from_value(case["y"].clone()).unwrap();
        let pairs: Vec<(f64, f64)> = x.into_iter().zip(y).collect();
        let theirs = case["rho"].as_f64().unwrap();
        let ours = spearman(&pairs).unwrap();
        assert!(
            common::close(ours, theirs, 1e-12, 1e-300) || ours == theirs,
            "n {}: {ours} vs {theirs}",
            pairs.len()
        );
    }
    assert_eq!(
        spearman(&[(1.0, 2.0), (1.0, 3.0)]),
        None,
        "an input that does not vary"
    );
}

fn spec(json: Value) -> EnsembleSpec {
    EnsembleSpec::from_json(&json.to_string()).unwrap()
}

/// A Monte Carlo spec of `runs` runs around the fuel-step preset, with these dispersions.
fn fuel_step_monte_carlo(runs: u64, seed: u64, dispersions: Value) -> Value {
    serde_json::json!({"version": 1, "base": {"preset": "fuel-step"},
        "monte_carlo": {"runs": runs, "seed": seed, "dispersions": dispersions}})
}

fn in_order(
    indices: &[usize],
    run: &(dyn Fn(usize) -> ensemble::RunRecord + Sync),
) -> Vec<ensemble::RunRecord> {
    indices.iter().map(|&i| run(i)).collect()
}

#[test]
fn a_sweep_point_is_the_single_run_of_its_scenario() {
    let s = spec(
        serde_json::json!({"version": 1, "base": {"preset": "elevator-disturbance"},
        "sweep": [{"path": "elevator_disturbances[0].delta_deg", "from": -4, "to": 4, "steps": 5}]}),
    );
    let report = ensemble::run_ensemble(&s, Shard::WHOLE, in_order).unwrap();
    assert_eq!(report.runs.len(), 5);
    let mut scenario = presets::preset("elevator-disturbance").unwrap();
    scenario.elevator_disturbances[0].delta_deg = 2.0; // point 3 of -4, -2, 0, 2, 4
    let sim = Simulation::new(&scenario).unwrap();
    let point = &report.runs[3];
    assert_eq!(point.inputs["elevator_disturbances[0].delta_deg"], 2.0);
    for run in sim.run_all() {
        let single = Outcomes::of(&run);
        assert_eq!(
            point.outcomes[&aeroprop::names::name(&run.model)],
            single,
            "{:?}",
            run.model
        );
    }
}

#[test]
fn zero_width_dispersions_give_identical_runs() {
    let s = spec(fuel_step_monte_carlo(
        4,
        3,
        serde_json::json!([
            {"path": "initial.phi1", "normal": {"mean": 0.33, "sd": 0}},
            {"path": "engine_params.combustion_efficiency", "uniform": {"low": 0.9, "high": 0.9}}]),
    ));
    let report = ensemble::run_ensemble(&s, Shard::WHOLE, in_order).unwrap();
    for run in &report.runs[1..] {
        assert_eq!(run.outcomes, report.runs[0].outcomes);
        assert_eq!(run.inputs, report.runs[0].inputs);
    }
    assert!(report.runs[0].error.is_none());
}

#[test]
fn bad_specs_are_refused_naming_the_field() {
    let refused = |json: Value| -> String {
        let s = EnsembleSpec::from_json(&json.to_string());
        let e = match s {
            Err(e) => e,
            Ok(s) => ensemble::run_ensemble(&s, Shard::WHOLE, in_order).unwrap_err(),
        };
        e.field().unwrap_or_default().to_string()
    };
    let base = serde_json::json!({"preset": "fuel-step"});
    assert_eq!(
        refused(
            serde_json::json!({"version": 1, "base": base, "sweep": [{"path": "initial.nope", "from": 0, "to": 1, "steps": 3}]})
        ),
        "sweep[0].path"
    );
    assert_eq!(
        refused(
            serde_json::json!({"version": 1, "base": base, "sweep": [{"path": "initial.mach", "from": 4, "to": 5, "steps": 0}]})
        ),
        "sweep[0].steps"
    );
    // Past the field's range (the one-d engine's inlet table ends at Mach 7): refused at the
    // end, not run as failed runs.
    assert_eq!(
        refused(
            serde_json::json!({"version": 1, "base": base, "sweep": [{"path": "initial.mach", "from": 5, "to": 8, "steps": 4}]})
        ),
        "sweep[0].to"
    );
    assert_eq!(
        refused(serde_json::json!({"version": 1, "base": base})),
        "ensemble"
    );
    assert_eq!(
        refused(
            serde_json::json!({"version": 2, "base": base, "sweep": [{"path": "initial.mach", "from": 4, "to": 5, "steps": 2}]})
        ),
        "version"
    );
    assert_eq!(
        refused(serde_json::json!({"version": 1, "base": {"preset": "nope"}, "sweep": []})),
        "base.preset"
    );
    assert_eq!(
        refused(
            serde_json::json!({"version": 1, "base": base, "monte_carlo": {"runs": 3, "seed": 1,
        "dispersions": [{"path": "initial.mach", "normal": {"mean": 6, "sd": -1}}]}})
        ),
        "monte_carlo.dispersions[0].normal.sd"
    );
    assert_eq!(
        refused(
            serde_json::json!({"version": 1, "base": base, "monte_carlo": {"runs": 0, "seed": 1, "dispersions": []}})
        ),
        "monte_carlo.runs"
    );
}

/// The CLI's answer for `args` on `spec` (stdin), as text.
fn cli(args: &[&str], input: &str) -> String {
    let out = aeroprop(args, Some(input));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn the_report_is_the_same_for_any_number_of_threads_and_for_merged_shards() {
    let spec = serde_json::json!({"version": 1, "base": {"preset": "critical-engine"},
        "monte_carlo": {"runs": 12, "seed": 11, "dispersions": [
            {"path": "initial.phi1", "normal": {"mean": 0.5, "sd": 0.03}},
            {"path": "elevator_disturbances[0].delta_deg", "log_normal": {"median": 1.0, "sigma": 0.5}}]}})
    .to_string();
    let one = cli(&["ensemble", "-", "--jobs", "1"], &spec);
    assert_eq!(cli(&["ensemble", "-", "--jobs", "2"], &spec), one);
    assert_eq!(cli(&["ensemble", "-", "--jobs", "4"], &spec), one);
    let dir = std::env::temp_dir().join(format!("aeroprop-shards-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut files = Vec::new();
    for k in 0..3 {
        let shard = format!("{k}/3");
        let path = dir.join(format!("shard{k}.json"));
        std::fs::write(&path, cli(&["ensemble", "-", "--shard", &shard], &spec)).unwrap();
        files.push(path.to_string_lossy().into_owned());
    }
    let mut args = vec!["ensemble-merge"];
    args.extend(files.iter().map(String::as_str));
    assert_eq!(cli(&args, ""), one, "three shards merged");
    // A shard missing is refused, not aggregated as if it were the whole.
    let out = aeroprop(&["ensemble-merge", &files[0], &files[1]], None);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("give every shard"));
    std::fs::remove_dir_all(&dir).ok();
    let report: Value = serde_json::from_str(&one).unwrap();
    assert_eq!(report["runs"].as_array().unwrap().len(), 12);
    let ci = &report["aggregates"]["coupled"]["p_unstart_ci95"];
    assert!(ci[0].as_f64().unwrap() <= ci[1].as_f64().unwrap());
}

/// The airframe factors of `vehicle_params` scale the loads they name and nothing else, and
/// the nominal factors leave the run bit for bit as it was (every preset's own tests pin that).
#[test]
fn vehicle_params_scale_the_loads_they_name() {
    use aeroprop::sim::scenario::VehicleScales;
    use aeroprop::vehicle::{State, Vehicle};
    let nominal = Vehicle::default();
    let scales = VehicleScales {
        lift_scale: 1.25,
        drag_scale: 0.8,
        moment_scale: 1.5,
        mass_scale: 1.1,
        inertia_scale: 0.9,
    };
    let scaled = Vehicle {
        params: scales.apply(&nominal.params),
        ..nominal
    };
    let x = State {
        velocity_m_s: 1800.0,
        alpha_rad: 0.04,
        altitude_m: 24_000.0,
        theta_rad: 0.04,
        q_rad_s: 0.0,
    };
    let (a, b) = (
        nominal.loads(&x, 0.1, 0.0).unwrap(),
        scaled.loads(&x, 0.1, 0.0).unwrap(),
    );
    let rel = common::relative_error;
    assert!(rel(b.lift_n_per_m, 1.25 * a.lift_n_per_m) < 1e-14);
    assert!(rel(b.drag_n_per_m, 0.8 * a.drag_n_per_m) < 1e-14);
    assert!(rel(b.aero_moment_nm_per_m, 1.5 * a.aero_moment_nm_per_m) < 1e-14);
    assert_eq!(b.dynamic_pressure_pa, a.dynamic_pressure_pa);
    assert!(
        rel(
            scaled.params.mass_kg_per_m,
            1.1 * nominal.params.mass_kg_per_m
        ) < 1e-15
    );
    assert!(
        rel(
            scaled.params.iyy_kg_m2_per_m,
            0.9 * nominal.params.iyy_kg_m2_per_m
        ) < 1e-15
    );
    assert_eq!(
        VehicleScales::default().apply(&nominal.params),
        nominal.params
    );
    // Out of range: refused at the field.
    let mut s = presets::preset("fuel-step").unwrap();
    s.vehicle_params.drag_scale = 3.0;
    let e = s.validate().unwrap_err();
    assert_eq!(e.field(), Some("vehicle_params.drag_scale"));
}

#[test]
fn atmosphere_departures_are_dispersed_within_their_ranges_and_reach_the_runs() {
    // A wide normal on the density factor (most of it outside 0.5..2) truncated to the range,
    // and a uniform temperature offset; each run equals the single run of its scenario.
    let s = spec(fuel_step_monte_carlo(
        6,
        5,
        serde_json::json!([
            {"path": "atmosphere_params.density_scale", "normal": {"mean": 1.0, "sd": 2.0}},
            {"path": "atmosphere_params.temperature_offset_k", "uniform": {"low": -10, "high": 10}}]),
    ));
    let report = ensemble::run_ensemble(&s, Shard::WHOLE, in_order).unwrap();
    for run in &report.runs {
        let density = run.inputs["atmosphere_params.density_scale"];
        let offset = run.inputs["atmosphere_params.temperature_offset_k"];
        assert!((0.5..=2.0).contains(&density), "{density}");
        assert!((-10.0..=10.0).contains(&offset), "{offset}");
        let mut scenario = presets::preset("fuel-step").unwrap();
        scenario.atmosphere_params.density_scale = density;
        scenario.atmosphere_params.temperature_offset_k = offset;
        let single = Simulation::new(&scenario).unwrap().run(Model::Coupled);
        assert_eq!(
            run.outcomes["coupled"],
            Outcomes::of(&single),
            "run {}",
            run.index
        );
    }
    let finals: Vec<f64> = report
        .runs
        .iter()
        .map(|r| r.outcomes["coupled"].final_mach)
        .collect();
    assert!(
        finals.windows(2).any(|w| w[0] != w[1]),
        "the air changes the flight"
    );
    // Out of range: refused at the field.
    let mut scenario = presets::preset("fuel-step").unwrap();
    scenario.atmosphere_params.temperature_offset_k = 60.0;
    let e = scenario.validate().unwrap_err();
    assert_eq!(e.field(), Some("atmosphere_params.temperature_offset_k"));
}

/// `ensemble-merge` on these reports (written to files): the error's field and message, or
/// the merged report.
fn merged(name: &str, reports: &[Value]) -> Result<Value, (String, String)> {
    let dir = std::env::temp_dir().join(format!("aeroprop-merge-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut args = vec![
        "--error-format".to_string(),
        "json".into(),
        "ensemble-merge".into(),
    ];
    for (k, report) in reports.iter().enumerate() {
        let path = dir.join(format!("r{k}.json"));
        std::fs::write(&path, report.to_string()).unwrap();
        args.push(path.to_string_lossy().into_owned());
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = aeroprop(&args, None);
    std::fs::remove_dir_all(&dir).ok();
    if out.status.success() {
        return Ok(serde_json::from_slice(&out.stdout).unwrap());
    }
    assert_eq!(out.status.code(), Some(1));
    let e: Value = serde_json::from_slice(&out.stderr).expect("a JSON error");
    assert_eq!(e["kind"], "invalid-input", "{e}");
    Err((
        e["field"].as_str().unwrap_or_default().to_string(),
        e["error"].as_str().unwrap().to_string(),
    ))
}

/// A 6-run sweep of the fuel-step preset's phi1, cut to 2 s (cheap), as shards of `n`.
fn shards(from: f64, n: usize) -> Vec<Value> {
    let spec = serde_json::json!({"version": 1,
        "base": {"version": 1, "duration_s": 2, "initial": {"mach": 6, "altitude_m": 24000, "phi1": 0.33}},
        "sweep": [{"path": "initial.phi1", "from": from, "to": from + 0.1, "steps": 6}]})
    .to_string();
    (0..n)
        .map(|k| {
            let shard = format!("{k}/{n}");
            serde_json::from_str(&cli(&["ensemble", "-", "--shard", &shard], &spec)).unwrap()
        })
        .collect()
}

/// The reproducers of merges that answered wrong with exit 0: each is refused naming the
/// report (its index and file) and the field.
#[test]
fn merge_refuses_what_is_not_one_ensemble() {
    let a = shards(0.3, 2);
    let whole = merged("whole", &a).unwrap();
    assert_eq!(whole["runs"].as_array().unwrap().len(), 6);
    assert_eq!(whole["total_runs"], 6);
    assert!(whole.get("shard").is_none());
    let refused = |name: &str, reports: &[Value]| merged(name, reports).unwrap_err();
    // Shards of two ensembles with the same run count.
    let b = shards(0.35, 2);
    let (field, message) = refused("mixed", &[a[0].clone(), b[1].clone()]);
    assert_eq!(field, "reports[1].spec");
    assert!(
        message.contains("r1.json") && message.contains("another ensemble"),
        "{message}"
    );
    // A run index edited to 17 in a 6-run ensemble (run 5 then missing).
    let mut edited = a[1].clone();
    edited["runs"][2]["index"] = 17.into();
    let (field, message) = refused("index", &[a[0].clone(), edited]);
    assert_eq!(field, "reports[1].runs[2].index");
    assert!(message.contains("17 is not a run"), "{message}");
    // An unknown model key.
    let mut third = a[0].clone();
    let outcomes = third["runs"][0]["outcomes"]["coupled"].clone();
    third["runs"][0]["outcomes"]["sideways"] = outcomes;
    let (field, _) = refused("model", &[third, a[1].clone()]);
    assert_eq!(field, "reports[0].runs[0].outcomes.sideways");
    // An unknown top-level field.
    let mut extra = a[0].clone();
    extra["note"] = "hi".into();
    let (field, message) = refused("field", &[extra, a[1].clone()]);
    assert!(field.starts_with("reports[0]"), "{field}");
    assert!(message.contains("unknown field `note`"), "{message}");
    // A relabelled shard.
    let mut relabelled = a[0].clone();
    relabelled["shard"] = "1/2".into();
    let (field, _) = refused("shard", &[relabelled, a[1].clone()]);
    assert_eq!(field, "reports[0].runs[0].index");
    // A zero-run report, alone and beside the shards.
    let mut empty = a[0].clone();
    empty["runs"] = serde_json::json!([]);
    empty["aggregates"] = serde_json::json!({});
    assert_eq!(refused("empty", &[empty.clone()]).0, "reports[0].runs");
    assert_eq!(
        refused("empty2", &[empty, a[1].clone()]).0,
        "reports[0].runs"
    );
    // Edited inputs or aggregates: not the runs of this ensemble.
    let mut inputs = a[0].clone();
    inputs["runs"][1]["inputs"]["initial.phi1"] = 0.5.into();
    assert_eq!(
        refused("inputs", &[inputs, a[1].clone()]).0,
        "reports[0].runs[1].inputs"
    );
    let mut aggregates = a[0].clone();
    aggregates["aggregates"]["coupled"]["unstarted"] = 9.into();
    assert_eq!(
        refused("aggregates", &[aggregates, a[1].clone()]).0,
        "reports[0].aggregates"
    );
    // A shard twice, one missing.
    let (field, message) = refused("twice", &[a[0].clone(), a[0].clone()]);
    assert_eq!(field, "reports[1].runs[0].index");
    assert!(message.contains("also in reports[0]"), "{message}");
    let (field, message) = refused("missing", &[a[0].clone()]);
    assert_eq!(field, "reports");
    assert!(message.contains("give every shard"), "{message}");
}

/// `--jobs` is bounded (10 000 threads took 110 s on a 6-run ensemble; 1e9 failed as an
/// internal error), refused at the flag.
#[test]
fn jobs_outside_the_cap_are_refused_at_the_flag() {
    let spec = serde_json::json!({"version": 1, "base": {"preset": "fuel-step"},
        "sweep": [{"path": "initial.phi1", "from": 0.3, "to": 0.35, "steps": 2}]})
    .to_string();
    for jobs in ["0", "257", "10000", "1000000000"] {
        let out = aeroprop(
            &["--error-format", "json", "ensemble", "-", "--jobs", jobs],
            Some(&spec),
        );
        assert_eq!(out.status.code(), Some(1), "--jobs {jobs}");
        let e: Value = serde_json::from_slice(&out.stderr).unwrap();
        assert_eq!(e["field"], "--jobs", "{e}");
        assert_eq!(e["kind"], "invalid-input");
        assert!(e["reason"].as_str().unwrap().contains("1 to 256"), "{e}");
    }
}

/// An ensemble's total work (runs x each run's work) is limited per process: the reproducer
/// (100 000 runs over a base at the scenario's budget, about 19 core-days) is refused saying
/// the total and what to change, and shards of it small enough are each accepted.
#[test]
fn an_ensembles_total_work_is_limited_per_process() {
    use aeroprop::ensemble::{PreparedEnsemble, MAX_ENSEMBLE_WORK};
    use aeroprop::sim::scenario::MAX_WORK;
    let at_budget = |runs: usize| {
        let mut base = serde_json::to_value(presets::preset("controller-check").unwrap()).unwrap();
        base["duration_s"] = 20.into();
        base["dt_s"] = 1e-4.into();
        base["sample_s"] = 20.into();
        serde_json::json!({"version": 1, "base": base, "monte_carlo": {"runs": runs, "seed": 1,
            "dispersions": [{"path": "initial.phi1", "normal": {"mean": 0.3, "sd": 0.01}}]}})
    };
    // The page's worker (one tab runs it all) is refused alike.
    let page = aeroprop::api::prepare_ensemble(&at_budget(100_000).to_string()).unwrap_err();
    assert_eq!(page.field(), Some("monte_carlo.runs"));
    let huge = spec(at_budget(100_000));
    let e = ensemble::run_ensemble(&huge, Shard::WHOLE, in_order).unwrap_err();
    assert_eq!(e.field(), Some("monte_carlo.runs"));
    let message = e.to_string();
    assert!(
        message.contains("100000 runs x 1.2e7") && message.contains("--shard"),
        "{message}"
    );
    let prepared = PreparedEnsemble::new(huge).unwrap();
    assert_eq!(prepared.work_per_run(), MAX_WORK);
    let per_process = (MAX_ENSEMBLE_WORK / MAX_WORK) as usize;
    assert!(prepared.check_work(per_process).is_ok());
    assert!(prepared.check_work(per_process + 1).is_err());
    let shard = Shard {
        index: 0,
        count: 100_000 / per_process,
    };
    assert!(prepared.check_work(shard.len_of(100_000)).is_ok());
    // A swept step counts at its smallest: the base's work is far below the budget, the
    // sweep's end at it.
    let mut swept = at_budget(1);
    swept["base"]["dt_s"] = 0.01.into();
    swept.as_object_mut().unwrap().remove("monte_carlo");
    swept["sweep"] = serde_json::json!([{"path": "dt_s", "from": 0.01, "to": 1e-4, "steps": 2}]);
    assert_eq!(
        PreparedEnsemble::new(spec(swept)).unwrap().work_per_run(),
        MAX_WORK
    );
}

/// The field a spec is refused at, and its message (a spec that is accepted fails the test).
fn refusal(json: Value) -> (String, String) {
    let e = match EnsembleSpec::from_json(&json.to_string()) {
        Err(e) => e,
        Ok(s) => match ensemble::PreparedEnsemble::new(s) {
            Err(e) => e,
            Ok(_) => panic!("accepted: {json}"),
        },
    };
    (e.field().unwrap_or_default().to_string(), e.to_string())
}

/// Specs whose every run failed (exit 0, `"aggregates": {}`) are refused when the spec is
/// checked, naming the axis, the dispersion or the base.
#[test]
fn specs_that_cannot_succeed_are_refused_when_checked() {
    let base = serde_json::json!({"preset": "fuel-step"});
    let sweep = |path: &str, from: f64, to: f64| {
        serde_json::json!({"version": 1, "base": base,
            "sweep": [{"path": path, "from": from, "to": to, "steps": 3}]})
    };
    // Integer fields: a count, a choice, the version.
    for path in [
        "engine_params.combustor_cells",
        "fuel_steps[0].stage",
        "version",
    ] {
        let (field, message) = refusal(sweep(path, 1.0, 2.0));
        assert_eq!(field, "sweep[0].path", "{path}");
        assert!(message.contains("whole number"), "{message}");
    }
    // A field swept over every double: refused at its range's end, not run as NaN points.
    let (field, _) = refusal(sweep("initial.mach", -1.7e308, 1.7e308));
    assert_eq!(field, "sweep[0].from");
    // A distribution whose mass lies outside the field's range, in plain words.
    let mc = |dispersion: Value| {
        serde_json::json!({"version": 1, "base": base,
            "monte_carlo": {"runs": 3, "seed": 1, "dispersions": [dispersion]}})
    };
    for distribution in [
        serde_json::json!({"normal": {"mean": 50, "sd": 1}}),
        serde_json::json!({"uniform": {"low": 3, "high": 400}}),
        serde_json::json!({"log_normal": {"median": 50, "sigma": 0.5}}),
        serde_json::json!({"normal": {"mean": -1, "sd": 0}}),
    ] {
        let mut d = distribution.clone();
        d["path"] = "initial.phi1".into();
        let (field, message) = refusal(mc(d));
        assert_eq!(field, "monte_carlo.dispersions[0]", "{distribution}");
        assert!(message.contains("initial.phi1's range [0, 2]"), "{message}");
        assert!(!message.contains("Some("), "{message}");
    }
    // Half the mass inside is enough.
    let half = mc(serde_json::json!({"path": "initial.phi1", "normal": {"mean": 0, "sd": 0.1}}));
    assert!(ensemble::PreparedEnsemble::new(spec(half)).is_ok());
    // A base that cannot trim (past the unstart boundary at a fixed fuel), and base errors
    // named within the base.
    let mut untrimmable = presets::preset("fuel-step").unwrap();
    untrimmable.initial.phi1 = 1.9;
    let unt = serde_json::json!({"version": 1, "base": untrimmable,
        "sweep": [{"path": "initial.altitude_m", "from": 24000, "to": 25000, "steps": 2}]});
    let (field, message) = refusal(unt);
    assert!(field.starts_with("base"), "{field}: {message}");
    let with_base = |base: Value| {
        serde_json::json!({"version": 1, "base": base,
            "sweep": [{"path": "initial.mach", "from": 5, "to": 6, "steps": 2}]})
    };
    let bad_mach =
        serde_json::json!({"version": 1, "initial": {"mach": 9, "altitude_m": 24000, "phi1": 0.3}});
    assert_eq!(refusal(with_base(bad_mach)).0, "base.initial.mach");
    assert_eq!(refusal(with_base(serde_json::json!([1, 2]))).0, "base");
    let (field, message) = refusal(with_base(serde_json::json!({"preset": 5})));
    assert_eq!(field, "base.preset");
    assert!(!message.contains("''"), "{message}");
}

/// Where runs fail anyway (here an altitude with no trim), the aggregates still give each
/// model's runs and failed runs.
#[test]
fn aggregates_count_failed_runs_per_model_when_every_run_fails() {
    let s = spec(
        serde_json::json!({"version": 1, "base": {"preset": "fuel-step"},
        "sweep": [{"path": "initial.altitude_m", "from": 45000, "to": 50000, "steps": 2}]}),
    );
    let report = ensemble::run_ensemble(&s, Shard::WHOLE, in_order).unwrap();
    assert!(
        report.runs.iter().all(|r| r.error.is_some()),
        "{:?}",
        report.runs
    );
    for model in ["coupled", "uncoupled"] {
        let a = &report.aggregates[model];
        assert_eq!((a.runs, a.failed_runs), (0, 2), "{model}");
        assert_eq!(a.p_unstart, None);
    }
}

/// A dispersion holds its path and exactly one distribution, each strict in its parameters
/// (`flatten` had let unknown keys through and used the first of two distributions).
#[test]
fn dispersions_are_strict() {
    let mc = |dispersion: Value| fuel_step_monte_carlo(3, 1, serde_json::json!([dispersion]));
    for (dispersion, needle) in [
        (
            serde_json::json!({"path": "initial.phi1", "normal": {"mean": 0.3, "sd": 0.01}, "k": 1}),
            "unknown field `k`",
        ),
        (
            serde_json::json!({"path": "initial.phi1", "normal": {"mean": 0.3, "sd": 0.01}, "weight": 2}),
            "unknown field `weight`",
        ),
        (
            serde_json::json!({"path": "initial.phi1", "normal": {"mean": 0.3, "sd": 0.01, "k": 1}}),
            "unknown field `k`",
        ),
        (
            serde_json::json!({"path": "initial.phi1", "normal": {"mean": 0.3, "sd": 0.01},
            "uniform": {"low": 0.2, "high": 0.4}}),
            "exactly one distribution",
        ),
        (
            serde_json::json!({"path": "initial.phi1"}),
            "exactly one distribution",
        ),
    ] {
        let (field, message) = refusal(mc(dispersion.clone()));
        assert!(
            field.starts_with("monte_carlo.dispersions[0]"),
            "{dispersion}: {field}"
        );
        assert!(message.contains(needle), "{dispersion}: {message}");
    }
    // The JSON form is unchanged: a spec reads back as itself.
    let one = mc(
        serde_json::json!({"path": "initial.phi1", "log_normal": {"median": 0.3, "sigma": 0.1}}),
    );
    assert_eq!(serde_json::to_value(spec(one.clone())).unwrap(), one);
}

/// A draw past the unstart boundary (the engine unstarted at the operating point, so no
/// started trim) is an unstart at t = 0, counted in p(unstart), not a failed run: the
/// reproducer, critical-engine with phi1 normal(0.56, 0.02), and a sweep across the boundary.
#[test]
fn a_draw_past_the_unstart_boundary_is_an_unstart_at_t0() {
    let mc = spec(
        serde_json::json!({"version": 1, "base": {"preset": "critical-engine"},
        "monte_carlo": {"runs": 9, "seed": 1, "dispersions": [
            {"path": "initial.phi1", "normal": {"mean": 0.56, "sd": 0.02}}]}}),
    );
    let sweep = spec(
        serde_json::json!({"version": 1, "base": {"preset": "fuel-step"},
        "sweep": [{"path": "initial.phi1", "from": 0.33, "to": 1.9, "steps": 2}]}),
    );
    for s in [mc, sweep] {
        let report = ensemble::run_ensemble(&s, Shard::WHOLE, in_order).unwrap();
        let at_t0: Vec<_> = report
            .runs
            .iter()
            .filter(|r| r.outcomes.values().all(|o| o.first_unstart_s == Some(0.0)))
            .collect();
        assert!(!at_t0.is_empty(), "{:?}", report.runs);
        for run in &at_t0 {
            assert!(run.error.is_none());
            for o in run.outcomes.values() {
                assert!(o.unstarted);
                let why = o.stopped.as_deref().unwrap();
                assert!(why.starts_with("unstarted at the operating point"), "{why}");
            }
        }
        for a in report.aggregates.values() {
            assert_eq!(a.failed_runs, 0);
            assert_eq!(a.runs, report.runs.len());
            assert!(a.unstarted >= at_t0.len());
            assert!(a.p_unstart.unwrap() > 0.0);
        }
    }
}

/// A seed the page cannot hold exactly (above 2^53 - 1: JSON.parse rounds 2^53 + 1 to 2^53) is
/// refused for both, so that a spec's draws are the same everywhere.
#[test]
fn seeds_are_limited_to_what_the_page_holds_exactly() {
    let with_seed = |seed: u64| {
        format!(
            r#"{{"version": 1, "base": {{"preset": "fuel-step"}}, "monte_carlo": {{"runs": 2,
            "seed": {seed}, "dispersions": [{{"path": "initial.phi1", "normal": {{"mean": 0.33, "sd": 0.01}}}}]}}}}"#
        )
    };
    for seed in [(1u64 << 53) + 1, u64::MAX] {
        let s = EnsembleSpec::from_json(&with_seed(seed)).unwrap();
        let e = ensemble::PreparedEnsemble::new(s).unwrap_err();
        assert_eq!(e.field(), Some("monte_carlo.seed"), "{seed}: {e}");
    }
    let largest = EnsembleSpec::from_json(&with_seed(ensemble::spec::MAX_SEED)).unwrap();
    assert!(ensemble::PreparedEnsemble::new(largest).is_ok());
}

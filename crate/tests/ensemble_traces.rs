//! The fan charts' traces and bands (crate/src/ensemble/traces.rs): resampling against the
//! run's own samples, bands against a straightforward computation (each point's values
//! gathered, sorted and interpolated here, independently of the core's loop), zero-width
//! dispersions collapsing the bands onto the one run's trace, runs that stop early leaving the
//! bands, and a prepared ensemble giving the records the one-off path gives.

mod common;

use aeroprop::ensemble::traces::{
    band, bands, grid, resample, run_traces, trace_offset, BAND_PERCENTILES, TRACE_MODELS,
    TRACE_POINTS, TRACE_SIGNALS,
};
use aeroprop::ensemble::{self, EnsembleSpec, PreparedEnsemble, Shard};
use aeroprop::sim::{presets, Simulation};
use serde_json::json;

fn prepared(spec: serde_json::Value) -> PreparedEnsemble {
    PreparedEnsemble::from_json(&spec.to_string()).unwrap()
}

#[test]
fn the_grid_spans_the_duration_and_resampling_hits_the_samples() {
    let g = grid(30.0);
    assert_eq!(g.len(), TRACE_POINTS);
    assert_eq!((g[0], g[TRACE_POINTS - 1]), (0.0, 30.0));
    // Samples every 0.05 s: grid point k (0.15 k s) is sample 3k, up to rounding of t.
    let scenario = presets::preset("fuel-step").unwrap();
    let run = &Simulation::new(&scenario).unwrap().run_all()[0];
    let alpha = resample(&run.columns.t_s, &run.columns.alpha_deg, &g);
    for (k, a) in alpha.iter().enumerate() {
        let sample = run.columns.alpha_deg[3 * k];
        assert!(
            (a - sample).abs() < 1e-9,
            "point {k}: {a} vs sample {sample}"
        );
    }
    // Linear between samples, NaN outside them.
    let t = [0.0, 1.0, 2.0];
    let v = [0.0, 10.0, 40.0];
    let out = resample(&t, &v, &[0.5, 1.5, 2.0, 2.5, -0.5]);
    assert_eq!(out[..3], [5.0, 25.0, 40.0]);
    assert!(out[3].is_nan() && out[4].is_nan());
}

/// The type-7 percentile, written out again: rank h = (n - 1) p, interpolated.
fn reference_percentile(values: &[f64], p: f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let h = (v.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    v[lo] + (h - lo as f64) * (v[hi] - v[lo])
}

#[test]
fn bands_are_the_percentiles_of_each_points_finite_values() {
    // Pseudo-random traces with gaps (a run that stopped, a model that computes nothing).
    let runs = 37;
    let points = 9;
    let mut next = common::uniform_sequence(12345);
    let traces: Vec<Vec<f64>> = (0..runs)
        .map(|r| {
            (0..points)
                .map(|k| {
                    if r % 5 == 0 && k > 5 {
                        f64::NAN
                    } else {
                        next() * 10.0 - 3.0
                    }
                })
                .collect()
        })
        .collect();
    let b = band(traces.iter().map(Vec::as_slice), points);
    for k in 0..points {
        let values: Vec<f64> = traces
            .iter()
            .map(|t| t[k])
            .filter(|v| v.is_finite())
            .collect();
        assert_eq!(b.flying[k], values.len(), "point {k}");
        for (j, &p) in BAND_PERCENTILES.iter().enumerate() {
            let theirs = reference_percentile(&values, p);
            assert!(
                (b.percentiles[j][k] - theirs).abs() <= 1e-12 * theirs.abs().max(1.0),
                "point {k} p {p}: {} vs {theirs}",
                b.percentiles[j][k]
            );
        }
    }
    // A point no run reaches has no band (NaN), and says so with its count.
    let none = band([[f64::NAN, 1.0].as_slice()], 2);
    assert_eq!(none.flying, vec![0, 1]);
    assert!(none
        .percentiles
        .iter()
        .all(|p| p[0].is_nan() && p[1] == 1.0));
}

#[test]
fn zero_width_monte_carlo_bands_collapse_onto_the_single_runs_trace() {
    let e = prepared(json!({"version": 1, "base": {"preset": "critical-engine"},
        "monte_carlo": {"runs": 3, "seed": 9, "dispersions": [
            {"path": "initial.phi1", "normal": {"mean": 0.56, "sd": 0}}]}}));
    let mut all = Vec::new();
    for i in 0..3 {
        let (record, trace) = e.run_traced(i);
        assert!(record.error.is_none());
        all.extend(trace);
    }
    let b = bands(&all, 3).unwrap();
    // The single run of the same scenario, resampled.
    let mut scenario = presets::preset("critical-engine").unwrap();
    scenario.initial.phi1 = 0.56;
    let single = run_traces(
        &Simulation::new(&scenario).unwrap().run_all(),
        e.trace_times(),
    );
    for m in 0..TRACE_MODELS.len() {
        for s in 0..TRACE_SIGNALS.len() {
            let trace = &single[trace_offset(m, s)..trace_offset(m, s) + TRACE_POINTS];
            for p in &b[m][s].percentiles {
                assert_eq!(p.as_slice(), trace, "model {m} {}", TRACE_SIGNALS[s]);
            }
            assert!(b[m][s].flying.iter().all(|&n| n == 3));
        }
    }
    assert!(
        bands(&all[1..], 3).is_err(),
        "a length that is not runs x TRACE_LEN"
    );
}

#[test]
fn a_run_that_stops_early_leaves_the_bands_where_it_stopped() {
    // fuel-step from Mach 6.9: the uncoupled run leaves the inlet table (Mach 7) at 25.11 s,
    // the coupled one flies on (aeroprop ensemble says so); the run from Mach 6 flies on too.
    let e = prepared(json!({"version": 1, "base": {"preset": "fuel-step"},
        "sweep": [{"path": "initial.mach", "from": 6.0, "to": 6.9, "steps": 2}]}));
    let (first, mut all) = e.run_traced(0);
    let (second, trace) = e.run_traced(1);
    all.extend(trace);
    assert!(first.outcomes.values().all(|o| o.stopped.is_none()));
    assert!(second.outcomes["coupled"].stopped.is_none());
    let stopped_s: f64 = second.outcomes["uncoupled"].stopped.as_ref().unwrap()
        ["stopped at t = ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let b = bands(&all, 2).unwrap();
    let times = e.trace_times();
    for s in 0..TRACE_SIGNALS.len() {
        assert!(
            b[0][s].flying.iter().all(|&n| n == 2),
            "coupled: both fly throughout"
        );
        for (k, &t) in times.iter().enumerate() {
            // The last sample is at or before the stop; the grid point after it has one run.
            let expected = if t <= stopped_s - 0.05 {
                2
            } else if t > stopped_s + 1e-9 {
                1
            } else {
                b[1][s].flying[k]
            };
            assert_eq!(
                b[1][s].flying[k], expected,
                "uncoupled {} at {t} s",
                TRACE_SIGNALS[s]
            );
            if expected == 1 {
                // The band is then the one run still flying.
                let only = all[trace_offset(1, s) + k];
                assert!(b[1][s].percentiles.iter().all(|p| p[k] == only));
            }
        }
    }
}

#[test]
fn a_prepared_ensemble_runs_each_member_as_the_report_does() {
    let text = json!({"version": 1, "base": {"preset": "critical-engine"},
        "monte_carlo": {"runs": 3, "seed": 4, "dispersions": [
            {"path": "initial.phi1", "normal": {"mean": 0.5, "sd": 0.02}},
            {"path": "vehicle_params.moment_scale", "uniform": {"low": 0.9, "high": 1.1}}]}});
    let spec = EnsembleSpec::from_json(&text.to_string()).unwrap();
    let report = ensemble::run_ensemble(&spec, Shard::WHOLE, |indices, run| {
        indices.iter().map(|&i| run(i)).collect()
    })
    .unwrap();
    let e = prepared(text);
    for record in &report.runs {
        assert_eq!(&e.run(record.index), record);
        assert_eq!(
            &e.run_traced(record.index).0,
            record,
            "traced: the same record"
        );
        // The run's scenario is the base with its inputs set.
        let scenario = e.scenario(record.index).unwrap();
        assert_eq!(scenario.initial.phi1, record.inputs["initial.phi1"]);
        assert_eq!(
            scenario.vehicle_params.moment_scale,
            record.inputs["vehicle_params.moment_scale"]
        );
    }
    assert_eq!(e.scenario(3).unwrap_err().field(), Some("index"));
}

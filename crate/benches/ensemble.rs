//! The ensemble benchmark of `./build.sh bench`: the 1 000-run Monte Carlo of
//! tests/bench/ensemble-spec.json (`critical-engine`, both models, the pitching moment dispersed
//! by 2 %) natively on a rayon pool of 1 and 2 threads, as `aeroprop ensemble --jobs N` runs it.
//!
//! Not a criterion benchmark: one ensemble takes seconds, and what matters is the wall time
//! against the time in the runs. Each run is timed where it runs, so the figures are
//! - the wall time of the whole ensemble (spec, runs, aggregates, the JSON report written);
//! - the parallel efficiency, wall(1) / (2 wall(2));
//! - the overhead outside the runs: wall - (sum of the run times) / threads, as a fraction.
//!
//! Prints one `name: value` line per figure; `BENCH_ENSEMBLE_JSON=path` also writes them as
//! JSON (the browser harness compares its own against them), `BENCH_ENSEMBLE_REPEATS` (2) the
//! number of ensembles per thread count (the fastest is kept).

use aeroprop::ensemble::{self, EnsembleSpec, RunRecord, Shard};
use rayon::prelude::*;
use std::sync::Mutex;
use std::time::{Duration, Instant};

const SPEC: &str = include_str!("../../tests/bench/ensemble-spec.json");

struct Timing {
    wall: Duration,
    in_runs: Duration,
}

/// One ensemble on `threads` threads: its wall time and the time spent inside the runs.
fn ensemble_on(threads: usize) -> Timing {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    let in_runs = Mutex::new(Duration::ZERO);
    let started = Instant::now();
    let spec = EnsembleSpec::from_json(SPEC).expect("the benchmark's spec");
    let report = ensemble::run_ensemble(&spec, Shard::WHOLE, |indices, run_one| {
        pool.install(|| {
            indices
                .par_iter()
                .map(|&i| {
                    let t = Instant::now();
                    let record: RunRecord = run_one(i);
                    *in_runs.lock().unwrap() += t.elapsed();
                    record
                })
                .collect()
        })
    })
    .expect("the benchmark's ensemble runs");
    let written = serde_json::to_string(&report).expect("a report");
    let wall = started.elapsed();
    assert!(written.len() > 1000 && report.runs.len() == 1000);
    Timing {
        wall,
        in_runs: in_runs.into_inner().unwrap(),
    }
}

fn main() {
    // `cargo bench` passes --bench (and any filter); this benchmark takes none.
    let repeats: usize = std::env::var("BENCH_ENSEMBLE_REPEATS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2);
    let mut figures = serde_json::Map::new();
    let mut walls = Vec::new();
    for threads in [1, 2] {
        let best = (0..repeats.max(1))
            .map(|_| ensemble_on(threads))
            .min_by_key(|t| t.wall)
            .unwrap();
        let wall_s = best.wall.as_secs_f64();
        let runs_s = best.in_runs.as_secs_f64() / threads as f64;
        let overhead = (wall_s - runs_s).max(0.0) / wall_s;
        println!(
            "native ensemble 1000 runs, {threads} job(s): {wall_s:.2} s, overhead {:.1} %",
            100.0 * overhead
        );
        figures.insert(format!("jobs_{threads}_wall_s"), wall_s.into());
        figures.insert(format!("jobs_{threads}_overhead"), overhead.into());
        walls.push(wall_s);
    }
    let efficiency = walls[0] / (2.0 * walls[1]);
    println!(
        "native ensemble parallel efficiency (2 jobs against 1): {:.0} %",
        100.0 * efficiency
    );
    figures.insert("efficiency".into(), efficiency.into());
    if let Ok(path) = std::env::var("BENCH_ENSEMBLE_JSON") {
        let text = serde_json::to_string_pretty(&figures).unwrap();
        std::fs::write(&path, text).expect("writing the figures");
    }
}

//! Costs of the work behind one re-plot of the page: trim, the Riccati solve, and
//! the full `fuel-step` preset with both models (30 s of flight, default step: trim, LQR
//! design and both runs, as `simulate` in the page).
//!
//!     cargo bench -p aeroprop --bench simulation

use aeroprop::control::{linearize, lqr, riccati, LqrWeights};
use aeroprop::engine::Scramjet;
use aeroprop::sim::{presets, Simulation};
use aeroprop::vehicle::{trim, TrimKind, Vehicle};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::{DMatrix, DVector};

#[path = "../tests/common/care_cases.rs"]
mod care_cases;
#[path = "../tests/common/trim_request.rs"]
mod trim_request;
use trim_request::trim_request;

fn bench(c: &mut Criterion) {
    let vehicle = Vehicle::default();
    let engine = Scramjet::default();
    // As `Simulation::new` uses it: the march grid built once.
    let engine = engine.prepare().unwrap();
    let request = trim_request(6.0, 24_000.0, TrimKind::Full, 0.33);
    c.bench_function("trim full, one-d engine (Mach 6, 24 km)", |b| {
        b.iter(|| trim(&vehicle, &engine, black_box(&request)).unwrap())
    });

    let t = trim(&vehicle, &engine, &request).unwrap();
    let lin = linearize(&vehicle, &engine, &t).unwrap();
    let limit = vehicle.params.elevator_limit_rad;
    c.bench_function(
        "LQR design (Riccati, 5-state augmented design model)",
        |bench| {
            bench.iter(|| lqr::design(black_box(&lin), &t, &LqrWeights::default(), limit).unwrap())
        },
    );
    let (a, b_aug) = lqr::augment(&lin);
    let q = DMatrix::from_diagonal(&DVector::from_row_slice(&[0.0, 0.0, 1.0, 0.0, 1.0, 1.0]));
    let r = DMatrix::from_element(1, 1, 1.0);
    c.bench_function("riccati 6-state augmented aircraft, unscaled", |bench| {
        bench.iter(|| riccati::solve_care(black_box(&a), &b_aug, &q, &r))
    });

    // The worst case the `lqr` size cap admits (as tests/riccati.rs): 50 states, every mode
    // unstable, 50 inputs.
    let (a, b) = care_cases::worst_case_at_the_size_cap();
    let identity = DMatrix::identity(riccati::MAX_DIMENSION, riccati::MAX_DIMENSION);
    c.bench_function("riccati worst case at the size cap (n = m = 50)", |bench| {
        bench.iter(|| riccati::solve_care(black_box(&a), &b, &identity, &identity).unwrap())
    });

    let scenario = presets::preset("fuel-step").unwrap();
    c.bench_function("fuel-step preset, both models (30 s, dt 0.01 s)", |bench| {
        bench.iter(|| {
            let sim = Simulation::new(black_box(&scenario)).unwrap();
            sim.run_all()
        })
    });
    // The acceleration with and without the engine protection: what the regulator costs a run
    // (the unprotected run unstarts and runs its unstarted engine from 27 s).
    for name in ["acceleration", "acceleration-protected"] {
        let scenario = presets::preset(name).unwrap();
        c.bench_function(&format!("{name} preset, both models (45 s)"), |bench| {
            bench.iter(|| {
                let sim = Simulation::new(black_box(&scenario)).unwrap();
                sim.run_all()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Cost of one quasi-steady engine evaluation, the figure that sets how live the coupled
//! simulation can be (the time loop evaluates an engine prepared once per run, every step
//! through transients and every few steps in cruise; the target is under 20 us natively).
//!
//!     cargo bench -p aeroprop --bench engine

use aeroprop::engine::{FlightCondition, Fuel, Mode, Scramjet};
use aeroprop::physics::atmosphere::Atmosphere;
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn flight(mach: f64, altitude_m: f64, alpha_deg: f64) -> FlightCondition {
    FlightCondition::new(Atmosphere::Us76, mach, altitude_m, alpha_deg.to_radians()).unwrap()
}

fn bench(c: &mut Criterion) {
    let engine = Scramjet::default();
    let prepared = engine.prepare().unwrap();
    let cases = [
        (
            "scram (Mach 6, 24 km, phi1 0.31)",
            flight(6.0, 24_000.0, 2.3),
            0.31,
            Mode::Scram,
        ),
        (
            "ram (Mach 5, 22 km, phi1 0.56)",
            flight(5.0, 22_000.0, 2.2),
            0.56,
            Mode::Ram,
        ),
        (
            "unstarted (Mach 5, 22 km, phi1 0.65)",
            flight(5.0, 22_000.0, 2.2),
            0.65,
            Mode::Unstarted,
        ),
    ];
    for (name, f, phi1, mode) in cases {
        let fuel = Fuel { phi1, phi2: 0.0 };
        let r = prepared.evaluate(&f, fuel, false).unwrap();
        assert_eq!(
            r.propulsion.mode, mode,
            "{name}: the benchmark must exercise its mode"
        );
        assert_eq!(
            r,
            engine.prepare().unwrap().evaluate(&f, fuel, false).unwrap()
        );
        c.bench_function(&format!("evaluate {name}"), |b| {
            b.iter(|| {
                prepared
                    .evaluate(black_box(&f), black_box(fuel), false)
                    .unwrap()
            })
        });
        c.bench_function(&format!("evaluate_with_profile {name}"), |b| {
            b.iter(|| {
                prepared
                    .evaluate_with_profile(black_box(&f), black_box(fuel), false)
                    .unwrap()
            })
        });
    }
    // A single evaluation outside a time loop (trim, the CLI) also builds the march grid.
    let (f, fuel) = (
        cases[0].1,
        Fuel {
            phi1: 0.31,
            phi2: 0.0,
        },
    );
    c.bench_function("evaluate scram, unprepared engine", |b| {
        b.iter(|| {
            engine
                .prepare()
                .unwrap()
                .evaluate(black_box(&f), black_box(fuel), false)
                .unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Cost of one quasi-steady engine evaluation, the figure that sets how live the coupled
//! simulation can be (the time loop calls `evaluate` at every step).
//!
//!     cargo bench -p aeroprop --bench engine

use aeroprop::atmosphere::Atmosphere;
use aeroprop::engine::{FlightCondition, Fuel, Mode, Scramjet};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn flight(mach: f64, altitude_m: f64, alpha_deg: f64) -> FlightCondition {
    let air = Atmosphere::Us76.at(altitude_m).unwrap();
    FlightCondition {
        mach,
        velocity_m_s: mach * air.speed_of_sound_m_s,
        altitude_m,
        alpha_rad: alpha_deg.to_radians(),
        air,
    }
}

fn bench(c: &mut Criterion) {
    let engine = Scramjet::default();
    let cases = [
        (
            "ram (Mach 5, 22 km, phi1 0.56)",
            flight(5.0, 22_000.0, 2.2),
            0.56,
            Mode::Ram,
        ),
        (
            "scram (Mach 6, 24 km, phi1 0.31)",
            flight(6.0, 24_000.0, 2.3),
            0.31,
            Mode::Scram,
        ),
    ];
    for (name, f, phi1, mode) in cases {
        let fuel = Fuel { phi1, phi2: 0.0 };
        let r = engine.evaluate(&f, fuel, false).unwrap();
        assert_eq!(
            r.propulsion.mode, mode,
            "{name}: the benchmark must exercise its mode"
        );
        c.bench_function(&format!("evaluate {name}"), |b| {
            b.iter(|| {
                engine
                    .evaluate(black_box(&f), black_box(fuel), false)
                    .unwrap()
            })
        });
        c.bench_function(&format!("evaluate_with_profile {name}"), |b| {
            b.iter(|| {
                engine
                    .evaluate_with_profile(black_box(&f), black_box(fuel), false)
                    .unwrap()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

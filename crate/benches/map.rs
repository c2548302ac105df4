//! Cost of the operability map the page redraws when the flight condition changes:
//! the default grid (alpha -2..8 deg by 21, phi1 0..1 by 41) and the bisected boundary.
//!
//!     cargo bench -p aeroprop --bench map

use aeroprop::engine::operability::{operability_map, MapRequest};
use aeroprop::engine::Scramjet;
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let engine = Scramjet::default();
    let request = MapRequest::at(5.0, 22_000.0, aeroprop::vehicle::ALPHA_ENVELOPE_DEG);
    c.bench_function("operability map 21 x 41 + boundary (Mach 5, 22 km)", |b| {
        b.iter(|| operability_map(&engine, black_box(&request)).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

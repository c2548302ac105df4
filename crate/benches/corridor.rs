//! Cost of the default flight corridor (Mach 4:7:13 by 30:110:9 kPa, level flight: 117 cells
//! and their bisected boundaries), on one thread and on every core.
//!
//!     cargo bench -p aeroprop --bench corridor

use aeroprop::api::{corridor, CorridorQuery};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let query = CorridorQuery::default();
    let mut group = c.benchmark_group("default corridor");
    group.sample_size(10);
    for jobs in [1, 2] {
        group.bench_function(format!("{jobs} thread(s)"), |b| {
            b.iter(|| corridor(black_box(&query), Some(jobs)).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

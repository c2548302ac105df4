//! Riccati problems shared by the tests (riccati.rs) and the benchmarks (benches/simulation.rs),
//! included by each with `#[path]`, so that the case a test proves solvable is the case the
//! bench times.

use nalgebra::DMatrix;

/// A and B of the worst case the `lqr` size cap admits: random entries (a fixed linear
/// congruential sequence), A shifted so that every eigenvalue lies in the right half plane,
/// B square (as many inputs as states).
pub fn worst_case_at_the_size_cap() -> (DMatrix<f64>, DMatrix<f64>) {
    let n = aeroprop::control::riccati::MAX_DIMENSION;
    let mut state = 7u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut a = DMatrix::from_fn(n, n, |_, _| next());
    for i in 0..n {
        a[(i, i)] += 8.0;
    }
    let b = DMatrix::from_fn(n, n, |_, _| next());
    (a, b)
}

//! Riccati problems shared by the tests (riccati.rs) and the benchmarks (benches/simulation.rs),
//! included by each with `#[path]`, so that the case a test proves solvable is the case the
//! bench times; and the pseudo-random sequence they and other tests draw from (re-exported by
//! `common`).

use nalgebra::DMatrix;

/// Pseudo-random numbers in [0, 1) from `seed`: a fixed linear congruential sequence (Knuth's
/// MMIX constants, the top 53 bits), the same on every machine.
pub fn uniform_sequence(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A and B of the worst case the `lqr` size cap admits: random entries
/// ([`uniform_sequence`]), A shifted so that every eigenvalue lies in the right half plane,
/// B square (as many inputs as states).
pub fn worst_case_at_the_size_cap() -> (DMatrix<f64>, DMatrix<f64>) {
    let n = aeroprop::control::riccati::MAX_DIMENSION;
    let mut uniform = uniform_sequence(7);
    let mut next = || uniform() - 0.5;
    let mut a = DMatrix::from_fn(n, n, |_, _| next());
    for i in 0..n {
        a[(i, i)] += 8.0;
    }
    let b = DMatrix::from_fn(n, n, |_, _| next());
    (a, b)
}

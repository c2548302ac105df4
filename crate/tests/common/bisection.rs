//! Bisection on a bracket, for the tests that find a boundary by halving (an altitude of given
//! pressure, the fuel at which the inlet unstarts). Standalone, so that a test crate can include
//! it with `#[path]` without the rest of `common`.
#![allow(dead_code)]

/// When a bisection stops.
#[derive(Debug, Clone, Copy)]
pub enum Stop {
    /// Once the bracket is no wider than this.
    Width(f64),
    /// After this many halvings.
    Steps(usize),
}

/// The bracket `(lo, hi)` halved at its midpoint until `stop`: the low end moves up to a
/// midpoint where `below` holds, the high end down to one where it does not.
pub fn bisect(lo: f64, hi: f64, stop: Stop, mut below: impl FnMut(f64) -> bool) -> (f64, f64) {
    let (mut lo, mut hi) = (lo, hi);
    let mut steps = 0;
    while match stop {
        Stop::Width(width) => hi - lo > width,
        Stop::Steps(n) => steps < n,
    } {
        let mid = 0.5 * (lo + hi);
        if below(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
        steps += 1;
    }
    (lo, hi)
}

/// The midpoint of a bracket.
pub fn midpoint((lo, hi): (f64, f64)) -> f64 {
    0.5 * (lo + hi)
}

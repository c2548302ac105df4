//! How close a computed number is to its reference, one measure for every test that compares
//! with independent truth: the error relative to the reference (`want`), not to the larger of
//! the two, so that a tolerance reads as "this fraction of the published value".

/// |got - want| relative to the reference `want`. A zero reference is met only by zero: its
/// magnitude counts as 1e-300, so that 0 against 0 is no error rather than NaN.
pub fn relative_error(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs().max(1e-300)
}

/// Whether `got` is within `tol` of the reference `want`, relative to it, with |want| counted
/// as at least `floor` (an absolute tolerance of `tol * floor` near zero):
/// |got - want| <= tol * max(|want|, floor).
pub fn close(got: f64, want: f64, tol: f64, floor: f64) -> bool {
    (got - want).abs() <= tol * want.abs().max(floor)
}

/// The largest relative difference of two columns of the same length, where neither is the
/// reference: each |x - y| against the larger magnitude of the pair, at least `floor`. Every
/// number must be finite.
pub fn largest_relative_difference(a: &[f64], b: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            assert!(x.is_finite() && y.is_finite(), "{x} against {y}");
            (x - y).abs() / x.abs().max(y.abs()).max(floor)
        })
        .fold(0.0, f64::max)
}

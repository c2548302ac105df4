//! The shared one-variable solvers: a bracketed root finder, a safeguarded Newton iteration,
//! a clamped secant iteration and a bisection on a predicate, each with its tolerance and
//! iteration cap in the signature, each returning an error that says what did not converge
//! rather than a value returned quietly. [`super::linalg`] holds the iterative linear algebra
//! (real Schur form, eigenvalues, Lyapunov equations) on the same terms.

use crate::error::Error;

/// Tolerance and iteration cap of an iterative solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Converged when the bracket (or the step) is below `relative` times |x| plus `absolute`.
    pub relative: f64,
    pub absolute: f64,
    pub max_iterations: usize,
}

impl Tolerance {
    pub const fn new(relative: f64, absolute: f64, max_iterations: usize) -> Self {
        Tolerance {
            relative,
            absolute,
            max_iterations,
        }
    }

    fn width(&self, x: f64) -> f64 {
        self.relative * x.abs() + self.absolute
    }
}

/// Root of `f` on [a, b] where f(a) and f(b) have opposite signs (or one is zero), by the
/// Illinois variant of false position: superlinear on smooth functions, never leaves the
/// bracket. `what` names the solve in the error.
pub fn bracketed_root(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    tol: Tolerance,
    what: &str,
) -> Result<f64, Error> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a), f(b));
    bracketed_root_from(&mut f, (&mut a, &mut fa), (&mut b, &mut fb), tol, what)
}

/// As [`bracketed_root`] with f(a) and f(b) already known.
pub fn bracketed_root_with(
    mut f: impl FnMut(f64) -> f64,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    tol: Tolerance,
    what: &str,
) -> Result<f64, Error> {
    let (mut a, mut fa, mut b, mut fb) = (a, fa, b, fb);
    bracketed_root_from(&mut f, (&mut a, &mut fa), (&mut b, &mut fb), tol, what)
}

fn bracketed_root_from(
    f: &mut impl FnMut(f64) -> f64,
    (a, fa): (&mut f64, &mut f64),
    (b, fb): (&mut f64, &mut f64),
    tol: Tolerance,
    what: &str,
) -> Result<f64, Error> {
    if !(fa.is_finite() && fb.is_finite()) {
        return Err(Error::NoConvergence {
            what: what.into(),
            detail: format!("not finite at the ends of [{a}, {b}]: {fa}, {fb}"),
        });
    }
    if *fa == 0.0 {
        return Ok(*a);
    }
    if *fb == 0.0 {
        return Ok(*b);
    }
    if (*fa > 0.0) == (*fb > 0.0) {
        return Err(Error::NoConvergence {
            what: what.into(),
            detail: format!("no sign change on [{a}, {b}] ({fa:.3e}, {fb:.3e})"),
        });
    }
    let mut side = 0i8;
    for _ in 0..tol.max_iterations {
        let x = (*a * *fb - *b * *fa) / (*fb - *fa);
        let x = if x.is_finite() && x > a.min(*b) && x < a.max(*b) {
            x
        } else {
            0.5 * (*a + *b)
        };
        let fx = f(x);
        if !fx.is_finite() {
            return Err(Error::NoConvergence {
                what: what.into(),
                detail: format!("not finite at x = {x}"),
            });
        }
        if fx == 0.0 {
            return Ok(x);
        }
        if (fx > 0.0) == (*fb > 0.0) {
            *b = x;
            *fb = fx;
            if side == -1 {
                *fa *= 0.5;
            }
            side = -1;
        } else {
            *a = x;
            *fa = fx;
            if side == 1 {
                *fb *= 0.5;
            }
            side = 1;
        }
        if (*b - *a).abs() <= tol.width(x) {
            return Ok(if fa.abs() < fb.abs() { *a } else { *b });
        }
    }
    Err(Error::NoConvergence {
        what: what.into(),
        detail: format!(
            "bracket [{a}, {b}] still wider than the tolerance after {} iterations",
            tol.max_iterations
        ),
    })
}

/// Root of f in [lo, hi] by Newton's method from x0, f given as x -> (f(x), f'(x)); a step that
/// would leave the bracket the root is known to lie in (tightened as the iterates' signs tell)
/// is replaced by bisection. Converged when a step is below the tolerance. `f(lo)` and `f(hi)`
/// need not be evaluated: the bracket only safeguards.
pub fn newton(
    mut f: impl FnMut(f64) -> (f64, f64),
    x0: f64,
    lo: f64,
    hi: f64,
    tol: Tolerance,
    what: &str,
) -> Result<f64, Error> {
    let (mut lo, mut hi) = (lo, hi);
    let mut x = x0.clamp(lo, hi);
    let mut last = (f64::NAN, 0.0);
    for _ in 0..tol.max_iterations {
        let (fx, slope) = f(x);
        if !(fx.is_finite() && slope.is_finite()) {
            return Err(Error::NoConvergence {
                what: what.into(),
                detail: format!("not finite at x = {x}"),
            });
        }
        if fx == 0.0 {
            return Ok(x);
        }
        // Tighten the bracket on the side the sign of the slope says the root is not.
        if (fx > 0.0) == (slope > 0.0) {
            hi = x;
        } else {
            lo = x;
        }
        let step = fx / slope;
        let next = if slope != 0.0 && x - step >= lo && x - step <= hi {
            x - step
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= tol.width(next) {
            return Ok(next);
        }
        last = (x, fx);
        x = next;
    }
    Err(Error::NoConvergence {
        what: what.into(),
        detail: format!(
            "{} Newton steps, last at x = {} (residual {:.3e})",
            tol.max_iterations, last.0, last.1
        ),
    })
}

/// Root of f by the secant method from (x0, f(x0)) and (x1, f(x1)), every iterate clamped to
/// [lo, hi]. Converged when a step is below the tolerance: the step's end is returned. A root
/// beyond a bound gives that bound (the step from it is clamped back onto it, a step of zero),
/// so a caller that needs an interior root checks for the bounds. Errors: a non-finite f, equal
/// values of f at two distinct iterates (a flat secant), the cap reached.
pub fn secant(
    mut f: impl FnMut(f64) -> f64,
    (x0, f0): (f64, f64),
    (x1, f1): (f64, f64),
    (lo, hi): (f64, f64),
    tol: Tolerance,
    what: &str,
) -> Result<f64, Error> {
    let (mut x0, mut f0, mut x1, mut f1) = (x0, f0, x1, f1);
    for _ in 0..tol.max_iterations {
        if !(f0.is_finite() && f1.is_finite()) {
            return Err(Error::NoConvergence {
                what: what.into(),
                detail: format!("not finite at x = {x0} or {x1}"),
            });
        }
        let x2 = if f1 != f0 {
            (x1 - f1 * (x1 - x0) / (f1 - f0)).clamp(lo, hi)
        } else if (x1 - x0).abs() <= tol.width(x1) {
            x1
        } else {
            return Err(Error::NoConvergence {
                what: what.into(),
                detail: format!("equal values {f1:.3e} at x = {x0} and {x1}"),
            });
        };
        if (x2 - x1).abs() <= tol.width(x2) {
            return Ok(x2);
        }
        (x0, f0) = (x1, f1);
        x1 = x2;
        f1 = f(x1);
    }
    Err(Error::NoConvergence {
        what: what.into(),
        detail: format!(
            "{} secant steps, last at x = {x1} (residual {f1:.3e})",
            tol.max_iterations
        ),
    })
}

/// Where a predicate that is false at `lo` and true at `hi` changes, by bisection: the last
/// bracket (false end, true end), no wider than the tolerance (taken at its midpoint). The
/// caller evaluates the ends. Error if the cap is reached first.
pub fn bisect(
    mut is_past: impl FnMut(f64) -> bool,
    lo: f64,
    hi: f64,
    tol: Tolerance,
    what: &str,
) -> Result<(f64, f64), Error> {
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..=tol.max_iterations {
        let mid = 0.5 * (lo + hi);
        if (hi - lo).abs() <= tol.width(mid) {
            return Ok((lo, hi));
        }
        if !mid.is_finite() {
            break;
        }
        if is_past(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Err(Error::NoConvergence {
        what: what.into(),
        detail: format!(
            "the bracket [{lo}, {hi}] is still wider than the tolerance after {} bisections",
            tol.max_iterations
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIGHT: Tolerance = Tolerance::new(1e-14, 0.0, 100);

    #[test]
    fn the_bracketed_root_finds_cube_roots_and_refuses_no_sign_change() {
        for c in [0.5_f64, 2.0, 27.0, 1e6] {
            let x = bracketed_root(|x| x * x * x - c, 0.0, c.max(1.0), TIGHT, "cube root").unwrap();
            assert!((x - f64::cbrt(c)).abs() < 1e-13 * x, "{c}: {x}");
        }
        let err = bracketed_root(|x| x * x + 1.0, -1.0, 1.0, TIGHT, "no root").unwrap_err();
        assert!(err.to_string().contains("no sign change"), "{err}");
    }

    #[test]
    fn newton_converges_quadratically_and_says_when_it_does_not() {
        let mut steps = 0;
        let x = newton(
            |x| {
                steps += 1;
                (x * x - 2.0, 2.0 * x)
            },
            1.0,
            0.0,
            2.0,
            TIGHT,
            "sqrt 2",
        )
        .unwrap();
        assert!((x - 2f64.sqrt()).abs() < 1e-15);
        assert!(steps <= 7, "{steps} steps");
        let capped = Tolerance::new(1e-15, 0.0, 2);
        let err = newton(|x| (x * x - 2.0, 2.0 * x), 1.0, 0.0, 2.0, capped, "sqrt 2");
        assert!(err
            .unwrap_err()
            .to_string()
            .contains("sqrt 2 did not converge"));
    }

    #[test]
    fn the_secant_finds_roots_and_stops_at_a_bound_beyond_which_the_root_lies() {
        let f = |x: f64| x * x * x - 2.0;
        let cbrt2 = |tolerance| {
            secant(
                f,
                (1.0, f(1.0)),
                (1.5, f(1.5)),
                (0.0, 3.0),
                tolerance,
                "cbrt 2",
            )
        };
        let x = cbrt2(TIGHT).unwrap();
        assert!((x - 2f64.cbrt()).abs() < 1e-14);
        // Root at -1, interval [0, 3]: the bound.
        let g = |x: f64| -x - 1.0;
        let x = secant(
            g,
            (2.0, g(2.0)),
            (1.0, g(1.0)),
            (0.0, 3.0),
            TIGHT,
            "floored",
        )
        .unwrap();
        assert_eq!(x, 0.0);
        let err = cbrt2(Tolerance::new(1e-15, 0.0, 2));
        assert!(err
            .unwrap_err()
            .to_string()
            .contains("cbrt 2 did not converge"));
        let err = secant(|_| 1.0, (1.0, 1.0), (2.0, 1.0), (0.0, 3.0), TIGHT, "flat");
        assert!(err.unwrap_err().to_string().contains("equal values"));
    }

    #[test]
    fn bisection_brackets_the_change_of_a_predicate_and_counts_its_steps() {
        let mut calls = 0;
        let (lo, hi) = bisect(
            |x| {
                calls += 1;
                x > 0.3
            },
            0.0,
            1.0,
            Tolerance::new(0.0, 2f64.powi(-40), 40),
            "step",
        )
        .unwrap();
        assert_eq!(calls, 40);
        assert!(lo <= 0.3 && hi > 0.3 && hi - lo == 2f64.powi(-40));
        let err = bisect(
            |x| x > 0.3,
            0.0,
            1.0,
            Tolerance::new(0.0, 1e-9, 10),
            "short",
        );
        assert!(err
            .unwrap_err()
            .to_string()
            .contains("short did not converge"));
    }
}

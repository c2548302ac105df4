//! The shared one-variable solvers: a bracketed root finder and a safeguarded Newton iteration,
//! each with its tolerance and iteration cap in the signature, each returning an error that
//! says what did not converge rather than a value returned quietly.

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
}

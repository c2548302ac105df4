//! Derivatives of the margin and the thrust with respect to one input, by finite differences
//! that never straddle the unstart boundary (docs/engine.md, "How far to trust the margin").
//!
//! The margin is the lower of two parts, each smooth where the flow keeps its regime; the
//! derivative reported is the governing part's, each part differenced on its own (the lower of
//! two smooth functions has a kink where they cross, which a stencil over both would smear).
//! The values differenced are the started solution's, unclipped: clipping at 0 and 1 would
//! put a kink at the boundary. The stencil is central when both neighbours lie on the base
//! point's side of the unstart boundary; otherwise it is one-sided (second order, three
//! points) on that side, and with the step halved until it fits. Nor does a stencil straddle
//! a known kink of the model (the inlet table's nodes in Mach and alpha, where its bilinear
//! interpolation changes slope): the step is cut to the distance to the kink, and at a kink
//! itself the difference is forward, the side an accelerating or pitching-up vehicle moves to
//! (at Mach 5, the critical point's Mach, d margin / d Mach is +3.2 forward and +3.6 backward).

use super::isolator::{MarginLimit, MarginParts};
use crate::error::Error;
use serde::Serialize;

/// What one evaluation gives the differences.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub margins: MarginParts,
    /// The started solution's thrust, N/m.
    pub thrust_n_per_m: f64,
    /// The started solution holds (the margin is not negative).
    pub started: bool,
}

/// Which points a derivative was taken from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Stencil {
    /// (f(x + h) - f(x - h)) / 2h.
    Central,
    /// (-3 f(x) + 4 f(x + h) - f(x + 2h)) / 2h: the minus side crosses the boundary or leaves
    /// the input's range.
    Forward,
    /// The mirror of `Forward`.
    Backward,
}

/// The derivatives of the margin (its governing part) and of the thrust, per unit of the
/// input, with its parts' and how they were taken.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct Sensitivity {
    pub d_margin: f64,
    pub d_thrust_N_per_m: f64,
    pub d_margin_length: f64,
    pub d_margin_pressure: f64,
    /// The step used, in the input's unit.
    pub step: f64,
    pub stencil: Stencil,
}

/// Halvings of the step tried before giving up on a side.
const HALVINGS: usize = 6;

/// Closer than this (relative to the step) to a kink, the base point is on it.
const ON_KINK: f64 = 1e-9;

/// The derivatives at `base` along one input: `eval(delta)` evaluates the input moved by
/// `delta` (`Ok(None)` when that lies outside the input's range). `step` is the first step;
/// `kinks` are the input's offsets from the base point where the model's slope changes.
pub fn differentiate(
    base: &Sample,
    step: f64,
    kinks: &[f64],
    eval: impl Fn(f64) -> Result<Option<Sample>, Error>,
) -> Result<Sensitivity, Error> {
    let on_kink = kinks.iter().any(|k| k.abs() <= ON_KINK * step);
    // A neighbour counts when it exists, lies on the base point's side of the boundary and,
    // at a kink, on its upper side.
    let same_side = |delta: f64| -> Result<Option<Sample>, Error> {
        if on_kink && delta < 0.0 {
            return Ok(None);
        }
        Ok(eval(delta)?.filter(|s| s.started == base.started))
    };
    // Off a kink, the stencil (up to two steps on one side) stays short of it.
    let nearest = kinks
        .iter()
        .map(|k| k.abs())
        .filter(|&k| k > ON_KINK * step)
        .fold(f64::INFINITY, f64::min);
    let mut h = step.min(0.5 * nearest);
    for _ in 0..=HALVINGS {
        let (plus, minus) = (same_side(h)?, same_side(-h)?);
        let taken = match (plus, minus) {
            (Some(p), Some(m)) => Some((Stencil::Central, [m, *base, p], 2.0 * h)),
            (Some(p), None) => same_side(2.0 * h)?.map(|p2| (Stencil::Forward, [*base, p, p2], h)),
            (None, Some(m)) => {
                same_side(-2.0 * h)?.map(|m2| (Stencil::Backward, [m2, m, *base], h))
            }
            (None, None) => None,
        };
        if let Some((stencil, points, span)) = taken {
            return Ok(derivatives(base, stencil, &points, span, h));
        }
        h *= 0.5;
    }
    Err(Error::NoConvergence {
        what: "sensitivity".into(),
        detail: format!(
            "no step down to {h:.3e} keeps a stencil on the base point's side of the unstart \
             boundary"
        ),
    })
}

fn derivatives(base: &Sample, stencil: Stencil, p: &[Sample; 3], span: f64, h: f64) -> Sensitivity {
    let d = |f: fn(&Sample) -> f64| match stencil {
        Stencil::Central => (f(&p[2]) - f(&p[0])) / span,
        Stencil::Forward => (-3.0 * f(&p[0]) + 4.0 * f(&p[1]) - f(&p[2])) / (2.0 * h),
        Stencil::Backward => (3.0 * f(&p[2]) - 4.0 * f(&p[1]) + f(&p[0])) / (2.0 * h),
    };
    let d_length = d(|s| s.margins.length);
    let d_pressure = d(|s| s.margins.pressure);
    let d_margin = match base.margins.governing().1 {
        MarginLimit::Length => d_length,
        MarginLimit::Pressure => d_pressure,
    };
    Sensitivity {
        d_margin,
        d_thrust_N_per_m: d(|s| s.thrust_n_per_m),
        d_margin_length: d_length,
        d_margin_pressure: d_pressure,
        step: h,
        stencil,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A margin that falls linearly to an unstart at x = 1 (a jump in the unstarted
    /// continuation beyond), thrust quadratic: the stencil stays on the started side and is
    /// exact for both.
    fn sample(x: f64) -> Sample {
        let length = 1.0 - x;
        Sample {
            margins: MarginParts {
                length: if x > 1.0 { length - 0.3 } else { length },
                pressure: 2.0 - x,
            },
            thrust_n_per_m: x * x,
            started: x <= 1.0,
        }
    }

    #[test]
    fn a_stencil_never_straddles_the_boundary_and_is_exact_on_polynomials() {
        for x in [0.5, 0.995, 1.0] {
            let s = differentiate(&sample(x), 0.01, &[], |d| Ok(Some(sample(x + d)))).unwrap();
            assert!((s.d_margin + 1.0).abs() < 1e-9, "{x}: {s:?}");
            assert!((s.d_thrust_N_per_m - 2.0 * x).abs() < 1e-9, "{x}: {s:?}");
            let expected = if x < 0.99 {
                Stencil::Central
            } else {
                Stencil::Backward
            };
            assert_eq!(s.stencil, expected, "{x}");
        }
        // An input at the end of its range: one-sided from inside it.
        let s = differentiate(&sample(0.0), 0.01, &[], |d| {
            Ok((d >= 0.0).then(|| sample(d)))
        })
        .unwrap();
        assert_eq!(s.stencil, Stencil::Forward);
        assert!((s.d_thrust_N_per_m).abs() < 1e-9);
    }

    /// |x - 0.5| has a kink at 0.5: on it the derivative is the upper side's, and near it the
    /// step stays short of it.
    #[test]
    fn a_stencil_never_straddles_a_kink() {
        let v = |x: f64| Sample {
            margins: MarginParts {
                length: (x - 0.5).abs(),
                pressure: 2.0,
            },
            thrust_n_per_m: 0.0,
            started: true,
        };
        for (x, slope) in [(0.5, 1.0), (0.495, -1.0), (0.505, 1.0)] {
            let s = differentiate(&v(x), 0.01, &[0.5 - x], |d| Ok(Some(v(x + d)))).unwrap();
            assert!((s.d_margin - slope).abs() < 1e-9, "{x}: {s:?}");
        }
    }
}

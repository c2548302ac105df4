//! Step 3 of the method: the existence checks (PBH rank tests of stabilisability and
//! detectability), and the error of a solve that fails once they have passed.

use super::balance::PlantCoordinates;
use super::decompositions::{eigenvalues, format_complex, svd, symmetric_eigen};
use crate::error::Error;
use nalgebra::{Complex, DMatrix};

/// Eigenvalues of A with Re >= -this * ||A~||_F are treated as not asymptotically stable. Generous,
/// because a Jordan block on the imaginary axis is computed only to about sqrt(eps) ||A||.
const MARGIN_TOL: f64 = 1e-7;
/// PBH: a mode is uncontrollable / unobservable when the smallest singular value is below this
/// fraction of ||A~||_F (eigenvalues are computed to about eps cond(lambda) ||A||).
const PBH_TOL: f64 = 1e-8;
/// Eigenvalues of Q~ below this fraction of the largest one count as zero in Q^1/2.
const WEIGHT_RANK_TOL: f64 = 1e-12;

/// The eigenvalues of A~ that are not safely in the open left half plane (one of each
/// conjugate pair), with the norm the PBH tests measure against.
fn unstable_modes(a: &DMatrix<f64>) -> Result<(Vec<Complex<f64>>, f64), Error> {
    let size = if a.norm() > 0.0 { a.norm() } else { 1.0 };
    let modes = eigenvalues(a, "A")?
        .into_iter()
        .filter(|z| z.re >= -MARGIN_TOL * size && z.im >= 0.0)
        .collect();
    Ok((modes, size))
}

/// Smallest singular value of [A - lambda I, W] (controllability, `stacked = false`) or
/// [A - lambda I; W] (observability, `stacked = true`), in complex arithmetic.
pub(super) fn pbh_sigma_min(
    a: &DMatrix<f64>,
    lambda: Complex<f64>,
    w: &DMatrix<f64>,
    stacked: bool,
) -> Result<f64, Error> {
    let n = a.nrows();
    let shifted = DMatrix::from_fn(n, n, |i, j| {
        Complex::from(a[(i, j)]) - if i == j { lambda } else { 0.0.into() }
    });
    let w = w.map(Complex::from);
    let m = if stacked {
        DMatrix::from_fn(n + w.nrows(), n, |i, j| {
            if i < n {
                shifted[(i, j)]
            } else {
                w[(i - n, j)]
            }
        })
    } else {
        DMatrix::from_fn(n, n + w.ncols(), |i, j| {
            if j < n {
                shifted[(i, j)]
            } else {
                w[(i, j - n)]
            }
        })
    };
    let svd = svd(m, false, "PBH rank test")?;
    Ok(svd.singular_values.min())
}

/// PBH test on the unstable modes: each must be controllable from B (columns of Bl, which span
/// the same space, each normalised to ||A~||_F so that input units do not matter).
pub(super) fn check_stabilisable(s: &PlantCoordinates) -> Result<(), Error> {
    let (modes, size) = unstable_modes(&s.a)?;
    let mut b = s.bl.clone();
    for mut col in b.column_iter_mut() {
        let norm = col.norm();
        if norm > 0.0 {
            col.scale_mut(size / norm);
        }
    }
    for lambda in modes {
        let sigma = pbh_sigma_min(&s.a, lambda, &b, false)? / size;
        if sigma <= PBH_TOL {
            return Err(Error::NoStabilisingSolution(format!(
                "(A, B) is not stabilisable: the open-loop eigenvalue {} is not controllable \
                 from B (PBH test: smallest singular value of [A - lambda I, B] is {sigma:.2e} \
                 of ||A||, at most {PBH_TOL:.0e})",
                format_complex(lambda)
            )));
        }
    }
    Ok(())
}

/// PBH test on the unstable modes: each must be seen by the weight, [A - lambda I; Q^1/2] of full
/// column rank, with Q^1/2 represented by the eigenvectors of Q~ with non-negligible eigenvalues
/// (same row space), scaled to ||A~||_F.
pub(super) fn check_detectable(s: &PlantCoordinates) -> Result<(), Error> {
    let (modes, size) = unstable_modes(&s.a)?;
    let eig = symmetric_eigen("Q", &s.q)?;
    let max = eig.eigenvalues.max();
    let rows: Vec<_> = (0..s.q.nrows())
        .filter(|&i| max > 0.0 && eig.eigenvalues[i] > WEIGHT_RANK_TOL * max)
        .map(|i| eig.eigenvectors.column(i).transpose() * size)
        .collect();
    let c = if rows.is_empty() {
        DMatrix::zeros(0, s.q.nrows())
    } else {
        DMatrix::from_rows(&rows)
    };
    for lambda in modes {
        let sigma = pbh_sigma_min(&s.a, lambda, &c, true)? / size;
        if sigma <= PBH_TOL {
            return Err(Error::NoStabilisingSolution(format!(
                "(A, Q) is not detectable: the open-loop eigenvalue {} is not weighted by Q \
                 (PBH test: smallest singular value of [A - lambda I; Q^1/2] is {sigma:.2e} of \
                 ||A||, at most {PBH_TOL:.0e}); give that mode a positive weight",
                format_complex(lambda)
            )));
        }
    }
    Ok(())
}

/// The error of a failed solve after the existence checks passed: the solution should exist,
/// so the failure is one of double precision (or of a problem within the tests' tolerance of
/// one with no solution). The spread of the real parts of H's eigenvalues (the closed-loop time
/// scales and their mirror images) says why; weights of very different size widen it. The
/// failure keeps its kind: a computed closed loop that is not stable is still "no stabilising
/// solution".
pub(super) fn numerical_failure(h: &DMatrix<f64>, failure: Error) -> Error {
    let spread = match eigenvalues(h, "the Hamiltonian matrix") {
        Ok(eig) if !eig.is_empty() => {
            let re = eig.iter().map(|z| z.re.abs());
            let (low, high) = re.fold((f64::INFINITY, 0.0f64), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            });
            format!("; the Hamiltonian's eigenvalues have |Re| from {low:.1e} to {high:.1e}")
        }
        _ => String::new(),
    };
    let (inner, unstable) = match failure {
        Error::NoStabilisingSolution(why) => (why, true),
        Error::NoConvergence { what, detail } => {
            (format!("{what} did not converge: {detail}"), false)
        }
        other => (other.to_string(), false),
    };
    let why = format!(
        "(A, B) passes the stabilisability test and (A, Q) the detectability test (to \
         {PBH_TOL:.0e} of ||A||), so the stabilising solution should exist, but it cannot be \
         computed in double precision: {inner}{spread}. Bring the sizes of Q and R closer \
         together, weight the modes the input barely reaches less, or rescale the states"
    );
    if unstable {
        Error::NoStabilisingSolution(why)
    } else {
        Error::NoConvergence {
            what: "the Riccati solver".into(),
            detail: why,
        }
    }
}

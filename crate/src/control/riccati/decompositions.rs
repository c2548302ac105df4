//! The decompositions the solver runs, each with an iteration cap and refusing non-finite
//! numbers (nalgebra's SVD would panic sorting a NaN), and the solver's overflow error.

use crate::error::Error;
use crate::numerics::linalg::{self, sort_eigenvalues};
use nalgebra::{Complex, ComplexField, DMatrix, Dyn, SymmetricEigen, SVD};

pub(super) fn all_finite<T: ComplexField>(x: &DMatrix<T>) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// The error of a number that overflowed (or became NaN) inside the solver.
pub(super) fn overflow(at: &str) -> Error {
    Error::NoConvergence {
        what: "the Riccati solver".into(),
        detail: format!(
            "{at} is not finite (overflow): the problem is too badly scaled for double \
             precision (B tiny against A and R?); rescale the states or inputs"
        ),
    }
}

/// SVD that refuses non-finite input and output instead of panicking: nalgebra's `try_new`
/// sorts the singular values with `partial_cmp(..).expect(..)`, which panics on NaN; the
/// unordered form does not sort, and callers here need only min, max and `solve`.
pub(super) fn svd<T: ComplexField<RealField = f64>>(
    x: DMatrix<T>,
    vectors: bool,
    what: &str,
) -> Result<SVD<T, Dyn, Dyn>, Error> {
    if !all_finite(&x) {
        return Err(overflow(&format!("the matrix of the {what}")));
    }
    let cap = iteration_cap(x.nrows().max(x.ncols()));
    let svd = SVD::try_new_unordered(x, vectors, vectors, f64::EPSILON, cap).ok_or_else(|| {
        Error::NoConvergence {
            what: what.into(),
            detail: "SVD iteration reached its cap".into(),
        }
    })?;
    if svd.singular_values.iter().all(|v| v.is_finite()) {
        Ok(svd)
    } else {
        Err(overflow(&format!("a singular value in the {what}")))
    }
}

pub(super) fn symmetric_eigen(
    name: &str,
    x: &DMatrix<f64>,
) -> Result<SymmetricEigen<f64, Dyn>, Error> {
    if !all_finite(x) {
        return Err(overflow(name));
    }
    let eig = SymmetricEigen::try_new(x.clone(), f64::EPSILON, iteration_cap(x.nrows()))
        .ok_or_else(|| Error::NoConvergence {
            what: format!("symmetric eigenvalues of {name}"),
            detail: "QR iteration reached its cap".into(),
        })?;
    if eig.eigenvalues.iter().all(|v| v.is_finite()) && all_finite(&eig.eigenvectors) {
        Ok(eig)
    } else {
        Err(overflow(&format!("an eigenvalue of {name}")))
    }
}

/// Iteration cap for nalgebra's SVD and symmetric eigen iterations (generous: LAPACK needs
/// about 30 per eigenvalue).
pub(super) fn iteration_cap(n: usize) -> usize {
    1000 + 100 * n
}

/// Eigenvalues of a real square matrix ([`linalg::real_schur`]), sorted as in `linearize`; a
/// non-finite matrix or eigenvalue is this solver's overflow error, with its advice.
pub(super) fn eigenvalues(x: &DMatrix<f64>, what: &str) -> Result<Vec<Complex<f64>>, Error> {
    if !all_finite(x) {
        return Err(overflow(what));
    }
    let (_, t) = linalg::real_schur(x, what)?;
    let mut eig = linalg::schur_eigenvalues(&t);
    if eig.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(overflow(&format!("an eigenvalue of {what}")));
    }
    sort_eigenvalues(&mut eig);
    Ok(eig)
}

/// "re + im i" with six decimals, or three significant digits for tiny nonzero parts.
pub(super) fn format_complex(z: Complex<f64>) -> String {
    let part = |x: f64| {
        if x == 0.0 || x.abs() >= 1e-3 {
            format!("{:.6}", x.abs())
        } else {
            format!("{:.3e}", x.abs())
        }
    };
    let re_sign = if z.re < 0.0 { "-" } else { "" };
    let im_sign = if z.im < 0.0 { '-' } else { '+' };
    format!("{re_sign}{} {im_sign} {}i", part(z.re), part(z.im))
}

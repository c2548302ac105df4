//! Step 1 of the method: the problem validated (shapes, sizes, finiteness, magnitudes,
//! symmetry, definiteness) and the residual of a candidate solution.

use super::decompositions::symmetric_eigen;
use crate::error::Error;
use nalgebra::{Cholesky, DMatrix, Dyn};

/// Largest number of states (n) and of inputs (m) accepted. The cost grows as n^4 (a PBH test
/// per unstable mode); at this size the worst case takes about 0.06 s natively.
pub const MAX_DIMENSION: usize = 50;
/// Largest magnitude of an entry of A, B, Q or R. Well inside the range where the squares and
/// products the solver forms (G = B R^-1 B' up to MAX_ENTRY^3 / eps, norms of H) stay finite.
pub const MAX_ENTRY: f64 = 1e12;
/// Smallest diagonal entry of R: with R's condition below 1/(m eps), this bounds R^-1 and so G.
pub const MIN_R_DIAGONAL: f64 = 1e-12;
/// Symmetry tolerance on Q and R, relative to their largest entry (input written by hand or
/// computed, so symmetric to rounding; anything worse is a mistake worth reporting).
const SYMMETRY_TOL: f64 = 1e-10;
/// Q may have eigenvalues down to -this * max|eig(Q)| (rounding of a singular PSD weight).
const PSD_TOL: f64 = 1e-12;

/// A validated problem: Q symmetrised, R factored, Bl = B L^-T so that G = Bl Bl'.
pub(super) struct Problem {
    pub(super) a: DMatrix<f64>,
    pub(super) b: DMatrix<f64>,
    pub(super) q: DMatrix<f64>,
    pub(super) bl: DMatrix<f64>,
    pub(super) r_chol: Cholesky<f64, Dyn>,
}

impl Problem {
    pub(super) fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> Result<Self, Error> {
        let (n, m) = (a.nrows(), b.ncols());
        if n == 0 || m == 0 {
            return Err(Error::invalid(
                "A, B",
                "need at least one state and one input",
            ));
        }
        if n > MAX_DIMENSION {
            return Err(Error::invalid(
                "A",
                format!("has {n} states: at most {MAX_DIMENSION} are accepted (n from 1 to {MAX_DIMENSION})"),
            ));
        }
        if m > MAX_DIMENSION {
            return Err(Error::invalid(
                "B",
                format!("has {m} inputs (columns): at most {MAX_DIMENSION} are accepted (m from 1 to {MAX_DIMENSION})"),
            ));
        }
        check_shape("A", a, n, n)?;
        check_shape("B", b, n, m)?;
        check_shape("Q", q, n, n)?;
        check_shape("R", r, m, m)?;
        for (name, x) in [("A", a), ("B", b), ("Q", q), ("R", r)] {
            check_finite(name, x)?;
            check_magnitude(name, x)?;
        }
        if let Some(i) = r.diagonal().iter().position(|&v| v < MIN_R_DIAGONAL) {
            return Err(Error::invalid(
                "R",
                format!(
                    "diagonal entry ({0}, {0}) = {1:e} is below {MIN_R_DIAGONAL:e}: R's diagonal \
                     must lie in [{MIN_R_DIAGONAL:e}, {MAX_ENTRY:e}]",
                    i + 1,
                    r[(i, i)]
                ),
            ));
        }
        let q = symmetric("Q", q)?;
        let r = symmetric("R", r)?;
        check_psd(&q)?;
        let r_chol = positive_definite_factor(&r)?;
        // Bl' = L^-1 B'; L is well conditioned enough for this after the eigenvalue check.
        let bl = r_chol
            .l()
            .solve_lower_triangular(&b.transpose())
            .ok_or_else(|| Error::invalid("R", "Cholesky factor is singular"))?
            .transpose();
        Ok(Problem {
            a: a.clone(),
            b: b.clone(),
            q,
            bl,
            r_chol,
        })
    }
}

pub(super) fn check_shape(
    name: &str,
    x: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), Error> {
    if x.shape() == (rows, cols) {
        Ok(())
    } else {
        Err(Error::invalid(
            name,
            format!(
                "is {}x{}, expected {rows}x{cols} (A n x n, B n x m, Q n x n, R m x m)",
                x.nrows(),
                x.ncols()
            ),
        ))
    }
}

pub(super) fn check_finite(name: &str, x: &DMatrix<f64>) -> Result<(), Error> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::invalid(
            name,
            format!(
                "entry ({}, {}) is not finite",
                i % x.nrows() + 1,
                i / x.nrows() + 1
            ),
        )),
    }
}

/// Every entry within [-MAX_ENTRY, MAX_ENTRY] (NaN already refused by `check_finite`).
fn check_magnitude(name: &str, x: &DMatrix<f64>) -> Result<(), Error> {
    match x.iter().position(|v| v.abs() > MAX_ENTRY) {
        None => Ok(()),
        Some(i) => Err(Error::invalid(
            name,
            format!(
                "entry ({}, {}) = {:e} is outside [-{MAX_ENTRY:e}, {MAX_ENTRY:e}], the range of \
                 entries of A, B, Q and R (rescale the states, inputs or weights)",
                i % x.nrows() + 1,
                i / x.nrows() + 1,
                x[i]
            ),
        )),
    }
}

/// Checks symmetry to SYMMETRY_TOL and returns the exactly symmetric part.
fn symmetric(name: &str, x: &DMatrix<f64>) -> Result<DMatrix<f64>, Error> {
    let asym = (x - x.transpose()).amax();
    if asym > SYMMETRY_TOL * x.amax() {
        return Err(Error::invalid(
            name,
            format!("is not symmetric (max |x_ij - x_ji| = {asym:.3e})"),
        ));
    }
    Ok((x + x.transpose()) * 0.5)
}

fn check_psd(q: &DMatrix<f64>) -> Result<(), Error> {
    let eig = symmetric_eigen("Q", q)?.eigenvalues;
    let (min, max_abs) = (eig.min(), eig.amax());
    if min < -PSD_TOL * max_abs {
        return Err(Error::invalid(
            "Q",
            format!("is not positive semidefinite (eigenvalue {min:.6e})"),
        ));
    }
    Ok(())
}

/// R must be positive definite with a condition number below 1/(m eps); otherwise R^-1 is noise.
fn positive_definite_factor(r: &DMatrix<f64>) -> Result<Cholesky<f64, Dyn>, Error> {
    let eig = symmetric_eigen("R", r)?.eigenvalues;
    let (min, max) = (eig.min(), eig.max());
    if min <= r.nrows() as f64 * f64::EPSILON * max || max <= 0.0 {
        return Err(Error::invalid(
            "R",
            format!("is not positive definite (eigenvalues from {min:.6e} to {max:.6e})"),
        ));
    }
    Cholesky::new(r.clone()).ok_or_else(|| Error::invalid("R", "is not positive definite"))
}

/// Residual matrix Q + PA + A'P - (P Bl)(P Bl)' (G = Bl Bl') and its relative size. PA + A'P is
/// formed as X + X' so that the residual is exactly symmetric.
pub(super) fn residual(
    a: &DMatrix<f64>,
    bl: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> (DMatrix<f64>, f64) {
    let pa = p * a;
    let pbl = p * bl;
    let pgp = &pbl * pbl.transpose();
    let res = q + &pa + pa.transpose() - &pgp;
    let scale = q.norm() + 2.0 * pa.norm() + pgp.norm();
    let rel = if scale > 0.0 {
        res.norm() / scale
    } else {
        res.norm()
    };
    (res, rel)
}

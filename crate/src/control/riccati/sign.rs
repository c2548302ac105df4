//! Steps 4 to 6 of the method: the matrix sign function of the Hamiltonian, the solution from
//! its stable invariant subspace, the Newton-Kleinman refinement and the closed loop's check.

use super::balance::Scaled;
use super::decompositions::{all_finite, eigenvalues, format_complex, overflow, svd};
use super::problem::residual;
use crate::error::Error;
use crate::numerics::linalg;
use crate::numerics::math;
use nalgebra::{Complex, DMatrix};

/// Sign iteration: converged when a step changes Z by less than this (relative, Frobenius).
const SIGN_TOL: f64 = 1e-12;
const MAX_SIGN_STEPS: usize = 100;
const MAX_NEWTON_STEPS: usize = 8;
/// The least-squares system for P~ is singular (no graph subspace) below this condition.
const GRAPH_RCOND: f64 = 1e-14;

/// sign(H) by the scaled Newton iteration. Determinant scaling speeds up the early steps and is
/// turned off near convergence, where it would spoil the quadratic rate. The iteration stops at
/// SIGN_TOL or when rounding stops it from improving.
pub(super) fn matrix_sign(h: &DMatrix<f64>) -> Result<DMatrix<f64>, Error> {
    let nn = h.nrows() as f64;
    let mut z = h.clone();
    let (mut scaling, mut previous) = (true, f64::INFINITY);
    for _ in 0..MAX_SIGN_STEPS {
        let lu = z.clone().lu();
        let log_det: f64 = lu.u().diagonal().iter().map(|u| math::ln(u.abs())).sum();
        let inverse = lu
            .try_inverse()
            .filter(|inv| inv.iter().all(|v| v.is_finite()) && log_det.is_finite())
            .ok_or_else(|| {
                Error::NoStabilisingSolution(
                    "the Hamiltonian matrix is singular (eigenvalue 0 on the imaginary axis)"
                        .into(),
                )
            })?;
        let c = if scaling {
            math::exp(log_det / nn)
        } else {
            1.0
        };
        let next = hamiltonian_part(&((&z / c + inverse * c) * 0.5));
        let change = (&next - &z).norm() / next.norm();
        if !change.is_finite() {
            return Err(overflow("the matrix sign iteration"));
        }
        z = next;
        if change <= SIGN_TOL || (change < 1e-6 && change > 0.5 * previous) {
            return Ok(z);
        }
        scaling = scaling && change > 1e-2;
        previous = change;
    }
    Err(Error::NoConvergence {
        what: "the matrix sign iteration".into(),
        detail: format!(
            "{MAX_SIGN_STEPS} steps did not reach the sign of the Hamiltonian: some of its \
             eigenvalues are too close to the imaginary axis for its norm"
        ),
    })
}

/// Nearest Hamiltonian matrix [[E, F], [G, -E']] with F, G symmetric: removes the rounding drift
/// of the sign iteration from the structure that the solution relies on.
fn hamiltonian_part(z: &DMatrix<f64>) -> DMatrix<f64> {
    let n = z.nrows() / 2;
    let e = (z.view((0, 0), (n, n)) - z.view((n, n), (n, n)).transpose()) * 0.5;
    let f = z.view((0, n), (n, n));
    let g = z.view((n, 0), (n, n));
    let mut out = DMatrix::zeros(2 * n, 2 * n);
    out.view_mut((0, 0), (n, n)).copy_from(&e);
    out.view_mut((n, n), (n, n)).copy_from(&(-e.transpose()));
    out.view_mut((0, n), (n, n))
        .copy_from(&((f + f.transpose()) * 0.5));
    out.view_mut((n, 0), (n, n))
        .copy_from(&((g + g.transpose()) * 0.5));
    out
}

/// P~ from S = sign(H~): [S12; S22 + I] P~ = -[S11 + I; S21], solved by SVD; a rank-deficient
/// system means the stable subspace is not the graph of any P.
pub(super) fn graph_solution(s: &DMatrix<f64>) -> Result<DMatrix<f64>, Error> {
    let n = s.nrows() / 2;
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = s.columns(n, n).clone_owned();
    let mut rhs = -s.columns(0, n).clone_owned();
    let mut lower = lhs.view_mut((n, 0), (n, n));
    lower += &eye;
    let mut upper = rhs.view_mut((0, 0), (n, n));
    upper -= &eye;
    let svd = svd(lhs, true, "stable invariant subspace")?;
    let sv = &svd.singular_values;
    if sv.min() <= GRAPH_RCOND * sv.max() {
        return Err(Error::NoStabilisingSolution(
            "the stable invariant subspace of the Hamiltonian is not the graph of a matrix P"
                .into(),
        ));
    }
    let p = svd.solve(&rhs, 0.0).map_err(|e| Error::NoConvergence {
        what: "stable invariant subspace".into(),
        detail: e.into(),
    })?;
    if !all_finite(&p) {
        return Err(overflow("the solution of the stable invariant subspace"));
    }
    Ok((&p + p.transpose()) * 0.5)
}

/// Newton-Kleinman steps in defect-correction form while each at least halves the residual.
pub(super) fn newton_refine(s: &Scaled, p0: DMatrix<f64>) -> DMatrix<f64> {
    let (mut res, mut rel) = residual(&s.a, &s.bl, &s.q, &p0);
    let mut p = p0;
    for _ in 0..MAX_NEWTON_STEPS {
        let closed = &s.a - &s.g * &p;
        let Ok(delta) = linalg::lyapunov(&closed, &(-&res)) else {
            break;
        };
        let candidate = {
            let c = &p + delta;
            (&c + c.transpose()) * 0.5
        };
        let (cand_res, cand_rel) = residual(&s.a, &s.bl, &s.q, &candidate);
        if cand_rel.is_nan() || cand_rel >= rel {
            break; // no gain (or NaN): keep the best so far
        }
        let halved = cand_rel <= 0.5 * rel;
        (p, res, rel) = (candidate, cand_res, cand_rel);
        if !halved {
            break;
        }
    }
    p
}

/// Requires every closed-loop eigenvalue strictly in the left half plane.
pub(super) fn stable_closed_loop(s: &Scaled, p: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, Error> {
    let eig = eigenvalues(&(&s.a - &s.g * p), "A - B K")?;
    match eig.iter().find(|z| z.re.is_nan() || z.re >= 0.0) {
        None => Ok(eig),
        Some(z) => Err(Error::NoStabilisingSolution(format!(
            "the computed solution leaves the closed-loop eigenvalue {} outside the open left \
             half plane; the problem is too close to unstabilisable",
            format_complex(*z)
        ))),
    }
}

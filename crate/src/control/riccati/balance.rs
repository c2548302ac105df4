//! Step 2 of the method: the Hamiltonian, the symplectic balancing by powers of two, and the
//! two coordinate systems built on it (the existence checks' and the solve's).

use super::problem::Problem;
use crate::numerics::math;
use nalgebra::{DMatrix, DVector};

/// The plant in the coordinates of the existence checks: x = D z with D (powers of two) the
/// symplectic balancing of H with G and Q normalised, so A_b = D^-1 A D, B_b = D^-1 B L^-T and
/// Q_b = D Q D. Stabilisability and
/// detectability are properties of (A, B) and (A, Q^1/2) that no change of coordinates or of
/// the weights' size alters; measured here, the PBH tests do not depend on how large Q and R
/// are (in the Hamiltonian's balancing, Q = 1e8 I with R = 1e-8 made a stable mode of the
/// aircraft look uncontrollable).
pub(super) struct PlantCoordinates {
    pub(super) a: DMatrix<f64>,
    pub(super) bl: DMatrix<f64>,
    pub(super) q: DMatrix<f64>,
}

impl PlantCoordinates {
    pub(super) fn new(p: &Problem) -> Self {
        // The symplectic balancing of H with G and Q each brought to the size of A: the
        // coupling through B and Q still guides the state scaling (a change of state units is
        // undone), but the weights' own size no longer does.
        let g = &p.bl * p.bl.transpose();
        let size = p.a.norm().max(f64::MIN_POSITIVE);
        let to_size_of_a = |x: &DMatrix<f64>| {
            let norm = x.norm();
            if norm > 0.0 {
                x * 2f64.powi(math::log2(size / norm).round() as i32)
            } else {
                x.clone()
            }
        };
        let h = hamiltonian(&p.a, &to_size_of_a(&g), &to_size_of_a(&p.q));
        let (a, bl, q) = in_coordinates(p, &symplectic_scaling(&h));
        PlantCoordinates { a, bl, q }
    }
}

/// (A, B L, Q) in the coordinates x = D z, D = diag(d): D^-1 A D, D^-1 B L and D Q D.
fn in_coordinates(p: &Problem, d: &DVector<f64>) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = d.len();
    (
        DMatrix::from_fn(n, n, |i, j| p.a[(i, j)] * d[j] / d[i]),
        DMatrix::from_fn(n, p.bl.ncols(), |i, k| p.bl[(i, k)] / d[i]),
        DMatrix::from_fn(n, n, |i, j| p.q[(i, j)] * d[i] * d[j]),
    )
}

/// The problem in balanced coordinates x = T z (T diagonal, powers of two).
pub(super) struct Scaled {
    pub(super) t: DVector<f64>,
    pub(super) a: DMatrix<f64>,
    pub(super) bl: DMatrix<f64>,
    pub(super) g: DMatrix<f64>,
    pub(super) q: DMatrix<f64>,
}

impl Scaled {
    pub(super) fn new(p: &Problem) -> Self {
        let g = &p.bl * p.bl.transpose();
        let t0 = block_scaling(&g, &p.q);
        let t = symplectic_scaling(&hamiltonian(&p.a, &(&g / (t0 * t0)), &(&p.q * (t0 * t0)))) * t0;
        let (a, bl, q) = in_coordinates(p, &t);
        let g = &bl * bl.transpose();
        Scaled { t, a, bl, g, q }
    }

    /// P = T^-1 P~ T^-1 (exact: T holds powers of two).
    pub(super) fn unscale(&self, p: &DMatrix<f64>) -> DMatrix<f64> {
        let t = &self.t;
        DMatrix::from_fn(p.nrows(), p.ncols(), |i, j| p[(i, j)] / (t[i] * t[j]))
    }
}

/// The uniform symplectic scaling t0 (a power of two) that gives G / t0^2 and Q t0^2 about the
/// same largest entry; 1 when either is zero. The Parlett-Reinsch balancing that follows works
/// state by state and, from the unscaled start, can settle on a scaling that spoils A~ when Q and
/// R are both far from unit size (Q and R times 1e18 made a controllable mode look
/// uncontrollable); after this step it starts from the same point whatever the weights' unit.
pub(super) fn block_scaling(g: &DMatrix<f64>, q: &DMatrix<f64>) -> f64 {
    let (g, q) = (g.amax(), q.amax());
    if g > 0.0 && q > 0.0 && (g / q).is_finite() {
        2f64.powi((math::log2(g / q) / 4.0).round() as i32)
    } else {
        1.0
    }
}

/// H = [[A, -G], [-Q, -A']].
pub(super) fn hamiltonian(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    h
}

/// t_i = 2^round((e_i - e_{n+i}) / 2), where diag(2^e) balances H: the symplectic scaling
/// diag(T, T^-1) nearest (geometrically) to the unconstrained balancing.
pub(super) fn symplectic_scaling(h: &DMatrix<f64>) -> DVector<f64> {
    let n = h.nrows() / 2;
    let e = balance_exponents(h);
    DVector::from_fn(n, |i, _| {
        2f64.powi(((e[i] - e[n + i]) as f64 / 2.0).round() as i32)
    })
}

/// Parlett-Reinsch balancing by powers of two (LAPACK xGEBAL's scaling loop, off-diagonal
/// 2-norms): returns e with D = diag(2^e) such that D^-1 H D has comparable row and column norms.
fn balance_exponents(h: &DMatrix<f64>) -> Vec<i32> {
    const MAX_SWEEPS: usize = 100;
    const MAX_STEP: i32 = 64; // bounded exponents: no overflow, guaranteed termination
    let nn = h.nrows();
    let mut m = h.abs();
    let mut e = vec![0i32; nn];
    for _ in 0..MAX_SWEEPS {
        let mut changed = false;
        for i in 0..nn {
            let diag = m[(i, i)];
            let c = (m.column(i).norm_squared() - diag * diag).max(0.0).sqrt();
            let r = (m.row(i).norm_squared() - diag * diag).max(0.0).sqrt();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let (mut cs, mut rs, mut f) = (c, r, 0i32);
            while cs < rs / 2.0 && f < MAX_STEP {
                cs *= 2.0;
                rs /= 2.0;
                f += 1;
            }
            while cs >= rs * 2.0 && f > -MAX_STEP {
                cs /= 2.0;
                rs *= 2.0;
                f -= 1;
            }
            // Only rescale for a real gain in the combined norm (LAPACK's 0.95 test).
            if cs + rs >= 0.95 * (c + r) {
                continue;
            }
            let s = 2f64.powi(f);
            m.column_mut(i).scale_mut(s);
            m.row_mut(i).scale_mut(1.0 / s);
            e[i] += f;
            changed = true;
        }
        if !changed {
            break;
        }
    }
    e
}

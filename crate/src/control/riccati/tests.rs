//! The solver's internals: the decompositions' refusals, the balancing and the block scaling.

use super::balance::{block_scaling, hamiltonian, symplectic_scaling, Scaled};
use super::decompositions::{eigenvalues, svd, symmetric_eigen};
use super::existence::pbh_sigma_min;
use super::problem::Problem;
use crate::error::Error;
use crate::numerics::linalg;
use nalgebra::{Complex, DMatrix};

/// The balanced Hamiltonian of the aircraft problem with R = 100 has its real Schur form.
/// (This module once said nalgebra 0.33 stalls on it; measured with this balancing, 0.33
/// and 0.35 converge in 44 steps. nalgebra 0.35 stalls elsewhere: see tests/riccati.rs.)
#[test]
fn the_balanced_aircraft_hamiltonian_has_a_real_schur_form() {
    let json = include_str!("../../../../tools/fixtures/care_aircraft.json");
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    let case = &v["cases"][1];
    let mat = |k: &str| {
        let rows: Vec<Vec<f64>> = serde_json::from_value(case[k].clone()).unwrap();
        DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
    };
    let p = Problem::new(&mat("A"), &mat("B"), &mat("Q"), &mat("R")).unwrap();
    let s = Scaled::new(&p);
    let h = hamiltonian(&s.a, &s.g, &s.q);
    let (u, t) = linalg::real_schur(&h, "H").expect("Schur form");
    let err = (&u * &t * u.transpose() - &h).norm();
    assert!(err < 1e-13 * h.norm(), "reconstruction error {err:e}");
}
/// Non-finite numbers inside the solver are errors: nalgebra's `SVD::try_new` panics
/// ("Singular value was NaN") on such a matrix, which is what `aeroprop lqr` did for an
/// entry of 1e300 (the PBH test's matrix overflowed).
#[test]
fn decompositions_refuse_non_finite_matrices_instead_of_panicking() {
    let mut x = DMatrix::<f64>::identity(3, 3);
    x[(1, 2)] = f64::NAN;
    assert!(matches!(
        svd(x.clone(), true, "test"),
        Err(Error::NoConvergence { .. })
    ));
    assert!(svd(x.map(Complex::from), false, "test").is_err());
    assert!(eigenvalues(&x, "test").is_err());
    assert!(symmetric_eigen("test", &x).is_err());
    assert!(pbh_sigma_min(&x, Complex::from(1.0), &DMatrix::identity(3, 1), false).is_err());
    x[(1, 2)] = f64::INFINITY;
    assert!(pbh_sigma_min(&x, Complex::from(1.0), &DMatrix::identity(1, 3), true).is_err());
    // Finite matrices still decompose, with unordered singular values.
    let y = DMatrix::from_row_slice(2, 2, &[3.0, 0.0, 0.0, -5.0]);
    let mut sv: Vec<f64> = svd(y, false, "test")
        .unwrap()
        .singular_values
        .iter()
        .copied()
        .collect();
    sv.sort_by(f64::total_cmp);
    assert_eq!(sv, vec![3.0, 5.0]);
}

/// Q and R both times c are the same design (P times c, the same K); the uniform block
/// scaling makes the balancing start from the same point for every c.
#[test]
fn block_scaling_removes_the_unit_of_the_weights() {
    let g = DMatrix::from_row_slice(2, 2, &[4.0, 0.0, 0.0, 0.0]);
    let q = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0]);
    for e in [-40, -20, 0, 20, 40] {
        let c = 10f64.powi(e);
        let t = block_scaling(&(&g / c), &(&q * c));
        let (gs, qs) = ((&g / c / (t * t)).amax(), (&q * c * t * t).amax());
        assert!(
            (0.25..=4.0).contains(&(gs / qs)),
            "c = {c:e}: {gs:e} vs {qs:e}"
        );
        assert_eq!(t.log2().fract(), 0.0);
    }
    assert_eq!(block_scaling(&DMatrix::zeros(2, 2), &q), 1.0);
}

/// The balancing really equalises a badly scaled matrix and the scaling is symplectic.
#[test]
fn symplectic_scaling_reduces_the_hamiltonian_norm() {
    let a = DMatrix::from_row_slice(2, 2, &[-1.0, 1e6, -1e-6, -2.0]);
    let g = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0]);
    let q = DMatrix::identity(2, 2);
    let h = hamiltonian(&a, &g, &q);
    let t = symplectic_scaling(&h);
    let scaled = DMatrix::from_fn(2, 2, |i, j| a[(i, j)] * t[j] / t[i]);
    assert!(scaled.norm() < 1e-3 * a.norm(), "{scaled}");
    assert!(t.iter().all(|v| v.log2().fract() == 0.0));
}

//! Iterative linear algebra shared by the controller's design and the time loop: the real
//! Schur form by the Francis double-shift QR iteration, eigenvalues from it, and the Lyapunov
//! equation by Bartels-Stewart. As the scalar solvers of the parent module, every iteration
//! has its cap and a cap reached is an error that names the matrix, never a value returned
//! quietly, a panic or an endless loop. Dense `DMatrix<f64>` throughout; the sizes are those
//! of the Riccati solver (up to 2 x 50) and of the vehicle's linearisation (5).

use crate::error::Error;
use nalgebra::{Complex, DMatrix, DVector, Hessenberg};

/// Eigenvalues of a real square matrix from its real Schur form ([`real_schur`]), sorted by
/// [`sort_eigenvalues`]. `what` names the matrix in the errors: a non-finite entry, the
/// Francis iteration's cap reached, a non-finite eigenvalue (overflow).
pub fn eigenvalues(x: &DMatrix<f64>, what: &str) -> Result<Vec<Complex<f64>>, Error> {
    if !x.iter().all(|v| v.is_finite()) {
        return Err(not_finite(what));
    }
    let (_, t) = real_schur(x, what)?;
    let mut eig = schur_eigenvalues(&t);
    if eig.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(not_finite(&format!("an eigenvalue of {what}")));
    }
    sort_eigenvalues(&mut eig);
    Ok(eig)
}

/// The eigenvalues of a real Schur form T from [`real_schur`], in the order of its diagonal
/// blocks (complex pairs with the positive imaginary part first), not checked for overflow.
pub fn schur_eigenvalues(t: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mut eig = Vec::with_capacity(t.nrows());
    for (k, size) in diagonal_blocks(t) {
        if size == 1 {
            eig.push(Complex::from(t[(k, k)]));
        } else {
            eig.extend(eigenvalues_2x2(
                t[(k, k)],
                t[(k, k + 1)],
                t[(k + 1, k)],
                t[(k + 1, k + 1)],
            ));
        }
    }
    eig
}

/// The error of a matrix (or a number computed from it) that is not finite.
pub fn not_finite(what: &str) -> Error {
    Error::NoConvergence {
        what: format!("the eigenvalues of {what}"),
        detail: format!("{what} is not finite (overflow)"),
    }
}

/// Orders eigenvalues by real part (decreasing), then imaginary part: a stable, readable
/// listing.
pub fn sort_eigenvalues(eig: &mut [Complex<f64>]) {
    eig.sort_by(|a, b| b.re.total_cmp(&a.re).then(a.im.total_cmp(&b.im)));
}

/// Eigenvalues of [[a, b], [c, d]], the real pair computed without cancellation.
pub fn eigenvalues_2x2(a: f64, b: f64, c: f64, d: f64) -> [Complex<f64>; 2] {
    let (mean, half) = ((a + d) * 0.5, (a - d) * 0.5);
    let disc = half * half + b * c;
    if disc < 0.0 {
        let im = (-disc).sqrt();
        return [Complex::new(mean, im), Complex::new(mean, -im)];
    }
    // The root of larger magnitude directly, the other from the product ad - bc.
    let big = mean + disc.sqrt().copysign(mean);
    let product = a * d - b * c;
    let small = if big != 0.0 { product / big } else { 0.0 };
    [Complex::from(big), Complex::from(small)]
}

/// Real Schur decomposition A = U T U' (U orthogonal, T upper quasi-triangular with 1x1 and 2x2
/// diagonal blocks, negligible subdiagonal entries stored as exact zeros): Householder
/// reduction to Hessenberg form (nalgebra), then the Francis double-shift QR iteration with
/// exceptional shifts every 10 iterations (EISPACK hqr2 without the eigenvector back-substitution).
/// Written here rather than taken from nalgebra: 0.35's `Schur` (no exceptional shifts, no
/// search for a small subdiagonal pair) stalls on a matrix with a many-fold eigenvalue, such as
/// the closed loop A - B K of the LQR problem A = -I (50 x 50), B = ones, Q = I, R = 1 (49
/// eigenvalues at -1; tests/cli.rs), which it leaves unfinished after 10000 iterations where
/// this one needs few (tests/riccati.rs); 0.33 also returned no form of a zero matrix of size 3
/// or more (nalgebra issue #1291). Every eigenvalue may take [`schur_iteration_cap`]
/// iterations; an error (`what` names the matrix) if one takes more.
pub fn real_schur(a: &DMatrix<f64>, what: &str) -> Result<(DMatrix<f64>, DMatrix<f64>), Error> {
    real_schur_counted(a, what).map(|(u, t, _)| (u, t))
}

/// Iterations allowed for one eigenvalue (or pair) of an n x n matrix: 30 max(10, n), as
/// EISPACK's hqr (LAPACK needs about 2 to 4).
pub fn schur_iteration_cap(n: usize) -> usize {
    30 * n.max(10)
}

/// As [`real_schur`], with the total number of Francis steps taken.
pub fn real_schur_counted(
    a: &DMatrix<f64>,
    what: &str,
) -> Result<(DMatrix<f64>, DMatrix<f64>, usize), Error> {
    let n = a.nrows();
    let (mut u, mut t) = if n > 2 {
        Hessenberg::new(a.clone()).unpack()
    } else {
        (DMatrix::identity(n, n), a.clone())
    };
    for j in 0..n {
        for i in j + 2..n {
            t[(i, j)] = 0.0;
        }
    }
    let norm = t.abs().sum();
    let cap = schur_iteration_cap(n);
    let (mut end, mut its, mut total) = (n, 0, 0);
    while end > 0 && norm > 0.0 {
        let last = end - 1;
        let first = deflation_start(&mut t, last, norm);
        if first + 2 > last {
            // A 1x1 or 2x2 block has split off at the bottom.
            (end, its) = (first, 0);
            continue;
        }
        if its == cap {
            return Err(Error::NoConvergence {
                what: format!("the real Schur form of {what}"),
                detail: format!(
                    "the Francis QR iteration took more than {cap} steps for the eigenvalue at \
                     row {last} ({total} in all)"
                ),
            });
        }
        let shifts = francis_shifts(&t, last, its);
        its += 1;
        total += 1;
        francis_step(&mut t, &mut u, first, last, shifts);
    }
    Ok((u, t, total))
}

/// The first row of the unreduced block that ends at row `last`; sets the negligible
/// subdiagonal entry above it to zero.
fn deflation_start(t: &mut DMatrix<f64>, last: usize, norm: f64) -> usize {
    let mut l = last;
    while l > 0 {
        let mut s = t[(l - 1, l - 1)].abs() + t[(l, l)].abs();
        if s == 0.0 {
            s = norm;
        }
        if t[(l, l - 1)].abs() <= f64::EPSILON * s {
            t[(l, l - 1)] = 0.0;
            break;
        }
        l -= 1;
    }
    l
}

/// Sum x + y, and x y - w, of the two shifts (the eigenvalues of the trailing 2x2 block), or
/// every 10th iteration the ad hoc exceptional pair of EISPACK that breaks cycles.
fn francis_shifts(t: &DMatrix<f64>, last: usize, its: usize) -> (f64, f64, f64) {
    if its > 0 && its.is_multiple_of(10) {
        let s = t[(last, last - 1)].abs() + t[(last - 1, last - 2)].abs();
        let x = t[(last, last)] + 0.75 * s;
        (x, x, -0.4375 * s * s)
    } else {
        (
            t[(last, last)],
            t[(last - 1, last - 1)],
            t[(last, last - 1)] * t[(last - 1, last)],
        )
    }
}

/// One implicit double-shift QR sweep on rows/columns first..=last of the Hessenberg matrix T,
/// applied to the whole of T (so that it stays a similarity of A) and accumulated into U.
fn francis_step(
    t: &mut DMatrix<f64>,
    u: &mut DMatrix<f64>,
    first: usize,
    last: usize,
    (x, y, w): (f64, f64, f64),
) {
    let n = t.nrows();
    // Start the bulge where two consecutive subdiagonal entries are small, if anywhere.
    let mut m = last - 2;
    let (mut p, mut q, mut r);
    loop {
        let z = t[(m, m)];
        let (rx, sy) = (x - z, y - z);
        p = (rx * sy - w) / t[(m + 1, m)] + t[(m, m + 1)];
        q = t[(m + 1, m + 1)] - z - rx - sy;
        r = t[(m + 2, m + 1)];
        let s = p.abs() + q.abs() + r.abs();
        let s = if s == 0.0 { 1.0 } else { s };
        (p, q, r) = (p / s, q / s, r / s);
        if m == first {
            break;
        }
        let uu = t[(m, m - 1)].abs() * (q.abs() + r.abs());
        let vv = p.abs() * (t[(m - 1, m - 1)].abs() + z.abs() + t[(m + 1, m + 1)].abs());
        if uu <= f64::EPSILON * vv {
            break;
        }
        m -= 1;
    }
    for i in m + 2..=last {
        t[(i, i - 2)] = 0.0;
        if i != m + 2 {
            t[(i, i - 3)] = 0.0;
        }
    }
    for k in m..last {
        let third = k + 1 != last; // a 3x3 reflector, except for the final 2x2 one
        let mut scale = 0.0;
        if k != m {
            p = t[(k, k - 1)];
            q = t[(k + 1, k - 1)];
            r = if third { t[(k + 2, k - 1)] } else { 0.0 };
            scale = p.abs() + q.abs() + r.abs();
            if scale != 0.0 {
                (p, q, r) = (p / scale, q / scale, r / scale);
            }
        }
        let norm = (p * p + q * q + r * r).sqrt();
        let s = if p >= 0.0 { norm } else { -norm };
        if s == 0.0 {
            continue;
        }
        if k == m {
            if first != m {
                t[(k, k - 1)] = -t[(k, k - 1)];
            }
        } else {
            // The reflector zeroes the bulge below (k, k-1): store those zeros exactly.
            t[(k, k - 1)] = -s * scale;
            t[(k + 1, k - 1)] = 0.0;
            if third {
                t[(k + 2, k - 1)] = 0.0;
            }
        }
        p += s;
        let (hx, hy, hz) = (p / s, q / s, r / s);
        let (q, r) = (q / p, r / p);
        for j in k..n {
            let mut v = t[(k, j)] + q * t[(k + 1, j)];
            if third {
                v += r * t[(k + 2, j)];
                t[(k + 2, j)] -= v * hz;
            }
            t[(k + 1, j)] -= v * hy;
            t[(k, j)] -= v * hx;
        }
        for i in 0..=last.min(k + 3) {
            reflect_columns(t, i, k, third, (hx, hy, hz), (q, r));
        }
        for i in 0..n {
            reflect_columns(u, i, k, third, (hx, hy, hz), (q, r));
        }
    }
}

/// Applies the sweep's reflector to columns k, k+1 (, k+2) of row i of a matrix.
fn reflect_columns(
    x: &mut DMatrix<f64>,
    i: usize,
    k: usize,
    third: bool,
    (hx, hy, hz): (f64, f64, f64),
    (q, r): (f64, f64),
) {
    let mut v = hx * x[(i, k)] + hy * x[(i, k + 1)];
    if third {
        v += hz * x[(i, k + 2)];
        x[(i, k + 2)] -= v * r;
    }
    x[(i, k + 1)] -= v * q;
    x[(i, k)] -= v;
}

/// Solves the Lyapunov equation Ac' X + X Ac = C by Bartels-Stewart: with Ac = U T U' (real
/// Schur from `real_schur`, T quasi-triangular), T' Y + Y T = U' C U is solved block by block
/// (1x1 and 2x2 diagonal blocks) in increasing block order, and X = U Y U' (symmetrised: C is
/// symmetric). An error if the Schur iteration fails or Ac has eigenvalues with
/// lambda_i + lambda_j = 0 (a singular equation).
pub fn lyapunov(ac: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>, Error> {
    let n = ac.nrows();
    let (u, t) = real_schur(ac, "the Lyapunov equation's matrix")?;
    let f = u.transpose() * c * &u;
    let blocks = diagonal_blocks(&t);
    let mut y = DMatrix::<f64>::zeros(n, n);
    for &(i, p) in &blocks {
        for &(j, q) in &blocks {
            // Terms of the blocks already solved: rows above i in column block j, columns left of j.
            let mut rhs = f.view((i, j), (p, q)).clone_owned();
            rhs -= t.view((0, i), (i, p)).transpose() * y.view((0, j), (i, q));
            rhs -= y.view((i, 0), (p, j)) * t.view((0, j), (j, q));
            let block = small_sylvester(
                &t.view((i, i), (p, p)).clone_owned(),
                &t.view((j, j), (q, q)).clone_owned(),
                &rhs,
            )
            .ok_or_else(|| Error::NoConvergence {
                what: "the Lyapunov equation".into(),
                detail: format!(
                    "singular at diagonal blocks {i} and {j}: eigenvalues with \
                     lambda_i + lambda_j = 0"
                ),
            })?;
            y.view_mut((i, j), (p, q)).copy_from(&block);
        }
    }
    let x = &u * y * u.transpose();
    Ok((&x + x.transpose()) * 0.5)
}

/// (start, size) of the diagonal blocks of a real Schur form from `real_schur`, which stores
/// deflated subdiagonal entries as exact zeros: a nonzero one marks a 2x2 block.
pub fn diagonal_blocks(t: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut blocks = Vec::new();
    let mut k = 0;
    while k < n {
        let size = if k + 1 < n && t[(k + 1, k)] != 0.0 {
            2
        } else {
            1
        };
        blocks.push((k, size));
        k += size;
    }
    blocks
}

/// Solves Tii' Y + Y Tjj = R for blocks of size 1 or 2 through its Kronecker form
/// (I kron Tii' + Tjj' kron I) vec(Y) = vec(R), at most 4x4.
fn small_sylvester(
    tii: &DMatrix<f64>,
    tjj: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let (p, q) = (tii.nrows(), tjj.nrows());
    let op = DMatrix::<f64>::identity(q, q).kronecker(&tii.transpose())
        + tjj.transpose().kronecker(&DMatrix::<f64>::identity(p, p));
    let rhs = DVector::from_column_slice(r.as_slice());
    let y = op.lu().solve(&rhs)?;
    y.iter()
        .all(|v| v.is_finite())
        .then(|| DMatrix::from_column_slice(p, q, y.as_slice()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bartels-Stewart against the defining identity, on a matrix with complex eigenvalues
    /// (2x2 Schur blocks) and real ones.
    #[test]
    fn lyapunov_solves_its_equation() {
        let ac = DMatrix::from_row_slice(
            4,
            4,
            &[
                -1.0, 2.0, 0.3, 0.0, -2.0, -1.0, 0.1, 0.5, 0.0, 0.4, -3.0, 1.0, 0.2, 0.0, 0.0, -0.5,
            ],
        );
        let c = DMatrix::from_row_slice(
            4,
            4,
            &[
                1.0, 0.2, 0.0, 0.1, 0.2, 2.0, 0.3, 0.0, 0.0, 0.3, 1.5, 0.4, 0.1, 0.0, 0.4, 1.0,
            ],
        );
        let x = lyapunov(&ac, &c).expect("regular Lyapunov equation");
        let residual = ac.transpose() * &x + &x * &ac - &c;
        assert!(residual.norm() < 1e-13 * c.norm(), "{residual}");
    }

    fn check_schur(a: &DMatrix<f64>) {
        let (u, t) = real_schur(a, "test").expect("Schur form");
        let n = a.nrows();
        let scale = a.norm().max(1.0);
        let err = (&u * &t * u.transpose() - a).norm();
        assert!(err < 1e-13 * scale, "reconstruction error {err:e}");
        assert!((u.transpose() * &u - DMatrix::identity(n, n)).norm() < 1e-13);
        // Quasi-triangular: nothing below the subdiagonal, no two adjacent subdiagonal entries.
        for j in 0..n {
            for i in j + 2..n {
                assert_eq!(t[(i, j)], 0.0);
            }
            if j + 2 < n {
                assert!(t[(j + 1, j)] == 0.0 || t[(j + 2, j + 1)] == 0.0, "{t}");
            }
        }
    }

    /// The companion matrix of nalgebra issue #611: x^11 = 1.7748092111017977.
    fn issue_611_companion() -> DMatrix<f64> {
        let mut companion = DMatrix::<f64>::zeros(11, 11);
        companion[(0, 10)] = 1.7748092111017977;
        for i in 1..11 {
            companion[(i, i - 1)] = 1.0;
        }
        companion
    }

    /// Hard cases: the companion matrix of nalgebra issue #611 (a stall in some nalgebra
    /// versions; 0.33 and 0.35 converge on it in 84 steps) and the zero matrix (no Schur form
    /// from nalgebra 0.33 at sizes 3 and more, issue #1291).
    #[test]
    fn real_schur_handles_hard_cases() {
        let companion = issue_611_companion();
        check_schur(&companion);
        let eig = eigenvalues(&companion, "companion").unwrap();
        let radius = 1.7748092111017977f64.powf(1.0 / 11.0);
        assert!(
            eig.iter()
                .all(|z| (z.norm_sqr().sqrt() - radius).abs() < 1e-12),
            "{eig:?}"
        );

        check_schur(&DMatrix::zeros(4, 4));
        assert!(eigenvalues(&DMatrix::zeros(3, 3), "zero")
            .unwrap()
            .iter()
            .all(|z| *z == Complex::from(0.0)));
    }

    /// Random matrices of sizes 1..12 with a fixed linear congruential generator.
    #[test]
    fn real_schur_of_random_matrices() {
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in 1..=12 {
            let a = DMatrix::from_fn(n, n, |_, _| next());
            check_schur(&a);
            // The trace is the sum of the eigenvalues.
            let sum: Complex<f64> = eigenvalues(&a, "random").unwrap().iter().sum();
            assert!((sum.re - a.trace()).abs() < 1e-12 && sum.im.abs() < 1e-12);
        }
    }

    /// A cap reached is an error naming the matrix, not a quiet answer.
    #[test]
    fn a_schur_form_that_needs_more_steps_than_allowed_is_an_error() {
        let companion = issue_611_companion();
        let (_, _, steps) = real_schur_counted(&companion, "companion").unwrap();
        assert!(steps > 0 && steps <= schur_iteration_cap(11), "{steps}");
        let mut nan = DMatrix::<f64>::identity(3, 3);
        nan[(0, 1)] = f64::NAN;
        let err = eigenvalues(&nan, "M").unwrap_err().to_string();
        assert!(err.contains("M is not finite"), "{err}");
        let singular = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        assert!(lyapunov(&singular, &DMatrix::identity(2, 2)).is_err());
    }
}

//! The continuous algebraic Riccati equation (CARE) of the LQR design (docs/model.md section 7,
//! paper eq. 20):
//!
//! ```text
//!     Q + P A + A' P - P B R^-1 B' P = 0,    K = R^-1 B' P,    A - B K Hurwitz,
//! ```
//!
//! for A (n x n), B (n x m), Q (n x n, symmetric positive semidefinite) and R (m x m, symmetric
//! positive definite). [`solve_care`] returns the unique stabilising solution P.
//!
//! # Method
//! 1. **Validation**: shapes, sizes (at most [`MAX_DIMENSION`] states and inputs), finiteness,
//!    magnitudes (every entry at most [`MAX_ENTRY`], the diagonal of R at least [`MIN_R_DIAGONAL`]),
//!    symmetry of Q and R, R positive definite (Cholesky R = L L'), Q positive semidefinite.
//!    G = B R^-1 B' is formed as (B L^-T)(B L^-T)' so that it is symmetric positive semidefinite by
//!    construction.
//! 2. **Symplectic balancing**: the off-diagonal blocks of the Hamiltonian
//!    H = [[A, -G], [-Q, -A']] are first brought to the same size by the uniform scaling
//!    t0 = (max|G| / max|Q|)^(1/4) (a power of two; this makes the solver indifferent to the
//!    units of the weights, Q and R both times c, which the balancing alone is not once c is
//!    beyond about 1e16). H is then balanced by powers of
//!    two (Parlett-Reinsch, as LAPACK's xGEBAL without permutations) and the scaling is then made
//!    symplectic, D = diag(T, T^-1) with t_i the geometric mean of the two scalings of state i
//!    (as SciPy does, after Benner 2001). In the coordinates x = T z every later step sees
//!    A~ = T^-1 A T, G~ = T^-1 G T^-1, Q~ = T Q T, P~ = T P T; since T holds powers of two the
//!    transformation back, P = T^-1 P~ T^-1, is exact. This matters for the aircraft model, whose
//!    states (m/s, rad, m, rad, rad/s, m s) put entries from 1e-7 to 2e3 into A.
//! 3. **Existence checks** (so that a refusal names its cause): every eigenvalue lambda of A with
//!    Re(lambda) >= -1e-7 ||A~||_F must pass the Popov-Belevitch-Hautus rank test for
//!    controllability, sigma_min([A - lambda I, B]) > 1e-8 ||A~||_F (B's columns normalised), and
//!    for observability through Q, sigma_min([A - lambda I; Q^1/2]) > 1e-8 ||A~||_F, in complex
//!    arithmetic. The first failure is (A, B) not stabilisable; the second is (A, Q) not detectable:
//!    a stabilising solution can then still exist, but the weights leave an unstable mode
//!    unpenalised and this solver refuses such a design rather than return a controller that
//!    spends effort only because of the stability constraint. These tests run in the coordinates
//!    of the symplectic balancing of H with G and Q each normalised to the size of A, so that
//!    they do not depend on the size of the weights. Once both pass, the stabilising solution
//!    exists and H has no eigenvalue on the imaginary axis: a later failure is numerical, and
//!    its error says so, with the spread of H's eigenvalues.
//! 4. **Matrix sign function** of H~ by the Newton iteration Z <- (Z / c + c Z^-1) / 2 with
//!    determinant scaling c = |det Z|^(1/2n) (Byers 1987), Hamiltonian structure re-imposed after
//!    each step. With S = sign(H~), the stable invariant subspace is the null space of S + I, and P~
//!    solves the overdetermined [S12; S22 + I] P~ = -[S11 + I; S21] (least squares by SVD).
//! 5. **Newton-Kleinman refinement** in defect-correction form: with Ac = A~ - G~ P~ and the
//!    residual Res(P~), solve the Lyapunov equation Ac' D + D Ac = -Res(P~) and set P~ += D; the new
//!    residual is -D G~ D, so the step converges quadratically to the residual that rounding allows.
//!    The Lyapunov equations are solved by Bartels-Stewart on a real Schur form (O(n^3), no size
//!    limit beyond memory). Steps continue while they halve the residual (at most 8). This step is
//!    what brings the residual to rounding level: on the nearly uncontrollable fixture the sign
//!    function alone leaves 3e-6, two Newton steps 2e-13.
//! 6. **Result**: P symmetrised and mapped back, K = R^-1 B' P by Cholesky, the closed-loop
//!    eigenvalues of A - B K (all must have Re < 0, else the problem is refused), and the relative
//!    residual of [`relative_residual`] in the caller's coordinates, which must be at most
//!    [`MAX_RELATIVE_RESIDUAL`]: a P that does not solve the equation is an error, never a result.
//!
//! Eigenvalues, Schur forms and the Lyapunov equations come from `numerics::linalg` (a Francis
//! double-shift QR with exceptional shifts written there, because nalgebra 0.35's Schur
//! iteration stalls on closed loops with a many-fold eigenvalue, and 0.33's returned no form of
//! a zero matrix; see tests/riccati.rs for what nalgebra 0.35 does on this solver's matrices). All iterative decompositions (that one, nalgebra's SVD and symmetric
//! eigensolver) run with iteration caps, so that no input can make the solver loop forever; a
//! cap reached is an error, never a panic.
//!
//! # Limits and robustness
//! The caps of step 1 are what the solver is checked to handle (tests/riccati.rs): problems whose
//! entries reach [`MAX_ENTRY`] through a change of time, state, input or weight units are solved
//! to the accuracy of the unscaled problem, and the worst case at [`MAX_DIMENSION`] (every
//! eigenvalue of A unstable, as many inputs as states, one PBH test per mode) takes about 0.06 s
//! natively; n = 100 takes 0.7 s and n = 400 about a minute, since the PBH tests make the cost
//! O(n^4). Inside the caps an overflow can still come from a tiny B against large A and R
//! (P ~ R A / B^2); every decomposition therefore refuses non-finite input (nalgebra's SVD would
//! panic sorting NaN singular values), and a non-finite number anywhere is an error that says the
//! problem is too badly scaled, never a panic or a NaN in the answer.

use crate::error::Error;
use crate::numerics::linalg::{self, sort_eigenvalues};
use crate::numerics::math;
use nalgebra::{Cholesky, Complex, ComplexField, DMatrix, DVector, Dyn, SymmetricEigen, SVD};

/// Largest number of states (n) and of inputs (m) accepted. The cost grows as n^4 (a PBH test
/// per unstable mode); at this size the worst case takes about 0.06 s natively.
pub const MAX_DIMENSION: usize = 50;
/// Largest magnitude of an entry of A, B, Q or R. Well inside the range where the squares and
/// products the solver forms (G = B R^-1 B' up to MAX_ENTRY^3 / eps, norms of H) stay finite.
pub const MAX_ENTRY: f64 = 1e12;
/// Smallest diagonal entry of R: with R's condition below 1/(m eps), this bounds R^-1 and so G.
pub const MIN_R_DIAGONAL: f64 = 1e-12;
/// Largest relative residual ([`relative_residual`]) of an accepted solution. Well-posed problems
/// reach 1e-13 or better (the SciPy fixtures, the aircraft); a larger residual means the problem
/// is too ill-conditioned for the answer to mean anything.
pub const MAX_RELATIVE_RESIDUAL: f64 = 1e-8;

/// The stabilising solution of the CARE and what the controller needs from it.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// The stabilising solution P (n x n, symmetric positive semidefinite).
    pub p: DMatrix<f64>,
    /// The state-feedback gain K = R^-1 B' P (m x n); u = -K x.
    pub k: DMatrix<f64>,
    /// Eigenvalues of A - B K, sorted by decreasing real part; all have Re < 0.
    pub closed_loop_eigenvalues: Vec<Complex<f64>>,
    /// [`relative_residual`] of P, in the caller's coordinates.
    pub relative_residual: f64,
}

/// Symmetry tolerance on Q and R, relative to their largest entry (input written by hand or
/// computed, so symmetric to rounding; anything worse is a mistake worth reporting).
const SYMMETRY_TOL: f64 = 1e-10;
/// Q may have eigenvalues down to -this * max|eig(Q)| (rounding of a singular PSD weight).
const PSD_TOL: f64 = 1e-12;
/// Eigenvalues of A with Re >= -this * ||A~||_F are treated as not asymptotically stable. Generous,
/// because a Jordan block on the imaginary axis is computed only to about sqrt(eps) ||A||.
const MARGIN_TOL: f64 = 1e-7;
/// PBH: a mode is uncontrollable / unobservable when the smallest singular value is below this
/// fraction of ||A~||_F (eigenvalues are computed to about eps cond(lambda) ||A||).
const PBH_TOL: f64 = 1e-8;
/// Eigenvalues of Q~ below this fraction of the largest one count as zero in Q^1/2.
const WEIGHT_RANK_TOL: f64 = 1e-12;
/// Sign iteration: converged when a step changes Z by less than this (relative, Frobenius).
const SIGN_TOL: f64 = 1e-12;
const MAX_SIGN_STEPS: usize = 100;
const MAX_NEWTON_STEPS: usize = 8;
/// The least-squares system for P~ is singular (no graph subspace) below this condition.
const GRAPH_RCOND: f64 = 1e-14;

/// Solves the CARE for its stabilising solution (see the module documentation for the method).
///
/// Errors: [`Error::InvalidInput`] for wrong shapes, sizes above [`MAX_DIMENSION`], non-finite
/// entries or entries beyond [`MAX_ENTRY`], a diagonal entry of R below [`MIN_R_DIAGONAL`],
/// non-symmetric Q or R, Q not positive semidefinite or R not positive definite;
/// [`Error::NoStabilisingSolution`] when (A, B) is not stabilisable or (A, Q) is not detectable
/// (the message names the eigenvalue); [`Error::NoConvergence`] when the solution exists but
/// cannot be computed: an iteration reaches its cap, a number overflows, the computed closed
/// loop is not stable or the residual exceeds [`MAX_RELATIVE_RESIDUAL`] (the message gives the
/// spread of the Hamiltonian's eigenvalues).
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<CareSolution, Error> {
    let problem = Problem::new(a, b, q, r)?;
    let plant = PlantCoordinates::new(&problem);
    check_stabilisable(&plant)?;
    check_detectable(&plant)?;
    let scaled = Scaled::new(&problem);
    let h = hamiltonian(&scaled.a, &scaled.g, &scaled.q);
    // With (A, B) stabilisable and (A, Q) detectable a stabilising solution exists and H has no
    // eigenvalue on the imaginary axis (eig H = eig(A - B K) and its mirror image), so a failure
    // from here on is numerical. (A test of H's eigenvalues against a tolerance of ||H|| before
    // solving refused designs that exist, whose slowest closed-loop mode is many decades below
    // the fastest.)
    solve_scaled(&problem, &scaled, &h).map_err(|failure| numerical_failure(&h, failure))
}

/// Steps 4 to 6 of the method in the balanced coordinates of `scaled`, with H~ formed.
fn solve_scaled(
    problem: &Problem,
    scaled: &Scaled,
    h: &DMatrix<f64>,
) -> Result<CareSolution, Error> {
    let sign = matrix_sign(h)?;
    let p_scaled = newton_refine(scaled, graph_solution(&sign)?);
    let closed_loop_eigenvalues = stable_closed_loop(scaled, &p_scaled)?;
    let p = scaled.unscale(&p_scaled);
    let k = problem.r_chol.solve(&(problem.b.transpose() * &p));
    let relative_residual = residual(&problem.a, &problem.bl, &problem.q, &p).1;
    if !(all_finite(&p) && all_finite(&k) && relative_residual.is_finite()) {
        return Err(overflow("the solution P"));
    }
    if relative_residual > MAX_RELATIVE_RESIDUAL {
        return Err(Error::NoConvergence {
            what: "the Riccati solution".into(),
            detail: format!(
                "its relative residual {relative_residual:.1e} is above \
                 {MAX_RELATIVE_RESIDUAL:.0e}: the problem is too ill-conditioned (nearly \
                 uncontrollable or badly scaled) for double precision"
            ),
        });
    }
    Ok(CareSolution {
        p,
        k,
        closed_loop_eigenvalues,
        relative_residual,
    })
}

/// The relative residual of a candidate solution P of the CARE,
///
/// ```text
///     ||Q + P A + A' P - P G P||_F / (||Q||_F + 2 ||P A||_F + ||P G P||_F),   G = B R^-1 B',
/// ```
///
/// i.e. the residual measured against the size of the terms that cancel in it, so that a
/// backward-stable solver reaches a small multiple of machine epsilon whatever the scaling of
/// the data (0 when every term vanishes). The inputs are validated as in [`solve_care`]; P must
/// be n x n.
pub fn relative_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> Result<f64, Error> {
    let problem = Problem::new(a, b, q, r)?;
    check_shape("P", p, a.nrows(), a.nrows())?;
    check_finite("P", p)?;
    Ok(residual(&problem.a, &problem.bl, &problem.q, p).1)
}

/// Residual matrix Q + PA + A'P - (P Bl)(P Bl)' (G = Bl Bl') and its relative size. PA + A'P is
/// formed as X + X' so that the residual is exactly symmetric.
fn residual(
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

/// A validated problem: Q symmetrised, R factored, Bl = B L^-T so that G = Bl Bl'.
struct Problem {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    bl: DMatrix<f64>,
    r_chol: Cholesky<f64, Dyn>,
}

impl Problem {
    fn new(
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

fn check_shape(name: &str, x: &DMatrix<f64>, rows: usize, cols: usize) -> Result<(), Error> {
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

fn check_finite(name: &str, x: &DMatrix<f64>) -> Result<(), Error> {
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

fn all_finite<T: ComplexField>(x: &DMatrix<T>) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// The error of a number that overflowed (or became NaN) inside the solver.
fn overflow(at: &str) -> Error {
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
fn svd<T: ComplexField<RealField = f64>>(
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

fn symmetric_eigen(name: &str, x: &DMatrix<f64>) -> Result<SymmetricEigen<f64, Dyn>, Error> {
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

/// Iteration cap for nalgebra's SVD and symmetric eigen iterations (generous: LAPACK needs
/// about 30 per eigenvalue).
fn iteration_cap(n: usize) -> usize {
    1000 + 100 * n
}

/// The problem in balanced coordinates x = T z (T diagonal, powers of two).
/// The plant in the coordinates of the existence checks: x = D z with D (powers of two) the
/// symplectic balancing of H with G and Q normalised, so A_b = D^-1 A D, B_b = D^-1 B L^-T and
/// Q_b = D Q D. Stabilisability and
/// detectability are properties of (A, B) and (A, Q^1/2) that no change of coordinates or of
/// the weights' size alters; measured here, the PBH tests do not depend on how large Q and R
/// are (in the Hamiltonian's balancing, Q = 1e8 I with R = 1e-8 made a stable mode of the
/// aircraft look uncontrollable).
struct PlantCoordinates {
    a: DMatrix<f64>,
    bl: DMatrix<f64>,
    q: DMatrix<f64>,
}

impl PlantCoordinates {
    fn new(p: &Problem) -> Self {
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
        let d = symplectic_scaling(&h);
        let n = d.len();
        PlantCoordinates {
            a: DMatrix::from_fn(n, n, |i, j| p.a[(i, j)] * d[j] / d[i]),
            bl: DMatrix::from_fn(n, p.bl.ncols(), |i, k| p.bl[(i, k)] / d[i]),
            q: DMatrix::from_fn(n, n, |i, j| p.q[(i, j)] * d[i] * d[j]),
        }
    }
}

struct Scaled {
    t: DVector<f64>,
    a: DMatrix<f64>,
    bl: DMatrix<f64>,
    g: DMatrix<f64>,
    q: DMatrix<f64>,
}

impl Scaled {
    fn new(p: &Problem) -> Self {
        let g = &p.bl * p.bl.transpose();
        let t0 = block_scaling(&g, &p.q);
        let t = symplectic_scaling(&hamiltonian(&p.a, &(&g / (t0 * t0)), &(&p.q * (t0 * t0)))) * t0;
        let n = t.len();
        let a = DMatrix::from_fn(n, n, |i, j| p.a[(i, j)] * t[j] / t[i]);
        let bl = DMatrix::from_fn(n, p.bl.ncols(), |i, k| p.bl[(i, k)] / t[i]);
        let q = DMatrix::from_fn(n, n, |i, j| p.q[(i, j)] * t[i] * t[j]);
        let g = &bl * bl.transpose();
        Scaled { t, a, bl, g, q }
    }

    /// P = T^-1 P~ T^-1 (exact: T holds powers of two).
    fn unscale(&self, p: &DMatrix<f64>) -> DMatrix<f64> {
        let t = &self.t;
        DMatrix::from_fn(p.nrows(), p.ncols(), |i, j| p[(i, j)] / (t[i] * t[j]))
    }
}

/// The uniform symplectic scaling t0 (a power of two) that gives G / t0^2 and Q t0^2 about the
/// same largest entry; 1 when either is zero. The Parlett-Reinsch balancing that follows works
/// state by state and, from the unscaled start, can settle on a scaling that spoils A~ when Q and
/// R are both far from unit size (Q and R times 1e18 made a controllable mode look
/// uncontrollable); after this step it starts from the same point whatever the weights' unit.
fn block_scaling(g: &DMatrix<f64>, q: &DMatrix<f64>) -> f64 {
    let (g, q) = (g.amax(), q.amax());
    if g > 0.0 && q > 0.0 && (g / q).is_finite() {
        2f64.powi((math::log2(g / q) / 4.0).round() as i32)
    } else {
        1.0
    }
}

/// H = [[A, -G], [-Q, -A']].
fn hamiltonian(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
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
fn symplectic_scaling(h: &DMatrix<f64>) -> DVector<f64> {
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

/// Eigenvalues of a real square matrix ([`linalg::real_schur`]), sorted as in `linearize`; a
/// non-finite matrix or eigenvalue is this solver's overflow error, with its advice.
fn eigenvalues(x: &DMatrix<f64>, what: &str) -> Result<Vec<Complex<f64>>, Error> {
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
fn format_complex(z: Complex<f64>) -> String {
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
fn pbh_sigma_min(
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
fn check_stabilisable(s: &PlantCoordinates) -> Result<(), Error> {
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
fn check_detectable(s: &PlantCoordinates) -> Result<(), Error> {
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
fn numerical_failure(h: &DMatrix<f64>, failure: Error) -> Error {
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

/// sign(H) by the scaled Newton iteration. Determinant scaling speeds up the early steps and is
/// turned off near convergence, where it would spoil the quadratic rate. The iteration stops at
/// SIGN_TOL or when rounding stops it from improving.
fn matrix_sign(h: &DMatrix<f64>) -> Result<DMatrix<f64>, Error> {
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
fn graph_solution(s: &DMatrix<f64>) -> Result<DMatrix<f64>, Error> {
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
fn newton_refine(s: &Scaled, p0: DMatrix<f64>) -> DMatrix<f64> {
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
fn stable_closed_loop(s: &Scaled, p: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, Error> {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The balanced Hamiltonian of the aircraft problem with R = 100 has its real Schur form.
    /// (This module once said nalgebra 0.33 stalls on it; measured with this balancing, 0.33
    /// and 0.35 converge in 44 steps. nalgebra 0.35 stalls elsewhere: see tests/riccati.rs.)
    #[test]
    fn the_balanced_aircraft_hamiltonian_has_a_real_schur_form() {
        let json = include_str!("../../../tools/fixtures/care_aircraft.json");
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
}

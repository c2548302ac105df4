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
//!
//! Files by step of the method: `problem` (1, and the residual), `balance` (2), `existence`
//! (3), `sign` (4 to 6), and `decompositions` (the capped decompositions they share).

mod balance;
mod decompositions;
mod existence;
mod problem;
mod sign;

pub use problem::{MAX_DIMENSION, MAX_ENTRY, MIN_R_DIAGONAL};

use crate::error::Error;
use balance::{hamiltonian, PlantCoordinates, Scaled};
use decompositions::{all_finite, overflow};
use existence::{check_detectable, check_stabilisable, numerical_failure};
use nalgebra::{Complex, DMatrix};
use problem::{check_finite, check_shape, residual, Problem};
use sign::{graph_solution, matrix_sign, newton_refine, stable_closed_loop};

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

#[cfg(test)]
mod tests;

//! The CARE solver against independent truth: SciPy's `solve_continuous_are` on committed
//! fixtures (tools/fixtures/make_care.py), closed forms, the equation's own residual, the closed
//! loop's eigenvalues, invariance under a change of units, and the refusals.
//!
//! Run with `cargo test -p aeroprop --test riccati -- --nocapture` to see the comparison tables.

use aeroprop::control::riccati::{
    relative_residual, solve_care, CareSolution, MAX_DIMENSION, MAX_ENTRY, MAX_RELATIVE_RESIDUAL,
    MIN_R_DIAGONAL,
};
use aeroprop::Error;
use nalgebra::DMatrix;

mod common;
use common::{care_cases, matrix};
use serde::Deserialize;

#[derive(Deserialize)]
struct Fixture {
    scipy: String,
    cases: Vec<Case>,
}

/// A fixture case; the matrices keep the fixture's names (A, B, Q, R, P, K).
#[derive(Deserialize)]
#[allow(non_snake_case)]
struct Case {
    name: String,
    A: Vec<Vec<f64>>,
    B: Vec<Vec<f64>>,
    Q: Vec<Vec<f64>>,
    R: Vec<Vec<f64>>,
    P: Vec<Vec<f64>>,
    K: Vec<Vec<f64>>,
    closed_loop_eigenvalues: Vec<Eigenvalue>,
    scipy_relative_residual: f64,
    condition_number: f64,
    p_tolerance: f64,
}

#[derive(Deserialize)]
struct Eigenvalue {
    re: f64,
    im: f64,
}

impl Case {
    /// A, B, Q and R, the equation's data.
    fn abqr(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        (
            matrix(&self.A),
            matrix(&self.B),
            matrix(&self.Q),
            matrix(&self.R),
        )
    }
}

fn m(rows: usize, cols: usize, data: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(rows, cols, data)
}

/// Unit-free elementwise error max_ij |X_ij - P_ij| / sqrt(P_ii P_jj) (P positive semidefinite,
/// so |P_ij| <= sqrt(P_ii P_jj)); it bounds max_ij |X_ij - P_ij| / ||P||_F from above.
fn scaled_deviation(x: &DMatrix<f64>, p: &DMatrix<f64>) -> f64 {
    let n = p.nrows();
    let mut worst = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            let scale = (p[(i, i)] * p[(j, j)]).sqrt().max(f64::MIN_POSITIVE);
            worst = worst.max((x[(i, j)] - p[(i, j)]).abs() / scale);
        }
    }
    worst
}

/// Largest distance from one of ours to the nearest SciPy eigenvalue, relative to the largest.
fn eigenvalue_deviation(solution: &CareSolution, reference: &[Eigenvalue]) -> f64 {
    let size = reference
        .iter()
        .map(|z| z.re.hypot(z.im))
        .fold(0.0, f64::max);
    let worst = solution
        .closed_loop_eigenvalues
        .iter()
        .map(|z| {
            reference
                .iter()
                .map(|w| (z.re - w.re).hypot(z.im - w.im))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    worst / size
}

/// NaN counts as exceeding.
fn exceeds(value: f64, limit: f64) -> bool {
    value.is_nan() || value > limit
}

/// Solves every case of a fixture file, prints one line per case, and asserts: P within the
/// case's tolerance of SciPy's (elementwise, unit-free), K to the same relative accuracy,
/// relative residual below 1e-10 (the `residual_limit` argument for the ill-conditioned file),
/// every closed-loop eigenvalue in the open left half plane and matching SciPy's.
fn check_fixture(json: &str, residual_limit: f64) {
    let fixture: Fixture = serde_json::from_str(json).expect("fixture parses");
    println!(
        "\n{:<26} {:>9} {:>10} {:>10} {:>10} {:>10} {:>9}  (SciPy {})",
        "case", "cond", "residual", "scipy res", "dP/|P|", "dP scaled", "tol", fixture.scipy
    );
    let mut failures = Vec::new();
    for case in &fixture.cases {
        let (a, b, q, r) = case.abqr();
        let (p_ref, k_ref) = (matrix(&case.P), matrix(&case.K));
        let solution = match solve_care(&a, &b, &q, &r) {
            Ok(s) => s,
            Err(e) => {
                failures.push(format!("{}: {e}", case.name));
                continue;
            }
        };
        let dev_norm = (&solution.p - &p_ref).amax() / p_ref.norm();
        let dev_scaled = scaled_deviation(&solution.p, &p_ref);
        let dev_k = (&solution.k - &k_ref).amax() / k_ref.amax();
        let dev_eig = eigenvalue_deviation(&solution, &case.closed_loop_eigenvalues);
        println!(
            "{:<26} {:>9.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>9.1e}  dK {:.1e} dEig {:.1e}",
            case.name,
            case.condition_number,
            solution.relative_residual,
            case.scipy_relative_residual,
            dev_norm,
            dev_scaled,
            case.p_tolerance,
            dev_k,
            dev_eig
        );
        let mut fail = |what: String| failures.push(format!("{}: {what}", case.name));
        if exceeds(dev_scaled, case.p_tolerance) {
            fail(format!(
                "P deviates from SciPy by {dev_scaled:.2e} > {:.1e}",
                case.p_tolerance
            ));
        }
        if exceeds(dev_k, case.p_tolerance) {
            fail(format!("K deviates from SciPy by {dev_k:.2e}"));
        }
        if exceeds(solution.relative_residual, residual_limit) {
            fail(format!(
                "relative residual {:.2e}",
                solution.relative_residual
            ));
        }
        if solution.closed_loop_eigenvalues.len() != a.nrows()
            || solution
                .closed_loop_eigenvalues
                .iter()
                .any(|z| z.re.is_nan() || z.re >= 0.0)
        {
            fail(format!(
                "closed loop {:?}",
                solution.closed_loop_eigenvalues
            ));
        }
        // Closed-loop eigenvalues are more sensitive than P when K is large (nearly
        // uncontrollable case): allow 100 times the P tolerance.
        if exceeds(dev_eig, 100.0 * case.p_tolerance) {
            fail(format!("closed-loop eigenvalues deviate by {dev_eig:.2e}"));
        }
        // The reported residual is the public function's value.
        let again = relative_residual(&a, &b, &q, &r, &solution.p).unwrap();
        if again != solution.relative_residual {
            fail(format!("relative_residual() gives {again:e}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn riccati_aircraft_fixtures_agree_with_scipy() {
    check_fixture(
        include_str!("../../tools/fixtures/care_aircraft.json"),
        1e-10,
    );
}

#[test]
fn riccati_random_fixtures_agree_with_scipy() {
    check_fixture(include_str!("../../tools/fixtures/care_random.json"), 1e-10);
}

/// The badly scaled and lightly damped cases still meet 1e-10; the nearly uncontrollable one
/// (condition 2e7, where SciPy's own residual is 4e-10) is held to the same figure.
#[test]
fn riccati_ill_conditioned_fixtures_agree_with_scipy() {
    check_fixture(
        include_str!("../../tools/fixtures/care_ill_conditioned.json"),
        1e-10,
    );
}

/// Scalar CARE: 2 a p - b^2 p^2 / r + q = 0, stabilising root
/// p = r (a + sqrt(a^2 + b^2 q / r)) / b^2 = q / (sqrt(a^2 + b^2 q / r) - a) (no cancellation).
#[test]
fn riccati_scalar_closed_form() {
    for (a, b, q, r) in [
        (1.7f64, -1.49f64, 2.0f64, 0.5f64),
        (-0.3, 2.0, 1e-6, 100.0),
        (0.0, 1.0, 1.0, 1.0),
    ] {
        let exact = q / ((a * a + b * b * q / r).sqrt() - a);
        let s = solve_care(
            &m(1, 1, &[a]),
            &m(1, 1, &[b]),
            &m(1, 1, &[q]),
            &m(1, 1, &[r]),
        )
        .unwrap();
        assert!(
            (s.p[(0, 0)] - exact).abs() <= 1e-14 * exact,
            "{} vs {exact}",
            s.p[(0, 0)]
        );
        assert!((s.k[(0, 0)] - b * exact / r).abs() <= 1e-14 * (b * exact / r).abs());
        let pole = a - b * b * exact / r;
        assert!((s.closed_loop_eigenvalues[0].re - pole).abs() <= 1e-13 * pole.abs());
    }
}

/// Double integrator, Q = I, R = 1: P = [[sqrt 3, 1], [1, sqrt 3]], K = [1, sqrt 3].
#[test]
fn riccati_double_integrator_closed_form() {
    let s = solve_care(
        &m(2, 2, &[0.0, 1.0, 0.0, 0.0]),
        &m(2, 1, &[0.0, 1.0]),
        &DMatrix::identity(2, 2),
        &m(1, 1, &[1.0]),
    )
    .unwrap();
    let r3 = 3f64.sqrt();
    assert!(
        (&s.p - m(2, 2, &[r3, 1.0, 1.0, r3])).amax() < 1e-14,
        "{}",
        s.p
    );
    assert!((&s.k - m(1, 2, &[1.0, r3])).amax() < 1e-14, "{}", s.k);
    assert!(s.relative_residual < 1e-15, "{:e}", s.relative_residual);
}

/// A stable plant with Q = 0 needs no control: P = 0, K = 0, closed loop = open loop.
#[test]
fn riccati_zero_weight_on_stable_plant_gives_zero_gain() {
    let a = m(2, 2, &[-1.0, 3.0, 0.0, -2.0]);
    let s = solve_care(
        &a,
        &m(2, 1, &[1.0, 1.0]),
        &DMatrix::zeros(2, 2),
        &m(1, 1, &[1.0]),
    )
    .unwrap();
    assert!(s.p.amax() < 1e-14 && s.k.amax() < 1e-14, "{}", s.p);
    assert!((s.closed_loop_eigenvalues[0].re + 1.0).abs() < 1e-14);
    assert!((s.closed_loop_eigenvalues[1].re + 2.0).abs() < 1e-14);
}

/// The aircraft problem in other units (V in ft/s, h in ft, angles in degrees, w in ft s): the
/// solution must transform as P' = S^-1 P S^-1 with x' = S x, to rounding. The scalings are not
/// powers of two, so the balancing does not simply undo them.
#[test]
fn riccati_solution_is_independent_of_state_units() {
    let json = include_str!("../../tools/fixtures/care_aircraft.json");
    let case = &serde_json::from_str::<Fixture>(json).unwrap().cases[0];
    let (a, b, q, r) = case.abqr();
    let deg = 180.0 / std::f64::consts::PI;
    let s = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        1.0 / 0.3048,
        deg,
        1.0 / 0.3048,
        deg,
        deg,
        1.0 / 0.3048,
    ]));
    let si = s.clone().try_inverse().unwrap();
    let base = solve_care(&a, &b, &q, &r).unwrap();
    let moved = solve_care(&(&s * &a * &si), &(&s * &b), &(&si * &q * &si), &r).unwrap();
    let back = &s * &moved.p * &s;
    let dev = scaled_deviation(&back, &base.p);
    assert!(dev < 1e-10, "P in other units differs by {dev:e}");
    assert!(
        moved.relative_residual < 1e-10,
        "{:e}",
        moved.relative_residual
    );
}

/// Q = U diag(..) U' etc. with a fixed rotation, so that no structure of the test matrices
/// makes a mode visibly uncontrollable or unobservable.
fn rotation3() -> DMatrix<f64> {
    let (c1, s1) = (0.8f64, 0.6f64);
    let (c2, s2) = (0.28f64, 0.96f64);
    let g1 = m(3, 3, &[c1, -s1, 0.0, s1, c1, 0.0, 0.0, 0.0, 1.0]);
    let g2 = m(3, 3, &[1.0, 0.0, 0.0, 0.0, c2, -s2, 0.0, s2, c2]);
    g1 * g2
}

/// Asserts that `result` is a NoStabilisingSolution whose reason says each of `needles`.
fn refused_saying(result: Result<CareSolution, Error>, needles: &[&str]) {
    let why = match result {
        Err(Error::NoStabilisingSolution(why)) => why,
        other => panic!("expected NoStabilisingSolution, got {other:?}"),
    };
    for needle in needles {
        assert!(why.contains(needle), "{why}");
    }
}

#[test]
fn riccati_refuses_unstabilisable_pair_and_names_the_mode() {
    let u = rotation3();
    let a = &u * DMatrix::from_diagonal(&nalgebra::dvector![1.5, -1.0, -2.0]) * u.transpose();
    let b = &u * m(3, 1, &[0.0, 1.0, 1.0]); // reaches the stable modes only
    refused_saying(
        solve_care(&a, &b, &DMatrix::identity(3, 3), &m(1, 1, &[1.0])),
        &["not stabilisable", "1.500000"],
    );
}

/// An uncontrollable mode that is stable is no obstacle.
#[test]
fn riccati_accepts_uncontrollable_stable_mode() {
    let u = rotation3();
    let a = &u * DMatrix::from_diagonal(&nalgebra::dvector![-1.5, 1.0, -2.0]) * u.transpose();
    let b = &u * m(3, 1, &[0.0, 1.0, 1.0]);
    let s = solve_care(&a, &b, &DMatrix::identity(3, 3), &m(1, 1, &[1.0])).unwrap();
    assert!(s.relative_residual < 1e-13, "{:e}", s.relative_residual);
    assert!(s.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
    assert!(s
        .closed_loop_eigenvalues
        .iter()
        .any(|z| (z.re + 1.5).abs() < 1e-12));
}

#[test]
fn riccati_refuses_undetectable_weight_and_names_the_mode() {
    let u = rotation3();
    let a = &u * DMatrix::from_diagonal(&nalgebra::dvector![0.7, -1.0, -2.0]) * u.transpose();
    let b = &u * m(3, 1, &[1.0, 1.0, 1.0]);
    let q = &u * DMatrix::from_diagonal(&nalgebra::dvector![0.0, 1.0, 1.0]) * u.transpose();
    refused_saying(
        solve_care(&a, &b, &q, &m(1, 1, &[1.0])),
        &["not detectable", "0.700000"],
    );
}

/// An undamped oscillator that Q does not see: the Hamiltonian has eigenvalues +-i.
#[test]
fn riccati_refuses_unweighted_imaginary_axis_mode() {
    refused_saying(
        solve_care(
            &m(2, 2, &[0.0, 1.0, -1.0, 0.0]),
            &m(2, 1, &[0.0, 1.0]),
            &DMatrix::zeros(2, 2),
            &m(1, 1, &[1.0]),
        ),
        &["not detectable", "1.000000i"],
    );
}

/// The aircraft with its input moved onto the altitude integrator w, which feeds nothing: the
/// unstable short period (+1.43/s) and phugoid are then out of reach.
#[test]
fn riccati_refuses_aircraft_with_input_on_the_integrator_only() {
    let json = include_str!("../../tools/fixtures/care_aircraft.json");
    let case = &serde_json::from_str::<Fixture>(json).unwrap().cases[0];
    let b = m(6, 1, &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    refused_saying(
        solve_care(&matrix(&case.A), &b, &matrix(&case.Q), &matrix(&case.R)),
        &["not stabilisable"],
    );
}

/// An undamped oscillator with a tiny (but positive definite) weight: the closed-loop poles stay
/// within rounding of +-i, which the solver must refuse as an imaginary-axis Hamiltonian; with a
/// small but meaningful weight it must solve.
/// An undamped oscillator with a vanishing weight, Q = eps I: the stabilising solution exists
/// (Q > 0, (A, B) controllable) but its closed loop is damped by only sqrt(eps / 2). In closed
/// form, P = [[c (1 + b), b], [b, c]] with b = sqrt(1 + eps) - 1 and c = sqrt(eps + 2 b). The
/// solver finds it even for eps = 1e-20 (closed-loop Re -7.1e-11), where a test of the
/// Hamiltonian's eigenvalues against a tolerance of ||H|| before solving used to refuse it as
/// "on the imaginary axis".
#[test]
fn riccati_nearly_undamped_design_matches_its_closed_form() {
    let a = m(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    let b = m(2, 1, &[0.0, 1.0]);
    let r = m(1, 1, &[1.0]);
    for eps in [1e-20, 1e-12, 1e-4, 1.0] {
        let s = solve_care(&a, &b, &(DMatrix::identity(2, 2) * eps), &r).unwrap();
        let off = eps / (1.0 + (1.0 + eps).sqrt()); // sqrt(1 + eps) - 1 without cancellation
        let c = (eps + 2.0 * off).sqrt();
        let want = m(2, 2, &[c * (1.0 + off), off, off, c]);
        let dev = (&s.p - &want).amax() / want.amax();
        assert!(dev < 1e-12, "eps {eps:e}: P {} vs {}", s.p, want);
        assert!(s.relative_residual < 1e-14, "{:e}", s.relative_residual);
        let damping = -s.closed_loop_eigenvalues[0].re;
        assert!(
            (damping / (c / 2.0) - 1.0).abs() < 1e-12,
            "eps {eps:e}: Re {damping:e} vs -{:e}",
            c / 2.0
        );
    }
}

/// Larger random problems (no reference solver): residual, stability, symmetry, K = R^-1 B' P.
#[test]
fn riccati_larger_random_problems() {
    let mut uniform = care_cases::uniform_sequence(2026);
    let mut next = || uniform() - 0.5;
    for (n, k) in [(12, 2), (20, 3), (30, 4)] {
        let a = DMatrix::from_fn(n, n, |_, _| next());
        let b = DMatrix::from_fn(n, k, |_, _| next());
        let c = DMatrix::from_fn(n / 2, n, |_, _| next());
        let q = c.transpose() * c;
        let r = DMatrix::identity(k, k) * 0.5;
        let s = solve_care(&a, &b, &q, &r).unwrap();
        assert!(
            s.relative_residual < 1e-12,
            "n = {n}: {:e}",
            s.relative_residual
        );
        assert!(s.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
        assert_eq!(s.p, s.p.transpose());
        assert!((&s.k - b.transpose() * &s.p * 2.0).amax() < 1e-12 * s.k.amax());
        println!(
            "n = {n}, m = {k}: relative residual {:.2e}",
            s.relative_residual
        );
    }
}

fn invalid_field(result: Result<CareSolution, Error>) -> String {
    match result {
        Err(Error::InvalidInput { field, .. }) => field,
        other => panic!("expected InvalidInput, got {other:?}"),
    }
}

#[test]
fn riccati_rejects_malformed_input() {
    let a = m(2, 2, &[0.0, 1.0, 2.0, -1.0]);
    let b = m(2, 1, &[0.0, 1.0]);
    let q = DMatrix::identity(2, 2);
    let r = m(1, 1, &[1.0]);
    let two_inputs = |r2: &DMatrix<f64>| solve_care(&a, &DMatrix::identity(2, 2), &q, r2);
    let cases: Vec<(&str, Result<CareSolution, Error>)> = vec![
        ("A", solve_care(&m(2, 3, &[0.0; 6]), &b, &q, &r)),
        ("B", solve_care(&a, &m(3, 1, &[0.0, 1.0, 0.0]), &q, &r)),
        ("Q", solve_care(&a, &b, &DMatrix::identity(3, 3), &r)),
        ("R", solve_care(&a, &b, &q, &DMatrix::identity(2, 2))),
        (
            "A, B",
            solve_care(&a, &DMatrix::zeros(2, 0), &q, &DMatrix::zeros(0, 0)),
        ),
        (
            "A",
            solve_care(&m(2, 2, &[0.0, f64::NAN, 2.0, -1.0]), &b, &q, &r),
        ),
        ("Q", solve_care(&a, &b, &m(2, 2, &[1.0, 0.5, 0.4, 1.0]), &r)),
        (
            "Q",
            solve_care(&a, &b, &m(2, 2, &[1.0, 0.0, 0.0, -0.1]), &r),
        ),
        ("R", solve_care(&a, &b, &q, &m(1, 1, &[0.0]))),
        ("R", solve_care(&a, &b, &q, &m(1, 1, &[-2.0]))),
        // Two inputs, R indefinite and R not symmetric.
        ("R", two_inputs(&m(2, 2, &[1.0, 2.0, 2.0, 1.0]))),
        ("R", two_inputs(&m(2, 2, &[1.0, 0.3, 0.2, 1.0]))),
    ];
    for (expected, result) in cases {
        assert_eq!(invalid_field(result), expected);
    }
}

#[test]
fn riccati_relative_residual_measures_the_equation() {
    let a = m(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = m(2, 1, &[0.0, 1.0]);
    let (q, r) = (DMatrix::identity(2, 2), m(1, 1, &[1.0]));
    let r3 = 3f64.sqrt();
    let exact = m(2, 2, &[r3, 1.0, 1.0, r3]);
    assert!(relative_residual(&a, &b, &q, &r, &exact).unwrap() < 1e-15);
    // P = I: residual I + (A + A') - G = [[1, 1], [1, 0]] against ||Q|| + 2||PA|| + ||PGP||
    // = sqrt 2 + 2 + 1.
    let rel = relative_residual(&a, &b, &q, &r, &DMatrix::identity(2, 2)).unwrap();
    assert!(
        (rel - 3f64.sqrt() / (2f64.sqrt() + 3.0)).abs() < 1e-15,
        "{rel}"
    );
    assert!(matches!(
        relative_residual(&a, &b, &q, &r, &DMatrix::identity(3, 3)),
        Err(Error::InvalidInput { .. })
    ));
}

/// The fixture cases, all three files.
fn all_fixture_cases() -> Vec<Case> {
    [
        include_str!("../../tools/fixtures/care_aircraft.json"),
        include_str!("../../tools/fixtures/care_random.json"),
        include_str!("../../tools/fixtures/care_ill_conditioned.json"),
    ]
    .iter()
    .flat_map(|json| serde_json::from_str::<Fixture>(json).unwrap().cases)
    .collect()
}

/// A change of units brings a fixture to the magnitude caps: the problem, and the gain it must
/// have (that of SciPy, transformed).
struct Rescaled {
    what: &'static str,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    k: DMatrix<f64>,
}

fn rescalings(case: &Case) -> Vec<Rescaled> {
    let (a, b, q, r) = case.abqr();
    let k = matrix(&case.K);
    let largest = |xs: &[&DMatrix<f64>]| xs.iter().map(|x| x.amax()).fold(0.0, f64::max);
    let r_min = r.diagonal().min();
    let near_top = 0.99 * MAX_ENTRY;
    let near_floor = 1.01 * MIN_R_DIAGONAL;
    // Time t = tau / alpha: A, B, Q, R all times alpha, the same P and K.
    let alpha_up = near_top / largest(&[&a, &b, &q, &r]);
    let alpha_down = near_floor / r_min;
    // Weights in other units: Q, R times c, P times c, the same K.
    let c_up = near_top / largest(&[&q, &r]);
    let c_down = near_floor / r_min;
    // Both: A and B at the top, R at its floor (G = B R^-1 B' against Q at its most extreme).
    let alpha = near_top / largest(&[&a, &b]);
    let c = near_floor / (alpha * r_min);
    // States in other units, x = T z: A T^-1 A T, B T^-1 B, Q T Q T, K K T; the largest spread
    // (factors not powers of two) that keeps every entry within the cap.
    let n = a.nrows();
    let states = (1..=24)
        .rev()
        .map(|e| {
            let t: Vec<f64> = (0..n)
                .map(|i| 1.1 * 10f64.powf(e as f64 * (i as f64 / (n.max(2) - 1) as f64 - 0.5)))
                .collect();
            let at = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * t[j] / t[i]);
            let bt = DMatrix::from_fn(n, b.ncols(), |i, j| b[(i, j)] / t[i]);
            let qt = DMatrix::from_fn(n, n, |i, j| q[(i, j)] * t[i] * t[j]);
            let kt = DMatrix::from_fn(k.nrows(), n, |i, j| k[(i, j)] * t[j]);
            (at, bt, qt, kt)
        })
        .find(|(at, bt, qt, _)| largest(&[at, bt, qt]) <= MAX_ENTRY)
        .unwrap();
    vec![
        Rescaled {
            what: "time, entries up to the cap",
            a: &a * alpha_up,
            b: &b * alpha_up,
            q: &q * alpha_up,
            r: &r * alpha_up,
            k: k.clone(),
        },
        Rescaled {
            what: "time, R down to its floor",
            a: &a * alpha_down,
            b: &b * alpha_down,
            q: &q * alpha_down,
            r: &r * alpha_down,
            k: k.clone(),
        },
        Rescaled {
            what: "weights up to the cap",
            a: a.clone(),
            b: b.clone(),
            q: &q * c_up,
            r: &r * c_up,
            k: k.clone(),
        },
        Rescaled {
            what: "weights, R down to its floor",
            a: a.clone(),
            b: b.clone(),
            q: &q * c_down,
            r: &r * c_down,
            k: k.clone(),
        },
        Rescaled {
            what: "A, B at the cap and R at its floor",
            a: &a * alpha,
            b: &b * alpha,
            q: &q * (alpha * c),
            r: &r * (alpha * c),
            k: k.clone(),
        },
        Rescaled {
            what: "states, entries up to the cap",
            a: states.0,
            b: states.1,
            q: states.2,
            r,
            k: states.3,
        },
    ]
}

/// The magnitude caps are where the solver is still exact: every fixture, brought to the caps
/// by a change of time, weight or state units, gives SciPy's gain (transformed) to the
/// fixture's own tolerance, with a residual at rounding level.
#[test]
fn riccati_is_as_accurate_at_the_magnitude_caps_as_at_unit_scale() {
    let mut failures = Vec::new();
    for case in all_fixture_cases() {
        for s in rescalings(&case) {
            let label = format!("{} / {}", case.name, s.what);
            let largest = [&s.a, &s.b, &s.q, &s.r]
                .iter()
                .map(|x| x.amax())
                .fold(0.0, f64::max);
            assert!(largest <= MAX_ENTRY && s.r.diagonal().min() >= MIN_R_DIAGONAL);
            match solve_care(&s.a, &s.b, &s.q, &s.r) {
                Ok(solution) => {
                    let dev = (&solution.k - &s.k).amax() / s.k.amax();
                    if exceeds(dev, case.p_tolerance) || exceeds(solution.relative_residual, 1e-10)
                    {
                        failures.push(format!(
                            "{label}: dK {dev:.1e} (tolerance {:.0e}), residual {:.1e}",
                            case.p_tolerance, solution.relative_residual
                        ));
                    }
                }
                Err(e) => failures.push(format!("{label}: {e}")),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn riccati_refuses_entries_and_sizes_beyond_the_caps_naming_the_matrix_and_range() {
    let (b, q, r) = (m(1, 1, &[1.0]), m(1, 1, &[1.0]), m(1, 1, &[1.0]));
    // At the cap: solved (scalar closed form, K = a + sqrt(a^2 + 1) for b = q = r = 1).
    let s = solve_care(&m(1, 1, &[MAX_ENTRY]), &b, &q, &r).unwrap();
    assert!(
        (s.k[(0, 0)] / (2.0 * MAX_ENTRY) - 1.0).abs() < 1e-15,
        "{}",
        s.k
    );
    let refused = |result: Result<CareSolution, Error>| match result {
        Err(Error::InvalidInput { field, reason }) => format!("{field}: {reason}"),
        other => panic!("expected InvalidInput, got {other:?}"),
    };
    // The reported reproducer (1e300 made nalgebra's SVD panic) and just beyond the cap.
    for (name, value) in [
        ("A", 1e300),
        ("A", -1e300),
        ("A", MAX_ENTRY * (1.0 + 1e-15)),
    ] {
        let a = m(2, 2, &[value, 1.0, 0.0, 1.0]);
        let msg = refused(solve_care(
            &a,
            &m(2, 1, &[0.0, 1.0]),
            &DMatrix::identity(2, 2),
            &r,
        ));
        assert!(
            msg.starts_with(name) && msg.contains("entry (1, 1)"),
            "{msg}"
        );
        assert!(msg.contains("[-1e12, 1e12]"), "{msg}");
    }
    let msg = refused(solve_care(&m(1, 1, &[1.0]), &m(1, 1, &[-2e12]), &q, &r));
    assert!(msg.starts_with("B: entry (1, 1) = -2e12"), "{msg}");
    let msg = refused(solve_care(&m(1, 1, &[1.0]), &b, &m(1, 1, &[5e15]), &r));
    assert!(msg.starts_with("Q:"), "{msg}");
    let msg = refused(solve_care(&m(1, 1, &[1.0]), &b, &q, &m(1, 1, &[1e-13])));
    assert!(
        msg.starts_with("R:") && msg.contains("[1e-12, 1e12]"),
        "{msg}"
    );
    // Sizes: 51 states, 51 inputs.
    let n = MAX_DIMENSION + 1;
    let msg = refused(solve_care(
        &DMatrix::identity(n, n),
        &DMatrix::identity(n, 1),
        &DMatrix::identity(n, n),
        &r,
    ));
    assert!(
        msg.starts_with("A: has 51 states") && msg.contains("at most 50"),
        "{msg}"
    );
    let msg = refused(solve_care(
        &m(1, 1, &[1.0]),
        &DMatrix::from_element(1, n, 1.0),
        &q,
        &DMatrix::identity(n, n),
    ));
    assert!(
        msg.starts_with("B: has 51 inputs") && msg.contains("at most 50"),
        "{msg}"
    );
}

/// The worst case at the size cap (50 states, all unstable, 50 inputs, so one PBH test per mode
/// and a full-rank G) is solved to rounding level. (Its cost is measured by the criterion bench
/// "riccati worst case at the size cap" in benches/simulation.rs; n = 400 took 54 s before the
/// cap.)
#[test]
fn riccati_solves_the_worst_case_at_the_size_cap() {
    let (a, b) = care_cases::worst_case_at_the_size_cap();
    let n = MAX_DIMENSION;
    let s = solve_care(&a, &b, &DMatrix::identity(n, n), &DMatrix::identity(n, n)).unwrap();
    assert!(s.relative_residual < 1e-12, "{:e}", s.relative_residual);
    assert!(s.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
}

/// Inside the caps nothing panics and nothing wrong is returned: over a thousand random
/// problems with entries spread over 1e-12..1e12 (and tiny B against large A and R, where P
/// overflows), every answer is either an error or a finite P and K with a residual within
/// MAX_RELATIVE_RESIDUAL. Before that check existed, some of these returned residuals of 0.1
/// to 1, P not even positive semidefinite.
#[test]
fn riccati_inside_the_caps_answers_an_error_or_a_solution_never_a_panic_or_garbage() {
    let mut uniform = care_cases::uniform_sequence(12345);
    let (mut solved, mut refused) = (0, 0);
    for case in 0..1200 {
        let decades = [3.0, 6.0, 12.0][case % 3];
        let n = 1 + (uniform() * 5.0) as usize;
        let k = 1 + (uniform() * 3.0) as usize;
        let mut entry = |zero: f64| -> f64 {
            if uniform() < zero {
                return 0.0;
            }
            let mag = 10f64.powf(decades * (2.0 * uniform() - 1.0));
            if uniform() < 0.5 {
                -mag
            } else {
                mag
            }
        };
        let a = DMatrix::from_fn(n, n, |_, _| entry(0.2));
        let mut b = DMatrix::from_fn(n, k, |_, _| entry(0.2));
        if case % 50 == 0 {
            b *= 1e-150; // P ~ R A / B^2 overflows
        }
        let c = DMatrix::from_fn(n, n, |_, _| entry(0.3).clamp(-1e6, 1e6));
        let q = c.transpose() * c;
        let r0 = entry(0.0).abs();
        let r = DMatrix::from_fn(
            k,
            k,
            |i, j| if i == j { r0 * (1.0 + uniform()) } else { 0.0 },
        );
        let result = std::panic::catch_unwind(|| solve_care(&a, &b, &q, &r));
        match result.unwrap_or_else(|_| panic!("panic on A = {a}, B = {b}, Q = {q}, R = {r}")) {
            Ok(s) => {
                solved += 1;
                assert!(s.p.iter().chain(s.k.iter()).all(|v| v.is_finite()));
                assert!(s.relative_residual <= MAX_RELATIVE_RESIDUAL);
                assert!(s.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
            }
            Err(_) => refused += 1,
        }
    }
    println!("{solved} solved, {refused} refused");
    assert!(
        solved > 600,
        "most of these problems have a solution: {solved} solved"
    );
}

/// Why the Schur iteration of numerics::linalg is kept rather than nalgebra's, with nalgebra
/// 0.35, the pinned version. Its `Schur::try_new(m, f64::EPSILON, cap)` converges on
/// the Hamiltonian of every fixture above and on zero matrices (0.33 returned no form of a zero
/// matrix of size 3 or more, nalgebra issue #1291), but not on the closed loop A - B K of the
/// problem at the size cap in tests/cli.rs (A = -I, B = ones, Q = I, R = 1: 49 eigenvalues at
/// -1): unfinished after 10000 iterations, where the capped iteration here, with EISPACK's
/// exceptional shifts, takes a few steps (measured on nalgebra's form in `solve_care`: the
/// same problem was refused at n = 20, 30, 40 and 50). The capped iteration gives the zero
/// matrix its (trivial) form, every eigenvalue 0, and each of these matrices' form well inside
/// its cap.
#[test]
fn the_capped_schur_iteration_handles_what_nalgebra_0_35_does_not() {
    use aeroprop::numerics::linalg::{eigenvalues, real_schur_counted, schur_iteration_cap};
    use nalgebra::Schur;
    for n in 1..=12 {
        let zero = DMatrix::<f64>::zeros(n, n);
        let (u, t, steps) = real_schur_counted(&zero, "zero").expect("a zero matrix's form");
        assert_eq!(steps, 0);
        assert_eq!(t, zero);
        assert!((u.transpose() * &u - DMatrix::identity(n, n)).norm() < 1e-15);
        assert!(eigenvalues(&zero, "zero")
            .unwrap()
            .iter()
            .all(|z| z.norm_sqr() == 0.0));
        assert!(Schur::try_new(zero, f64::EPSILON, 30 * n.max(10)).is_some());
    }
    let json = include_str!("../../tools/fixtures/care_aircraft.json");
    let fixture: Fixture = serde_json::from_str(json).unwrap();
    for case in &fixture.cases {
        // The unbalanced Hamiltonian [[A, -B R^-1 B'], [-Q, -A']]: harder than the balanced
        // one (entries from 1e-7 to 2e3), still well inside the cap.
        let (a, b, q, r) = case.abqr();
        let n = a.nrows();
        let g = &b * r.clone().try_inverse().unwrap() * b.transpose();
        let mut h = DMatrix::zeros(2 * n, 2 * n);
        h.view_mut((0, 0), (n, n)).copy_from(&a);
        h.view_mut((0, n), (n, n)).copy_from(&(-g));
        h.view_mut((n, 0), (n, n)).copy_from(&(-q));
        h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
        let (u, t, steps) = real_schur_counted(&h, &case.name).expect("Schur form");
        let err = (&u * &t * u.transpose() - &h).norm() / h.norm();
        println!(
            "{:32} {steps:3} Francis steps, |U T U' - H| / |H| = {err:.1e}",
            case.name
        );
        assert!(err < 1e-13, "{}: {err:e}", case.name);
        assert!(steps < schur_iteration_cap(2 * n), "{}: {steps}", case.name);
        assert!(
            Schur::try_new(h, f64::EPSILON, 30 * (2 * n).max(10)).is_some(),
            "{}",
            case.name
        );
    }
    // The closed loop of the size-cap problem of tests/cli.rs.
    let n = MAX_DIMENSION;
    let a = -DMatrix::<f64>::identity(n, n);
    let b = DMatrix::<f64>::from_element(n, 1, 1.0);
    let s = solve_care(&a, &b, &DMatrix::identity(n, n), &DMatrix::identity(1, 1)).unwrap();
    let closed = &a - &b * &s.k;
    let (u, t, steps) = real_schur_counted(&closed, "A - B K").expect("Schur form");
    let err = (&u * &t * u.transpose() - &closed).norm() / closed.norm();
    println!("A - B K at n = {n}: {steps} Francis steps, |U T U' - X| / |X| = {err:.1e}");
    assert!(err < 1e-13, "{err:e}");
    assert!(steps < schur_iteration_cap(n), "{steps}");
    assert!(
        Schur::try_new(closed, f64::EPSILON, 10_000).is_none(),
        "nalgebra's Schur form now converges on A - B K: it could replace numerics::linalg's"
    );
}

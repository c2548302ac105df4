//! Classical loop margins of a single-input loop broken at its input (docs/model.md section 7):
//! the plant x' = A x + b u closed by u = -K x, so that the loop transfer function is
//!
//! ```text
//!     L(s) = K (sI - A)^-1 b,    closed loop x' = (A - b K) x  <=>  1 + L(s) = 0.
//! ```
//!
//! # Conventions (those of python-control's `stability_margins`, checked against it by
//! tools/fixtures/make_margins.py)
//! - A **phase crossover** is a frequency w >= 0 with Im L(jw) = 0 and Re L(jw) < 0 (w = 0
//!   counts when L(0) is finite and negative); its gain margin is 1 / |L(jw)|, reported in dB
//!   (20 log10). Of several, the one whose margin is nearest 1 (smallest |dB|) is reported, the
//!   lowest frequency on a tie. A margin below 0 dB is a lower gain margin: the loop goes
//!   unstable when its gain is *reduced* by that factor (the open loop is unstable).
//! - A **gain crossover** is a frequency w > 0 with |L(jw)| = 1; its phase margin is
//!   arg L(jw) + 180 deg brought into [-180, 180). Of several, the one with the smallest
//!   |margin| is reported, the lowest frequency on a tie.
//! - The **delay margin** is the smallest pure delay tau >= 0 in the loop that puts a closed-loop
//!   pole on the imaginary axis (at a gain crossover): min over all gain crossovers w_i of
//!   phi_i / w_i, phi_i the phase margin there taken in [0, 360) deg. For a stable closed loop
//!   that is the delay that destabilises it; for a loop already unstable (the aircraft's have a
//!   slow speed divergence, K_V = 0) it is the delay at which one more pole reaches the axis,
//!   which is what the loop around the gain crossover tolerates. It does not exist without a
//!   gain crossover (no delay moves a pole onto the axis). Where the reported phase margin is
//!   positive and its crossover the only one, the delay margin is PM / w_gc.
//! - A margin that does not exist is `None` (python-control writes inf for the margin and NaN
//!   for its frequency).
//!
//! # Method
//! L(jw) is computed from the state space, not from a transfer function's polynomials (whose
//! coefficients lose the accuracy of the states' different units): A, b, K are balanced by a
//! diagonal similarity of powers of two (exact, and L is invariant under it), then
//! (jw I - A) x = b is solved in real arithmetic as the 2n x 2n system
//! [[-A, -w I], [w I, -A]] [Re x; Im x] = [b; 0] by LU with partial pivoting. The crossovers are
//! bracketed on a logarithmic grid of [`POINTS_PER_DECADE`] points per decade from three decades
//! below the smallest nonzero eigenvalue modulus of A and A - b K to three above the largest,
//! refined near each lightly damped mode, and each bracket is bisected to the last bit.
//! Two crossovers closer together than one grid interval (1.2 %) outside a lightly damped
//! mode's refinement would be missed; the python-control fixtures check that none is here.

use crate::error::Error;
use crate::numerics::linalg::{self, sort_eigenvalues};
use crate::numerics::math;
use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

/// Grid density of the bracketing search.
pub const POINTS_PER_DECADE: usize = 200;
/// Largest loop order accepted (the aircraft's is 6).
pub const MAX_ORDER: usize = 50;

/// A loop broken at its (single) input: L(s) = K (sI - A)^-1 b.
#[derive(Debug, Clone, PartialEq)]
pub struct BrokenLoop {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub k: DMatrix<f64>,
}

/// The margins of a [`BrokenLoop`], with every crossover found.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopMargins {
    /// Eigenvalues of A - b K, sorted by decreasing real part.
    pub eigenvalues: Vec<Complex<f64>>,
    pub stable: bool,
    pub gain_margin_db: Option<f64>,
    pub phase_margin_deg: Option<f64>,
    pub gain_crossover_rad_s: Option<f64>,
    pub phase_crossover_rad_s: Option<f64>,
    pub delay_margin_s: Option<f64>,
    /// Every gain crossover, ascending, rad/s.
    pub gain_crossovers_rad_s: Vec<f64>,
    /// Every phase crossover (Re L < 0), ascending, rad/s.
    pub phase_crossovers_rad_s: Vec<f64>,
}

/// Frequency response points of a loop: `omega_rad_s`, `magnitude_db` and `phase_deg` (phase
/// continuous along the grid, the highest frequency's in (-360, 0]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyResponse {
    pub omega_rad_s: Vec<f64>,
    pub magnitude_db: Vec<f64>,
    pub phase_deg: Vec<f64>,
}

impl BrokenLoop {
    /// Checks shapes and finiteness; `what` names the loop in errors.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        k: DMatrix<f64>,
        what: &str,
    ) -> Result<BrokenLoop, Error> {
        let n = a.nrows();
        if n == 0 || n > MAX_ORDER || a.ncols() != n {
            return Err(Error::invalid(
                format!("{what}.A"),
                format!("must be square, 1 to {MAX_ORDER} states"),
            ));
        }
        if b.shape() != (n, 1) {
            return Err(Error::invalid(
                format!("{what}.B"),
                format!("must be {n} x 1 (one input)"),
            ));
        }
        if k.shape() != (1, n) {
            return Err(Error::invalid(
                format!("{what}.K"),
                format!("must be 1 x {n}"),
            ));
        }
        for (name, m) in [("A", &a), ("B", &b), ("K", &k)] {
            if m.iter().any(|v| !v.is_finite()) {
                return Err(Error::invalid(
                    format!("{what}.{name}"),
                    "has a non-finite entry",
                ));
            }
        }
        let (a, b, k) = balance(a, b, k);
        Ok(BrokenLoop { a, b, k })
    }

    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// L(jw), or None where jw I - A is singular (a pole of L on the imaginary axis).
    pub fn response(&self, omega: f64) -> Option<Complex<f64>> {
        let n = self.order();
        let mut m = DMatrix::zeros(2 * n, 2 * n);
        m.view_mut((0, 0), (n, n)).copy_from(&(-&self.a));
        m.view_mut((n, n), (n, n)).copy_from(&(-&self.a));
        for i in 0..n {
            m[(i, n + i)] = -omega;
            m[(n + i, i)] = omega;
        }
        let mut rhs = DVector::zeros(2 * n);
        rhs.rows_mut(0, n).copy_from(&self.b.column(0));
        let x = m.lu().solve(&rhs)?;
        let (mut re, mut im) = (0.0, 0.0);
        for i in 0..n {
            re += self.k[(0, i)] * x[i];
            im += self.k[(0, i)] * x[n + i];
        }
        let l = Complex::new(re, im);
        (re.is_finite() && im.is_finite()).then_some(l)
    }

    /// The eigenvalues of A - b K, sorted.
    pub fn closed_loop_eigenvalues(&self) -> Result<Vec<Complex<f64>>, Error> {
        let mut eig = linalg::eigenvalues(&(&self.a - &self.b * &self.k), "the closed loop")?;
        sort_eigenvalues(&mut eig);
        Ok(eig)
    }

    /// The grid the crossovers are bracketed on, ascending.
    pub fn grid(&self) -> Result<Vec<f64>, Error> {
        let open = linalg::eigenvalues(&self.a, "the open loop")?;
        let closed = self.closed_loop_eigenvalues()?;
        let moduli: Vec<f64> = open
            .iter()
            .chain(&closed)
            .map(|z| z.norm_sqr().sqrt())
            .filter(|&m| m > 0.0)
            .collect();
        let largest = moduli.iter().copied().fold(0.0, f64::max).max(1e-6);
        let smallest = moduli.iter().copied().fold(largest, f64::min);
        let (lo, hi) = ((smallest * 1e-3).max(largest * 1e-14), largest * 1e3);
        let decades = math::log10(hi / lo);
        let count = (decades * POINTS_PER_DECADE as f64).ceil() as usize + 1;
        let mut grid: Vec<f64> = (0..count)
            .map(|i| lo * math::powf(10.0, decades * i as f64 / (count - 1) as f64))
            .collect();
        // Lightly damped modes: points across the resonance, a quarter of its half-width apart.
        for z in open.iter().chain(&closed) {
            let m = z.norm_sqr().sqrt();
            if z.im > 0.0 && m > 0.0 && z.re.abs() < 0.1 * m {
                let width = z.re.abs().max(1e-6 * m);
                for j in -40..=40 {
                    let w = z.im + 0.25 * width * j as f64;
                    if w > lo && w < hi {
                        grid.push(w);
                    }
                }
            }
        }
        grid.sort_by(f64::total_cmp);
        grid.dedup();
        Ok(grid)
    }

    /// The loop's margins (module docs).
    pub fn margins(&self) -> Result<LoopMargins, Error> {
        let eigenvalues = self.closed_loop_eigenvalues()?;
        let stable = eigenvalues.iter().all(|z| z.re < 0.0);
        let grid = self.grid()?;
        let mut points: Vec<(f64, Complex<f64>)> = Vec::with_capacity(grid.len());
        for &w in &grid {
            if let Some(l) = self.response(w) {
                points.push((w, l));
            }
        }
        let gain = |w: f64| self.response(w).map(|l| l.norm_sqr() - 1.0);
        let imag = |w: f64| self.response(w).map(|l| l.im);
        let mut gain_crossovers = Vec::new();
        let mut phase_crossovers = Vec::new();
        // w = 0: a phase crossover when L(0) is finite and negative.
        if let Some(l0) = self.response(0.0) {
            if l0.re < 0.0 {
                phase_crossovers.push((0.0, l0));
            }
        }
        for pair in points.windows(2) {
            let ((w0, l0), (w1, l1)) = (pair[0], pair[1]);
            if (l0.norm_sqr() - 1.0).signum() != (l1.norm_sqr() - 1.0).signum() {
                if let Some(w) = bisect(gain, w0, w1) {
                    if let Some(l) = self.response(w) {
                        gain_crossovers.push((w, l));
                    }
                }
            }
            if l0.im.signum() != l1.im.signum() {
                if let Some(w) = bisect(imag, w0, w1) {
                    if let Some(l) = self.response(w) {
                        if l.re < 0.0 {
                            phase_crossovers.push((w, l));
                        }
                    }
                }
            }
        }
        let phase_margin = |l: &Complex<f64>| {
            let arg = math::atan2(l.im, l.re).to_degrees();
            arg.rem_euclid(360.0) - 180.0
        };
        // python-control: the margin nearest 1 (|ln GM| least), the first on a tie.
        let mut gm: Option<(f64, f64)> = None;
        for &(w, l) in &phase_crossovers {
            let margin = 1.0 / l.norm_sqr().sqrt();
            if gm.is_none_or(|(best, _)| math::ln(margin).abs() < math::ln(best).abs()) {
                gm = Some((margin, w));
            }
        }
        let mut pm: Option<(f64, f64)> = None;
        for (w, l) in &gain_crossovers {
            let margin = phase_margin(l);
            if pm.is_none_or(|(best, _)| margin.abs() < best.abs()) {
                pm = Some((margin, *w));
            }
        }
        let delay_margin_s = gain_crossovers
            .iter()
            .map(|(w, l)| phase_margin(l).rem_euclid(360.0).to_radians() / w)
            .reduce(f64::min);
        Ok(LoopMargins {
            eigenvalues,
            stable,
            gain_margin_db: gm.map(|(m, _)| 20.0 * math::log10(m)),
            phase_margin_deg: pm.map(|(m, _)| m),
            gain_crossover_rad_s: pm.map(|(_, w)| w),
            phase_crossover_rad_s: gm.map(|(_, w)| w),
            delay_margin_s,
            gain_crossovers_rad_s: gain_crossovers.iter().map(|&(w, _)| w).collect(),
            phase_crossovers_rad_s: phase_crossovers.iter().map(|&(w, _)| w).collect(),
        })
    }

    /// L(jw) on `count` points spaced logarithmically over [w_lo, w_hi], as magnitude (dB) and
    /// phase (deg, continuous from point to point, the last in (-360, 0]).
    pub fn frequency_response(
        &self,
        w_lo: f64,
        w_hi: f64,
        count: usize,
    ) -> Result<FrequencyResponse, Error> {
        if !(w_lo > 0.0 && w_hi > w_lo && w_hi.is_finite()) || count < 2 {
            return Err(Error::invalid(
                "frequencies",
                "need 0 < w_lo < w_hi and at least 2 points",
            ));
        }
        let decades = math::log10(w_hi / w_lo);
        let mut out = FrequencyResponse {
            omega_rad_s: Vec::with_capacity(count),
            magnitude_db: Vec::with_capacity(count),
            phase_deg: Vec::with_capacity(count),
        };
        // The phase is unwrapped from the highest frequency down, starting there in (-360, 0]:
        // near the crossovers, where the margins are read, it is then the branch on which the
        // phase crossover lies at -180 deg (a lightly damped mode further down may turn it by
        // nearly 180 deg between two points, and which way is then a matter of the grid).
        let mut points: Vec<(f64, Complex<f64>)> = Vec::with_capacity(count);
        for i in 0..count {
            let w = w_lo * math::powf(10.0, decades * i as f64 / (count - 1) as f64);
            if let Some(l) = self.response(w) {
                points.push((w, l));
            }
        }
        let mut phases = vec![0.0; points.len()];
        let mut last: Option<f64> = None;
        for (i, (_, l)) in points.iter().enumerate().rev() {
            let phase = math::atan2(l.im, l.re).to_degrees();
            let phase = match last {
                None if phase > 0.0 => phase - 360.0,
                None => phase,
                Some(p) => phase + 360.0 * ((p - phase) / 360.0).round(),
            };
            last = Some(phase);
            phases[i] = phase;
        }
        for ((w, l), phase) in points.iter().zip(phases) {
            out.omega_rad_s.push(*w);
            out.magnitude_db.push(10.0 * math::log10(l.norm_sqr()));
            out.phase_deg.push(phase);
        }
        Ok(out)
    }
}

/// The root of a continuous `f` between w0 and w1 (opposite signs), bisected until the bracket
/// is as narrow as floating point allows: the endpoint where |f| is smaller.
fn bisect<F: Fn(f64) -> Option<f64>>(f: F, mut w0: f64, mut w1: f64) -> Option<f64> {
    let (mut f0, mut f1) = (f(w0)?, f(w1)?);
    if f0 == 0.0 {
        return Some(w0);
    }
    if f1 == 0.0 {
        return Some(w1);
    }
    for _ in 0..200 {
        let mid = 0.5 * (w0 + w1);
        if mid <= w0 || mid >= w1 {
            break;
        }
        let fm = f(mid)?;
        if fm == 0.0 {
            return Some(mid);
        }
        if fm.signum() == f0.signum() {
            (w0, f0) = (mid, fm);
        } else {
            (w1, f1) = (mid, fm);
        }
    }
    Some(if f0.abs() <= f1.abs() { w0 } else { w1 })
}

/// A diagonal similarity T of powers of two (Parlett-Reinsch on A, without permutations):
/// A <- T^-1 A T, b <- T^-1 b, K <- K T. L(s) is unchanged, exactly.
fn balance(
    mut a: DMatrix<f64>,
    mut b: DMatrix<f64>,
    mut k: DMatrix<f64>,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = a.nrows();
    for _ in 0..100 {
        let mut changed = false;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].abs();
                    r += a[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let s = c + r;
            let (mut c2, mut r2) = (c, r);
            while c2 < r2 / 2.0 {
                f *= 2.0;
                c2 *= 2.0;
                r2 /= 2.0;
            }
            while c2 >= r2 * 2.0 {
                f /= 2.0;
                c2 /= 2.0;
                r2 *= 2.0;
            }
            if (c2 + r2) < 0.95 * s && f != 1.0 {
                changed = true;
                // x_i = f z_i: column i times f, row i divided by f.
                for j in 0..n {
                    a[(j, i)] *= f;
                    a[(i, j)] /= f;
                }
                b[(i, 0)] /= f;
                k[(0, i)] *= f;
            }
        }
        if !changed {
            break;
        }
    }
    (a, b, k)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn companion(den: &[f64], k: f64) -> BrokenLoop {
        // L(s) = k / (s^n + den[0] s^(n-1) + ... + den[n-1]) in controllable companion form.
        let n = den.len();
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n - 1 {
            a[(i, i + 1)] = 1.0;
        }
        for (j, c) in den.iter().rev().enumerate() {
            a[(n - 1, j)] = -c;
        }
        let mut b = DMatrix::zeros(n, 1);
        b[(n - 1, 0)] = 1.0;
        let mut kk = DMatrix::zeros(1, n);
        kk[(0, 0)] = k;
        BrokenLoop::new(a, b, kk, "loop").unwrap()
    }

    #[test]
    fn an_integrator_with_a_lag_has_its_closed_form_margins() {
        // L(s) = k / (s (s + a)): |L| = 1 at w^2 = (sqrt(a^4 + 4 k^2) - a^2) / 2, PM = 90 deg -
        // atan(w / a), no phase crossover (the phase reaches -180 deg only at infinity).
        let (a, k) = (2.0f64, 5.0f64);
        let m = companion(&[a, 0.0], k).margins().unwrap();
        let wc = (((a.powi(4) + 4.0 * k * k).sqrt() - a * a) / 2.0).sqrt();
        let pm = 90.0 - (wc / a).atan().to_degrees();
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        assert!(rel(m.gain_crossover_rad_s.unwrap(), wc) < 1e-9, "{m:?}");
        assert!(rel(m.phase_margin_deg.unwrap(), pm) < 1e-9, "{m:?}");
        assert!(
            rel(m.delay_margin_s.unwrap(), pm.to_radians() / wc) < 1e-9,
            "{m:?}"
        );
        assert_eq!(m.gain_margin_db, None);
        assert_eq!(m.phase_crossover_rad_s, None);
        assert!(m.stable);
    }

    #[test]
    fn a_triple_lag_has_its_closed_form_margins() {
        // L(s) = k / (s + 1)^3: phase -180 deg at w = sqrt(3), where |L| = k / 8; |L| = 1 at
        // w = sqrt(k^(2/3) - 1), PM = 180 - 3 atan(w) deg.
        let k = 4.0f64;
        let m = companion(&[3.0, 3.0, 1.0], k).margins().unwrap();
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        let wc = (k.powf(2.0 / 3.0) - 1.0).sqrt();
        let pm = 180.0 - 3.0 * wc.atan().to_degrees();
        assert!(
            rel(m.phase_crossover_rad_s.unwrap(), 3f64.sqrt()) < 1e-9,
            "{m:?}"
        );
        assert!(
            rel(m.gain_margin_db.unwrap(), 20.0 * (8.0 / k).log10()) < 1e-9,
            "{m:?}"
        );
        assert!(rel(m.gain_crossover_rad_s.unwrap(), wc) < 1e-9, "{m:?}");
        assert!(rel(m.phase_margin_deg.unwrap(), pm) < 1e-9, "{m:?}");
        assert!(
            rel(m.delay_margin_s.unwrap(), pm.to_radians() / wc) < 1e-9,
            "{m:?}"
        );
        // Past k = 8 the loop is unstable: negative margins, and the delay that brings one
        // more pole to the axis is (360 deg + PM) / w_gc.
        let k = 10.0f64;
        let unstable = companion(&[3.0, 3.0, 1.0], k).margins().unwrap();
        assert!(!unstable.stable && unstable.eigenvalues[0].re > 0.0);
        assert!(unstable.gain_margin_db.unwrap() < 0.0);
        let wc = (k.powf(2.0 / 3.0) - 1.0).sqrt();
        let pm = 180.0 - 3.0 * wc.atan().to_degrees();
        assert!(pm < 0.0 && rel(unstable.phase_margin_deg.unwrap(), pm) < 1e-9);
        let dm = (360.0 + pm).to_radians() / wc;
        assert!(
            rel(unstable.delay_margin_s.unwrap(), dm) < 1e-9,
            "{unstable:?}"
        );
    }

    #[test]
    fn balancing_leaves_the_response_unchanged() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1e4, -1e-4, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let k = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let balanced = BrokenLoop::new(a.clone(), b.clone(), k.clone(), "l").unwrap();
        assert_ne!(balanced.a, a);
        let raw = BrokenLoop { a, b, k };
        for w in [0.01, 0.3, 1.0, 7.0] {
            let (x, y) = (raw.response(w).unwrap(), balanced.response(w).unwrap());
            assert!(
                (x - y).norm_sqr().sqrt() < 1e-14 * x.norm_sqr().sqrt(),
                "{x} vs {y}"
            );
        }
    }

    #[test]
    fn the_frequency_response_is_the_closed_form_and_its_phase_reads_the_margins() {
        // k / (s + 1)^3: |L| = k / (1 + w^2)^1.5, arg L = -3 atan(w), -180 deg at sqrt(3).
        let k = 4.0f64;
        let r = companion(&[3.0, 3.0, 1.0], k)
            .frequency_response(0.01, 100.0, 201)
            .unwrap();
        for ((w, db), phase) in r.omega_rad_s.iter().zip(&r.magnitude_db).zip(&r.phase_deg) {
            let want_db = 20.0 * (k / (1.0 + w * w).powf(1.5)).log10();
            assert!((db - want_db).abs() < 1e-10, "{w}: {db} vs {want_db}");
            assert!(
                (phase + 3.0 * w.atan().to_degrees()).abs() < 1e-9,
                "{w}: {phase}"
            );
        }
        assert!(companion(&[1.0], 1.0)
            .frequency_response(1.0, 1.0, 5)
            .is_err());
    }

    #[test]
    fn bad_shapes_are_refused_by_name() {
        let a = DMatrix::zeros(2, 2);
        let e = BrokenLoop::new(a.clone(), DMatrix::zeros(3, 1), DMatrix::zeros(1, 2), "l");
        assert!(matches!(e, Err(Error::InvalidInput { field, .. }) if field == "l.B"));
        let e = BrokenLoop::new(
            a,
            DMatrix::zeros(2, 1),
            DMatrix::from_element(1, 2, f64::NAN),
            "l",
        );
        assert!(matches!(e, Err(Error::InvalidInput { field, .. }) if field == "l.K"));
    }
}

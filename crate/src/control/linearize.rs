//! Linearisation of the nonlinear model about a trim point.
//!
//! Method: central differences of the full right-hand side of eq. (1). Which thrust the model
//! sees is a [`ThrustView`]: the engine in the loop (thrust depends on alpha, Mach and altitude
//! through the engine model: A is the Jacobian of the coupled airframe-propulsion model), the
//! uncoupled model of docs/model.md section 4 (intake at the trim alpha, thrust moment at its
//! trim value), or thrust and thrust moment frozen at trim (the paper's airframe-only design
//! model, section 3.1: thrust a transfer variable, not a state-dependent force). The step for variable i is
//! h_i = eps^(1/3) max(|x_i|, s_i), the step that balances truncation (O(h^2)) against rounding
//! (O(eps/h)) for central differences, with floors s_i of 1 m/s, 1 mrad, 1 m, 1 mrad, 1 mrad/s
//! for the states and 1 mrad and 1e-3 for the inputs (de, phi1).

use crate::engine::{Fuel, ThrustModel};
use crate::error::Error;
use crate::numerics::linalg;
use crate::numerics::math;
use crate::vehicle::{State, Trim, Vehicle};
use nalgebra::{Complex, DMatrix, SMatrix, SVector};

pub type Matrix5 = SMatrix<f64, 5, 5>;
pub type Matrix5x2 = SMatrix<f64, 5, 2>;
type Vector5 = SVector<f64, 5>;

const STATE_FLOOR: [f64; 5] = [1.0, 1e-3, 1.0, 1e-3, 1e-3];
const INPUT_FLOOR: [f64; 2] = [1e-3, 1e-3];

/// The thrust a linear model sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ThrustView {
    /// The engine at the vehicle's actual alpha, Mach and altitude, its actual thrust moment
    /// (the coupled model, docs/model.md section 4).
    Coupled,
    /// The intake at the trim alpha (actual Mach and altitude), the thrust moment held at its
    /// trim value (the uncoupled model, docs/model.md section 4).
    Uncoupled,
    /// Thrust and thrust moment frozen at their trim values: the airframe alone, as the paper
    /// designs its controller (section 3.1).
    Frozen,
}

/// x' = A (x - x0) + B (u - u0), states [V, alpha, h, theta, q], inputs [de, phi1].
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    pub a: Matrix5,
    pub b: Matrix5x2,
    /// The derivatives of thrust (row 0, N/m) and thrust moment (row 1, N m/m) the model sees
    /// with respect to [V, alpha, h, theta, q, de, phi1]: all exactly zero when frozen.
    pub thrust_derivatives: [[f64; 7]; 2],
    /// The eigenvalues of A, computed by [`linearize`] with the capped Schur iteration.
    eigenvalues: Vec<Complex<f64>>,
}

impl Linearization {
    /// The open-loop eigenvalues (of A), sorted by [`sort_eigenvalues`].
    pub fn eigenvalues(&self) -> Vec<Complex<f64>> {
        self.eigenvalues.clone()
    }

    /// The elevator column alone: the controller's input (thrust is a transfer variable).
    pub fn b_elevator(&self) -> DMatrix<f64> {
        DMatrix::from_column_slice(5, 1, self.b.column(0).as_slice())
    }
}

pub use crate::numerics::linalg::sort_eigenvalues;

/// The linearisation with the engine in the loop ([`ThrustView::Coupled`]).
pub fn linearize(
    vehicle: &Vehicle,
    engine: &dyn ThrustModel,
    trim: &Trim,
) -> Result<Linearization, Error> {
    linearize_as(vehicle, engine, trim, ThrustView::Coupled)
}

/// The linearisation with the thrust seen as `view` says.
pub fn linearize_as(
    vehicle: &Vehicle,
    engine: &dyn ThrustModel,
    trim: &Trim,
    view: ThrustView,
) -> Result<Linearization, Error> {
    // The right-hand side of eq. (1), then the thrust and thrust moment the vehicle felt.
    let rhs = |x: [f64; 5], u: [f64; 2]| -> Result<[f64; 7], Error> {
        let state = State::from_array(x);
        let fuel = Fuel {
            phi1: u[1],
            phi2: trim.fuel.phi2,
        };
        let trim_thrust = &trim.propulsion;
        let (thrust, moment) = match view {
            ThrustView::Frozen => (
                trim_thrust.thrust_n_per_m,
                trim_thrust.thrust_moment_nm_per_m,
            ),
            ThrustView::Coupled => {
                let flight = vehicle.flight_condition(&state, state.alpha_rad)?;
                let p = engine.propulsion(&flight, fuel)?;
                (p.thrust_n_per_m, p.thrust_moment_nm_per_m)
            }
            ThrustView::Uncoupled => {
                let flight = vehicle.flight_condition(&state, trim.state.alpha_rad)?;
                let p = engine.propulsion(&flight, fuel)?;
                (p.thrust_n_per_m, trim_thrust.thrust_moment_nm_per_m)
            }
        };
        let d = vehicle
            .derivatives(&state, u[0], thrust, moment)?
            .to_array();
        Ok([d[0], d[1], d[2], d[3], d[4], thrust, moment])
    };
    let x0 = trim.state.to_array();
    let u0 = [trim.delta_e_rad, trim.fuel.phi1];
    let state_columns = columns(x0, &STATE_FLOOR, |x| rhs(x, u0))?;
    let input_columns = columns(u0, &INPUT_FLOOR, |u| rhs(x0, u))?;
    let mut a = Matrix5::zeros();
    let mut b = Matrix5x2::zeros();
    let mut thrust_derivatives = [[0.0; 7]; 2];
    for (j, column) in state_columns.iter().enumerate() {
        a.set_column(j, &Vector5::from_column_slice(&column[..5]));
        thrust_derivatives[0][j] = column[5];
        thrust_derivatives[1][j] = column[6];
    }
    for (j, column) in input_columns.iter().enumerate() {
        b.set_column(j, &Vector5::from_column_slice(&column[..5]));
        thrust_derivatives[0][5 + j] = column[5];
        thrust_derivatives[1][5 + j] = column[6];
    }
    // The capped Francis iteration of numerics::linalg (nalgebra's `complex_eigenvalues` has
    // no cap): an error, never an endless loop, if it does not converge.
    let a_dyn = DMatrix::from_column_slice(5, 5, a.as_slice());
    let eigenvalues = linalg::eigenvalues(&a_dyn, "the linearised model's A")?;
    Ok(Linearization {
        a,
        b,
        thrust_derivatives,
        eigenvalues,
    })
}

/// The derivatives of `f` along each component of `v0`, by central differences moving that
/// component alone (its step from `floor`).
fn columns<const M: usize, const N: usize>(
    v0: [f64; M],
    floor: &[f64; M],
    f: impl Fn([f64; M]) -> Result<[f64; N], Error>,
) -> Result<[[f64; N]; M], Error> {
    let mut columns = [[0.0; N]; M];
    for (j, column) in columns.iter_mut().enumerate() {
        *column = central_difference(
            |s| {
                let mut v = v0;
                v[j] += s;
                f(v)
            },
            step(v0[j], floor[j]),
        )?;
    }
    Ok(columns)
}

fn step(value: f64, floor: f64) -> f64 {
    math::cbrt(f64::EPSILON) * value.abs().max(floor)
}

/// The central difference; at the edge of a quantity's range (phi1 = 0 in a fixed-fuel trim,
/// where a step below is outside the model) the second-order one-sided difference on the side
/// that is inside, (-3 f(0) + 4 f(h) - f(2h)) / 2h.
fn central_difference<F, const N: usize>(f: F, h: f64) -> Result<[f64; N], Error>
where
    F: Fn(f64) -> Result<[f64; N], Error>,
{
    let (plus, minus) = (f(h), f(-h));
    let one_sided = |h: f64| -> Result<[f64; N], Error> {
        let (f0, f1, f2) = (f(0.0)?, f(h)?, f(2.0 * h)?);
        Ok(std::array::from_fn(|i| {
            (-3.0 * f0[i] + 4.0 * f1[i] - f2[i]) / (2.0 * h)
        }))
    };
    match (plus, minus) {
        (Ok(p), Ok(m)) => Ok(std::array::from_fn(|i| (p[i] - m[i]) / (2.0 * h))),
        (Ok(_), Err(Error::OutOfRange { .. })) => one_sided(h),
        (Err(Error::OutOfRange { .. }), Ok(_)) => one_sided(-h),
        (Err(e), _) | (_, Err(e)) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::units::{FT, LBF_PER_FT, SLUG};
    use crate::vehicle::trim::parker_reference;

    fn reference_linearization() -> Linearization {
        let (vehicle, engine, request) = parker_reference();
        let t = crate::vehicle::trim(&vehicle, &engine, &request).unwrap();
        linearize(&vehicle, &engine, &t).unwrap()
    }

    #[test]
    fn open_loop_eigenvalues_match_the_published_ones() {
        // Published: +1.694, -1.764 (short period), -0.00082 +- 0.0423i (phugoid), ~0 (altitude).
        let eig = reference_linearization().eigenvalues();
        let close = |z: &Complex<f64>, re: f64, im: f64, tol: f64| {
            (z.re - re).abs() < tol && (z.im - im).abs() < tol
        };
        assert!(close(&eig[0], 1.694, 0.0, 2e-3), "{eig:?}");
        assert!(eig.iter().any(|z| close(z, -1.764, 0.0, 2e-3)), "{eig:?}");
        assert!(
            eig.iter().any(|z| close(z, -0.00082, 0.0423, 1e-4)),
            "{eig:?}"
        );
        assert!(
            eig.iter().any(|z| close(z, -0.00082, -0.0423, 1e-4)),
            "{eig:?}"
        );
        assert!(eig.iter().any(|z| z.norm_sqr().sqrt() < 1e-3), "{eig:?}");
    }

    #[test]
    fn input_columns_have_the_published_magnitudes() {
        // Public linearization at a nearby point (alpha 1.5153 deg, Phi 0.2514, de 11.4635 deg):
        // dVdot/dde = -37.19 ft/s^2, dqdot/dde = -1.49 rad/s^2, dalphadot/dde = -0.01121 /s,
        // dVdot/dPhi = 24.43 ft/s^2, dqdot/dPhi = 0.123. dVdot/dde = -qbar S dC_D/dde / m grows
        // with de (C_D is quadratic in de), so it is compared after scaling to our trim de.
        let lin = reference_linearization();
        let b = lin.b;
        let cd_slope = |de_deg: f64| 2.0 * 0.81993 * de_deg.to_radians() + 2.7699e-4;
        let dvdot_dde = -37.19 * FT * cd_slope(12.539) / cd_slope(11.4635);
        assert!((b[(0, 0)] / dvdot_dde - 1.0).abs() < 0.005, "{b}");
        assert!((b[(1, 0)] / -0.01121 - 1.0).abs() < 0.03, "{b}");
        assert!((b[(4, 0)] / -1.49 - 1.0).abs() < 0.01, "{b}");
        assert!((b[(0, 1)] / (24.43 * FT) - 1.0).abs() < 0.03, "{b}");
        assert!((b[(4, 1)] / 0.123 - 1.0).abs() < 0.05, "{b}");
        // The pitch-rate row of the Phi column is z_T dT/dPhi / Iyy; check it analytically.
        let dt_dphi = (6.3785e3 + 3.5542e4 * 0.02870 + 2.6814e4 * 0.02870f64.powi(2)) * LBF_PER_FT;
        let expected = 8.36 * FT * dt_dphi / (5.0e5 * SLUG * FT);
        assert!(
            (b[(4, 1)] / expected - 1.0).abs() < 2e-2,
            "{} vs {expected}",
            b[(4, 1)]
        );
    }
}

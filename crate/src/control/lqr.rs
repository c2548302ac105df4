//! The LQR proportional-integral altitude-tracking law of the paper (eq. 5-21).
//!
//! The 5-state linear model is augmented with the integral of the altitude error,
//! w' = h_r - h, giving A_aug = [[A, 0], [-C, 0]], b_aug = [b; 0], C = [0 0 1 0 0]; the Riccati
//! solution of that system gives K = [K_vv, K_vh] and the law
//! de = de0 - K_vv (x - x0) - K_vh w (eq. 21). The elevator is clipped at its stop and the
//! integrator is frozen while the clip is active and integrating would drive the command further
//! into it (conditional-integration anti-windup).

use super::design_points::GainSchedule;
use super::linearize::{Linearization, ThrustView};
use super::riccati::{solve_care, CareSolution};
use crate::error::Error;
use crate::range::Range;
use crate::vehicle::{State, Trim};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Diagonal state weights on [V (m/s), alpha (rad), h (m), theta (rad), q (rad/s), w (m s)] and
/// the elevator weight R (per rad^2): eq. (8).
///
/// A zero weight on V drops V from the design model (K_V = 0). That is the default, because the
/// elevator alone cannot hold both altitude and speed: under altitude hold the speed mode sits at
/// a transmission zero of de -> h within about 1e-4 /s of the origin (time constant of hours), and
/// moving it takes gains of order 1 rad of elevator per m/s. The speed then drifts with the
/// thrust-drag balance, as in the paper's runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LqrWeights {
    pub q_diag: [f64; 6],
    pub r: f64,
    /// The linear model the gains are designed on (docs/model.md section 7).
    pub design_model: DesignModel,
    /// Designs along the corridor, the gains interpolated in Mach (control::schedule);
    /// absent: one design at the initial trim, held.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub schedule: Option<GainSchedule>,
}

/// The linear model an LQR design is computed on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DesignModel {
    /// The airframe alone, as the paper designs (section 3.1): thrust and thrust moment frozen
    /// at their trim values, so the controller knows none of the engine's slopes.
    #[default]
    Airframe,
    /// The airframe with the engine in the loop: thrust and thrust moment follow alpha, Mach and
    /// altitude as the coupled model's engine gives them.
    WithEngine,
}

impl DesignModel {
    /// The thrust the design's linearisation sees.
    pub fn thrust_view(self) -> ThrustView {
        match self {
            DesignModel::Airframe => ThrustView::Frozen,
            DesignModel::WithEngine => ThrustView::Coupled,
        }
    }
}

impl Default for LqrWeights {
    /// Calibrated once, to the paper's Fig. 7 behaviour (altitude followed with about 2 s of
    /// lag, no oscillation), and used unchanged in every case; see docs/controller.md.
    fn default() -> Self {
        LqrWeights {
            q_diag: [0.0, 0.0, 1.0, 0.0, 1.0, 1.0],
            r: 1.0,
            design_model: DesignModel::Airframe,
            schedule: None,
        }
    }
}

/// The range of each state weight: a weight of 1e8 on one state against r = 1e-8 asks for a
/// gain of order 1e8, still solvable; beyond these the Riccati problem is ill-posed in floating
/// point (its Hamiltonian's entries span more than 1e30).
pub const Q_WEIGHT: Range = Range::new("controller.q_diag[]", 0.0, 1e8, "");
/// The range of the elevator weight r.
pub const R_WEIGHT: Range = Range::new("controller.r", 1e-8, 1e10, "");

impl LqrWeights {
    pub fn validate(&self) -> Result<(), Error> {
        for (i, &q) in self.q_diag.iter().enumerate() {
            let (min, max) = Q_WEIGHT.bounds();
            Q_WEIGHT.check_within(&Q_WEIGHT.at(i), q, min, max)?;
        }
        R_WEIGHT.check(self.r)?;
        Ok(())
    }
}

/// The designed law, ready to run in the time loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AltitudeController {
    pub trim_state: State,
    pub trim_elevator_rad: f64,
    /// K = [K_vv (5), K_vh] on [V, alpha, h, theta, q, w].
    pub gain: [f64; 6],
    pub elevator_limit_rad: f64,
}

/// The controller with what its design produced, for display and checks.
#[derive(Debug, Clone)]
pub struct ControllerDesign {
    pub controller: AltitudeController,
    pub a_aug: DMatrix<f64>,
    pub b_aug: DMatrix<f64>,
    pub riccati: CareSolution,
}

/// A_aug and b_aug of eq. (7) from the 5-state linearisation.
pub fn augment(lin: &Linearization) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut a = DMatrix::zeros(6, 6);
    a.view_mut((0, 0), (5, 5)).copy_from(&lin.a);
    a[(5, 2)] = -1.0;
    let mut b = DMatrix::zeros(6, 1);
    b.view_mut((0, 0), (5, 1)).copy_from(&lin.b.column(0));
    (a, b)
}

pub fn design(
    lin: &Linearization,
    trim: &Trim,
    weights: &LqrWeights,
    elevator_limit_rad: f64,
) -> Result<ControllerDesign, Error> {
    weights.validate()?;
    let (a_aug, b_aug) = augment(lin);
    // Which states the design model keeps: all six, or all but V when V carries no weight.
    let kept: Vec<usize> = if weights.q_diag[0] == 0.0 {
        (1..6).collect()
    } else {
        (0..6).collect()
    };
    let a = a_aug.select_rows(&kept).select_columns(&kept);
    let b = b_aug.select_rows(&kept);
    let q_kept: Vec<f64> = kept.iter().map(|&i| weights.q_diag[i]).collect();
    let scale: Vec<f64> = kept.iter().map(|&i| STATE_SCALE[i]).collect();
    let q = DMatrix::from_diagonal(&DVector::from_vec(q_kept));
    let r = DMatrix::from_element(1, 1, weights.r);
    let riccati = solve_scaled(&a, &b, &q, &r, &scale)?;
    let mut gain = [0.0; 6];
    for (column, &state) in kept.iter().enumerate() {
        gain[state] = riccati.k[(0, column)];
    }
    Ok(ControllerDesign {
        controller: AltitudeController {
            trim_state: trim.state,
            trim_elevator_rad: trim.delta_e_rad,
            gain,
            elevator_limit_rad,
        },
        a_aug,
        b_aug,
        riccati,
    })
}

/// Typical magnitudes of [V, alpha, h, theta, q, w] (m/s, rad, m, rad, rad/s, m s): the units in
/// which the Riccati equation is solved.
const STATE_SCALE: [f64; 6] = [100.0, 0.01, 100.0, 0.01, 0.01, 100.0];

/// Solves the LQR problem in scaled states z = S^-1 x, where the entries of A span a few orders
/// of magnitude instead of ten (V in m/s beside alpha in rad), and maps P and K back.
/// The similarity transform leaves the optimal control law itself unchanged.
fn solve_scaled(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    scale: &[f64],
) -> Result<CareSolution, Error> {
    let s = DMatrix::from_diagonal(&DVector::from_row_slice(scale));
    let s_inv = DMatrix::from_diagonal(&DVector::from_iterator(
        scale.len(),
        scale.iter().map(|v| 1.0 / v),
    ));
    let scaled = solve_care(&(&s_inv * a * &s), &(&s_inv * b), &(&s * q * &s), r)?;
    Ok(CareSolution {
        p: &s_inv * &scaled.p * &s_inv,
        k: &scaled.k * &s_inv,
        ..scaled
    })
}

impl AltitudeController {
    /// de before the stop: de0 - K_vv (x - x0) - K_vh w.
    pub fn unclipped_elevator(&self, x: &State, w: f64) -> f64 {
        let (x, x0) = (x.to_array(), self.trim_state.to_array());
        let feedback: f64 = (0..5).map(|i| self.gain[i] * (x[i] - x0[i])).sum();
        self.trim_elevator_rad - feedback - self.gain[5] * w
    }

    /// The commanded elevator and whether it is on its stop.
    pub fn elevator(&self, x: &State, w: f64) -> (f64, bool) {
        let de = self.unclipped_elevator(x, w);
        let limit = self.elevator_limit_rad;
        (de.clamp(-limit, limit), de.abs() > limit)
    }

    /// w' = h_r - h, frozen while the elevator is on its stop and integrating would push the
    /// command further past it (d de / d w = -K_vh).
    pub fn integrator_rate(&self, x: &State, w: f64, altitude_ref_m: f64) -> f64 {
        let rate = altitude_ref_m - x.altitude_m;
        let de = self.unclipped_elevator(x, w);
        let push = -self.gain[5] * rate;
        let winding_up = (de > self.elevator_limit_rad && push > 0.0)
            || (de < -self.elevator_limit_rad && push < 0.0);
        if winding_up {
            0.0
        } else {
            rate
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::linearize;
    use crate::engine::{ParkerFit, ScramjetParams};
    use crate::vehicle::{trim, TrimKind, TrimRequest, Vehicle};
    use nalgebra::DVector;

    /// Linearisation and trim at the controller-check operating point (Mach 5, 22.03 km, a
    /// full trim in the standard atmosphere), Parker thrust.
    fn controller_check_point() -> (Linearization, Trim) {
        let vehicle = Vehicle::default();
        let altitude_m = 22_030.0;
        let air = vehicle.atmosphere.at(altitude_m).unwrap();
        let engine = ParkerFit::new(ScramjetParams::default().thrust_moment_arm_m);
        let request = TrimRequest {
            velocity_m_s: 5.0 * air.speed_of_sound_m_s,
            altitude_m,
            kind: TrimKind::Full,
            phi1: 0.3,
            phi2: 0.0,
        };
        let t = trim(&vehicle, &engine, &request).unwrap();
        (linearize(&vehicle, &engine, &t).unwrap(), t)
    }

    fn design_at_controller_check(weights: &LqrWeights) -> ControllerDesign {
        let (lin, t) = controller_check_point();
        design(&lin, &t, weights, 30f64.to_radians()).unwrap()
    }

    /// Linear closed loop following h_r = rate t for 20 s, then holding: returns the lag
    /// (h_r - h)/rate at 20 s and the largest overshoot after the hold starts, m.
    fn ramp_response(d: &ControllerDesign, rate: f64) -> (f64, f64) {
        let k = DMatrix::from_row_slice(1, 6, &d.controller.gain);
        let a_cl = &d.a_aug - &d.b_aug * k;
        let climb = 20.0 * rate;
        let f = |x: &DVector<f64>, t: f64| {
            let mut dx = &a_cl * x;
            dx[5] += rate * t.min(20.0);
            dx
        };
        let (dt, mut x, mut lag, mut overshoot) = (1e-3, DVector::zeros(6), 0.0, 0.0f64);
        for i in 0..40_000 {
            let t = i as f64 * dt;
            let k1 = f(&x, t);
            let k2 = f(&(&x + &k1 * (dt / 2.0)), t + dt / 2.0);
            let k3 = f(&(&x + &k2 * (dt / 2.0)), t + dt / 2.0);
            let k4 = f(&(&x + &k3 * dt), t + dt);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
            if i + 1 == 20_000 {
                lag = (climb - x[2]) / rate;
            }
            overshoot = overshoot.max(x[2] - climb);
        }
        (lag, overshoot)
    }

    #[test]
    fn default_weights_follow_altitude_with_about_two_seconds_of_lag() {
        let d = design_at_controller_check(&LqrWeights::default());
        let (lag, overshoot) = ramp_response(&d, 10.0);
        assert!((1.5..2.5).contains(&lag), "lag {lag:.2} s");
        assert!(overshoot < 0.01 * 200.0, "overshoot {overshoot:.2} m");
        assert!(
            d.riccati.relative_residual < 1e-10,
            "{}",
            d.riccati.relative_residual
        );
        // No oscillation in the tracking: the slowest closed-loop pole is real.
        let slowest = d
            .riccati
            .closed_loop_eigenvalues
            .iter()
            .max_by(|a, b| a.re.total_cmp(&b.re))
            .unwrap();
        assert!(slowest.re < 0.0 && slowest.im == 0.0, "{slowest}");
    }

    #[test]
    fn a_weight_on_speed_gives_a_stabilising_law_or_a_clear_refusal() {
        // Regulating V with the elevator alone is (nearly) unstabilisable; see LqrWeights.
        let weights = LqrWeights {
            q_diag: [1e-4, 0.0, 1.0, 0.0, 1.0, 1.0],
            ..LqrWeights::default()
        };
        let (lin, t) = controller_check_point();
        match design(&lin, &t, &weights, 0.5) {
            Err(Error::NoStabilisingSolution(why)) => assert!(!why.is_empty()),
            Ok(d) => {
                // If the solver does find the stabilising solution, it must be stabilising.
                assert!(d.riccati.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
            }
            Err(other) => panic!("unexpected error {other}"),
        }
    }

    #[test]
    fn elevator_clips_at_its_stop_and_the_integrator_stops_winding_up() {
        let d = design_at_controller_check(&LqrWeights::default());
        let c = &d.controller;
        let mut x = c.trim_state;
        x.altitude_m -= 1000.0; // far below the reference: a large nose-up demand
        let w = 0.0;
        let (de, saturated) = c.elevator(&x, w);
        let unclipped = c.unclipped_elevator(&x, w);
        assert!(saturated, "unclipped {unclipped}");
        assert_eq!(de.abs(), c.elevator_limit_rad);
        let rate = c.integrator_rate(&x, w, c.trim_state.altitude_m);
        // Integrating a positive error pushes de by -K_vh * rate; frozen when that is further in.
        let pushes_further = (-c.gain[5] * 1000.0).signum() == unclipped.signum();
        assert_eq!(rate == 0.0, pushes_further);
        assert_eq!(
            c.integrator_rate(&c.trim_state, 0.0, c.trim_state.altitude_m + 5.0),
            5.0
        );
    }
}

//! Gain scheduling of the altitude-tracking law in flight Mach (docs/controller.md, "Gain
//! schedule").
//!
//! The LQR law is designed at trims along the run's corridor (one per design Mach, at the
//! initial trim's dynamic pressure or at the initial altitude), and the gains are interpolated
//! linearly in the flight Mach between the designs, held at the first or last design's outside
//! them. Mach is the scheduling variable because the designs differ by it along the corridor
//! (dynamic pressure is held, altitude follows from the two) and because it moves slowly
//! against the loop: about 0.006 per second in the `acceleration` preset, against closed-loop
//! poles of 1 to 4 rad/s.
//!
//! The scheduled law is flown in its velocity form (Kaminer, Pascoal, Khargonekar and Coleman,
//! Automatica 31(1), 1995): the controller's state is the unclipped elevator u itself, with
//!
//! ```text
//!     u' = -K_vv(M) x' - K_vh(M) (h_r - h),   u(0) = de0 of the initial trim,
//! ```
//!
//! which with constant gains is the derivative of eq. (21), de = de0 - K_vv (x - x0) - K_vh w.
//! The position form with a scheduled trim point x0(M), de0(M) is not used: along a
//! constant-dynamic-pressure corridor the trim altitude climbs 2 H / V (about 9 m) per m/s of
//! speed, and K_h (about -2 rad/m) would turn that into a hidden speed feedback of some
//! 17 rad of elevator per m/s; in the velocity form no trim point enters the law, so nothing
//! of it is fed back, and the loop about any design's trim is that design's. The elevator is
//! continuous by construction (it is a state), the gains because they are interpolated
//! linearly, so crossing a design point is bumpless. The integrator is then u itself: it
//! holds the trim elevator the corridor needs, which the trim schedule would otherwise supply.
//! The anti-windup freezes the integral part, -K_vh (h_r - h), as the position form freezes w.

use crate::vehicle::{State, Trim};

pub use super::design_points::{DesignAltitude, GainSchedule, DESIGN_MACH, MAX_DESIGN_POINTS};
use super::lqr::ControllerDesign;

/// One design of a schedule: its trim and the LQR law designed there.
#[derive(Debug, Clone)]
pub struct DesignPoint {
    pub mach: f64,
    pub trim: Trim,
    /// The trim's dynamic pressure, Pa.
    pub q_pa: f64,
    pub design: ControllerDesign,
}

/// The scheduled law: the designs in ascending Mach (module docs).
#[derive(Debug, Clone)]
pub struct ScheduledLaw {
    pub points: Vec<DesignPoint>,
}

impl ScheduledLaw {
    /// K on [V, alpha, h, theta, q, w] at flight Mach `mach`: linear between the two designs
    /// around it, the nearest design's outside them; a design's own gains at its Mach.
    pub fn gain_at(&self, mach: f64) -> [f64; 6] {
        let points = &self.points;
        let gain = |i: usize| points[i].design.controller.gain;
        let upper = points.partition_point(|p| p.mach <= mach);
        if upper == 0 {
            return gain(0);
        }
        if upper == points.len() {
            return gain(points.len() - 1);
        }
        let (lo, hi) = (&points[upper - 1], &points[upper]);
        let s = (mach - lo.mach) / (hi.mach - lo.mach);
        let (g0, g1) = (gain(upper - 1), gain(upper));
        std::array::from_fn(|i| g0[i] + s * (g1[i] - g0[i]))
    }

    /// u' of the velocity form at flight Mach `mach`: -K_vv x' - K_vh (h_r - h), the integral
    /// part frozen while the unclipped elevator `u` is beyond `limit` and it would push it
    /// further (the position form's conditional integration).
    pub fn elevator_rate(
        &self,
        mach: f64,
        xdot: &State,
        u: f64,
        altitude_error_m: f64,
        limit: f64,
    ) -> f64 {
        let k = self.gain_at(mach);
        let rates = xdot.to_array();
        let proportional: f64 = (0..5).map(|i| k[i] * rates[i]).sum();
        let push = -k[5] * altitude_error_m;
        let winding_up = (u > limit && push > 0.0) || (u < -limit && push < 0.0);
        let integral = if winding_up { 0.0 } else { push };
        integral - proportional
    }
}

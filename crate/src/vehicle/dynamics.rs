//! Equations of motion of the rigid vehicle, per metre of span (paper eq. 1-2, docs/model.md
//! section 1).

use super::aero::AeroCoefficients;
use crate::engine::FlightCondition;
use crate::error::Error;
use crate::numerics::math;
use crate::numerics::units::{FT, G0, SLUG};
use crate::physics::atmosphere::Air;
use serde::{Deserialize, Serialize};

/// Mass and geometry of the vehicle, SI per metre of span.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleParams {
    pub mass_kg_per_m: f64,
    pub iyy_kg_m2_per_m: f64,
    pub reference_area_m2_per_m: f64,
    pub mean_chord_m: f64,
    // The thrust moment arm z_T (M_thrust = z_T T) is the engine's parameter
    // (`ScramjetParams::thrust_moment_arm_m`), which both engine models read.
    pub gravity_m_s2: f64,
    /// Elevator stop, rad, symmetric.
    pub elevator_limit_rad: f64,
    pub aero: AeroCoefficients,
}

impl Default for VehicleParams {
    fn default() -> Self {
        VehicleParams {
            mass_kg_per_m: 300.0 * SLUG / FT,
            iyy_kg_m2_per_m: 5.0e5 * SLUG * FT,
            reference_area_m2_per_m: 17.0 * FT,
            mean_chord_m: 17.0 * FT,
            gravity_m_s2: G0,
            // The source gives no stop; +-30 deg is a typical all-moving elevator's travel and
            // leaves room above the ~12-15 deg the fits need at trim.
            elevator_limit_rad: 30f64.to_radians(),
            aero: AeroCoefficients::default(),
        }
    }
}

/// The state x = [V, alpha, h, theta, q] of eq. (1), SI and rad.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct State {
    pub velocity_m_s: f64,
    pub alpha_rad: f64,
    pub altitude_m: f64,
    pub theta_rad: f64,
    pub q_rad_s: f64,
}

impl State {
    pub const NAMES: [&'static str; 5] = ["V", "alpha", "h", "theta", "q"];

    pub fn to_array(self) -> [f64; 5] {
        [
            self.velocity_m_s,
            self.alpha_rad,
            self.altitude_m,
            self.theta_rad,
            self.q_rad_s,
        ]
    }

    pub fn from_array(x: [f64; 5]) -> Self {
        State {
            velocity_m_s: x[0],
            alpha_rad: x[1],
            altitude_m: x[2],
            theta_rad: x[3],
            q_rad_s: x[4],
        }
    }

    pub fn flight_path_rad(&self) -> f64 {
        self.theta_rad - self.alpha_rad
    }
}

/// Forces and moments at one instant, per metre of span; what the result columns show.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Loads {
    pub dynamic_pressure_pa: f64,
    pub lift_n_per_m: f64,
    pub drag_n_per_m: f64,
    /// Aerodynamic pitching moment qbar S cbar C_M, N m/m.
    pub aero_moment_nm_per_m: f64,
    /// Total pitching moment about the centre of gravity, aerodynamic plus thrust, N m/m.
    pub pitch_moment_nm_per_m: f64,
}

/// The airframe in its atmosphere.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Vehicle {
    pub params: VehicleParams,
    pub atmosphere: Air,
}

impl Vehicle {
    /// What the engine sees at state `x`, with the intake at `intake_alpha_rad` (the actual alpha
    /// when coupled, the trim alpha when not).
    pub fn flight_condition(
        &self,
        x: &State,
        intake_alpha_rad: f64,
    ) -> Result<FlightCondition, Error> {
        let air = self.atmosphere.at(x.altitude_m)?;
        Ok(FlightCondition {
            mach: x.velocity_m_s / air.speed_of_sound_m_s,
            velocity_m_s: x.velocity_m_s,
            altitude_m: x.altitude_m,
            alpha_rad: intake_alpha_rad,
            air,
        })
    }

    pub fn loads(
        &self,
        x: &State,
        delta_e_rad: f64,
        thrust_moment_nm_per_m: f64,
    ) -> Result<Loads, Error> {
        let p = &self.params;
        let air = self.atmosphere.at(x.altitude_m)?;
        let qbar = 0.5 * air.density_kg_m3 * x.velocity_m_s * x.velocity_m_s;
        let qs = qbar * p.reference_area_m2_per_m;
        let aero_moment = qs * p.mean_chord_m * p.aero.moment(x.alpha_rad, delta_e_rad);
        Ok(Loads {
            dynamic_pressure_pa: qbar,
            lift_n_per_m: qs * p.aero.lift(x.alpha_rad, delta_e_rad),
            drag_n_per_m: qs * p.aero.drag(x.alpha_rad, delta_e_rad),
            aero_moment_nm_per_m: aero_moment,
            pitch_moment_nm_per_m: aero_moment + thrust_moment_nm_per_m,
        })
    }

    /// Right-hand side of eq. (1) for given elevator, thrust and thrust moment.
    pub fn derivatives(
        &self,
        x: &State,
        delta_e_rad: f64,
        thrust_n_per_m: f64,
        thrust_moment_nm_per_m: f64,
    ) -> Result<State, Error> {
        // Written so that NaN fails too.
        if x.velocity_m_s.is_nan() || x.velocity_m_s <= 0.0 {
            return Err(Error::invalid("velocity_m_s", "must be positive"));
        }
        let p = &self.params;
        let loads = self.loads(x, delta_e_rad, thrust_moment_nm_per_m)?;
        let (m, v, g) = (p.mass_kg_per_m, x.velocity_m_s, p.gravity_m_s2);
        let (sin_a, cos_a) = math::sin_cos(x.alpha_rad);
        let gamma = x.flight_path_rad();
        Ok(State {
            velocity_m_s: (thrust_n_per_m * cos_a - loads.drag_n_per_m) / m - g * math::sin(gamma),
            alpha_rad: -(loads.lift_n_per_m + thrust_n_per_m * sin_a) / (m * v)
                + x.q_rad_s
                + g * math::cos(gamma) / v,
            altitude_m: v * math::sin(gamma),
            theta_rad: x.q_rad_s,
            q_rad_s: loads.pitch_moment_nm_per_m / p.iyy_kg_m2_per_m,
        })
    }
}

//! Parker et al. (2007) polynomial thrust fit: the zero-dimensional engine the source paper argues
//! against, kept as the published reference for the vehicle.

use super::{FlightCondition, Fuel, Mode, Propulsion};
use crate::numerics::units::LBF_PER_FT;

/// T = C_T^a3 a^3 + C_T^a2 a^2 + C_T^a a + C_T^0, each C_T^k = b_(2k+1) Phi + b_(2k+2), with Phi
/// the total equivalence ratio (phi1 + phi2: the fit has a single fuel input).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParkerFit {
    /// b1..b8 in lbf/ft per rad^k, as published.
    pub b_lbf_per_ft: [f64; 8],
    /// Thrust moment arm z_T, m.
    pub z_t_m: f64,
}

impl ParkerFit {
    pub fn new(z_t_m: f64) -> Self {
        ParkerFit {
            b_lbf_per_ft: [
                -3.7693e5, -3.7225e4, 2.6814e4, -1.7277e4, 3.5542e4, -2.4216e3, 6.3785e3, -1.0090e2,
            ],
            z_t_m,
        }
    }

    pub fn evaluate(&self, flight: &FlightCondition, fuel: Fuel) -> Propulsion {
        let b = &self.b_lbf_per_ft;
        let phi = fuel.total();
        let a = flight.alpha_rad;
        let c3 = b[0] * phi + b[1];
        let c2 = b[2] * phi + b[3];
        let c1 = b[4] * phi + b[5];
        let c0 = b[6] * phi + b[7];
        let thrust = (((c3 * a + c2) * a + c1) * a + c0) * LBF_PER_FT;
        Propulsion {
            thrust_n_per_m: thrust,
            thrust_moment_nm_per_m: self.z_t_m * thrust,
            mdot_air_kg_s_per_m: None,
            margin: None,
            mode: Mode::Unmodelled,
        }
    }
}

//! The rigid-body longitudinal model of the vehicle (paper eq. 1-2): aerodynamic fits, the
//! equations of motion, and trim.

/// Angle of attack outside which the aerodynamic fits are not trusted, deg: the time loop
/// stops a run there, and the operability map's alpha axis must lie within it.
pub const ALPHA_ENVELOPE_DEG: (f64, f64) = (-10.0, 20.0);

pub mod aero;
pub mod corridor;
pub mod dynamics;
pub mod trim;

pub use aero::AeroCoefficients;
pub use dynamics::{Loads, State, Vehicle, VehicleParams};
pub use trim::{parker_reference, trim, Trim, TrimKind, TrimRequest};

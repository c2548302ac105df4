//! The rigid-body longitudinal model of the vehicle (paper eq. 1-2): aerodynamic fits, the
//! equations of motion, and trim.

pub mod aero;
pub mod dynamics;
pub mod trim;

pub use aero::AeroCoefficients;
pub use dynamics::{Loads, State, Vehicle, VehicleParams};
pub use trim::{parker_reference, trim, Trim, TrimKind, TrimRequest};

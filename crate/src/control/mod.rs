//! Flight control: linearisation about trim, the algebraic Riccati equation, and the LQR
//! proportional-integral altitude-tracking law of the paper (eq. 4-21).

pub mod linearize;
pub mod lqr;
pub mod riccati;

pub use linearize::{linearize, Linearization};
pub use lqr::{AltitudeController, LqrWeights};

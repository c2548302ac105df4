//! Flight control: linearisation about trim, the algebraic Riccati equation, and the LQR
//! proportional-integral altitude-tracking law of the paper (eq. 4-21).

pub mod design_points;
pub mod linearize;
pub mod lqr;
pub mod margins;
pub mod riccati;
pub mod schedule;

pub use linearize::{linearize, linearize_as, Linearization, ThrustView};
pub use lqr::{AltitudeController, DesignModel, LqrWeights};
pub use schedule::{DesignAltitude, GainSchedule, ScheduledLaw};

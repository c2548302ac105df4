//! The shared numerics the models are built on, apart from the physics and the models that use
//! them: the one-variable solvers ([`roots`]), the iterative linear algebra ([`linalg`]), the
//! transcendental functions every target computes alike (`math`) and the unit constants of the
//! source model ([`units`]). Each iteration takes its tolerance and cap and says when it fails.

pub mod linalg;
pub(crate) mod math;
pub mod roots;
pub mod units;

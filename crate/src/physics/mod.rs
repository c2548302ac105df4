//! The physics the models share, apart from the models (engine, vehicle, control) that use it:
//! perfect-gas relations ([`gas`]), the thermally perfect gas ([`thermo`]) and the atmosphere
//! ([`atmosphere`]).

pub mod atmosphere;
pub mod gas;
pub mod thermo;

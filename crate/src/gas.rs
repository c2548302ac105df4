//! Perfect-gas constants and relations shared by the atmosphere and the engine.

/// Ratio of specific heats of cold air.
pub const GAMMA_AIR: f64 = 1.4;
/// Specific gas constant of air, J/(kg K): R* / M0 of the U.S. Standard Atmosphere 1976.
pub const R_AIR: f64 = 8314.32 / 28.9644;

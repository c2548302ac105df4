//! Unit conversions used at the edges (the source model is in US customary units per foot of span).

pub const FT: f64 = 0.3048;
pub const SLUG: f64 = 14.593_902_9;
pub const LBF: f64 = 4.448_221_6;
/// lbf per ft of span -> N per m of span.
pub const LBF_PER_FT: f64 = LBF / FT;
/// Standard gravity, m/s^2 (constant in the source model).
pub const G0: f64 = 9.806_65;

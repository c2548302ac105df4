//! Combustor: area, heat release, wall heat loss, friction and fuel mass addition as sources of
//! the generalised quasi-1-D flow ([`crate::engine::flow_ode`]), and the flows it can carry:
//! - attached, supersonic from entrance to exit;
//! - behind a separated core: from the isolator exit the core takes heat at the constant
//!   pressure of the separated region around it until it fills the duct
//!   ([`separated`]), then attached;
//! - through a thermal throat ([`throat`]): sonic there, reached from the supersonic side
//!   (decelerating) or the subsonic side (accelerating), supersonic after it;
//! - with a normal shock inside it ([`shock`]), where a supersonic flow meets the subsonic
//!   flow a throat downstream demands.
//!
//! Which of these the engine settles on is decided with the isolator, in
//! [`crate::engine::dual_mode`].
//!
//! Files by concern: `grid` (geometry, mixing, the march stations, built once per engine),
//! `field` (composition and the total-enthalpy law for one evaluation, and the stations of
//! the flow equations), `attached_march` (the attached march on the grid), `throat`, `separated`,
//! `shock`.

pub mod attached_march;
pub mod field;
pub mod grid;
pub mod separated;
pub mod shock;
pub mod throat;

pub use field::Combustor;
pub use grid::Grid;
pub use throat::{Branch, Throat};

/// A march state: position (from the combustor entrance), w = (M^2 - 1)^2 and the static
/// temperature that goes with it (the next Newton iteration's hint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    pub x: f64,
    pub w: f64,
    pub t: f64,
}

/// One point of the combustor flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowPoint {
    /// From the combustor entrance, m.
    pub x: f64,
    /// Mach number of the core (of the whole duct where the flow is attached).
    pub mach: f64,
    pub p_pa: f64,
    pub t_k: f64,
    /// Total temperature, from the total enthalpy: h(Tt) = H.
    pub tt_k: f64,
    pub velocity_m_s: f64,
    /// Air plus mixed fuel, kg/(s m).
    pub mdot_kg_s: f64,
    /// Duct area and the core's (equal where the flow is attached), m^2 per m of span.
    pub area_m2: f64,
    pub core_area_m2: f64,
    pub gamma: f64,
}

impl FlowPoint {
    /// Stream thrust p A + mdot V over the duct (the separated region at the core's
    /// pressure carries no momentum), N/m.
    pub fn stream_thrust(&self) -> f64 {
        self.p_pa * self.area_m2 + self.mdot_kg_s * self.velocity_m_s
    }
}

/// A normal shock inside the combustor: where, and the states either side of it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CombustorShock {
    /// From the combustor entrance, m.
    pub x: f64,
    pub mach_before: f64,
    pub mach_after: f64,
    pub p_before_pa: f64,
    pub p_after_pa: f64,
}

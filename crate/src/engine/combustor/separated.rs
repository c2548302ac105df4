//! The separated core: between the isolator exit and the point where it fills the duct again.
//!
//! The separated wall flow cannot hold a pressure gradient (Heiser & Pratt sec. 6.3, dual-mode
//! combustion), so the core takes its heat at the back pressure p3 of the isolator exit. At
//! constant pressure and without wall shear (the wall is in the separated region), its
//! momentum changes only by the axial momentum of the fuel injected into it:
//! d(mdot V) = y V dmdot, so mdot V = (mdot V)_3 (mdot/mdot_3)^y. With the total enthalpy H(x)
//! (the same law as the attached flow, wall loss included) the core's temperature follows
//! from h(T) = H - V^2/2 and its area from A_c = mdot R T / (p3 V). Nothing is marched: the
//! core at any x is closed-form. It reattaches where A_c = A: there the attached flow starts
//! with the core's state, which conserves mass, momentum (the wall force being p3 times the
//! area the separated region covers) and energy.

use super::field::Combustor;
use super::{FlowPoint, Node};
use crate::engine::flow_ode::{Side, Station};
use crate::numerics::math;

/// The core that leaves the isolator at back pressure p3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeparatedCore {
    pub p3_pa: f64,
    /// mdot V of the core at the isolator exit, N/m.
    pub momentum3: f64,
}

impl Combustor<'_> {
    /// mdot V the core carries at a station: its exit momentum grown by the fuel's axial
    /// momentum.
    pub fn core_momentum(&self, core: &SeparatedCore, station: &Station) -> f64 {
        let y = self.p.fuel_axial_velocity_ratio;
        let growth = 1.0 + station.composition.fuel_air_ratio;
        if y == 0.0 {
            core.momentum3
        } else {
            core.momentum3 * math::powf(growth, y)
        }
    }

    /// The separated core at x (`None` where it cannot carry the stream: no momentum, or too
    /// little enthalpy left for its velocity).
    pub fn core_point(&self, core: &SeparatedCore, x: f64, hint: f64) -> Option<FlowPoint> {
        let station = self.station_near(x);
        let mdot = self.mdot(&station);
        let v = self.core_momentum(core, &station) / mdot;
        if v.is_nan() || v <= 0.0 {
            return None;
        }
        let gas = &station.gas;
        let t = gas
            .temperature_from_enthalpy(station.h_total - 0.5 * v * v, hint)
            .ok()?;
        let gamma = gas.gamma(t);
        Some(FlowPoint {
            x,
            mach: v / (gamma * gas.r * t).sqrt(),
            p_pa: core.p3_pa,
            t_k: t,
            tt_k: gas.temperature_from_enthalpy(station.h_total, t).ok()?,
            velocity_m_s: v,
            mdot_kg_s: mdot,
            area_m2: self.area(x),
            core_area_m2: mdot * gas.r * t / (core.p3_pa * v),
            gamma,
        })
    }

    /// How far an attached state at a node is from being the separated core's at its own
    /// pressure: mdot V - (mdot V)_core, with `momentum3(p)` the momentum the isolator gives
    /// a core at back pressure p. Zero where the core, at the attached flow's pressure, has
    /// the attached flow's velocity: it fills the duct there (same mass flow, enthalpy and
    /// pressure). Returns the residual and the node's pressure.
    pub fn reattachment_residual(
        &self,
        node: &Node,
        side: Side,
        momentum3: impl FnOnce(f64) -> Option<f64>,
    ) -> Option<(f64, f64)> {
        let station = self.station_near(node.x);
        let u = side.mach_squared(node.w);
        let t = self.temperature(&station, u, node.t);
        let (p, v) = self.pressure_velocity(&station, node.x, u, t);
        let core = SeparatedCore {
            p3_pa: p,
            momentum3: momentum3(p)?,
        };
        Some((
            self.mdot(&station) * v - self.core_momentum(&core, &station),
            p,
        ))
    }
}

//! Nozzle and aft-body expansion from the combustor exit (station 4) to the exit area
//! (station 10), with an efficiency on the static-enthalpy drop:
//! h4 - h = eta_n (h4 - h_s), h_s the isentropic value at the same area ratio.
//! Mass and total enthalpy are conserved exactly; the efficiency takes total pressure.

use super::combustor::FlowPoint;
use crate::error::Error;
use crate::gas::{self, Branch};

/// Gas data the expansion needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gas {
    pub gamma: f64,
    pub r: f64,
}

/// State at one area of the expansion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Expanded {
    pub mach: f64,
    pub p_pa: f64,
    pub t_k: f64,
    pub velocity_m_s: f64,
}

/// Expands the combustor-exit flow to `area_m2` (>= the exit area of the combustor).
pub fn expand(
    gas: Gas,
    start: &FlowPoint,
    area_m2: f64,
    efficiency: f64,
) -> Result<Expanded, Error> {
    let g = gas.gamma;
    let branch = if start.mach >= 1.0 {
        Branch::Supersonic
    } else {
        Branch::Subsonic
    };
    let ratio = gas::area_ratio(g, start.mach.max(1e-9)) * area_m2 / start.area_m2;
    let m_s = gas::mach_from_area_ratio(g, ratio.max(1.0), branch)?;
    let t_s = start.tt_k * gas::t_over_tt(g, m_s);
    let t = start.t_k - efficiency * (start.t_k - t_s);
    let cp = gas::cp(g, gas.r);
    let velocity = (2.0 * cp * (start.tt_k - t)).max(0.0).sqrt();
    let density = start.mdot_kg_s / (velocity.max(1e-9) * area_m2);
    Ok(Expanded {
        mach: velocity / (g * gas.r * t).sqrt(),
        p_pa: density * gas.r * t,
        t_k: t,
        velocity_m_s: velocity,
    })
}

//! Nozzle and aft-body expansion from the combustor exit (station 4) to the exit area
//! (station 10), frozen composition, with an efficiency on the static-enthalpy drop:
//! h4 - h = eta_n (h4 - h_s), h_s the isentropic value at the same area.
//!
//! The isentropic state at an area A has the entropy of station 4, s(T) - R ln p = s4, its
//! total enthalpy, h(T) + V^2/2 = H, and its mass flow, p V A / (R T) = mdot: one equation in
//! T, solved on the supersonic side (T between the fits' lower end and the start's
//! temperature). Mass and total enthalpy are conserved exactly; the efficiency costs total
//! pressure.

use super::combustor::FlowPoint;
use crate::error::Error;
use crate::numerics::math;
use crate::numerics::roots::{self, Tolerance};
use crate::physics::thermo::{Gas, T_MIN_K};

/// The isentropic temperature to 1e-13 relative.
const EXPANSION_TOLERANCE: Tolerance = Tolerance::new(1e-13, 0.0, 200);

/// State at one area of the expansion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Expanded {
    pub mach: f64,
    pub p_pa: f64,
    pub t_k: f64,
    pub velocity_m_s: f64,
}

/// Expands the combustor-exit flow (supersonic or sonic) of the gas `gas` to `area_m2`
/// (at least the combustor's exit area).
pub fn expand(
    gas: &Gas,
    start: &FlowPoint,
    area_m2: f64,
    efficiency: f64,
) -> Result<Expanded, Error> {
    let (t4, p4, v4) = (start.t_k, start.p_pa, start.velocity_m_s);
    let h4 = gas.enthalpy(t4);
    let h_total = h4 + 0.5 * v4 * v4;
    let s4 = gas.entropy(t4);
    let ln_mdot = math::ln(start.mdot_kg_s);
    // ln(rho V A) - ln(mdot) along the isentrope: positive at station 4 (A4 < A) for a
    // supersonic start, falling towards the cold end where V -> V_max and rho -> 0.
    let excess = |t: f64| {
        let ln_p = math::ln(p4) + (gas.entropy(t) - s4) / gas.r;
        let v2 = 2.0 * (h_total - gas.enthalpy(t));
        if v2 <= 0.0 {
            return f64::NEG_INFINITY;
        }
        ln_p - math::ln(gas.r * t) + 0.5 * math::ln(v2) + math::ln(area_m2) - ln_mdot
    };
    let t_s = if area_m2 <= start.area_m2 {
        t4
    } else {
        let lo = T_MIN_K.max(1e-3 * t4);
        let at_cold = excess(lo);
        if at_cold.is_finite() && at_cold > 0.0 {
            return Err(Error::Infeasible(format!(
                "the nozzle expansion to {area_m2:.3} m^2/m leaves the gas data's range \
                 (below {T_MIN_K} K)"
            )));
        }
        // Newton's method on the supersonic side, where the excess rises with T: its slope is
        // d ln p/dT - 1/T + d ln V/dT = cp/(R T) - 1/T - cp/V^2. The first guess is the
        // hypersonic limit of the area-Mach relation, T ~ A^-(gamma - 1).
        let g4 = gas.gamma(t4);
        let guess = (t4 * math::powf(start.area_m2 / area_m2, g4 - 1.0)).clamp(lo, t4);
        roots::newton(
            |t| {
                let cp = gas.cp(t);
                let v2 = 2.0 * (h_total - gas.enthalpy(t));
                (excess(t), cp / (gas.r * t) - 1.0 / t - cp / v2.max(1e-300))
            },
            guess,
            lo,
            t4,
            EXPANSION_TOLERANCE,
            "nozzle expansion",
        )?
    };
    let h_s = gas.enthalpy(t_s);
    let h = h4 - efficiency * (h4 - h_s);
    let t = gas.temperature_from_enthalpy(h, t_s)?;
    let velocity = (2.0 * (h_total - h)).max(0.0).sqrt();
    let density = start.mdot_kg_s / (velocity.max(1e-9) * area_m2);
    Ok(Expanded {
        mach: velocity / gas.sound_speed(t),
        p_pa: density * gas.r * t,
        t_k: t,
        velocity_m_s: velocity,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::gas::{self, Branch};
    use crate::physics::thermo::Thermo;

    /// A calorically perfect expansion is the isentropic area-Mach relation.
    #[test]
    fn a_calorically_perfect_expansion_follows_the_area_mach_relation() {
        let (g, r) = (1.4, 287.0);
        let gas_ = Thermo::calorically_perfect(g, r).air();
        let (m4, t4, p4, a4) = (1.5, 1200.0, 2e5, 0.3);
        let v4 = m4 * (g * r * t4).sqrt();
        let start = FlowPoint {
            x: 0.0,
            mach: m4,
            p_pa: p4,
            t_k: t4,
            tt_k: t4 * gas::psi(g, m4),
            velocity_m_s: v4,
            mdot_kg_s: p4 / (r * t4) * v4 * a4,
            area_m2: a4,
            core_area_m2: a4,
            gamma: g,
        };
        let ratio = 3.0;
        let e = expand(&gas_, &start, ratio * a4, 1.0).unwrap();
        let want = gas::mach_from_area_ratio(g, gas::area_ratio(g, m4) * ratio, Branch::Supersonic)
            .unwrap();
        assert!((e.mach - want).abs() < 1e-9 * want, "{} vs {want}", e.mach);
        let p_want = p4 * gas::p_over_pt(g, want) / gas::p_over_pt(g, m4);
        assert!((e.p_pa - p_want).abs() < 1e-8 * p_want);
        // An inefficient nozzle ends hotter and slower, with the same mass flow.
        let lossy = expand(&gas_, &start, ratio * a4, 0.9).unwrap();
        assert!(lossy.t_k > e.t_k && lossy.velocity_m_s < e.velocity_m_s);
    }
}

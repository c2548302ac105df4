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
    let m_s = match branch {
        Branch::Supersonic => supersonic_mach(g, ratio.max(1.0), start.mach),
        Branch::Subsonic => None,
    };
    let m_s = match m_s {
        Some(m) => m,
        None => gas::mach_from_area_ratio(g, ratio.max(1.0), branch)?,
    };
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

/// Supersonic Mach number of an area ratio A/A* >= 1, given a Mach number `below` >= 1 that
/// does not exceed it (the expansion only accelerates the flow). Newton's method in l = ln M on
/// F(l) = ln(A/A*) - ln(ratio), whose slope is (M^2 - 1) / psi and which is convex for M > 1,
/// so that from the right it converges without overshoot; it starts from the large-Mach
/// asymptote A/A* ~ (2/(g+1))^e ((g-1)/2)^e M^(2/(g-1)), which lies to the right of the root.
/// The general inverse ([`gas::mach_from_area_ratio`]) brackets ln M from 0 to ln 1e4 with a
/// difference quotient for the slope and costs several times more; this one agrees with it to
/// rounding (3 to 6 steps). `None` if it does not converge (the caller falls back).
fn supersonic_mach(g: f64, ratio: f64, below: f64) -> Option<f64> {
    let e = 0.5 * (g + 1.0) / (g - 1.0);
    let ln_ratio = ratio.ln();
    let f = |l: f64| {
        let m = l.exp();
        let psi = gas::psi(g, m);
        (
            e * (2.0 * psi / (g + 1.0)).ln() - l - ln_ratio,
            (m * m - 1.0) / psi,
        )
    };
    let asymptote = 0.5 * (g - 1.0) * (ln_ratio - e * ((g - 1.0) / (g + 1.0)).ln());
    let lo = below.max(1.0).ln();
    super::newton_in_bracket(f, asymptote, lo, 1e4_f64.ln()).map(f64::exp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_supersonic_inverse_agrees_with_the_general_one() {
        for g in [1.2, 1.3, 1.4] {
            for ratio in [1.0, 1.0001, 1.05, 1.7, 4.0, 17.0, 250.0, 1e4] {
                for below in [1.0, 1.0001, 1.5] {
                    let want = gas::mach_from_area_ratio(g, ratio, Branch::Supersonic).unwrap();
                    if below > want {
                        continue;
                    }
                    let got = supersonic_mach(g, ratio, below)
                        .unwrap_or_else(|| panic!("{g} {ratio} {below}"));
                    // At A/A* = 1 the root is double: either answer is good to sqrt(eps) only.
                    let tol = if ratio == 1.0 { 1e-7 } else { 1e-13 };
                    assert!(
                        (got - want).abs() <= tol * want,
                        "g {g}, A/A* {ratio}, from {below}: {got} vs {want}"
                    );
                }
            }
        }
    }
}

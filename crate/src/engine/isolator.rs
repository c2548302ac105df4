//! Isolator and shock train: how much back pressure the constant-area isolator can hold, how
//! long the shock train that holds it is, and whether it still fits.
//!
//! - Heiser & Pratt (*Hypersonic Airbreathing Propulsion*, 1994, sec. 6.2): mass, momentum and
//!   energy across a constant-area isolator whose supersonic core at M3 fills only part of the
//!   exit (the wall flow is separated):
//!   p3/p2 = 1 + g M2^2 - g M2 M3 sqrt(psi2/psi3).
//!   When the exit flow is subsonic and fills the duct the same balances are the normal shock:
//!   its pressure ratio is the most the isolator can hold.
//! - Waltrup & Billig (1973) for the length of the train:
//!   s (M2^2 - 1) Re_theta^(1/4) / sqrt(H theta) = 50 (p3/p2 - 1) + 170 (p3/p2 - 1)^2.

use crate::error::Error;
use crate::gas;
use serde::Serialize;

/// Heiser & Pratt pressure ratio for a core Mach M3 at the isolator exit.
pub fn heiser_pratt_pressure_ratio(g: f64, m2: f64, m3: f64) -> f64 {
    1.0 + g * m2 * m2 - g * m2 * m3 * (gas::psi(g, m2) / gas::psi(g, m3)).sqrt()
}

/// Core Mach M3 that holds a pressure ratio p3/p2 (1 <= p3/p2 <= normal-shock limit).
/// M/sqrt(psi(M)) is monotonic, so the inverse is closed-form.
pub fn heiser_pratt_core_mach(g: f64, m2: f64, pressure_ratio: f64) -> Result<f64, Error> {
    Error::check_range(
        "isolator pressure ratio",
        pressure_ratio,
        1.0,
        normal_shock_limit(g, m2),
    )?;
    let c = (1.0 + g * m2 * m2 - pressure_ratio) / (g * m2 * gas::psi(g, m2).sqrt());
    // M^2 / psi(M) = c^2  ->  M^2 = c^2 / (1 - (g-1)/2 c^2).
    let c2 = c * c;
    Ok((c2 / (1.0 - 0.5 * (g - 1.0) * c2)).sqrt())
}

/// Supersonic Mach number at the end of a constant-area duct with friction (Fanno flow) that
/// leaves `four_cf_l_d` of the friction parameter 4 cf L*/D, given a Mach number `above` on
/// the supersonic branch whose own parameter is at least that (friction only slows the flow).
/// In v = 1/M^2 the parameter is F(v) = (v - 1)/g + (g+1)/(2g) ln((g+1)/(2v + g - 1)),
/// decreasing and convex on (0, 1) with F'(v) = 2 (v - 1) / (g (2v + g - 1)), so Newton's
/// method from v = 1/above^2 (left of the root) converges without overshoot. The general
/// inverse ([`gas::fanno_mach_from_friction`]) brackets ln M from 0 to ln 1e4 with a
/// difference quotient for the slope; this one agrees with it to rounding (3 to 6 steps).
/// `None` if it does not converge.
pub fn fanno_supersonic_mach(g: f64, four_cf_l_d: f64, above: f64) -> Option<f64> {
    let c = 0.5 * (g + 1.0) / g;
    let f = |v: f64| {
        (
            (v - 1.0) / g + c * ((g + 1.0) / (2.0 * v + g - 1.0)).ln() - four_cf_l_d,
            2.0 * (v - 1.0) / (g * (2.0 * v + g - 1.0)),
        )
    };
    let v0 = 1.0 / (above * above);
    if f(v0).0 <= 0.0 {
        // No friction to spend (to rounding): the Mach number is unchanged.
        return Some(above);
    }
    super::newton_in_bracket(f, v0, v0, 1.0).map(|v| 1.0 / v.sqrt())
}

/// The largest p3/p2 a constant-area isolator can hold: the normal shock at M2.
pub fn normal_shock_limit(g: f64, m2: f64) -> f64 {
    1.0 + 2.0 * g / (g + 1.0) * (m2 * m2 - 1.0)
}

/// Boundary-layer data the Waltrup-Billig correlation needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrainScale {
    pub m2: f64,
    pub height_m: f64,
    pub momentum_thickness_m: f64,
    /// Reynolds number on the momentum thickness at the isolator entrance.
    pub re_theta: f64,
}

impl TrainScale {
    /// Length per unit of the correlation's right-hand side: sqrt(H theta)/((M2^2-1) Re^(1/4)).
    fn length_scale(&self) -> f64 {
        (self.height_m * self.momentum_thickness_m).sqrt()
            / ((self.m2 * self.m2 - 1.0) * self.re_theta.powf(0.25))
    }

    /// Waltrup-Billig shock-train length for a pressure ratio p3/p2.
    pub fn length(&self, pressure_ratio: f64) -> f64 {
        let d = (pressure_ratio - 1.0).max(0.0);
        self.length_scale() * (50.0 * d + 170.0 * d * d)
    }

    /// Inverse: the pressure ratio reached a distance s behind the train's leading edge (the
    /// correlation read as a wall-pressure distribution, as Waltrup & Billig plotted it).
    pub fn pressure_ratio_at(&self, s: f64) -> f64 {
        let rhs = s.max(0.0) / self.length_scale();
        // 170 d^2 + 50 d - rhs = 0.
        1.0 + (-50.0 + (2500.0 + 680.0 * rhs).sqrt()) / 340.0
    }
}

/// Where the shock train stands for a required pressure ratio, and what it leaves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShockTrain {
    /// p3/p2 the combustor demands.
    pub pressure_ratio: f64,
    /// The normal-shock limit at M2.
    pub pressure_ratio_limit: f64,
    /// Waltrup-Billig length, m (may exceed the isolator: then it does not fit).
    pub length_m: f64,
    /// x of the leading edge (train end minus train length, floored at 0), m.
    pub start_m: f64,
    /// x where the train ends: the isolator exit, or a shock inside the combustor, m.
    pub end_m: f64,
    /// 1 - s/L_iso clipped to [0, 1].
    pub margin: f64,
    /// The train fits in the isolator and the pressure ratio is within the limit.
    pub holds: bool,
}

/// The train that holds `pressure_ratio` and ends at `end_m` (x from the isolator entrance;
/// the isolator exit, or further downstream when the shock stands in the combustor). The
/// margin is the part of the isolator the train leaves free.
pub fn shock_train(
    g: f64,
    scale: &TrainScale,
    isolator_length_m: f64,
    pressure_ratio: f64,
    end_m: f64,
) -> ShockTrain {
    let limit = normal_shock_limit(g, scale.m2);
    let length = scale.length(pressure_ratio);
    let start = end_m - length;
    let occupied = (isolator_length_m - start).max(0.0);
    ShockTrain {
        pressure_ratio,
        pressure_ratio_limit: limit,
        length_m: length,
        start_m: start.max(0.0),
        end_m,
        margin: (1.0 - occupied / isolator_length_m).clamp(0.0, 1.0),
        holds: start >= 0.0 && pressure_ratio <= limit,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gas::Branch;
    const G: f64 = 1.4;

    #[test]
    fn heiser_pratt_with_a_full_subsonic_exit_is_the_normal_shock() {
        for m2 in [1.5, 2.0, 2.5, 3.0] {
            let ns = gas::normal_shock(G, m2).unwrap();
            let pr = heiser_pratt_pressure_ratio(G, m2, ns.mach2);
            assert!(
                (pr - ns.p2_p1).abs() < 1e-12 * ns.p2_p1,
                "{m2}: {pr} vs {}",
                ns.p2_p1
            );
            assert!((normal_shock_limit(G, m2) - ns.p2_p1).abs() < 1e-12 * ns.p2_p1);
        }
    }

    #[test]
    fn the_fanno_inverse_agrees_with_the_general_one() {
        for g in [1.3, 1.4] {
            for m2 in [1.2, 2.0, 3.5, 6.0] {
                let full = gas::fanno(g, m2).four_cf_l_d;
                for fraction in [0.0, 1e-6, 0.3, 0.9, 1.0] {
                    let fld = fraction * full;
                    let want = gas::fanno_mach_from_friction(g, fld, Branch::Supersonic).unwrap();
                    let got = fanno_supersonic_mach(g, fld, m2).unwrap();
                    // At 4 cf L*/D = 0 (M = 1) the root is double: good to sqrt(eps) only.
                    let tol = if fld == 0.0 { 1e-7 } else { 1e-12 };
                    assert!(
                        (got - want).abs() <= tol * want,
                        "g {g}, M2 {m2}, 4cfL/D {fld}: {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn core_mach_inverts_the_pressure_ratio() {
        let m2 = 2.2;
        assert!((heiser_pratt_core_mach(G, m2, 1.0).unwrap() - m2).abs() < 1e-12);
        for pr in [1.5, 3.0, 5.0] {
            let m3 = heiser_pratt_core_mach(G, m2, pr).unwrap();
            assert!((heiser_pratt_pressure_ratio(G, m2, m3) - pr).abs() < 1e-12);
        }
        assert!(heiser_pratt_core_mach(G, m2, 7.0).is_err());
    }

    #[test]
    fn waltrup_billig_length_and_distribution_agree() {
        let scale = TrainScale {
            m2: 2.0,
            height_m: 0.1,
            momentum_thickness_m: 1e-3,
            re_theta: 1e4,
        };
        // sqrt(1e-4) / (3 * 10) * (50 * 2 + 170 * 4) = 0.01/30 * 780 = 0.26 m.
        assert!((scale.length(3.0) - 0.26).abs() < 1e-12);
        assert!((scale.pressure_ratio_at(0.26) - 3.0).abs() < 1e-12);
        assert_eq!(scale.length(0.9), 0.0);
    }
}

//! Perfect-gas constants and relations shared by the atmosphere and the engine.
//!
//! Every relation takes the ratio of specific heats `g` explicitly (the engine uses cold air,
//! [`GAMMA_AIR`]); Mach numbers and ratios are dimensionless. The closed forms are those of any
//! gas-dynamics text (Anderson, *Modern Compressible Flow*; Shapiro); the inverses solve them with
//! the shared bracketed root finder ([`crate::numerics::roots`]) and return an [`Error`] when the
//! requested value has no solution or the solve does not converge, never NaN.

use crate::error::Error;
use crate::numerics::math;
use crate::numerics::roots::{self, Tolerance};

/// Ratio of specific heats of cold air.
pub const GAMMA_AIR: f64 = 1.4;
/// Specific gas constant of air, J/(kg K): R* / M0 of the U.S. Standard Atmosphere 1976.
pub const R_AIR: f64 = 8314.32 / 28.9644;

/// Specific heat at constant pressure of a perfect gas, J/(kg K).
pub fn cp(g: f64, r: f64) -> f64 {
    g * r / (g - 1.0)
}

/// Which of the two solutions of a relation that is not monotonic in Mach.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Branch {
    Subsonic,
    Supersonic,
}

// ---------------------------------------------------------------- isentropic flow

/// psi = Tt/T = 1 + (g - 1) M^2 / 2.
pub fn psi(g: f64, m: f64) -> f64 {
    1.0 + 0.5 * (g - 1.0) * m * m
}

/// T/Tt.
pub fn t_over_tt(g: f64, m: f64) -> f64 {
    1.0 / psi(g, m)
}

/// p/pt.
pub fn p_over_pt(g: f64, m: f64) -> f64 {
    math::powf(psi(g, m), -g / (g - 1.0))
}

/// rho/rho_t.
pub fn rho_over_rhot(g: f64, m: f64) -> f64 {
    math::powf(psi(g, m), -1.0 / (g - 1.0))
}

/// A/A*: the isentropic area-Mach relation.
pub fn area_ratio(g: f64, m: f64) -> f64 {
    let e = 0.5 * (g + 1.0) / (g - 1.0);
    math::powf(2.0 * psi(g, m) / (g + 1.0), e) / m
}

/// Mass-flow parameter mdot sqrt(Tt) / (pt A) = sqrt(g/R) M psi^(-(g+1)/(2(g-1))), in
/// sqrt(kg K / J) (SI units when multiplied by pt A / sqrt(Tt)).
pub fn mass_flow_parameter(g: f64, r: f64, m: f64) -> f64 {
    (g / r).sqrt() * m * math::powf(psi(g, m), -0.5 * (g + 1.0) / (g - 1.0))
}

/// Mach number for an area ratio A/A* >= 1 on the chosen branch.
pub fn mach_from_area_ratio(g: f64, ratio: f64, branch: Branch) -> Result<f64, Error> {
    Error::check_range("area ratio A/A*", ratio, 1.0, 1e12)?;
    // ln(A/A*) is monotonic in ln M on each branch: solve in ln M for robustness.
    let (lo, hi) = match branch {
        Branch::Subsonic => (math::ln(1e-12), 0.0),
        Branch::Supersonic => (0.0, math::ln(1e4)),
    };
    let target = math::ln(ratio);
    solve_mach(
        |m| math::ln(area_ratio(g, m)) - target,
        lo,
        hi,
        "area-Mach inverse",
    )
}

// ---------------------------------------------------------------- shocks

/// States across a normal shock (1 upstream, 2 downstream).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalShock {
    pub mach2: f64,
    pub p2_p1: f64,
    pub rho2_rho1: f64,
    pub t2_t1: f64,
    pub pt2_pt1: f64,
}

pub fn normal_shock(g: f64, m1: f64) -> Result<NormalShock, Error> {
    Error::check_range("normal-shock upstream Mach", m1, 1.0, 1e4)?;
    let m1s = m1 * m1;
    let p2_p1 = 1.0 + 2.0 * g / (g + 1.0) * (m1s - 1.0);
    let rho2_rho1 = (g + 1.0) * m1s / ((g - 1.0) * m1s + 2.0);
    let mach2 = (psi(g, m1) / (g * m1s - 0.5 * (g - 1.0))).sqrt();
    let t2_t1 = p2_p1 / rho2_rho1;
    // Total temperature is conserved, so pt2/pt1 = (p2/p1) (psi(M2)/psi(M1))^(g/(g-1)).
    let pt2_pt1 = p2_p1 * math::powf(psi(g, mach2) / psi(g, m1), g / (g - 1.0));
    Ok(NormalShock {
        mach2,
        p2_p1,
        rho2_rho1,
        t2_t1,
        pt2_pt1,
    })
}

/// Flow deflection theta (rad) produced by an oblique shock of angle beta (rad) at Mach m1.
pub fn oblique_deflection(g: f64, m1: f64, beta: f64) -> f64 {
    let mn2 = (m1 * math::sin(beta)).powi(2);
    let num = 2.0 / math::tan(beta) * (mn2 - 1.0);
    let den = m1 * m1 * (g + math::cos(2.0 * beta)) + 2.0;
    math::atan(num / den)
}

/// An attached oblique shock: wave angle and the downstream state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObliqueShock {
    pub beta_rad: f64,
    pub mach2: f64,
    pub p2_p1: f64,
    pub pt2_pt1: f64,
}

/// Weak-branch oblique shock for a deflection theta (rad); an error if theta exceeds the
/// maximum deflection at this Mach (the shock would detach).
pub fn oblique_shock(g: f64, m1: f64, theta: f64) -> Result<ObliqueShock, Error> {
    Error::check_range("oblique-shock upstream Mach", m1, 1.0, 1e4)?;
    Error::check_range("deflection angle", theta, 0.0, std::f64::consts::FRAC_PI_2)?;
    let mu = math::asin(1.0 / m1);
    let beta_max = max_deflection_wave_angle(g, m1, mu);
    let theta_max = oblique_deflection(g, m1, beta_max);
    if theta > theta_max {
        return Err(Error::OutOfRange {
            what: "oblique-shock deflection (detached beyond the maximum), rad".into(),
            value: theta,
            min: 0.0,
            max: theta_max,
        });
    }
    // theta(beta) rises monotonically from 0 at the Mach angle to theta_max: the weak branch.
    let beta = solve_monotonic(
        |b| oblique_deflection(g, m1, b) - theta,
        mu,
        beta_max,
        "oblique shock wave angle",
    )?;
    let mn1 = m1 * math::sin(beta);
    let normal = normal_shock(g, mn1.max(1.0))?;
    let mach2 = normal.mach2 / math::sin(beta - theta);
    Ok(ObliqueShock {
        beta_rad: beta,
        mach2,
        p2_p1: normal.p2_p1,
        pt2_pt1: normal.pt2_pt1,
    })
}

/// Wave angle of maximum deflection, by golden-section search on theta(beta).
fn max_deflection_wave_angle(g: f64, m1: f64, mu: f64) -> f64 {
    let (mut a, mut b) = (mu, std::f64::consts::FRAC_PI_2);
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let c = b - r * (b - a);
        let d = a + r * (b - a);
        if oblique_deflection(g, m1, c) > oblique_deflection(g, m1, d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

// ---------------------------------------------------------------- Rayleigh flow

/// Rayleigh flow (heat addition, constant area, no friction): ratios to the sonic state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rayleigh {
    pub p_pstar: f64,
    pub t_tstar: f64,
    pub tt_ttstar: f64,
    pub pt_ptstar: f64,
    pub v_vstar: f64,
}

pub fn rayleigh(g: f64, m: f64) -> Rayleigh {
    let ms = m * m;
    let p_pstar = (1.0 + g) / (1.0 + g * ms);
    let t_tstar = ms * p_pstar * p_pstar;
    let tt_ttstar = 2.0 * (g + 1.0) * ms * psi(g, m) / ((1.0 + g * ms).powi(2));
    let pt_ptstar = p_pstar * math::powf(2.0 * psi(g, m) / (g + 1.0), g / (g - 1.0));
    Rayleigh {
        p_pstar,
        t_tstar,
        tt_ttstar,
        pt_ptstar,
        v_vstar: ms * p_pstar,
    }
}

/// Mach number for a total-temperature ratio Tt/Tt* on the chosen branch. The supersonic
/// branch only reaches down to (g^2 - 1)/g^2 (infinite Mach).
pub fn rayleigh_mach_from_tt_ratio(g: f64, ratio: f64, branch: Branch) -> Result<f64, Error> {
    Error::check_range("Rayleigh Tt/Tt*", ratio, 0.0, 1.0)?;
    let (lo, hi) = match branch {
        Branch::Subsonic => (math::ln(1e-12), 0.0),
        Branch::Supersonic => {
            let limit = (g * g - 1.0) / (g * g);
            if ratio <= limit {
                return Err(Error::OutOfRange {
                    what: "Rayleigh Tt/Tt* on the supersonic branch".into(),
                    value: ratio,
                    min: limit,
                    max: 1.0,
                });
            }
            (0.0, math::ln(1e4))
        }
    };
    solve_mach(
        |m| rayleigh(g, m).tt_ttstar - ratio,
        lo,
        hi,
        "Rayleigh inverse",
    )
}

// ---------------------------------------------------------------- Fanno flow

/// Fanno flow (adiabatic, constant area, friction): ratios to the sonic state and the friction
/// parameter 4 cf L*/D that brings the flow to M = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fanno {
    pub p_pstar: f64,
    pub t_tstar: f64,
    pub pt_ptstar: f64,
    pub v_vstar: f64,
    pub four_cf_l_d: f64,
}

pub fn fanno(g: f64, m: f64) -> Fanno {
    let ms = m * m;
    let t_tstar = 0.5 * (g + 1.0) / psi(g, m);
    let p_pstar = t_tstar.sqrt() / m;
    let pt_ptstar = area_ratio(g, m);
    let four_cf_l_d =
        (1.0 - ms) / (g * ms) + 0.5 * (g + 1.0) / g * math::ln((g + 1.0) * ms / (2.0 * psi(g, m)));
    Fanno {
        p_pstar,
        t_tstar,
        pt_ptstar,
        v_vstar: m * t_tstar.sqrt(),
        four_cf_l_d,
    }
}

/// Mach number for a friction parameter 4 cf L*/D on the chosen branch (the supersonic branch
/// ends at the limit of infinite Mach).
pub fn fanno_mach_from_friction(g: f64, four_cf_l_d: f64, branch: Branch) -> Result<f64, Error> {
    let (lo, hi, max) = match branch {
        Branch::Subsonic => (math::ln(1e-6), 0.0, f64::MAX),
        Branch::Supersonic => {
            let limit = (g + 1.0) / (2.0 * g) * math::ln((g + 1.0) / (g - 1.0)) - 1.0 / g;
            (0.0, math::ln(1e4), limit)
        }
    };
    Error::check_range("Fanno 4 cf L*/D", four_cf_l_d, 0.0, max)?;
    solve_mach(
        |m| fanno(g, m).four_cf_l_d - four_cf_l_d,
        lo,
        hi,
        "Fanno inverse",
    )
}

// ---------------------------------------------------------------- transport properties

/// Dynamic viscosity of air by Sutherland's law, Pa s.
pub fn sutherland_viscosity(t_k: f64) -> f64 {
    const MU_REF: f64 = 1.716e-5;
    const T_REF: f64 = 273.15;
    const S: f64 = 110.4;
    let ratio = t_k / T_REF;
    MU_REF * ratio * ratio.sqrt() * (T_REF + S) / (t_k + S)
}

// ---------------------------------------------------------------- root finding

/// Tolerance of the inverses: the bracket in the solved variable (ln M or the wave angle)
/// within 1e-15 (1 + |x|), as a few ulps; false position converges in some 10 to 40 steps.
const INVERSE_TOLERANCE: Tolerance = Tolerance::new(1e-15, 1e-15, 200);

/// Mach number where `f`, monotonic in M, changes sign, searched in ln M on [ln_lo, ln_hi]
/// (the Mach inverses span decades), as [`solve_monotonic`].
fn solve_mach(f: impl Fn(f64) -> f64, ln_lo: f64, ln_hi: f64, what: &str) -> Result<f64, Error> {
    solve_monotonic(|lm| f(math::exp(lm)), ln_lo, ln_hi, what).map(math::exp)
}

/// Root of a function that is monotonic on [lo, hi] with a sign change there, by the shared
/// bracketed root finder; an error if the value asked for lies outside the relation's range
/// or the bracket does not close.
fn solve_monotonic(f: impl Fn(f64) -> f64, lo: f64, hi: f64, what: &str) -> Result<f64, Error> {
    let (fa, fb) = (f(lo), f(hi));
    if !(fa.is_finite() && fb.is_finite()) || fa * fb > 0.0 {
        return Err(Error::NoConvergence {
            what: what.into(),
            detail: "the requested value is outside the range of the relation".into(),
        });
    }
    roots::bracketed_root_with(f, (lo, fa), (hi, fb), INVERSE_TOLERANCE, what)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn area_ratio_is_one_at_sonic_and_inverts() {
        assert!((area_ratio(GAMMA_AIR, 1.0) - 1.0).abs() < 1e-14);
        for m in [0.2, 0.7, 1.3, 3.0] {
            let branch = if m < 1.0 {
                Branch::Subsonic
            } else {
                Branch::Supersonic
            };
            let back = mach_from_area_ratio(GAMMA_AIR, area_ratio(GAMMA_AIR, m), branch).unwrap();
            assert!((back - m).abs() < 1e-10, "{m} -> {back}");
        }
    }

    #[test]
    fn impossible_inverses_are_errors_not_nan() {
        assert!(mach_from_area_ratio(GAMMA_AIR, 0.5, Branch::Subsonic).is_err());
        assert!(rayleigh_mach_from_tt_ratio(GAMMA_AIR, 1.2, Branch::Subsonic).is_err());
        assert!(rayleigh_mach_from_tt_ratio(GAMMA_AIR, 0.3, Branch::Supersonic).is_err());
        assert!(fanno_mach_from_friction(GAMMA_AIR, 0.9, Branch::Supersonic).is_err());
        assert!(normal_shock(GAMMA_AIR, 0.8).is_err());
        assert!(oblique_shock(GAMMA_AIR, 2.0, 30f64.to_radians()).is_err());
        assert!(normal_shock(GAMMA_AIR, f64::NAN).is_err());
    }
}

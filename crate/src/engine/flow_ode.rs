//! The general quasi-1-D flow ODE (area change, heat, friction, mass addition) and its
//! Runge-Kutta step: the equations every duct of the engine marches, with no geometry of its own.
//!
//! Generalised quasi-one-dimensional flow of a thermally perfect gas (Shapiro, *The Dynamics
//! and Thermodynamics of Compressible Fluid Flow*, ch. 8, with gamma varying along x), marched
//! along x.
//!
//! Per unit mass of the stream the total (sensible) enthalpy is H = h(T) + V^2/2, where
//! h(T, x) is the frozen mixture's enthalpy; its composition, and H itself, are known along x
//! before any flow is marched (they do not depend on the Mach number). With the local
//! cp(T), R, gamma = cp/(cp - R), the balances of mass, momentum (friction cf over D_h, mass
//! added with axial velocity y V) and energy, and the state p = rho R T, give
//!
//!   dV/V = N dx / (1 - u),   u = M^2 = V^2 / (gamma R T),
//!   N = -dlnA/dx + q + dlnR/dx + gamma u 4cf/(2 D_h) + (1 + (1 - y) gamma u) dln(mdot)/dx,
//!   q = (dH/dx - dh/dx|_T) / (cp T),
//!
//! q being the heat added per unit of cp T once the enthalpy that the change of composition
//! alone carries (dh/dx at fixed T) is taken out. With theta = (T/gamma) dgamma/dT and
//! dlngamma/dx|_T the change of gamma with composition,
//!
//!   dlnT/dx = q - (gamma - 1) u dlnV/dx,
//!   dlnu/dx = 2 dlnV/dx - (1 + theta) dlnT/dx - dlnR/dx - dlngamma/dx|_T
//!           = G N / (1 - u) - B,
//!   G = 2 + (1 + theta)(gamma - 1) u,   B = (1 + theta) q + dlnR/dx + dlngamma/dx|_T.
//!
//! For a calorically perfect gas (theta = 0, R and gamma constant, q = psi dlnTt) these are
//! Shapiro's influence coefficients. The march does not integrate u, whose slope is singular
//! at M = 1, but w = (u - 1)^2 with a branch sign:
//!
//!   dw/dx = 2 (u - 1) du/dx = -2 u G N - 2 (u - 1) u B,   u = 1 + branch sqrt(w),
//!
//! which is regular everywhere. Choking is w reaching 0 while N drives it below; a thermal
//! throat is w = 0 where N = 0. Only w is marched: at each point the temperature follows from
//! the energy equation, h(T) + gamma R T u / 2 = H (Newton's method), and the pressure from
//! mass, p = mdot R T / (A V). Momentum is then the independent check of the march (the stream
//! thrust balance with its wall-pressure and friction integrals), not an identity.

use crate::error::Error;
use crate::numerics::roots::{self, Tolerance};
use crate::physics::thermo::{Composition, Gas, GasState, Thermo, T_MAX_K, T_MIN_K};
use std::borrow::Borrow;

/// Everything the flow equations need at one x that does not depend on the Mach number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    pub dln_area: f64,
    /// 4 cf / D_h, 1/m.
    pub friction: f64,
    pub dln_mass: f64,
    /// Axial velocity of injected mass as a fraction of the stream's.
    pub injectant_velocity_ratio: f64,
    /// Total (sensible) enthalpy, J/kg, and its x derivative.
    pub h_total: f64,
    pub dh_total: f64,
    pub gas: Gas,
    pub composition: Composition,
    /// d f_m/dx and d f_b/dx, per kilogram of air per metre.
    pub dfm: f64,
    pub dfb: f64,
}

/// The flow equations at one x and u = M^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// Static temperature, K.
    pub t: f64,
    pub gamma: f64,
    /// The numerator N of dlnV/dx = N / (1 - u).
    pub n: f64,
    pub g: f64,
    pub b: f64,
    /// dw/dx, w = (u - 1)^2.
    pub dw_dx: f64,
}

/// Newton steps allowed for the static temperature (from a hint a few per cent off, three
/// suffice; the cap only guards against a hint outside the fits' range).
const TEMPERATURE_STEPS: usize = 30;
/// Relative Newton step below which the next iterate is accepted. Newton converges
/// quadratically (the relative error after a step is about the square of the step's): 1e-7
/// leaves an error near 1e-14, for the states a march reports; 1e-4 leaves one near 1e-8, for
/// the stages inside a Runge-Kutta step, whose truncation error is far larger. (The stages
/// were accepted at 1e-3, an error near 1e-6, against this comment; at 1e-4 no calibration
/// number moves at its printed precision and the unstart boundaries move by less than 1e-6
/// in phi1.)
const TEMPERATURE_ACCEPT: f64 = 1e-7;
const STAGE_TEMPERATURE_ACCEPT: f64 = 1e-4;

impl Station {
    /// The static temperature at u: h(T) + gamma R T u / 2 = H, by Newton's method from `hint`.
    /// `None` if it does not converge (it always does while H lies in the data's range, which
    /// the stations are checked for when they are built).
    #[inline]
    pub fn temperature(&self, u: f64, hint: f64) -> Option<f64> {
        self.temperature_to(u, hint, TEMPERATURE_ACCEPT)
    }

    #[inline]
    fn temperature_to(&self, u: f64, hint: f64, accept: f64) -> Option<f64> {
        let gas = &self.gas;
        let half_ru = 0.5 * gas.r * u;
        let mut t = hint.clamp(T_MIN_K, T_MAX_K);
        for _ in 0..TEMPERATURE_STEPS {
            let s = gas.state(t);
            let f = s.h + half_ru * s.gamma * t - self.h_total;
            let slope = s.cp + half_ru * s.gamma * (1.0 + s.theta);
            let next = (t - f / slope).clamp(T_MIN_K, T_MAX_K);
            if (next - t).abs() <= accept * t {
                return Some(next);
            }
            t = next;
        }
        None
    }

    /// The temperature to a stage's accuracy and the gas's state there.
    #[inline]
    fn stage_state(&self, u: f64, hint: f64) -> Option<(f64, GasState)> {
        let t = self.temperature_to(u, hint, STAGE_TEMPERATURE_ACCEPT)?;
        Some((t, self.gas.state(t)))
    }

    /// The flow equations at u, with the static temperature from `hint`.
    pub fn rates(&self, thermo: &Thermo, u: f64, hint: f64) -> Option<Rates> {
        let t = self.temperature(u, hint)?;
        Some(self.rates_at(thermo, u, t))
    }

    /// As [`Station::rates`] with the temperature to a Runge-Kutta stage's accuracy.
    #[inline]
    pub fn stage_rates(&self, thermo: &Thermo, u: f64, hint: f64) -> Option<Rates> {
        let (t, s) = self.stage_state(u, hint)?;
        Some(self.rates_with(thermo, u, t, &s))
    }

    /// The static temperature to a Runge-Kutta stage's accuracy (relative error near 1e-8).
    #[inline]
    pub fn stage_temperature(&self, u: f64, hint: f64) -> Option<f64> {
        self.stage_state(u, hint).map(|(t, _)| t)
    }

    /// The flow equations at u and the static temperature t that goes with it.
    pub fn rates_at(&self, thermo: &Thermo, u: f64, t: f64) -> Rates {
        let s = self.gas.state(t);
        self.rates_with(thermo, u, t, &s)
    }

    #[inline]
    fn rates_with(&self, thermo: &Thermo, u: f64, t: f64, p: &GasState) -> Rates {
        let gas = &self.gas;
        let (dcp, dh, dr) =
            thermo.composition_slopes_at(gas, p, self.composition, self.dfm, self.dfb, t);
        let r = gas.r;
        let cv = p.cp - r;
        let dln_gamma = dcp / p.cp - (dcp - dr) / cv;
        let q = (self.dh_total - dh) / (p.cp * t);
        let gu = p.gamma * u;
        let dln_r = dr / r;
        let n = -self.dln_area
            + q
            + dln_r
            + 0.5 * gu * self.friction
            + (1.0 + (1.0 - self.injectant_velocity_ratio) * gu) * self.dln_mass;
        let g = 2.0 + (1.0 + p.theta) * (p.gamma - 1.0) * u;
        let b = (1.0 + p.theta) * q + dln_r + dln_gamma;
        Rates {
            t,
            gamma: p.gamma,
            n,
            g,
            b,
            dw_dx: -2.0 * u * g * n - 2.0 * (u - 1.0) * u * b,
        }
    }

    /// The sonic state: u = 1.
    pub fn sonic(&self, thermo: &Thermo, hint: f64) -> Option<Rates> {
        self.rates(thermo, 1.0, hint)
    }
}

/// Subsonic (-1) or supersonic (+1) side of M = 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Subsonic,
    Supersonic,
}

impl Side {
    fn sign(self) -> f64 {
        match self {
            Side::Subsonic => -1.0,
            Side::Supersonic => 1.0,
        }
    }

    pub fn of(u: f64) -> Side {
        if u >= 1.0 {
            Side::Supersonic
        } else {
            Side::Subsonic
        }
    }

    /// u = M^2 of the march variable w = (u - 1)^2 on this side.
    pub fn mach_squared(self, w: f64) -> f64 {
        (1.0 + self.sign() * w.max(0.0).sqrt()).max(0.0)
    }
}

/// w = (u - 1)^2.
pub fn march_variable(u: f64) -> f64 {
    (u - 1.0) * (u - 1.0)
}

/// Where a Runge-Kutta step from x of length h takes its sources.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// A hair inside the step's start (the first stage).
    Start,
    /// The midpoint (the second and third stages: one set of sources serves both).
    Mid,
    /// A hair inside the step's end (the fourth stage).
    End,
}

/// Fraction of a step by which the end stages of a Runge-Kutta step stay inside it.
pub const INSIDE: f64 = 1e-9;

/// The x of a stage. The end stages are taken a hair inside the step, so that a source whose
/// slope jumps at a station (an injector) is seen from the side the step lies on.
pub fn stage_x(x: f64, h: f64, stage: Stage) -> f64 {
    match stage {
        Stage::Start => x + INSIDE * h,
        Stage::Mid => x + 0.5 * h,
        Stage::End => x + (1.0 - INSIDE) * h,
    }
}

/// One classical Runge-Kutta step of length h (negative marches upstream) of w on `side`,
/// with the stations of its stages from `station`, each asked for once, in the order Start,
/// Mid, End. `hint` is a static temperature near the step's (updated to the step's end).
/// Returns `None` when w would leave [0, inf): the flow chokes inside the step (or, which the
/// callers treat the same way, a temperature did not converge).
pub fn rk4_step<S: Borrow<Station>>(
    thermo: &Thermo,
    mut station: impl FnMut(Stage) -> S,
    w: f64,
    h: f64,
    side: Side,
    hint: &mut f64,
) -> Option<f64> {
    let rate = |s: &Station, w: f64, hint: &mut f64| -> Option<f64> {
        let r = s.stage_rates(thermo, side.mach_squared(w), *hint)?;
        *hint = r.t;
        Some(r.dw_dx)
    };
    let trial = |w: f64, k: f64, c: f64| {
        let t = w + c * h * k;
        (t >= 0.0).then_some(t)
    };
    let mut t = *hint;
    let k1 = rate(station(Stage::Start).borrow(), w, &mut t)?;
    let t1 = t;
    let mid = station(Stage::Mid);
    let k2 = rate(mid.borrow(), trial(w, k1, 0.5)?, &mut t)?;
    let k3 = rate(mid.borrow(), trial(w, k2, 0.5)?, &mut t)?;
    // The end stage's hint extrapolated from the start and the midpoint: a Newton step saved.
    t += t - t1;
    let end = station(Stage::End);
    let k4 = rate(end.borrow(), trial(w, k3, 1.0)?, &mut t)?;
    let next = w + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if next < 0.0 {
        return None;
    }
    // The last stage's temperature (at its trial state, close to the end's): the next step's
    // first hint.
    *hint = t;
    Some(next)
}

/// Halvings of a choking step's length in [`sonic_point`]: the sonic point to 2^-40 of the step.
const SONIC_BISECTION: Tolerance = Tolerance::new(0.0, 1.0 / (1u64 << 40) as f64, 40);

/// The last w before M = 1 inside a step of length h that chokes, found by bisecting the step
/// length ([`roots::bisect`] on "the step chokes"): (fraction of h, w) within 2^-40 of the
/// step of the sonic point. The 40 halvings of [0, 1] are exact, so the bisection always closes;
/// the error is its cap's, kept for form.
pub fn sonic_point(
    thermo: &Thermo,
    station_at: impl Fn(f64) -> Station,
    x: f64,
    w: f64,
    h: f64,
    side: Side,
    hint: f64,
) -> Result<(f64, f64), Error> {
    let mut best = w;
    let chokes = |fraction: f64| {
        let step = fraction * h;
        let mut t = hint;
        match rk4_step(
            thermo,
            |stage| station_at(stage_x(x, step, stage)),
            w,
            step,
            side,
            &mut t,
        ) {
            Some(next) => {
                best = next;
                false
            }
            None => true,
        }
    };
    let (lo, _) = roots::bisect(
        chokes,
        0.0,
        1.0,
        SONIC_BISECTION,
        "the sonic point of a step",
    )?;
    Ok((lo, best))
}

/// Slopes du/dx of the two solutions through a thermal throat at x_t (N(x_t, 1) = 0): by
/// L'Hopital's rule on (1 - u) du/dx = u G N - u (1 - u) B with u - 1 = s (x - x_t),
/// s^2 + (G* N_u + B*) s + G* N_x = 0. With N_x < 0 (a throat: N falls through zero) the roots
/// have opposite signs: the positive one accelerates the flow (subsonic to supersonic), the
/// negative one decelerates it (supersonic to sonic). `None` when N does not fall (not a
/// throat).
pub fn throat_slopes(at_throat: &Rates, dn_dx: f64, dn_du: f64) -> Option<(f64, f64)> {
    if dn_dx >= 0.0 {
        return None;
    }
    let b = at_throat.g * dn_du + at_throat.b;
    let c = at_throat.g * dn_dx;
    let root = (b * b - 4.0 * c).sqrt();
    Some((0.5 * (-b + root), 0.5 * (-b - root)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::gas::{self, Branch};

    const G: f64 = 1.4;
    const R: f64 = 287.0;

    fn thermo() -> Thermo {
        Thermo::calorically_perfect(G, R)
    }

    /// A station of a calorically perfect gas at total temperature tt with only an area
    /// change.
    fn area_only(th: &Thermo, tt: f64, dln_area: f64) -> Station {
        let gas = th.air();
        Station {
            dln_area,
            friction: 0.0,
            dln_mass: 0.0,
            injectant_velocity_ratio: 0.0,
            h_total: gas.enthalpy(tt),
            dh_total: 0.0,
            gas,
            composition: Composition::AIR,
            dfm: 0.0,
            dfb: 0.0,
        }
    }

    /// A = 1 + x^2 on [-1, 1]: isentropic, no sources but area.
    fn nozzle(th: &Thermo, x: f64) -> Station {
        area_only(th, 1000.0, 2.0 * x / (1.0 + x * x))
    }

    fn march(th: &Thermo, x0: f64, x1: f64, n: usize, w0: f64, side: Side) -> Option<f64> {
        let h = (x1 - x0) / n as f64;
        let mut w = w0;
        let mut hint = 500.0;
        for i in 0..n {
            let x = x0 + i as f64 * h;
            w = rk4_step(th, |s| nozzle(th, stage_x(x, h, s)), w, h, side, &mut hint)?;
        }
        Some(w)
    }

    #[test]
    fn area_change_alone_follows_the_isentropic_area_mach_relation() {
        let th = thermo();
        let m0 = gas::mach_from_area_ratio(G, 2.0, Branch::Supersonic).unwrap();
        let w = march(
            &th,
            -1.0,
            -0.5,
            50,
            march_variable(m0 * m0),
            Side::Supersonic,
        )
        .unwrap();
        let want = gas::mach_from_area_ratio(G, 1.25, Branch::Supersonic).unwrap();
        let got = Side::Supersonic.mach_squared(w).sqrt();
        assert!((got - want).abs() < 1e-8, "{got} vs {want}");
    }

    #[test]
    fn supersonic_flow_into_a_throat_too_small_chokes() {
        let th = thermo();
        let m0 = gas::mach_from_area_ratio(G, 1.2, Branch::Supersonic).unwrap();
        let big = |x: f64| area_only(&th, 1000.0, 2.0 * x / (0.5 + x * x));
        let (n, x0, x1) = (100, -0.7, 0.5);
        let h = (x1 - x0) / n as f64;
        let mut w = march_variable(m0 * m0);
        let mut hint = 500.0;
        let choked = (0..n).any(|i| {
            let x = x0 + i as f64 * h;
            match rk4_step(
                &th,
                |s| big(stage_x(x, h, s)),
                w,
                h,
                Side::Supersonic,
                &mut hint,
            ) {
                Some(next) => {
                    w = next;
                    false
                }
                None => true,
            }
        });
        assert!(choked);
    }

    #[test]
    fn throat_slopes_of_a_geometric_throat_are_the_isentropic_ones() {
        // At the throat of A = 1 + x^2: N = -dlnA/dx = -2x/(1+x^2), N_x = -2, N_u = 0, B = 0.
        let th = thermo();
        let rates = nozzle(&th, 0.0).sonic(&th, 500.0).unwrap();
        let (accelerating, decelerating) = throat_slopes(&rates, -2.0, 0.0).unwrap();
        let m_at = |x: f64, b| gas::mach_from_area_ratio(G, 1.0 + x * x, b).unwrap();
        let h = 1e-4;
        let exact =
            (m_at(h, Branch::Supersonic).powi(2) - m_at(-h, Branch::Subsonic).powi(2)) / (2.0 * h);
        assert!(
            (accelerating - exact).abs() < 1e-4 * exact,
            "{accelerating} vs {exact}"
        );
        assert!((decelerating + exact).abs() < 1e-4 * exact);
    }
}

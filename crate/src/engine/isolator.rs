//! Isolator and shock train: the back pressure the constant-area isolator holds, the state it
//! delivers to the combustor, and how long the shock train that holds it is.
//!
//! - Upstream of the train the core is attached: Fanno flow of the thermally perfect gas
//!   (friction only), marched from station 2 ([`Isolator::attached_at`]).
//! - Across the train, Heiser & Pratt's constant-area balance (*Hypersonic Airbreathing
//!   Propulsion*, 1994, sec. 6.2; Smart, RTO-EN-AVT-185): mass, momentum and energy from the
//!   train's leading edge to the isolator exit, where a core at velocity V3 fills the area
//!   A3c <= A3 and the separated wall flow carries no momentum, at one pressure p3 across the
//!   exit. The wall shear under the separated train is neglected. So
//!   p_s A + mdot V_s = p3 A + mdot V3,  H = h(T3) + V3^2/2,  A3c = mdot R T3 / (p3 V3):
//!   for each p3 one core state ([`Isolator::delivered`]). At p3 = p_s the core is the
//!   attached flow; as p3 rises the core slows (to subsonic for the higher back pressures)
//!   and narrows, then widens again, and it fills the duct once more at the normal shock,
//!   the most the isolator can hold.
//! - Waltrup & Billig (1973) for the train's length, at the state of its leading edge:
//!   s (M_s^2 - 1) Re_theta^(1/4) / sqrt(H theta) = 50 (p3/p_s - 1) + 170 (p3/p_s - 1)^2.
//!   The leading edge sits at x_s = L_iso - s, where the attached core has the state that
//!   sets s: a fixed point, solved by iteration.

use super::flow_ode::{self, march_variable, Side, Station};
use super::params::ScramjetParams;
use crate::error::Error;
use crate::numerics::math;
use crate::numerics::roots::{self, Tolerance};
use crate::physics::gas;
use crate::physics::thermo::{Composition, Gas, Thermo};
use serde::Serialize;

/// Runge-Kutta steps of the attached core along the isolator.
const CORE_STEPS: usize = 4;
/// The fixed point of the train's leading edge: 1e-12 of the isolator length, 60 iterations.
const TRAIN_TOLERANCE: f64 = 1e-12;
const TRAIN_ITERATIONS: usize = 60;
/// The secant iteration for the normal shock in the isolator (in ln u): steps below 1e-13, at
/// most 20 before the bracketed fallback.
const SHOCK_SECANT: Tolerance = Tolerance::new(0.0, 1e-13, 20);

/// The state of the core flow at one x of the isolator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CoreState {
    pub x_m: f64,
    pub mach: f64,
    #[serde(rename = "p_Pa")]
    pub p_pa: f64,
    #[serde(rename = "T_K")]
    pub t_k: f64,
    pub velocity_m_s: f64,
    /// Stream thrust p A + mdot V, N/m.
    pub stream_thrust_n_per_m: f64,
}

#[derive(Debug, Clone, Copy)]
struct CoreNode {
    x: f64,
    u: f64,
    du_dx: f64,
    t: f64,
    dt_dx: f64,
}

/// The isolator for one entrance state.
#[derive(Debug, Clone)]
pub struct Isolator<'a> {
    p: &'a ScramjetParams,
    gas: Gas,
    h_total: f64,
    mdot: f64,
    area: f64,
    nodes: Vec<CoreNode>,
    /// The attached core's station (constant area, friction only).
    station: Station,
}

/// What the isolator delivers at a back pressure p3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delivered {
    /// Back pressure, Pa.
    pub p3_pa: f64,
    /// The train's leading edge x_s (floored at 0) and length s (may exceed the isolator:
    /// then it does not fit), m.
    pub train_start_m: f64,
    pub train_length_m: f64,
    /// The attached core at the leading edge.
    pub leading_edge: CoreState,
    /// mdot V3 of the core at the exit, N/m (negative when p3 A exceeds the stream thrust the
    /// train receives: no core can carry it).
    pub momentum: f64,
    /// The core at the exit (when its momentum is positive).
    pub core: Option<ExitCore>,
}

/// The core flow at the isolator exit, behind the train.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExitCore {
    pub mach: f64,
    #[serde(rename = "T_K")]
    pub t_k: f64,
    pub velocity_m_s: f64,
    /// A3c / A3: more than 1 beyond the normal-shock limit (the isolator cannot hold p3).
    pub area_fraction: f64,
}

impl Delivered {
    /// 1 - s / L_iso, unclipped (negative when the train would not fit).
    pub fn margin(&self, isolator_length_m: f64) -> f64 {
        1.0 - self.train_length_m / isolator_length_m
    }
}

impl<'a> Isolator<'a> {
    /// The isolator for air entering at Mach `m2`, static pressure `p2` and total (sensible)
    /// enthalpy `h_total`, J/kg.
    pub fn new(
        p: &'a ScramjetParams,
        thermo: &Thermo,
        m2: f64,
        p2: f64,
        h_total: f64,
    ) -> Result<Isolator<'a>, Error> {
        let gas = thermo.air();
        let u2 = m2 * m2;
        let t2 = gas.static_temperature(h_total, u2, 800.0)?;
        let area = p.isolator_height_m;
        let v2 = (gas.gamma(t2) * gas.r * t2 * u2).sqrt();
        let mdot = p2 / (gas.r * t2) * v2 * area;
        let station = Station {
            dln_area: 0.0,
            friction: 4.0 * p.skin_friction_coefficient / (2.0 * area),
            dln_mass: 0.0,
            injectant_velocity_ratio: 0.0,
            h_total,
            dh_total: 0.0,
            gas,
            composition: Composition::AIR,
            dfm: 0.0,
            dfb: 0.0,
        };
        let mut iso = Isolator {
            p,
            gas,
            h_total,
            mdot,
            area,
            nodes: Vec::with_capacity(CORE_STEPS + 1),
            station,
        };
        iso.march_core(thermo, u2, t2)?;
        Ok(iso)
    }

    fn march_core(&mut self, thermo: &Thermo, u2: f64, t2: f64) -> Result<(), Error> {
        let length = self.p.isolator_length_m;
        let h = length / CORE_STEPS as f64;
        let (mut w, mut t) = (march_variable(u2), t2);
        for i in 0..=CORE_STEPS {
            let x = i as f64 * h;
            let u = Side::Supersonic.mach_squared(w);
            let rates = self
                .station
                .rates(thermo, u, t)
                .ok_or_else(|| self.choked(x))?;
            t = rates.t;
            let du_dx = rates.dw_dx / (2.0 * (u - 1.0));
            // At fixed total enthalpy, h(T) + gamma R T u / 2 = H gives dT/du.
            let props = self.gas.properties(t);
            let half_r = 0.5 * self.gas.r;
            let dt_du = -half_r * props.gamma * t
                / (props.cp + half_r * u * props.gamma * (1.0 + props.theta));
            self.nodes.push(CoreNode {
                x,
                u,
                du_dx,
                t,
                dt_dx: dt_du * du_dx,
            });
            if i < CORE_STEPS {
                let station = &self.station;
                w = flow_ode::rk4_step(thermo, |_| station, w, h, Side::Supersonic, &mut t)
                    .ok_or_else(|| self.choked(x))?;
            }
        }
        Ok(())
    }

    fn choked(&self, x: f64) -> Error {
        Error::Infeasible(format!(
            "the isolator core chokes by friction at x = {x:.3} m (M2 too low for \
             4 cf L/D = {:.3})",
            4.0 * self.p.skin_friction_coefficient * self.p.isolator_length_m / (2.0 * self.area)
        ))
    }

    pub fn mdot(&self) -> f64 {
        self.mdot
    }

    pub fn h_total(&self) -> f64 {
        self.h_total
    }

    pub fn gas(&self) -> &Gas {
        &self.gas
    }

    pub fn area(&self) -> f64 {
        self.area
    }

    /// The attached core at x: cubic Hermite interpolation of M^2 and T between the march
    /// nodes (their slopes from the flow equations), p and V from mass. At the nodes it is
    /// the march's state; between them the interpolant's error is far below the march's.
    pub fn attached_at(&self, x: f64) -> CoreState {
        let x = x.clamp(0.0, self.p.isolator_length_m);
        let n = &self.nodes;
        let i = n
            .partition_point(|c| c.x <= x)
            .saturating_sub(1)
            .min(n.len() - 2);
        let (a, b) = (&n[i], &n[i + 1]);
        let h = b.x - a.x;
        let s = (x - a.x) / h;
        let (s2, s3) = (s * s, s * s * s);
        let w = [
            2.0 * s3 - 3.0 * s2 + 1.0,
            (s3 - 2.0 * s2 + s) * h,
            -2.0 * s3 + 3.0 * s2,
            (s3 - s2) * h,
        ];
        let u = w[0] * a.u + w[1] * a.du_dx + w[2] * b.u + w[3] * b.du_dx;
        let t = w[0] * a.t + w[1] * a.dt_dx + w[2] * b.t + w[3] * b.dt_dx;
        self.state(x, u, t)
    }

    fn state(&self, x: f64, u: f64, t: f64) -> CoreState {
        let v = (self.gas.gamma(t) * self.gas.r * t * u).sqrt();
        let p = self.mdot * self.gas.r * t / (self.area * v);
        CoreState {
            x_m: x,
            mach: u.sqrt(),
            p_pa: p,
            t_k: t,
            velocity_m_s: v,
            stream_thrust_n_per_m: p * self.area + self.mdot * v,
        }
    }

    /// The attached core at the isolator exit (no shock train).
    pub fn exit_attached(&self) -> CoreState {
        self.attached_at(self.p.isolator_length_m)
    }

    /// Waltrup-Billig length of a train holding p3 behind the attached state `edge`.
    pub fn train_length(&self, edge: &CoreState, p3: f64) -> f64 {
        self.scale(edge).length(p3 / edge.p_pa)
    }

    /// The correlation's boundary-layer scale at the train's leading edge.
    pub fn scale(&self, edge: &CoreState) -> TrainScale {
        let p = self.p;
        let rho = edge.p_pa / (self.gas.r * edge.t_k);
        TrainScale {
            mach: edge.mach,
            height_m: p.isolator_height_m,
            momentum_thickness_m: p.momentum_thickness_m,
            re_theta: rho * edge.velocity_m_s * p.momentum_thickness_m
                / gas::sutherland_viscosity(edge.t_k),
        }
    }

    /// Where the train holding p3 starts: the fixed point x_s = L - s(p3 / p(x_s), state at
    /// x_s), floored at the entrance.
    fn train_start(&self, p3: f64) -> Result<(f64, f64, CoreState), Error> {
        let length = self.p.isolator_length_m;
        let s_at = |x: f64| self.train_length(&self.attached_at(x), p3);
        // r(x) = L - s(x) - x falls with slope close to -1 (s changes little with x: the
        // attached core's state changes only by friction): the secant method from the
        // fixed-point iterate converges in a few steps. A train longer than the isolator starts
        // at its entrance.
        let residual = |x: f64| length - s_at(x) - x;
        let r0 = residual(length);
        if r0 >= 0.0 {
            return Ok((length, 0.0, self.attached_at(length)));
        }
        let x1 = (length + r0).max(0.0);
        let r1 = residual(x1);
        // Iterates clamped to [0, L]: a train longer than the isolator (r(0) <= 0) ends at the
        // entrance, where the secant step is clamped back onto 0.
        let x = roots::secant(
            residual,
            (length, r0),
            (x1, r1),
            (0.0, length),
            Tolerance::new(0.0, TRAIN_TOLERANCE * length, TRAIN_ITERATIONS),
            "shock-train leading edge",
        )
        .map_err(|e| match e {
            Error::NoConvergence { what, detail } => Error::NoConvergence {
                what,
                detail: format!("x_s = L - s(x_s) at p3 = {p3:.1} Pa: {detail}"),
            },
            other => other,
        })?;
        let edge = self.attached_at(x);
        Ok((x, self.train_length(&edge, p3), edge))
    }

    /// What the isolator delivers at back pressure p3: where its train stands and the core
    /// that leaves it.
    pub fn delivered(&self, p3: f64) -> Result<Delivered, Error> {
        let (start, length, edge) = self.train_start(p3)?;
        let momentum = edge.stream_thrust_n_per_m - p3 * self.area;
        let core = self.exit_core(momentum, p3);
        Ok(Delivered {
            p3_pa: p3,
            train_start_m: start,
            train_length_m: length,
            leading_edge: edge,
            momentum,
            core,
        })
    }

    /// The core that carries momentum mdot V at pressure p and the isolator's total enthalpy.
    pub fn exit_core(&self, momentum: f64, p: f64) -> Option<ExitCore> {
        if momentum <= 0.0 {
            return None;
        }
        let v = momentum / self.mdot;
        let t = self
            .gas
            .temperature_from_enthalpy(self.h_total - 0.5 * v * v, 1000.0)
            .ok()?;
        Some(ExitCore {
            mach: v / self.gas.sound_speed(t),
            t_k: t,
            velocity_m_s: v,
            area_fraction: self.mdot * self.gas.r * t / (p * v * self.area),
        })
    }

    /// The normal shock of an attached state: the subsonic state with the same mass flow,
    /// total enthalpy and stream thrust.
    pub fn normal_shock(&self, edge: &CoreState) -> Result<CoreState, Error> {
        let per_mass = edge.stream_thrust_n_per_m / self.mdot;
        // The perfect-gas shock at the edge's gamma: a close first guess.
        let g = self.gas.gamma(edge.t_k);
        let m1 = edge.mach * edge.mach;
        let u_guess = (1.0 + 0.5 * (g - 1.0) * m1) / (g * m1 - 0.5 * (g - 1.0));
        let t_guess = edge.t_k * gas::psi(g, edge.mach) / gas::psi(g, u_guess.sqrt());
        // I/mdot = V (1 + 1/(gamma u)) falls from infinity at u -> 0 to its minimum at u = 1.
        let f = |lnu: f64| {
            let u = math::exp(lnu);
            let t = self.station.temperature(u, t_guess).unwrap_or(f64::NAN);
            let g = self.gas.gamma(t);
            (g * self.gas.r * t * u).sqrt() * (1.0 + 1.0 / (g * u)) - per_mass
        };
        let tol = Tolerance::new(0.0, 1e-13, 200);
        let what = "normal shock in the isolator";
        // The secant method from the perfect-gas guess converges in a few steps; the bracket
        // is the fallback (for a secant that fails or ends on a bound of u in [1e-4, 1]).
        let (lo, hi) = (math::ln(1e-4), 0.0);
        let (x0, x1) = (math::ln(u_guess), math::ln(0.98 * u_guess));
        let secant = roots::secant(f, (x0, f(x0)), (x1, f(x1)), (lo, hi), SHOCK_SECANT, what)
            .ok()
            .filter(|x| *x > lo && *x < hi);
        let lnu = match secant {
            Some(x) => x,
            None => {
                let (lo, hi) = (math::ln(0.8 * u_guess), math::ln((1.2 * u_guess).min(1.0)));
                let (flo, fhi) = (f(lo), f(hi));
                if flo > 0.0 && fhi < 0.0 {
                    roots::bracketed_root_with(f, (lo, flo), (hi, fhi), tol, what)?
                } else {
                    roots::bracketed_root(f, math::ln(1e-4), 0.0, tol, what)?
                }
            }
        };
        let u = math::exp(lnu);
        let t = self
            .station
            .temperature(u, t_guess)
            .ok_or_else(|| Error::NoConvergence {
                what: what.into(),
                detail: format!("the static temperature at M^2 = {u:.6} (from {t_guess:.1} K)"),
            })?;
        Ok(self.state(edge.x_m, u, t))
    }

    /// The wall shear integral of the attached core from 0 to x, N/m (both walls,
    /// tau = cf rho V^2 / 2 each), by Simpson's rule on 200 intervals: for the momentum check.
    pub fn friction_force(&self, x: f64) -> f64 {
        let n = 200;
        let h = x / n as f64;
        let shear = |x: f64| {
            let c = self.attached_at(x);
            let rho = c.p_pa / (self.gas.r * c.t_k);
            self.p.skin_friction_coefficient * rho * c.velocity_m_s * c.velocity_m_s
        };
        let mut sum = shear(0.0) + shear(x);
        for i in 1..n {
            sum += shear(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * h / 3.0
    }

    /// The core along the train, for a profile: at a distance from the leading edge, the
    /// Waltrup-Billig wall pressure and the core that carries the rest of the stream thrust.
    pub fn train_point(&self, d: &Delivered, s: f64) -> (f64, Option<ExitCore>) {
        let edge = &d.leading_edge;
        let rise = self.scale(edge).pressure_ratio_at(s);
        let full = d.p3_pa / edge.p_pa;
        let p = edge.p_pa * rise.min(full);
        (
            p,
            self.exit_core(edge.stream_thrust_n_per_m - p * self.area, p),
        )
    }
}

/// Boundary-layer data the Waltrup-Billig correlation needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrainScale {
    /// Mach number at the train's leading edge.
    pub mach: f64,
    pub height_m: f64,
    pub momentum_thickness_m: f64,
    /// Reynolds number on the momentum thickness at the leading edge.
    pub re_theta: f64,
}

impl TrainScale {
    /// Length per unit of the correlation's right-hand side: sqrt(H theta)/((M^2-1) Re^(1/4)).
    fn length_scale(&self) -> f64 {
        (self.height_m * self.momentum_thickness_m).sqrt()
            / ((self.mach * self.mach - 1.0) * self.re_theta.sqrt().sqrt())
    }

    /// Waltrup-Billig shock-train length for a pressure ratio across the train.
    pub fn length(&self, pressure_ratio: f64) -> f64 {
        let d = (pressure_ratio - 1.0).max(0.0);
        self.length_scale() * (50.0 * d + 170.0 * d * d)
    }

    /// Inverse: the pressure ratio reached a distance s behind the leading edge (the
    /// correlation read as a wall-pressure distribution, as Waltrup & Billig plotted it).
    pub fn pressure_ratio_at(&self, s: f64) -> f64 {
        let rhs = s.max(0.0) / self.length_scale();
        // 170 d^2 + 50 d - rhs = 0.
        1.0 + (-50.0 + (2500.0 + 680.0 * rhs).sqrt()) / 340.0
    }
}

/// Which of the two unstart criteria is nearer: the one the margin is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MarginLimit {
    /// The shock train would outgrow the isolator (Waltrup-Billig length).
    Length,
    /// The back pressure would exceed what a normal shock at the train's leading edge holds.
    Pressure,
}

/// The distance to unstart in its two parts, unclipped (docs/engine.md, "The safety margin").
///
/// - Length: 1 - s/L_iso, the part of the isolator the train leaves free.
/// - Pressure: (p_ns - p3)/(p_ns - p_s), the unused part of the pressure rise the isolator can
///   hold, from the train's leading edge (pressure p_s) to the normal shock of that state
///   (p_ns): the train pushed out of the isolator.
///
/// Each is 1 with no back pressure and 0 at its own criterion; the margin is the lower. Both
/// are continuous in p3 and in the leading edge's state, so the margin is too, and it is 0
/// exactly where the engine unstarts, whichever criterion governs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarginParts {
    pub length: f64,
    pub pressure: f64,
}

impl MarginParts {
    /// The pressure part for a back pressure `p3` behind a leading edge at `p_edge` whose
    /// normal shock reaches `p_normal_shock`.
    pub fn pressure_part(p3: f64, p_edge: f64, p_normal_shock: f64) -> f64 {
        (p_normal_shock - p3) / (p_normal_shock - p_edge)
    }

    /// Both parts clipped to [0, 1], as the time loop records and holds them.
    pub fn clipped(&self) -> MarginParts {
        MarginParts {
            length: self.length.clamp(0.0, 1.0),
            pressure: self.pressure.clamp(0.0, 1.0),
        }
    }

    /// The governing part (the lower; the length on a tie) and which it is.
    pub fn governing(&self) -> (f64, MarginLimit) {
        if self.pressure < self.length {
            (self.pressure, MarginLimit::Pressure)
        } else {
            (self.length, MarginLimit::Length)
        }
    }
}

/// Where the shock train stands for the pressure it holds, and what it leaves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShockTrain {
    /// p3/p2: the back pressure the combustor demands (for a shock in the combustor, the
    /// shock's own pressure ratio).
    pub pressure_ratio: f64,
    /// The normal-shock limit over p2: the most the isolator can hold.
    pub pressure_ratio_limit: f64,
    /// Waltrup-Billig length, m (may exceed the isolator: then it does not fit).
    pub length_m: f64,
    /// x of the leading edge (floored at 0), m.
    pub start_m: f64,
    /// x where the train ends: the isolator exit, or a shock inside the combustor, m.
    pub end_m: f64,
    /// The distance to unstart, the lower of `margin_length` and `margin_pressure`, clipped
    /// to [0, 1].
    pub margin: f64,
    /// The same unclipped: negative past the unstart boundary, continuous across it.
    pub margin_unclipped: f64,
    /// 1 - s/L_iso unclipped: negative by the fraction of the isolator a train that does not
    /// fit would lack.
    pub margin_length: f64,
    /// (p_ns - p3)/(p_ns - p_s) unclipped: the unused fraction of the pressure rise the
    /// isolator can hold from the train's leading edge; negative beyond the normal shock.
    pub margin_pressure: f64,
    /// Which part `margin` is: "length" or "pressure".
    pub margin_limit: MarginLimit,
    /// The train fits in the isolator and the isolator can hold the pressure: the margin is
    /// not negative.
    pub holds: bool,
    /// Mach number and area fraction A3c/A3 of the core at the isolator exit (1 when
    /// attached); absent (null in JSON) when the separated balance found no core (a train
    /// the isolator cannot hold).
    pub core_mach: Option<f64>,
    pub core_area_fraction: Option<f64>,
}

impl ShockTrain {
    /// The train with its margins from their two parts.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        pressure_ratio: f64,
        pressure_ratio_limit: f64,
        length_m: f64,
        start_m: f64,
        end_m: f64,
        parts: MarginParts,
        core_mach: Option<f64>,
        core_area_fraction: Option<f64>,
    ) -> ShockTrain {
        let (margin, limit) = parts.governing();
        ShockTrain {
            pressure_ratio,
            pressure_ratio_limit,
            length_m,
            start_m,
            end_m,
            margin: margin.clamp(0.0, 1.0),
            margin_unclipped: margin,
            margin_length: parts.length,
            margin_pressure: parts.pressure,
            margin_limit: limit,
            holds: margin >= 0.0,
            core_mach,
            core_area_fraction,
        }
    }

    pub fn parts(&self) -> MarginParts {
        MarginParts {
            length: self.margin_length,
            pressure: self.margin_pressure,
        }
    }
}

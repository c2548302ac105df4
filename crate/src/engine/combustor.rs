//! Combustor: area, heat release, wall heat loss, friction and fuel mass addition as sources of
//! the generalised quasi-1-D flow ([`super::march`]), and its two ways of running:
//! - scram mode: supersonic from entrance to exit;
//! - ram mode: subsonic at the entrance, through a thermal throat, supersonic at the exit.
//!
//! The total temperature does not depend on the Mach number here (heat release follows the
//! mixing curves, and the wall loss uses the Reynolds analogy with the recovery temperature
//! taken as Tt: dTt/dx|wall = -St (4/D_h) (Tt - T_wall), St = factor cf/2). So Tt(x) is
//! integrated once, before any flow march, and the sonic numerator N(x, M = 1) is a function
//! of x alone: the thermal throat is found along x directly and both branches are integrated
//! away from it. No shooting on the entrance Mach number.

use super::march::{self, FlowState, Side, Sources, Stop};
use super::params::ScramjetParams;
use super::Fuel;
use crate::error::Error;

/// Width of the smooth cap on burned equivalence ratio around phi = 1 (fuel beyond
/// stoichiometric finds no oxygen). Smooth so that the heat release has no kink.
const RICH_CAP_HALF_WIDTH: f64 = 0.1;

/// The distributed sources of one combustor for one entrance total temperature and fuel.
pub struct Combustor<'a> {
    p: &'a ScramjetParams,
    fuel: Fuel,
    tt3: f64,
    cell: f64,
    /// Tt and dTt/dx at the n + 1 nodes (cubic Hermite in between).
    tt_nodes: Vec<(f64, f64)>,
}

/// Local state of the fuel/air mixture at one x.
struct Mixture {
    /// Mixed fuel / air mass ratio and its x derivative.
    f: f64,
    df: f64,
    /// d(burned fuel / air)/dx.
    dburn: f64,
}

impl<'a> Combustor<'a> {
    /// x is measured from the combustor entrance (station 3) in this module.
    pub fn new(p: &'a ScramjetParams, fuel: Fuel, tt3: f64) -> Self {
        let n = p.combustor_cells;
        let mut c = Combustor {
            p,
            fuel,
            tt3,
            cell: p.combustor_length_m / n as f64,
            tt_nodes: Vec::with_capacity(n + 1),
        };
        c.integrate_total_temperature();
        c
    }

    pub fn length(&self) -> f64 {
        self.p.combustor_length_m
    }

    /// Duct height (= area per metre of span) and its slope.
    pub fn area(&self, x: f64) -> (f64, f64) {
        let a3 = self.p.isolator_height_m;
        let slope = a3 * (self.p.combustor_area_ratio - 1.0) / self.p.combustor_length_m;
        (a3 + slope * x, slope)
    }

    fn mixture(&self, x: f64) -> Mixture {
        let p = self.p;
        let mut phi = 0.0;
        let mut dphi = 0.0;
        for (k, stage_phi) in [self.fuel.phi1, self.fuel.phi2].into_iter().enumerate() {
            let (eta, deta) = mixing_efficiency(
                x - p.injector_stations_m[k],
                p.mixing_lengths_m[k],
                p.mixing_exponent,
            );
            phi += stage_phi * eta;
            dphi += stage_phi * deta;
        }
        let fst = p.stoichiometric_fuel_air_ratio;
        Mixture {
            f: fst * phi,
            df: fst * dphi,
            dburn: fst * dphi * rich_cap_slope(phi),
        }
    }

    /// Fuel / air ratio mixed by x.
    pub fn fuel_air_ratio(&self, x: f64) -> f64 {
        self.mixture(x).f
    }

    /// Energy per unit of air: d[(1+f) Tt] = T_fuel df + eta_c LHV dburn / cp - wall loss.
    fn tt_rate(&self, x: f64, tt: f64) -> f64 {
        let p = self.p;
        let mix = self.mixture(x);
        let release = p.combustion_efficiency * p.fuel_lower_heating_value_j_kg / p.cp();
        (p.fuel_temperature_k * mix.df + release * mix.dburn
            - (1.0 + mix.f) * self.wall_loss_rate(x, tt)
            - mix.df * tt)
            / (1.0 + mix.f)
    }

    /// Wall heat loss as a total-temperature drop per metre, K/m.
    pub fn wall_loss_rate(&self, x: f64, tt: f64) -> f64 {
        let p = self.p;
        let stanton = 0.5 * p.reynolds_analogy_factor * p.skin_friction_coefficient;
        let hydraulic_diameter = 2.0 * self.area(x).0;
        stanton * 4.0 / hydraulic_diameter * (tt - p.wall_temperature_k)
    }

    fn integrate_total_temperature(&mut self) {
        let h = self.cell;
        let mut tt = self.tt3;
        for i in 0..=self.p.combustor_cells {
            let x = i as f64 * h;
            let rate = self.tt_rate(x, tt);
            self.tt_nodes.push((tt, rate));
            if i < self.p.combustor_cells {
                let k1 = rate;
                let k2 = self.tt_rate(x + 0.5 * h, tt + 0.5 * h * k1);
                let k3 = self.tt_rate(x + 0.5 * h, tt + 0.5 * h * k2);
                let k4 = self.tt_rate(x + h, tt + h * k3);
                tt += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            }
        }
    }

    /// Total temperature at x (cubic Hermite between the nodes of the Tt integration).
    pub fn total_temperature(&self, x: f64) -> f64 {
        let n = self.p.combustor_cells;
        let i = ((x / self.cell).floor().max(0.0) as usize).min(n - 1);
        let t = (x - i as f64 * self.cell) / self.cell;
        let (y0, d0) = self.tt_nodes[i];
        let (y1, d1) = self.tt_nodes[i + 1];
        let h = self.cell;
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * h * d0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * h * d1
    }

    /// The sources of the quasi-1-D equations at x.
    pub fn sources(&self, x: f64) -> Sources {
        let (a, da) = self.area(x);
        let tt = self.total_temperature(x);
        let mix = self.mixture(x);
        Sources {
            dln_area: da / a,
            dln_tt: self.tt_rate(x, tt) / tt,
            friction: 4.0 * self.p.skin_friction_coefficient / (2.0 * a),
            dln_mass: mix.df / (1.0 + mix.f),
            injectant_velocity_ratio: self.p.fuel_axial_velocity_ratio,
        }
    }

    /// N(x, M = 1): where it vanishes and decreases sits a thermal throat.
    fn sonic_numerator(&self, x: f64) -> f64 {
        self.sources(x).numerator(self.p.gamma, 1.0)
    }
}

/// eta = 1 - (1 - xi)^k for xi = s/L in [0, 1]; its x derivative.
fn mixing_efficiency(s: f64, length: f64, k: f64) -> (f64, f64) {
    if s <= 0.0 {
        return (0.0, 0.0);
    }
    let xi = s / length;
    if xi >= 1.0 {
        return (1.0, 0.0);
    }
    let rest = (1.0 - xi).powf(k - 1.0);
    (1.0 - rest * (1.0 - xi), k * rest / length)
}

/// d(burned phi)/d(mixed phi): 1 when lean, 0 when rich, a quadratic blend across phi = 1.
fn rich_cap_slope(phi: f64) -> f64 {
    let d = RICH_CAP_HALF_WIDTH;
    if phi <= 1.0 - d {
        1.0
    } else if phi >= 1.0 + d {
        0.0
    } else {
        1.0 - (phi - 1.0 + d) / (2.0 * d)
    }
}

/// One point of the combustor flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowPoint {
    /// From the combustor entrance, m.
    pub x: f64,
    pub mach: f64,
    pub p_pa: f64,
    pub t_k: f64,
    pub tt_k: f64,
    /// Air plus mixed fuel, kg/(s m).
    pub mdot_kg_s: f64,
    pub area_m2: f64,
}

/// The combustor solution in either mode.
#[derive(Debug, Clone, PartialEq)]
pub struct CombustorFlow {
    pub ram: bool,
    pub entrance: FlowPoint,
    pub exit: FlowPoint,
    /// Thermal throat x (from the combustor entrance) in ram mode.
    pub throat_m: Option<f64>,
    /// Highest static pressure at the march nodes, Pa.
    pub peak_pressure_pa: f64,
    /// Every node, upstream to downstream, when a profile was asked for.
    pub points: Vec<FlowPoint>,
}

impl Combustor<'_> {
    /// Turns a march state into a flow point.
    fn point(&self, x: f64, s: &FlowState, side: Side, mdot_air: f64) -> FlowPoint {
        let g = self.p.gamma;
        let u = s.mach_squared(side).max(0.0);
        let (a, _) = self.area(x);
        let tt = self.total_temperature(x);
        FlowPoint {
            x,
            mach: u.sqrt(),
            p_pa: s.ln_impulse.exp() / (a * (1.0 + g * u)),
            t_k: tt / (1.0 + 0.5 * (g - 1.0) * u),
            tt_k: tt,
            mdot_kg_s: mdot_air * (1.0 + self.fuel_air_ratio(x)),
            area_m2: a,
        }
    }

    fn impulse(&self, x: f64, mach: f64, p_pa: f64) -> f64 {
        p_pa * self.area(x).0 * (1.0 + self.p.gamma * mach * mach)
    }

    /// Supersonic march from the entrance state; `None` if the flow chokes.
    pub fn scram(
        &self,
        mdot_air: f64,
        m3: f64,
        p3: f64,
        keep_points: bool,
    ) -> Option<CombustorFlow> {
        let start = FlowState::from_mach_squared(m3 * m3, self.impulse(0.0, m3, p3));
        let mut points = Vec::new();
        let mut peak = p3;
        let src = |x: f64| self.sources(x);
        let end = march::march(
            self.p.gamma,
            &src,
            (0.0, self.length()),
            start,
            self.p.combustor_cells,
            Side::Supersonic,
            |x, s| {
                let pt = self.point(x, s, Side::Supersonic, mdot_air);
                peak = peak.max(pt.p_pa);
                if keep_points {
                    points.push(pt);
                }
            },
        );
        let end = end.ok()?;
        Some(CombustorFlow {
            ram: false,
            entrance: self.point(0.0, &start, Side::Supersonic, mdot_air),
            exit: self.point(self.length(), &end, Side::Supersonic, mdot_air),
            throat_m: None,
            peak_pressure_pa: peak,
            points,
        })
    }

    /// Ram mode: locate the thermal throat, integrate the subsonic branch back to the
    /// entrance and the supersonic branch on to the exit.
    pub fn ram(&self, mdot_air: f64, keep_points: bool) -> Result<CombustorFlow, Error> {
        let g = self.p.gamma;
        let xt = self.thermal_throat()?;
        let at_exit = xt >= self.length();
        let (a_t, _) = self.area(xt);
        let tt_t = self.total_temperature(xt);
        let mdot_t = mdot_air * (1.0 + self.fuel_air_ratio(xt));
        // Sonic state at the throat from continuity.
        let t_t = tt_t / (0.5 * (g + 1.0));
        let p_t = mdot_t * (self.p.gas_constant_j_kg_k * t_t / g).sqrt() / a_t;
        let ln_i_t = (p_t * a_t * (1.0 + g)).ln();

        // Step off the throat on the local (L'Hopital) solution, u - 1 = s (x - xt).
        let (offset, slope) = if at_exit {
            (0.0, 0.0)
        } else {
            (0.25 * self.cell, self.throat_slope(xt)?)
        };
        let src = |x: f64| self.sources(x);
        let dln_i = self.sources(xt).dln_impulse(g, 1.0);
        let off = |sign: f64| FlowState {
            w: (slope * offset).powi(2),
            ln_impulse: ln_i_t + sign * offset * dln_i,
        };

        let mut upstream = Vec::new();
        let sub_cells = cells_for(xt - offset, self.cell);
        let sub = march::march(
            g,
            &src,
            (xt - offset, 0.0),
            off(-1.0),
            sub_cells,
            Side::Subsonic,
            |x, s| upstream.push(self.point(x, s, Side::Subsonic, mdot_air)),
        )
        .map_err(|Stop::Choked { x }| Error::NoConvergence {
            what: "ram-mode subsonic branch".into(),
            detail: format!("the flow upstream of the thermal throat reached M = 1 at x = {x:.3} m"),
        })?;

        let mut downstream = Vec::new();
        let exit = if at_exit {
            self.point(xt, &off(1.0), Side::Supersonic, mdot_air)
        } else {
            let sup_cells = cells_for(self.length() - xt - offset, self.cell);
            let end = march::march(
                g,
                &src,
                (xt + offset, self.length()),
                off(1.0),
                sup_cells,
                Side::Supersonic,
                |x, s| downstream.push(self.point(x, s, Side::Supersonic, mdot_air)),
            )
            .map_err(|Stop::Choked { x }| Error::NoConvergence {
                what: "ram-mode supersonic branch".into(),
                detail: format!("the flow re-chokes downstream of the throat at x = {x:.3} m"),
            })?;
            self.point(self.length(), &end, Side::Supersonic, mdot_air)
        };
        let entrance = self.point(0.0, &sub, Side::Subsonic, mdot_air);
        let peak = upstream
            .iter()
            .chain(downstream.iter())
            .fold(entrance.p_pa, |m, pt| m.max(pt.p_pa));
        let points = if keep_points {
            let mut pts: Vec<FlowPoint> = upstream.into_iter().rev().collect();
            pts.extend(downstream);
            pts
        } else {
            Vec::new()
        };
        Ok(CombustorFlow {
            ram: true,
            entrance,
            exit,
            throat_m: Some(xt),
            peak_pressure_pa: peak,
            points,
        })
    }

    /// x of the thermal throat: the maximum of the integral of N(x, 1) (the minimum of the
    /// sonic "effective area"), refined to the zero of N between nodes. At the exit if N is
    /// still positive there.
    fn thermal_throat(&self) -> Result<f64, Error> {
        let n = self.p.combustor_cells;
        let h = self.cell;
        let values: Vec<f64> = (0..=n).map(|i| self.sonic_numerator(i as f64 * h)).collect();
        let (mut best, mut integral, mut best_integral) = (0, 0.0, 0.0);
        for i in 1..=n {
            integral += 0.5 * h * (values[i - 1] + values[i]);
            if integral > best_integral {
                best_integral = integral;
                best = i;
            }
        }
        if best == 0 {
            return Err(Error::Infeasible(
                "the combustor chokes but has no thermal throat (N < 0 throughout)".into(),
            ));
        }
        if best == n && values[n] >= 0.0 {
            return Ok(self.length());
        }
        let (lo, hi) = if values[best] > 0.0 {
            (best, best + 1)
        } else {
            (best - 1, best)
        };
        Ok(self.refine_zero(lo as f64 * h, (hi as f64 * h).min(self.length())))
    }

    /// Zero of N(x, 1) in [a, b] (N(a) >= 0 >= N(b)) by the Illinois false-position method.
    fn refine_zero(&self, mut a: f64, mut b: f64) -> f64 {
        let (mut fa, mut fb) = (self.sonic_numerator(a), self.sonic_numerator(b));
        if fa * fb > 0.0 {
            return if fa.abs() < fb.abs() { a } else { b };
        }
        let mut side = 0;
        for _ in 0..60 {
            let x = (a * fb - b * fa) / (fb - fa);
            let fx = self.sonic_numerator(x);
            if fx * fb > 0.0 {
                b = x;
                fb = fx;
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            } else {
                a = x;
                fa = fx;
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            }
            if (b - a).abs() < 1e-12 * self.length() || fx == 0.0 {
                return x;
            }
        }
        0.5 * (a + b)
    }

    fn throat_slope(&self, xt: f64) -> Result<f64, Error> {
        let d = 1e-5 * self.length();
        let (a, b) = ((xt - d).max(0.0), (xt + d).min(self.length()));
        let dn_dx = (self.sonic_numerator(b) - self.sonic_numerator(a)) / (b - a);
        march::throat_slope(self.p.gamma, &self.sources(xt), dn_dx).ok_or_else(|| {
            Error::NoConvergence {
                what: "thermal throat".into(),
                detail: format!("N(x, M=1) does not decrease through x = {xt:.4} m"),
            }
        })
    }
}

/// Enough RK4 cells for a span at roughly the combustor's cell size.
fn cells_for(span: f64, cell: f64) -> usize {
    ((span.abs() / cell).ceil() as usize).max(1)
}

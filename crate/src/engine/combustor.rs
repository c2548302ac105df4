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
use crate::gas;

/// Width of the smooth cap on burned equivalence ratio around phi = 1 (fuel beyond
/// stoichiometric finds no oxygen). Smooth so that the heat release has no kink.
const RICH_CAP_HALF_WIDTH: f64 = 0.1;

/// The distributed sources of one combustor for one entrance total temperature and fuel.
pub struct Combustor<'a> {
    p: &'a ScramjetParams,
    fuel: Fuel,
    tt3: f64,
    /// March stations: a uniform grid plus the kinks of the heat release (injectors, ends of
    /// mixing), so that no Runge-Kutta step straddles a jump in a source's slope.
    nodes: Vec<f64>,
    /// Tt and its one-sided slopes at the nodes (cubic Hermite in between).
    tt_nodes: Vec<NodeTt>,
    /// eta_c LHV / cp: total-temperature rise per unit of burned fuel/air ratio, K.
    release_k: f64,
}

#[derive(Debug, Clone, Copy)]
struct NodeTt {
    tt: f64,
    slope_left: f64,
    slope_right: f64,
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
        let mut c = Combustor {
            p,
            fuel,
            tt3,
            nodes: march_stations(p),
            tt_nodes: Vec::new(),
            release_k: p.combustion_efficiency * p.fuel_lower_heating_value_j_kg / p.cp(),
        };
        c.integrate_total_temperature();
        c
    }

    /// The march stations (from the combustor entrance), m.
    pub fn stations(&self) -> &[f64] {
        &self.nodes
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
        self.tt_rate_with(tt, &self.mixture(x), self.area(x).0)
    }

    fn tt_rate_with(&self, tt: f64, mix: &Mixture, area: f64) -> f64 {
        let p = self.p;
        (p.fuel_temperature_k * mix.df + self.release_k * mix.dburn
            - (1.0 + mix.f) * self.wall_loss_rate_at_area(area, tt)
            - mix.df * tt)
            / (1.0 + mix.f)
    }

    /// Wall heat loss as a total-temperature drop per metre, K/m.
    pub fn wall_loss_rate(&self, x: f64, tt: f64) -> f64 {
        self.wall_loss_rate_at_area(self.area(x).0, tt)
    }

    fn wall_loss_rate_at_area(&self, area: f64, tt: f64) -> f64 {
        let p = self.p;
        let stanton = 0.5 * p.reynolds_analogy_factor * p.skin_friction_coefficient;
        let hydraulic_diameter = 2.0 * area;
        stanton * 4.0 / hydraulic_diameter * (tt - p.wall_temperature_k)
    }

    fn integrate_total_temperature(&mut self) {
        let mut tt = self.tt3;
        let n = self.nodes.len();
        self.tt_nodes.reserve(n);
        for i in 0..n {
            let x = self.nodes[i];
            // One-sided slopes: the heat release's slope jumps at an injector, and each cell's
            // Hermite interpolant (and each Runge-Kutta step) must see its own side of it.
            let left = i.checked_sub(1).map_or(0.0, |j| x - self.nodes[j]);
            let right = self.nodes.get(i + 1).map_or(0.0, |&next| next - x);
            let slope_right = self.tt_rate(x + march::INSIDE * right, tt);
            let slope_left = if self.is_kink(x) {
                self.tt_rate(x - march::INSIDE * left, tt)
            } else {
                slope_right
            };
            self.tt_nodes.push(NodeTt {
                tt,
                slope_left,
                slope_right,
            });
            if i + 1 < n {
                let h = right;
                let k1 = slope_right;
                let k2 = self.tt_rate(x + 0.5 * h, tt + 0.5 * h * k1);
                let k3 = self.tt_rate(x + 0.5 * h, tt + 0.5 * h * k2);
                let k4 = self.tt_rate(x + (1.0 - march::INSIDE) * h, tt + h * k3);
                tt += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            }
        }
    }

    /// An injector station, where the slope of the heat release jumps.
    fn is_kink(&self, x: f64) -> bool {
        let tiny = 1e-6 * self.p.combustor_length_m;
        self.p
            .injector_stations_m
            .iter()
            .any(|&xi| (x - xi).abs() < tiny)
    }

    /// Total temperature at x (cubic Hermite between the nodes of the Tt integration).
    pub fn total_temperature(&self, x: f64) -> f64 {
        let last = self.nodes.len() - 2;
        let i = self
            .nodes
            .partition_point(|&n| n <= x)
            .saturating_sub(1)
            .min(last);
        let h = self.nodes[i + 1] - self.nodes[i];
        let t = (x - self.nodes[i]) / h;
        let (y0, d0) = (self.tt_nodes[i].tt, self.tt_nodes[i].slope_right);
        let (y1, d1) = (self.tt_nodes[i + 1].tt, self.tt_nodes[i + 1].slope_left);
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
            dln_tt: self.tt_rate_with(tt, &mix, a) / tt,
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
    // powf is most of the cost of a source evaluation: the usual integer shapes avoid it.
    let rest = if k == 2.0 {
        1.0 - xi
    } else if k == 3.0 {
        (1.0 - xi) * (1.0 - xi)
    } else {
        (1.0 - xi).powf(k - 1.0)
    };
    (1.0 - rest * (1.0 - xi), k * rest / length)
}

/// Uniform stations plus the kinks of the mixing curves, sorted, without near-duplicates.
fn march_stations(p: &ScramjetParams) -> Vec<f64> {
    let len = p.combustor_length_m;
    let n = p.combustor_cells;
    let mut xs: Vec<f64> = (0..=n).map(|i| len * i as f64 / n as f64).collect();
    for k in 0..2 {
        let x = p.injector_stations_m[k];
        xs.push(x);
        xs.push(x + p.mixing_lengths_m[k]);
    }
    xs.retain(|x| (0.0..=len).contains(x));
    xs.sort_by(f64::total_cmp);
    let tiny = 1e-6 * len;
    xs.dedup_by(|b, a| *b - *a < tiny);
    if let Some(last) = xs.last_mut() {
        *last = len;
    }
    xs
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

/// A normal shock inside the combustor: where, and the pressures either side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CombustorShock {
    pub x: f64,
    pub mach_before: f64,
    pub p_before_pa: f64,
    pub p_after_pa: f64,
}

/// The combustor solution in either mode.
#[derive(Debug, Clone, PartialEq)]
pub struct CombustorFlow {
    pub ram: bool,
    pub entrance: FlowPoint,
    pub exit: FlowPoint,
    /// Thermal throat x (from the combustor entrance) in ram mode.
    pub throat_m: Option<f64>,
    /// In ram mode with the shock system standing inside the combustor (the isolator exit
    /// still supersonic): the normal shock's x and the states either side of it.
    pub shock: Option<CombustorShock>,
    /// Highest static pressure at the march nodes, Pa.
    pub peak_pressure_pa: f64,
    /// Every node, upstream to downstream, when a profile was asked for.
    pub points: Vec<FlowPoint>,
}

/// March result kept at every station (the cost is a few hundred bytes).
#[derive(Debug, Clone, Copy)]
struct Node {
    x: f64,
    state: FlowState,
}

/// How a supersonic march from the entrance ended.
pub enum ScramOutcome {
    /// Supersonic throughout: scram mode.
    Passed(CombustorFlow),
    /// Choked at `x`: ram mode; the supersonic solution up to there is kept, because the shock
    /// that makes the flow subsonic may stand inside the combustor.
    Choked(SupersonicEntry),
}

/// The supersonic flow from the entrance up to where it choked.
pub struct SupersonicEntry {
    nodes: Vec<Node>,
    choked_at: f64,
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

    /// Supersonic march from the entrance state.
    pub fn scram(&self, mdot_air: f64, m3: f64, p3: f64, keep_points: bool) -> ScramOutcome {
        let start = FlowState::from_mach_squared(m3 * m3, self.impulse(0.0, m3, p3));
        let mut nodes = Vec::with_capacity(self.nodes.len());
        let src = |x: f64| self.sources(x);
        let end = march::march_through(
            self.p.gamma,
            &src,
            self.nodes.iter().copied(),
            start,
            Side::Supersonic,
            |x, s| nodes.push(Node { x, state: *s }),
        );
        let end = match end {
            Ok(end) => end,
            Err(Stop::Choked { x }) => {
                return ScramOutcome::Choked(SupersonicEntry {
                    nodes,
                    choked_at: x,
                });
            }
        };
        let points: Vec<FlowPoint> = nodes
            .iter()
            .map(|n| self.point(n.x, &n.state, Side::Supersonic, mdot_air))
            .collect();
        let peak = points.iter().fold(p3, |m, q| m.max(q.p_pa));
        ScramOutcome::Passed(CombustorFlow {
            ram: false,
            entrance: points[0],
            exit: self.point(self.length(), &end, Side::Supersonic, mdot_air),
            throat_m: None,
            shock: None,
            peak_pressure_pa: peak,
            points: if keep_points { points } else { Vec::new() },
        })
    }

    /// Ram mode: locate the thermal throat downstream of where the supersonic flow choked,
    /// integrate the subsonic branch back towards the entrance and the supersonic branch on to
    /// the exit. If the subsonic branch reaches the entrance, the shock train stands in the
    /// isolator; if it turns sonic first, a normal shock stands in the combustor where the
    /// supersonic entrance flow, shocked, meets the subsonic branch.
    pub fn ram(
        &self,
        mdot_air: f64,
        entry: &SupersonicEntry,
        keep_points: bool,
    ) -> Result<CombustorFlow, Error> {
        let g = self.p.gamma;
        let xt = self.thermal_throat(entry.choked_at)?;
        let at_exit = xt >= self.length();
        let (a_t, _) = self.area(xt);
        let tt_t = self.total_temperature(xt);
        let mdot_t = mdot_air * (1.0 + self.fuel_air_ratio(xt));
        // Sonic state at the throat from continuity: p* = mdot sqrt(R T*/g) / A.
        let t_t = tt_t / (0.5 * (g + 1.0));
        let p_t = mdot_t * (self.p.gas_constant_j_kg_k * t_t / g).sqrt() / a_t;
        let ln_i_t = (p_t * a_t * (1.0 + g)).ln();

        // Step off the throat on the local (L'Hopital) solution, u - 1 = s (x - xt). An exit
        // throat needs no offset: there w = (u-1)^2 is linear in x and the march is regular.
        let offset = if at_exit {
            0.0
        } else {
            0.25 * self.typical_cell()
        };
        let slope = if at_exit { 0.0 } else { self.throat_slope(xt)? };
        let dln_i = self.sources(xt).dln_impulse(g, 1.0);
        let off = |sign: f64| FlowState {
            w: (slope * offset).powi(2),
            ln_impulse: ln_i_t + sign * offset * dln_i,
        };
        let src = |x: f64| self.sources(x);

        let x_sub = xt - offset;
        let upstream_xs =
            std::iter::once(x_sub).chain(self.nodes.iter().rev().copied().filter(|&x| x < x_sub));
        let mut upstream: Vec<Node> = Vec::with_capacity(self.nodes.len());
        let sub = march::march_through(g, &src, upstream_xs, off(-1.0), Side::Subsonic, |x, s| {
            upstream.push(Node { x, state: *s })
        });
        let shock = match sub {
            Ok(_) => None,
            Err(Stop::Choked { x }) => {
                let supersonic = self.with_sonic_point(entry);
                Some(self.combustor_shock(&supersonic, entry.choked_at, &upstream, x)?)
            }
        };

        let mut downstream: Vec<Node> = Vec::new();
        let exit = if at_exit {
            self.point(xt, &off(1.0), Side::Supersonic, mdot_air)
        } else {
            let x_sup = xt + offset;
            let xs =
                std::iter::once(x_sup).chain(self.nodes.iter().copied().filter(|&x| x > x_sup));
            let end = march::march_through(g, &src, xs, off(1.0), Side::Supersonic, |x, s| {
                downstream.push(Node { x, state: *s })
            })
            .map_err(|Stop::Choked { x }| Error::NoConvergence {
                what: "ram-mode supersonic branch".into(),
                detail: format!("the flow re-chokes downstream of the throat at x = {x:.3} m"),
            })?;
            self.point(self.length(), &end, Side::Supersonic, mdot_air)
        };

        // Assemble upstream to downstream: supersonic entry (if the shock is in the combustor),
        // the subsonic branch from the shock (or the entrance) to the throat, then downstream.
        let mut points = Vec::with_capacity(self.nodes.len() + 4);
        if let Some(s) = &shock {
            for n in entry.nodes.iter().filter(|n| n.x < s.x) {
                points.push(self.point(n.x, &n.state, Side::Supersonic, mdot_air));
            }
            points.push(self.point_at(s.x, s.mach_before, s.p_before_pa, mdot_air));
            points.push(self.after_shock(s, mdot_air));
        }
        let x_from = shock.map_or(f64::NEG_INFINITY, |s| s.x);
        for n in upstream.iter().rev().filter(|n| n.x > x_from) {
            points.push(self.point(n.x, &n.state, Side::Subsonic, mdot_air));
        }
        for n in &downstream {
            points.push(self.point(n.x, &n.state, Side::Supersonic, mdot_air));
        }
        let entrance = points[0];
        let peak = points.iter().fold(entrance.p_pa, |m, q| m.max(q.p_pa));
        Ok(CombustorFlow {
            ram: true,
            entrance,
            exit,
            throat_m: Some(xt),
            shock,
            peak_pressure_pa: peak,
            points: if keep_points { points } else { Vec::new() },
        })
    }

    fn point_at(&self, x: f64, mach: f64, p_pa: f64, mdot_air: f64) -> FlowPoint {
        let g = self.p.gamma;
        let tt = self.total_temperature(x);
        FlowPoint {
            x,
            mach,
            p_pa,
            t_k: tt / (1.0 + 0.5 * (g - 1.0) * mach * mach),
            tt_k: tt,
            mdot_kg_s: mdot_air * (1.0 + self.fuel_air_ratio(x)),
            area_m2: self.area(x).0,
        }
    }

    fn after_shock(&self, s: &CombustorShock, mdot_air: f64) -> FlowPoint {
        let g = self.p.gamma;
        let m = gas::normal_shock(g, s.mach_before.max(1.0)).map_or(1.0, |n| n.mach2);
        self.point_at(s.x, m, s.p_after_pa, mdot_air)
    }

    /// Where the shocked supersonic entrance flow meets the subsonic branch: the x at which
    /// M_sub(x) = M_after_normal_shock(M_sup(x)), interpolated linearly between stations.
    fn combustor_shock(
        &self,
        supersonic: &[Node],
        choked_at: f64,
        upstream: &[Node],
        sonic_at: f64,
    ) -> Result<CombustorShock, Error> {
        let g = self.p.gamma;
        let after = |m_sup: f64| gas::normal_shock(g, m_sup.max(1.0)).map_or(1.0, |n| n.mach2);
        let mut previous: Option<(f64, f64, FlowState)> = None;
        for sup in supersonic.iter().filter(|n| n.x >= sonic_at) {
            let Some(m_sub) = subsonic_mach_at(upstream, sup.x) else {
                continue;
            };
            let m_sup = sup.state.mach_squared(Side::Supersonic).max(1.0).sqrt();
            let f = m_sub - after(m_sup);
            if f <= 0.0 {
                let (x, before) = match previous {
                    Some((x0, f0, s0)) => {
                        let t = f0 / (f0 - f);
                        (x0 + t * (sup.x - x0), lerp_state(&s0, &sup.state, t))
                    }
                    None => (sup.x, sup.state),
                };
                let m_before = before.mach_squared(Side::Supersonic).max(1.0).sqrt();
                let area = self.area(x).0;
                let p_before = before.ln_impulse.exp() / (area * (1.0 + g * m_before * m_before));
                let ratio = gas::normal_shock(g, m_before)?.p2_p1;
                return Ok(CombustorShock {
                    x,
                    mach_before: m_before,
                    p_before_pa: p_before,
                    p_after_pa: p_before * ratio,
                });
            }
            previous = Some((sup.x, f, sup.state));
        }
        Err(Error::NoConvergence {
            what: "ram-mode shock position".into(),
            detail: format!(
                "the subsonic branch turned sonic at x = {sonic_at:.3} m and no normal shock \
                 of the supersonic entrance flow matches it before it chokes at x = {choked_at:.3} m"
            ),
        })
    }

    /// The supersonic entry flow with its sonic point appended (the shock may stand in the
    /// last, partial step before it). Only the in-combustor shock needs it: it costs 40 steps.
    fn with_sonic_point(&self, entry: &SupersonicEntry) -> Vec<Node> {
        let mut nodes = entry.nodes.clone();
        if let Some(last) = entry.nodes.last() {
            let next = self
                .nodes
                .iter()
                .copied()
                .find(|&n| n > last.x)
                .unwrap_or(last.x);
            let src = |x: f64| self.sources(x);
            let (x, state) = march::sonic_point(
                self.p.gamma,
                &src,
                last.x,
                last.state,
                next - last.x,
                Side::Supersonic,
            );
            nodes.push(Node { x, state });
        }
        nodes
    }

    fn typical_cell(&self) -> f64 {
        self.length() / self.p.combustor_cells as f64
    }

    /// x of the thermal throat downstream of `choked_at`: the maximum of the integral of
    /// N(x, 1) there (the minimum of the sonic "effective area" the subsonic flow must pass),
    /// refined to the zero of N between stations; at the exit if N is still positive there.
    fn thermal_throat(&self, choked_at: f64) -> Result<f64, Error> {
        let first = self
            .nodes
            .partition_point(|&x| x < choked_at)
            .saturating_sub(1);
        let xs = &self.nodes[first..];
        let values: Vec<f64> = xs.iter().map(|&x| self.sonic_numerator(x)).collect();
        let (mut best, mut integral, mut best_integral) = (0, 0.0, f64::NEG_INFINITY);
        for i in 1..xs.len() {
            integral += 0.5 * (xs[i] - xs[i - 1]) * (values[i - 1] + values[i]);
            if integral > best_integral {
                best_integral = integral;
                best = i;
            }
        }
        let last = xs.len() - 1;
        if best == last && values[last] >= 0.0 {
            return Ok(self.length());
        }
        if values[best] > 0.0 && best < last {
            Ok(self.refine_zero(xs[best], xs[best + 1]))
        } else if best > 0 && values[best - 1] > 0.0 {
            Ok(self.refine_zero(xs[best - 1], xs[best]))
        } else {
            Err(Error::NoConvergence {
                what: "thermal throat".into(),
                detail: format!("N(x, M=1) has no downward zero after x = {choked_at:.3} m"),
            })
        }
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

/// Mach number of the subsonic branch (stations in decreasing x) at x, linearly interpolated;
/// `None` outside the stretch it covers.
fn subsonic_mach_at(upstream: &[Node], x: f64) -> Option<f64> {
    let mach = |n: &Node| n.state.mach_squared(Side::Subsonic).max(0.0).sqrt();
    upstream.windows(2).find_map(|w| {
        let (hi, lo) = (&w[0], &w[1]);
        (lo.x <= x && x <= hi.x).then(|| {
            let t = if hi.x > lo.x {
                (x - lo.x) / (hi.x - lo.x)
            } else {
                0.0
            };
            mach(lo) + t * (mach(hi) - mach(lo))
        })
    })
}

fn lerp_state(a: &FlowState, b: &FlowState, t: f64) -> FlowState {
    FlowState {
        w: a.w + (b.w - a.w) * t,
        ln_impulse: a.ln_impulse + (b.ln_impulse - a.ln_impulse) * t,
    }
}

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

use super::march::{self, FlowState, Side, Sources, Stage, Stop};
use super::params::ScramjetParams;
use super::Fuel;
use crate::error::Error;
use crate::gas;
use std::borrow::Cow;

/// Width of the smooth cap on burned equivalence ratio around phi = 1 (fuel beyond
/// stoichiometric finds no oxygen). Smooth so that the heat release has no kink.
const RICH_CAP_HALF_WIDTH: f64 = 0.1;

/// The distributed sources of one combustor for one entrance total temperature and fuel.
pub struct Combustor<'a> {
    p: &'a ScramjetParams,
    fuel: Fuel,
    tt3: f64,
    /// March stations and what the geometry alone fixes at the points where the march and the
    /// Tt integration take their sources (built once per engine by [`Grid::new`]).
    grid: Cow<'a, Grid>,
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

/// The total-temperature equation at one x: dTt/dx = a - b Tt (see [`Combustor::tt_law`]).
struct TtLaw {
    a: f64,
    b: f64,
    /// dln(mdot)/dx = df/(1+f), a source of the flow equations too.
    dln_mass: f64,
}

impl TtLaw {
    fn rate(&self, tt: f64) -> f64 {
        self.a - self.b * tt
    }
}

/// Local state of the fuel/air mixture at one x.
struct Mixture {
    /// Mixed fuel / air mass ratio and its x derivative.
    f: f64,
    df: f64,
    /// d(burned fuel / air)/dx.
    dburn: f64,
}

/// The march stations of a combustor and, at every point where a Runge-Kutta step between
/// neighbouring stations takes its sources, what depends on the parameters alone (area,
/// friction, wall-loss coefficient, mixing curves, Hermite weights of the Tt interpolant).
/// An evaluation then only adds what fuel and entrance temperature change. Built once per
/// engine: it depends on nothing else.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// A uniform grid plus the kinks of the heat release (injectors, ends of mixing), so that
    /// no Runge-Kutta step straddles a jump in a source's slope.
    nodes: Vec<f64>,
    /// Per node: an injector station, where the slope of the heat release jumps.
    kink: Vec<bool>,
    /// Step i runs from node i to node i + 1.
    downstream: Vec<StepPoints>,
    /// Step i runs from node i + 1 to node i.
    upstream: Vec<StepPoints>,
}

/// The three source points of one Runge-Kutta step (see [`march::Stage`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct StepPoints {
    start: GridPoint,
    mid: GridPoint,
    end: GridPoint,
}

impl StepPoints {
    fn at(&self, stage: Stage) -> &GridPoint {
        match stage {
            Stage::Start => &self.start,
            Stage::Mid => &self.mid,
            Stage::End => &self.end,
        }
    }
}

/// What the geometry fixes at one x.
#[derive(Debug, Clone, Copy, PartialEq)]
struct GridPoint {
    area: f64,
    dln_area: f64,
    /// 4 cf / D_h.
    friction: f64,
    /// St 4 / D_h: wall loss per kelvin of Tt - T_wall, 1/m.
    wall: f64,
    /// Mixing efficiency and its x derivative of each stage.
    eta: [(f64, f64); 2],
    /// Cell of the Tt interpolant the point lies in, and the Hermite weights there
    /// (of Tt_i, h dTt_i, Tt_i+1, h dTt_i+1).
    cell: usize,
    hermite: [f64; 4],
}

impl Grid {
    pub fn new(p: &ScramjetParams) -> Grid {
        let nodes = march_stations(p);
        let tiny = 1e-6 * p.combustor_length_m;
        let kink = nodes
            .iter()
            .map(|&x| {
                p.injector_stations_m
                    .iter()
                    .any(|&xi| (x - xi).abs() < tiny)
            })
            .collect();
        let step = |x: f64, h: f64| {
            let at = |stage| GridPoint::new(p, &nodes, march::stage_x(x, h, stage));
            StepPoints {
                start: at(Stage::Start),
                mid: at(Stage::Mid),
                end: at(Stage::End),
            }
        };
        let downstream = nodes.windows(2).map(|w| step(w[0], w[1] - w[0])).collect();
        let upstream = nodes.windows(2).map(|w| step(w[1], w[0] - w[1])).collect();
        Grid {
            nodes,
            kink,
            downstream,
            upstream,
        }
    }

    pub fn stations(&self) -> &[f64] {
        &self.nodes
    }
}

impl GridPoint {
    fn new(p: &ScramjetParams, nodes: &[f64], x: f64) -> GridPoint {
        let (area, slope) = duct_area(p, x);
        let (cell, hermite) = hermite_weights(nodes, x);
        GridPoint {
            area,
            dln_area: slope / area,
            friction: friction_at_area(p, area),
            wall: wall_coefficient(p, area),
            eta: mixing(p, x),
            cell,
            hermite,
        }
    }
}

/// Duct height (= area per metre of span) and its slope: linear from A3 = A2.
fn duct_area(p: &ScramjetParams, x: f64) -> (f64, f64) {
    let a3 = p.isolator_height_m;
    let slope = a3 * (p.combustor_area_ratio - 1.0) / p.combustor_length_m;
    (a3 + slope * x, slope)
}

fn friction_at_area(p: &ScramjetParams, area: f64) -> f64 {
    4.0 * p.skin_friction_coefficient / (2.0 * area)
}

/// St 4 / D_h with the Reynolds analogy, D_h = 2 A (a two-dimensional channel).
fn wall_coefficient(p: &ScramjetParams, area: f64) -> f64 {
    let stanton = 0.5 * p.reynolds_analogy_factor * p.skin_friction_coefficient;
    let hydraulic_diameter = 2.0 * area;
    stanton * 4.0 / hydraulic_diameter
}

/// Mixing efficiency of each stage at x, with its x derivative.
fn mixing(p: &ScramjetParams, x: f64) -> [(f64, f64); 2] {
    std::array::from_fn(|k| {
        mixing_efficiency(
            x - p.injector_stations_m[k],
            p.mixing_lengths_m[k],
            p.mixing_exponent,
        )
    })
}

/// Cell of x among the nodes (the last for x at or beyond the end) and the cubic Hermite
/// weights at x, the slope weights multiplied by the cell length.
fn hermite_weights(nodes: &[f64], x: f64) -> (usize, [f64; 4]) {
    let last = nodes.len() - 2;
    let i = nodes
        .partition_point(|&n| n <= x)
        .saturating_sub(1)
        .min(last);
    let h = nodes[i + 1] - nodes[i];
    let t = (x - nodes[i]) / h;
    let (t2, t3) = (t * t, t * t * t);
    (
        i,
        [
            2.0 * t3 - 3.0 * t2 + 1.0,
            (t3 - 2.0 * t2 + t) * h,
            -2.0 * t3 + 3.0 * t2,
            (t3 - t2) * h,
        ],
    )
}

impl<'a> Combustor<'a> {
    /// x is measured from the combustor entrance (station 3) in this module.
    pub fn new(p: &'a ScramjetParams, fuel: Fuel, tt3: f64) -> Self {
        Self::build(p, Cow::Owned(Grid::new(p)), fuel, tt3)
    }

    /// As [`Combustor::new`] on a grid built once for these parameters.
    pub fn with_grid(p: &'a ScramjetParams, grid: &'a Grid, fuel: Fuel, tt3: f64) -> Self {
        Self::build(p, Cow::Borrowed(grid), fuel, tt3)
    }

    fn build(p: &'a ScramjetParams, grid: Cow<'a, Grid>, fuel: Fuel, tt3: f64) -> Self {
        let mut c = Combustor {
            p,
            fuel,
            tt3,
            tt_nodes: Vec::with_capacity(grid.nodes.len()),
            grid,
            release_k: p.combustion_efficiency * p.fuel_lower_heating_value_j_kg / p.cp(),
        };
        c.integrate_total_temperature();
        c
    }

    /// The march stations (from the combustor entrance), m.
    pub fn stations(&self) -> &[f64] {
        &self.grid.nodes
    }

    pub fn length(&self) -> f64 {
        self.p.combustor_length_m
    }

    /// Duct height (= area per metre of span) and its slope.
    pub fn area(&self, x: f64) -> (f64, f64) {
        duct_area(self.p, x)
    }

    fn mixture(&self, x: f64) -> Mixture {
        self.mixture_of(&mixing(self.p, x))
    }

    /// The mixture from the stages' mixing efficiencies.
    fn mixture_of(&self, eta: &[(f64, f64); 2]) -> Mixture {
        let mut phi = 0.0;
        let mut dphi = 0.0;
        for (k, stage_phi) in [self.fuel.phi1, self.fuel.phi2].into_iter().enumerate() {
            phi += stage_phi * eta[k].0;
            dphi += stage_phi * eta[k].1;
        }
        let fst = self.p.stoichiometric_fuel_air_ratio;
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

    /// dTt/dx at x.
    fn tt_rate(&self, x: f64, tt: f64) -> f64 {
        let area = self.area(x).0;
        self.tt_law(&self.mixture(x), wall_coefficient(self.p, area))
            .rate(tt)
    }

    /// Energy per unit of air, d[(1+f) Tt] = T_fuel df + eta_c LHV dburn / cp - (1+f) wall
    /// loss, is linear in Tt: dTt/dx = a - b Tt with
    /// a = (T_fuel df + eta_c LHV dburn / cp) / (1+f) + St 4/D_h T_wall and
    /// b = St 4/D_h + df/(1+f). Its coefficients depend on x alone, so a Runge-Kutta stage
    /// costs a multiply-add once they are known.
    fn tt_law(&self, mix: &Mixture, wall: f64) -> TtLaw {
        let p = self.p;
        let per_mass = 1.0 / (1.0 + mix.f);
        let dln_mass = mix.df * per_mass;
        TtLaw {
            a: (p.fuel_temperature_k * mix.df + self.release_k * mix.dburn) * per_mass
                + wall * p.wall_temperature_k,
            b: wall + dln_mass,
            dln_mass,
        }
    }

    /// Wall heat loss as a total-temperature drop per metre, K/m.
    pub fn wall_loss_rate(&self, x: f64, tt: f64) -> f64 {
        wall_coefficient(self.p, self.area(x).0) * (tt - self.p.wall_temperature_k)
    }

    fn integrate_total_temperature(&mut self) {
        let mut tt = self.tt3;
        let n = self.grid.nodes.len();
        for i in 0..n {
            let x = self.grid.nodes[i];
            // One-sided slopes: the heat release's slope jumps at an injector, and each cell's
            // Hermite interpolant (and each Runge-Kutta step) must see its own side of it.
            let left = i.checked_sub(1).map_or(0.0, |j| x - self.grid.nodes[j]);
            let step = self.grid.downstream.get(i);
            let slope_right = match step {
                Some(s) => self.tt_law_at(&s.start).rate(tt),
                None => self.tt_rate(x, tt),
            };
            let slope_left = if self.grid.kink[i] {
                self.tt_rate(x - march::INSIDE * left, tt)
            } else {
                slope_right
            };
            self.tt_nodes.push(NodeTt {
                tt,
                slope_left,
                slope_right,
            });
            if let Some(s) = step {
                let h = self.grid.nodes[i + 1] - x;
                let (mid, end) = (self.tt_law_at(&s.mid), self.tt_law_at(&s.end));
                let k1 = slope_right;
                let k2 = mid.rate(tt + 0.5 * h * k1);
                let k3 = mid.rate(tt + 0.5 * h * k2);
                let k4 = end.rate(tt + h * k3);
                tt += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            }
        }
    }

    fn tt_law_at(&self, q: &GridPoint) -> TtLaw {
        self.tt_law(&self.mixture_of(&q.eta), q.wall)
    }

    /// Total temperature at x (cubic Hermite between the nodes of the Tt integration).
    pub fn total_temperature(&self, x: f64) -> f64 {
        let (i, w) = hermite_weights(&self.grid.nodes, x);
        self.hermite(i, &w)
    }

    fn hermite(&self, i: usize, w: &[f64; 4]) -> f64 {
        let (a, b) = (&self.tt_nodes[i], &self.tt_nodes[i + 1]);
        w[0] * a.tt + w[1] * a.slope_right + w[2] * b.tt + w[3] * b.slope_left
    }

    /// The sources of the quasi-1-D equations at x.
    pub fn sources(&self, x: f64) -> Sources {
        let (a, da) = self.area(x);
        let (i, w) = hermite_weights(&self.grid.nodes, x);
        self.sources_from(
            self.hermite(i, &w),
            &self.mixture(x),
            da / a,
            friction_at_area(self.p, a),
            wall_coefficient(self.p, a),
        )
    }

    /// The sources at a grid point: what fuel and Tt add to the geometry there.
    fn sources_at(&self, q: &GridPoint) -> Sources {
        self.sources_from(
            self.hermite(q.cell, &q.hermite),
            &self.mixture_of(&q.eta),
            q.dln_area,
            q.friction,
            q.wall,
        )
    }

    fn sources_from(
        &self,
        tt: f64,
        mix: &Mixture,
        dln_area: f64,
        friction: f64,
        wall: f64,
    ) -> Sources {
        let law = self.tt_law(mix, wall);
        Sources {
            dln_area,
            dln_tt: law.rate(tt) / tt,
            friction,
            dln_mass: law.dln_mass,
            injectant_velocity_ratio: self.p.fuel_axial_velocity_ratio,
        }
    }

    /// One Runge-Kutta step between neighbouring stations, on the grid's source points.
    fn grid_step(
        &self,
        step: &StepPoints,
        state: FlowState,
        h: f64,
        side: Side,
    ) -> Option<FlowState> {
        march::rk4_step_with(
            self.p.gamma,
            |stage| self.sources_at(step.at(stage)),
            state,
            h,
            side,
        )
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

/// Which way a march goes along the stations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Direction {
    Downstream,
    Upstream,
}
use Direction::{Downstream, Upstream};

impl Combustor<'_> {
    /// Marches from station `from` station by station to the exit (downstream) or the
    /// entrance (upstream), one Runge-Kutta step on the grid's source points between
    /// neighbours, calling `visit(x, state)` at each station (the first included). Stops at
    /// the first step that chokes, naming the station it started from.
    fn march_grid(
        &self,
        from: usize,
        start: FlowState,
        direction: Direction,
        side: Side,
        mut visit: impl FnMut(f64, &FlowState),
    ) -> Result<FlowState, Stop> {
        let nodes = &self.grid.nodes;
        let (mut j, mut state) = (from, start);
        visit(nodes[j], &state);
        loop {
            let (next, step) = match direction {
                Downstream if j + 1 < nodes.len() => (j + 1, &self.grid.downstream[j]),
                Upstream if j > 0 => (j - 1, &self.grid.upstream[j - 1]),
                _ => return Ok(state),
            };
            state = self
                .grid_step(step, state, nodes[next] - nodes[j], side)
                .ok_or(Stop::Choked { x: nodes[j] })?;
            j = next;
            visit(nodes[j], &state);
        }
    }

    /// As [`Combustor::march_grid`] from a point `x0` off the stations: one step from there to
    /// station `to` (none: `x0` is the last point), then on the grid.
    fn march_from(
        &self,
        x0: f64,
        start: FlowState,
        to: Option<usize>,
        direction: Direction,
        side: Side,
        mut visit: impl FnMut(f64, &FlowState),
    ) -> Result<FlowState, Stop> {
        visit(x0, &start);
        let Some(to) = to else {
            return Ok(start);
        };
        let src = |x: f64| self.sources(x);
        let h = self.grid.nodes[to] - x0;
        let state = march::rk4_step(self.p.gamma, &src, x0, start, h, side)
            .ok_or(Stop::Choked { x: x0 })?;
        self.march_grid(to, state, direction, side, visit)
    }

    /// Turns a march state into a flow point.
    fn point(&self, x: f64, s: &FlowState, side: Side, mdot_air: f64) -> FlowPoint {
        let g = self.p.gamma;
        let u = s.mach_squared(side).max(0.0);
        let (a, _) = self.area(x);
        let tt = self.total_temperature(x);
        FlowPoint {
            x,
            mach: u.sqrt(),
            p_pa: self.pressure(x, s, side),
            t_k: tt / (1.0 + 0.5 * (g - 1.0) * u),
            tt_k: tt,
            mdot_kg_s: mdot_air * (1.0 + self.fuel_air_ratio(x)),
            area_m2: a,
        }
    }

    /// Static pressure of a march state: p = I / (A (1 + g M^2)).
    fn pressure(&self, x: f64, s: &FlowState, side: Side) -> f64 {
        let u = s.mach_squared(side).max(0.0);
        s.ln_impulse.exp() / (self.area(x).0 * (1.0 + self.p.gamma * u))
    }

    fn impulse(&self, x: f64, mach: f64, p_pa: f64) -> f64 {
        p_pa * self.area(x).0 * (1.0 + self.p.gamma * mach * mach)
    }

    /// Supersonic march from the entrance state.
    pub fn scram(&self, mdot_air: f64, m3: f64, p3: f64, keep_points: bool) -> ScramOutcome {
        let start = FlowState::from_mach_squared(m3 * m3, self.impulse(0.0, m3, p3));
        let mut nodes = Vec::with_capacity(self.grid.nodes.len());
        let end = self.march_grid(0, start, Downstream, Side::Supersonic, |x, s| {
            nodes.push(Node { x, state: *s })
        });
        let end = match end {
            Ok(end) => end,
            Err(Stop::Choked { x }) => {
                return ScramOutcome::Choked(SupersonicEntry {
                    nodes,
                    choked_at: x,
                });
            }
        };
        let sup = Side::Supersonic;
        // Only the pressures are needed when no profile is asked for.
        let peak = nodes
            .iter()
            .fold(p3, |m, n| m.max(self.pressure(n.x, &n.state, sup)));
        let points: Vec<FlowPoint> = if keep_points {
            nodes
                .iter()
                .map(|n| self.point(n.x, &n.state, sup, mdot_air))
                .collect()
        } else {
            Vec::new()
        };
        ScramOutcome::Passed(CombustorFlow {
            ram: false,
            entrance: self.point(nodes[0].x, &nodes[0].state, sup, mdot_air),
            exit: self.point(self.length(), &end, sup, mdot_air),
            throat_m: None,
            shock: None,
            peak_pressure_pa: peak,
            points,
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
        let nodes = &self.grid.nodes;
        let x_sub = xt - offset;
        // From the throat to the last station upstream of it, then station by station.
        let to = nodes.partition_point(|&x| x < x_sub).checked_sub(1);
        let mut upstream: Vec<Node> = Vec::with_capacity(nodes.len());
        let sub = self.march_from(x_sub, off(-1.0), to, Upstream, Side::Subsonic, |x, s| {
            upstream.push(Node { x, state: *s })
        });
        let shock = match sub {
            Ok(_) => None,
            Err(Stop::Choked { x }) => {
                let supersonic = self.with_sonic_point(entry);
                Some(self.combustor_shock(&supersonic, entry.choked_at, &upstream, x, xt)?)
            }
        };

        let mut downstream: Vec<Node> = Vec::new();
        let exit = if at_exit {
            self.point(xt, &off(1.0), Side::Supersonic, mdot_air)
        } else {
            let x_sup = xt + offset;
            let from = nodes.partition_point(|&x| x <= x_sup);
            let to = (from < nodes.len()).then_some(from);
            let end = self
                .march_from(x_sup, off(1.0), to, Downstream, Side::Supersonic, |x, s| {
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
        let mut points = Vec::with_capacity(nodes.len() + 4);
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
    /// f(x) = M_sub(x) - M_after_normal_shock(M_sup(x)) vanishes, interpolated linearly between
    /// stations.
    ///
    /// A root always exists on [`sonic_at`, x_c], x_c the supersonic sonic point (the last
    /// node of `supersonic`): at `sonic_at` the subsonic branch is sonic and any shock of a
    /// supersonic flow leaves M < 1, so f > 0; at the choke M_sup -> 1, the shock vanishes and
    /// f = M_sub(x_c) - 1 <= 0, because upstream of the thermal throat `xt` the subsonic branch
    /// is subsonic. The scan over the stations finds the first sign change. When the match lies
    /// in the last, partial stretch up to the choke (near-critical fuelling: the supersonic flow
    /// chokes just upstream of the throat and the shock is weak), the bracket is closed with
    /// that limit, the subsonic branch being continued to M = 1 at the throat, and the root is
    /// refined there; if f stays positive up to the choke, the shock stands at the choke, the
    /// weakest shock the supersonic flow admits (the limit of the scram-ram transition).
    fn combustor_shock(
        &self,
        supersonic: &[Node],
        choked_at: f64,
        upstream: &[Node],
        sonic_at: f64,
        xt: f64,
    ) -> Result<CombustorShock, Error> {
        let g = self.p.gamma;
        let after = |m_sup: f64| gas::normal_shock(g, m_sup.max(1.0)).map_or(1.0, |n| n.mach2);
        let shock_at = |x: f64, before: FlowState| -> Result<CombustorShock, Error> {
            let m_before = before.mach_squared(Side::Supersonic).max(1.0).sqrt();
            let area = self.area(x).0;
            let p_before = before.ln_impulse.exp() / (area * (1.0 + g * m_before * m_before));
            let ratio = gas::normal_shock(g, m_before)?.p2_p1;
            Ok(CombustorShock {
                x,
                mach_before: m_before,
                p_before_pa: p_before,
                p_after_pa: p_before * ratio,
            })
        };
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
                return shock_at(x, before);
            }
            previous = Some((sup.x, f, sup.state));
        }
        // No sign change on the stations: the match lies in the last, partial stretch from the
        // last station x0 (f > 0) to the choke x_c, where the shock has vanished (M_sup = 1,
        // M after = 1) and f = M_sub(x_c) - 1 <= 0. M_sub is continued linearly from the last
        // subsonic station to M = 1 at the throat (the L'Hopital solution is linear in x there).
        // The root is bracketed on [x0, x_c] and found by the Illinois method, M_sup(x) coming
        // from one RK4 step from x0, so the shocked state is the marched one.
        if let (Some((x0, f0, s0)), Some(sonic)) = (previous, supersonic.last()) {
            let x_c = sonic.x.min(xt);
            let m_sub = |x: f64| {
                subsonic_mach_at(upstream, x).or_else(|| {
                    let first = upstream.first()?;
                    let m0 = first.state.mach_squared(Side::Subsonic).max(0.0).sqrt();
                    (first.x <= x && x <= xt && first.x < xt)
                        .then(|| m0 + (x - first.x) / (xt - first.x) * (1.0 - m0))
                })
            };
            let src = |x: f64| self.sources(x);
            let state = |x: f64| march::rk4_step(g, &src, x0, s0, x - x0, Side::Supersonic);
            // f on [x0, x_c]; at the choke (or where the step no longer reaches) the limit.
            let f = |x: f64| -> Option<(f64, FlowState)> {
                let m_sub = m_sub(x)?;
                match (x < x_c).then(|| state(x)).flatten() {
                    Some(s) => {
                        let m_sup = s.mach_squared(Side::Supersonic).max(1.0).sqrt();
                        Some((m_sub - after(m_sup), s))
                    }
                    None => Some(((m_sub - 1.0).min(0.0), sonic.state)),
                }
            };
            if let Some((f_c, s_c)) = f(x_c).filter(|_| f0 > 0.0 && x_c > x0) {
                let (mut a, mut fa, mut b, mut fb, mut sb) = (x0, f0, x_c, f_c, s_c);
                let mut side = 0;
                for _ in 0..100 {
                    if fb == 0.0 || (b - a).abs() < 1e-12 * self.length() {
                        break;
                    }
                    let x = (a * fb - b * fa) / (fb - fa);
                    let Some((fx, sx)) = f(x) else { break };
                    if fx > 0.0 {
                        (a, fa) = (x, fx);
                        if side == 1 {
                            fb *= 0.5;
                        }
                        side = 1;
                    } else {
                        (b, fb, sb) = (x, fx, sx);
                        if side == -1 {
                            fa *= 0.5;
                        }
                        side = -1;
                    }
                }
                return shock_at(b, sb);
            }
            if x_c <= x0 {
                // The last station is the choke itself: the shock stands there.
                return shock_at(x0, s0);
            }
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
                .grid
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
            .grid
            .nodes
            .partition_point(|&x| x < choked_at)
            .saturating_sub(1);
        let xs = &self.grid.nodes[first..];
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

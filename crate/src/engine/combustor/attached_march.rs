//! The combustor's reacting march: the attached flow stepped along the combustor's grid (the
//! [`crate::engine::flow_ode`] step with its heat release and fuel addition), and march states
//! turned into flow points.

use super::field::Combustor;
use super::{FlowPoint, Node};
use crate::engine::flow_ode::{self, Side, Stage, Station};
use std::borrow::Cow;

/// How many times a step that crosses M = 1 is halved before it is taken as a choke.
const SPLITS: u32 = 4;

/// The flow reached M = 1 with the sources still pushing it across, inside the step that
/// starts at this node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Choke {
    pub from: Node,
    /// Where the step that choked was going.
    pub to_x: f64,
}

impl Combustor<'_> {
    /// Marches from node `from` station by station to the exit (downstream) or the entrance
    /// (upstream), one Runge-Kutta step between neighbours on the grid's stations, calling
    /// `visit` at each node (the first included), which says whether to go on. Stops at the
    /// first step that chokes (an error) or where `visit` says so.
    pub fn march_grid(
        &self,
        from: usize,
        start: Node,
        upstream: bool,
        side: Side,
        mut visit: impl FnMut(&Node) -> bool,
    ) -> Result<Node, Choke> {
        let nodes = self.nodes();
        let (mut j, mut node) = (from, start);
        if !visit(&node) {
            return Ok(node);
        }
        loop {
            let (next, step) = match upstream {
                false if j + 1 < nodes.len() => (j + 1, j),
                true if j > 0 => (j - 1, j - 1),
                _ => return Ok(node),
            };
            let h = nodes[next] - nodes[j];
            let mut t = node.t;
            let whole = flow_ode::rk4_step(
                self.thermo,
                |stage| self.step_station(step, stage, upstream),
                node.w,
                h,
                side,
                &mut t,
            );
            node = match whole {
                Some(w) => Node {
                    x: nodes[next],
                    w,
                    t,
                },
                None => self.split_step(&node, nodes[next], side, SPLITS)?,
            };
            j = next;
            if !visit(&node) {
                return Ok(node);
            }
        }
    }

    /// A step whose Runge-Kutta stages would cross M = 1 is not taken as a choke at once: near
    /// a throat the flow can pass close to sonic and away again within one step, and a stage
    /// that crosses says nothing about the solution. The step is halved (down to 1/2^SPLITS of
    /// it) until each part passes; a part at the finest split that still crosses chokes.
    pub fn split_step(&self, from: &Node, x1: f64, side: Side, depth: u32) -> Result<Node, Choke> {
        let choke = Choke {
            from: *from,
            to_x: x1,
        };
        if let Some(n) = self.step_to(from, x1, side) {
            return Ok(n);
        }
        if depth == 0 {
            return Err(choke);
        }
        let mid = 0.5 * (from.x + x1);
        let half = self.split_step(from, mid, side, depth - 1)?;
        self.split_step(&half, x1, side, depth - 1)
    }

    /// One step from a point off the grid (or on it) to x1, with the stations computed there.
    pub fn step_to(&self, from: &Node, x1: f64, side: Side) -> Option<Node> {
        let h = x1 - from.x;
        if h == 0.0 {
            return Some(*from);
        }
        let mut t = from.t;
        let w = flow_ode::rk4_step(
            self.thermo,
            |stage| self.station_at(flow_ode::stage_x(from.x, h, stage)),
            from.w,
            h,
            side,
            &mut t,
        )?;
        Some(Node { x: x1, w, t })
    }

    /// As [`Combustor::march_grid`] from a point `start` off the stations: one step to the
    /// nearest node in the direction of the march, then on the grid.
    pub fn march_from(
        &self,
        start: Node,
        upstream: bool,
        side: Side,
        mut visit: impl FnMut(&Node) -> bool,
    ) -> Result<Node, Choke> {
        let nodes = self.nodes();
        let to = if upstream {
            nodes.partition_point(|&x| x < start.x).checked_sub(1)
        } else {
            let i = nodes.partition_point(|&x| x <= start.x);
            (i < nodes.len()).then_some(i)
        };
        if !visit(&start) {
            return Ok(start);
        }
        let Some(to) = to else {
            return Ok(start);
        };
        let first = self.split_step(&start, nodes[to], side, SPLITS)?;
        self.march_grid(to, first, upstream, side, visit)
    }

    /// The exact static temperature of a march state (the march's own is a Newton iterate
    /// from the stage before; this is converged). NaN if Newton's method does not converge,
    /// so that the failure shows in what is computed from it (a residual that is not finite
    /// stops the root finders with an error) instead of passing the hint off as the answer,
    /// as it used to. It converges while H lies in the gas data's range, which the stations
    /// are checked for; on 5e4 evaluations through the regime switches and the envelope test
    /// it never failed.
    pub fn temperature(&self, station: &Station, u: f64, hint: f64) -> f64 {
        station.temperature(u, hint).unwrap_or(f64::NAN)
    }

    /// The flow at a march node on a side.
    pub fn point(&self, node: &Node, side: Side) -> FlowPoint {
        let station = self.station_near(node.x);
        self.point_of(&station, node.x, side.mach_squared(node.w), node.t)
    }

    /// The station at x: the grid's own at a node, computed otherwise.
    pub fn station_near(&self, x: f64) -> Cow<'_, Station> {
        let nodes = self.nodes();
        let i = self.grid.node_at_or_before(x);
        if nodes[i] == x {
            Cow::Borrowed(self.node_station(i))
        } else {
            Cow::Owned(self.station_at(x))
        }
    }

    /// The full-duct flow at x with u = M^2 (and a temperature hint).
    pub fn point_of(&self, station: &Station, x: f64, u: f64, hint: f64) -> FlowPoint {
        let t = self.temperature(station, u, hint);
        let gas = &station.gas;
        let v = (gas.gamma(t) * gas.r * t * u).sqrt();
        let area = self.area(x);
        let mdot = self.mdot(station);
        let p = mdot * gas.r * t / (area * v.max(1e-300));
        FlowPoint {
            x,
            mach: u.sqrt(),
            p_pa: p,
            t_k: t,
            tt_k: gas
                .temperature_from_enthalpy(station.h_total, t)
                .unwrap_or(f64::NAN),
            velocity_m_s: v,
            mdot_kg_s: mdot,
            area_m2: area,
            core_area_m2: area,
            gamma: gas.gamma(t),
        }
    }

    /// Static pressure and velocity at a march node (cheaper than a whole point).
    pub fn pressure_velocity(&self, station: &Station, x: f64, u: f64, t: f64) -> (f64, f64) {
        let gas = &station.gas;
        let v = (gas.gamma(t) * gas.r * t * u).sqrt();
        let p = self.mdot(station) * gas.r * t / (self.area(x) * v.max(1e-300));
        (p, v)
    }

    /// A stage station of step `i` (for callers that step on the grid themselves).
    pub fn stage(&self, i: usize, stage: Stage, upstream: bool) -> Station {
        *self.step_station(i, stage, upstream)
    }
}

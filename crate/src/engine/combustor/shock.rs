//! A normal shock inside the combustor: where a supersonic flow meets the subsonic flow that
//! a thermal throat downstream demands.
//!
//! Across a normal shock mass flow, total enthalpy and stream thrust I = p A + mdot V are
//! conserved: the shock stands where the supersonic flow's stream thrust equals the subsonic
//! flow's, D(x) = I_sup(x) - I_sub(x) = 0. For given mass flow and enthalpy, I has its
//! minimum at M = 1, so D > 0 where the subsonic branch is near sonic (upstream, where it
//! turned sonic) and D <= 0 at the supersonic flow's choke (there the supersonic flow is
//! sonic and the subsonic one is not): a root lies between. Near the scram-ram transition it
//! lies in the last, partial step before the choke, which is bracketed too.

use super::attached_march::Choke;
use super::field::Combustor;
use super::throat::{Branch, Throat};
use super::{CombustorShock, Node};
use crate::engine::flow_ode::{self, Side};
use crate::error::Error;
use crate::numerics::roots::{self, Tolerance};

/// The shock is located to 1e-12 of the combustor length.
const SHOCK_TOLERANCE: Tolerance = Tolerance::new(0.0, 1e-12, 100);

/// Relative difference of stream thrust within which two flows at a choke are both sonic.
/// Stream thrust is stationary in the Mach number at M = 1, so it tells them apart only at
/// second order: about 0.1 w, w = (M^2 - 1)^2. The sonic point the step bisection leaves has
/// w of 4e-6 to 2e-5 where this matters (measured: relative differences 4e-7 to 1.9e-6);
/// 1e-5 admits w up to about 1e-4 (M within 0.005 of 1).
const NOISE: f64 = 1e-5;

/// Where a shock between two flows stands, if it can.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShockOutcome {
    Placed(PlacedShock),
    /// The subsonic flow carries more stream thrust than the supersonic one wherever both
    /// exist: no shock connects them, and the throat the subsonic flow goes to governs the
    /// flow upstream of it too.
    DownstreamGoverns,
}

/// A shock and the march states either side of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedShock {
    pub shock: CombustorShock,
    pub before: Node,
    pub after: Node,
}

impl Combustor<'_> {
    /// Stream thrust of a march state.
    pub fn stream_thrust(&self, node: &Node, side: Side) -> f64 {
        self.point(node, side).stream_thrust()
    }

    /// Places the shock between the supersonic flow `sup` (nodes in increasing x, choked at
    /// `sup_choke` if it did) and the subsonic `sub` branch marched upstream from a throat.
    pub fn place_shock(
        &self,
        sup: &[Node],
        sup_choke: Option<&Choke>,
        sub: &Branch,
        throat: &Throat,
    ) -> Result<ShockOutcome, Error> {
        let sub_at = |x: f64| sub.nodes.iter().find(|n| n.x == x);
        let d = |a: &Node, b: &Node| {
            self.stream_thrust(a, Side::Supersonic) - self.stream_thrust(b, Side::Subsonic)
        };
        let mut previous: Option<(Node, Node, f64)> = self.sonic_end_of(sup, sub);
        let mut common = 0;
        let mut positive = previous.is_some_and(|(_, _, d0)| d0 > 0.0);
        for s in sup {
            let Some(b) = sub_at(s.x) else { continue };
            if previous.is_some_and(|(p, _, _)| p.x >= s.x) {
                continue;
            }
            let dx = d(s, b);
            common += 1;
            positive |= dx > 0.0;
            if let Some((s0, _, d0)) = previous {
                if d0 > 0.0 && dx <= 0.0 {
                    return self
                        .refine_shock(&s0, d0, sub, throat, dx, s.x)
                        .map(ShockOutcome::Placed);
                }
            }
            previous = Some((*s, *b, dx));
        }
        if common > 0 && !positive {
            return Ok(ShockOutcome::DownstreamGoverns);
        }
        // The last stretch: from the last common node to the supersonic flow's choke.
        if let (Some((s0, _, d0)), Some(choke)) = (previous, sup_choke) {
            if d0 > 0.0 {
                let (fraction, w) = flow_ode::sonic_point(
                    self.thermo,
                    |x| self.station_at(x),
                    choke.from.x,
                    choke.from.w,
                    choke.to_x - choke.from.x,
                    Side::Supersonic,
                    choke.from.t,
                )?;
                let xc = choke.from.x + fraction * (choke.to_x - choke.from.x);
                let sonic = Node {
                    x: xc,
                    w,
                    t: choke.from.t,
                };
                // The subsonic state at the choke.
                if let Some(b) = self.sub_state(sub, throat, xc) {
                    let dc = d(&sonic, &b);
                    if dc <= 0.0 {
                        return self
                            .refine_shock(&s0, d0, sub, throat, dc, xc)
                            .map(ShockOutcome::Placed);
                    }
                    // At its choke the supersonic flow is sonic, the least stream thrust its
                    // mass flow and enthalpy allow, so D <= 0 there exactly. D > 0 means both
                    // flows are sonic there to the marches' error: the attached flow is the
                    // decelerating flow through the throat (it chokes within the march's error
                    // of the throat), and the shock that stands at the choke has no strength.
                    // (Without this a band of about 2e-5 in phi1 at the onset of choking
                    // failed: Mach 6 / 24 km, alpha 2 deg, phi1 0.59198-0.59200.)
                    if dc <= NOISE * self.stream_thrust(&b, Side::Subsonic) {
                        return self.shock_at(&sonic, &b).map(ShockOutcome::Placed);
                    }
                } else if xc >= throat.x {
                    // The attached flow passes the throat still (just) supersonic and chokes
                    // beyond it: the same case, the shock of no strength at the throat.
                    if let Some(placed) = self.zero_shock(&sonic)? {
                        return Ok(ShockOutcome::Placed(placed));
                    }
                }
            }
        }
        Err(Error::NoConvergence {
            what: "normal shock in the combustor".into(),
            detail: "the supersonic flow's stream thrust does not meet the subsonic branch's \
                     before it chokes"
                .into(),
        })
    }

    /// Where the subsonic branch, marched upstream, turned sonic inside the supersonic flow's
    /// stretch: there its stream thrust is the least the mass flow and enthalpy allow, so D >=
    /// 0, the first end of the bracket. The supersonic state there, its sonic state and D.
    fn sonic_end_of(&self, sup: &[Node], sub: &Branch) -> Option<(Node, Node, f64)> {
        let choke = sub.choke?;
        let first = sup.first()?;
        if choke.from.x <= first.x {
            return None;
        }
        let h = choke.to_x - choke.from.x;
        let (fraction, w) = flow_ode::sonic_point(
            self.thermo,
            |x| self.station_at(x),
            choke.from.x,
            choke.from.w,
            h,
            Side::Subsonic,
            choke.from.t,
        )
        .ok()?; // (cannot fail: see sonic_point)
        let xs = choke.from.x + fraction * h;
        let sonic = Node {
            x: xs,
            w,
            t: choke.from.t,
        };
        let before = sup.iter().rev().find(|n| n.x <= xs)?;
        let s = self.step_to(before, xs, Side::Supersonic)?;
        let d =
            self.stream_thrust(&s, Side::Supersonic) - self.stream_thrust(&sonic, Side::Subsonic);
        Some((s, sonic, d))
    }

    /// The subsonic branch's state at x: a partial step from its nearest node downstream, or
    /// between its first node and the throat, the throat's local solution it started from.
    fn sub_state(&self, sub: &Branch, throat: &Throat, x: f64) -> Option<Node> {
        match sub.nodes.iter().rev().find(|n| n.x >= x) {
            Some(n) => self.step_to(n, x, Side::Subsonic),
            None if x <= throat.x => Some(Node {
                x,
                w: flow_ode::march_variable(1.0 + throat.accelerating * (x - throat.x)),
                t: throat.t,
            }),
            None => None,
        }
    }

    /// D(x) = 0 between the supersonic node `a` (D > 0) and x_b (D <= 0): the supersonic state
    /// by a partial step from a (split where a stage would cross M = 1; beyond the choke the
    /// supersonic flow does not exist and D takes its value at x_b), the subsonic one from the
    /// branch ([`Combustor::sub_state`]).
    fn refine_shock(
        &self,
        a: &Node,
        d_a: f64,
        sub: &Branch,
        throat: &Throat,
        d_b: f64,
        x_b: f64,
    ) -> Result<PlacedShock, Error> {
        let states = |x: f64| -> Option<(Node, Node)> {
            Some((
                self.split_step(a, x, Side::Supersonic, 6).ok()?,
                self.sub_state(sub, throat, x)?,
            ))
        };
        let d = |x: f64| {
            states(x).map_or(d_b, |(s, u)| {
                self.stream_thrust(&s, Side::Supersonic) - self.stream_thrust(&u, Side::Subsonic)
            })
        };
        // False position is fast on the smooth D; where the root is the supersonic flow's
        // choke itself D jumps there (to d_b) and the partial steps near it are ragged at the
        // level of the sonic point's resolution, and false position can stall above the
        // tolerance (seen once in 5e4 points: Mach 6, alpha 3 deg, phi1 0.57852, bracket
        // 5.7e-12 m wide after 100 iterations). Bisection on the sign of D then closes the
        // bracket whatever D's shape.
        let what = "normal shock in the combustor";
        let x = match roots::bracketed_root_with(d, (a.x, d_a), (x_b, d_b), SHOCK_TOLERANCE, what) {
            Ok(x) => x,
            Err(Error::NoConvergence { .. }) => {
                // The supersonic end, where the states on both sides exist.
                let (lo, _) = roots::bisect(|x| d(x) <= 0.0, a.x, x_b, SHOCK_TOLERANCE, what)?;
                lo
            }
            Err(e) => return Err(e),
        };
        let (before, after) = states(x).ok_or_else(|| Error::NoConvergence {
            what: "normal shock in the combustor".into(),
            detail: format!("no state at x = {x:.4} m"),
        })?;
        self.shock_at(&before, &after)
    }

    /// The shock of no strength at the supersonic flow's sonic point `sonic` beyond the
    /// throat: onto the sonic state there (`None` if the two differ by more than the marches'
    /// error).
    fn zero_shock(&self, sonic: &Node) -> Result<Option<PlacedShock>, Error> {
        let after = Node { w: 0.0, ..*sonic };
        let i = self.stream_thrust(&after, Side::Subsonic);
        let d = self.stream_thrust(sonic, Side::Supersonic) - i;
        if d.abs() > NOISE * i {
            return Ok(None);
        }
        self.shock_at(sonic, &after).map(Some)
    }

    fn shock_at(&self, before: &Node, after: &Node) -> Result<PlacedShock, Error> {
        let (a, b) = (
            self.point(before, Side::Supersonic),
            self.point(after, Side::Subsonic),
        );
        Ok(PlacedShock {
            shock: CombustorShock {
                x: before.x,
                mach_before: a.mach,
                mach_after: b.mach,
                p_before_pa: a.p_pa,
                p_after_pa: b.p_pa,
            },
            before: *before,
            after: *after,
        })
    }
}

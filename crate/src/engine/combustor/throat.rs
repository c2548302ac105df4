//! Thermal throats and the flows through them.
//!
//! At M = 1 the static temperature is fixed by the total enthalpy alone
//! (h(T*) + gamma R T* / 2 = H), so the numerator N(x, M = 1) of the flow equations is a
//! function of x: a throat is found along x first, where N falls through zero, and the flows
//! through it are integrated away from it. Two pass through a throat: one accelerating
//! (subsonic upstream, supersonic downstream) and one decelerating (supersonic upstream, sonic
//! at the throat). They leave the throat on the slopes L'Hopital's rule gives
//! ([`flow_ode::throat_slopes`]), a quarter of a cell off it.

use super::attached_march::Choke;
use super::field::Combustor;
use super::Node;
use crate::engine::flow_ode::{self, march_variable, Rates, Side, Station};
use crate::error::Error;
use crate::numerics::roots::{self, Tolerance};

/// Where the throat is located to: 1e-12 of the combustor length.
const THROAT_TOLERANCE: Tolerance = Tolerance::new(0.0, 1e-12, 100);

/// A thermal throat.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Throat {
    /// From the combustor entrance, m.
    pub x: f64,
    /// N(x, 1) is still positive at the exit: the flow is sonic there.
    pub at_exit: bool,
    /// du/dx of the accelerating and the decelerating solution (0 at an exit throat).
    pub accelerating: f64,
    pub decelerating: f64,
    /// The sonic static temperature, K.
    pub t: f64,
}

/// A flow marched away from a throat, nodes in the order marched.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    pub side: Side,
    pub nodes: Vec<Node>,
    /// Where it turned sonic, if it did before the end of its march.
    pub choke: Option<Choke>,
}

impl Combustor<'_> {
    /// The sonic rates at a station.
    fn sonic(&self, station: &Station, hint: f64) -> Option<Rates> {
        station.sonic(self.thermo, hint)
    }

    fn sonic_numerator_at(&self, x: f64, hint: f64) -> f64 {
        self.sonic(&self.station_at(x), hint)
            .map_or(f64::NAN, |r| r.n)
    }

    /// The first thermal throat downstream of `after`: where N(x, 1) falls through zero,
    /// located on the nodes and refined between them; at the exit if N is still positive
    /// there.
    pub fn thermal_throat(&self, after: f64) -> Result<Throat, Error> {
        let nodes = self.nodes();
        let first = self.grid.node_at_or_before(after);
        let mut hint = 1500.0;
        let mut previous: Option<(f64, f64)> = None;
        for (i, &x) in nodes.iter().enumerate().skip(first) {
            let rates = self
                .sonic(self.node_station(i), hint)
                .ok_or_else(|| no_throat(after))?;
            hint = rates.t;
            if let Some((x0, n0)) = previous {
                if n0 > 0.0 && rates.n <= 0.0 {
                    let xt = roots::bracketed_root_with(
                        |x| self.sonic_numerator_at(x, hint),
                        (x0, n0),
                        (x, rates.n),
                        THROAT_TOLERANCE,
                        "thermal throat",
                    )?;
                    return self.throat_at(xt, hint);
                }
            }
            previous = Some((x, rates.n));
        }
        match previous {
            Some((_, n)) if n > 0.0 => Ok(Throat {
                x: self.length(),
                at_exit: true,
                accelerating: 0.0,
                decelerating: 0.0,
                t: hint,
            }),
            _ => Err(no_throat(after)),
        }
    }

    /// The throat's slopes, by central differences of N in x and in u.
    fn throat_at(&self, xt: f64, hint: f64) -> Result<Throat, Error> {
        let station = self.station_at(xt);
        let rates = self.sonic(&station, hint).ok_or_else(|| no_throat(xt))?;
        let d = 1e-5 * self.length();
        let (a, b) = ((xt - d).max(0.0), (xt + d).min(self.length()));
        let dn_dx =
            (self.sonic_numerator_at(b, rates.t) - self.sonic_numerator_at(a, rates.t)) / (b - a);
        let du = 1e-5;
        let n_at = |u: f64| {
            station
                .rates(self.thermo, u, rates.t)
                .map_or(f64::NAN, |r| r.n)
        };
        let dn_du = (n_at(1.0 + du) - n_at(1.0 - du)) / (2.0 * du);
        let (accelerating, decelerating) = flow_ode::throat_slopes(&rates, dn_dx, dn_du)
            .ok_or_else(|| Error::NoConvergence {
                what: "thermal throat".into(),
                detail: format!("N(x, M=1) does not fall through x = {xt:.4} m"),
            })?;
        Ok(Throat {
            x: xt,
            at_exit: false,
            accelerating,
            decelerating,
            t: rates.t,
        })
    }

    /// How far off a throat its flows start: a quarter of a typical cell (none at the exit,
    /// where w = (u - 1)^2 is linear in x and the march is regular).
    fn offset(&self, throat: &Throat) -> f64 {
        if throat.at_exit {
            0.0
        } else {
            0.25 * self.length() / self.p.combustor_cells as f64
        }
    }

    /// The flow on `side` through the throat, marched upstream to the entrance (or to where it
    /// turns sonic).
    pub fn upstream_branch(&self, throat: &Throat, side: Side) -> Branch {
        self.upstream_branch_until(throat, side, |_| true)
    }

    /// As [`Combustor::upstream_branch`], stopping where `go_on` says (it sees each node).
    pub fn upstream_branch_until(
        &self,
        throat: &Throat,
        side: Side,
        mut go_on: impl FnMut(&Node) -> bool,
    ) -> Branch {
        let offset = self.offset(throat);
        let slope = match side {
            Side::Subsonic => throat.accelerating,
            Side::Supersonic => throat.decelerating,
        };
        let start = Node {
            x: throat.x - offset,
            w: march_variable(1.0 + slope * -offset),
            t: throat.t,
        };
        let mut nodes = Vec::with_capacity(self.nodes().len());
        let choke = self
            .march_from(start, true, side, |n| {
                nodes.push(*n);
                go_on(n)
            })
            .err();
        Branch { side, nodes, choke }
    }

    /// The accelerating flow from the throat to the exit, supersonic.
    pub fn downstream_branch(&self, throat: &Throat) -> Branch {
        let mut nodes = Vec::with_capacity(self.nodes().len());
        if throat.at_exit {
            nodes.push(Node {
                x: throat.x,
                w: 0.0,
                t: throat.t,
            });
            return Branch {
                side: Side::Supersonic,
                nodes,
                choke: None,
            };
        }
        let offset = self.offset(throat);
        let start = Node {
            x: throat.x + offset,
            w: march_variable(1.0 + throat.accelerating * offset),
            t: throat.t,
        };
        let choke = self
            .march_from(start, false, Side::Supersonic, |n| {
                nodes.push(*n);
                true
            })
            .err();
        Branch {
            side: Side::Supersonic,
            nodes,
            choke,
        }
    }

    /// The sonic state at the throat as a node (w = 0).
    pub fn throat_node(&self, throat: &Throat) -> Node {
        Node {
            x: throat.x,
            w: 0.0,
            t: throat.t,
        }
    }
}

fn no_throat(after: f64) -> Error {
    Error::NoConvergence {
        what: "thermal throat".into(),
        detail: format!("N(x, M=1) has no downward zero after x = {after:.3} m"),
    }
}

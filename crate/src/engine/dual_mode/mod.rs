//! Which flow the isolator and the combustor settle on: the back pressure p3, the shock train
//! that holds it, and the combustor flow that demands it.
//!
//! The balances across the isolator give a core state for every p3 ([`Isolator::delivered`]);
//! they do not fix p3. The combustor does, by what its flow must pass downstream:
//!
//! 1. **Attached.** If the attached flow leaving the isolator (no train, p3 the attached
//!    core's pressure) passes the combustor supersonic, that is the flow: the least back
//!    pressure that lets the flow pass (scram mode, no shock train, margin 1).
//! 2. **Separated core, then a thermal throat.** Otherwise the attached flow chokes, and a
//!    thermal throat downstream of the choke fixes what passes: sonic at the throat,
//!    approached either on the decelerating (supersonic) or on the accelerating (subsonic)
//!    flow through it, both marched upstream from it ([`Combustor::upstream_branch`]). The
//!    core leaving the isolator at p3 takes heat at p3 until it fills the duct; it reattaches
//!    onto one of these flows where its state is theirs. Along the path that runs up the
//!    supersonic branch from the entrance to the throat and back down the subsonic one, the
//!    pressure rises monotonically, and the residual of the reattachment
//!    ([`Combustor::reattachment_residual`]) is one signed function across the point where the
//!    two branches merge (the core filling the duct at M = 1 at the throat). Its first zero is
//!    the least p3 that lets the flow pass: scram mode if the core reattaches supersonic, ram
//!    mode if subsonic. The scram-ram transition is continuous by construction: margin,
//!    thrust, air flow and profile all follow the one root.
//! 3. **A shock in the combustor.** Where no core reattaches (the subsonic branch turns sonic
//!    upstream of the throat, as with stage-2-heavy fuelling), the attached flow runs
//!    supersonic until a normal shock puts it on the subsonic branch ([`Combustor::place_shock`]);
//!    the shock train that stands for it ends there.
//!
//! Downstream of each throat the flow accelerates supersonic; if the heat of a later stage
//! chokes it again, the next throat and a normal shock onto its subsonic branch follow.
//!
//! The engine unstarts when the train that holds p3 would be longer than the isolator, or when
//! p3 exceeds what the isolator can hold (the core would have to fill more than the duct:
//! beyond the normal shock). The started flow is computed either way, so that trim and the
//! restart rule can see it.
//!
//! Files: this one (the match and its flow pieces, the shock in the combustor, the flow after
//! the throats, the match's train and profile) and `reattach` (item 2: the search for where
//! the separated core reattaches, and the overpressured flow's continuation).

use crate::engine::combustor::attached_march::Choke;
use crate::engine::combustor::separated::SeparatedCore;
use crate::engine::combustor::shock::{PlacedShock, ShockOutcome};
use crate::engine::combustor::{Branch, Combustor, CombustorShock, FlowPoint, Node, Throat};
use crate::engine::flow_ode::{march_variable, Side};
use crate::engine::isolator::{CoreState, Delivered, Isolator, MarginParts, ShockTrain};
use crate::engine::params::ScramjetParams;
use crate::error::Error;
use reattach::{least_residual, overpressured, reattach, Search};

mod reattach;

/// At most this many thermal throats in a row (one per injection stage is the physical
/// case; the cap only bounds the work).
const MAX_THROATS: usize = 4;

/// One piece of the flow through the combustor, upstream to downstream.
#[derive(Debug, Clone, PartialEq)]
pub enum Piece {
    /// The separated core at constant pressure, from the entrance to `until`.
    Separated { core: SeparatedCore, until: f64 },
    /// Attached flow on one side of M = 1, nodes in increasing x.
    Attached { side: Side, nodes: Vec<Node> },
    /// A normal shock.
    Shock(PlacedShock),
}

/// How the flow leaves the isolator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Entry {
    /// Attached, no shock train.
    Attached,
    /// A separated core behind a shock train in the isolator, reattaching at `x` (combustor
    /// coordinates) supersonic or subsonic.
    Separated {
        reattachment_m: f64,
        supersonic: bool,
    },
    /// Attached, the shock system standing in the combustor (the first shock of `shocks`).
    CombustorShock,
    /// The combustor demands more than the isolator can give: even filling the duct at the
    /// isolator exit, the subsonic flow the throat needs carries more stream thrust than the
    /// isolator delivers at its pressure. The engine cannot be started; the flow kept is that
    /// subsonic flow from the isolator exit on, the started solution continued past the
    /// unstart boundary (continuous with the separated solutions there, where the core's
    /// reattachment reaches the isolator exit).
    Overpressured,
}

/// The isolator-combustor match for one evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Matched {
    pub entry: Entry,
    /// Back pressure at the isolator exit, Pa.
    pub p3_pa: f64,
    /// The isolator's train and core at p3 (for an attached entry, with no train).
    pub delivered: Delivered,
    pub throats: Vec<Throat>,
    pub shocks: Vec<CombustorShock>,
    pub pieces: Vec<Piece>,
    /// The last attached node (at the combustor exit), supersonic or sonic.
    pub exit: Node,
}

impl Matched {
    /// Subsonic flow anywhere in the combustor: ram mode.
    pub fn ram(&self) -> bool {
        match self.entry {
            Entry::Attached => !self.shocks.is_empty(),
            Entry::Separated { supersonic, .. } => !supersonic || !self.shocks.is_empty(),
            Entry::CombustorShock | Entry::Overpressured => true,
        }
    }
}

/// Solves the match (see the module doc).
pub fn solve(isolator: &Isolator, combustor: &Combustor) -> Result<Matched, Error> {
    let exit3 = isolator.exit_attached();
    let start = Node {
        x: 0.0,
        w: march_variable(exit3.mach * exit3.mach),
        t: exit3.t_k,
    };
    let mut attached = Vec::with_capacity(combustor.nodes().len());
    let choke = match combustor.march_grid(0, start, false, Side::Supersonic, |n| {
        attached.push(*n);
        true
    }) {
        Ok(exit) => {
            return Ok(Matched {
                entry: Entry::Attached,
                p3_pa: exit3.p_pa,
                delivered: isolator.delivered(exit3.p_pa)?,
                throats: Vec::new(),
                shocks: Vec::new(),
                pieces: vec![Piece::Attached {
                    side: Side::Supersonic,
                    nodes: attached,
                }],
                exit,
            });
        }
        Err(choke) => choke,
    };
    // The throat that governs the entry: the first downstream of the choke, unless the heat
    // of a later stage demands more of the flow than can pass it (then that later throat).
    let mut throat = combustor.thermal_throat(choke.from.x)?;
    for _ in 0..MAX_THROATS {
        let (entry, p3, delivered, mut pieces, mut shocks) =
            entry(isolator, combustor, &attached, &choke, &throat)?;
        let mut throats = vec![throat];
        match downstream(combustor, &mut throats, &mut pieces, &mut shocks)? {
            Downstream::Exit(exit) => {
                return Ok(Matched {
                    entry,
                    p3_pa: p3,
                    delivered,
                    throats,
                    shocks,
                    pieces,
                    exit,
                })
            }
            Downstream::Governs(later) => throat = later,
        }
    }
    Err(Error::NoConvergence {
        what: "combustor flow".into(),
        detail: format!("more than {MAX_THROATS} thermal throats"),
    })
}

/// How the flow enters the combustor up to the governing throat.
type EntryFlow = (Entry, f64, Delivered, Vec<Piece>, Vec<CombustorShock>);

/// The match of the isolator with the flow through `throat` (items 2 and 3 of the module doc).
fn entry(
    isolator: &Isolator,
    combustor: &Combustor,
    attached: &[Node],
    choke: &Choke,
    throat: &Throat,
) -> Result<EntryFlow, Error> {
    let exit3 = isolator.exit_attached();
    let mut pieces = Vec::new();
    let mut shocks = Vec::new();
    let (entry, p3, delivered) = match reattach(isolator, combustor, throat)? {
        Search::Found(r) => {
            pieces.push(Piece::Separated {
                core: r.core,
                until: r.node.x,
            });
            let mut nodes = vec![r.node];
            nodes.extend(r.branch.nodes.iter().rev().filter(|n| n.x > r.node.x));
            if !throat.at_exit {
                nodes.push(combustor.throat_node(throat));
            }
            pieces.push(Piece::Attached {
                side: r.branch.side,
                nodes,
            });
            let supersonic = r.branch.side == Side::Supersonic;
            (
                Entry::Separated {
                    reattachment_m: r.node.x,
                    supersonic,
                },
                r.core.p3_pa,
                r.delivered,
            )
        }
        Search::Separatrix { sup } if separatrix_is_attached(isolator, combustor, &sup) => {
            let mut nodes: Vec<Node> = sup.nodes.iter().rev().copied().collect();
            if !throat.at_exit {
                nodes.push(combustor.throat_node(throat));
            }
            pieces.push(Piece::Attached {
                side: Side::Supersonic,
                nodes,
            });
            (Entry::Attached, exit3.p_pa, isolator.delivered(exit3.p_pa)?)
        }
        Search::NotFound { sub } if overpressured(isolator, combustor, &sub) => {
            let node = least_residual(isolator, combustor, &sub);
            let p3 = combustor.point(&node, Side::Subsonic).p_pa;
            let delivered = isolator.delivered(p3)?;
            if node.x > 0.0 {
                pieces.push(Piece::Separated {
                    core: SeparatedCore {
                        p3_pa: p3,
                        momentum3: delivered.momentum,
                    },
                    until: node.x,
                });
            }
            let mut nodes = vec![node];
            nodes.extend(sub.nodes.iter().rev().filter(|n| n.x > node.x));
            if !throat.at_exit {
                nodes.push(combustor.throat_node(throat));
            }
            pieces.push(Piece::Attached {
                side: Side::Subsonic,
                nodes,
            });
            (Entry::Overpressured, p3, delivered)
        }
        // Neither reattached nor overpressured, nor attached through the separatrix: the
        // shock stands in the combustor, on the subsonic branch through the throat.
        search => {
            let sub = match search {
                Search::NotFound { sub } => sub,
                _ => combustor.upstream_branch(throat, Side::Subsonic),
            };
            shock_entry(
                combustor,
                isolator,
                &mut pieces,
                &mut shocks,
                attached,
                choke,
                &sub,
                throat,
            )?
        }
    };
    Ok((entry, p3, delivered, pieces, shocks))
}

/// Within 1e-4 of its stream thrust, the decelerating flow through the throat is the attached
/// flow at the entrance (the difference is the two marches' error).
const SEPARATRIX_MATCH: f64 = 1e-4;

fn separatrix_is_attached(isolator: &Isolator, combustor: &Combustor, sup: &Branch) -> bool {
    let Some(entrance) = sup.nodes.last() else {
        return false;
    };
    let attached = isolator.exit_attached().stream_thrust_n_per_m;
    let branch = combustor.stream_thrust(entrance, Side::Supersonic);
    ((branch - attached) / attached).abs() <= SEPARATRIX_MATCH
}

/// The attached flow with a normal shock in the combustor onto the throat's subsonic flow.
#[allow(clippy::too_many_arguments)]
fn shock_entry(
    combustor: &Combustor,
    isolator: &Isolator,
    pieces: &mut Vec<Piece>,
    shocks: &mut Vec<CombustorShock>,
    attached: &[Node],
    choke: &Choke,
    sub: &Branch,
    throat: &Throat,
) -> Result<(Entry, f64, Delivered), Error> {
    let exit3 = isolator.exit_attached();
    let ShockOutcome::Placed(placed) = combustor.place_shock(attached, Some(choke), sub, throat)?
    else {
        return Err(Error::NoConvergence {
            what: "normal shock in the combustor".into(),
            detail: "the attached flow's stream thrust stays below the subsonic flow's the \
                     thermal throat demands"
                .into(),
        });
    };
    push_shock(combustor, pieces, shocks, attached, &placed, sub, throat);
    Ok((
        Entry::CombustorShock,
        exit3.p_pa,
        isolator.delivered(exit3.p_pa)?,
    ))
}

/// The pieces of a shock between a supersonic flow and the subsonic branch of a throat: the
/// supersonic flow up to the shock, the shock, the subsonic branch on to the throat.
fn push_shock(
    combustor: &Combustor,
    pieces: &mut Vec<Piece>,
    shocks: &mut Vec<CombustorShock>,
    supersonic: &[Node],
    placed: &PlacedShock,
    sub: &Branch,
    throat: &Throat,
) {
    let mut before: Vec<Node> = supersonic
        .iter()
        .filter(|n| n.x < placed.before.x)
        .copied()
        .collect();
    before.push(placed.before);
    pieces.push(Piece::Attached {
        side: Side::Supersonic,
        nodes: before,
    });
    pieces.push(Piece::Shock(*placed));
    shocks.push(placed.shock);
    let mut after = vec![placed.after];
    after.extend(sub.nodes.iter().rev().filter(|n| n.x > placed.after.x));
    // (A shock of no strength at the throat itself ends on the throat's state.)
    if !throat.at_exit && placed.after.x < throat.x {
        after.push(combustor.throat_node(throat));
    }
    pieces.push(Piece::Attached {
        side: Side::Subsonic,
        nodes: after,
    });
}

/// How the flow after a throat ends.
enum Downstream {
    /// At the combustor exit (this node).
    Exit(Node),
    /// A later throat demands a subsonic flow with more stream thrust than the supersonic flow
    /// leaving the earlier one has: that throat governs the flow upstream of it as well.
    Governs(Throat),
}

/// From the last throat to the exit: supersonic, through further throats and shocks where
/// later heat release chokes the flow again.
fn downstream(
    combustor: &Combustor,
    throats: &mut Vec<Throat>,
    pieces: &mut Vec<Piece>,
    shocks: &mut Vec<CombustorShock>,
) -> Result<Downstream, Error> {
    loop {
        let throat = *throats.last().expect("at least one throat");
        if throat.at_exit {
            // The piece before ends at the throat: the flow leaves the combustor sonic.
            return Ok(Downstream::Exit(combustor.throat_node(&throat)));
        }
        let branch = combustor.downstream_branch(&throat);
        let Some(choke) = branch.choke else {
            let exit = *branch.nodes.last().expect("the branch has its start");
            pieces.push(Piece::Attached {
                side: Side::Supersonic,
                nodes: branch.nodes,
            });
            return Ok(Downstream::Exit(exit));
        };
        if throats.len() >= MAX_THROATS {
            return Err(Error::NoConvergence {
                what: "combustor flow".into(),
                detail: format!("more than {MAX_THROATS} thermal throats"),
            });
        }
        let next = combustor.thermal_throat(choke.from.x)?;
        let sub = combustor.upstream_branch(&next, Side::Subsonic);
        match combustor.place_shock(&branch.nodes, Some(&choke), &sub, &next)? {
            ShockOutcome::Placed(placed) => {
                push_shock(
                    combustor,
                    pieces,
                    shocks,
                    &branch.nodes,
                    &placed,
                    &sub,
                    &next,
                );
                throats.push(next);
            }
            ShockOutcome::DownstreamGoverns => return Ok(Downstream::Governs(next)),
        }
    }
}

impl Matched {
    /// The shock train this match stands for, with its margin (see [`MarginParts`]).
    ///
    /// With the shock in the combustor, the train ends at that shock and holds its pressure
    /// ratio: the length part counts the part of the isolator it occupies, and the pressure
    /// part reads the train's wall pressure where it crosses the isolator exit against the
    /// normal shock of the attached flow there (1 while the train stands wholly in the
    /// combustor, 0 when the shock reaches the isolator exit, where it meets the separated
    /// solutions' limit).
    pub fn shock_train(&self, isolator: &Isolator, p: &ScramjetParams, p2: f64) -> ShockTrain {
        let length = p.isolator_length_m;
        let d = &self.delivered;
        let limit_of = |edge: &CoreState| isolator.normal_shock(edge).map_or(f64::NAN, |s| s.p_pa);
        match (self.entry, self.shocks.first()) {
            (Entry::CombustorShock, Some(s)) => {
                let edge = isolator.exit_attached();
                let ratio = s.p_after_pa / s.p_before_pa;
                let scale = isolator.scale(&edge);
                let train = scale.length(ratio);
                let end = length + s.x;
                let start = end - train;
                let occupied = (length - start).max(0.0);
                let p_limit = limit_of(&edge);
                let p_exit = edge.p_pa * scale.pressure_ratio_at(occupied).min(ratio);
                let parts = MarginParts {
                    length: 1.0 - occupied / length,
                    pressure: MarginParts::pressure_part(p_exit, edge.p_pa, p_limit),
                };
                ShockTrain::new(
                    ratio,
                    p_limit / p2,
                    train,
                    start.max(0.0),
                    end,
                    parts,
                    Some(edge.mach),
                    Some(1.0),
                )
            }
            _ => {
                let edge = &d.leading_edge;
                let p_limit = limit_of(edge);
                let parts = MarginParts {
                    length: d.margin(length),
                    pressure: MarginParts::pressure_part(d.p3_pa, edge.p_pa, p_limit),
                };
                ShockTrain::new(
                    d.p3_pa / p2,
                    p_limit / p2,
                    d.train_length_m,
                    d.train_start_m,
                    length,
                    parts,
                    d.core.map(|c| c.mach),
                    d.core.map(|c| c.area_fraction),
                )
            }
        }
    }

    /// The combustor flow as points, upstream to downstream (the separated core on the nodes
    /// up to its reattachment, then the attached pieces; both states at a shock).
    pub fn points(&self, combustor: &Combustor) -> Vec<FlowPoint> {
        let mut out = Vec::with_capacity(combustor.nodes().len() + 8);
        let mut hint = 1000.0;
        for piece in &self.pieces {
            match piece {
                Piece::Separated { core, until } => {
                    for &x in combustor.nodes().iter().take_while(|&&x| x < *until) {
                        if let Some(q) = combustor.core_point(core, x, hint) {
                            hint = q.t_k;
                            out.push(q);
                        }
                    }
                }
                Piece::Attached { side, nodes } => {
                    for n in nodes {
                        // The sonic point of a throat is on both sides.
                        let side = if n.w == 0.0 { Side::Supersonic } else { *side };
                        out.push(combustor.point(n, side));
                    }
                }
                Piece::Shock(_) => {}
            }
        }
        out
    }

    /// The entrance point (the core leaving the isolator) and the highest static pressure
    /// along the combustor, without the whole profile.
    pub fn entrance_and_peak(&self, combustor: &Combustor) -> (FlowPoint, f64) {
        let mut entrance = None;
        let mut peak = self.p3_pa;
        for piece in &self.pieces {
            match piece {
                Piece::Separated { core, .. } => {
                    entrance = entrance.or_else(|| combustor.core_point(core, 0.0, 1000.0));
                }
                Piece::Attached { side, nodes } => {
                    for n in nodes {
                        let side = if n.w == 0.0 { Side::Supersonic } else { *side };
                        let station = combustor.station_near(n.x);
                        let u = side.mach_squared(n.w);
                        // At the march's own temperature of the node (its last stage's,
                        // within about 1e-5 of the node's): the peak is a figure for the
                        // report, the profile has the exact points.
                        peak = peak.max(combustor.pressure_velocity(&station, n.x, u, n.t).0);
                        if entrance.is_none() {
                            entrance = Some(combustor.point(n, side));
                        }
                    }
                }
                Piece::Shock(_) => {}
            }
        }
        let entrance = entrance.expect("a match has a first piece");
        (entrance, peak.max(entrance.p_pa))
    }
}

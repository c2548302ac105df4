//! Item 2 of the match: where the separated core behind the isolator's shock train
//! reattaches onto the flow through a thermal throat (the first zero of the reattachment
//! residual along the path up the supersonic branch and down the subsonic one), and, where
//! none does, the subsonic branch for the shock in the combustor or the overpressured flow.

use crate::engine::combustor::separated::SeparatedCore;
use crate::engine::combustor::{Branch, Combustor, Node, Throat};
use crate::engine::flow_ode::{march_variable, Side};
use crate::engine::isolator::{Delivered, Isolator};
use crate::error::Error;
use crate::numerics::roots::{self, Tolerance};

/// The reattachment is located to 1e-12 of the combustor length.
const REATTACHMENT_TOLERANCE: Tolerance = Tolerance::new(0.0, 1e-12, 100);

/// Where the separated core reattaches.
pub(super) struct Reattachment {
    pub(super) node: Node,
    /// The branch it reattaches onto, marched from the throat to (at least) there.
    pub(super) branch: Branch,
    pub(super) core: SeparatedCore,
    pub(super) delivered: Delivered,
}

/// The outcome of the search for a reattachment.
pub(super) enum Search {
    Found(Reattachment),
    /// None: the subsonic branch through the throat, marched to the entrance (or to where it
    /// turns sonic), for the shock in the combustor or the overpressured flow.
    NotFound {
        sub: Branch,
    },
    /// No core reattaches because the attached flow itself passes the throat: it chokes in the
    /// march only within the march's error of the decelerating flow through the throat (which
    /// reaches the entrance no faster than it). The flow is that branch.
    Separatrix {
        sup: Branch,
    },
}

/// One point of the path up the supersonic branch and down the subsonic one.
#[derive(Clone, Copy)]
struct PathPoint {
    node: Node,
    side: Side,
    /// The throat itself, where both branches meet.
    at_throat: bool,
    residual: f64,
}

/// The first zero of the reattachment residual along the path (module doc, item 2). Along the
/// path the pressure rises and the residual falls: positive at the supersonic branch's upstream
/// end, negative at the subsonic one's where a core can reattach. Its sign at the throat says
/// on which branch the zero lies; that branch is marched from the throat, with the residual
/// at each node, until the residual changes sign, and only as far as that (the other branch is
/// not needed, unless no core reattaches).
pub(super) fn reattach(
    isolator: &Isolator,
    combustor: &Combustor,
    throat: &Throat,
) -> Result<Search, Error> {
    let momentum = |p: f64| isolator.delivered(p).ok().map(|d| d.momentum);
    let sonic = combustor.throat_node(throat);
    let at_throat = combustor
        .reattachment_residual(&sonic, Side::Supersonic, momentum)
        .map(|(r, _)| PathPoint {
            node: sonic,
            side: Side::Supersonic,
            at_throat: true,
            residual: r,
        });
    if let Some(t) = at_throat.filter(|t| t.residual <= 0.0) {
        let sup = match search_branch(isolator, combustor, throat, Some(t), Side::Supersonic)? {
            Ok(found) => return Ok(Search::Found(found)),
            Err(sup) => sup,
        };
        // No zero up the supersonic branch, which reaches the entrance slower than the attached
        // flow (the residual is not positive there): the attached flow passes the throat on
        // that branch (module doc, item 1, at its limit).
        if sup.choke.is_none() && sup.nodes.last().is_some_and(|n| n.x == 0.0) {
            return Ok(Search::Separatrix { sup });
        }
        return Ok(Search::NotFound {
            sub: combustor.upstream_branch(throat, Side::Subsonic),
        });
    }
    Ok(
        match search_branch(isolator, combustor, throat, at_throat, Side::Subsonic)? {
            Ok(found) => Search::Found(found),
            Err(sub) => Search::NotFound { sub },
        },
    )
}

/// Marches the branch on `side` from the throat while the residual keeps the sign it has at
/// `start` (when known), and refines the zero where it changes.
fn search_branch(
    isolator: &Isolator,
    combustor: &Combustor,
    throat: &Throat,
    start: Option<PathPoint>,
    side: Side,
) -> Result<Result<Reattachment, Branch>, Error> {
    let mut found = None;
    let mut error = None;
    let mut previous = start.map(|start| PathPoint { side, ..start });
    let branch = combustor.upstream_branch_until(throat, side, |node| {
        step_search(
            isolator,
            combustor,
            throat,
            &mut previous,
            node,
            side,
            &mut found,
            &mut error,
        )
    });
    if let Some(e) = error {
        return Err(e);
    }
    Ok(match found {
        Some((node, core, delivered)) => Ok(Reattachment {
            node,
            branch,
            core,
            delivered,
        }),
        None => Err(branch),
    })
}

/// One node of a branch search: its residual, and the refined zero if the sign changed since
/// the previous point. Returns whether to march on.
#[allow(clippy::too_many_arguments)]
fn step_search(
    isolator: &Isolator,
    combustor: &Combustor,
    throat: &Throat,
    previous: &mut Option<PathPoint>,
    node: &Node,
    side: Side,
    found: &mut Option<(Node, SeparatedCore, Delivered)>,
    error: &mut Option<Error>,
) -> bool {
    let momentum = |p: f64| isolator.delivered(p).ok().map(|d| d.momentum);
    let Some((r, _)) = combustor.reattachment_residual(node, side, momentum) else {
        *previous = None;
        return true;
    };
    let here = PathPoint {
        node: *node,
        side,
        at_throat: false,
        residual: r,
    };
    if let Some(before) = *previous {
        if (before.residual > 0.0) != (r > 0.0) {
            match refine(isolator, combustor, throat, &before, &here) {
                Ok(Some(f)) => {
                    *found = Some(f);
                    return false;
                }
                Ok(None) => {}
                Err(e) => {
                    *error = Some(e);
                    return false;
                }
            }
        }
    }
    *previous = Some(here);
    true
}

/// The subsonic branch reaches the entrance, and there carries more stream thrust than the
/// isolator delivers at its pressure (the reattachment residual is positive at the end of the
/// path).
pub(super) fn overpressured(isolator: &Isolator, combustor: &Combustor, sub: &Branch) -> bool {
    let Some(first) = sub.nodes.last().filter(|n| n.x == 0.0) else {
        return false;
    };
    let momentum = |p: f64| isolator.delivered(p).ok().map(|d| d.momentum);
    combustor
        .reattachment_residual(first, Side::Subsonic, momentum)
        .is_some_and(|(r, _)| r > 0.0)
}

/// Golden-section steps for the least residual inside two cells (to 1e-6 of them: p3 is
/// stationary there).
const LEAST_RESIDUAL_STEPS: usize = 30;

/// Where on the subsonic branch (which carries more stream thrust than the isolator delivers
/// everywhere: no zero) the reattachment residual is least, the point nearest to a
/// reattachment: the overpressured flow continues the separated solutions from there. Where
/// the residual falls all the way to the entrance that is the isolator exit itself (the
/// separated solutions' reattachment reached it). Where it has a minimum inside the
/// combustor the separated solutions end there, as their zero and a second one merge, and
/// the continuation starts from that point; taking the entrance instead made p3 jump
/// (Mach 5, alpha 2.44 deg, phi1 0.5840 -> 0.5845: p3/p2 5.222 -> 5.140). The minimum is
/// located between nodes on the march's partial steps (continuous in x); at an injector,
/// where the residual has a corner (upstream of it the duct diverges without heat and the
/// subsonic pressure falls upstream), it is that node.
pub(super) fn least_residual(isolator: &Isolator, combustor: &Combustor, sub: &Branch) -> Node {
    let momentum = |p: f64| isolator.delivered(p).ok().map(|d| d.momentum);
    let r_of = |n: &Node| {
        combustor
            .reattachment_residual(n, Side::Subsonic, momentum)
            .map_or(f64::INFINITY, |(r, _)| r)
    };
    // The branch's nodes in the order marched (from the throat upstream).
    let nodes = &sub.nodes;
    let (k, _) = nodes.iter().enumerate().map(|(k, n)| (k, r_of(n))).fold(
        (0, f64::INFINITY),
        |best, (k, r)| if r < best.1 { (k, r) } else { best },
    );
    let last = nodes.len() - 1;
    if k == 0 || k == last {
        return nodes[k];
    }
    // Between the neighbours of node k: upstream of it from node k, downstream of it from
    // node k - 1 (the one nearer the throat), each a partial step of the march.
    let state = |x: f64| -> Option<Node> {
        let from = if x <= nodes[k].x {
            &nodes[k]
        } else {
            &nodes[k - 1]
        };
        combustor.step_to(from, x, Side::Subsonic)
    };
    let r = |x: f64| state(x).map_or(f64::INFINITY, |n| r_of(&n));
    let (mut lo, mut hi) = (nodes[k + 1].x, nodes[k - 1].x);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut rc, mut rd) = (r(c), r(d));
    for _ in 0..LEAST_RESIDUAL_STEPS {
        if rc < rd {
            hi = d;
            (d, rd) = (c, rc);
            c = hi - g * (hi - lo);
            rc = r(c);
        } else {
            lo = c;
            (c, rc) = (d, rd);
            d = lo + g * (hi - lo);
            rd = r(d);
        }
    }
    let x = 0.5 * (lo + hi);
    // The node itself when the minimum is its corner (the search closes on it).
    match state(x) {
        Some(n) if r_of(&n) <= r_of(&nodes[k]) => n,
        _ => nodes[k],
    }
}

/// The zero of the residual between two neighbouring points of the path: on one branch by
/// partial steps from the point nearer the throat (marched first); between the throat and a
/// branch's first point, a quarter cell away, on the throat's local solution
/// u - 1 = s (x - x_t), the one the branch itself started from.
fn refine(
    isolator: &Isolator,
    combustor: &Combustor,
    throat: &Throat,
    a: &PathPoint,
    b: &PathPoint,
) -> Result<Option<(Node, SeparatedCore, Delivered)>, Error> {
    let momentum = |p: f64| isolator.delivered(p).ok().map(|d| d.momentum);
    let side = b.side;
    let on_branch = !a.at_throat && !b.at_throat;
    let near = if a.node.x > b.node.x { a.node } else { b.node };
    let slope = match side {
        Side::Subsonic => throat.accelerating,
        Side::Supersonic => throat.decelerating,
    };
    // On a branch, the state at x is the march's own partial step from the node nearer the
    // throat (the sources taken at x's stages): a residual continuous in x that the march's
    // node values sample. (A cubic Hermite interpolant of w on the nodes' slopes was tried:
    // at an injector the slope of the heat release jumps and the node's slope is the
    // upstream one, so the interpolant bulged across zero between two nodes of one sign and
    // the root found jumped between cells; the unstart boundary moved by 0.09 deg of alpha
    // with the grid.)
    let state = |x: f64| -> Option<Node> {
        if on_branch {
            combustor.step_to(&near, x, side)
        } else {
            Some(Node {
                x,
                w: march_variable(1.0 + slope * (x - throat.x)),
                t: throat.t,
            })
        }
    };
    let r = |x: f64| {
        state(x)
            .and_then(|n| combustor.reattachment_residual(&n, side, momentum))
            .map_or(f64::NAN, |(r, _)| r)
    };
    // The bracket on that one function: the far node's residual again from the partial step
    // (the march took its sources at the node rather than a hair inside the step, a
    // difference far below the march's error; where it flips the sign the zero is that node).
    let (far, r_near) = if a.node.x > b.node.x {
        (b.node.x, a.residual)
    } else {
        (a.node.x, b.residual)
    };
    let r_far = if on_branch { r(far) } else { b.residual };
    let x = if on_branch && r_far.is_finite() && (r_far > 0.0) == (r_near > 0.0) {
        far
    } else {
        roots::bracketed_root_with(
            r,
            (near.x, r_near),
            (far, r_far),
            REATTACHMENT_TOLERANCE,
            "reattachment of the separated core",
        )?
    };
    let Some(node) = state(x) else {
        return Ok(None);
    };
    let Some((_, p3)) = combustor.reattachment_residual(&node, side, momentum) else {
        return Ok(None);
    };
    // A train only compresses: below the attached flow's own pressure there is no train and
    // no separated core. (Within the march's error of the attached flow's choking, where the
    // attached flow and the flow through the throat nearly coincide, the zero can fall just
    // below it; the shock in the combustor then takes over, continuously.)
    if p3 < isolator.exit_attached().p_pa {
        return Ok(None);
    }
    let delivered = isolator.delivered(p3)?;
    let core = SeparatedCore {
        p3_pa: p3,
        momentum3: delivered.momentum,
    };
    // Within the combustor the core must stay inside the duct up to where it reattaches; a
    // core already wider than the duct at the isolator exit is a back pressure the isolator
    // cannot hold (an unstart, which the train reports), not a reattachment elsewhere.
    let holds_entrance = delivered.core.is_some_and(|c| c.area_fraction <= 1.0);
    if holds_entrance && !core_fits(combustor, &core, node.x) {
        return Ok(None);
    }
    Ok(Some((node, core, delivered)))
}

/// Near the point where the scram and ram solutions merge the core reaches the duct's area
/// tangentially, just before the zero of the residual; the two are computed differently (the
/// core in closed form, the attached flow marched), so a core wider than the duct by less
/// than the march's error there (1e-4 relative) still fits.
const CORE_FIT_TOLERANCE: f64 = 1e-4;

/// The separated core stays within the duct inside the combustor up to its reattachment
/// (checked at the nodes): were it to fill the duct earlier, it would reattach there. At the
/// isolator exit itself a core wider than the duct is not a reattachment but a back pressure
/// the isolator cannot hold: an unstart, which [`Delivered::holds`] reports.
fn core_fits(combustor: &Combustor, core: &SeparatedCore, until: f64) -> bool {
    let mut hint = 1000.0;
    combustor
        .nodes()
        .iter()
        .skip(1)
        .take_while(|&&x| x < until)
        .all(|&x| match combustor.core_point(core, x, hint) {
            Some(q) => {
                hint = q.t_k;
                q.core_area_m2 <= q.area_m2 * (1.0 + CORE_FIT_TOLERANCE)
            }
            None => false,
        })
}

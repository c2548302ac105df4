//! Generalised quasi-one-dimensional flow (Shapiro, *The Dynamics and Thermodynamics of
//! Compressible Fluid Flow*, ch. 8), marched along x.
//!
//! With u = M^2 the influence-coefficient form is
//!
//!   du/dx = u psi N(x, u) / (1 - u),   psi = 1 + (g - 1) u / 2,
//!   N = -2 dlnA/dx + (1 + g u) dlnTt/dx + g u 4cf/D_h + 2 (1 + g u - y g u) dlnm/dx,
//!
//! with y the axial velocity of injected mass as a fraction of the stream's. The march does not
//! integrate u itself, whose slope is singular at M = 1, but w = (u - 1)^2 with a branch sign:
//!
//!   dw/dx = 2 (u - 1) du/dx = -2 u psi N(x, u),   u = 1 + branch sqrt(w),
//!
//! which is regular everywhere. Choking is w reaching 0 while N drives it below; a thermal throat
//! is w = 0 where N = 0. The second state is the logarithm of the impulse function
//! I = p A (1 + g M^2), whose momentum balance dI = p dA - tau_w P dx + y V dm gives
//!
//!   dlnI/dx = (dlnA/dx - g u 4cf/(2 D_h) + y g u dlnm/dx) / (1 + g u),
//!
//! also regular. Pressure then follows from I, so mass conservation along the profile is an
//! independent check of the march, not an identity.

/// The distributed sources at one station, per metre of duct length.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sources {
    pub dln_area: f64,
    pub dln_tt: f64,
    /// 4 cf / D_h.
    pub friction: f64,
    pub dln_mass: f64,
    /// Axial velocity of the injected mass as a fraction of the stream velocity.
    pub injectant_velocity_ratio: f64,
}

impl Sources {
    /// The numerator N of the influence-coefficient equation at u = M^2.
    pub fn numerator(&self, g: f64, u: f64) -> f64 {
        let gu = g * u;
        -2.0 * self.dln_area
            + (1.0 + gu) * self.dln_tt
            + gu * self.friction
            + 2.0 * (1.0 + gu - self.injectant_velocity_ratio * gu) * self.dln_mass
    }

    /// dN/du, used for the slope through a thermal throat.
    pub fn numerator_du(&self, g: f64) -> f64 {
        g * self.dln_tt
            + g * self.friction
            + 2.0 * g * (1.0 - self.injectant_velocity_ratio) * self.dln_mass
    }

    pub fn dln_impulse(&self, g: f64, u: f64) -> f64 {
        let gu = g * u;
        (self.dln_area - 0.5 * gu * self.friction
            + self.injectant_velocity_ratio * gu * self.dln_mass)
            / (1.0 + gu)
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
}

/// March state: w = (M^2 - 1)^2 and ln I.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowState {
    pub w: f64,
    pub ln_impulse: f64,
}

impl FlowState {
    pub fn from_mach_squared(u: f64, impulse: f64) -> Self {
        FlowState {
            w: (u - 1.0) * (u - 1.0),
            ln_impulse: impulse.ln(),
        }
    }

    pub fn mach_squared(&self, side: Side) -> f64 {
        1.0 + side.sign() * self.w.max(0.0).sqrt()
    }
}

/// Why a march stopped before its end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// The flow reached M = 1 with the sources still pushing it across: choked at this x.
    Choked { x: f64 },
}

fn rates(g: f64, src: &Sources, state: &FlowState, side: Side) -> (f64, f64) {
    let u = state.mach_squared(side).max(0.0);
    let psi = 1.0 + 0.5 * (g - 1.0) * u;
    (-2.0 * u * psi * src.numerator(g, u), src.dln_impulse(g, u))
}

/// Fraction of a step by which the end stages of a Runge-Kutta step stay inside it.
pub const INSIDE: f64 = 1e-9;

/// One classical Runge-Kutta step of length h (negative h marches upstream). Returns `None`
/// when w would leave [0, inf): the flow chokes inside the step.
pub fn rk4_step(
    g: f64,
    sources: &impl Fn(f64) -> Sources,
    x: f64,
    state: FlowState,
    h: f64,
    side: Side,
) -> Option<FlowState> {
    rk4_step_with(g, |stage| sources(stage_x(x, h, stage)), state, h, side)
}

/// Where a Runge-Kutta step from x of length h takes its sources.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// A hair inside the step's start (the first stage).
    Start,
    /// The midpoint (the second and third stages: one source evaluation serves both).
    Mid,
    /// A hair inside the step's end (the fourth stage).
    End,
}

/// The x of a stage. The end stages are taken a hair inside the step, so that a source whose
/// slope jumps at a station (an injector) is seen from the side the step lies on.
pub fn stage_x(x: f64, h: f64, stage: Stage) -> f64 {
    match stage {
        Stage::Start => x + INSIDE * h,
        Stage::Mid => x + 0.5 * h,
        Stage::End => x + (1.0 - INSIDE) * h,
    }
}

/// [`rk4_step`] with the sources given by stage, for callers that have them precomputed.
/// `sources` is called at most once per stage, in the order Start, Mid, End, and not at all
/// for the stages after the flow chokes.
pub fn rk4_step_with(
    g: f64,
    mut sources: impl FnMut(Stage) -> Sources,
    state: FlowState,
    h: f64,
    side: Side,
) -> Option<FlowState> {
    let trial = |s: FlowState, k: (f64, f64), c: f64| {
        let t = FlowState {
            w: s.w + c * h * k.0,
            ln_impulse: s.ln_impulse + c * h * k.1,
        };
        (t.w >= 0.0).then_some(t)
    };
    let k1 = rates(g, &sources(Stage::Start), &state, side);
    let s2 = trial(state, k1, 0.5)?;
    let mid = sources(Stage::Mid);
    let k2 = rates(g, &mid, &s2, side);
    let k3 = rates(g, &mid, &trial(state, k2, 0.5)?, side);
    let s4 = trial(state, k3, 1.0)?;
    let k4 = rates(g, &sources(Stage::End), &s4, side);
    let next = FlowState {
        w: state.w + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
        ln_impulse: state.ln_impulse + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
    };
    (next.w >= 0.0).then_some(next)
}

/// Marches through the stations `xs` in order (increasing downstream, decreasing upstream),
/// one Runge-Kutta step between neighbours, calling `visit(x, state)` at each (the first
/// included). Source kinks (injectors, end of mixing) should be stations. Stops at the first
/// step that chokes.
pub fn march_through(
    g: f64,
    sources: &impl Fn(f64) -> Sources,
    xs: impl IntoIterator<Item = f64>,
    start: FlowState,
    side: Side,
    mut visit: impl FnMut(f64, &FlowState),
) -> Result<FlowState, Stop> {
    let mut xs = xs.into_iter();
    let Some(mut x) = xs.next() else {
        return Ok(start);
    };
    let mut state = start;
    visit(x, &state);
    for next in xs {
        state = rk4_step(g, sources, x, state, next - x, side).ok_or(Stop::Choked { x })?;
        x = next;
        visit(x, &state);
    }
    Ok(state)
}

/// The last state before M = 1 inside a step that chokes, found by bisecting the step
/// length: returns (x, state) within 2^-40 of the step of the sonic point.
pub fn sonic_point(
    g: f64,
    sources: &impl Fn(f64) -> Sources,
    x: f64,
    state: FlowState,
    h: f64,
    side: Side,
) -> (f64, FlowState) {
    let (mut lo, mut hi) = (0.0, h);
    let mut best = state;
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        match rk4_step(g, sources, x, state, mid, side) {
            Some(s) => {
                lo = mid;
                best = s;
            }
            None => hi = mid,
        }
    }
    (x + lo, best)
}

/// Equally spaced stations from x0 to x1 (cells + 1 of them).
pub fn uniform(x0: f64, x1: f64, cells: usize) -> impl Iterator<Item = f64> {
    let n = cells.max(1);
    (0..=n).map(move |i| x0 + (x1 - x0) * i as f64 / n as f64)
}

/// Slope dM^2/dx through a smooth thermal throat at x_t (N(x_t, 1) = 0, N decreasing), by
/// L'Hopital's rule on du/dx = u psi N / (1 - u): with s = du/dx and u - 1 = s (x - x_t),
/// s^2 + psi* N_u s + psi* N_x = 0, whose positive root is the accelerating solution.
/// Returns `None` when N does not decrease through x_t (not a throat).
pub fn throat_slope(g: f64, at_throat: &Sources, dn_dx: f64) -> Option<f64> {
    let psi_star = 0.5 * (g + 1.0);
    let b = psi_star * at_throat.numerator_du(g);
    let c = psi_star * dn_dx;
    if c >= 0.0 {
        return None;
    }
    Some(0.5 * (-b + (b * b - 4.0 * c).sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gas::{self, Branch};

    const G: f64 = 1.4;

    /// A conical-like nozzle, A = 1 + x^2 on [-1, 1]: isentropic, no sources but area.
    fn nozzle(x: f64) -> Sources {
        Sources {
            dln_area: 2.0 * x / (1.0 + x * x),
            ..Sources::default()
        }
    }

    #[test]
    fn area_change_alone_follows_the_isentropic_area_mach_relation() {
        // Supersonic inflow at A/A* = 2 (x = -1 is A = 2, throat A = 1 at x = 0): march to x = -0.5.
        let m0 = gas::mach_from_area_ratio(G, 2.0, Branch::Supersonic).unwrap();
        let start = FlowState::from_mach_squared(m0 * m0, 1.0);
        let end = march_through(
            G,
            &nozzle,
            uniform(-1.0, -0.5, 50),
            start,
            Side::Supersonic,
            |_, _| {},
        )
        .unwrap();
        let want = gas::mach_from_area_ratio(G, 1.25, Branch::Supersonic).unwrap();
        let got = end.mach_squared(Side::Supersonic).sqrt();
        assert!((got - want).abs() < 1e-8, "{got} vs {want}");
    }

    #[test]
    fn supersonic_flow_into_a_throat_too_small_chokes() {
        // A/A* = 1.2 at the inlet, but the duct narrows to half of it: no supersonic solution.
        let m0 = gas::mach_from_area_ratio(G, 1.2, Branch::Supersonic).unwrap();
        let start = FlowState::from_mach_squared(m0 * m0, 1.0);
        let big = |x: f64| Sources {
            dln_area: 2.0 * x / (0.5 + x * x),
            ..Sources::default()
        };
        let r = march_through(
            G,
            &big,
            uniform(-0.7, 0.5, 100),
            start,
            Side::Supersonic,
            |_, _| {},
        );
        assert!(matches!(r, Err(Stop::Choked { .. })), "{r:?}");
    }

    #[test]
    fn throat_slope_of_a_geometric_throat_is_the_isentropic_one() {
        // At the throat of A = 1 + x^2: N = -4x/(1+x^2), so dN/dx = -4. Compare the slope with
        // a central difference of the exact isentropic solution across the throat.
        let s = throat_slope(G, &nozzle(0.0), -4.0).unwrap();
        let m_at = |x: f64, b| gas::mach_from_area_ratio(G, 1.0 + x * x, b).unwrap();
        let h = 1e-4;
        let exact =
            (m_at(h, Branch::Supersonic).powi(2) - m_at(-h, Branch::Subsonic).powi(2)) / (2.0 * h);
        assert!((s - exact).abs() < 1e-4 * exact, "{s} vs {exact}");
    }
}

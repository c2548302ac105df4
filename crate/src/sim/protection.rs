//! Engine protection (docs/model.md section 11): a limit regulator between the pilot's fuel
//! demand (the scenario's phi1 and phi2) and the fuel valves, ahead of the cooling-channel lag.
//!
//! Structure, as in a gas-turbine fuel control: two limit loops, each giving a ceiling, and a
//! min-selector.
//! - The margin loop gives a ceiling on stage-1 fuel: the margin falls steeply with stage-1
//!   fuel and hardly moves with stage 2's, so what it takes from stage 1 is moved to stage 2
//!   (up to `phi2_max`): a shift first, a cut only when stage 2 is full.
//! - The temperature loop gives a ceiling on the total fuel: the exit's total temperature
//!   follows the fuel that burns by the exit, whichever stage injects it, so only a cut
//!   helps; it cuts stage 2 first, then stage 1.
//! - Each ceiling is the fuel burning now plus the distance to the limit over the design
//!   slope of the limited quantity against fuel (one Newton step on the linearised engine:
//!   [`MARGIN_SLOPE_PER_PHI`], [`TT4_SLOPE_K_PER_PHI`], measured once at the critical point).
//!   With the fuel lag after it, the loop's pole is `1 - (1 - a) k / K` (a the lag's pole over
//!   a step, k the engine's slope, K the design slope): at k = K the command goes straight to
//!   the limit's fuel and the burning fuel follows with the lag's own time constant, without
//!   overshoot; the loop stays monotone up to k = K / (1 - a) (about 20 K at dt 0.01 s).
//! - The regulator's corrections (allowed minus demanded, per stage) move at most
//!   `stage1_rate_per_s` / `stage2_rate_per_s`: entry and exit are continuous ramps from and to
//!   zero (bumpless). There is no integrator to wind up: the integral action is the fuel
//!   lag's own state, which the ceilings start from.
//! - A loop engages when its quantity comes within a band of its limit, and stays engaged
//!   while its correction is in force; far from both limits the correction is exactly zero
//!   and the demand passes through unchanged, bit for bit.

use crate::engine::Fuel;
use crate::error::Error;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The protection's settings: `"engine_protection": {...}` in a scenario (absent: off).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EngineProtection {
    /// The regulator keeps the isolator's safety margin (the distance to unstart: the lower of
    /// the shock train's length part and the isolator's pressure part) at or above this.
    #[serde(default = "default_margin_min")]
    #[schemars(title = "Margin at least")]
    pub margin_min: f64,
    /// The regulator keeps the combustor-exit total temperature at or below this. Also above
    /// the inlet's total temperature at the initial condition.
    #[serde(default = "default_tt4_max")]
    #[schemars(title = "Tt4 at most")]
    pub tt4_max_k: f64,
    /// The most stage-2 fuel a shift from stage 1 may give; beyond it the margin loop cuts.
    #[serde(default = "default_phi2_max")]
    #[schemars(title = "φ2 at most (shift)")]
    pub phi2_max: f64,
    /// How fast the regulator may move stage-1 fuel.
    #[serde(default = "default_rate")]
    #[schemars(title = "Stage-1 rate")]
    pub stage1_rate_per_s: f64,
    /// How fast the regulator may move stage-2 fuel.
    #[serde(default = "default_rate")]
    #[schemars(title = "Stage-2 rate")]
    pub stage2_rate_per_s: f64,
}

fn default_margin_min() -> f64 {
    0.15
}
fn default_tt4_max() -> f64 {
    2400.0
}
fn default_phi2_max() -> f64 {
    0.6
}
/// A valve that moves a stage's whole range (about 0.6 of phi) in an eighth of a second.
fn default_rate() -> f64 {
    5.0
}

impl Default for EngineProtection {
    fn default() -> Self {
        EngineProtection {
            margin_min: default_margin_min(),
            tt4_max_k: default_tt4_max(),
            phi2_max: default_phi2_max(),
            stage1_rate_per_s: default_rate(),
            stage2_rate_per_s: default_rate(),
        }
    }
}

impl EngineProtection {
    /// The check the declared ranges cannot make: the combustor cannot be kept cooler than the
    /// air that enters it (`inlet_tt_k`, the free stream's total temperature at the initial
    /// condition).
    pub fn validate_against_inlet(&self, inlet_tt_k: f64) -> Result<(), Error> {
        if self.tt4_max_k > inlet_tt_k {
            return Ok(());
        }
        Err(Error::invalid(
            "engine_protection.tt4_max_k",
            format!(
                "{} K is not above the inlet's total temperature at the initial condition \
                 ({inlet_tt_k:.0} K): no fuel flow keeps the combustor's exit that cool",
                crate::error::shown(self.tt4_max_k)
            ),
        ))
    }
}

/// Design slope of the margin against stage-1 fuel, per unit phi1: -d margin / d phi1 of the
/// default engine at the critical point (Mach 5 / 22 km, alpha 2.44 deg, phi1 0.55), its
/// steepest near the unstart (docs/model.md section 11; crate/tests/protection.rs measures it).
pub const MARGIN_SLOPE_PER_PHI: f64 = 9.0;
/// Design slope of the combustor-exit total temperature against total fuel, K per unit phi,
/// at the same point.
pub const TT4_SLOPE_K_PER_PHI: f64 = 1600.0;
/// A loop engages when its quantity is within this of its limit (margin; K).
pub const MARGIN_BAND: f64 = 0.1;
pub const TT4_BAND_K: f64 = 30.0;

/// Which limit holds the fuel below the demand: the `protection` result column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Limiter {
    /// The demand passes unchanged.
    #[default]
    None,
    /// The margin loop shifts (or cuts) stage-1 fuel.
    Margin,
    /// The temperature loop cuts the total fuel.
    Temperature,
}

/// What the regulator measures at a step: the started solution's margin and the
/// combustor-exit total temperature, from the last engine evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    pub margin: f64,
    pub tt4_k: f64,
    /// The engine is unstarted: the margin loop then holds the restart margin (if higher).
    pub unstarted: bool,
}

/// The regulator's state over a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Regulator {
    settings: EngineProtection,
    /// The margin needed for a restart (the engine's `restart_margin`).
    restart_margin: f64,
    /// Allowed minus demanded fuel, per stage, as rate-limited.
    correction: [f64; 2],
    /// Which loops are engaged (margin, temperature).
    engaged: [bool; 2],
    /// The limiter reported while the corrections ease back to zero.
    last: Limiter,
}

/// The ceilings of the two loops: stage-1 fuel (margin), total fuel (temperature).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ceilings {
    phi1: f64,
    total: f64,
}

impl Regulator {
    pub fn new(settings: EngineProtection, restart_margin: f64) -> Self {
        Regulator {
            settings,
            restart_margin,
            correction: [0.0; 2],
            engaged: [false; 2],
            last: Limiter::None,
        }
    }

    /// Whether the loop needs an engine evaluation at every step: a loop engaged or a
    /// quantity within twice its band of its limit.
    pub fn needs_every_step(&self, margin: f64, tt4_k: f64) -> bool {
        let s = &self.settings;
        self.engaged.iter().any(|&e| e)
            || margin <= s.margin_min + 2.0 * MARGIN_BAND
            || tt4_k >= s.tt4_max_k - 2.0 * TT4_BAND_K
    }

    /// The fuel the valves are allowed to pass this step, and which limit holds it:
    /// `demand` is the pilot's, `burning` the fuel after the lag (what the engine was just
    /// evaluated with), `dt` the step.
    pub fn allowed(
        &mut self,
        demand: Fuel,
        burning: Fuel,
        measured: Measured,
        dt: f64,
    ) -> (Fuel, Limiter) {
        self.engage(measured);
        let ceilings = self.ceilings(burning, measured);
        let (target, binding) = self.targets(demand, ceilings);
        let rates = [
            self.settings.stage1_rate_per_s,
            self.settings.stage2_rate_per_s,
        ];
        let wanted = [target.phi1 - demand.phi1, target.phi2 - demand.phi2];
        for i in 0..2 {
            let step = rates[i] * dt;
            self.correction[i] += (wanted[i] - self.correction[i]).clamp(-step, step);
        }
        // A loop stays engaged while a correction it asked for is in force.
        let easing = self.correction != [0.0, 0.0];
        self.engaged[0] &= easing || binding == Limiter::Margin || self.within_margin(measured);
        self.engaged[1] &= easing || binding == Limiter::Temperature || self.within_tt4(measured);
        let limiter = match (easing, binding) {
            (false, _) => Limiter::None,
            (true, Limiter::None) => self.last,
            (true, b) => b,
        };
        self.last = limiter;
        let allowed = Fuel {
            phi1: (demand.phi1 + self.correction[0]).max(0.0),
            phi2: (demand.phi2 + self.correction[1]).max(0.0),
        };
        (allowed, limiter)
    }

    fn within_margin(&self, m: Measured) -> bool {
        m.margin <= self.margin_target(m) + MARGIN_BAND
    }

    fn within_tt4(&self, m: Measured) -> bool {
        m.tt4_k >= self.settings.tt4_max_k - TT4_BAND_K
    }

    /// The margin the loop holds: `margin_min`, or the restart margin while unstarted.
    fn margin_target(&self, m: Measured) -> f64 {
        if m.unstarted {
            self.settings.margin_min.max(self.restart_margin)
        } else {
            self.settings.margin_min
        }
    }

    fn engage(&mut self, m: Measured) {
        self.engaged[0] |= self.within_margin(m);
        self.engaged[1] |= self.within_tt4(m);
    }

    /// Each engaged loop's ceiling: the fuel burning plus one Newton step on the design slope
    /// to its limit; a loop not engaged sets none.
    fn ceilings(&self, burning: Fuel, m: Measured) -> Ceilings {
        let phi1 = if self.engaged[0] {
            burning.phi1 + (m.margin - self.margin_target(m)) / MARGIN_SLOPE_PER_PHI
        } else {
            f64::INFINITY
        };
        let total = if self.engaged[1] {
            burning.total() + (self.settings.tt4_max_k - m.tt4_k) / TT4_SLOPE_K_PER_PHI
        } else {
            f64::INFINITY
        };
        Ceilings { phi1, total }
    }

    /// The min-selector: stage 1 at the lowest of demand and ceilings; what the margin loop
    /// takes from stage 1 moves to stage 2 up to `phi2_max`; the total within its ceiling,
    /// cut from stage 2 first. Also says which limit binds (temperature over margin).
    fn targets(&self, demand: Fuel, c: Ceilings) -> (Fuel, Limiter) {
        let by_margin = demand.phi1.min(c.phi1).max(0.0);
        let stage2_room = (self.settings.phi2_max - demand.phi2).max(0.0);
        let shifted = (demand.phi1 - by_margin).min(stage2_room);
        let by_margin_2 = demand.phi2 + shifted;
        if c.total < by_margin + by_margin_2 {
            let phi1 = by_margin.min(c.total.max(0.0));
            let phi2 = (c.total - phi1).max(0.0);
            return (Fuel { phi1, phi2 }, Limiter::Temperature);
        }
        let binding = if by_margin < demand.phi1 {
            Limiter::Margin
        } else {
            Limiter::None
        };
        (
            Fuel {
                phi1: by_margin,
                phi2: by_margin_2,
            },
            binding,
        )
    }
}

/// Which loops a linearised analysis closes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Loops {
    /// The margin loop alone, shifting stage 1 to stage 2 (stage 2 below `phi2_max`).
    Margin,
    /// The temperature loop alone, cutting stage 2 (stage 1 as demanded).
    Temperature,
    /// Both: stage 1 at the margin's ceiling, stage 2 what the total's ceiling leaves.
    Both,
}

/// The linearised loop (docs/model.md section 11) about an equilibrium on the limits, for
/// the burning fuel's deviation x = [phi1, phi2] over one step: x' = M x, with
/// `jacobian` = [[d margin / d phi1, d margin / d phi2], [d Tt4 / d phi1, d Tt4 / d phi2]] of
/// the engine, `lag_pole` = exp(-dt / tau) of the fuel lag (0 without one) and the demand
/// held. The rate limits are not in it (they act only on larger moves). Stable when both
/// eigenvalues of M lie inside the unit circle; free of overshoot when they are real and
/// positive.
pub fn closed_loop_matrix(jacobian: [[f64; 2]; 2], lag_pole: f64, loops: Loops) -> [[f64; 2]; 2] {
    let [[m1, m2], [t1, t2]] = jacobian;
    // d(ceiling) / d(burning fuel) of each loop.
    let phi1_ceiling = [1.0 + m1 / MARGIN_SLOPE_PER_PHI, m2 / MARGIN_SLOPE_PER_PHI];
    let total_ceiling = [
        1.0 - t1 / TT4_SLOPE_K_PER_PHI,
        1.0 - t2 / TT4_SLOPE_K_PER_PHI,
    ];
    // d(command) / d(burning fuel), rows stage 1 and stage 2.
    let command: [[f64; 2]; 2] = match loops {
        Loops::Margin => [phi1_ceiling, [-phi1_ceiling[0], -phi1_ceiling[1]]],
        Loops::Temperature => [[0.0, 0.0], total_ceiling],
        Loops::Both => [
            phi1_ceiling,
            [
                total_ceiling[0] - phi1_ceiling[0],
                total_ceiling[1] - phi1_ceiling[1],
            ],
        ],
    };
    let a = lag_pole;
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let identity = if i == j { a } else { 0.0 };
            identity + (1.0 - a) * command[i][j]
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measured(margin: f64, tt4_k: f64) -> Measured {
        Measured {
            margin,
            tt4_k,
            unstarted: false,
        }
    }

    /// A regulator with the default limits, and the demand it is asked to pass (the tests
    /// give it as the burning fuel too).
    fn regulator_with_demand(phi1: f64, phi2: f64) -> (Regulator, Fuel) {
        let r = Regulator::new(EngineProtection::default(), 0.3);
        (r, Fuel { phi1, phi2 })
    }

    #[test]
    fn far_from_the_limits_the_demand_passes_bit_for_bit() {
        let (mut r, demand) = regulator_with_demand(0.1 + 0.2, 0.05);
        let (allowed, limiter) = r.allowed(demand, demand, measured(0.9, 1500.0), 0.01);
        assert_eq!(allowed, demand);
        assert_eq!(limiter, Limiter::None);
        assert!(!r.needs_every_step(0.9, 1500.0));
    }

    #[test]
    fn the_margin_loop_shifts_at_its_rate_and_temperature_cuts_stage_two_first() {
        let (mut r, demand) = regulator_with_demand(0.6, 0.0);
        // Margin 0.06 below the limit: the ceiling is 0.06 / 9 below the burning phi1, reached
        // at 5 /s: half of it in a step of 1 ms, all in two; the fuel goes to stage 2.
        let (allowed, limiter) = r.allowed(demand, demand, measured(0.09, 2000.0), 0.001);
        assert_eq!(limiter, Limiter::Margin);
        assert!((allowed.phi1 - 0.595).abs() < 1e-15, "{allowed:?}");
        assert!((allowed.phi2 - 0.005).abs() < 1e-15, "{allowed:?}");
        let (allowed, _) = r.allowed(demand, demand, measured(0.09, 2000.0), 0.001);
        assert!(
            (allowed.phi1 - (0.6 - 0.06 / 9.0)).abs() < 1e-15,
            "{allowed:?}"
        );
        assert!((allowed.phi2 - 0.06 / 9.0).abs() < 1e-15, "{allowed:?}");
        // Temperature 160 K over: the total must fall by 0.1, from stage 2 first, at 5 /s
        // (0.05 in a step of 10 ms).
        let (mut r, demand) = regulator_with_demand(0.5, 0.2);
        let (allowed, limiter) = r.allowed(demand, demand, measured(0.5, 2560.0), 0.01);
        assert_eq!(limiter, Limiter::Temperature);
        assert_eq!(allowed.phi1, 0.5);
        assert!((allowed.phi2 - 0.15).abs() < 1e-15, "{allowed:?}");
        let (allowed, _) = r.allowed(demand, demand, measured(0.5, 2560.0), 0.01);
        assert_eq!(allowed.phi1, 0.5);
        assert!((allowed.phi2 - 0.1).abs() < 1e-15, "{allowed:?}");
    }
}

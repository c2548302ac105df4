//! The scenario's inputs over time: the fuel steps and the fuel schedule in Mach, the elevator
//! disturbances, the altitude command and the limits of the reference model that shapes it.

use super::*;

/// A change of one stage's equivalence ratio at `t_s`, applied over `ramp_s` (0: a step).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FuelStep {
    /// When the change starts.
    #[schemars(title = "t")]
    pub t_s: f64,
    /// The injector stage whose fuel changes.
    #[schemars(title = "Stage", extend("enum" = FUEL_STAGES))]
    pub stage: u8,
    /// The change of that stage's equivalence ratio.
    #[schemars(title = "Δφ")]
    pub delta_phi: f64,
    /// Time over which the change is spread linearly (0: a step).
    #[serde(default)]
    #[schemars(title = "Ramp")]
    pub ramp_s: f64,
}

impl FuelStep {
    /// A step of `delta_phi` on `stage` at `t_s`.
    pub const fn step(t_s: f64, stage: u8, delta_phi: f64) -> Self {
        Self::ramp(t_s, stage, delta_phi, 0.0)
    }

    /// A change of `delta_phi` on `stage` spread linearly over `ramp_s` from `t_s`.
    pub const fn ramp(t_s: f64, stage: u8, delta_phi: f64, ramp_s: f64) -> Self {
        Self {
            t_s,
            stage,
            delta_phi,
            ramp_s,
        }
    }
}

/// The pilot's fuel demand over the flight Mach number: phi1 and phi2 at each Mach of the
/// table, interpolated linearly between its points and held at the end values outside it.
/// The demand at a step reads the flight Mach at the step's start (the vehicle's speed over the
/// speed of sound at its altitude): Mach moves by a few thousandths per second, so the loop it
/// closes (fuel, thrust, speed, fuel) is hundreds of times slower than the airframe's and
/// needs no filter. The fuel steps are added to it; with the engine protection on it is the
/// demand the regulator limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FuelSchedule {
    /// The table's flight Mach numbers, strictly increasing.
    #[schemars(title = "Mach")]
    pub mach: Vec<f64>,
    /// Stage-1 equivalence ratio demanded at each Mach.
    #[schemars(title = "φ1")]
    pub phi1: Vec<f64>,
    /// Stage-2 equivalence ratio demanded at each Mach.
    #[schemars(title = "φ2")]
    pub phi2: Vec<f64>,
}

impl FuelSchedule {
    /// The demand at `mach`: linear between the table's points, the end values outside.
    pub fn at(&self, mach: f64) -> crate::engine::Fuel {
        let m = &self.mach;
        let i = m.partition_point(|&x| x <= mach);
        let value = |phi: &[f64]| {
            if i == 0 {
                phi[0]
            } else if i == m.len() {
                phi[m.len() - 1]
            } else {
                let f = (mach - m[i - 1]) / (m[i] - m[i - 1]);
                phi[i - 1] + f * (phi[i] - phi[i - 1])
            }
        };
        crate::engine::Fuel {
            phi1: value(&self.phi1),
            phi2: value(&self.phi2),
        }
    }
}

/// The injector stages a fuel step may name.
pub const FUEL_STAGES: [u8; 2] = [1, 2];

/// An elevator offset added to the controller's command from `start_s` to `end_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ElevatorDisturbance {
    /// When the offset starts.
    #[schemars(title = "Start")]
    pub start_s: f64,
    /// When it ends.
    #[schemars(title = "End")]
    pub end_s: f64,
    /// The elevator offset.
    #[schemars(title = "Δδe")]
    pub delta_deg: f64,
}

/// The altitude reference h_r(t) the controller tracks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum AltitudeCommand {
    /// Hold the initial altitude. (A struct variant with no fields, not a unit variant, so
    /// that `deny_unknown_fields` refuses `{"kind": "hold", "anything": 1}`.)
    #[schemars(title = "hold the initial altitude")]
    Hold {},
    /// Add `delta_m` to the reference at `t_s`.
    #[schemars(title = "step")]
    Step {
        /// When the step is taken.
        #[schemars(title = "At")]
        t_s: f64,
        /// The change of the reference.
        #[schemars(title = "Δh")]
        delta_m: f64,
    },
    /// Climb (or descend) at `rate_m_s` from `start_s` to `end_s`, then hold.
    #[schemars(title = "ramp (climb or descend at a rate)")]
    Ramp {
        /// When the ramp starts.
        #[schemars(title = "Start")]
        start_s: f64,
        /// When it ends.
        #[schemars(title = "End")]
        end_s: f64,
        /// Rate of climb (negative: descent).
        #[schemars(title = "Rate")]
        rate_m_s: f64,
    },
    /// From `start_s` to `end_s` the reference is the altitude at which a vehicle accelerating
    /// at `acceleration_m_s2` (default: the trim acceleration, so a fixed-fuel trim climbs)
    /// keeps the initial dynamic pressure; then it holds. The schedule is fixed in advance:
    /// a reference fed back from the actual speed would close a second, unstable loop
    /// (dh_r/dV = 2 H / V is about 9 m per m/s at Mach 5).
    #[schemars(title = "constant-dynamic-pressure climb")]
    ConstantQClimb {
        /// When the climb starts.
        #[serde(default)]
        #[schemars(title = "Start")]
        start_s: f64,
        /// When it ends.
        #[schemars(title = "End")]
        end_s: f64,
        /// The acceleration the schedule assumes; absent: the trim's own.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        #[schemars(title = "Acceleration")]
        acceleration_m_s2: Option<f64>,
    },
}

/// The limits of the reference model (docs/model.md section 9, the altitude command): where
/// the command is continuous, climbs no faster than `climb_rate_max_m_s` and changes its climb
/// rate by at most `rate_change_max_m_s` at once, the reference is the command itself, bit for
/// bit; a jump of the command, a faster climb or a larger change of rate is flown instead by a
/// tracker whose climb rate stays within `climb_rate_max_m_s` and whose rate changes at most
/// `vertical_accel_max_m_s2`, and which rejoins the command once it can.
///
/// The defaults are the airframe's at the paper's points (Mach 5 to 6, 22 to 24 km, dynamic
/// pressure 70 to 75 kPa): 30 m/s is a flight-path angle of 1.2 deg at Mach 5 (1.0 at Mach
/// 6), a climb whose cost in acceleration (g sin gamma, 0.2 m/s²) is within the fixed-fuel
/// trims' own; 2 m/s² (0.2 g) takes about 0.7 deg more alpha and 1.5 deg more elevator at the
/// trims' dynamic pressure (lift with the elevator's share 2.8 m/s² per deg of alpha), well
/// inside the inlet table (alpha up to 8 deg) and the 30 deg stop from a 15 deg trim elevator;
/// 5 m/s is a change of rate the loop flies with the elevator within 4.5 deg of its trim, and
/// passes the paper's constant-dynamic-pressure climb (3.8 m/s) unchanged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct CommandShaping {
    /// Fastest climb or descent of the reference.
    #[schemars(title = "Climb rate at most")]
    pub climb_rate_max_m_s: f64,
    /// Largest rate of change of the reference's climb rate while it is shaped.
    #[schemars(title = "Vertical acceleration at most")]
    pub vertical_accel_max_m_s2: f64,
    /// Largest change of the command's climb rate passed through at once (the corners of a
    /// ramp or a climb); a larger one is shaped.
    #[schemars(title = "Rate change passed at most")]
    pub rate_change_max_m_s: f64,
}

impl Default for CommandShaping {
    fn default() -> Self {
        CommandShaping {
            climb_rate_max_m_s: 30.0,
            vertical_accel_max_m_s2: 2.0,
            rate_change_max_m_s: 5.0,
        }
    }
}

impl CommandShaping {
    /// Each limit with its declared range, as validation checks them.
    pub(super) fn values(&self) -> [(&'static Range, f64); 3] {
        [
            (&SHAPING_RATE, self.climb_rate_max_m_s),
            (&SHAPING_ACCEL, self.vertical_accel_max_m_s2),
            (&SHAPING_RATE_CHANGE, self.rate_change_max_m_s),
        ]
    }
}

impl Default for AltitudeCommand {
    fn default() -> Self {
        AltitudeCommand::Hold {}
    }
}

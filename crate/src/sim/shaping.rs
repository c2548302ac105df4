//! The reference model between the altitude command and the controller (docs/model.md
//! section 9): the command where it is already within the limits, bit for bit; a rate- and
//! acceleration-limited tracker where it is not.
//!
//! The model runs on the integration grid. At each step it is either *following* the command
//! (the reference is the command's own value at the step's start and its left limit at the
//! step's end, exactly what the controller would be given without it) or *tracking* it. It
//! leaves following at a step where the command jumps (by more than [`JUMP_TOLERANCE_M`]),
//! climbs faster than the rate limit, or changes its climb rate by more than the allowed
//! change from the step before (the vehicle is trimmed level, so before the first step the
//! rate is zero). While tracking, the reference moves by its rate times the step, the rate
//! changing by at most the acceleration limit times the step and staying within the rate
//! limit; the rate it aims for is the command's rate plus the fastest rate from which the
//! error can still be brought to zero at the acceleration limit, capped by the same braking
//! rate towards the value where the command ends (known in advance: every command kind is a
//! schedule fixed before the run), so that a shaped climb stops at the command's end without
//! passing it. It returns to following when it meets the command (within
//! [`REJOIN_TOLERANCE_M`]) with a rate within one step's acceleration of the command's, and
//! the command is within the limits there.

use super::scenario::CommandShaping;
use super::schedule::AltitudeReference;
use crate::error::Error;

/// A change of the command's value between one step's end and the next step's start larger
/// than this is a jump (the constant-dynamic-pressure climb's altitude is solved to 1e-6 m at
/// each query, so its values at the two sides of a step boundary differ by about that).
pub const JUMP_TOLERANCE_M: f64 = 1e-4;
/// The tracker takes the command's value again when within this of it: the reference moves
/// by at most this much at the step it rejoins.
pub const REJOIN_TOLERANCE_M: f64 = 1e-6;

/// The shaped reference over one step: its value at the step's start and its left limit at
/// the step's end (the controller interpolates between them), and the raw command at the
/// start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapedStep {
    pub start_m: f64,
    pub end_m: f64,
    pub command_m: f64,
}

#[derive(Debug, Clone)]
pub struct ReferenceModel {
    limits: CommandShaping,
    command: AltitudeReference,
    /// Where the command ends (it holds there), when that altitude exists.
    final_m: Option<f64>,
    following: bool,
    /// The reference at the end of the last step (its left limit there).
    value_m: f64,
    /// Its rate over the last step.
    rate_m_s: f64,
    /// The command's rate over the last step.
    command_rate_m_s: f64,
}

impl ReferenceModel {
    pub fn new(limits: CommandShaping, command: AltitudeReference, initial_m: f64) -> Self {
        let final_m = command.final_altitude().ok();
        ReferenceModel {
            limits,
            command,
            final_m,
            following: true,
            value_m: initial_m,
            rate_m_s: 0.0,
            command_rate_m_s: 0.0,
        }
    }

    /// The reference over the step from `t` to `t_next` (`end_query` just before `t_next`,
    /// where the command's left limit is taken), or at `t` alone when `advance` is false.
    /// Called once per step, in order.
    pub fn step(
        &mut self,
        t: f64,
        t_next: f64,
        end_query: f64,
        advance: bool,
    ) -> Result<ShapedStep, Error> {
        let command_m = self.command.at(t)?;
        let command_end_m = if advance {
            self.command.at(end_query)?
        } else {
            command_m
        };
        let dt = t_next - t;
        let command_rate = if advance {
            (command_end_m - command_m) / dt
        } else {
            self.command_rate_m_s
        };
        if self.following && self.within_limits(command_m, command_rate) {
            self.value_m = command_end_m;
            self.rate_m_s = command_rate;
            self.command_rate_m_s = command_rate;
            return Ok(ShapedStep {
                start_m: command_m,
                end_m: command_end_m,
                command_m,
            });
        }
        self.following = false;
        let start_m = self.value_m;
        if !advance {
            return Ok(ShapedStep {
                start_m,
                end_m: start_m,
                command_m,
            });
        }
        let rate = self.tracking_rate(command_m, command_rate, dt);
        let end_m = start_m + rate * dt;
        let rejoins = (command_end_m - end_m).abs() <= REJOIN_TOLERANCE_M
            && (rate - command_rate).abs() <= self.limits.vertical_accel_max_m_s2 * dt
            && command_rate.abs() <= self.limits.climb_rate_max_m_s;
        self.following = rejoins;
        let end_m = if rejoins { command_end_m } else { end_m };
        self.value_m = end_m;
        self.rate_m_s = rate;
        self.command_rate_m_s = command_rate;
        Ok(ShapedStep {
            start_m,
            end_m,
            command_m,
        })
    }

    /// Whether the command, followed so far, stays within the limits over this step: no jump
    /// at its start, its rate within the limit and changed by at most the allowed change.
    fn within_limits(&self, command_m: f64, command_rate: f64) -> bool {
        let l = &self.limits;
        (command_m - self.value_m).abs() <= JUMP_TOLERANCE_M
            && command_rate.abs() <= l.climb_rate_max_m_s
            && (command_rate - self.rate_m_s).abs() <= l.rate_change_max_m_s
    }

    /// The tracker's rate over the next step: the rate it aims for (the command's rate plus
    /// the braking rate of the error, at most the braking rate towards the command's end,
    /// within the rate limit), reached from the last rate by at most the acceleration limit.
    fn tracking_rate(&self, command_m: f64, command_rate: f64, dt: f64) -> f64 {
        let (rate_max, accel) = (
            self.limits.climb_rate_max_m_s,
            self.limits.vertical_accel_max_m_s2,
        );
        let y = self.value_m;
        let mut aim = command_rate + braking_rate(command_m - y, accel, dt);
        if let Some(final_m) = self.final_m {
            let to_end = braking_rate(final_m - y, accel, dt);
            aim = if final_m >= y {
                aim.min(to_end)
            } else {
                aim.max(to_end)
            };
        }
        let aim = aim.clamp(-rate_max, rate_max);
        let change = accel * dt;
        self.rate_m_s + (aim - self.rate_m_s).clamp(-change, change)
    }
}

/// The fastest rate, signed as `distance`, from which a reference moving by its rate each
/// step can still stop exactly after `distance`, slowing by at most `accel dt` per step: in
/// units u = accel dt, the stop takes n steps at rates f + n - 1, f + n - 2, ..., f
/// (0 < f <= 1, then rest), which cover n f + n (n - 1) / 2 = |distance| / (u dt); the rate is
/// the first. A distance within one step's reach gives |distance| / dt (the step lands on it).
fn braking_rate(distance: f64, accel: f64, dt: f64) -> f64 {
    let unit = accel * dt;
    let cover = distance.abs() / (unit * dt);
    let n = ((0.25 + 2.0 * cover).sqrt() - 0.5).ceil().max(1.0);
    let last = (cover - 0.5 * n * (n - 1.0)) / n;
    distance.signum() * (last + n - 1.0) * unit
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::atmosphere::Atmosphere;
    use crate::sim::scenario::AltitudeCommand;

    fn model(command: AltitudeCommand) -> ReferenceModel {
        let reference =
            AltitudeReference::new(command, Atmosphere::Us76, 22_000.0, 1480.0, 0.5).unwrap();
        ReferenceModel::new(CommandShaping::default(), reference, 22_000.0)
    }

    /// Steps of 0.01 s to `end_s`: each step's (start, end, command).
    fn march(m: &mut ReferenceModel, end_s: f64) -> Vec<ShapedStep> {
        let dt = 0.01;
        let n = (end_s / dt).round() as usize;
        (0..=n)
            .map(|k| {
                let (t, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
                m.step(t, t1, t1 - 1e-9 * dt, k < n).unwrap()
            })
            .collect()
    }

    #[test]
    fn braking_rate_stops_on_the_distance() {
        let (accel, dt) = (2.0, 0.01);
        for distance in [37.0, 1e-5, 0.5, 1234.5] {
            let mut left: f64 = distance;
            let mut last = braking_rate(left, accel, dt);
            for _ in 0..100_000 {
                let rate = braking_rate(left, accel, dt);
                assert!(rate <= last + 1e-12, "slows down");
                assert!(last - rate <= accel * dt + 1e-9, "{last} -> {rate}");
                left -= rate * dt;
                last = rate;
                assert!(left > -1e-9, "{left}");
                if left.abs() < 1e-9 {
                    break;
                }
            }
            assert!(
                left.abs() < 1e-9 && last <= accel * dt + 1e-9,
                "{distance}: {left}"
            );
        }
    }

    #[test]
    fn a_slow_ramp_passes_unchanged() {
        let command = AltitudeCommand::Ramp {
            start_s: 2.0,
            end_s: 8.0,
            rate_m_s: 4.0,
        };
        let mut m = model(command);
        let mut raw =
            AltitudeReference::new(command, Atmosphere::Us76, 22_000.0, 1480.0, 0.5).unwrap();
        for (k, s) in march(&mut m, 10.0).iter().enumerate() {
            let t = k as f64 * 0.01;
            assert_eq!(s.start_m, raw.at(t).unwrap());
            assert_eq!(s.command_m, s.start_m);
        }
    }

    #[test]
    fn a_step_is_flown_within_the_limits_and_ends_on_the_command() {
        let mut m = model(AltitudeCommand::Step {
            t_s: 1.0,
            delta_m: 200.0,
        });
        let steps = march(&mut m, 40.0);
        let dt = 0.01;
        let rates: Vec<f64> = steps.iter().map(|s| (s.end_m - s.start_m) / dt).collect();
        let limits = CommandShaping::default();
        for (i, r) in rates.iter().enumerate() {
            assert!(r.abs() <= limits.climb_rate_max_m_s, "{r}");
            if i > 0 {
                let a = (r - rates[i - 1]) / dt;
                // (rates from values near 22 km carry about 1e-9 m/s of rounding)
                assert!(
                    a.abs() <= limits.vertical_accel_max_m_s2 + 1e-6,
                    "{a} at {i}"
                );
            }
        }
        for w in steps.windows(2) {
            assert!((w[1].start_m - w[0].end_m).abs() <= REJOIN_TOLERANCE_M);
        }
        let peak = steps.iter().map(|s| s.end_m).fold(f64::MIN, f64::max);
        assert!(peak <= 22_200.0 + REJOIN_TOLERANCE_M, "{peak}");
        // Triangle profile: 2 sqrt(200 / 2) = 20 s after the step.
        let arrived = steps.iter().position(|s| s.start_m == 22_200.0).unwrap();
        assert!((arrived as f64 * dt - 21.0).abs() < 0.1, "{arrived}");
        assert!(m.following);
    }
}

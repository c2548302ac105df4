//! What the scenario prescribes over time: the fuel command of each stage, the elevator
//! disturbance, and the altitude reference.

use super::scenario::{AltitudeCommand, ElevatorDisturbance, FuelStep};
use crate::engine::Fuel;
use crate::error::Error;
use crate::numerics::math;
use crate::numerics::roots::{self, Tolerance};
use crate::numerics::units::G0;
use crate::physics::atmosphere::Air;
use crate::physics::gas::R_AIR;

/// The commanded fuel at `t`: the trim fuel plus every step begun by then (ramps linearly over
/// their `ramp_s`), never below zero.
pub fn commanded_fuel(base: Fuel, steps: &[FuelStep], t: f64) -> Fuel {
    let mut fuel = base;
    for step in steps {
        let progress = if step.ramp_s > 0.0 {
            ((t - step.t_s) / step.ramp_s).clamp(0.0, 1.0)
        } else if t >= step.t_s {
            1.0
        } else {
            0.0
        };
        let delta = step.delta_phi * progress;
        match step.stage {
            1 => fuel.phi1 += delta,
            _ => fuel.phi2 += delta,
        }
    }
    Fuel {
        phi1: fuel.phi1.max(0.0),
        phi2: fuel.phi2.max(0.0),
    }
}

/// The elevator offset at `t`, rad: the sum of the disturbances active on [start_s, end_s).
pub fn elevator_offset_rad(disturbances: &[ElevatorDisturbance], t: f64) -> f64 {
    disturbances
        .iter()
        .filter(|d| t >= d.start_s && t < d.end_s)
        .map(|d| d.delta_deg.to_radians())
        .sum()
}

/// The altitude reference h_r(t).
#[derive(Debug, Clone)]
pub struct AltitudeReference {
    command: AltitudeCommand,
    atmosphere: Air,
    initial_altitude_m: f64,
    initial_velocity_m_s: f64,
    /// Acceleration the constant-qbar schedule assumes when the command does not give one.
    trim_acceleration_m_s2: f64,
    initial_dynamic_pressure_pa: f64,
    /// Last value of a constant-qbar climb (held after its end, seeds the next solve).
    climb_altitude_m: f64,
}

impl AltitudeReference {
    pub fn new(
        command: AltitudeCommand,
        atmosphere: impl Into<Air>,
        altitude_m: f64,
        velocity_m_s: f64,
        trim_acceleration_m_s2: f64,
    ) -> Result<Self, Error> {
        let atmosphere = atmosphere.into();
        let rho = atmosphere.at(altitude_m)?.density_kg_m3;
        Ok(AltitudeReference {
            command,
            atmosphere,
            initial_altitude_m: altitude_m,
            initial_velocity_m_s: velocity_m_s,
            trim_acceleration_m_s2,
            initial_dynamic_pressure_pa: 0.5 * rho * velocity_m_s * velocity_m_s,
            climb_altitude_m: altitude_m,
        })
    }

    /// h_r at time `t` (called with non-decreasing `t`).
    pub fn at(&mut self, t: f64) -> Result<f64, Error> {
        let h0 = self.initial_altitude_m;
        Ok(match self.command {
            AltitudeCommand::Hold {} => h0,
            AltitudeCommand::Step { t_s, delta_m } => h0 + if t >= t_s { delta_m } else { 0.0 },
            AltitudeCommand::Ramp {
                start_s,
                end_s,
                rate_m_s,
            } => h0 + rate_m_s * (t.clamp(start_s, end_s) - start_s),
            AltitudeCommand::ConstantQClimb {
                start_s,
                end_s,
                acceleration_m_s2,
            } => {
                if t >= start_s && t <= end_s {
                    let a = acceleration_m_s2.unwrap_or(self.trim_acceleration_m_s2);
                    let v = self.initial_velocity_m_s + a * (t - start_s);
                    self.climb_altitude_m = self.constant_q_altitude(v)?;
                }
                self.climb_altitude_m
            }
        })
    }

    /// The altitude the command holds after its end (the reference model brakes towards it):
    /// the constant-dynamic-pressure climb's is solved on a copy, leaving this one's seed.
    pub fn final_altitude(&self) -> Result<f64, Error> {
        let h0 = self.initial_altitude_m;
        match self.command {
            AltitudeCommand::Hold {} => Ok(h0),
            AltitudeCommand::Step { delta_m, .. } => Ok(h0 + delta_m),
            AltitudeCommand::Ramp {
                start_s,
                end_s,
                rate_m_s,
            } => Ok(h0 + rate_m_s * (end_s - start_s)),
            AltitudeCommand::ConstantQClimb { end_s, .. } => self.clone().at(end_s),
        }
    }

    /// The altitude where 0.5 rho(h) V^2 equals the initial dynamic pressure: Newton on ln rho
    /// ([`roots::newton`]) with the local isothermal scale height R T / g0 as the slope, from
    /// the last value, kept within the atmosphere's altitudes.
    fn constant_q_altitude(&self, velocity_m_s: f64) -> Result<f64, Error> {
        let target = 2.0 * self.initial_dynamic_pressure_pa / (velocity_m_s * velocity_m_s);
        let mut failure = None;
        let residual = |h: f64| match self.atmosphere.at(h) {
            Ok(air) => {
                let scale_height = R_AIR * air.temperature_k / G0;
                (math::ln(air.density_kg_m3 / target), -1.0 / scale_height)
            }
            Err(e) => {
                failure = Some(e);
                (f64::NAN, f64::NAN)
            }
        };
        let solved = roots::newton(
            residual,
            self.climb_altitude_m,
            0.0,
            crate::physics::atmosphere::MAX_ALTITUDE_M,
            CLIMB_ALTITUDE_TOLERANCE,
            "constant-dynamic-pressure altitude",
        );
        if let Some(e) = failure {
            return Err(e);
        }
        solved.map_err(|e| match e {
            Error::NoConvergence { what, detail } => Error::NoConvergence {
                what,
                detail: format!(
                    "no altitude gives qbar = {:.0} Pa ({detail})",
                    self.initial_dynamic_pressure_pa
                ),
            },
            other => other,
        })
    }
}

/// Steps of the constant-q altitude below 1e-6 m; at most 30.
const CLIMB_ALTITUDE_TOLERANCE: Tolerance = Tolerance::new(0.0, 1e-6, 30);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fuel_steps_add_and_ramp() {
        let base = Fuel {
            phi1: 0.33,
            phi2: 0.0,
        };
        let steps = [
            FuelStep::step(15.0, 1, 0.25),
            FuelStep::step(25.0, 1, -0.25),
            FuelStep::ramp(10.0, 2, 0.2, 4.0),
        ];
        assert_eq!(commanded_fuel(base, &steps, 14.999).phi1, 0.33);
        assert!((commanded_fuel(base, &steps, 15.0).phi1 - 0.58).abs() < 1e-12);
        assert!((commanded_fuel(base, &steps, 26.0).phi1 - 0.33).abs() < 1e-12);
        assert!((commanded_fuel(base, &steps, 12.0).phi2 - 0.1).abs() < 1e-12);
        assert!((commanded_fuel(base, &steps, 20.0).phi2 - 0.2).abs() < 1e-12);
    }

    #[test]
    fn constant_q_reference_keeps_the_dynamic_pressure() {
        let command = AltitudeCommand::ConstantQClimb {
            start_s: 0.0,
            end_s: 20.0,
            acceleration_m_s2: None,
        };
        let atm = crate::physics::atmosphere::Atmosphere::Us76;
        let mut reference = AltitudeReference::new(command, atm, 22_030.0, 1480.0, 1.0).unwrap();
        assert!((reference.at(0.0).unwrap() - 22_030.0).abs() < 1e-6);
        let h = reference.at(20.0).unwrap();
        let q = |h: f64, v: f64| 0.5 * atm.at(h).unwrap().density_kg_m3 * v * v;
        assert!((q(h, 1500.0) / q(22_030.0, 1480.0) - 1.0).abs() < 1e-9);
        // 1.35 % more speed needs 2.7 % less density: about 0.027 * 6.4 km higher.
        assert!((h - 22_030.0 - 172.0).abs() < 10.0, "{h}");
        // After the climb ends the reference holds.
        assert_eq!(reference.at(25.0).unwrap(), h);
    }
}

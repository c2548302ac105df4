//! First-order lag between the commanded fuel and the fuel that burns: kerosene flows through
//! the regenerative cooling channels before it reaches the injectors. The time loop owns one
//! and steps it; the engine evaluation itself stays stateless.

use super::Fuel;
use crate::error::Error;
use crate::numerics::math;
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FuelLag {
    /// Time constant, s (0: no lag).
    pub time_constant_s: f64,
    /// The fuel burning now.
    pub effective: Fuel,
}

impl FuelLag {
    /// Starts settled at `initial` (the trim fuel).
    pub fn new(time_constant_s: f64, initial: Fuel) -> Result<Self, Error> {
        Error::check_range("fuel_lag_time_constant_s", time_constant_s, 0.0, 100.0)?;
        Ok(FuelLag {
            time_constant_s,
            effective: initial,
        })
    }

    /// Advances by dt with the command held over the step (exact solution of the linear ODE,
    /// so any step size is stable) and returns the effective fuel at the end of the step.
    pub fn step(&mut self, commanded: Fuel, dt_s: f64) -> Fuel {
        let keep = if self.time_constant_s > 0.0 {
            math::exp(-dt_s.max(0.0) / self.time_constant_s)
        } else {
            0.0
        };
        let blend = |e: f64, c: f64| c + (e - c) * keep;
        self.effective = Fuel {
            phi1: blend(self.effective.phi1, commanded.phi1),
            phi2: blend(self.effective.phi2, commanded.phi2),
        };
        self.effective
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_reaches_63_percent_after_one_time_constant() {
        let mut lag = FuelLag::new(
            0.2,
            Fuel {
                phi1: 0.33,
                phi2: 0.0,
            },
        )
        .unwrap();
        let cmd = Fuel {
            phi1: 0.58,
            phi2: 0.1,
        };
        let mut e = lag.effective;
        for _ in 0..100 {
            e = lag.step(cmd, 0.002);
        }
        let frac = (e.phi1 - 0.33) / 0.25;
        assert!((frac - (1.0 - (-1.0f64).exp())).abs() < 1e-12, "{frac}");
        assert!((e.phi2 / 0.1 - frac).abs() < 1e-12);
    }

    #[test]
    fn zero_time_constant_passes_the_command_through() {
        let mut lag = FuelLag::new(0.0, Fuel::default()).unwrap();
        let cmd = Fuel {
            phi1: 0.5,
            phi2: 0.2,
        };
        assert_eq!(lag.step(cmd, 0.01), cmd);
        assert!(FuelLag::new(-1.0, cmd).is_err());
    }
}

//! `controller.schedule` as the scenario gives it: the Mach numbers where the LQR law is
//! designed and the altitude law of those designs (apart from the scheduled law itself,
//! control::schedule, so that the weights, lqr.rs, can carry it without depending on the law).

use crate::error::Error;
use crate::range::{self, Range};
use serde::{Deserialize, Serialize};

/// Most design points of a schedule: each costs a trim, a linearisation and a Riccati
/// solution when the scenario is checked (a few milliseconds with the one-d engine).
pub const MAX_DESIGN_POINTS: usize = 50;

/// The declared range of a design Mach number: the one-d engine's inlet table, the initial
/// Mach's range with that engine (with the Parker fit the initial Mach's own range applies,
/// `sim::scenario::mach_range`).
pub const DESIGN_MACH: Range = Range::new("controller.schedule.mach[]", 4.0, 7.0, "");

/// `controller.schedule`: where the LQR law is designed, and how its gains are interpolated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainSchedule {
    /// The design Mach numbers, strictly ascending.
    pub mach: Vec<f64>,
    /// The altitude of each design's trim.
    #[serde(default)]
    pub altitude: DesignAltitude,
}

/// The altitude law of the design points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DesignAltitude {
    /// The altitude at which the design Mach has the initial trim's dynamic pressure: the
    /// corridor of a constant-q climb or ascent.
    #[default]
    ConstantQ,
    /// The initial altitude at every design Mach.
    Initial,
}

impl GainSchedule {
    /// Counts, ranges (`mach_range`: the initial Mach's with the scenario's engine) and order,
    /// each refusal naming `controller.schedule.mach[i]`.
    pub fn validate(&self, mach_range: (f64, f64)) -> Result<(), Error> {
        let n = self.mach.len();
        if n == 0 || n > MAX_DESIGN_POINTS {
            return Err(Error::invalid(
                "controller.schedule.mach",
                format!("{n} design points: 1 to {MAX_DESIGN_POINTS}"),
            ));
        }
        for (i, &m) in self.mach.iter().enumerate() {
            let field = DESIGN_MACH.at(i);
            range::check(&field, m, mach_range.0, mach_range.1, DESIGN_MACH.unit)?;
            if i > 0 && m <= self.mach[i - 1] {
                return Err(Error::invalid(
                    field,
                    format!(
                        "{m} is not above the design point before it ({}): the design Mach \
                         numbers ascend",
                        self.mach[i - 1]
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn design_points_are_refused_out_of_order_or_range_by_name() {
        let schedule = |mach: Vec<f64>| GainSchedule {
            mach,
            altitude: DesignAltitude::ConstantQ,
        };
        let field = |s: GainSchedule| match s.validate((4.0, 7.0)) {
            Err(Error::InvalidInput { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert!(schedule(vec![5.0, 5.5]).validate((4.0, 7.0)).is_ok());
        assert_eq!(field(schedule(vec![])), "controller.schedule.mach");
        assert_eq!(
            field(schedule(vec![5.0, 7.5])),
            "controller.schedule.mach[1]"
        );
        assert_eq!(
            field(schedule(vec![5.0, 5.0])),
            "controller.schedule.mach[1]"
        );
        assert_eq!(
            field(schedule(vec![5.0, f64::NAN])),
            "controller.schedule.mach[1]"
        );
    }
}

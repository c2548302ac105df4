//! What one run comes to, per model: the numbers an ensemble compares across runs.

use crate::engine::Mode;
use crate::sim::result::Column;
use crate::sim::{EventKind, Run};
use serde::{Deserialize, Serialize};

/// One model's run reduced to its outcomes. `None` (null) where the quantity does not exist:
/// no unstart, no margin (the Parker fit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outcomes {
    pub unstarted: bool,
    pub first_unstart_s: Option<f64>,
    pub min_margin: Option<f64>,
    /// Largest |alpha - alpha at trim|.
    pub max_alpha_excursion_deg: f64,
    /// Largest |elevator - elevator at trim|.
    pub max_elevator_excursion_deg: f64,
    /// Time the elevator spent at its limit.
    pub saturation_s: f64,
    pub final_mach: f64,
    /// Root mean square of altitude - altitude reference over the samples.
    pub altitude_rms_m: f64,
    /// Why the run ended early, if it did.
    pub stopped: Option<String>,
}

/// The numeric outcomes, in the order aggregates and CSV list them.
pub const OUTCOME_NAMES: [&str; 7] = [
    "first_unstart_s",
    "min_margin",
    "max_alpha_excursion_deg",
    "max_elevator_excursion_deg",
    "saturation_s",
    "final_mach",
    "altitude_rms_m",
];

/// Each numeric outcome as the page labels it (in [`OUTCOME_NAMES`] order): unit, symbol and
/// what it is, in the shape of the result columns (`sim::result::COLUMNS`).
pub const OUTCOME_COLUMNS: [Column; 7] = [
    Column::new(
        "first_unstart_s",
        "s",
        "t unstart",
        "time of the first unstart",
    ),
    Column::new(
        "min_margin",
        "1",
        "min margin",
        "least safety margin of the run",
    ),
    Column::new(
        "max_alpha_excursion_deg",
        "deg",
        "max |Δα|",
        "largest angle-of-attack excursion from trim",
    ),
    Column::new(
        "max_elevator_excursion_deg",
        "deg",
        "max |Δδe|",
        "largest elevator excursion from trim",
    ),
    Column::new(
        "saturation_s",
        "s",
        "δe saturated",
        "time the elevator spent at its limit",
    ),
    Column::new(
        "final_mach",
        "1",
        "final M",
        "Mach number at the end of the run",
    ),
    Column::new(
        "altitude_rms_m",
        "m",
        "h RMS error",
        "root mean square of altitude minus its reference",
    ),
];

impl Outcomes {
    pub fn of(run: &Run) -> Outcomes {
        let c = &run.columns;
        let first = |v: &[f64]| v.first().copied().unwrap_or(f64::NAN);
        let excursion = |v: &[f64]| {
            let v0 = first(v);
            v.iter().map(|x| (x - v0).abs()).fold(0.0, f64::max)
        };
        let margins = c.margin.iter().copied().filter(|m| m.is_finite());
        let min_margin = margins.reduce(f64::min);
        let squares: f64 = c
            .altitude_m
            .iter()
            .zip(&c.altitude_ref_m)
            .map(|(h, r)| (h - r) * (h - r))
            .sum();
        let end_s = c.t_s.last().copied().unwrap_or(0.0);
        Outcomes {
            unstarted: c.mode.contains(&Mode::Unstarted),
            first_unstart_s: run.first(EventKind::Unstart),
            min_margin,
            max_alpha_excursion_deg: excursion(&c.alpha_deg),
            max_elevator_excursion_deg: excursion(&c.delta_e_deg),
            saturation_s: saturation_time(run, end_s),
            final_mach: c.mach.last().copied().unwrap_or(f64::NAN),
            altitude_rms_m: (squares / c.len().max(1) as f64).sqrt(),
            stopped: run.stopped.clone(),
        }
    }

    /// A run that ends at t = 0 because the engine is unstarted at the operating point (no
    /// started trim exists there): an unstart at 0 s, nothing flown (no excursion, the
    /// initial Mach number), `stopped` saying why. So a draw past the unstart boundary counts
    /// in p(unstart) and is plotted, rather than failing.
    pub fn unstarted_at_trim(initial_mach: f64, why: &str) -> Outcomes {
        Outcomes {
            unstarted: true,
            first_unstart_s: Some(0.0),
            min_margin: None,
            max_alpha_excursion_deg: 0.0,
            max_elevator_excursion_deg: 0.0,
            saturation_s: 0.0,
            final_mach: initial_mach,
            altitude_rms_m: 0.0,
            stopped: Some(format!("unstarted at the operating point: {why}")),
        }
    }

    /// The numeric outcome `name` (of [`OUTCOME_NAMES`]), `None` where it does not exist.
    pub fn value(&self, name: &str) -> Option<f64> {
        match name {
            "first_unstart_s" => self.first_unstart_s,
            "min_margin" => self.min_margin,
            "max_alpha_excursion_deg" => Some(self.max_alpha_excursion_deg),
            "max_elevator_excursion_deg" => Some(self.max_elevator_excursion_deg),
            "saturation_s" => Some(self.saturation_s),
            "final_mach" => Some(self.final_mach),
            "altitude_rms_m" => Some(self.altitude_rms_m),
            _ => None,
        }
        .filter(|v| v.is_finite())
    }
}

/// The time between each ElevatorSaturated event and the next ElevatorReleased (or the end).
fn saturation_time(run: &Run, end_s: f64) -> f64 {
    let mut total = 0.0;
    let mut since = None;
    for event in &run.events {
        match event.kind {
            EventKind::ElevatorSaturated if since.is_none() => since = Some(event.t_s),
            EventKind::ElevatorReleased => {
                if let Some(t0) = since.take() {
                    total += event.t_s - t0;
                }
            }
            _ => {}
        }
    }
    total + since.map_or(0.0, |t0| end_s - t0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_outcome_columns_are_the_outcomes_in_order() {
        let names: Vec<&str> = OUTCOME_COLUMNS.iter().map(|c| c.name).collect();
        assert_eq!(names, OUTCOME_NAMES);
    }
}

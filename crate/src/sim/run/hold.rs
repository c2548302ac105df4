//! The engine's hold between evaluations: thrust, moment and the margin's parts extrapolated
//! linearly from the last two evaluations, and what a sample records of them.

use crate::engine::isolator::{MarginLimit, MarginParts};
use crate::engine::{Mode, Propulsion};

/// An engine evaluation and the rates of change of its thrust, thrust moment (as the vehicle
/// feels it) and the two parts of the started solution's margin since the evaluation before,
/// 0 across a change of mode. Between evaluations the vehicle sees these values extrapolated
/// linearly: a first-order hold.
#[derive(Debug, Clone, Copy)]
pub(super) struct EngineHold {
    pub(super) t: f64,
    pub(super) propulsion: Propulsion,
    pub(super) thrust_moment: f64,
    /// The started solution's margin parts, each clipped to [0, 1] (0 for the Parker fit):
    /// the engine's margin is the lower while started; while unstarted it decides the restart.
    pub(super) margins: MarginParts,
    /// Which part governs at the evaluation (none for the Parker fit).
    pub(super) limit: Option<MarginLimit>,
    pub(super) rates: [f64; 4],
    /// Combustor-exit total temperature of the evaluation (NaN for the Parker fit), held.
    pub(super) tt4_k: f64,
}

/// The hold's values, in the order of its rates.
pub(super) const THRUST: usize = 0;
pub(super) const MARGIN_LENGTH: usize = 2;
pub(super) const MARGIN_PRESSURE: usize = 3;

impl EngineHold {
    pub(super) fn values(&self) -> [f64; 4] {
        [
            self.propulsion.thrust_n_per_m,
            self.thrust_moment,
            self.margins.length,
            self.margins.pressure,
        ]
    }

    /// Thrust, thrust moment and the margin's parts extrapolated to time t.
    pub(super) fn at(&self, t: f64) -> [f64; 4] {
        let v = self.values();
        std::array::from_fn(|i| v[i] + self.rates[i] * (t - self.t))
    }

    /// The started solution's margin at the evaluation: the lower part.
    pub(super) fn started_margin(&self) -> f64 {
        self.margins.length.min(self.margins.pressure)
    }

    /// The started solution's margin extrapolated to time t.
    pub(super) fn margin_at(&self, t: f64) -> f64 {
        let v = self.at(t);
        v[MARGIN_LENGTH].min(v[MARGIN_PRESSURE])
    }

    /// The engine as recorded at time t between evaluations: the margin and its parts on the
    /// same hold as the thrust the vehicle is given (the parts while unstarted too: what the
    /// restart waits for), the rest of the last evaluation.
    pub(super) fn recorded(&self, t: f64) -> Recorded {
        let v = self.at(t);
        let mut propulsion = self.propulsion;
        let Some(limit) = self.limit else {
            return Recorded {
                propulsion,
                margins: None,
                limit: None,
            };
        };
        let parts = MarginParts {
            length: v[MARGIN_LENGTH],
            pressure: v[MARGIN_PRESSURE],
        }
        .clipped();
        let (margin, extrapolated_limit) = parts.governing();
        if propulsion.margin.is_some() && propulsion.mode != Mode::Unstarted {
            propulsion.margin = Some(margin);
        }
        // At a tie (both clipped to 0 or 1) the evaluation's own limit is kept.
        let limit = if parts.length == parts.pressure {
            limit
        } else {
            extrapolated_limit
        };
        Recorded {
            propulsion,
            margins: Some(parts),
            limit: Some(limit),
        }
    }
}

/// The engine as a sample records it.
pub(super) struct Recorded {
    pub(super) propulsion: Propulsion,
    pub(super) margins: Option<MarginParts>,
    pub(super) limit: Option<MarginLimit>,
}

/// What drives the vehicle over one step: values at the step's start and their rates over it.
pub(super) struct Held {
    pub(super) thrust: f64,
    pub(super) thrust_moment: f64,
    pub(super) altitude_ref: f64,
    /// d/dt of thrust, thrust moment and altitude reference over the step.
    pub(super) rates: [f64; 3],
    pub(super) elevator_offset: f64,
}

impl Held {
    /// The same, `s` seconds into the step.
    pub(super) fn after(&self, s: f64) -> Held {
        Held {
            thrust: self.thrust + s * self.rates[0],
            thrust_moment: self.thrust_moment + s * self.rates[1],
            altitude_ref: self.altitude_ref + s * self.rates[2],
            rates: self.rates,
            elevator_offset: self.elevator_offset,
        }
    }
}

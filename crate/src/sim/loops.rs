//! The linearised closed loops of a simulation (docs/model.md section 7): the controller, as
//! designed on its design model, closed around each model the time loop flies.
//!
//! The time loop's control law is de = de0 - K_vv (x - x0) - K_vh w + (disturbance), with
//! w' = h_r - h, the elevator acting at once (no actuator state) and clipped at its stop. About
//! trim, off the stop and with the anti-windup inactive, the flown loop is therefore the
//! augmented model of eq. (7) of the flown vehicle, A_aug = [[A, 0], [-C, 0]], b_aug = [b; 0]
//! (states [V, alpha, h, theta, q, w]), closed by u = -K x_aug: the same K on all six states
//! (K_V = 0 when V carries no weight). Broken at the elevator (where the disturbance enters),
//! the loop transfer is L(s) = K (sI - A_aug)^-1 b_aug. The fuel lag is not in this loop: the
//! fuel is commanded open loop, not from the state. Not modelled here: the sampling of the
//! engine between evaluations (a first-order hold of at most 0.2 s in cruise) and the elevator
//! stop.
//!
//! The flown vehicle's A and b are those of [`ThrustView::Coupled`] (engine at the actual
//! alpha, Mach and altitude) or [`ThrustView::Uncoupled`] (intake at trim alpha, thrust moment
//! at trim), whatever the design model was.

use super::run::Simulation;
use super::scenario::Model;
use crate::control::linearize_as;
use crate::control::lqr::{augment, ControllerDesign};
use crate::control::margins::{BrokenLoop, FrequencyResponse, LoopMargins};
use crate::control::ThrustView;
use crate::error::Error;
use crate::numerics::linalg::{self, sort_eigenvalues};
use crate::vehicle::Trim;
use nalgebra::{Complex, DMatrix};

/// Frequencies of [`LoopAnalysis::responses`]: 10^-3 to 10^2 rad/s.
pub const RESPONSE_RANGE_RAD_S: (f64, f64) = (1e-3, 1e2);
/// Points of [`LoopAnalysis::responses`], 60 per decade.
pub const RESPONSE_POINTS: usize = 301;

/// The design model's closed loop and both flown loops.
#[derive(Debug, Clone)]
pub struct LoopAnalysis {
    /// Eigenvalues of A_aug - b_aug K of the design model, all six states (V included: with
    /// K_V = 0 its mode is the design model's own).
    pub design_poles: Vec<Complex<f64>>,
    pub coupled: FlownLoop,
    pub uncoupled: FlownLoop,
    /// With a gain schedule, the same at each design point (its trim, its gains), in the
    /// schedule's order (their own `schedule` empty); empty without one.
    pub schedule: Vec<LoopAnalysis>,
}

/// One flown model's loop and its margins.
#[derive(Debug, Clone)]
pub struct FlownLoop {
    pub model: Model,
    pub broken: BrokenLoop,
    pub margins: LoopMargins,
}

impl Simulation {
    /// The loop of `model` as flown with this simulation's controller, broken at the elevator.
    pub fn flown_loop(&self, model: Model) -> Result<BrokenLoop, Error> {
        self.flown_loop_about(&self.trim, &self.design.controller.gain, model)
            .map_err(|e| e.at_field("initial"))
    }

    /// The loop of `model` about `trim` closed by `gain`, broken at the elevator.
    fn flown_loop_about(
        &self,
        trim: &Trim,
        gain: &[f64; 6],
        model: Model,
    ) -> Result<BrokenLoop, Error> {
        let view = match model {
            Model::Coupled => ThrustView::Coupled,
            Model::Uncoupled => ThrustView::Uncoupled,
        };
        let engine = self.powerplant.prepare()?;
        let lin = linearize_as(&self.vehicle, engine.as_ref(), trim, view)?;
        let (a, b) = augment(&lin);
        let k = DMatrix::from_row_slice(1, 6, gain);
        BrokenLoop::new(a, b, k, "flown loop")
    }

    /// The design poles and both flown loops with their margins, at the initial trim and at
    /// each design point of a gain schedule.
    pub fn loop_analysis(&self) -> Result<LoopAnalysis, Error> {
        let mut analysis = self
            .loop_analysis_about(&self.trim, &self.design)
            .map_err(|e| e.at_field("initial"))?;
        if let Some(schedule) = &self.schedule {
            for (i, p) in schedule.points.iter().enumerate() {
                let at_point = self
                    .loop_analysis_about(&p.trim, &p.design)
                    .map_err(|e| e.at_field(&format!("controller.schedule.mach[{i}]")))?;
                analysis.schedule.push(at_point);
            }
        }
        Ok(analysis)
    }

    fn loop_analysis_about(
        &self,
        trim: &Trim,
        d: &ControllerDesign,
    ) -> Result<LoopAnalysis, Error> {
        let k = DMatrix::from_row_slice(1, 6, &d.controller.gain);
        let mut design_poles = linalg::eigenvalues(
            &(&d.a_aug - &d.b_aug * &k),
            "the design model's closed loop",
        )?;
        sort_eigenvalues(&mut design_poles);
        let flown = |model: Model| -> Result<FlownLoop, Error> {
            let broken = self.flown_loop_about(trim, &d.controller.gain, model)?;
            let margins = broken.margins()?;
            Ok(FlownLoop {
                model,
                broken,
                margins,
            })
        };
        Ok(LoopAnalysis {
            design_poles,
            coupled: flown(Model::Coupled)?,
            uncoupled: flown(Model::Uncoupled)?,
            schedule: Vec::new(),
        })
    }
}

impl LoopAnalysis {
    /// The frequency response of each flown loop (coupled, uncoupled) over
    /// [`RESPONSE_RANGE_RAD_S`].
    pub fn responses(&self) -> Result<(FrequencyResponse, FrequencyResponse), Error> {
        let (lo, hi) = RESPONSE_RANGE_RAD_S;
        Ok((
            self.coupled
                .broken
                .frequency_response(lo, hi, RESPONSE_POINTS)?,
            self.uncoupled
                .broken
                .frequency_response(lo, hi, RESPONSE_POINTS)?,
        ))
    }
}

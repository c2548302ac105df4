//! The coupled time simulation (docs/model.md section 8; coupling in section 4): trim and LQR
//! design at the initial condition, then a fixed-step RK4 march of the vehicle with the engine in
//! the loop.
//!
//! Per step of `dt_s`:
//! 1. the fuel burning now (after the cooling-channel lag) and the altitude reference;
//! 2. a quasi-steady engine evaluation if one is due, carrying the unstart latch from the last
//!    one (the engine's flow settles in milliseconds, the vehicle moves in seconds);
//! 3. the elevator from the LQR law plus any disturbance, clipped at the stop;
//! 4. an RK4 step of [V, alpha, h, theta, q, w], the control law re-evaluated at every stage,
//!    with thrust and thrust moment extrapolated linearly from the last two engine
//!    evaluations and the altitude reference interpolated across the step (a first-order
//!    hold: the error of holding them constant over a step, first order in dt, is gone);
//! 5. events on changes of engine mode and elevator saturation; the run stops, keeping the
//!    columns so far, when the vehicle leaves the inlet table or the flight envelope.
//!
//! The engine is evaluated at every step from a change of the fuel command, the elevator
//! disturbance or the engine's mode on, and while the margin of the started solution nears
//! the unstart (zero) or, unstarted, the restart margin; otherwise as the extrapolation error
//! asks: at each evaluation the difference between the engine's thrust and margin and what
//! the vehicle was given measures it, and the next interval is chosen to keep it within
//! THRUST_TOLERANCE and MARGIN_TOLERANCE, at most MAX_ENGINE_INTERVAL_S. The samples record
//! what the vehicle was given: the thrust, moment and margin on the hold, the rest of the last
//! evaluation. In cruise that is one evaluation in twenty steps, through a fuel transient one
//! per step; docs/speed.md has the figures and the loop's accuracy against one twenty times
//! finer.

use super::result::Run;
use super::scenario::{Model, Scenario};
use crate::control::lqr::{self, ControllerDesign};
use crate::control::{linearize_as, Linearization, ScheduledLaw};
use crate::engine::Powerplant;
use crate::engine::{Profile, ScramjetReport};
use crate::error::Error;
use crate::vehicle::{trim, Trim, TrimKind, TrimRequest, Vehicle};
use nalgebra::Complex;

mod gains;
mod hold;
mod stepper;

use gains::{design_schedule, InitialTrim};

use stepper::Stepper;

/// A scenario made ready to run: trimmed, linearised, controller designed.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub scenario: Scenario,
    pub vehicle: Vehicle,
    pub powerplant: Powerplant,
    pub trim: Trim,
    pub design: ControllerDesign,
    /// The designs of `controller.schedule`, when the scenario has one: the law flown is then
    /// the scheduled one (control::schedule), `design` still the initial trim's.
    pub schedule: Option<ScheduledLaw>,
    /// The eigenvalues of the design model's A.
    pub open_loop_eigenvalues: Vec<Complex<f64>>,
    /// The model the controller was designed on (`controller.design_model`).
    pub design_linearization: Linearization,
}

impl Simulation {
    pub fn new(scenario: &Scenario) -> Result<Simulation, Error> {
        scenario.validate()?;
        let nominal = Vehicle::default();
        let vehicle = Vehicle {
            atmosphere: scenario.air(),
            params: scenario.vehicle_params.apply(&nominal.params),
        };
        let powerplant = Powerplant::new(scenario.engine, &scenario.engine_params)?;
        let init = &scenario.initial;
        let air = vehicle.atmosphere.at(init.altitude_m)?;
        let request = TrimRequest {
            velocity_m_s: init.mach * air.speed_of_sound_m_s,
            altitude_m: init.altitude_m,
            kind: init.trim,
            phi1: init.phi1,
            phi2: init.phi2,
        };
        let engine = powerplant.prepare()?;
        // What fails from here on is still the scenario's doing: each error names the field a
        // user would change (the fuel of a fixed-fuel trim; the operating point of a full one;
        // the weights of a design with no stabilising solution).
        let trim_field = match init.trim {
            TrimKind::FixedFuel => "initial.phi1",
            TrimKind::Full => "initial",
        };
        let trimmed =
            trim(&vehicle, engine.as_ref(), &request).map_err(|e| e.at_field(trim_field))?;
        let lin = linearize_as(
            &vehicle,
            engine.as_ref(),
            &trimmed,
            scenario.controller.design_model.thrust_view(),
        )
        .map_err(|e| e.at_field("initial"))?;
        let design = lqr::design(
            &lin,
            &trimmed,
            &scenario.controller,
            vehicle.params.elevator_limit_rad,
        )
        .map_err(|e| e.at_field("controller"))?;
        let initial = InitialTrim {
            mach: init.mach,
            request: &request,
            trim: &trimmed,
        };
        let schedule = match &scenario.controller.schedule {
            Some(s) => Some(design_schedule(
                s,
                &scenario.controller,
                &vehicle,
                engine.as_ref(),
                &initial,
            )?),
            None => None,
        };
        drop(engine); // (it borrows the powerplant, which the simulation keeps)
        Ok(Simulation {
            scenario: scenario.clone(),
            vehicle,
            powerplant,
            trim: trimmed,
            design,
            schedule,
            open_loop_eigenvalues: lin.eigenvalues(),
            design_linearization: lin,
        })
    }

    /// Checks scenario JSON as far as running it needs, without running it: parse, validate,
    /// trim, linearise and design the controller (about a millisecond). A scenario that
    /// passes runs; a share link is refused here with the field to change, not after.
    pub fn check(scenario_json: &str) -> Result<Scenario, Error> {
        let scenario = Scenario::from_json(scenario_json)?;
        Simulation::new(&scenario)?;
        Ok(scenario)
    }

    /// Every model the scenario's `coupling` asks for.
    pub fn run_all(&self) -> Vec<Run> {
        self.scenario
            .coupling
            .models()
            .into_iter()
            .map(|m| self.run(m))
            .collect()
    }

    pub fn run(&self, model: Model) -> Run {
        Stepper::new(self, model).run()
    }

    /// The engine's full report and axial profile at sample `index` of a run.
    pub fn engine_profile(
        &self,
        run: &Run,
        index: usize,
    ) -> Result<(ScramjetReport, Profile), Error> {
        let input = run.engine_inputs.get(index).ok_or_else(|| {
            Error::invalid(
                "sample",
                format!(
                    "{index} is beyond the run's {} samples",
                    run.engine_inputs.len()
                ),
            )
        })?;
        match &self.powerplant {
            Powerplant::OneD(s) => {
                s.prepare()?
                    .evaluate_with_profile(&input.flight, input.fuel, input.was_unstarted)
            }
            Powerplant::ParkerFit(_) => Err(Error::invalid(
                "engine",
                "the Parker thrust fit has no duct to show; choose the one-d engine",
            )),
        }
    }
}

//! The coupled time simulation (MODEL.md sections 3-4): trim and LQR design at the initial
//! condition, then a fixed-step RK4 march of the vehicle with the engine in the loop.
//!
//! Per step of `dt_s`:
//! 1. the fuel burning now (after the cooling-channel lag) and the altitude reference;
//! 2. one quasi-steady engine evaluation at the step's start, carrying the unstart latch from
//!    the previous step (the engine's flow settles in milliseconds, the vehicle moves in
//!    seconds, so thrust and thrust moment are held over the step);
//! 3. the elevator from the LQR law plus any disturbance, clipped at the stop;
//! 4. an RK4 step of [V, alpha, h, theta, q, w], the control law re-evaluated at every stage;
//! 5. events on changes of engine mode and elevator saturation; the run stops, keeping the
//!    columns so far, when the vehicle leaves the inlet table or the flight envelope.

use super::result::{Columns, EngineInput, Event, EventKind, Run};
use super::scenario::{Model, Scenario};
use super::schedule::{commanded_fuel, elevator_offset_rad, AltitudeReference};
use crate::control::lqr::{self, ControllerDesign};
use crate::control::{linearize, AltitudeController};
use crate::engine::EngineKind;
use crate::engine::{
    FlightCondition, Fuel, FuelLag, Mode, ParkerFit, PreparedScramjet, Profile, Propulsion,
    Scramjet, ScramjetReport, ThrustModel,
};
use crate::error::Error;
use crate::vehicle::{trim, State, Trim, TrimRequest, Vehicle};
use nalgebra::Complex;

/// Angle of attack outside which the aerodynamic fits are not trusted: the run stops.
const ALPHA_ENVELOPE_DEG: (f64, f64) = (-10.0, 20.0);

/// The engine as the time loop drives it.
#[derive(Debug, Clone)]
pub enum Powerplant {
    ParkerFit(ParkerFit),
    OneD(Scramjet),
}

impl Powerplant {
    fn thrust_model(&self) -> &dyn ThrustModel {
        match self {
            Powerplant::ParkerFit(p) => p,
            Powerplant::OneD(s) => s,
        }
    }

    /// The engine ready for the thousands of evaluations of a run.
    fn prepare(&self) -> Result<Engine<'_>, Error> {
        Ok(match self {
            Powerplant::ParkerFit(p) => Engine::ParkerFit(p),
            Powerplant::OneD(s) => Engine::OneD(s.prepare()?),
        })
    }
}

/// A [`Powerplant`] as one run evaluates it: the one-d engine's march grid built once.
enum Engine<'a> {
    ParkerFit(&'a ParkerFit),
    OneD(PreparedScramjet<'a>),
}

impl Engine<'_> {
    /// Propulsion and whether the flight condition lies in the inlet table.
    fn evaluate(&self, input: &EngineInput) -> Result<(Propulsion, bool), Error> {
        match self {
            Engine::ParkerFit(p) => Ok((p.evaluate(&input.flight, input.fuel), true)),
            Engine::OneD(s) => {
                let r = s.evaluate(&input.flight, input.fuel, input.was_unstarted)?;
                Ok((r.propulsion, r.inlet.in_table))
            }
        }
    }
}

/// A scenario made ready to run: trimmed, linearised, controller designed.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub scenario: Scenario,
    pub vehicle: Vehicle,
    pub powerplant: Powerplant,
    pub trim: Trim,
    pub design: ControllerDesign,
    pub open_loop_eigenvalues: Vec<Complex<f64>>,
}

impl Simulation {
    pub fn new(scenario: &Scenario) -> Result<Simulation, Error> {
        scenario.validate()?;
        let vehicle = Vehicle {
            atmosphere: scenario.atmosphere,
            ..Vehicle::default()
        };
        let powerplant = match scenario.engine {
            EngineKind::ParkerFit => Powerplant::ParkerFit(ParkerFit::new(vehicle.params.z_t_m)),
            EngineKind::OneD => Powerplant::OneD(Scramjet::new(scenario.engine_params.clone())?),
        };
        let init = &scenario.initial;
        let air = vehicle.atmosphere.at(init.altitude_m)?;
        let request = TrimRequest {
            velocity_m_s: init.mach * air.speed_of_sound_m_s,
            altitude_m: init.altitude_m,
            kind: init.trim,
            phi1: init.phi1,
            phi2: init.phi2,
        };
        let trimmed = trim(&vehicle, powerplant.thrust_model(), &request)?;
        let lin = linearize(&vehicle, powerplant.thrust_model(), &trimmed)?;
        let design = lqr::design(
            &lin,
            &trimmed,
            &scenario.controller,
            vehicle.params.elevator_limit_rad,
        )?;
        Ok(Simulation {
            scenario: scenario.clone(),
            vehicle,
            powerplant,
            trim: trimmed,
            design,
            open_loop_eigenvalues: lin.eigenvalues(),
        })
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
                s.evaluate_with_profile(&input.flight, input.fuel, input.was_unstarted)
            }
            Powerplant::ParkerFit(_) => Err(Error::invalid(
                "engine",
                "the Parker thrust fit has no duct to show; choose the one-d engine",
            )),
        }
    }
}

/// The state of one run as it marches.
struct Stepper<'a> {
    sim: &'a Simulation,
    engine: Engine<'a>,
    model: Model,
    controller: &'a AltitudeController,
    reference: AltitudeReference,
    x: State,
    /// Integral of the altitude error, m s.
    w: f64,
    lag: FuelLag,
    mode: Mode,
    saturated: bool,
    run: Run,
}

/// What the step holds fixed over its RK4 stages.
struct Held {
    thrust: f64,
    thrust_moment: f64,
    elevator_offset: f64,
    altitude_ref: f64,
}

impl<'a> Stepper<'a> {
    fn new(sim: &'a Simulation, model: Model) -> Self {
        let s = &sim.scenario;
        let x = sim.trim.state;
        let reference = AltitudeReference::new(
            s.altitude_command,
            sim.vehicle.atmosphere,
            x.altitude_m,
            x.velocity_m_s,
            sim.trim.vdot_m_s2,
        )
        .expect("the trim altitude lies in the atmosphere");
        Stepper {
            sim,
            engine: sim
                .powerplant
                .prepare()
                .expect("the engine's parameters were validated with the scenario"),
            model,
            controller: &sim.design.controller,
            reference,
            x,
            w: 0.0,
            lag: FuelLag::new(s.engine_params.fuel_lag_time_constant_s, sim.trim.fuel)
                .expect("validated with the scenario"),
            mode: sim.trim.propulsion.mode,
            saturated: false,
            run: Run {
                model,
                columns: Columns::default(),
                events: Vec::new(),
                stopped: None,
                engine_inputs: Vec::new(),
            },
        }
    }

    fn run(mut self) -> Run {
        let s = &self.sim.scenario;
        let steps = (s.duration_s / s.dt_s).round() as usize;
        let sample_every = ((s.sample_s / s.dt_s).round() as usize).max(1);
        for k in 0..=steps {
            // k dt rounded to the nanosecond, so that times print as the decimals they are
            // (35 x 0.01 is 0.35000000000000003 in binary).
            let t = (k as f64 * s.dt_s * 1e9).round() / 1e9;
            if let Err(reason) = self.step(t, k % sample_every == 0 || k == steps, k < steps) {
                self.stop(t, reason);
                break;
            }
        }
        self.run
    }

    /// Evaluates the engine at time `t`, records a sample if asked, and advances by one step
    /// if asked. An `Err` carries the event that ends the run.
    fn step(&mut self, t: f64, record: bool, advance: bool) -> Result<(), (EventKind, String)> {
        let s = &self.sim.scenario;
        let fuel_cmd = commanded_fuel(self.sim.trim.fuel, &s.fuel_steps, t);
        let fuel = self.lag.effective;
        let altitude_ref = self
            .reference
            .at(t)
            .map_err(|e| (EventKind::LeftEnvelope, e.to_string()))?;
        let input = self.engine_input(fuel)?;
        let (propulsion, in_table) = self
            .engine
            .evaluate(&input)
            .map_err(|e| (EventKind::EngineFailed, e.to_string()))?;
        if !in_table {
            return Err((
                EventKind::LeftInletTable,
                format!(
                    "Mach {:.2}, intake alpha {:.2} deg is outside the inlet table (Mach 4-7, alpha -2..8 deg)",
                    input.flight.mach,
                    input.flight.alpha_rad.to_degrees()
                ),
            ));
        }
        self.note_mode(t, propulsion.mode, propulsion.margin);
        let held = Held {
            thrust: propulsion.thrust_n_per_m,
            thrust_moment: match self.model {
                Model::Coupled => propulsion.thrust_moment_nm_per_m,
                Model::Uncoupled => self.sim.trim.propulsion.thrust_moment_nm_per_m,
            },
            elevator_offset: elevator_offset_rad(&s.elevator_disturbances, t),
            altitude_ref,
        };
        let (elevator, saturated) = self.elevator(&self.x, self.w, &held);
        self.note_saturation(t, saturated);
        if record {
            self.record(t, &held, elevator, fuel_cmd, &propulsion, input)?;
        }
        if advance {
            self.advance(&held)?;
            self.lag.step(fuel_cmd, s.dt_s);
        }
        Ok(())
    }

    fn engine_input(&self, fuel: Fuel) -> Result<EngineInput, (EventKind, String)> {
        let intake_alpha = match self.model {
            Model::Coupled => self.x.alpha_rad,
            Model::Uncoupled => self.sim.trim.state.alpha_rad,
        };
        let flight: FlightCondition = self
            .sim
            .vehicle
            .flight_condition(&self.x, intake_alpha)
            .map_err(|e| (EventKind::LeftEnvelope, e.to_string()))?;
        Ok(EngineInput {
            flight,
            fuel,
            was_unstarted: self.mode == Mode::Unstarted,
        })
    }

    /// The LQR command plus the disturbance, clipped at the stop.
    fn elevator(&self, x: &State, w: f64, held: &Held) -> (f64, bool) {
        let c = self.controller;
        let de = c.unclipped_elevator(x, w) + held.elevator_offset;
        let limit = c.elevator_limit_rad;
        (de.clamp(-limit, limit), de.abs() > limit)
    }

    /// One RK4 step of [x, w] with the engine held.
    fn advance(&mut self, held: &Held) -> Result<(), (EventKind, String)> {
        let dt = self.sim.scenario.dt_s;
        let y0 = augmented(&self.x, self.w);
        let f = |y: &[f64; 6]| self.derivative(y, held);
        let k1 = f(&y0)?;
        let k2 = f(&axpy(&y0, 0.5 * dt, &k1))?;
        let k3 = f(&axpy(&y0, 0.5 * dt, &k2))?;
        let k4 = f(&axpy(&y0, dt, &k3))?;
        let y: [f64; 6] =
            std::array::from_fn(|i| y0[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        self.x = State::from_array([y[0], y[1], y[2], y[3], y[4]]);
        self.w = y[5];
        self.check_envelope()
    }

    fn derivative(&self, y: &[f64; 6], held: &Held) -> Result<[f64; 6], (EventKind, String)> {
        let x = State::from_array([y[0], y[1], y[2], y[3], y[4]]);
        let (elevator, _) = self.elevator(&x, y[5], held);
        let xdot = self
            .sim
            .vehicle
            .derivatives(&x, elevator, held.thrust, held.thrust_moment)
            .map_err(|e| (EventKind::LeftEnvelope, e.to_string()))?;
        let wdot = self.controller.integrator_rate(&x, y[5], held.altitude_ref);
        let d = xdot.to_array();
        Ok([d[0], d[1], d[2], d[3], d[4], wdot])
    }

    fn check_envelope(&self) -> Result<(), (EventKind, String)> {
        let alpha = self.x.alpha_rad.to_degrees();
        let all_finite = self.x.to_array().iter().all(|v| v.is_finite()) && self.w.is_finite();
        if !all_finite {
            return Err((
                EventKind::LeftEnvelope,
                "the state became non-finite".into(),
            ));
        }
        if !(ALPHA_ENVELOPE_DEG.0..=ALPHA_ENVELOPE_DEG.1).contains(&alpha) {
            return Err((
                EventKind::LeftEnvelope,
                format!(
                    "alpha = {alpha:.1} deg left the envelope [{}, {}] deg of the aerodynamic fits",
                    ALPHA_ENVELOPE_DEG.0, ALPHA_ENVELOPE_DEG.1
                ),
            ));
        }
        Ok(())
    }

    fn note_mode(&mut self, t: f64, mode: Mode, margin: Option<f64>) {
        if mode == self.mode {
            return;
        }
        let (kind, detail) = match (self.mode, mode) {
            (_, Mode::Unstarted) => (
                EventKind::Unstart,
                format!("inlet unstarted ({:?} -> unstarted)", self.mode),
            ),
            (Mode::Unstarted, m) => (EventKind::Restart, format!("inlet restarted in {m:?} mode")),
            (from, to) => (
                EventKind::ModeChange,
                format!(
                    "{from:?} -> {to:?}, margin {:.3}",
                    margin.unwrap_or(f64::NAN)
                ),
            ),
        };
        self.run.events.push(Event {
            t_s: t,
            kind,
            detail: detail.to_lowercase(),
        });
        self.mode = mode;
    }

    fn note_saturation(&mut self, t: f64, saturated: bool) {
        if saturated == self.saturated {
            return;
        }
        let limit = self.controller.elevator_limit_rad.to_degrees();
        let (kind, detail) = if saturated {
            (
                EventKind::ElevatorSaturated,
                format!("elevator on its {limit:.0} deg stop"),
            )
        } else {
            (
                EventKind::ElevatorReleased,
                "elevator off its stop".to_string(),
            )
        };
        self.run.events.push(Event {
            t_s: t,
            kind,
            detail,
        });
        self.saturated = saturated;
    }

    fn record(
        &mut self,
        t: f64,
        held: &Held,
        elevator: f64,
        fuel_cmd: Fuel,
        propulsion: &Propulsion,
        input: EngineInput,
    ) -> Result<(), (EventKind, String)> {
        let loads = self
            .sim
            .vehicle
            .loads(&self.x, elevator, held.thrust_moment)
            .map_err(|e| (EventKind::LeftEnvelope, e.to_string()))?;
        let x = &self.x;
        let c = &mut self.run.columns;
        c.t_s.push(t);
        c.mach.push(input.flight.mach);
        c.velocity_m_s.push(x.velocity_m_s);
        c.altitude_m.push(x.altitude_m);
        c.altitude_ref_m.push(held.altitude_ref);
        c.alpha_deg.push(x.alpha_rad.to_degrees());
        c.theta_deg.push(x.theta_rad.to_degrees());
        c.q_deg_s.push(x.q_rad_s.to_degrees());
        c.delta_e_deg.push(elevator.to_degrees());
        c.phi1.push(fuel_cmd.phi1);
        c.phi2.push(fuel_cmd.phi2);
        c.thrust_n_per_m.push(held.thrust);
        c.thrust_moment_nm_per_m.push(held.thrust_moment);
        c.pitch_moment_nm_per_m.push(loads.pitch_moment_nm_per_m);
        c.drag_n_per_m.push(loads.drag_n_per_m);
        c.mdot_air_kg_s_per_m
            .push(propulsion.mdot_air_kg_s_per_m.unwrap_or(f64::NAN));
        c.margin.push(propulsion.margin.unwrap_or(f64::NAN));
        c.mode.push(propulsion.mode);
        c.phi1_effective.push(input.fuel.phi1);
        c.phi2_effective.push(input.fuel.phi2);
        c.intake_alpha_deg.push(input.flight.alpha_rad.to_degrees());
        self.run.engine_inputs.push(input);
        Ok(())
    }

    fn stop(&mut self, t: f64, (kind, detail): (EventKind, String)) {
        self.run.stopped = Some(format!("stopped at t = {t:.2} s: {detail}"));
        self.run.events.push(Event {
            t_s: t,
            kind,
            detail,
        });
    }
}

fn augmented(x: &State, w: f64) -> [f64; 6] {
    let a = x.to_array();
    [a[0], a[1], a[2], a[3], a[4], w]
}

fn axpy(y: &[f64; 6], h: f64, k: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| y[i] + h * k[i])
}

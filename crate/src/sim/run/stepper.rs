//! The march of one run: the state of a run as it steps, the engine evaluated when due, the
//! events and the samples (the module doc of `super` says per step what happens).
//!
//! Over 600 lines because one step's parts (engine hold, protection, reference, control law,
//! recording) are methods on the one `Stepper` whose state they share; hold.rs and gains.rs
//! already hold what stands apart.

use crate::control::{AltitudeController, ScheduledLaw};
use crate::engine::inlet::{TABLE_ALPHA_RANGE_DEG, TABLE_MACH_RANGE};
use crate::engine::isolator::MarginParts;
use crate::engine::{FlightCondition, Fuel, FuelLag, Mode, Propulsion, PropulsionModel};
use crate::sim::protection::{Limiter, Measured, Regulator};
use crate::sim::result::{Columns, EngineInput, Event, EventKind, Run};
use crate::sim::scenario::Model;
use crate::sim::schedule::{commanded_fuel, elevator_offset_rad, AltitudeReference};
use crate::sim::shaping::{ReferenceModel, ShapedStep};
use crate::vehicle::State;

use super::hold::*;
use super::Simulation;
use crate::vehicle::ALPHA_ENVELOPE_DEG;

/// Longest interval between two engine evaluations, s (docs/speed.md gives the loop's accuracy
/// with it against a loop twenty times finer).
const MAX_ENGINE_INTERVAL_S: f64 = 0.2;
/// Error allowed in the extrapolated thrust, relative to the thrust (and at least this many
/// N/m), and in the extrapolated margin, absolute.
const THRUST_TOLERANCE: f64 = 1e-4;
const MARGIN_TOLERANCE: f64 = 1e-3;
/// While the margin (extrapolated to the next evaluation) is below this, the engine is
/// evaluated at every step, so that an unstart is seen at the step it happens.
const MARGIN_GUARD: f64 = 0.02;

/// Fraction of a step before its end at which the altitude reference is taken (its left
/// limit there).
const REFERENCE_INSIDE: f64 = 1e-9;

/// The state of one run as it marches.
pub(super) struct Stepper<'a> {
    sim: &'a Simulation,
    engine: Box<dyn PropulsionModel + 'a>,
    model: Model,
    controller: &'a AltitudeController,
    /// The altitude command and the reference model that shapes it.
    reference: ReferenceModel,
    /// The raw altitude command at the current step (recorded beside the shaped reference).
    altitude_cmd: f64,
    /// The scheduled law, when the scenario has one (control::schedule).
    schedule: Option<&'a ScheduledLaw>,
    x: State,
    /// The controller's state: the integral of the altitude error, m s; with a gain schedule
    /// the unclipped elevator, rad (the velocity form's state).
    w: f64,
    lag: FuelLag,
    mode: Mode,
    saturated: bool,
    /// The last engine evaluation, extrapolated until the next.
    hold: Option<EngineHold>,
    /// Step of the next engine evaluation.
    next_evaluation: usize,
    /// Fuel demand and elevator offset of the previous step (a change is a discontinuity
    /// of the engine's inputs ahead: the interval drops to one step).
    last_inputs: Option<(Fuel, f64)>,
    /// The engine protection's regulator, when the scenario has one (docs/model.md section 11).
    protection: Option<Regulator>,
    /// The limit holding the fuel at the last step.
    limiter: Limiter,
    run: Run,
}

impl<'a> Stepper<'a> {
    pub(super) fn new(sim: &'a Simulation, model: Model) -> Self {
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
        let reference = ReferenceModel::new(s.command_shaping, reference, x.altitude_m);
        Stepper {
            sim,
            engine: sim
                .powerplant
                .prepare()
                .expect("the engine's parameters were validated with the scenario"),
            model,
            controller: &sim.design.controller,
            schedule: sim.schedule.as_ref(),
            reference,
            altitude_cmd: x.altitude_m,
            x,
            w: match sim.schedule {
                Some(_) => sim.trim.delta_e_rad,
                None => 0.0,
            },
            lag: FuelLag::new(s.engine_params.fuel_lag_time_constant_s, sim.trim.fuel)
                .expect("validated with the scenario"),
            mode: sim.trim.propulsion.mode,
            saturated: false,
            hold: None,
            next_evaluation: 0,
            last_inputs: None,
            protection: s
                .engine_protection
                .map(|p| Regulator::new(p, s.engine_params.restart_margin)),
            limiter: Limiter::None,
            run: Run {
                model,
                columns: Columns::default(),
                events: Vec::new(),
                stopped: None,
                engine_inputs: Vec::new(),
                engine_evaluations: 0,
            },
        }
    }

    pub(super) fn run(mut self) -> Run {
        let s = &self.sim.scenario;
        let steps = (s.duration_s / s.dt_s).round() as usize;
        let sample_every = ((s.sample_s / s.dt_s).round() as usize).max(1);
        // k dt rounded to the nanosecond, so that times print as the decimals they are
        // (35 x 0.01 is 0.35000000000000003 in binary).
        let time = |k: usize| (k as f64 * s.dt_s * 1e9).round() / 1e9;
        for k in 0..=steps {
            let t = time(k);
            let record = k % sample_every == 0 || k == steps;
            if let Err(reason) = self.step(k, t, time(k + 1), record, k < steps) {
                self.stop(t, reason);
                break;
            }
        }
        self.run
    }

    /// Step `k` at time `t`: evaluates the engine if it is due, records a sample if asked, and
    /// advances to `t_next` if asked. An `Err` carries the
    /// event that ends the run.
    fn step(
        &mut self,
        k: usize,
        t: f64,
        t_next: f64,
        record: bool,
        advance: bool,
    ) -> Result<(), (EventKind, String)> {
        let s = &self.sim.scenario;
        let demand = commanded_fuel(self.fuel_base()?, &s.fuel_steps, t);
        let elevator_offset = elevator_offset_rad(&s.elevator_disturbances, t);
        let fuel = self.lag.effective;
        // The reference at t and just before the step's end: a step of the command at t_next
        // is seen from the next step on, as it should, not spread over this one.
        let ShapedStep {
            start_m: altitude_ref,
            end_m: altitude_ref_end,
            command_m: altitude_cmd,
        } = self.reference_at(t, t_next, advance)?;
        self.altitude_cmd = altitude_cmd;
        let jump = self
            .last_inputs
            .is_some_and(|last| last != (demand, elevator_offset));
        self.last_inputs = Some((demand, elevator_offset));
        let input = self.engine_input(fuel)?;
        let due = jump
            || k >= self.next_evaluation
            || self.hold.is_none()
            || self.engine.evaluates_every_step()
            || self.protection_due(t);
        if due {
            let e = self
                .engine
                .evaluate_latched(&input.flight, input.fuel, input.was_unstarted)
                .map_err(|e| (EventKind::EngineFailed, e.to_string()))?;
            self.run.engine_evaluations += 1;
            check_inlet_table(&input, e.in_table)?;
            self.note_mode(t, e.propulsion.mode, e.propulsion.margin);
            self.hold_evaluation(k, t, e.propulsion, e.started_margins, jump);
            if let Some(hold) = self.hold.as_mut() {
                hold.tt4_k = e.tt4_k.unwrap_or(f64::NAN);
            }
        } else {
            // Between evaluations the inlet table is still watched at every step.
            let in_table = self
                .engine
                .in_table(&input.flight)
                .map_err(|e| (EventKind::EngineFailed, e.to_string()))?;
            check_inlet_table(&input, in_table)?;
        }
        let hold = self.hold.expect("the first step evaluates the engine");
        let [thrust, thrust_moment, ..] = hold.at(t);
        let dt = s.dt_s;
        let fuel_cmd = self.regulate(t, demand, fuel, &hold, dt);
        let held = Held {
            thrust,
            thrust_moment,
            altitude_ref,
            rates: [
                hold.rates[0],
                hold.rates[1],
                (altitude_ref_end - altitude_ref) / dt,
            ],
            elevator_offset,
        };
        let (elevator, saturated) = self.elevator(&self.x, self.w, &held);
        self.note_saturation(t, saturated);
        if record {
            let recorded = hold.recorded(t);
            let fuel = Commanded {
                demand,
                allowed: fuel_cmd,
                tt4_k: hold.tt4_k,
            };
            self.record(t, &held, elevator, fuel, &recorded, input)?;
        }
        if advance {
            self.advance(&held)?;
            self.lag.step(fuel_cmd, dt);
        }
        Ok(())
    }

    /// Takes an engine evaluation at step k as the new hold, and sets when the next is due:
    /// the error of the extrapolation over the interval just ended (evaluation minus what the
    /// vehicle was given) scales with the interval squared, so the next interval is the last
    /// one times 0.8 / sqrt(error / tolerance), at most doubled, at most
    /// MAX_ENGINE_INTERVAL_S; one step after the first evaluation, a change of mode or of the
    /// scenario's inputs, and while the margin of the started solution, extrapolated to the
    /// next evaluation, nears the unstart (zero) or, unstarted, the restart margin.
    fn hold_evaluation(
        &mut self,
        k: usize,
        t: f64,
        propulsion: Propulsion,
        started_margins: Option<MarginParts>,
        jump: bool,
    ) {
        let thrust_moment = match self.model {
            Model::Coupled => propulsion.thrust_moment_nm_per_m,
            Model::Uncoupled => self.sim.trim.propulsion.thrust_moment_nm_per_m,
        };
        let mut hold = EngineHold {
            t,
            propulsion,
            thrust_moment,
            margins: started_margins.unwrap_or(MarginParts {
                length: 0.0,
                pressure: 0.0,
            }),
            limit: started_margins.map(|m| m.governing().1),
            rates: [0.0; 4],
            tt4_k: f64::NAN,
        };
        let dt = self.sim.scenario.dt_s;
        let mut next = 1;
        if let Some(last) = self
            .hold
            .filter(|h| h.propulsion.mode == propulsion.mode && t > h.t)
        {
            let (now, before, predicted) = (hold.values(), last.values(), last.at(t));
            let span = t - last.t;
            hold.rates = std::array::from_fn(|i| (now[i] - before[i]) / span);
            let thrust_scale = THRUST_TOLERANCE * now[THRUST].abs().max(1.0);
            // The margin's error is the governing one's: the lower part now against the
            // lower part extrapolated.
            let margin_error = (hold.started_margin() - last.margin_at(t)).abs();
            let error = ((now[THRUST] - predicted[THRUST]).abs() / thrust_scale)
                .max(margin_error / MARGIN_TOLERANCE);
            let steps = (span / dt).round().max(1.0);
            let grow = if error > 0.0 {
                (0.8 / error.sqrt()).min(2.0)
            } else {
                2.0
            };
            next = ((steps * grow) as usize).max(1);
        }
        let longest = ((MAX_ENGINE_INTERVAL_S / dt).round() as usize).max(1);
        next = next.min(longest);
        // The margin at the next evaluation, extrapolated, and how far it is then from the
        // threshold of a change of mode.
        let margin_now = hold.started_margin();
        let margin_ahead = hold.margin_at(t + next as f64 * dt);
        let restart_margin = self.sim.scenario.engine_params.restart_margin;
        let to_mode_change = match propulsion.mode {
            Mode::Unstarted => Some(restart_margin - margin_ahead.max(margin_now)),
            _ => started_margins.map(|_| margin_ahead.min(margin_now)),
        };
        if jump || to_mode_change.is_some_and(|d| d < MARGIN_GUARD) {
            next = 1;
        }
        self.hold = Some(hold);
        self.next_evaluation = k + next;
    }

    /// The fuel the valves pass this step: the demand, or what the engine protection
    /// allows (docs/model.md section 11) from the engine's margin and exit temperature on
    /// the hold and the fuel burning; notes the protection's events.
    fn regulate(
        &mut self,
        t: f64,
        demand: Fuel,
        burning: Fuel,
        hold: &EngineHold,
        dt: f64,
    ) -> Fuel {
        let Some(regulator) = self.protection.as_mut() else {
            return demand;
        };
        let measured = Measured {
            margin: hold.margin_at(t),
            tt4_k: hold.tt4_k,
            unstarted: self.mode == Mode::Unstarted,
        };
        let (allowed, limiter) = regulator.allowed(demand, burning, measured, dt);
        self.note_protection(t, limiter);
        allowed
    }

    /// Whether the protection needs the engine evaluated at this step (near a limit, or
    /// regulating), judged on the hold extrapolated to t.
    fn protection_due(&self, t: f64) -> bool {
        match (&self.protection, &self.hold) {
            (Some(regulator), Some(hold)) => {
                regulator.needs_every_step(hold.margin_at(t), hold.tt4_k)
            }
            _ => false,
        }
    }

    fn note_protection(&mut self, t: f64, limiter: Limiter) {
        if limiter == self.limiter {
            return;
        }
        let (kind, detail) = match limiter {
            Limiter::Margin => (EventKind::ProtectionActive, "protection active: margin"),
            Limiter::Temperature => (
                EventKind::ProtectionActive,
                "protection active: temperature",
            ),
            Limiter::None => (EventKind::ProtectionInactive, "protection inactive"),
        };
        self.run.events.push(Event {
            t_s: t,
            kind,
            detail: detail.to_string(),
        });
        self.limiter = limiter;
    }

    fn reference_at(
        &mut self,
        t: f64,
        t_next: f64,
        advance: bool,
    ) -> Result<ShapedStep, (EventKind, String)> {
        let end_query = t_next - REFERENCE_INSIDE * (t_next - t);
        self.reference
            .step(t, t_next, end_query, advance)
            .map_err(|e| (EventKind::LeftEnvelope, e.to_string()))
    }

    /// The demand the fuel steps add to: the schedule's at the flight Mach now, or the
    /// trim's fuel.
    fn fuel_base(&self) -> Result<Fuel, (EventKind, String)> {
        let Some(schedule) = &self.sim.scenario.fuel_schedule else {
            return Ok(self.sim.trim.fuel);
        };
        let flight = self
            .sim
            .vehicle
            .flight_condition(&self.x, self.x.alpha_rad)
            .map_err(|e| (EventKind::LeftEnvelope, e.to_string()))?;
        Ok(schedule.at(flight.mach))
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
        let de = self.unclipped_elevator(x, w) + held.elevator_offset;
        let limit = c.elevator_limit_rad;
        (de.clamp(-limit, limit), de.abs() > limit)
    }

    /// The law's elevator before the stop and the disturbance: eq. (21) of the state and the
    /// integral, or the scheduled law's own state.
    fn unclipped_elevator(&self, x: &State, w: f64) -> f64 {
        match self.schedule {
            Some(_) => w,
            None => self.controller.unclipped_elevator(x, w),
        }
    }

    /// The rate of the controller's state: w' (the integral, frozen by the anti-windup), or
    /// the scheduled law's u' at the flight Mach of `x`.
    fn controller_rate(
        &self,
        x: &State,
        xdot: &State,
        w: f64,
        altitude_ref: f64,
    ) -> Result<f64, (EventKind, String)> {
        let Some(schedule) = self.schedule else {
            return Ok(self.controller.integrator_rate(x, w, altitude_ref));
        };
        let mach = self.flight_mach(x)?;
        let limit = self.controller.elevator_limit_rad;
        Ok(schedule.elevator_rate(mach, xdot, w, altitude_ref - x.altitude_m, limit))
    }

    fn flight_mach(&self, x: &State) -> Result<f64, (EventKind, String)> {
        let air = (self.sim.vehicle.atmosphere.at(x.altitude_m))
            .map_err(|e| (EventKind::LeftEnvelope, e.to_string()))?;
        Ok(x.velocity_m_s / air.speed_of_sound_m_s)
    }

    /// K_h, the gain on altitude in use at flight Mach `mach`.
    fn altitude_gain(&self, mach: f64) -> f64 {
        match self.schedule {
            Some(s) => s.gain_at(mach)[2],
            None => self.controller.gain[2],
        }
    }

    /// One RK4 step of [x, w], thrust, thrust moment and altitude reference following their
    /// rates over the step.
    fn advance(&mut self, held: &Held) -> Result<(), (EventKind, String)> {
        let dt = self.sim.scenario.dt_s;
        let y0 = augmented(&self.x, self.w);
        let (mid, end) = (held.after(0.5 * dt), held.after(dt));
        let k1 = self.derivative(&y0, held)?;
        let k2 = self.derivative(&axpy(&y0, 0.5 * dt, &k1), &mid)?;
        let k3 = self.derivative(&axpy(&y0, 0.5 * dt, &k2), &mid)?;
        let k4 = self.derivative(&axpy(&y0, dt, &k3), &end)?;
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
        let wdot = self.controller_rate(&x, &xdot, y[5], held.altitude_ref)?;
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
        fuel: Commanded,
        recorded: &Recorded,
        input: EngineInput,
    ) -> Result<(), (EventKind, String)> {
        let propulsion = &recorded.propulsion;
        let loads = self
            .sim
            .vehicle
            .loads(&self.x, elevator, held.thrust_moment)
            .map_err(|e| (EventKind::LeftEnvelope, e.to_string()))?;
        let k_h = self.altitude_gain(input.flight.mach);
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
        c.phi1.push(fuel.allowed.phi1);
        c.phi2.push(fuel.allowed.phi2);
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
        c.phi1_demand.push(fuel.demand.phi1);
        c.phi2_demand.push(fuel.demand.phi2);
        c.tt4_k.push(fuel.tt4_k);
        c.protection.push(self.limiter);
        let parts = recorded.margins;
        c.margin_length.push(parts.map_or(f64::NAN, |m| m.length));
        c.margin_pressure
            .push(parts.map_or(f64::NAN, |m| m.pressure));
        c.margin_limit.push(recorded.limit);
        c.altitude_cmd_m.push(self.altitude_cmd);
        c.k_h_rad_per_m.push(k_h);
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

/// The fuel of a sample: the demand, what the protection allowed, and the exit temperature
/// the protection saw.
#[derive(Debug, Clone, Copy)]
struct Commanded {
    demand: Fuel,
    allowed: Fuel,
    tt4_k: f64,
}

fn check_inlet_table(input: &EngineInput, in_table: bool) -> Result<(), (EventKind, String)> {
    if in_table {
        return Ok(());
    }
    Err((
        EventKind::LeftInletTable,
        format!(
            "Mach {:.2}, intake alpha {:.2} deg is outside the inlet table (Mach {}-{}, alpha \
             {}..{} deg)",
            input.flight.mach,
            input.flight.alpha_rad.to_degrees(),
            TABLE_MACH_RANGE.0,
            TABLE_MACH_RANGE.1,
            TABLE_ALPHA_RANGE_DEG.0,
            TABLE_ALPHA_RANGE_DEG.1
        ),
    ))
}

fn augmented(x: &State, w: f64) -> [f64; 6] {
    let a = x.to_array();
    [a[0], a[1], a[2], a[3], a[4], w]
}

fn axpy(y: &[f64; 6], h: f64, k: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| y[i] + h * k[i])
}

//! The one-dimensional dual-mode scramjet (docs/engine.md): inlet table -> isolator and shock
//! train -> combustor (attached, separated core, thermal throats, shocks) -> nozzle -> thrust.
//!
//! One quasi-steady evaluation:
//! 1. The inlet table gives M2 and pt2/pt0; the total enthalpy is conserved; continuity at A2
//!    gives the air mass flow ([`inlet::capture`]).
//! 2. The isolator and the combustor settle on a back pressure p3 ([`dual_mode::solve`]): the
//!    least that lets the flow pass, attached, behind a separated core reattaching onto the
//!    flow through a thermal throat, or with a shock inside the combustor.
//! 3. The shock train holding p3 gives the margin, the distance to unstart: the lower of its
//!    length part 1 - s/L_iso (Waltrup-Billig) and its pressure part, the unused fraction of
//!    the pressure rise up to the normal shock ([`MarginParts`]). The engine unstarts where
//!    the margin falls below 0: the train does not fit, or p3 exceeds what the isolator can
//!    hold.
//! 4. Restart rule (hysteresis): an engine that was unstarted stays unstarted until the
//!    started solution at the current condition has a margin of at least `restart_margin`
//!    (0.3 by default), i.e. until fuel (or flight condition) has moved well back inside the
//!    started region: the margin is 0 at the boundary, so the threshold is a real distance
//!    from it whichever criterion governs.
//!
//! The started solution is computed in every case (its thrust, moment and margin are what
//! trim and linearisation see). An unstarted engine is not resolved by a quasi-1-D model; it
//! is represented by its consequences: the inlet swallows `unstart_capture_fraction` of the
//! air and the engine keeps `unstart_thrust_fraction` of the started solution's thrust.

use super::combustor::field::FuelField;
use super::combustor::{Combustor, FlowPoint, Grid};
use super::dual_mode::{self, Entry, Matched};
use super::flow_ode::Side;
use super::inlet::{self};
use super::isolator::{Isolator, MarginLimit, ShockTrain};
use super::nozzle::{self, Expanded};
use super::params::ScramjetParams;
use super::{
    FlightCondition, Fuel, LoopEvaluation, Mode, Propulsion, PropulsionModel, ThrustModel,
};
use crate::error::Error;
use crate::numerics::math;
use crate::physics::thermo::{Gas, Thermo};
use std::cell::RefCell;
use std::rc::Rc;

/// Largest equivalence ratio accepted per stage.
const MAX_STAGE_PHI: f64 = 2.0;
/// Points used to draw the shock train and the nozzle in a profile.
const PROFILE_POINTS_TRAIN: usize = 12;
const PROFILE_POINTS_NOZZLE: usize = 12;

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scramjet {
    pub params: ScramjetParams,
}

pub use super::report::{
    CombustorSummary, DuctFlow, ExitState, IsolatorEntrance, Profile, ScramjetReport, Stations,
};

/// An engine made ready for many evaluations: its parameters checked, its gas built and the
/// combustor's march grid (stations, and the geometry at every point where the march takes
/// its sources) built once. A time simulation evaluates the same engine at every step; the
/// results are those of [`Scramjet::evaluate`], bit for bit.
#[derive(Debug, Clone)]
pub struct PreparedScramjet<'a> {
    engine: &'a Scramjet,
    grid: Grid,
    thermo: Thermo,
    /// The combustor's fuel field of the last evaluation: what the fuel alone fixes, kept for
    /// the next evaluation at the same fuel (the same numbers, built once).
    fuel_field: RefCell<Option<Rc<FuelField>>>,
}

impl PreparedScramjet<'_> {
    /// One quasi-steady evaluation. `was_unstarted` is the engine's state at the previous step
    /// of a time simulation (false for a single evaluation); see the module doc for the rule.
    pub fn evaluate(
        &self,
        flight: &FlightCondition,
        fuel: Fuel,
        was_unstarted: bool,
    ) -> Result<ScramjetReport, Error> {
        self.evaluate_flight(flight, fuel, was_unstarted, None)
    }

    /// As [`PreparedScramjet::evaluate`], with the axial profile (costs a few times more).
    pub fn evaluate_with_profile(
        &self,
        flight: &FlightCondition,
        fuel: Fuel,
        was_unstarted: bool,
    ) -> Result<(ScramjetReport, Profile), Error> {
        let mut profile = Profile::default();
        let report = self.evaluate_flight(flight, fuel, was_unstarted, Some(&mut profile))?;
        Ok((report, profile))
    }

    /// The component-level entry point: the duct from a given isolator-entrance state (the
    /// paper's validation condition is given this way). The profile is always built.
    pub fn evaluate_duct(
        &self,
        entrance: &IsolatorEntrance,
        fuel: Fuel,
        was_unstarted: bool,
    ) -> Result<(DuctFlow, Profile), Error> {
        check_entrance(entrance)?;
        let gas = self.thermo.air();
        let h_total = gas.enthalpy(entrance.tt_k);
        let mut profile = Profile::default();
        let flow = self.duct_flow(
            entrance.mach,
            entrance.p_pa,
            h_total,
            fuel,
            was_unstarted,
            Some(&mut profile),
        )?;
        Ok((flow, profile))
    }

    /// The engine's parts for one station-2 state, for tests and studies of a component.
    pub fn parts(
        &self,
        entrance: &IsolatorEntrance,
        fuel: Fuel,
    ) -> Result<(Isolator<'_>, Combustor<'_>), Error> {
        check_fuel(fuel)?;
        check_entrance(entrance)?;
        let h_total = self.thermo.air().enthalpy(entrance.tt_k);
        let p = &self.engine.params;
        let isolator = Isolator::new(p, &self.thermo, entrance.mach, entrance.p_pa, h_total)?;
        let combustor =
            Combustor::new(p, &self.thermo, &self.grid, fuel, h_total, isolator.mdot())?;
        Ok((isolator, combustor))
    }

    pub fn thermo(&self) -> &Thermo {
        &self.thermo
    }

    /// The fuel field for this fuel: the last one if its fuel is the same, built otherwise.
    fn fuel_field(&self, fuel: Fuel) -> Rc<FuelField> {
        let mut cached = self.fuel_field.borrow_mut();
        match cached.as_ref() {
            Some(f) if f.fuel() == fuel => f.clone(),
            _ => {
                let f = Rc::new(FuelField::new(
                    &self.engine.params,
                    &self.thermo,
                    &self.grid,
                    fuel,
                ));
                *cached = Some(f.clone());
                f
            }
        }
    }

    fn evaluate_flight(
        &self,
        flight: &FlightCondition,
        fuel: Fuel,
        was_unstarted: bool,
        profile: Option<&mut Profile>,
    ) -> Result<ScramjetReport, Error> {
        let p = &self.engine.params;
        let cap = inlet::capture(flight, p.isolator_height_m, &self.thermo)?;
        let duct = self.duct_flow(
            cap.inlet.m2,
            cap.p2_pa,
            cap.total_enthalpy_j_kg,
            fuel,
            was_unstarted,
            profile,
        )?;
        let started_thrust = self.started_thrust(flight, &duct);
        let started = Propulsion {
            thrust_n_per_m: started_thrust,
            thrust_moment_nm_per_m: p.thrust_moment_arm_m * started_thrust,
            mdot_air_kg_s_per_m: Some(cap.mdot_air_kg_s),
            margin: Some(duct.shock_train.margin),
            mode: duct.started_mode,
        };
        let propulsion = if duct.mode == Mode::Unstarted {
            let thrust = p.unstart_thrust_fraction * started_thrust;
            Propulsion {
                thrust_n_per_m: thrust,
                thrust_moment_nm_per_m: p.thrust_moment_arm_m * thrust,
                mdot_air_kg_s_per_m: Some(duct.mdot_air_kg_s_per_m),
                margin: Some(0.0),
                mode: Mode::Unstarted,
            }
        } else {
            started
        };
        Ok(ScramjetReport {
            propulsion,
            started,
            inlet: cap.inlet,
            capture_area_m2_per_m: cap.free_stream_area_m2,
            capture_area_ratio: cap.free_stream_area_m2 / p.isolator_height_m,
            duct,
        })
    }

    /// Stream-thrust balance along the body axis of the started solution: exit stream thrust
    /// minus the captured air's free-stream momentum (which arrives at alpha to the axis) plus
    /// the pressure term of the exit plane against ambient, per metre of span.
    fn started_thrust(&self, flight: &FlightCondition, duct: &DuctFlow) -> f64 {
        let exit = &duct.exit;
        let air = if duct.mode == Mode::Unstarted {
            duct.mdot_air_kg_s_per_m / self.engine.params.unstart_capture_fraction.max(1e-12)
        } else {
            duct.mdot_air_kg_s_per_m
        };
        duct.exit_mdot_kg_s_per_m * exit.velocity_m_s
            + (exit.p_pa - flight.air.pressure_pa) * exit.area_m2_per_m
            - air * flight.velocity_m_s * math::cos(flight.alpha_rad)
    }

    /// The duct from a station-2 state (total enthalpy h_total, J/kg).
    fn duct_flow(
        &self,
        m2: f64,
        p2: f64,
        h_total: f64,
        fuel: Fuel,
        was_unstarted: bool,
        profile: Option<&mut Profile>,
    ) -> Result<DuctFlow, Error> {
        let p = &self.engine.params;
        check_fuel(fuel)?;
        let isolator = Isolator::new(p, &self.thermo, m2, p2, h_total)?;
        let combustor = Combustor::with_fuel_field(
            p,
            &self.thermo,
            &self.grid,
            self.fuel_field(fuel),
            h_total,
            isolator.mdot(),
        )?;
        let matched = dual_mode::solve(&isolator, &combustor)?;
        let train = matched.shock_train(&isolator, p, p2);
        let restarts = !was_unstarted || train.margin >= p.restart_margin;
        let started = train.holds && restarts;

        let exit4 = combustor.point(&matched.exit, Side::Supersonic);
        let gas4 = combustor.node_station(combustor.nodes().len() - 1).gas;
        let exit_area = exit4.area_m2 * p.nozzle_area_ratio;
        let exit = nozzle::expand(&gas4, &exit4, exit_area, p.nozzle_efficiency)?;
        if let Some(prof) = profile {
            self.draw_isolator(prof, &isolator, &matched, &train);
            self.draw_combustor(prof, &matched.points(&combustor));
            self.draw_nozzle(prof, &gas4, &exit4)?;
        }
        let (entrance, peak_pressure) = matched.entrance_and_peak(&combustor);
        let started_mode = if matched.ram() {
            Mode::Ram
        } else {
            Mode::Scram
        };
        let mode = if started {
            started_mode
        } else {
            Mode::Unstarted
        };
        let spill = if started {
            1.0
        } else {
            p.unstart_capture_fraction
        };
        Ok(DuctFlow {
            mode,
            started_mode,
            margin: if started { train.margin } else { 0.0 },
            mdot_air_kg_s_per_m: isolator.mdot() * spill,
            shock_train: train,
            combustor: CombustorSummary {
                m3: entrance.mach,
                p3_pa: matched.p3_pa,
                core_area_fraction3: entrance.core_area_m2 / entrance.area_m2,
                m4: exit4.mach,
                p4_pa: exit4.p_pa,
                tt4_k: exit4.tt_k,
                gamma4: exit4.gamma,
                peak_pressure_pa: peak_pressure,
                fuel_air_ratio: exit4.mdot_kg_s / isolator.mdot() - 1.0,
            },
            exit: exit_state(&exit, exit_area),
            exit_mdot_kg_s_per_m: exit4.mdot_kg_s,
            stations: self.stations(&matched),
        })
    }

    fn stations(&self, m: &Matched) -> Stations {
        let p = &self.engine.params;
        let x3 = p.combustor_start_m();
        let throats: Vec<f64> = m.throats.iter().map(|t| x3 + t.x).collect();
        Stations {
            isolator_start_m: 0.0,
            isolator_end_m: x3,
            injectors_m: [x3 + p.injector_stations_m[0], x3 + p.injector_stations_m[1]],
            combustor_end_m: p.combustor_end_m(),
            nozzle_exit_m: p.combustor_end_m() + p.nozzle_length_m,
            thermal_throat_m: throats.first().copied(),
            thermal_throats_m: throats,
            reattachment_m: match m.entry {
                Entry::Separated { reattachment_m, .. } => Some(x3 + reattachment_m),
                _ => None,
            },
            combustor_shocks_m: m.shocks.iter().map(|s| x3 + s.x).collect(),
        }
    }

    /// Isolator part of the profile: the attached core up to the train's leading edge, then
    /// the train: the Waltrup-Billig wall pressure and the core that carries the stream thrust
    /// at that pressure, narrowing (and slowing) to the state that leaves the isolator.
    fn draw_isolator(&self, prof: &mut Profile, iso: &Isolator, m: &Matched, train: &ShockTrain) {
        let p = &self.engine.params;
        let in_isolator =
            !matches!(m.entry, Entry::Attached | Entry::CombustorShock) && train.length_m > 0.0;
        let edge = if in_isolator {
            m.delivered.train_start_m
        } else {
            p.isolator_length_m
        };
        let tt = iso
            .gas()
            .temperature_from_enthalpy(iso.h_total(), 1000.0)
            .unwrap_or(f64::NAN);
        let n = PROFILE_POINTS_TRAIN;
        for i in 0..n {
            let c = iso.attached_at(edge * i as f64 / n as f64);
            prof.push(c.x_m, c.p_pa, c.mach, c.t_k, tt, 1.0);
        }
        if !in_isolator {
            return;
        }
        let d = &m.delivered;
        let length = p.isolator_length_m - edge;
        for i in 0..n {
            let s = length * i as f64 / n as f64;
            let (pressure, core) = iso.train_point(d, s);
            if let Some(c) = core {
                prof.push(edge + s, pressure, c.mach, c.t_k, tt, c.area_fraction);
            }
        }
    }

    fn draw_combustor(&self, prof: &mut Profile, points: &[FlowPoint]) {
        let x3 = self.engine.params.combustor_start_m();
        for q in points {
            prof.push(
                x3 + q.x,
                q.p_pa,
                q.mach,
                q.t_k,
                q.tt_k,
                q.core_area_m2 / q.area_m2,
            );
        }
    }

    fn draw_nozzle(&self, prof: &mut Profile, gas: &Gas, exit4: &FlowPoint) -> Result<(), Error> {
        let p = &self.engine.params;
        let x4 = p.combustor_end_m();
        for i in 1..=PROFILE_POINTS_NOZZLE {
            let frac = i as f64 / PROFILE_POINTS_NOZZLE as f64;
            let area = exit4.area_m2 * (1.0 + (p.nozzle_area_ratio - 1.0) * frac);
            let e = nozzle::expand(gas, exit4, area, p.nozzle_efficiency)?;
            prof.push(
                x4 + frac * p.nozzle_length_m,
                e.p_pa,
                e.mach,
                e.t_k,
                exit4.tt_k,
                1.0,
            );
        }
        Ok(())
    }
}

/// The unprepared engine as a thrust model, for a single trim (each call prepares the engine:
/// a run or a query prepares it once, `crate::engine::Powerplant::prepare`).
impl ThrustModel for Scramjet {
    fn propulsion(&self, flight: &FlightCondition, fuel: Fuel) -> Result<Propulsion, Error> {
        self.prepare()?.propulsion(flight, fuel)
    }

    fn check_started(&self, flight: &FlightCondition, fuel: Fuel) -> Result<(), Error> {
        self.prepare()?.check_started(flight, fuel)
    }
}

impl ThrustModel for PreparedScramjet<'_> {
    /// Trim and linearisation see the started solution (no unstart history), which exists on
    /// both sides of the unstart boundary, so that their iterates see a continuous function.
    fn propulsion(&self, flight: &FlightCondition, fuel: Fuel) -> Result<Propulsion, Error> {
        Ok(self.evaluate(flight, fuel, false)?.started)
    }

    fn check_started(&self, flight: &FlightCondition, fuel: Fuel) -> Result<(), Error> {
        let r = self.evaluate(flight, fuel, false)?;
        let train = &r.duct.shock_train;
        if r.propulsion.mode != Mode::Unstarted {
            return Ok(());
        }
        let why = match train.margin_limit {
            MarginLimit::Length => format!(
                "its shock train would be {:.3} m long in a {:.3} m isolator (margin {:.3})",
                train.length_m, self.engine.params.isolator_length_m, train.margin_unclipped
            ),
            MarginLimit::Pressure => format!(
                "the back pressure it needs, p3/p2 = {:.3}, exceeds what the isolator holds \
                 (the normal shock, {:.3}; margin {:.3})",
                train.pressure_ratio, train.pressure_ratio_limit, train.margin_unclipped
            ),
        };
        Err(Error::UnstartedAtOperatingPoint(format!(
            "the engine unstarts at this operating point (phi1 = {}, phi2 = {}, Mach {:.3}, \
             alpha {:.3} deg): {why}",
            fuel.phi1,
            fuel.phi2,
            flight.mach,
            flight.alpha_rad.to_degrees()
        )))
    }
}

impl PropulsionModel for PreparedScramjet<'_> {
    /// The full evaluation with the latch; the started solution's margin decides the mode.
    fn evaluate_latched(
        &self,
        flight: &FlightCondition,
        fuel: Fuel,
        was_unstarted: bool,
    ) -> Result<LoopEvaluation, Error> {
        let r = self.evaluate(flight, fuel, was_unstarted)?;
        Ok(LoopEvaluation {
            propulsion: r.propulsion,
            in_table: r.inlet.in_table,
            started_margins: Some(r.duct.shock_train.parts().clipped()),
            tt4_k: Some(r.duct.combustor.tt4_k),
        })
    }

    fn in_table(&self, flight: &FlightCondition) -> Result<bool, Error> {
        Ok(inlet::inlet_state(flight.mach, flight.alpha_rad)?.in_table)
    }
}

impl Scramjet {
    pub fn new(params: ScramjetParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Scramjet { params })
    }

    /// The engine ready for many evaluations (see [`PreparedScramjet`]).
    pub fn prepare(&self) -> Result<PreparedScramjet<'_>, Error> {
        self.params.validate()?;
        Ok(PreparedScramjet {
            engine: self,
            grid: Grid::new(&self.params),
            thermo: self.params.thermo(),
            fuel_field: RefCell::new(None),
        })
    }
}

fn exit_state(e: &Expanded, area: f64) -> ExitState {
    ExitState {
        mach: e.mach,
        p_pa: e.p_pa,
        t_k: e.t_k,
        velocity_m_s: e.velocity_m_s,
        area_m2_per_m: area,
    }
}

fn check_fuel(fuel: Fuel) -> Result<(), Error> {
    Error::check_range("phi1", fuel.phi1, 0.0, MAX_STAGE_PHI)?;
    Error::check_range("phi2", fuel.phi2, 0.0, MAX_STAGE_PHI)?;
    Ok(())
}

fn check_entrance(e: &IsolatorEntrance) -> Result<(), Error> {
    Error::check_range("isolator entrance Mach", e.mach, 1.05, 10.0)?;
    Error::check_range("isolator entrance pressure, Pa", e.p_pa, 1.0, 1.0e8)?;
    Error::check_range(
        "isolator entrance total temperature, K",
        e.tt_k,
        250.0,
        5000.0,
    )?;
    Ok(())
}

//! The one-dimensional dual-mode scramjet (MODEL.md section 2): inlet table -> isolator and
//! shock train -> combustor march (scram or ram) -> nozzle -> thrust.
//!
//! Mode logic, for one quasi-steady evaluation:
//! 1. The isolator core flow is Fanno flow (friction) from station 2 to 3.
//! 2. Scram mode is tried first: the combustor is marched supersonic from that state. Its
//!    pressure demand on the isolator is the combustor's peak pressure (the common
//!    control-oriented simplification: heat release raises the pressure, separates the wall
//!    flow and sets up a shock train in the isolator, whose effect on the core is neglected).
//! 3. If the supersonic march chokes, the engine is in ram mode: the thermal throat sets a
//!    subsonic combustor entrance, whose static pressure (continuity at the mass flow the inlet
//!    delivers) is the demand p3/p2.
//! 4. The shock train of that demand (Waltrup-Billig) gives the margin 1 - s/L_iso. The engine
//!    unstarts when the train does not fit or p3/p2 exceeds the normal-shock limit at M2.
//! 5. Restart rule (hysteresis): an engine that was unstarted stays unstarted until the
//!    started solution at the current condition has a margin of at least
//!    `restart_margin`, i.e. until fuel (or flight condition) has moved well back from the
//!    unstart point.
//!
//! An unstarted engine is not resolved by a quasi-1-D model; it is represented by its
//! consequences: the inlet swallows `unstart_capture_fraction` of the air and the engine keeps
//! `unstart_thrust_fraction` of the thrust of the started solution at the same condition.

use super::combustor::{Combustor, CombustorFlow, Grid, ScramOutcome};
use super::inlet::{self, InletState};
use super::isolator::{self, ShockTrain, TrainScale};
use super::nozzle::{self, Expanded};
use super::params::ScramjetParams;
use super::{FlightCondition, Fuel, Mode, Propulsion, ThrustModel};
use crate::error::Error;
use crate::gas::{self, Branch};
use serde::Serialize;

/// Largest equivalence ratio accepted per stage.
const MAX_STAGE_PHI: f64 = 2.0;
/// Points used to draw the isolator and the nozzle in a profile.
const PROFILE_POINTS_ISOLATOR: usize = 12;
const PROFILE_POINTS_NOZZLE: usize = 12;

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scramjet {
    pub params: ScramjetParams,
}

/// The state at the isolator entrance: what the component-level entry point takes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IsolatorEntrance {
    pub mach: f64,
    pub p_pa: f64,
    pub tt_k: f64,
}

/// Axial distributions through isolator, combustor and nozzle (x from station 2).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Profile {
    pub x_m: Vec<f64>,
    #[serde(rename = "p_Pa")]
    pub p_pa: Vec<f64>,
    pub mach: Vec<f64>,
    #[serde(rename = "T_K")]
    pub t_k: Vec<f64>,
    #[serde(rename = "Tt_K")]
    pub tt_k: Vec<f64>,
}

impl Profile {
    fn push(&mut self, x: f64, p: f64, mach: f64, t: f64, tt: f64) {
        self.x_m.push(x);
        self.p_pa.push(p);
        self.mach.push(mach);
        self.t_k.push(t);
        self.tt_k.push(tt);
    }
}

/// Axial stations a plot marks, m from the isolator entrance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stations {
    pub isolator_start_m: f64,
    pub isolator_end_m: f64,
    pub injectors_m: [f64; 2],
    pub combustor_end_m: f64,
    pub nozzle_exit_m: f64,
    /// Thermal throat (ram mode only).
    pub thermal_throat_m: Option<f64>,
}

/// Combustor entrance and exit, the two states the rest of the engine sees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CombustorSummary {
    pub m3: f64,
    pub p3_pa: f64,
    pub m4: f64,
    pub p4_pa: f64,
    pub tt4_k: f64,
    pub peak_pressure_pa: f64,
    /// Fuel / air mass ratio that mixed by the combustor exit.
    pub fuel_air_ratio: f64,
}

/// Nozzle exit (station 10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExitState {
    pub mach: f64,
    pub p_pa: f64,
    pub t_k: f64,
    pub velocity_m_s: f64,
    pub area_m2_per_m: f64,
}

/// The internal flow from station 2 on: everything the duct alone determines.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DuctFlow {
    pub mode: Mode,
    /// Margin of the started solution (0 when unstarted).
    pub margin: f64,
    pub mdot_air_kg_s_per_m: f64,
    pub shock_train: ShockTrain,
    pub combustor: CombustorSummary,
    pub exit: ExitState,
    /// Stream thrust at the nozzle exit, mdot V + (p - p_ref) A is formed by the caller.
    pub exit_mdot_kg_s_per_m: f64,
    pub stations: Stations,
}

/// One evaluation for a flight condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScramjetReport {
    pub propulsion: Propulsion,
    pub inlet: InletState,
    /// Free-stream tube of the captured air, A0 = mdot / (rho0 V0), m^2 per m of span.
    pub capture_area_m2_per_m: f64,
    /// A0 / A2: the inlet's contraction, a sanity figure.
    pub capture_area_ratio: f64,
    pub duct: DuctFlow,
}

/// An engine made ready for many evaluations: its parameters checked and the combustor's
/// march grid (stations, and the geometry at every point where the march takes its sources)
/// built once. A time simulation evaluates the same engine at every step; the results are
/// those of [`Scramjet::evaluate`], bit for bit.
#[derive(Debug, Clone)]
pub struct PreparedScramjet<'a> {
    engine: &'a Scramjet,
    grid: Grid,
}

impl PreparedScramjet<'_> {
    /// As [`Scramjet::evaluate`].
    pub fn evaluate(
        &self,
        flight: &FlightCondition,
        fuel: Fuel,
        was_unstarted: bool,
    ) -> Result<ScramjetReport, Error> {
        self.engine
            .evaluate_flight(&self.grid, flight, fuel, was_unstarted, None)
    }

    /// As [`Scramjet::evaluate_with_profile`].
    pub fn evaluate_with_profile(
        &self,
        flight: &FlightCondition,
        fuel: Fuel,
        was_unstarted: bool,
    ) -> Result<(ScramjetReport, Profile), Error> {
        let mut profile = Profile::default();
        let report = self.engine.evaluate_flight(
            &self.grid,
            flight,
            fuel,
            was_unstarted,
            Some(&mut profile),
        )?;
        Ok((report, profile))
    }
}

impl ThrustModel for Scramjet {
    /// Trim and linearisation see a started engine (no unstart history).
    fn propulsion(&self, flight: &FlightCondition, fuel: Fuel) -> Result<Propulsion, Error> {
        Ok(self.evaluate(flight, fuel, false)?.propulsion)
    }
}

impl ThrustModel for PreparedScramjet<'_> {
    /// As for [`Scramjet`], without building the march grid at every call.
    fn propulsion(&self, flight: &FlightCondition, fuel: Fuel) -> Result<Propulsion, Error> {
        Ok(self.evaluate(flight, fuel, false)?.propulsion)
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
        })
    }

    /// One quasi-steady evaluation. `was_unstarted` is the engine's state at the previous step
    /// of a time simulation (false for a single evaluation); see the module doc for the rule.
    pub fn evaluate(
        &self,
        flight: &FlightCondition,
        fuel: Fuel,
        was_unstarted: bool,
    ) -> Result<ScramjetReport, Error> {
        self.prepare()?.evaluate(flight, fuel, was_unstarted)
    }

    /// As [`Scramjet::evaluate`], with the axial profile (costs a few times more).
    pub fn evaluate_with_profile(
        &self,
        flight: &FlightCondition,
        fuel: Fuel,
        was_unstarted: bool,
    ) -> Result<(ScramjetReport, Profile), Error> {
        self.prepare()?
            .evaluate_with_profile(flight, fuel, was_unstarted)
    }

    /// The component-level entry point: the duct from a given isolator-entrance state (the
    /// paper's validation condition is given this way). The profile is always built.
    pub fn evaluate_duct(
        &self,
        entrance: &IsolatorEntrance,
        fuel: Fuel,
        was_unstarted: bool,
    ) -> Result<(DuctFlow, Profile), Error> {
        let prepared = self.prepare()?;
        let mut profile = Profile::default();
        let flow = self.duct_flow(
            &prepared.grid,
            entrance,
            fuel,
            was_unstarted,
            Some(&mut profile),
        )?;
        Ok((flow, profile))
    }

    fn evaluate_flight(
        &self,
        grid: &Grid,
        flight: &FlightCondition,
        fuel: Fuel,
        was_unstarted: bool,
        profile: Option<&mut Profile>,
    ) -> Result<ScramjetReport, Error> {
        let p = &self.params;
        let cap = inlet::capture(flight, p.isolator_height_m, p.gamma, p.gas_constant_j_kg_k)?;
        let entrance = IsolatorEntrance {
            mach: cap.inlet.m2,
            p_pa: cap.p2_pa,
            tt_k: cap.total_temperature_k,
        };
        let duct = self.duct_flow(grid, &entrance, fuel, was_unstarted, profile)?;
        let thrust = self.thrust(flight, &duct);
        let propulsion = Propulsion {
            thrust_n_per_m: thrust,
            thrust_moment_nm_per_m: p.thrust_moment_arm_m * thrust,
            mdot_air_kg_s_per_m: Some(duct.mdot_air_kg_s_per_m),
            margin: Some(duct.margin),
            mode: duct.mode,
        };
        Ok(ScramjetReport {
            propulsion,
            inlet: cap.inlet,
            capture_area_m2_per_m: cap.free_stream_area_m2,
            capture_area_ratio: cap.free_stream_area_m2 / p.isolator_height_m,
            duct,
        })
    }

    /// Stream-thrust balance along the body axis: exit stream thrust minus the captured air's
    /// free-stream momentum (which arrives at alpha to the axis) plus the pressure term of the
    /// exit plane against ambient, per metre of span.
    fn thrust(&self, flight: &FlightCondition, duct: &DuctFlow) -> f64 {
        let exit = &duct.exit;
        let started = duct.exit_mdot_kg_s_per_m * exit.velocity_m_s
            + (exit.p_pa - flight.air.pressure_pa) * exit.area_m2_per_m
            - self.started_air(duct) * flight.velocity_m_s * flight.alpha_rad.cos();
        if duct.mode == Mode::Unstarted {
            self.params.unstart_thrust_fraction * started
        } else {
            started
        }
    }

    /// Air mass flow of the started solution (undoing the unstart spill).
    fn started_air(&self, duct: &DuctFlow) -> f64 {
        if duct.mode == Mode::Unstarted {
            duct.mdot_air_kg_s_per_m / self.params.unstart_capture_fraction.max(1e-12)
        } else {
            duct.mdot_air_kg_s_per_m
        }
    }

    /// The duct on a grid built for these parameters (which [`Scramjet::prepare`] checked).
    fn duct_flow(
        &self,
        grid: &Grid,
        entrance: &IsolatorEntrance,
        fuel: Fuel,
        was_unstarted: bool,
        profile: Option<&mut Profile>,
    ) -> Result<DuctFlow, Error> {
        let p = &self.params;
        check_fuel(fuel)?;
        check_entrance(entrance)?;
        let g = p.gamma;
        let r = p.gas_constant_j_kg_k;
        let (m2, p2, tt2) = (entrance.mach, entrance.p_pa, entrance.tt_k);
        let t2 = tt2 * gas::t_over_tt(g, m2);
        let area2 = p.isolator_height_m;
        let mdot = p2 * area2 * m2 * (g / (r * t2)).sqrt();

        let (m3, p3) = self.isolator_core(m2, p2)?;
        let combustor = Combustor::with_grid(p, grid, fuel, tt2);
        let keep = profile.is_some();
        let flow = match combustor.scram(mdot, m3, p3, keep) {
            ScramOutcome::Passed(flow) => flow,
            ScramOutcome::Choked(entry) => combustor.ram(mdot, &entry, keep)?,
        };
        let (demand, train_end) = match (&flow.shock, flow.ram) {
            (Some(s), _) => (s.p_after_pa / s.p_before_pa, p.isolator_length_m + s.x),
            (None, true) => (flow.entrance.p_pa / p2, p.isolator_length_m),
            (None, false) => (flow.peak_pressure_pa / p2, p.isolator_length_m),
        };
        let scale = self.train_scale(m2, p2, t2);
        let train = isolator::shock_train(g, &scale, p.isolator_length_m, demand, train_end);
        let restarts = !was_unstarted || train.margin >= p.restart_margin;
        let started = train.holds && restarts;

        let nozzle_gas = nozzle::Gas { gamma: g, r };
        let exit_area = flow.exit.area_m2 * p.nozzle_area_ratio;
        let exit = nozzle::expand(nozzle_gas, &flow.exit, exit_area, p.nozzle_efficiency)?;
        if let Some(prof) = profile {
            self.draw_isolator(prof, entrance, mdot, &train, &flow)?;
            self.draw_combustor(prof, &flow);
            self.draw_nozzle(prof, &flow, nozzle_gas)?;
        }
        let stations = self.stations(flow.throat_m);
        let (mode, margin, spill) = match (started, flow.ram) {
            (false, _) => (Mode::Unstarted, 0.0, p.unstart_capture_fraction),
            (true, true) => (Mode::Ram, train.margin, 1.0),
            (true, false) => (Mode::Scram, train.margin, 1.0),
        };
        Ok(DuctFlow {
            mode,
            margin,
            mdot_air_kg_s_per_m: mdot * spill,
            shock_train: train,
            combustor: summary(&flow),
            exit: exit_state(&exit, exit_area),
            exit_mdot_kg_s_per_m: flow.exit.mdot_kg_s,
            stations,
        })
    }

    /// Fanno flow through the isolator core: Mach and pressure at station 3.
    fn isolator_core(&self, m2: f64, p2: f64) -> Result<(f64, f64), Error> {
        let p = &self.params;
        let g = p.gamma;
        let friction =
            4.0 * p.skin_friction_coefficient * p.isolator_length_m / (2.0 * p.isolator_height_m);
        let inlet = gas::fanno(g, m2);
        let remaining = inlet.four_cf_l_d - friction;
        if remaining <= 0.0 {
            return Err(Error::Infeasible(format!(
                "the isolator core chokes by friction (4 cf L/D = {friction:.3} exceeds the \
                 {:.3} that M2 = {m2:.2} allows)",
                inlet.four_cf_l_d
            )));
        }
        let m3 = match isolator::fanno_supersonic_mach(g, remaining, m2) {
            Some(m3) => m3,
            None => gas::fanno_mach_from_friction(g, remaining, Branch::Supersonic)?,
        };
        Ok((m3, p2 * gas::fanno(g, m3).p_pstar / inlet.p_pstar))
    }

    /// Boundary-layer scale of the Waltrup-Billig correlation at station 2.
    fn train_scale(&self, m2: f64, p2: f64, t2: f64) -> TrainScale {
        let p = &self.params;
        let (g, r) = (p.gamma, p.gas_constant_j_kg_k);
        let rho = p2 / (r * t2);
        let v = m2 * (g * r * t2).sqrt();
        TrainScale {
            m2,
            height_m: p.isolator_height_m,
            momentum_thickness_m: p.momentum_thickness_m,
            re_theta: rho * v * p.momentum_thickness_m / gas::sutherland_viscosity(t2),
        }
    }

    fn stations(&self, throat: Option<f64>) -> Stations {
        let p = &self.params;
        let x3 = p.combustor_start_m();
        Stations {
            isolator_start_m: 0.0,
            isolator_end_m: x3,
            injectors_m: [x3 + p.injector_stations_m[0], x3 + p.injector_stations_m[1]],
            combustor_end_m: p.combustor_end_m(),
            nozzle_exit_m: p.combustor_end_m() + p.nozzle_length_m,
            thermal_throat_m: throat.map(|x| x3 + x),
        }
    }

    /// Isolator part of the profile: the Fanno core; in ram mode the shock train from its
    /// leading edge to the subsonic combustor entrance, with the Waltrup-Billig wall-pressure
    /// distribution and the Mach number that continuity gives at that pressure. In scram mode
    /// the train lives in the separated wall flow and the core is drawn unchanged (the
    /// simplification of the pressure demand, see the module doc).
    fn draw_isolator(
        &self,
        prof: &mut Profile,
        entrance: &IsolatorEntrance,
        mdot: f64,
        train: &ShockTrain,
        flow: &CombustorFlow,
    ) -> Result<(), Error> {
        let p = &self.params;
        let g = p.gamma;
        let train_in_isolator = flow.ram && flow.shock.is_none();
        let core_end = if train_in_isolator {
            train.start_m
        } else {
            p.isolator_length_m
        };
        let fanno2 = gas::fanno(g, entrance.mach);
        let friction_per_m = 4.0 * p.skin_friction_coefficient / (2.0 * p.isolator_height_m);
        let n = PROFILE_POINTS_ISOLATOR;
        for i in 0..n {
            let x = core_end * i as f64 / n as f64;
            let fld = fanno2.four_cf_l_d - friction_per_m * x;
            let m = gas::fanno_mach_from_friction(g, fld, Branch::Supersonic)?;
            let pr = gas::fanno(g, m).p_pstar / fanno2.p_pstar;
            let t = entrance.tt_k * gas::t_over_tt(g, m);
            prof.push(x, entrance.p_pa * pr, m, t, entrance.tt_k);
        }
        if !train_in_isolator {
            return Ok(());
        }
        let scale = self.train_scale(
            entrance.mach,
            entrance.p_pa,
            entrance.tt_k * gas::t_over_tt(g, entrance.mach),
        );
        let length = p.isolator_length_m - train.start_m;
        let p_start = *prof.p_pa.last().unwrap_or(&entrance.p_pa);
        let p_end = flow.entrance.p_pa;
        for i in 0..n {
            let s = length * i as f64 / n as f64;
            let rise = (scale.pressure_ratio_at(s) - 1.0) / (train.pressure_ratio - 1.0).max(1e-12);
            let pressure = p_start + (p_end - p_start) * rise.clamp(0.0, 1.0);
            let m = mach_from_continuity(
                g,
                p.gas_constant_j_kg_k,
                mdot,
                entrance.tt_k,
                pressure,
                p.isolator_height_m,
            );
            let t = entrance.tt_k * gas::t_over_tt(g, m);
            prof.push(train.start_m + s, pressure, m, t, entrance.tt_k);
        }
        Ok(())
    }

    fn draw_combustor(&self, prof: &mut Profile, flow: &CombustorFlow) {
        let x3 = self.params.combustor_start_m();
        for pt in &flow.points {
            prof.push(x3 + pt.x, pt.p_pa, pt.mach, pt.t_k, pt.tt_k);
        }
    }

    fn draw_nozzle(
        &self,
        prof: &mut Profile,
        flow: &CombustorFlow,
        gas: nozzle::Gas,
    ) -> Result<(), Error> {
        let p = &self.params;
        let x4 = p.combustor_end_m();
        let a4 = flow.exit.area_m2;
        for i in 1..=PROFILE_POINTS_NOZZLE {
            let frac = i as f64 / PROFILE_POINTS_NOZZLE as f64;
            let area = a4 * (1.0 + (p.nozzle_area_ratio - 1.0) * frac);
            let e = nozzle::expand(gas, &flow.exit, area, p.nozzle_efficiency)?;
            prof.push(
                x4 + frac * p.nozzle_length_m,
                e.p_pa,
                e.mach,
                e.t_k,
                flow.exit.tt_k,
            );
        }
        Ok(())
    }
}

/// Mach number of a uniform flow of given mass flow, total temperature and static pressure
/// through an area: M sqrt(psi) = mdot sqrt(R Tt / g) / (p A), solved for M^2 (unique).
pub fn mach_from_continuity(g: f64, r: f64, mdot: f64, tt: f64, p: f64, area: f64) -> f64 {
    let c = mdot * (r * tt / g).sqrt() / (p * area);
    let k = 0.5 * (g - 1.0);
    // k u^2 + u - c^2 = 0.
    (((1.0 + 4.0 * k * c * c).sqrt() - 1.0) / (2.0 * k)).sqrt()
}

fn summary(flow: &CombustorFlow) -> CombustorSummary {
    let e = &flow.entrance;
    let x = &flow.exit;
    CombustorSummary {
        m3: e.mach,
        p3_pa: e.p_pa,
        m4: x.mach,
        p4_pa: x.p_pa,
        tt4_k: x.tt_k,
        peak_pressure_pa: flow.peak_pressure_pa,
        fuel_air_ratio: x.mdot_kg_s / e.mdot_kg_s - 1.0,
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
        100.0,
        5000.0,
    )?;
    Ok(())
}

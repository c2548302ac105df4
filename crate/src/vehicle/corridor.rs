//! The flight corridor: over flight Mach and dynamic pressure (or altitude), where the vehicle
//! trims under a flight law, why it does not where it does not, and how much acceleration the
//! engine has left there with its margin kept at least `margin_min`.
//!
//! Every cell is one trim of [`super::trim`], the one `aeroprop trim` solves, with the
//! vehicle's limits checked afterwards and named by a typed [`Reason`]: the trim is solved on
//! the engine's started solution with the elevator unbounded, then the elevator, the
//! aerodynamic fits' alpha, the inlet table and the engine's start are checked in that order.
//! A trim the solver cannot find is `no-trim`, with the solver's words as `detail`.
//!
//! The largest acceleration: fixed-fuel trims (alpha and elevator re-solved at the cell's speed
//! and altitude) over phi1 in `[0, phi1_max]`; a coarse scan finds the richest feasible phi1 of
//! the scan, and a bisection the edge above it where the trim stops being feasible (the margin
//! falls below `margin_min`, the engine unstarts, the elevator or alpha leaves its range).
//! The acceleration grows with fuel while the engine is started (the thrust does), so that
//! edge is the maximum; a scanned point that accelerates more is kept instead (`peak`).
//!
//! The boundaries between trimmable and untrimmable neighbours are bisected along the axis that
//! joins them, as the operability map's unstart boundary is bisected in phi1: as sharp as the
//! trim itself, not read off the grid.
//!
//! Over 600 lines because the cell's trim, its largest-acceleration search and the boundaries'
//! bisection all work through the one private `Trimmer` and its request; a fifth of the file
//! is the types of the answer.

use super::dynamics::Vehicle;
use super::trim::{trim, Trim, TrimKind, TrimRequest};
use super::ALPHA_ENVELOPE_DEG;
use crate::engine::inlet::TABLE_MACH_RANGE;
use crate::engine::isolator::MarginLimit;
use crate::engine::{
    FlightCondition, Fuel, LoopEvaluation, Mode, Powerplant, Propulsion, PropulsionModel,
    ThrustModel,
};
use crate::error::Error;
use crate::numerics::math;
use crate::numerics::roots::{self, Tolerance};
use crate::physics::atmosphere::{Air, MAX_ALTITUDE_M};
use serde::{Deserialize, Serialize};

/// An evenly spaced axis, `count` points from `start` to `end`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CorridorAxis {
    pub start: f64,
    pub end: f64,
    pub count: usize,
}

impl CorridorAxis {
    pub fn values(&self) -> Vec<f64> {
        if self.count == 1 {
            return vec![self.start];
        }
        let step = (self.end - self.start) / (self.count - 1) as f64;
        (0..self.count)
            .map(|i| self.start + step * i as f64)
            .collect()
    }
}

/// The corridor's second axis: dynamic pressure (each cell's altitude is the one where the
/// flight Mach gives that pressure) or altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeightAxis {
    DynamicPressure(CorridorAxis),
    Altitude(CorridorAxis),
}

/// What each cell is trimmed for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FlightLaw {
    /// Level, unaccelerated flight: phi1, alpha and the elevator solved.
    Level,
    /// A given stage-1 fuel: alpha and the elevator solved, the acceleration what it is.
    FixedFuel { phi1: f64 },
    /// Level flight accelerating at a given rate: phi1, alpha and the elevator solved.
    Acceleration { vdot_m_s2: f64 },
}

/// What to map, its fields checked by the caller (the api's query).
#[derive(Debug, Clone)]
pub struct CorridorRequest {
    pub mach: CorridorAxis,
    pub height: HeightAxis,
    pub law: FlightLaw,
    pub phi2: f64,
    /// The margin the largest acceleration keeps (0 to 1).
    pub margin_min: f64,
    /// The richest stage-1 fuel the largest acceleration may burn.
    pub phi1_max: f64,
    pub vehicle: Vehicle,
    pub engine: Powerplant,
}

/// Why a cell does not trim, or what bounds its largest acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reason {
    /// The trim solver found no trim (see the cell's `detail`).
    NoTrim,
    /// No level trim: even the richest stage-1 fuel the engine takes (phi1 = 2) leaves the
    /// vehicle decelerating (its fixed-fuel trim there); `detail` has the solver's words.
    InsufficientThrust,
    /// The trim's elevator lies beyond its stop.
    ElevatorLimit,
    /// The trim's alpha lies outside the aerodynamic fits (`ALPHA_ENVELOPE_DEG`).
    AlphaOutsideFits,
    /// The trim's alpha (or the flight Mach) lies outside the inlet's CFD table.
    AlphaOutsideInletTable,
    /// The engine is unstarted at the trim.
    Unstarted,
    /// The largest acceleration only: a richer phi1 leaves the margin below `margin_min`.
    Margin,
    /// The largest acceleration only: phi1 reached `phi1_max` with every limit met.
    FuelCap,
    /// The largest acceleration only: it is largest at a leaner phi1 than the feasible edge.
    Peak,
}

/// One cell: the point, the trim (absent where none converged) and what bounds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorridorCell {
    pub mach: f64,
    pub altitude_m: f64,
    pub q_pa: f64,
    pub velocity_m_s: f64,
    pub trimmable: bool,
    /// The first of `reasons`, when the cell does not trim.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<Reason>,
    /// Every reason that applies, in the order they are checked.
    pub reasons: Vec<Reason>,
    /// The solver's own words for `no-trim`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detail: Option<String>,
    pub phi1: Option<f64>,
    pub alpha_deg: Option<f64>,
    pub delta_e_deg: Option<f64>,
    /// The trim's acceleration along the flight path: 0 for level flight, the given one for an
    /// accelerating law, what the fuel gives for a fixed-fuel law.
    pub vdot_m_s2: Option<f64>,
    /// The engine's margin at the trim (0 when unstarted; null for the Parker fit).
    pub margin: Option<f64>,
    /// Which of the margin's parts governs (that of the started solution, unstarted too).
    pub margin_limit: Option<MarginLimit>,
    pub mode: Option<Mode>,
    /// Combustor-exit total temperature, K (null for the Parker fit).
    pub tt4_k: Option<f64>,
    /// The largest acceleration of a fixed-fuel trim with every limit met and the margin at
    /// least `margin_min`; null where no phi1 in `[0, phi1_max]` meets them.
    pub max_accel_m_s2: Option<f64>,
    /// The phi1 that gives it.
    pub max_accel_phi1: Option<f64>,
    /// What a richer phi1 would break (`margin`, `unstarted`, `elevator-limit`, ...),
    /// `fuel-cap` or `peak`; the reason of the leanest phi1 where none is feasible.
    pub max_accel_bound: Option<Reason>,
}

/// The axis a boundary point was bisected along.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryAlong {
    Mach,
    QPa,
    AltitudeM,
}

/// A point of the boundary between trimmable and untrimmable neighbours, bisected along one
/// axis between the cells `from` and `to` (`[i, j]`, as `cells[i][j]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorridorBoundary {
    pub along: BoundaryAlong,
    pub from: [usize; 2],
    pub to: [usize; 2],
    /// The midpoint of the last bracket.
    pub mach: f64,
    pub altitude_m: f64,
    pub q_pa: f64,
    /// The last bracket on the `along` axis: its trimmable end, then its untrimmable end.
    pub trimmable_at: f64,
    pub untrimmable_at: f64,
    /// Why the untrimmable end does not trim.
    pub reason: Reason,
}

/// The corridor: `cells[i][j]` at height `i` (dynamic pressure or altitude) and Mach `j`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Corridor {
    pub mach: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub q_pa: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub altitude_m: Option<Vec<f64>>,
    pub cells: Vec<Vec<CorridorCell>>,
    pub boundaries: Vec<CorridorBoundary>,
}

/// Bisection tolerances: phi1 as the operability map's boundary (1e-4), Mach 1e-4, dynamic
/// pressure 1e-4 relative, altitude 0.5 m.
pub const PHI1_TOLERANCE: Tolerance = Tolerance::new(0.0, 1e-4, 60);
pub const MACH_TOLERANCE: Tolerance = Tolerance::new(0.0, 1e-4, 60);
pub const Q_TOLERANCE: Tolerance = Tolerance::new(1e-4, 0.0, 60);
pub const ALTITUDE_TOLERANCE: Tolerance = Tolerance::new(0.0, 0.5, 60);
/// The richest stage-1 fuel the engine takes (and trim solves for).
const MAX_PHI1: f64 = 2.0;
/// The phi1 values the largest acceleration's scan starts from, as fractions of `phi1_max`.
const SCAN_POINTS: usize = 5;
/// The accelerating law's phi1: converged to this step of its secant iteration.
const ACCEL_PHI1_TOLERANCE: Tolerance = Tolerance::new(0.0, 1e-10, 40);

/// A flight condition of the corridor: Mach, altitude and what follows from them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorridorPoint {
    pub mach: f64,
    pub altitude_m: f64,
    pub q_pa: f64,
    pub velocity_m_s: f64,
}

impl CorridorPoint {
    /// Flight Mach `mach` at `altitude_m`.
    pub fn at_altitude(air: &Air, mach: f64, altitude_m: f64) -> Result<CorridorPoint, Error> {
        let state = air.at(altitude_m)?;
        let velocity_m_s = mach * state.speed_of_sound_m_s;
        Ok(CorridorPoint {
            mach,
            altitude_m,
            q_pa: 0.5 * state.density_kg_m3 * velocity_m_s * velocity_m_s,
            velocity_m_s,
        })
    }

    /// Flight Mach `mach` at the altitude where the dynamic pressure is `q_pa` (it falls with
    /// altitude at a given Mach; solved on its logarithm, to 1 mm). The reported `q_pa` is the
    /// one asked for.
    pub fn at_dynamic_pressure(air: &Air, mach: f64, q_pa: f64) -> Result<CorridorPoint, Error> {
        let log_q_at = |h: f64| {
            CorridorPoint::at_altitude(air, mach, h).map_or(f64::NAN, |p| math::ln(p.q_pa / q_pa))
        };
        let (low, high) = (log_q_at(0.0), log_q_at(MAX_ALTITUDE_M));
        if !(low >= 0.0 && high <= 0.0) {
            return Err(Error::invalid(
                "q_pa",
                format!("{q_pa} Pa is not reached at Mach {mach} between 0 and {MAX_ALTITUDE_M} m"),
            ));
        }
        let tolerance = Tolerance::new(0.0, 1e-3, 200);
        let altitude_m = roots::bracketed_root_with(
            log_q_at,
            (0.0, low),
            (MAX_ALTITUDE_M, high),
            tolerance,
            "the altitude of a dynamic pressure",
        )?;
        Ok(CorridorPoint {
            q_pa,
            ..CorridorPoint::at_altitude(air, mach, altitude_m)?
        })
    }
}

/// The trim at one point under one law and what its limits say.
#[derive(Debug, Clone, PartialEq)]
struct Evaluation {
    trim: Option<Trim>,
    engine: Option<LoopEvaluation>,
    reasons: Vec<Reason>,
    detail: Option<String>,
}

impl Evaluation {
    fn failed(e: Error) -> Evaluation {
        Evaluation {
            trim: None,
            engine: None,
            reasons: vec![Reason::NoTrim],
            detail: Some(e.to_string()),
        }
    }

    fn trimmable(&self) -> bool {
        self.reasons.is_empty()
    }

    fn margin(&self) -> Option<f64> {
        self.engine.and_then(|e| e.propulsion.margin)
    }

    /// Trimmable with the margin at least `margin_min` (a model without one: trimmable).
    fn keeps_margin(&self, margin_min: f64) -> bool {
        self.trimmable() && self.margin().is_none_or(|m| m >= margin_min)
    }

    /// What stops a richer fuel: the first reason, or the margin.
    fn bound(&self) -> Reason {
        self.reasons.first().copied().unwrap_or(Reason::Margin)
    }

    fn vdot(&self) -> Option<f64> {
        self.trim.map(|t| t.vdot_m_s2)
    }
}

/// The engine as trim sees it here: the started solution, never refused for an unstart (the
/// corridor checks the start itself, so that an unstarted cell still has its trim).
struct StartedSolution<'a>(&'a dyn PropulsionModel);

impl ThrustModel for StartedSolution<'_> {
    fn propulsion(&self, flight: &FlightCondition, fuel: Fuel) -> Result<Propulsion, Error> {
        self.0.propulsion(flight, fuel)
    }
}

/// The vehicle and engine every trim of a corridor uses.
struct Trimmer<'a> {
    /// The vehicle with its elevator unbounded: the stop is checked after the trim.
    free_elevator: Vehicle,
    elevator_limit_rad: f64,
    engine: &'a dyn PropulsionModel,
    phi2: f64,
}

impl<'a> Trimmer<'a> {
    fn new(vehicle: &Vehicle, engine: &'a dyn PropulsionModel, phi2: f64) -> Trimmer<'a> {
        let mut free_elevator = *vehicle;
        free_elevator.params.elevator_limit_rad = f64::INFINITY;
        Trimmer {
            free_elevator,
            elevator_limit_rad: vehicle.params.elevator_limit_rad,
            engine,
            phi2,
        }
    }

    fn under(&self, point: &CorridorPoint, law: FlightLaw) -> Evaluation {
        match law {
            FlightLaw::Level => self.trimmed(point, TrimKind::Full, 0.3),
            FlightLaw::FixedFuel { phi1 } => self.trimmed(point, TrimKind::FixedFuel, phi1),
            FlightLaw::Acceleration { vdot_m_s2 } => self.accelerating(point, vdot_m_s2),
        }
    }

    /// The trim `aeroprop trim` solves (phi1 the guess of a full trim), then its limits.
    fn trimmed(&self, point: &CorridorPoint, kind: TrimKind, phi1: f64) -> Evaluation {
        let request = TrimRequest {
            velocity_m_s: point.velocity_m_s,
            altitude_m: point.altitude_m,
            kind,
            phi1,
            phi2: self.phi2,
        };
        let engine = StartedSolution(self.engine);
        match trim(&self.free_elevator, &engine, &request) {
            Ok(t) => self.checked(t),
            Err(e) if kind == TrimKind::Full && self.decelerates_at_full_fuel(point) => {
                Evaluation {
                    reasons: vec![Reason::InsufficientThrust],
                    ..Evaluation::failed(e)
                }
            }
            Err(e) => Evaluation::failed(e),
        }
    }

    /// Whether the fixed-fuel trim at the engine's richest phi1 still decelerates.
    fn decelerates_at_full_fuel(&self, point: &CorridorPoint) -> bool {
        self.trimmed(point, TrimKind::FixedFuel, MAX_PHI1)
            .vdot()
            .is_some_and(|v| v < 0.0)
    }

    /// The fixed-fuel trim whose acceleration is `vdot_m_s2`: its phi1 by the secant method.
    fn accelerating(&self, point: &CorridorPoint, vdot_m_s2: f64) -> Evaluation {
        let excess = |phi1: f64| {
            self.trimmed(point, TrimKind::FixedFuel, phi1)
                .vdot()
                .map_or(f64::NAN, |v| v - vdot_m_s2)
        };
        let (x0, x1) = (0.3, 0.35);
        let phi1 = roots::secant(
            excess,
            (x0, excess(x0)),
            (x1, excess(x1)),
            (0.0, MAX_PHI1),
            ACCEL_PHI1_TOLERANCE,
            "the phi1 of an accelerating trim",
        );
        let at = match phi1 {
            Ok(phi1) => self.trimmed(point, TrimKind::FixedFuel, phi1),
            Err(e) => return Evaluation::failed(e),
        };
        match at.vdot() {
            Some(v) if (v - vdot_m_s2).abs() <= 1e-6 * (1.0 + vdot_m_s2.abs()) => at,
            _ => Evaluation::failed(Error::Infeasible(format!(
                "no phi1 in [0, {MAX_PHI1}] accelerates at {vdot_m_s2} m/s^2 here"
            ))),
        }
    }

    /// The trim's limits, in the order a reason is reported.
    fn checked(&self, t: Trim) -> Evaluation {
        let flight = match self
            .free_elevator
            .flight_condition(&t.state, t.state.alpha_rad)
        {
            Ok(f) => f,
            Err(e) => return Evaluation::failed(e),
        };
        let engine = match self.engine.evaluate_latched(&flight, t.fuel, false) {
            Ok(e) => e,
            Err(e) => return Evaluation::failed(e),
        };
        let alpha_deg = t.state.alpha_rad.to_degrees();
        let (fits_min, fits_max) = ALPHA_ENVELOPE_DEG;
        let limits = [
            (
                t.delta_e_rad.abs() > self.elevator_limit_rad,
                Reason::ElevatorLimit,
            ),
            (
                !(fits_min..=fits_max).contains(&alpha_deg),
                Reason::AlphaOutsideFits,
            ),
            (
                !self.in_table(&flight, &engine),
                Reason::AlphaOutsideInletTable,
            ),
            (engine.propulsion.mode == Mode::Unstarted, Reason::Unstarted),
        ];
        Evaluation {
            trim: Some(t),
            engine: Some(engine),
            reasons: limits.iter().filter(|(hit, _)| *hit).map(|l| l.1).collect(),
            detail: None,
        }
    }
}

impl Trimmer<'_> {
    /// Whether the trim lies in the inlet table, its Mach read as the corridor's: the flight
    /// Mach is V/a of V = M a, which at the table's edge (Mach 4 or 7) can land an ulp outside
    /// it, where the table reads its edge anyway.
    fn in_table(&self, flight: &FlightCondition, engine: &LoopEvaluation) -> bool {
        let (low, high) = TABLE_MACH_RANGE;
        let at_edge = flight.mach.clamp(low, high);
        if engine.in_table || (at_edge - flight.mach).abs() > 1e-12 * high {
            return engine.in_table;
        }
        let nominal = FlightCondition {
            mach: at_edge,
            ..*flight
        };
        self.engine.in_table(&nominal).unwrap_or(false)
    }
}

/// The largest acceleration at `point` and what bounds it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct MaxAccel {
    vdot_m_s2: Option<f64>,
    phi1: Option<f64>,
    bound: Option<Reason>,
}

fn max_acceleration(
    trimmer: &Trimmer,
    point: &CorridorPoint,
    margin_min: f64,
    phi1_max: f64,
) -> MaxAccel {
    let at = |phi1: f64| trimmer.trimmed(point, TrimKind::FixedFuel, phi1);
    let scan: Vec<(f64, Evaluation)> = (0..SCAN_POINTS)
        .map(|k| phi1_max * k as f64 / (SCAN_POINTS - 1) as f64)
        .map(|phi1| (phi1, at(phi1)))
        .collect();
    let Some(richest) = scan.iter().rposition(|(_, e)| e.keeps_margin(margin_min)) else {
        return MaxAccel {
            vdot_m_s2: None,
            phi1: None,
            bound: Some(scan[0].1.bound()),
        };
    };
    let (mut best_phi1, mut best, mut bound) = if richest + 1 == scan.len() {
        let (phi1, e) = scan[richest].clone();
        (phi1, e, Reason::FuelCap)
    } else {
        feasible_edge(&at, &scan[richest], &scan[richest + 1], margin_min)
    };
    for (phi1, e) in &scan[..richest] {
        if e.keeps_margin(margin_min) && e.vdot() > best.vdot() {
            (best_phi1, best, bound) = (*phi1, e.clone(), Reason::Peak);
        }
    }
    MaxAccel {
        vdot_m_s2: best.vdot(),
        phi1: Some(best_phi1),
        bound: Some(bound),
    }
}

/// The richest feasible phi1 between a feasible and an infeasible one, by bisection: that
/// phi1's trim and what the infeasible end of the last bracket breaks.
fn feasible_edge(
    at: &dyn Fn(f64) -> Evaluation,
    feasible: &(f64, Evaluation),
    infeasible: &(f64, Evaluation),
    margin_min: f64,
) -> (f64, Evaluation, Reason) {
    let mut last_feasible = feasible.clone();
    let mut last_infeasible = infeasible.clone();
    let past = |phi1: f64| {
        let e = at(phi1);
        let keeps = e.keeps_margin(margin_min);
        (keeps, e)
    };
    let mut is_past = |phi1: f64| {
        let (keeps, e) = past(phi1);
        if keeps {
            last_feasible = (phi1, e);
        } else {
            last_infeasible = (phi1, e);
        }
        !keeps
    };
    // A bisection that reaches its cap keeps the bracket it has (its ends are evaluated).
    let _ = roots::bisect(
        &mut is_past,
        feasible.0,
        infeasible.0,
        PHI1_TOLERANCE,
        "the richest feasible phi1",
    );
    let (phi1, e) = last_feasible;
    (phi1, e, last_infeasible.1.bound())
}

/// One cell: the law's trim and the largest acceleration.
fn cell(request: &CorridorRequest, trimmer: &Trimmer, point: &CorridorPoint) -> CorridorCell {
    let e = trimmer.under(point, request.law);
    let max = max_acceleration(trimmer, point, request.margin_min, request.phi1_max);
    CorridorCell {
        mach: point.mach,
        altitude_m: point.altitude_m,
        q_pa: point.q_pa,
        velocity_m_s: point.velocity_m_s,
        trimmable: e.trimmable(),
        reason: e.reasons.first().copied(),
        reasons: e.reasons.clone(),
        detail: e.detail.clone(),
        phi1: e.trim.map(|t| t.fuel.phi1),
        alpha_deg: e.trim.map(|t| t.state.alpha_rad.to_degrees()),
        delta_e_deg: e.trim.map(|t| t.delta_e_rad.to_degrees()),
        vdot_m_s2: e.vdot(),
        margin: e.margin(),
        margin_limit: e
            .engine
            .and_then(|x| x.started_margins)
            .map(|m| m.governing().1),
        mode: e.engine.map(|x| x.propulsion.mode),
        tt4_k: e.engine.and_then(|x| x.tt4_k),
        max_accel_m_s2: max.vdot_m_s2,
        max_accel_phi1: max.phi1,
        max_accel_bound: max.bound,
    }
}

impl CorridorRequest {
    /// The point at Mach `mach` and height `height` (a dynamic pressure or an altitude, as the
    /// request's second axis is).
    pub fn point(&self, mach: f64, height: f64) -> Result<CorridorPoint, Error> {
        let air = &self.vehicle.atmosphere;
        match self.height {
            HeightAxis::DynamicPressure(_) => CorridorPoint::at_dynamic_pressure(air, mach, height),
            HeightAxis::Altitude(_) => CorridorPoint::at_altitude(air, mach, height),
        }
    }

    fn heights(&self) -> Vec<f64> {
        match self.height {
            HeightAxis::DynamicPressure(a) | HeightAxis::Altitude(a) => a.values(),
        }
    }
}

/// A cell's neighbour along one axis with the other trimmability: the pair to bisect.
#[derive(Debug, Clone, Copy)]
struct Crossing {
    along: BoundaryAlong,
    from: [usize; 2],
    to: [usize; 2],
}

fn crossings(request: &CorridorRequest, cells: &[Vec<CorridorCell>]) -> Vec<Crossing> {
    let height_axis = match request.height {
        HeightAxis::DynamicPressure(_) => BoundaryAlong::QPa,
        HeightAxis::Altitude(_) => BoundaryAlong::AltitudeM,
    };
    let mut found = Vec::new();
    for (i, row) in cells.iter().enumerate() {
        for j in 0..row.len() {
            if j + 1 < row.len() && row[j].trimmable != row[j + 1].trimmable {
                found.push(Crossing {
                    along: BoundaryAlong::Mach,
                    from: [i, j],
                    to: [i, j + 1],
                });
            }
            if i + 1 < cells.len() && row[j].trimmable != cells[i + 1][j].trimmable {
                found.push(Crossing {
                    along: height_axis,
                    from: [i, j],
                    to: [i + 1, j],
                });
            }
        }
    }
    found
}

/// The boundary between the two cells of `crossing`, bisected along its axis.
fn boundary(
    request: &CorridorRequest,
    trimmer: &Trimmer,
    machs: &[f64],
    heights: &[f64],
    crossing: Crossing,
) -> Result<CorridorBoundary, Error> {
    let ([i0, j0], [i1, j1]) = (crossing.from, crossing.to);
    let (lo, hi, tolerance) = match crossing.along {
        BoundaryAlong::Mach => (machs[j0], machs[j1], MACH_TOLERANCE),
        BoundaryAlong::QPa => (heights[i0], heights[i1], Q_TOLERANCE),
        BoundaryAlong::AltitudeM => (heights[i0], heights[i1], ALTITUDE_TOLERANCE),
    };
    let point_at = |x: f64| match crossing.along {
        BoundaryAlong::Mach => request.point(x, heights[i0]),
        _ => request.point(machs[j0], x),
    };
    let evaluate = |x: f64| point_at(x).map(|p| trimmer.under(&p, request.law));
    let lo_trims = evaluate(lo)?.trimmable();
    let mut reason = None;
    let mut is_past = |x: f64| match evaluate(x) {
        Ok(e) => {
            let past = e.trimmable() != lo_trims;
            if !e.trimmable() {
                reason = e.reasons.first().copied();
            }
            past
        }
        Err(_) => true,
    };
    let (a, b) = roots::bisect(&mut is_past, lo, hi, tolerance, "a corridor boundary")?;
    let (trimmable_at, untrimmable_at) = if lo_trims { (a, b) } else { (b, a) };
    let reason = match reason {
        Some(r) => r,
        None => evaluate(untrimmable_at)?.bound(),
    };
    let mid = point_at(0.5 * (a + b))?;
    Ok(CorridorBoundary {
        along: crossing.along,
        from: crossing.from,
        to: crossing.to,
        mach: mid.mach,
        altitude_m: mid.altitude_m,
        q_pa: mid.q_pa,
        trimmable_at,
        untrimmable_at,
        reason,
    })
}

/// The corridor of `request`: its cells, then the boundaries between them, each task over
/// `in_order` (a parallel map that returns its results in index order, or a plain one).
pub fn corridor(request: &CorridorRequest, in_order: &InOrder) -> Result<Corridor, Error> {
    request.engine.prepare()?;
    let (machs, heights) = (request.mach.values(), request.heights());
    let points: Vec<CorridorPoint> = heights
        .iter()
        .flat_map(|&h| machs.iter().map(move |&m| (m, h)))
        .map(|(m, h)| request.point(m, h))
        .collect::<Result<_, _>>()?;
    let with_trimmer = |f: &dyn Fn(&Trimmer) -> Task| -> Task {
        match request.engine.prepare() {
            Ok(engine) => f(&Trimmer::new(
                &request.vehicle,
                engine.as_ref(),
                request.phi2,
            )),
            Err(e) => Task::Failed(e),
        }
    };
    let cells: Vec<CorridorCell> = in_order(points.len(), &|k| {
        with_trimmer(&|t| Task::Cell(Box::new(cell(request, t, &points[k]))))
    })
    .into_iter()
    .map(Task::into_cell)
    .collect::<Result<_, _>>()?;
    let cells: Vec<Vec<CorridorCell>> = cells.chunks(machs.len()).map(<[_]>::to_vec).collect();
    let pairs = crossings(request, &cells);
    let boundaries = in_order(pairs.len(), &|k| {
        with_trimmer(
            &|t| match boundary(request, t, &machs, &heights, pairs[k]) {
                Ok(b) => Task::Boundary(b),
                Err(e) => Task::Failed(e),
            },
        )
    })
    .into_iter()
    .map(Task::into_boundary)
    .collect::<Result<_, _>>()?;
    let (q_pa, altitude_m) = match request.height {
        HeightAxis::DynamicPressure(_) => (Some(heights), None),
        HeightAxis::Altitude(_) => (None, Some(heights)),
    };
    Ok(Corridor {
        mach: machs,
        q_pa,
        altitude_m,
        cells,
        boundaries,
    })
}

/// A map over task indices that returns the results in index order ([`sequential`],
/// [`parallel`]).
pub type InOrder = dyn Fn(usize, &(dyn Fn(usize) -> Task + Sync)) -> Vec<Task>;

/// One unit of a corridor's work as the parallel map carries it.
#[derive(Debug)]
pub enum Task {
    Cell(Box<CorridorCell>),
    Boundary(CorridorBoundary),
    Failed(Error),
}

impl Task {
    fn into_cell(self) -> Result<CorridorCell, Error> {
        match self {
            Task::Cell(c) => Ok(*c),
            Task::Failed(e) => Err(e),
            Task::Boundary(_) => Err(Error::Internal("a boundary where a cell was due".into())),
        }
    }

    fn into_boundary(self) -> Result<CorridorBoundary, Error> {
        match self {
            Task::Boundary(b) => Ok(b),
            Task::Failed(e) => Err(e),
            Task::Cell(_) => Err(Error::Internal("a cell where a boundary was due".into())),
        }
    }
}

/// The tasks in order, one after another (the page's wasm, which has no threads).
pub fn sequential(count: usize, task: &(dyn Fn(usize) -> Task + Sync)) -> Vec<Task> {
    (0..count).map(task).collect()
}

/// The tasks over the current rayon pool, collected in index order: the same answer as
/// [`sequential`] whatever the number of threads.
#[cfg(not(target_arch = "wasm32"))]
pub fn parallel(count: usize, task: &(dyn Fn(usize) -> Task + Sync)) -> Vec<Task> {
    use rayon::prelude::*;
    (0..count).into_par_iter().map(task).collect()
}

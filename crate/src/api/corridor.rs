//! The flight corridor (`aeroprop corridor`, the page's corridor): over flight Mach and
//! dynamic pressure (or altitude), each cell's trim under a flight law, why it does not trim
//! where it does not, the engine's margin, Tt4 and the largest acceleration left with the
//! margin at least `margin_min`, and the boundaries between trimmable and not, bisected.

use crate::engine::{EngineKind, Powerplant, ScramjetParams};
use crate::error::Error;
use crate::physics::atmosphere::{Air, Atmosphere, AtmosphereParams, MAX_ALTITUDE_M};
use crate::range::{self, Range};
use crate::vehicle::corridor::{self as core, CorridorAxis, FlightLaw, HeightAxis};
use crate::vehicle::Vehicle;
use serde::{Deserialize, Serialize};

pub use crate::vehicle::corridor::{
    BoundaryAlong, Corridor, CorridorBoundary, CorridorCell, Reason,
};

/// A corridor query as the page sends it (every field optional: `{}` is the default corridor):
/// `{"mach"?: [start, end, count], "q_pa"? | "altitude_m"?: [start, end, count], "phi1"? |
/// "accel_m_s2"?, "phi2"?, "margin_min"?, "phi1_max"?, "engine"?, "engine_params"?,
/// "atmosphere"?, "atmosphere_params"?}`. Without `phi1` or `accel_m_s2` each cell is
/// trimmed for level, unaccelerated flight.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorridorQuery {
    /// Flight Mach axis within 4..7 (the inlet table), count 2 to 41; default 4:7:13.
    pub mach: Option<(f64, f64, usize)>,
    /// Dynamic pressure axis, Pa, within 5 000..300 000, count 2 to 41; default
    /// 30 000:110 000:9 (the paper's points fly at 71 to 74 kPa).
    pub q_pa: Option<(f64, f64, usize)>,
    /// Altitude axis, m, within 0..86 000, count 2 to 41 (instead of `q_pa`).
    pub altitude_m: Option<(f64, f64, usize)>,
    /// Given: each cell a fixed-fuel trim at this stage-1 equivalence ratio, 0 to 2.
    pub phi1: Option<f64>,
    /// Given: each cell level flight accelerating at this rate, m/s^2, -20 to 20 (phi1 solved).
    pub accel_m_s2: Option<f64>,
    /// Stage-2 equivalence ratio, 0 to 2 (default 0).
    #[serde(default)]
    pub phi2: f64,
    /// The margin the largest acceleration keeps, 0 to 0.9 (default 0.15, the protection's).
    pub margin_min: Option<f64>,
    /// The richest phi1 the largest acceleration may burn, 0.05 to 2 (default 1).
    pub phi1_max: Option<f64>,
    #[serde(default)]
    pub engine: EngineKind,
    #[serde(default)]
    pub engine_params: ScramjetParams,
    #[serde(default)]
    pub atmosphere: Atmosphere,
    #[serde(default)]
    pub atmosphere_params: AtmosphereParams,
}

/// The default axes and limits, and their ranges.
pub const DEFAULT_MACH: (f64, f64, usize) = (4.0, 7.0, 13);
pub const DEFAULT_Q_PA: (f64, f64, usize) = (30_000.0, 110_000.0, 9);
pub const DEFAULT_MARGIN_MIN: f64 = 0.15;
pub const DEFAULT_PHI1_MAX: f64 = 1.0;
pub const MACH: Range = Range::new("mach", 4.0, 7.0, "");
pub const Q_PA: Range = Range::new("q_pa", 5_000.0, 300_000.0, "Pa");
pub const ALTITUDE_M: Range = Range::new("altitude_m", 0.0, MAX_ALTITUDE_M, "m");
pub const PHI1: Range = Range::new("phi1", 0.0, 2.0, "");
pub const ACCEL_M_S2: Range = Range::new("accel_m_s2", -20.0, 20.0, "m/s^2");
pub const PHI2: Range = Range::new("phi2", 0.0, 2.0, "");
pub const MARGIN_MIN: Range = Range::new("margin_min", 0.0, 0.9, "");
pub const PHI1_MAX: Range = Range::new("phi1_max", 0.05, 2.0, "");
/// Points on an axis.
pub const AXIS_COUNT: (usize, usize) = (2, 41);
/// Largest number of cells: each costs a level trim and about twenty fixed-fuel trims (some
/// 10 ms natively on one core, docs/corridor.md), so that no query ties up the page for long.
pub const MAX_CELLS: usize = 400;

/// `aeroprop corridor`: the query, what it was computed for, and the corridor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorridorReport {
    /// The flight law: `level`, `fixed-fuel` (at `phi1`) or `acceleration` (at `accel_m_s2`).
    pub law: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phi1: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accel_m_s2: Option<f64>,
    pub phi2: f64,
    pub margin_min: f64,
    pub phi1_max: f64,
    pub engine: EngineKind,
    pub atmosphere: Atmosphere,
    /// The second axis: `q_pa` or `altitude_m` (the field holding its values).
    pub height_axis: &'static str,
    /// How many cells trim.
    pub trimmable_cells: usize,
    #[serde(flatten)]
    pub corridor: Corridor,
}

impl CorridorQuery {
    /// The core's request, every field checked (an error names it and its range).
    pub fn request(&self) -> Result<core::CorridorRequest, Error> {
        let mach = axis(&MACH, self.mach.unwrap_or(DEFAULT_MACH))?;
        let height = match (self.q_pa, self.altitude_m) {
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    "altitude_m",
                    "give q_pa or altitude_m, not both",
                ))
            }
            (None, Some(h)) => HeightAxis::Altitude(axis(&ALTITUDE_M, h)?),
            (q, None) => HeightAxis::DynamicPressure(axis(&Q_PA, q.unwrap_or(DEFAULT_Q_PA))?),
        };
        let height_count = match height {
            HeightAxis::DynamicPressure(a) | HeightAxis::Altitude(a) => a.count,
        };
        let cells = mach.count * height_count;
        if cells > MAX_CELLS {
            return Err(Error::invalid(
                "mach",
                format!(
                    "{} x {height_count} = {cells} cells: at most {MAX_CELLS} (fewer points on \
                     an axis)",
                    mach.count
                ),
            ));
        }
        self.atmosphere_params.validate()?;
        Ok(core::CorridorRequest {
            mach,
            height,
            law: self.law()?,
            phi2: PHI2.check(self.phi2)?,
            margin_min: MARGIN_MIN.check(self.margin_min.unwrap_or(DEFAULT_MARGIN_MIN))?,
            phi1_max: PHI1_MAX.check(self.phi1_max.unwrap_or(DEFAULT_PHI1_MAX))?,
            vehicle: Vehicle {
                atmosphere: Air {
                    model: self.atmosphere,
                    params: self.atmosphere_params,
                },
                ..Vehicle::default()
            },
            engine: Powerplant::new(self.engine, &self.engine_params)?,
        })
    }

    fn law(&self) -> Result<FlightLaw, Error> {
        Ok(match (self.phi1, self.accel_m_s2) {
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    "accel_m_s2",
                    "give phi1 (a fixed-fuel law) or accel_m_s2 (an accelerating one), not both",
                ))
            }
            (Some(phi1), None) => FlightLaw::FixedFuel {
                phi1: PHI1.check(phi1)?,
            },
            (None, Some(a)) => FlightLaw::Acceleration {
                vdot_m_s2: ACCEL_M_S2.check(a)?,
            },
            (None, None) => FlightLaw::Level,
        })
    }
}

/// `(start, end, count)` as an axis within `range`, named by its field.
fn axis(range: &Range, (start, end, count): (f64, f64, usize)) -> Result<CorridorAxis, Error> {
    let (min, max) = range.bounds();
    range::check(range.path, start, min, max, range.unit)?;
    range::check(range.path, end, min, max, range.unit)?;
    if end <= start {
        return Err(Error::invalid(range.path, "needs START < END"));
    }
    let (lo, hi) = AXIS_COUNT;
    if !(lo..=hi).contains(&count) {
        return Err(Error::invalid(
            range.path,
            format!("COUNT must be {lo} to {hi}, got {count}"),
        ));
    }
    Ok(CorridorAxis { start, end, count })
}

/// The corridor of `query`: natively over a pool of `jobs` threads (none: one per core), in
/// the page's wasm one cell after another; the same answer either way.
pub fn corridor(query: &CorridorQuery, jobs: Option<usize>) -> Result<CorridorReport, Error> {
    let request = query.request()?;
    let corridor = compute(&request, jobs)?;
    Ok(CorridorReport {
        law: match request.law {
            FlightLaw::Level => "level",
            FlightLaw::FixedFuel { .. } => "fixed-fuel",
            FlightLaw::Acceleration { .. } => "acceleration",
        },
        phi1: query.phi1,
        accel_m_s2: query.accel_m_s2,
        phi2: request.phi2,
        margin_min: request.margin_min,
        phi1_max: request.phi1_max,
        engine: query.engine,
        atmosphere: query.atmosphere,
        height_axis: match request.height {
            HeightAxis::DynamicPressure(_) => "q_pa",
            HeightAxis::Altitude(_) => "altitude_m",
        },
        trimmable_cells: corridor
            .cells
            .iter()
            .flatten()
            .filter(|c| c.trimmable)
            .count(),
        corridor,
    })
}

#[cfg(not(target_arch = "wasm32"))]
fn compute(request: &core::CorridorRequest, jobs: Option<usize>) -> Result<Corridor, Error> {
    if let Some(n) = jobs {
        range::check("jobs", n as f64, 1.0, 256.0, "")?;
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(|e| Error::Internal(format!("starting the thread pool: {e}")))?;
    pool.install(|| core::corridor(request, &core::parallel))
}

#[cfg(target_arch = "wasm32")]
fn compute(request: &core::CorridorRequest, _jobs: Option<usize>) -> Result<Corridor, Error> {
    core::corridor(request, &core::sequential)
}

/// The columns of `aeroprop corridor --format csv`, one row per cell (row by row of
/// `cells[i][j]`); empty fields where a value is null.
pub const CORRIDOR_COLUMNS: [&str; 19] = [
    "i",
    "j",
    "mach",
    "altitude_m",
    "q_pa",
    "velocity_m_s",
    "trimmable",
    "reason",
    "phi1",
    "alpha_deg",
    "delta_e_deg",
    "vdot_m_s2",
    "margin",
    "margin_limit",
    "mode",
    "tt4_k",
    "max_accel_m_s2",
    "max_accel_phi1",
    "max_accel_bound",
];

/// The cells as CSV: a header of [`CORRIDOR_COLUMNS`], then one row per cell.
pub fn corridor_csv(report: &CorridorReport) -> String {
    let number = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
    let name = |x: Option<String>| x.unwrap_or_default();
    let mut out = CORRIDOR_COLUMNS.join(",");
    out.push('\n');
    for (i, row) in report.corridor.cells.iter().enumerate() {
        for (j, c) in row.iter().enumerate() {
            let fields = [
                i.to_string(),
                j.to_string(),
                c.mach.to_string(),
                c.altitude_m.to_string(),
                c.q_pa.to_string(),
                c.velocity_m_s.to_string(),
                c.trimmable.to_string(),
                name(c.reason.and_then(|r| crate::names::try_name(&r))),
                number(c.phi1),
                number(c.alpha_deg),
                number(c.delta_e_deg),
                number(c.vdot_m_s2),
                number(c.margin),
                name(c.margin_limit.and_then(|r| crate::names::try_name(&r))),
                name(c.mode.and_then(|r| crate::names::try_name(&r))),
                number(c.tt4_k),
                number(c.max_accel_m_s2),
                number(c.max_accel_phi1),
                name(c.max_accel_bound.and_then(|r| crate::names::try_name(&r))),
            ];
            out.push_str(&fields.join(","));
            out.push('\n');
        }
    }
    out
}

/// A run's trajectory on the corridor's plane: its flight Mach and dynamic pressure per sample,
/// from its columns (`mach`; q = rho(h) V^2 / 2 in the scenario's atmosphere at its
/// `altitude_m` and `velocity_m_s`; NaN where the altitude leaves the atmosphere).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorridorPath {
    pub model: crate::sim::Model,
    pub t_s: Vec<f64>,
    pub mach: Vec<f64>,
    pub q_pa: Vec<f64>,
    pub altitude_m: Vec<f64>,
}

/// Each run's trajectory on the corridor's plane, for the page's corridor panel.
pub fn corridor_paths(
    simulation: &crate::sim::Simulation,
    runs: &[crate::sim::Run],
) -> Vec<CorridorPath> {
    let air = &simulation.vehicle.atmosphere;
    runs.iter()
        .map(|run| {
            let c = &run.columns;
            let q_pa = c
                .altitude_m
                .iter()
                .zip(&c.velocity_m_s)
                .map(|(&h, &v)| {
                    air.at(h)
                        .map_or(f64::NAN, |s| 0.5 * s.density_kg_m3 * v * v)
                })
                .collect();
            CorridorPath {
                model: run.model,
                t_s: c.t_s.clone(),
                mach: c.mach.clone(),
                q_pa,
                altitude_m: c.altitude_m.clone(),
            }
        })
        .collect()
}

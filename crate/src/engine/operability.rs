//! The engine's operability map: where, in the plane of angle of attack and stage-1
//! fuel, the inlet unstarts at one flight Mach and altitude.
//!
//! This is the paper's central finding made visible: an attitude change moves the operating
//! point across the plane, and near the boundary a few tenths of a degree can cross it. The map
//! is a grid of margins and modes; the boundary is found by bisection in phi1 for each alpha,
//! not read off the grid, so it is as sharp as the engine model itself.

use super::inlet::{inlet_state, TABLE_ALPHA_RANGE_DEG, TABLE_MACH_RANGE};
use super::isolator::MarginLimit;
use super::{FlightCondition, Fuel, Mode, Scramjet, ScramjetReport};
use crate::error::{shown, Error};
use crate::numerics::roots::{self, Tolerance};
use crate::physics::atmosphere::Air;
use crate::range::{self, Range};
use serde::{Deserialize, Serialize};

/// Flight Mach numbers a map may be asked for: the inlet table's range.
pub const MACH: Range = Range::new("mach", TABLE_MACH_RANGE.0, TABLE_MACH_RANGE.1, "");
pub const MACH_RANGE: (f64, f64) = MACH.bounds();
/// The phi1 axis and phi2 must lie within the engine's range of a stage's equivalence ratio
/// (scramjet.rs refuses any other).
pub const PHI2: Range = Range::new("phi2", 0.0, 2.0, "");
pub const PHI_RANGE: (f64, f64) = PHI2.bounds();
/// Points on an axis.
pub const AXIS_COUNT: (usize, usize) = (2, 201);
/// Largest number of cells (alpha count x phi1 count): about 60 us each natively (0.6 s at the
/// cap, twice that in the page's wasm), so that no query ties up the page for long.
pub const MAX_CELLS: usize = 101 * 101;

/// An evenly spaced axis `start:end:count`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    pub start: f64,
    pub end: f64,
    pub count: usize,
}

impl Axis {
    /// Parses `A0:A1:N`.
    pub fn parse(field: &str, text: &str) -> Result<Axis, Error> {
        let parts: Vec<&str> = text.split(':').collect();
        let bad = || Error::invalid(field, format!("'{text}' is not START:END:COUNT"));
        if parts.len() != 3 {
            return Err(bad());
        }
        let start: f64 = parts[0].trim().parse().map_err(|_| bad())?;
        let end: f64 = parts[1].trim().parse().map_err(|_| bad())?;
        let count: usize = parts[2].trim().parse().map_err(|_| bad())?;
        let axis = Axis { start, end, count };
        axis.validate(field)?;
        Ok(axis)
    }

    fn validate(&self, field: &str) -> Result<(), Error> {
        if !(self.start.is_finite() && self.end.is_finite() && self.end > self.start) {
            return Err(Error::invalid(field, "needs finite START < END"));
        }
        let (min, max) = AXIS_COUNT;
        if !(min..=max).contains(&self.count) {
            return Err(Error::invalid(
                field,
                format!("COUNT must be {min} to {max}, got {}", self.count),
            ));
        }
        Ok(())
    }

    /// [`Axis::validate`], and both ends within `[min, max]`.
    fn validate_within(&self, field: &str, (min, max): (f64, f64)) -> Result<(), Error> {
        self.validate(field)?;
        if self.start < min || self.end > max {
            return Err(Error::invalid(
                field,
                format!(
                    "the axis {}..{} must lie within [{min}, {max}]",
                    shown(self.start),
                    shown(self.end)
                ),
            ));
        }
        Ok(())
    }

    pub fn values(&self) -> Vec<f64> {
        let step = (self.end - self.start) / (self.count - 1) as f64;
        (0..self.count)
            .map(|i| self.start + step * i as f64)
            .collect()
    }
}

/// What to map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapRequest {
    /// Flight Mach number, within [`MACH_RANGE`].
    pub mach: f64,
    /// Altitude, m, within the atmosphere's range (0 to 86 000).
    pub altitude_m: f64,
    /// Stage-2 equivalence ratio, within [`PHI_RANGE`].
    pub phi2: f64,
    /// Angle of attack axis, deg, within `alpha_envelope_deg`.
    pub alpha_deg: Axis,
    /// Stage-1 equivalence ratio axis, within [`PHI_RANGE`].
    pub phi1: Axis,
    /// The air: a model and its departures (the scenario's `atmosphere_params`).
    pub atmosphere: Air,
    /// The range, deg, the alpha axis must lie within: the envelope of the vehicle that flies
    /// the engine (the vehicle's `ALPHA_ENVELOPE_DEG`, where its aerodynamic fits are trusted;
    /// the inlet table itself covers [`TABLE_ALPHA_RANGE_DEG`], see `in_table`).
    pub alpha_envelope_deg: (f64, f64),
}

impl MapRequest {
    /// The inlet table's alpha range by phi1 0..1: the default map, its alpha axis to lie
    /// within `alpha_envelope_deg` when changed.
    pub fn at(mach: f64, altitude_m: f64, alpha_envelope_deg: (f64, f64)) -> MapRequest {
        MapRequest {
            mach,
            altitude_m,
            phi2: 0.0,
            alpha_deg: Axis {
                start: TABLE_ALPHA_RANGE_DEG.0,
                end: TABLE_ALPHA_RANGE_DEG.1,
                count: 21,
            },
            phi1: Axis {
                start: 0.0,
                end: 1.0,
                count: 41,
            },
            atmosphere: Air::default(),
            alpha_envelope_deg,
        }
    }
}

/// The unstart boundary: the phi1 at which the engine unstarts, for each alpha; `None` where it
/// stays started up to the top of the phi1 axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Boundary {
    pub alpha_deg: Vec<f64>,
    pub phi1_unstart: Vec<Option<f64>>,
}

/// The boundary at one point of its axis (alpha or phi2), between its bisected points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum BoundaryAt {
    /// The point lies outside the map's axis.
    Outside,
    /// The engine stays started up to the top of the phi1 axis at a neighbouring point.
    NoUnstart,
    /// The engine unstarts above this phi1.
    Phi1 { phi1: f64 },
}

impl BoundaryAt {
    /// The phi1, or NaN where there is none (a column of them crosses to the page as numbers).
    pub fn phi1_or_nan(self) -> f64 {
        match self {
            BoundaryAt::Phi1 { phi1 } => phi1,
            _ => f64::NAN,
        }
    }
}

impl Boundary {
    /// The checks a boundary sent back by the page must pass: matching lengths, at least two
    /// increasing finite alphas, finite phi1 values.
    pub fn validate(&self) -> Result<(), Error> {
        validate_boundary(&self.alpha_deg, &self.phi1_unstart, "boundary.alpha_deg")
    }

    /// The boundary's phi1 at `alpha_deg`, linear between the bisected points (as it is drawn);
    /// no unstart where either neighbouring point has none.
    pub fn phi1_at(&self, alpha_deg: f64) -> BoundaryAt {
        boundary_at(&self.alpha_deg, &self.phi1_unstart, alpha_deg)
    }
}

impl SplitBoundary {
    /// [`Boundary::validate`] over phi2.
    pub fn validate(&self) -> Result<(), Error> {
        validate_boundary(&self.phi2, &self.phi1_unstart, "boundary.phi2")
    }

    /// [`Boundary::phi1_at`] over phi2.
    pub fn phi1_at(&self, phi2: f64) -> BoundaryAt {
        boundary_at(&self.phi2, &self.phi1_unstart, phi2)
    }
}

/// The unstart boundary of either map, as the page sends it back: over alpha (`{alpha_deg,
/// phi1_unstart}`) or over phi2 (`{phi2, phi1_unstart}`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum PlaneBoundary {
    Alpha(Boundary),
    Phi2(SplitBoundary),
}

impl PlaneBoundary {
    pub fn validate(&self) -> Result<(), Error> {
        match self {
            PlaneBoundary::Alpha(b) => b.validate(),
            PlaneBoundary::Phi2(b) => b.validate(),
        }
    }

    /// The boundary's phi1 at `x` on its axis (alpha in deg, or phi2).
    pub fn phi1_at(&self, x: f64) -> BoundaryAt {
        match self {
            PlaneBoundary::Alpha(b) => b.phi1_at(x),
            PlaneBoundary::Phi2(b) => b.phi1_at(x),
        }
    }
}

fn validate_boundary(x: &[f64], phi1_unstart: &[Option<f64>], x_field: &str) -> Result<(), Error> {
    if x.len() < 2 || x.len() != phi1_unstart.len() {
        return Err(Error::invalid(
            "boundary",
            "needs at least two points and one phi1_unstart (or null) per point",
        ));
    }
    if x.iter().any(|v| !v.is_finite()) || x.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::invalid(x_field, "must be finite and increasing"));
    }
    if phi1_unstart.iter().flatten().any(|v| !v.is_finite()) {
        return Err(Error::invalid("boundary.phi1_unstart", "must be finite"));
    }
    Ok(())
}

/// The boundary's phi1 at `at` on its axis `x`, linear between the bisected points.
fn boundary_at(x: &[f64], phi1_unstart: &[Option<f64>], at: f64) -> BoundaryAt {
    let (Some(&first), Some(&last)) = (x.first(), x.last()) else {
        return BoundaryAt::Outside;
    };
    if !(at >= first && at <= last) || x.len() < 2 {
        return BoundaryAt::Outside;
    }
    // The interval [x[k], x[k + 1]] holding `at` (the last one for at = last).
    let k = x.partition_point(|&v| v < at).clamp(1, x.len() - 1) - 1;
    match (phi1_unstart[k], phi1_unstart[k + 1]) {
        (Some(p0), Some(p1)) => {
            let t = (at - x[k]) / (x[k + 1] - x[k]);
            BoundaryAt::Phi1 {
                phi1: p0 + t * (p1 - p0),
            }
        }
        _ => BoundaryAt::NoUnstart,
    }
}

/// A map's cells, `[i][j]` at row `i` (a phi1) and column `j` (the map's x axis); a cell the
/// engine cannot evaluate is `None` (null), with its reason counted in the map's
/// `failed_cells`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cells {
    pub margin: Vec<Vec<Option<f64>>>,
    /// Which part of the margin (docs/engine.md) is the lower in each cell: "length" or
    /// "pressure" (the started solution's, unstarted cells too).
    pub margin_limit: Vec<Vec<Option<MarginLimit>>>,
    pub mode: Vec<Vec<Option<Mode>>>,
}

/// The cells are at `phi1[i]`, `alpha_deg[j]` (rows of phi1, as the plane is drawn).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OperabilityMap {
    pub mach: f64,
    pub altitude_m: f64,
    pub phi2: f64,
    pub alpha_deg: Vec<f64>,
    pub phi1: Vec<f64>,
    /// In JSON, `margin`, `margin_limit` and `mode` in this place.
    #[serde(flatten)]
    pub cells: Cells,
    pub boundary: Boundary,
    pub failed_cells: usize,
    /// Whether the whole alpha axis lies inside the inlet table at this Mach.
    pub in_table: bool,
}

/// Bisection tolerance on phi1: 1e-4, absolute. The cap is more halvings than any finite
/// phi1_max needs (2^1100 > f64::MAX / 1e-4).
const BOUNDARY_TOLERANCE: Tolerance = Tolerance::new(0.0, 1e-4, 1100);

impl MapRequest {
    /// Every field within its documented range (errors name the field and the range).
    pub fn validate(&self) -> Result<(), Error> {
        MACH.check(self.mach)?;
        self.atmosphere.params.validate()?;
        self.atmosphere.at(self.altitude_m)?;
        PHI2.check(self.phi2)?;
        self.alpha_deg
            .validate_within("alpha_deg", self.alpha_envelope_deg)?;
        self.phi1.validate_within("phi1", PHI_RANGE)?;
        check_cell_count(("alpha_deg", &self.alpha_deg), &self.phi1)
    }
}

/// A map of x axis `x` (its field's name and the axis) by the phi1 axis has at most
/// [`MAX_CELLS`] cells.
fn check_cell_count((x_field, x): (&str, &Axis), phi1: &Axis) -> Result<(), Error> {
    let cells = x.count * phi1.count;
    if cells > MAX_CELLS {
        return Err(Error::invalid(
            format!("{x_field}, phi1"),
            format!(
                "{} x {} = {cells} cells: at most {MAX_CELLS} (fewer points on an axis)",
                x.count, phi1.count
            ),
        ));
    }
    Ok(())
}

/// The map of [`MapRequest`] (validated first). An error if not a single cell can be evaluated
/// (the reason of the first cell), rather than a map of nulls.
pub fn operability_map(engine: &Scramjet, req: &MapRequest) -> Result<OperabilityMap, Error> {
    req.validate()?;
    let level = FlightCondition::new(req.atmosphere, req.mach, req.altitude_m, 0.0)?;
    let flight_at = |alpha_deg: f64| FlightCondition {
        alpha_rad: alpha_deg.to_radians(),
        ..level
    };
    let evaluate = map_evaluator(engine);
    let alphas = req.alpha_deg.values();
    let phis = req.phi1.values();
    // A property of the inlet table alone, not of the cells that evaluated.
    let mut in_table = true;
    for &alpha in &alphas {
        in_table &= inlet_state(req.mach, alpha.to_radians())?.in_table;
    }
    let columns: Vec<(FlightCondition, f64)> =
        alphas.iter().map(|&a| (flight_at(a), req.phi2)).collect();
    let Grid { cells, failed } = margin_grid(&columns, &phis, &evaluate)?;
    let phi1_unstart = alphas
        .iter()
        .map(|&a| unstart_phi1_with(&evaluate, &flight_at(a), req.phi2, req.phi1.end))
        .collect::<Result<_, _>>()?;
    Ok(OperabilityMap {
        mach: req.mach,
        altitude_m: req.altitude_m,
        phi2: req.phi2,
        alpha_deg: alphas,
        phi1: phis,
        cells,
        boundary: Boundary {
            alpha_deg: req.alpha_deg.values(),
            phi1_unstart,
        },
        failed_cells: failed,
        in_table,
    })
}

/// The smallest phi1 in [0, phi1_max] at which a started engine unstarts, by bisection on the
/// predicate "unstarted" (an evaluation error counts as not operable); `None` if it never does.
/// The bisection ([`roots::bisect`]) closes for every finite phi1_max; see
/// [`unstart_boundary`] for the error of one that does not.
pub fn unstart_phi1(
    engine: &Scramjet,
    flight: &FlightCondition,
    phi2: f64,
    phi1_max: f64,
) -> Option<f64> {
    unstart_boundary(engine, flight, phi2, phi1_max)
        .ok()
        .flatten()
}

/// As [`unstart_phi1`], with the bisection's failure (a non-finite phi1_max) an error.
pub fn unstart_boundary(
    engine: &Scramjet,
    flight: &FlightCondition,
    phi2: f64,
    phi1_max: f64,
) -> Result<Option<f64>, Error> {
    unstart_phi1_with(&map_evaluator(engine), flight, phi2, phi1_max)
}

/// The engine evaluation a map or a boundary search uses: the march grid built once for all
/// of its evaluations (invalid parameters: every evaluation fails, as it does unprepared).
fn map_evaluator(
    engine: &Scramjet,
) -> impl Fn(&FlightCondition, Fuel) -> Result<ScramjetReport, Error> + '_ {
    let prepared = engine.prepare();
    move |flight: &FlightCondition, fuel: Fuel| match &prepared {
        Ok(p) => p.evaluate(flight, fuel, false),
        Err(_) => engine.prepare()?.evaluate(flight, fuel, false),
    }
}

/// A map's cells at `phi1s[i]` and column `j`, and how many could not be evaluated.
struct Grid {
    cells: Cells,
    failed: usize,
}

/// Evaluates every cell: column `j` is a flight condition and a phi2, row `i` a phi1. A cell
/// that cannot be evaluated is `None` and counted; an error (the first cell's reason) if none
/// can be.
fn margin_grid(
    columns: &[(FlightCondition, f64)],
    phi1s: &[f64],
    evaluate: &dyn Fn(&FlightCondition, Fuel) -> Result<ScramjetReport, Error>,
) -> Result<Grid, Error> {
    let mut margin = vec![vec![None; columns.len()]; phi1s.len()];
    let mut mode = vec![vec![None; columns.len()]; phi1s.len()];
    let mut margin_limit = vec![vec![None; columns.len()]; phi1s.len()];
    let (mut failed, mut first_error) = (0, None);
    for (j, (flight, phi2)) in columns.iter().enumerate() {
        for (i, &phi1) in phi1s.iter().enumerate() {
            let fuel = Fuel { phi1, phi2: *phi2 };
            match evaluate(flight, fuel) {
                // A non-finite margin would reach JSON as null beside a mode: count it as a
                // cell that could not be evaluated instead.
                Ok(r) if r.propulsion.margin.is_some_and(|m| !m.is_finite()) => failed += 1,
                Ok(r) => {
                    margin[i][j] = r.propulsion.margin;
                    margin_limit[i][j] = Some(r.duct.shock_train.margin_limit);
                    mode[i][j] = Some(r.propulsion.mode);
                }
                Err(e) => {
                    failed += 1;
                    first_error.get_or_insert(e);
                }
            }
        }
    }
    if failed == columns.len() * phi1s.len() {
        return Err(first_error.unwrap_or_else(|| {
            Error::Infeasible("no cell of the operability map has a finite margin".into())
        }));
    }
    let cells = Cells {
        margin,
        margin_limit,
        mode,
    };
    Ok(Grid { cells, failed })
}

/// [`unstart_boundary`] with the engine given as its evaluation.
fn unstart_phi1_with(
    evaluate: &dyn Fn(&FlightCondition, Fuel) -> Result<ScramjetReport, Error>,
    flight: &FlightCondition,
    phi2: f64,
    phi1_max: f64,
) -> Result<Option<f64>, Error> {
    let unstarted = |phi1: f64| match evaluate(flight, Fuel { phi1, phi2 }) {
        Ok(r) => r.propulsion.mode == Mode::Unstarted,
        Err(_) => true,
    };
    if !unstarted(phi1_max) {
        return Ok(None);
    }
    if unstarted(0.0) {
        return Ok(Some(0.0));
    }
    let (lo, hi) = roots::bisect(
        unstarted,
        0.0,
        phi1_max,
        BOUNDARY_TOLERANCE,
        "the unstart boundary in phi1",
    )?;
    Ok(Some(0.5 * (lo + hi)))
}

/// The map's other plane: margin over (phi2, phi1) at one flight condition and intake alpha,
/// where the engine protection moves the engine (it shifts fuel from stage 1 to stage 2;
/// docs/model.md section 11).
#[derive(Debug, Clone, PartialEq)]
pub struct SplitMapRequest {
    pub mach: f64,
    pub altitude_m: f64,
    /// The intake's angle of attack, deg, within `alpha_envelope_deg`.
    pub alpha_deg: f64,
    /// Stage-2 equivalence ratio axis, within [`PHI_RANGE`].
    pub phi2: Axis,
    /// Stage-1 equivalence ratio axis, within [`PHI_RANGE`].
    pub phi1: Axis,
    /// The air: a model and its departures (the scenario's `atmosphere_params`).
    pub atmosphere: Air,
    /// As [`MapRequest::alpha_envelope_deg`].
    pub alpha_envelope_deg: (f64, f64),
}

/// The unstart boundary over phi2: the phi1 at which the engine unstarts for each phi2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SplitBoundary {
    pub phi2: Vec<f64>,
    pub phi1_unstart: Vec<Option<f64>>,
}

/// The cells are at `phi1[i]`, `phi2[j]`; `x_axis` is `"phi2"` (an [`OperabilityMap`]'s x axis
/// is alpha).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SplitMap {
    pub x_axis: &'static str,
    pub mach: f64,
    pub altitude_m: f64,
    pub alpha_deg: f64,
    pub phi2: Vec<f64>,
    pub phi1: Vec<f64>,
    /// As [`OperabilityMap::cells`].
    #[serde(flatten)]
    pub cells: Cells,
    pub boundary: SplitBoundary,
    pub failed_cells: usize,
    pub in_table: bool,
}

impl SplitMapRequest {
    /// Every field within its range, errors naming it (`alpha_deg`, `phi2`, `phi1`).
    pub fn validate(&self) -> Result<(), Error> {
        MACH.check(self.mach)?;
        self.atmosphere.params.validate()?;
        self.atmosphere.at(self.altitude_m)?;
        let (min, max) = self.alpha_envelope_deg;
        range::check("alpha_deg", self.alpha_deg, min, max, "deg")?;
        self.phi2.validate_within("phi2", PHI_RANGE)?;
        self.phi1.validate_within("phi1", PHI_RANGE)?;
        check_cell_count(("phi2", &self.phi2), &self.phi1)
    }
}

/// The map of [`SplitMapRequest`] (validated first), with the unstart boundary bisected in
/// phi1 for each phi2; an error if no cell evaluates.
pub fn split_map(engine: &Scramjet, req: &SplitMapRequest) -> Result<SplitMap, Error> {
    req.validate()?;
    let flight = FlightCondition::new(
        req.atmosphere,
        req.mach,
        req.altitude_m,
        req.alpha_deg.to_radians(),
    )?;
    let evaluate = map_evaluator(engine);
    let (phi2s, phi1s) = (req.phi2.values(), req.phi1.values());
    let columns: Vec<(FlightCondition, f64)> = phi2s.iter().map(|&p| (flight, p)).collect();
    let Grid { cells, failed } = margin_grid(&columns, &phi1s, &evaluate)?;
    let phi1_unstart = phi2s
        .iter()
        .map(|&phi2| unstart_phi1_with(&evaluate, &flight, phi2, req.phi1.end))
        .collect::<Result<_, _>>()?;
    Ok(SplitMap {
        x_axis: "phi2",
        mach: req.mach,
        altitude_m: req.altitude_m,
        alpha_deg: req.alpha_deg,
        phi2: phi2s.clone(),
        phi1: phi1s,
        cells,
        boundary: SplitBoundary {
            phi2: phi2s,
            phi1_unstart,
        },
        failed_cells: failed,
        in_table: inlet_state(req.mach, req.alpha_deg.to_radians())?.in_table,
    })
}

//! The engine's operability map (`aeroprop map`, the page's map) over either plane, and a run's
//! path through it against the map's unstart boundary.

use crate::engine::{self, ScramjetParams};
use crate::error::Error;
use crate::physics::atmosphere::{Air, Atmosphere, AtmosphereParams};
use serde::{Deserialize, Serialize};

pub use crate::engine::operability::Axis;

/// An operability-map query as the page sends it: `{"mach", "altitude_m", "phi2"?,
/// "alpha_deg"?: [start, end, count], "phi1"?: [start, end, count], "atmosphere"?,
/// "engine_params"?}`. The ranges are those of [`engine::operability::MapRequest`], checked
/// before any evaluation; an error names the field and its range.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapQuery {
    /// Flight Mach number, 4 to 7 (the inlet table).
    pub mach: f64,
    /// Altitude, m, 0 to 86 000.
    pub altitude_m: f64,
    /// Stage-2 equivalence ratio, 0 to 2.
    #[serde(default)]
    pub phi2: f64,
    /// Angle-of-attack axis, deg: start < end within -10..20, count 2 to 201; default -2:8:21.
    pub alpha_deg: Option<(f64, f64, usize)>,
    /// Stage-1 equivalence-ratio axis: start < end within 0..2, count 2 to 201; default 0:1:41.
    /// At most 101 x 101 = 10 201 cells in all.
    pub phi1: Option<(f64, f64, usize)>,
    #[serde(default)]
    pub atmosphere: Atmosphere,
    /// Departures from the atmosphere model, as a scenario's `atmosphere_params` (default none).
    #[serde(default)]
    pub atmosphere_params: AtmosphereParams,
    #[serde(default)]
    pub engine_params: ScramjetParams,
    /// The map's x axis: `"alpha_deg"` (default: margin over alpha x phi1 at `phi2`) or
    /// `"phi2"` (margin over phi2 x phi1 at the intake alpha `alpha_at_deg`, on the axis
    /// `phi2_axis`; where the engine protection moves the engine).
    #[serde(default)]
    pub x_axis: MapXAxis,
    /// With `x_axis` `"phi2"`: the intake's alpha, deg, -10 to 20 (default 0).
    #[serde(default)]
    pub alpha_at_deg: f64,
    /// With `x_axis` `"phi2"`: the phi2 axis, start < end within 0..2, count 2 to 201; default
    /// 0:1:21.
    pub phi2_axis: Option<(f64, f64, usize)>,
}

impl MapQuery {
    fn air(&self) -> Air {
        Air {
            model: self.atmosphere,
            params: self.atmosphere_params,
        }
    }
}

/// Which plane a map covers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapXAxis {
    #[default]
    AlphaDeg,
    Phi2,
}

/// A map of either plane, as JSON writes it (a phi2 map says `"x_axis": "phi2"`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum MapAnswer {
    Alpha(engine::operability::OperabilityMap),
    Phi2(engine::operability::SplitMap),
}

/// `aeroprop map` and the page's map: the plane `query.x_axis` names.
pub fn map(query: &MapQuery) -> Result<MapAnswer, Error> {
    use engine::operability::{Axis, SplitMapRequest};
    if query.x_axis == MapXAxis::AlphaDeg {
        return operability_map(query).map(MapAnswer::Alpha);
    }
    let axis = |(start, end, count): (f64, f64, usize)| Axis { start, end, count };
    let request = SplitMapRequest {
        mach: query.mach,
        altitude_m: query.altitude_m,
        alpha_deg: query.alpha_at_deg,
        phi2: axis(query.phi2_axis.unwrap_or((0.0, 1.0, 21))),
        phi1: axis(query.phi1.unwrap_or((0.0, 1.0, 41))),
        atmosphere: query.air(),
        alpha_envelope_deg: crate::vehicle::ALPHA_ENVELOPE_DEG,
    };
    let engine = engine::Scramjet::new(query.engine_params.clone())?;
    engine::operability::split_map(&engine, &request).map(MapAnswer::Phi2)
}

pub fn operability_map(query: &MapQuery) -> Result<engine::operability::OperabilityMap, Error> {
    use engine::operability::{Axis, MapRequest};
    let mut request = MapRequest::at(
        query.mach,
        query.altitude_m,
        crate::vehicle::ALPHA_ENVELOPE_DEG,
    );
    request.phi2 = query.phi2;
    request.atmosphere = query.air();
    let axis = |(start, end, count): (f64, f64, usize)| Axis { start, end, count };
    if let Some(a) = query.alpha_deg {
        request.alpha_deg = axis(a);
    }
    if let Some(p) = query.phi1 {
        request.phi1 = axis(p);
    }
    let engine = engine::Scramjet::new(query.engine_params.clone())?;
    engine::operability::operability_map(&engine, &request)
}

/// A run's path through an operability map's plane against the map's unstart boundary: where
/// the page's map marks and words come from. The plane is (intake_alpha_deg, phi1_effective)
/// for the alpha map and (phi2_effective, phi1_effective) for the phi2 map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapPath {
    pub model: crate::sim::Model,
    /// The boundary's phi1 at the path's point on the map's x axis, per sample (NaN outside the
    /// axis and where the engine stays started up to the top of the phi1 axis).
    pub boundary_phi1: Vec<f64>,
    /// The first sample whose phi1 lies above the boundary, if any.
    pub first_above: Option<PathPoint>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathPoint {
    pub sample: usize,
    pub t_s: f64,
    /// The intake's alpha, deg, at the sample (on either map).
    pub alpha_deg: f64,
    /// The stage-2 fuel burning at the sample (on either map).
    pub phi2: f64,
    pub phi1: f64,
    pub boundary_phi1: f64,
}

/// The runs' paths against `boundary`, and the boundary at the trim point (its alpha on the
/// alpha map, its phi2 on the phi2 map).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapPathsReport {
    pub trim: engine::operability::BoundaryAt,
    pub paths: Vec<MapPath>,
}

pub fn map_paths(
    simulation: &crate::sim::Simulation,
    runs: &[crate::sim::Run],
    boundary: &engine::operability::PlaneBoundary,
) -> Result<MapPathsReport, Error> {
    use engine::operability::PlaneBoundary;
    boundary.validate()?;
    let trim = &simulation.trim;
    // The plane's x coordinate: the trim point's, and each run's column.
    let (trim_x, x_of): (f64, fn(&crate::sim::Run) -> &[f64]) = match boundary {
        PlaneBoundary::Alpha(_) => (trim.state.alpha_rad.to_degrees(), |r| {
            &r.columns.intake_alpha_deg
        }),
        PlaneBoundary::Phi2(_) => (trim.fuel.phi2, |r| &r.columns.phi2_effective),
    };
    Ok(MapPathsReport {
        trim: boundary.phi1_at(trim_x),
        paths: runs
            .iter()
            .map(|run| map_path(run, x_of(run), boundary))
            .collect(),
    })
}

/// `run`'s path with `x` its coordinate on the map's x axis, per sample.
fn map_path(
    run: &crate::sim::Run,
    x: &[f64],
    boundary: &engine::operability::PlaneBoundary,
) -> MapPath {
    let c = &run.columns;
    let mut first_above = None;
    let boundary_phi1: Vec<f64> = x
        .iter()
        .zip(&c.phi1_effective)
        .enumerate()
        .map(|(k, (&x, &phi1))| {
            let b = boundary.phi1_at(x).phi1_or_nan();
            if first_above.is_none() && phi1 > b {
                first_above = Some(PathPoint {
                    sample: k,
                    t_s: c.t_s[k],
                    alpha_deg: c.intake_alpha_deg[k],
                    phi2: c.phi2_effective[k],
                    phi1,
                    boundary_phi1: b,
                });
            }
            b
        })
        .collect();
    MapPath {
        model: run.model,
        boundary_phi1,
        first_above,
    }
}

//! The scenario file: what users write, the page edits and a share link carries (issue 4).
//!
//! JSON, versioned; unknown fields are rejected, optional fields take the defaults below, and
//! every number is range-checked by [`Scenario::validate`] with a message naming the field.
//! The field names are an interface other tools rely on: extend, never rename.

use crate::atmosphere::Atmosphere;
use crate::control::LqrWeights;
use crate::engine::{EngineKind, ScramjetParams};
use crate::error::{shown, Error};
use crate::vehicle::TrimKind;
use serde::{Deserialize, Serialize};

/// The scenario format version this build reads and writes.
pub const SCENARIO_VERSION: u32 = 1;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub version: u32,
    #[serde(default)]
    pub name: String,
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// Fixed integration step of the vehicle.
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// Spacing of the output samples (rounded to a whole number of steps).
    #[serde(default = "default_sample")]
    pub sample_s: f64,
    pub initial: Initial,
    #[serde(default)]
    pub coupling: CouplingChoice,
    #[serde(default)]
    pub engine: EngineKind,
    #[serde(default)]
    pub atmosphere: Atmosphere,
    #[serde(default)]
    pub fuel_steps: Vec<FuelStep>,
    #[serde(default)]
    pub elevator_disturbances: Vec<ElevatorDisturbance>,
    #[serde(default)]
    pub altitude_command: AltitudeCommand,
    #[serde(default)]
    pub controller: LqrWeights,
    #[serde(default)]
    pub engine_params: ScramjetParams,
}

fn default_duration() -> f64 {
    30.0
}
fn default_dt() -> f64 {
    0.01
}
fn default_sample() -> f64 {
    0.05
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    pub mach: f64,
    pub altitude_m: f64,
    /// Fixed-fuel trim: the stage-1 equivalence ratio. Full trim: the first guess.
    #[serde(default = "default_phi1")]
    pub phi1: f64,
    #[serde(default)]
    pub phi2: f64,
    #[serde(default)]
    pub trim: TrimKind,
}

fn default_phi1() -> f64 {
    0.33
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CouplingChoice {
    Coupled,
    Uncoupled,
    #[default]
    Both,
}

/// One model of the pair the paper compares (MODEL.md section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// The engine sees the actual alpha, Mach and altitude; the vehicle feels the actual thrust
    /// and thrust moment.
    Coupled,
    /// The intake sees the trim alpha (with the actual Mach and altitude) and the thrust moment
    /// is held at its trim value; the thrust still acts along the body axis.
    Uncoupled,
}

impl CouplingChoice {
    pub fn models(self) -> Vec<Model> {
        match self {
            CouplingChoice::Coupled => vec![Model::Coupled],
            CouplingChoice::Uncoupled => vec![Model::Uncoupled],
            CouplingChoice::Both => vec![Model::Coupled, Model::Uncoupled],
        }
    }
}

/// A change of one stage's equivalence ratio at `t_s`, applied over `ramp_s` (0: a step).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuelStep {
    pub t_s: f64,
    pub stage: u8,
    pub delta_phi: f64,
    #[serde(default)]
    pub ramp_s: f64,
}

/// An elevator offset added to the controller's command from `start_s` to `end_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElevatorDisturbance {
    pub start_s: f64,
    pub end_s: f64,
    pub delta_deg: f64,
}

/// The altitude reference h_r(t) the controller tracks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum AltitudeCommand {
    /// Hold the initial altitude. (A struct variant with no fields, not a unit variant, so
    /// that `deny_unknown_fields` refuses `{"kind": "hold", "anything": 1}`.)
    Hold {},
    /// Add `delta_m` to the reference at `t_s`.
    Step { t_s: f64, delta_m: f64 },
    /// Climb (or descend) at `rate_m_s` from `start_s` to `end_s`, then hold.
    Ramp {
        start_s: f64,
        end_s: f64,
        rate_m_s: f64,
    },
    /// From `start_s` to `end_s` the reference is the altitude at which a vehicle accelerating
    /// at `acceleration_m_s2` (default: the trim acceleration, so a fixed-fuel trim climbs)
    /// keeps the initial dynamic pressure; then it holds. The schedule is fixed in advance:
    /// a reference fed back from the actual speed would close a second, unstable loop
    /// (dh_r/dV = 2 H / V is about 9 m per m/s at Mach 5).
    ConstantQClimb {
        #[serde(default)]
        start_s: f64,
        end_s: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        acceleration_m_s2: Option<f64>,
    },
}

impl Default for AltitudeCommand {
    fn default() -> Self {
        AltitudeCommand::Hold {}
    }
}

/// Largest number of integration steps one run may take (keeps a page responsive).
pub const MAX_STEPS: f64 = 200_000.0;

/// The work budget: integration steps x models x combustor cells. The time loop evaluates
/// the engine at most once per step and model, and an evaluation costs in proportion to its
/// cells, so this bounds a run's worst case (every step an evaluation: about 15 s natively in
/// ram mode at the budget); a typical run evaluates the engine at one step in five to twenty.
/// The budget admits the largest step count at the default 30 cells for both models.
pub const MAX_WORK: f64 = MAX_STEPS * 2.0 * 30.0;

/// The range of the initial altitude, m: above 50 km no trim exists for this vehicle at
/// Mach 4-7 (too little dynamic pressure for any elevator), and below 5 km the dynamic
/// pressure is far outside anything the airframe or the inlet table describe.
pub const INITIAL_ALTITUDE_RANGE_M: (f64, f64) = (5_000.0, 50_000.0);

/// The fields whose JSON value is an array. Anywhere else an array is refused: serde would
/// otherwise read `"initial": [5, 22000]` as the struct's fields in order.
const ARRAY_FIELDS: [&str; 5] = [
    "fuel_steps",
    "elevator_disturbances",
    "q_diag",
    "injector_stations_m",
    "mixing_lengths_m",
];

impl Scenario {
    /// Parses scenario JSON, then validates it. A malformed value (a string for a number, a
    /// NaN token, 1e309) is reported with the path of its field, not only a column in a
    /// one-line share link.
    pub fn from_json(text: &str) -> Result<Scenario, Error> {
        let value: serde_json::Value = parse_with_path(text)?;
        refuse_misplaced_arrays(&value, "")?;
        let scenario: Scenario = serde_path_to_error::deserialize(value).map_err(|e| {
            let mut field = field_name(e.path(), "", e.inner());
            let message = e.into_inner().to_string();
            // serde names a missing field only in its message; the path ends at its parent.
            if let Some(missing) = missing_field(&message) {
                field = if field == "scenario" {
                    missing.to_string()
                } else {
                    format!("{field}.{missing}")
                };
            }
            Error::invalid(field, message)
        })?;
        scenario.validate()?;
        Ok(scenario)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scenario always serialises")
    }

    /// Range checks on every number, each error naming its field.
    pub fn validate(&self) -> Result<(), Error> {
        if self.version != SCENARIO_VERSION {
            return Err(Error::invalid(
                "version",
                format!(
                    "this build reads version {SCENARIO_VERSION}, not {}",
                    self.version
                ),
            ));
        }
        within("duration_s", self.duration_s, 0.1, 600.0)?;
        within("dt_s", self.dt_s, 1e-4, 0.05)?;
        within("sample_s", self.sample_s, self.dt_s, self.duration_s)?;
        if self.duration_s / self.dt_s > MAX_STEPS {
            return Err(Error::invalid(
                "dt_s",
                format!("duration_s / dt_s may be at most {MAX_STEPS} steps"),
            ));
        }
        self.validate_work()?;
        self.validate_initial()?;
        for (i, step) in self.fuel_steps.iter().enumerate() {
            let field = |name: &str| format!("fuel_steps[{i}].{name}");
            within(&field("t_s"), step.t_s, 0.0, self.duration_s)?;
            within(&field("ramp_s"), step.ramp_s, 0.0, self.duration_s)?;
            within(&field("delta_phi"), step.delta_phi, -2.0, 2.0)?;
            if step.stage != 1 && step.stage != 2 {
                return Err(Error::invalid(field("stage"), "must be 1 or 2"));
            }
        }
        for (i, d) in self.elevator_disturbances.iter().enumerate() {
            let field = |name: &str| format!("elevator_disturbances[{i}].{name}");
            within(&field("start_s"), d.start_s, 0.0, self.duration_s)?;
            within(&field("end_s"), d.end_s, d.start_s, self.duration_s)?;
            within(&field("delta_deg"), d.delta_deg, -10.0, 10.0)?;
        }
        self.validate_altitude_command()?;
        self.controller.validate()?;
        self.engine_params.validate()
    }

    fn validate_initial(&self) -> Result<(), Error> {
        let (mach_min, mach_max) = match self.engine {
            // The one-dimensional engine is defined over its inlet table.
            EngineKind::OneD => (4.0, 7.0),
            EngineKind::ParkerFit => (1.0, 15.0),
        };
        let init = &self.initial;
        within("initial.mach", init.mach, mach_min, mach_max)?;
        within(
            "initial.altitude_m",
            init.altitude_m,
            INITIAL_ALTITUDE_RANGE_M.0,
            INITIAL_ALTITUDE_RANGE_M.1,
        )?;
        within("initial.phi1", init.phi1, 0.0, 2.0)?;
        within("initial.phi2", init.phi2, 0.0, 2.0)?;
        Ok(())
    }

    /// Steps x models x combustor cells, the measure [`MAX_WORK`] bounds.
    pub fn work(&self) -> f64 {
        let steps = (self.duration_s / self.dt_s).round();
        let models = self.coupling.models().len() as f64;
        let cells = match self.engine {
            EngineKind::OneD => self.engine_params.combustor_cells as f64,
            // The fit costs about what one combustor cell does.
            EngineKind::ParkerFit => 1.0,
        };
        steps * models * cells
    }

    fn validate_work(&self) -> Result<(), Error> {
        let work = self.work();
        if work <= MAX_WORK {
            return Ok(());
        }
        let steps = (self.duration_s / self.dt_s).round();
        Err(Error::invalid(
            "dt_s",
            format!(
                "the run would take {steps} steps x {} model(s) x {} combustor cells = {work:.3e}, \
                 above the work budget of {MAX_WORK:.3e}: raise dt_s, shorten duration_s, \
                 lower engine_params.combustor_cells or run one model (coupling)",
                self.coupling.models().len(),
                self.engine_params.combustor_cells
            ),
        ))
    }

    fn validate_altitude_command(&self) -> Result<(), Error> {
        let d = self.duration_s;
        match self.altitude_command {
            AltitudeCommand::Hold {} => Ok(()),
            AltitudeCommand::Step { t_s, delta_m } => {
                within("altitude_command.t_s", t_s, 0.0, d)?;
                within("altitude_command.delta_m", delta_m, -5000.0, 5000.0).map(drop)
            }
            AltitudeCommand::Ramp {
                start_s,
                end_s,
                rate_m_s,
            } => {
                within("altitude_command.start_s", start_s, 0.0, d)?;
                within("altitude_command.end_s", end_s, start_s, d)?;
                within("altitude_command.rate_m_s", rate_m_s, -200.0, 200.0).map(drop)
            }
            AltitudeCommand::ConstantQClimb {
                start_s,
                end_s,
                acceleration_m_s2,
            } => {
                within("altitude_command.start_s", start_s, 0.0, d)?;
                within("altitude_command.end_s", end_s, start_s, d)?;
                if let Some(a) = acceleration_m_s2 {
                    within("altitude_command.acceleration_m_s2", a, -20.0, 20.0)?;
                }
                Ok(())
            }
        }
    }
}

/// `min <= value <= max`, or an error naming the field and the allowed range.
fn within(field: &str, value: f64, min: f64, max: f64) -> Result<f64, Error> {
    if value.is_finite() && (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(Error::invalid(
            field,
            format!(
                "{} is outside the allowed range [{}, {}]",
                shown(value),
                shown(min),
                shown(max)
            ),
        ))
    }
}

/// Parses JSON text, naming the field of a syntax error (a NaN token, an unterminated value).
fn parse_with_path(text: &str) -> Result<serde_json::Value, Error> {
    let mut deserializer = serde_json::Deserializer::from_str(text);
    let value: serde_json::Value =
        serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
            let field = field_name(e.path(), text, e.inner());
            Error::invalid(field, e.into_inner().to_string())
        })?;
    deserializer
        .end()
        .map_err(|e| Error::invalid("scenario", e.to_string()))?;
    Ok(value)
}

/// The field a serde_path_to_error path names. It writes the root as "." and a position it
/// cannot name (a syntax error between two members, after a value) as "?": that is the
/// member whose key comes last before the error in the text.
fn field_name(path: &serde_path_to_error::Path, text: &str, error: &serde_json::Error) -> String {
    let mut parts: Vec<String> = path
        .to_string()
        .split('.')
        .filter(|part| !part.is_empty())
        .map(str::to_string)
        .collect();
    if parts.last().is_some_and(|p| p == "?") {
        parts.pop();
        if let Some(key) = key_before(text, error.line(), error.column()) {
            parts.push(key);
        }
    }
    if parts.is_empty() {
        "scenario".into()
    } else {
        parts.join(".")
    }
}

/// The field serde's "missing field `name`" message names.
fn missing_field(message: &str) -> Option<&str> {
    let rest = message.strip_prefix("missing field `")?;
    rest.split('`').next()
}

/// The last object key (`"name":`) that starts before line `line`, column `column` (1-based,
/// as serde_json counts).
fn key_before(text: &str, line: usize, column: usize) -> Option<String> {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let end = (line_start + column).min(text.len());
    let before = text.get(..end)?;
    let mut search = before;
    while let Some(colon) = search.rfind(':') {
        let head = search[..colon].trim_end();
        if let Some(name) = head.strip_suffix('"') {
            if let Some(open) = name.rfind('"') {
                return Some(name[open + 1..].to_string());
            }
        }
        search = &search[..colon];
    }
    None
}

/// Refuses an array anywhere but at [`ARRAY_FIELDS`] (whose elements are never arrays).
fn refuse_misplaced_arrays(value: &serde_json::Value, path: &str) -> Result<(), Error> {
    use serde_json::Value;
    match value {
        Value::Object(map) => map.iter().try_for_each(|(key, v)| {
            let field = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            match v {
                Value::Array(items) if ARRAY_FIELDS.contains(&key.as_str()) => {
                    items.iter().enumerate().try_for_each(|(i, item)| {
                        let element = format!("{field}[{i}]");
                        if item.is_array() {
                            return Err(Error::invalid(element, "an array is not allowed here"));
                        }
                        refuse_misplaced_arrays(item, &element)
                    })
                }
                Value::Array(_) => Err(Error::invalid(
                    field,
                    "an array is not allowed here (a value, or an object with named fields)",
                )),
                _ => refuse_misplaced_arrays(v, &field),
            }
        }),
        _ => Ok(()),
    }
}

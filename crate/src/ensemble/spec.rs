//! The ensemble spec, versioned JSON validated like a scenario:
//! `{"version": 1, "base": SCENARIO | {"preset": NAME}, "sweep": [{"path", "from", "to",
//! "steps"}]}` (one or two axes) or `{"version": 1, "base": ..., "monte_carlo": {"runs",
//! "seed", "dispersions": [{"path", "normal": {"mean", "sd"}} | {"path", "uniform": {"low",
//! "high"}} | {"path", "log_normal": {"median", "sigma"}}]}}`. The field names are an interface:
//! extend, never rename.

use super::sampling::Stream;
use crate::error::Error;
use crate::sim::scenario::{json_reason, syntax_error_field};
use crate::sim::{paths, presets, Scenario};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;

/// The spec format version this build reads.
pub const ENSEMBLE_VERSION: u32 = 1;
/// Most runs one ensemble may have (the work of each is bounded by the scenario's own budget).
pub const MAX_RUNS: usize = 100_000;
/// The largest seed: 2^53 - 1, the largest integer a JavaScript number (the page's JSON)
/// holds exactly, so that a spec's draws are the same on the page as on the command line.
pub const MAX_SEED: u64 = (1 << 53) - 1;
/// Most points on one sweep axis.
pub const MAX_SWEEP_STEPS: usize = 1_001;
/// Draws tried for a value inside a dispersed field's range before the run is given up.
const TRUNCATION_TRIES: usize = 1_000;
/// Least share of a distribution inside its field's range: below it the spec is refused. At
/// it, all [`TRUNCATION_TRIES`] draws of a run fall outside with probability 0.99^1000, 4e-5.
pub const MIN_MASS_IN_RANGE: f64 = 0.01;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnsembleSpec {
    pub version: u32,
    /// A scenario, or `{"preset": NAME}`.
    pub base: Value,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<Vec<SweepAxis>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<MonteCarlo>,
}

/// `steps` evenly spaced values of the field at `path` from `from` to `to`, both included.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepAxis {
    pub path: String,
    pub from: f64,
    pub to: f64,
    pub steps: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonteCarlo {
    pub runs: usize,
    pub seed: u64,
    pub dispersions: Vec<Dispersion>,
}

/// A field's distribution, truncated to the field's declared range (by redrawing). Read as
/// `{"path", "normal" | "uniform" | "log_normal": {...}}` with exactly one distribution and no
/// other key (serde's `flatten` would let unknown keys through).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "DispersionJson", into = "DispersionJson")]
pub struct Dispersion {
    pub path: String,
    pub distribution: Distribution,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    Normal { mean: f64, sd: f64 },
    Uniform { low: f64, high: f64 },
    LogNormal { median: f64, sigma: f64 },
}

/// A dispersion's JSON form: each distribution a key of its own, strict in its parameters.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DispersionJson {
    path: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    normal: Option<NormalJson>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    uniform: Option<UniformJson>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    log_normal: Option<LogNormalJson>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct NormalJson {
    mean: f64,
    sd: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct UniformJson {
    low: f64,
    high: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LogNormalJson {
    median: f64,
    sigma: f64,
}

impl TryFrom<DispersionJson> for Dispersion {
    type Error = String;

    fn try_from(json: DispersionJson) -> Result<Dispersion, String> {
        let given: Vec<Distribution> = [
            json.normal.map(|n| Distribution::Normal {
                mean: n.mean,
                sd: n.sd,
            }),
            json.uniform.map(|u| Distribution::Uniform {
                low: u.low,
                high: u.high,
            }),
            json.log_normal.map(|l| Distribution::LogNormal {
                median: l.median,
                sigma: l.sigma,
            }),
        ]
        .into_iter()
        .flatten()
        .collect();
        match given[..] {
            [distribution] => Ok(Dispersion {
                path: json.path,
                distribution,
            }),
            _ => Err(format!(
                "give exactly one distribution (normal, uniform or log_normal), not {}",
                given.len()
            )),
        }
    }
}

impl From<Dispersion> for DispersionJson {
    fn from(d: Dispersion) -> DispersionJson {
        let mut json = DispersionJson {
            path: d.path,
            normal: None,
            uniform: None,
            log_normal: None,
        };
        match d.distribution {
            Distribution::Normal { mean, sd } => json.normal = Some(NormalJson { mean, sd }),
            Distribution::Uniform { low, high } => json.uniform = Some(UniformJson { low, high }),
            Distribution::LogNormal { median, sigma } => {
                json.log_normal = Some(LogNormalJson { median, sigma })
            }
        }
        json
    }
}

impl Distribution {
    fn draw(&self, s: &mut Stream) -> f64 {
        match *self {
            Distribution::Normal { mean, sd } => mean + sd * s.normal(),
            Distribution::Uniform { low, high } => low + (high - low) * s.uniform(),
            Distribution::LogNormal { median, sigma } => {
                median * crate::numerics::math::exp(sigma * s.normal())
            }
        }
    }

    /// The probability of a draw in [lo, hi].
    pub fn mass_within(&self, lo: f64, hi: f64) -> f64 {
        let inside = |v: f64| f64::from(u8::from((lo..=hi).contains(&v)));
        // The standard normal's distribution function.
        let cdf = |x: f64| 0.5 * libm::erfc(-x / std::f64::consts::SQRT_2);
        match *self {
            Distribution::Normal { mean, sd: 0.0 } => inside(mean),
            Distribution::Normal { mean, sd } => cdf((hi - mean) / sd) - cdf((lo - mean) / sd),
            Distribution::Uniform { low, high } if high == low => inside(low),
            Distribution::Uniform { low, high } => {
                (hi.min(high) - lo.max(low)).max(0.0) / (high - low)
            }
            Distribution::LogNormal { median, sigma: 0.0 } => inside(median),
            Distribution::LogNormal { median, sigma } => {
                let z = |v: f64| {
                    if v > 0.0 {
                        cdf(crate::numerics::math::ln(v / median) / sigma)
                    } else {
                        0.0
                    }
                };
                z(hi) - z(lo)
            }
        }
    }

    fn validate(&self, field: &str) -> Result<(), Error> {
        let finite = |name: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(Error::invalid(
                    format!("{field}.{name}"),
                    "must be a finite number",
                ))
            }
        };
        // Each distribution's parameters, then the rule they must meet and where it is told.
        let (kind, parameters, valid, rule_field, rule) = match *self {
            Distribution::Normal { mean, sd } => (
                "normal",
                [("mean", mean), ("sd", sd)],
                sd >= 0.0,
                "normal.sd",
                "must be at least 0",
            ),
            Distribution::Uniform { low, high } => (
                "uniform",
                [("low", low), ("high", high)],
                high >= low,
                "uniform.high",
                "must be at least low",
            ),
            Distribution::LogNormal { median, sigma } => (
                "log_normal",
                [("median", median), ("sigma", sigma)],
                median > 0.0 && sigma >= 0.0,
                "log_normal",
                "needs median > 0 and sigma >= 0",
            ),
        };
        for (name, value) in parameters {
            finite(&format!("{kind}.{name}"), value)?;
        }
        if !valid {
            return Err(Error::invalid(format!("{field}.{rule_field}"), rule));
        }
        Ok(())
    }
}

impl EnsembleSpec {
    /// Parses a spec, naming the field of a malformed value. A position serde_path_to_error
    /// cannot name (`?`: between members, a key cut short) is its parent's; text after the
    /// spec is refused.
    pub fn from_json(text: &str) -> Result<EnsembleSpec, Error> {
        let mut de = serde_json::Deserializer::from_str(text);
        let spec: EnsembleSpec = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let field = syntax_error_field(e.path(), text, e.inner(), "ensemble");
            Error::invalid(field, json_reason(&e.into_inner()))
        })?;
        de.end()
            .map_err(|e| Error::invalid("ensemble", json_reason(&e)))?;
        Ok(spec)
    }

    /// The base scenario as JSON, every default filled in (so that any field can be set).
    /// Its errors name their field within `base` (`base.initial.mach`).
    pub fn base_value(&self) -> Result<Value, Error> {
        let Some(object) = self.base.as_object() else {
            return Err(Error::invalid(
                "base",
                "must be a scenario (an object) or {\"preset\": NAME}",
            ));
        };
        let scenario = match object.get("preset") {
            Some(name) if object.len() == 1 => {
                let name = name.as_str().ok_or_else(|| {
                    Error::invalid("base.preset", format!("{name} is not a preset's name"))
                })?;
                presets::preset(name).ok_or_else(|| {
                    Error::invalid(
                        "base.preset",
                        format!("no preset '{name}' (one of {})", presets::NAMES.join(", ")),
                    )
                })?
            }
            _ => Scenario::from_json(&self.base.to_string()).map_err(|e| e.within("base"))?,
        };
        serde_json::to_value(&scenario)
            .map_err(|e| Error::Internal(format!("the base scenario: {e}")))
    }

    pub fn run_count(&self) -> usize {
        match (&self.sweep, &self.monte_carlo) {
            (Some(axes), None) => axes.iter().map(|a| a.steps).product(),
            (None, Some(mc)) => mc.runs,
            _ => 0,
        }
    }

    /// The spec's checks: the version, one kind of ensemble, paths that exist in the base and
    /// hold numbers, sizes within the caps, distributions that make sense.
    pub fn validate(&self, base: &Value) -> Result<(), Error> {
        if self.version != ENSEMBLE_VERSION {
            return Err(Error::invalid(
                "version",
                format!(
                    "{} is not a version this build reads ({ENSEMBLE_VERSION})",
                    self.version
                ),
            ));
        }
        match (&self.sweep, &self.monte_carlo) {
            (Some(axes), None) => validate_sweep(axes, base)?,
            (None, Some(mc)) => validate_monte_carlo(mc, base)?,
            _ => {
                return Err(Error::invalid(
                    "ensemble",
                    "give either \"sweep\" or \"monte_carlo\", not both or neither",
                ))
            }
        }
        let runs = self.run_count();
        if runs == 0 || runs > MAX_RUNS {
            return Err(Error::invalid(
                if self.sweep.is_some() {
                    "sweep"
                } else {
                    "monte_carlo.runs"
                },
                format!("the ensemble has {runs} runs: 1 to {MAX_RUNS}"),
            ));
        }
        Ok(())
    }

    /// The values run `index` gives its fields: a sweep's grid point (the first axis varying
    /// slowest), or a Monte Carlo's draws, truncated to the ranges of `scenario` (the base, read
    /// once by the prepared ensemble, not per run).
    pub fn inputs_in(
        &self,
        scenario: &Scenario,
        index: usize,
    ) -> Result<BTreeMap<String, f64>, Error> {
        let Some(mc) = &self.monte_carlo else {
            return Ok(self.sweep_inputs(index));
        };
        let mut inputs = BTreeMap::new();
        for (d, dispersion) in mc.dispersions.iter().enumerate() {
            let range = scenario.range_at(&dispersion.path);
            let v = truncated_draw(&dispersion.distribution, range, mc.seed, index, d).ok_or_else(
                || {
                    Error::invalid(
                        format!("monte_carlo.dispersions[{d}]"),
                        format!(
                            "{TRUNCATION_TRIES} draws all fell outside {}'s range{}",
                            dispersion.path,
                            range.map_or(String::new(), |(lo, hi)| format!(" [{lo}, {hi}]"))
                        ),
                    )
                },
            )?;
            inputs.insert(dispersion.path.clone(), v);
        }
        Ok(inputs)
    }

    /// A sweep's grid point `index` (the first axis varying slowest); none without a sweep.
    fn sweep_inputs(&self, index: usize) -> BTreeMap<String, f64> {
        let mut inputs = BTreeMap::new();
        let mut rest = index;
        for axis in self.sweep.iter().flatten().rev() {
            let k = rest % axis.steps.max(1);
            rest /= axis.steps.max(1);
            inputs.insert(axis.path.clone(), axis.value(k));
        }
        inputs
    }
}

impl SweepAxis {
    /// Value `k` of the axis: `from + k (to - from) / (steps - 1)`, exactly `to` at the end.
    pub fn value(&self, k: usize) -> f64 {
        if self.steps <= 1 {
            return self.from;
        }
        if k + 1 == self.steps {
            return self.to;
        }
        self.from + (self.to - self.from) * k as f64 / (self.steps - 1) as f64
    }
}

/// The field an axis or a dispersion varies: a real-valued number of the base with a declared
/// range (a count or a choice cannot take the values between; a field with no range could be
/// given any number, even one the run cannot hold). Its range, resolved in the base.
fn varied_field(base: &Value, path: &str, field: &str) -> Result<(f64, f64), Error> {
    let at = format!("{field}.path");
    paths::get(base, path, &at)?;
    if !paths::is_real(base, path) {
        return Err(Error::invalid(
            at,
            format!(
                "'{path}' is a whole number (a count or a choice): only real-valued fields vary"
            ),
        ));
    }
    // The base as a scenario, for the field's declared range.
    let scenario: Scenario = serde_json::from_value(base.clone())
        .map_err(|e| Error::Internal(format!("the base scenario: {e}")))?;
    scenario.range_at(path).ok_or_else(|| {
        Error::invalid(
            at,
            format!("'{path}' has no declared range to keep its values within"),
        )
    })
}

fn validate_sweep(axes: &[SweepAxis], base: &Value) -> Result<(), Error> {
    if axes.is_empty() || axes.len() > 2 {
        return Err(Error::invalid("sweep", "give one or two axes"));
    }
    for (i, axis) in axes.iter().enumerate() {
        let field = format!("sweep[{i}]");
        let (lo, hi) = varied_field(base, &axis.path, &field)?;
        if !(axis.from.is_finite() && axis.to.is_finite()) {
            return Err(Error::invalid(
                format!("{field}.from"),
                "from and to must be finite",
            ));
        }
        // A sweep past the field's range is refused here, at its end, rather than run as
        // failed runs.
        for (end, v) in [("from", axis.from), ("to", axis.to)] {
            if !(lo..=hi).contains(&v) {
                return Err(Error::invalid(
                    format!("{field}.{end}"),
                    format!("{v} is outside {}'s range [{lo}, {hi}]", axis.path),
                ));
            }
        }
        if !(1..=MAX_SWEEP_STEPS).contains(&axis.steps) {
            return Err(Error::invalid(
                format!("{field}.steps"),
                format!("{} is outside 1 to {MAX_SWEEP_STEPS}", axis.steps),
            ));
        }
    }
    if axes.len() == 2 && axes[0].path == axes[1].path {
        return Err(Error::invalid(
            "sweep[1].path",
            "sweeps the same field as sweep[0]",
        ));
    }
    Ok(())
}

fn validate_monte_carlo(mc: &MonteCarlo, base: &Value) -> Result<(), Error> {
    if mc.seed > MAX_SEED {
        return Err(Error::invalid(
            "monte_carlo.seed",
            format!(
                "{} is above {MAX_SEED} (2^53 - 1, the largest whole number the page's JSON \
                 holds exactly)",
                mc.seed
            ),
        ));
    }
    for (d, dispersion) in mc.dispersions.iter().enumerate() {
        let field = format!("monte_carlo.dispersions[{d}]");
        let (lo, hi) = varied_field(base, &dispersion.path, &field)?;
        dispersion.distribution.validate(&field)?;
        if mc.dispersions[..d]
            .iter()
            .any(|o| o.path == dispersion.path)
        {
            return Err(Error::invalid(
                format!("{field}.path"),
                "disperses a field twice",
            ));
        }
        let mass = dispersion.distribution.mass_within(lo, hi);
        if mass < MIN_MASS_IN_RANGE {
            return Err(Error::invalid(
                field,
                format!(
                    "{} of the distribution lies in {}'s range [{lo}, {hi}]: at least {} must \
                     (draws outside it are drawn again)",
                    percent(mass),
                    dispersion.path,
                    percent(MIN_MASS_IN_RANGE)
                ),
            ));
        }
    }
    Ok(())
}

fn percent(p: f64) -> String {
    format!("{} %", crate::error::shown(100.0 * p))
}

/// A draw inside `range` (redrawn until it is, at most TRUNCATION_TRIES times).
fn truncated_draw(
    distribution: &Distribution,
    range: Option<(f64, f64)>,
    seed: u64,
    run: usize,
    dispersion: usize,
) -> Option<f64> {
    let mut stream = Stream::new(seed, run, dispersion);
    (0..TRUNCATION_TRIES)
        .map(|_| distribution.draw(&mut stream))
        .find(|v| range.is_none_or(|(lo, hi)| *v >= lo && *v <= hi))
}

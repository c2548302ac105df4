//! A declared range of one input field: its bounds, unit and path, written once. The scenario
//! (`sim::scenario::SCENARIO_RANGES`), the engine parameters (`engine::params::PARAM_RANGES`),
//! the queries, the atmosphere's departures and the ensemble's truncation of draws check their
//! numbers with [`Range::check`] (one refusal wording), and the schema publishes the same values.

use crate::error::{shown, Error};

/// One end of a declared range: a number, or the value of another field of the same object
/// (the scenario's checks also resolve its top-level fields, such as `duration_s`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    At(f64),
    Field(&'static str),
}

/// The declared range of one numeric field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The field's path (`initial.altitude_m`, `engine_params.gamma`, `mach` for a query);
    /// `[]` stands for every element of a list.
    pub path: &'static str,
    pub min: Bound,
    pub max: Bound,
    /// The field's unit, as a refusal writes it ("" for a ratio).
    pub unit: &'static str,
    /// A whole number (the schema says so).
    pub integer: bool,
}

impl Range {
    /// A range between two numbers.
    pub const fn new(path: &'static str, min: f64, max: f64, unit: &'static str) -> Range {
        Range::between(path, Bound::At(min), Bound::At(max), unit)
    }

    /// A range whose ends may name other fields.
    pub const fn between(path: &'static str, min: Bound, max: Bound, unit: &'static str) -> Range {
        Range {
            path,
            min,
            max,
            unit,
            integer: false,
        }
    }

    /// The same range, of a whole number.
    pub const fn whole(self) -> Range {
        Range {
            integer: true,
            ..self
        }
    }

    /// The two numbers of a range whose ends are numbers (a compile-time error otherwise).
    pub const fn bounds(&self) -> (f64, f64) {
        match (self.min, self.max) {
            (Bound::At(min), Bound::At(max)) => (min, max),
            _ => panic!("a range whose ends are numbers"),
        }
    }

    /// The path of element `i` of a list: `fuel_steps[].t_s` -> `fuel_steps[2].t_s`.
    pub fn at(&self, i: usize) -> String {
        self.path.replacen("[]", &format!("[{i}]"), 1)
    }

    /// `value` within this range, whose ends are numbers; the refusal names [`Range::path`].
    pub fn check(&self, value: f64) -> Result<f64, Error> {
        let (min, max) = self.bounds();
        self.check_within(self.path, value, min, max)
    }

    /// `min <= value <= max` (the range's ends resolved), or a refusal naming `field` (a
    /// concrete path such as `fuel_steps[2].t_s`) with the range and its unit.
    pub fn check_within(&self, field: &str, value: f64, min: f64, max: f64) -> Result<f64, Error> {
        check(field, value, min, max, self.unit)
    }
}

/// `min <= value <= max`, finite, or an error naming `field`: the one wording of a refusal for
/// a number outside its declared range (`25 is outside the allowed range [0, 20] s`).
pub fn check(field: &str, value: f64, min: f64, max: f64, unit: &str) -> Result<f64, Error> {
    if value.is_finite() && (min..=max).contains(&value) {
        return Ok(value);
    }
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    Err(Error::invalid(
        field,
        format!(
            "{} is outside the allowed range [{}, {}]{unit}",
            shown(value),
            shown(min),
            shown(max)
        ),
    ))
}

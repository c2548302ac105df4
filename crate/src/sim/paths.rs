//! Scenario fields by path: `initial.mach`, `elevator_disturbances[0].delta_deg`,
//! `controller.q_diag[2]`, on the scenario's JSON form, so that a field is named as the
//! scenario file and the error messages name it.

use crate::error::Error;
use serde_json::Value;

/// One step of a path: an object's key, then an optional list index.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Step<'a> {
    key: &'a str,
    index: Option<usize>,
}

fn steps(path: &str) -> Option<Vec<Step<'_>>> {
    path.split('.')
        .map(|part| {
            let (key, index) = match part.split_once('[') {
                None => (part, None),
                Some((key, rest)) => (key, Some(rest.strip_suffix(']')?.parse().ok()?)),
            };
            (!key.is_empty()).then_some(Step { key, index })
        })
        .collect()
}

/// The number at `path` in `scenario`, an error naming `field` when there is none.
pub fn get(scenario: &Value, path: &str, field: &str) -> Result<f64, Error> {
    let node = walk(scenario, path, field)?;
    node.as_f64().ok_or_else(|| {
        Error::invalid(
            field,
            format!("'{path}' is not a number in the base scenario"),
        )
    })
}

/// Whether the number at `path` is a real-valued field: a scenario's JSON form writes those
/// as floating-point numbers, its counts and choices (`engine_params.combustor_cells`,
/// `fuel_steps[0].stage`, `version`) as integers.
pub fn is_real(scenario: &Value, path: &str) -> bool {
    walk(scenario, path, path).is_ok_and(Value::is_f64)
}

fn walk<'v>(scenario: &'v Value, path: &str, field: &str) -> Result<&'v Value, Error> {
    let bad = |why: String| Error::invalid(field, why);
    let steps =
        steps(path).ok_or_else(|| bad(format!("'{path}' is not a field path (a.b[0].c)")))?;
    let mut node = scenario;
    for step in steps {
        node = node.get(step.key).ok_or_else(|| {
            bad(format!(
                "the base scenario has no '{}' in '{path}'",
                step.key
            ))
        })?;
        if let Some(i) = step.index {
            node = node.get(i).ok_or_else(|| {
                bad(format!(
                    "the base scenario's '{}' has no element {i}",
                    step.key
                ))
            })?;
        }
    }
    Ok(node)
}

/// Sets the number at `path` (which must exist and hold a number) to `value`.
pub fn set(scenario: &mut Value, path: &str, value: f64) -> Result<(), Error> {
    // The same walk as `get`, which checked the path; here mutably.
    get(scenario, path, path)?;
    let mut node = scenario;
    for step in steps(path).unwrap_or_default() {
        node = &mut node[step.key];
        if let Some(i) = step.index {
            node = &mut node[i];
        }
    }
    *node = serde_json::Number::from_f64(value)
        .map(Value::Number)
        .ok_or_else(|| Error::invalid(path, format!("{value} is not a finite number")))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_name_object_keys_and_list_elements() {
        let mut v: Value = serde_json::json!({"initial": {"mach": 6.0},
            "elevator_disturbances": [{"delta_deg": 1.0}, {"delta_deg": 2.0}]});
        assert_eq!(get(&v, "initial.mach", "p").unwrap(), 6.0);
        set(&mut v, "elevator_disturbances[1].delta_deg", -3.5).unwrap();
        assert_eq!(v["elevator_disturbances"][1]["delta_deg"], -3.5);
        for bad in [
            "initial.altitude_m",
            "elevator_disturbances[2].delta_deg",
            "initial",
            "a..b",
            "x[",
            "x[-1]",
        ] {
            assert!(get(&v, bad, "p").is_err(), "{bad}");
        }
    }
}

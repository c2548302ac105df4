//! Reading a scenario's JSON: a syntax or type error named by its field's path, and arrays
//! refused where the format has none.

use super::Scenario;
use crate::error::Error;

/// The fields whose JSON value is an array. Anywhere else an array is refused: serde would
/// otherwise read `"initial": [5, 22000]` as the struct's fields in order.
const ARRAY_FIELDS: [&str; 6] = [
    "fuel_steps",
    "elevator_disturbances",
    "q_diag",
    "mach",
    "injector_stations_m",
    "mixing_lengths_m",
];

/// The fuel schedule's columns, lists at these paths only (their keys name numbers elsewhere).
const SCHEDULE_ARRAYS: [&str; 3] = [
    "fuel_schedule.mach",
    "fuel_schedule.phi1",
    "fuel_schedule.phi2",
];

impl Scenario {
    /// Parses scenario JSON, then validates it. A malformed value (a string for a number, a
    /// NaN token, 1e309) is reported with the path of its field, not only a column in a
    /// one-line share link.
    pub fn from_json(text: &str) -> Result<Scenario, Error> {
        let value: serde_json::Value = parse_with_path(text)?;
        refuse_misplaced_arrays(&value, "")?;
        let scenario: Scenario = serde_path_to_error::deserialize(value).map_err(|e| {
            let mut field = field_name(e.path(), "scenario");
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
}

/// Parses JSON text, naming the field of a syntax error (a NaN token, an unterminated value).
fn parse_with_path(text: &str) -> Result<serde_json::Value, Error> {
    let mut deserializer = serde_json::Deserializer::from_str(text);
    let value: serde_json::Value =
        serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
            let field = syntax_error_field(e.path(), text, e.inner(), "scenario");
            Error::invalid(field, json_reason(&e.into_inner()))
        })?;
    deserializer
        .end()
        .map_err(|e| Error::invalid("scenario", json_reason(&e)))?;
    Ok(value)
}

/// The field a serde_path_to_error path names, or `root` for the whole value. The path
/// writes the root as "." and a position it cannot name as "?"; that one is the enclosing
/// object's.
fn field_name(path: &serde_path_to_error::Path, root: &str) -> String {
    let path = path.to_string();
    let parts: Vec<&str> = path
        .split('.')
        .filter(|part| !part.is_empty() && *part != "?")
        .collect();
    named_or_root(parts.join("."), root)
}

/// The field of a syntax error in JSON `text`. Where serde_path_to_error cannot name the
/// position ("?": a key cut short, a fault between two members) the text's own structure
/// does: the member whose value was last begun, or the enclosing object where the error is
/// inside a key or after a comma.
pub(crate) fn syntax_error_field(
    path: &serde_path_to_error::Path,
    text: &str,
    error: &serde_json::Error,
    root: &str,
) -> String {
    if !path.to_string().contains('?') {
        return field_name(path, root);
    }
    let line_start: usize = text
        .split_inclusive('\n')
        .take(error.line().saturating_sub(1))
        .map(str::len)
        .sum();
    // serde_json's column is 1-based at the offending byte, or at the last byte read when
    // the text ends.
    let column = if error.is_eof() {
        error.column()
    } else {
        error.column().saturating_sub(1)
    };
    let offset = (line_start + column).min(text.len());
    named_or_root(json_path_at(&text.as_bytes()[..offset]), root)
}

/// An empty path names nothing a reader could find: the text as a whole.
fn named_or_root(field: String, root: &str) -> String {
    if field.is_empty() {
        root.into()
    } else {
        field
    }
}

/// The member path (`initial.mach`, `fuel_steps[1].t_s`) at the end of a JSON prefix.
fn json_path_at(prefix: &[u8]) -> String {
    enum Frame {
        Object { key: Option<String> },
        Array { index: usize },
    }
    let mut frames: Vec<Frame> = Vec::new();
    let mut string: Option<(Vec<u8>, bool)> = None; // (bytes so far, is a key)
    let mut escaped = false;
    for &byte in prefix {
        if let Some((bytes, is_key)) = string.as_mut() {
            match byte {
                _ if escaped => escaped = false,
                b'\\' => escaped = true,
                b'"' => {
                    if *is_key {
                        let key = String::from_utf8_lossy(bytes).into_owned();
                        if let Some(Frame::Object { key: slot }) = frames.last_mut() {
                            *slot = Some(key);
                        }
                    }
                    string = None;
                    continue;
                }
                _ => {}
            }
            bytes.push(byte);
            continue;
        }
        match byte {
            b'{' => frames.push(Frame::Object { key: None }),
            b'[' => frames.push(Frame::Array { index: 0 }),
            b'}' | b']' => {
                frames.pop();
            }
            b',' => match frames.last_mut() {
                Some(Frame::Object { key }) => *key = None,
                Some(Frame::Array { index }) => *index += 1,
                None => {}
            },
            b'"' => {
                let is_key = matches!(frames.last(), Some(Frame::Object { key: None }));
                string = Some((Vec::new(), is_key));
            }
            _ => {}
        }
    }
    // A key still open at the end is not yet a member: its object is the place.
    let open_key = matches!(string, Some((_, true)));
    let mut path = String::new();
    let last = frames.len().saturating_sub(1);
    for (i, frame) in frames.iter().enumerate() {
        match frame {
            Frame::Object { key: Some(key) } if !(open_key && i == last) => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(key);
            }
            Frame::Object { .. } => {}
            Frame::Array { index } => path.push_str(&format!("[{index}]")),
        }
    }
    path
}

/// serde_json's message, saying in words when the text ends before the JSON does.
pub(crate) fn json_reason(error: &serde_json::Error) -> String {
    if error.is_eof() {
        format!("the text ends before the JSON is complete ({error})")
    } else {
        error.to_string()
    }
}

/// The field serde's "missing field `name`" message names.
fn missing_field(message: &str) -> Option<&str> {
    let rest = message.strip_prefix("missing field `")?;
    rest.split('`').next()
}

/// Refuses an array anywhere but at [`ARRAY_FIELDS`] and [`SCHEDULE_ARRAYS`] (whose elements are never arrays).
fn refuse_misplaced_arrays(value: &serde_json::Value, path: &str) -> Result<(), Error> {
    use serde_json::Value;
    match value {
        Value::Object(map) => map.iter().try_for_each(|(key, v)| {
            if key.is_empty() {
                // No field of the scenario has an empty name; say where the key is.
                let at = if path.is_empty() { "scenario" } else { path };
                return Err(Error::invalid(at, "has a key \"\" (no field is named so)"));
            }
            let field = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            match v {
                Value::Array(items)
                    if ARRAY_FIELDS.contains(&key.as_str())
                        || SCHEDULE_ARRAYS.contains(&field.as_str()) =>
                {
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

//! A unit enum's names as JSON writes them (`scram`, `coupled`, `length`), serde-driven: the
//! one converter, both ways, for every enum of names (the CSV's and the binding's name
//! columns, the schema's choices, the command line's options).

use serde::de::DeserializeOwned;
use serde::Serialize;

/// The value's name as JSON writes it; `None` for a value that is not a name (`null`).
pub fn try_name<T: Serialize>(value: &T) -> Option<String> {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => Some(s),
        _ => None,
    }
}

/// The value's name as JSON writes it ("" for a value that is not a name).
pub fn name<T: Serialize>(value: &T) -> String {
    try_name(value).unwrap_or_default()
}

/// The value a name stands for, or serde's reason (the names it expected).
pub fn parse<T: DeserializeOwned>(name: &str) -> Result<T, String> {
    serde_json::from_value(serde_json::Value::String(name.to_string())).map_err(|e| e.to_string())
}

//! The browser binding: a thin skin over the core (`api` and, later, `sim`).
//!
//! Inputs cross as JSON text, parsed by serde_json exactly as the command line parses them, so
//! unknown or misspelt fields are rejected the same way (serde-wasm-bindgen's object reader
//! skips fields it does not know). Outputs cross as plain JS objects (serde-wasm-bindgen).
//! Every function returns `{ ok: value }` or `{ error: message }`: errors are values across the
//! boundary, never traps or exceptions the page could forget to catch.

use crate::api::{self, OperatingPointQuery};
use serde::Serialize;
use wasm_bindgen::prelude::*;

#[derive(Serialize)]
#[serde(rename_all = "lowercase")]
enum Answer<T: Serialize> {
    Ok(T),
    Error(String),
}

fn answer<T: Serialize>(result: Result<T, crate::Error>) -> JsValue {
    let answer = match result {
        Ok(value) => Answer::Ok(value),
        Err(e) => Answer::Error(e.to_string()),
    };
    answer
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .unwrap_or_else(|e| JsValue::from_str(&format!("serialisation failed: {e}")))
}

fn parse<T: serde::de::DeserializeOwned>(what: &str, json: &str) -> Result<T, crate::Error> {
    serde_json::from_str(json).map_err(|e| crate::Error::invalid(what, e.to_string()))
}

/// `trim` as on the command line; `query` has the fields of [`OperatingPointQuery`].
#[wasm_bindgen]
pub fn trim(query_json: &str) -> JsValue {
    answer(
        parse::<OperatingPointQuery>("trim query", query_json).and_then(|q| api::trim_report(&q)),
    )
}

/// `linearize` as on the command line.
#[wasm_bindgen]
pub fn linearize(query_json: &str) -> JsValue {
    answer(
        parse::<OperatingPointQuery>("linearize query", query_json)
            .and_then(|q| api::linearization_report(&q)),
    )
}

/// The crate version, so the page can show which core it runs.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

//! The browser binding: a thin skin over the core. Inputs and outputs cross as plain JS objects
//! (serde-wasm-bindgen); every core error becomes a rejected value `{ error: message }`, never a
//! trap.

use wasm_bindgen::prelude::*;

fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, JsValue> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsValue::from_str(&e.to_string()))
}

fn error_to_js(e: impl std::fmt::Display) -> JsValue {
    JsValue::from_str(&e.to_string())
}

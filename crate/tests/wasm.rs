//! The core and its browser binding, run as WebAssembly (in Node, and in headless Chromium with
//! WASM_BINDGEN_USE_BROWSER=1; see build.sh). The numbers asserted are the same published ones
//! the native tests check: the page must show what the core computes.
#![cfg(target_arch = "wasm32")]

use aeroprop::control::linearize;
use aeroprop::vehicle::{parker_reference, trim};
use serde::Deserialize;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum Answer<T> {
    Ok(T),
    Error(String),
}

fn call<T: serde::de::DeserializeOwned>(
    f: fn(&str) -> JsValue,
    query: serde_json::Value,
) -> Answer<T> {
    serde_wasm_bindgen::from_value(f(&query.to_string())).unwrap()
}

#[wasm_bindgen_test]
fn published_reference_trim_as_wasm() {
    let (vehicle, engine, request) = parker_reference();
    let t = trim(&vehicle, &engine, &request).unwrap();
    assert!((t.state.alpha_rad.to_degrees() - 1.6443).abs() < 1e-3);
    assert!((t.delta_e_rad.to_degrees() - 12.539).abs() < 2e-3);
    assert!((t.fuel.phi1 - 0.26807).abs() < 2e-5);
    let eig = linearize(&vehicle, &engine, &t).unwrap().eigenvalues();
    assert!((eig[0].re - 1.694).abs() < 2e-3, "{eig:?}");
}

#[derive(Deserialize)]
struct TrimAnswer {
    alpha_deg: f64,
    delta_e_deg: f64,
    phi1: f64,
    vdot_m_s2: f64,
}

#[wasm_bindgen_test]
fn binding_returns_the_core_trim() {
    let query = serde_json::json!({"mach": 6.0, "altitude_m": 24000.0, "engine": "parker-fit"});
    let core = aeroprop::api::trim_report(&serde_json::from_value(query.clone()).unwrap()).unwrap();
    let Answer::Ok(page): Answer<TrimAnswer> = call(aeroprop::wasm::trim, query) else {
        panic!("binding returned an error")
    };
    assert_eq!(page.alpha_deg, core.alpha_deg);
    assert_eq!(page.delta_e_deg, core.delta_e_deg);
    assert_eq!(page.phi1, core.phi1);
    assert!(page.vdot_m_s2.abs() < 1e-6);
}

#[wasm_bindgen_test]
fn binding_turns_errors_into_values() {
    let bad_altitude = serde_json::json!({"mach": 6.0, "altitude_m": 200000.0});
    let Answer::Error(message): Answer<TrimAnswer> = call(aeroprop::wasm::trim, bad_altitude)
    else {
        panic!("an altitude outside the atmosphere must be an error")
    };
    assert!(message.contains("altitude_m"), "{message}");
    let unknown_field = serde_json::json!({"mach": 6.0, "altitude_m": 24000.0, "machh": 1});
    let Answer::Error(message): Answer<TrimAnswer> = call(aeroprop::wasm::trim, unknown_field)
    else {
        panic!("an unknown field must be an error")
    };
    assert!(message.contains("machh"), "{message}");
}

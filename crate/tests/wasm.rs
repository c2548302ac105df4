//! The core and its browser binding, run as WebAssembly (in Node, and in headless Chromium with
//! WASM_BINDGEN_USE_BROWSER=1; see build.sh). The numbers asserted are the same published ones
//! the native tests check: the page must show what the core computes.
#![cfg(target_arch = "wasm32")]

use aeroprop::control::linearize;
use aeroprop::vehicle::{parker_reference, trim};
use serde::Deserialize;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

/// `{ ok }` or `{ error, field? }`, as the binding answers.
#[derive(Deserialize)]
#[serde(untagged)]
enum Answer<T> {
    Ok {
        ok: T,
    },
    Error {
        error: String,
        #[allow(dead_code)]
        field: Option<String>,
    },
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
    let Answer::Ok { ok: page }: Answer<TrimAnswer> = call(aeroprop::wasm::trim, query) else {
        panic!("binding returned an error")
    };
    assert_eq!(page.alpha_deg, core.point.alpha_deg);
    assert_eq!(page.delta_e_deg, core.point.delta_e_deg);
    assert_eq!(page.phi1, core.point.phi1);
    assert!(page.vdot_m_s2.abs() < 1e-6);
}

#[wasm_bindgen_test]
fn binding_turns_errors_into_values() {
    let bad_altitude = serde_json::json!({"mach": 6.0, "altitude_m": 200000.0});
    let Answer::Error { error: message, .. }: Answer<TrimAnswer> =
        call(aeroprop::wasm::trim, bad_altitude)
    else {
        panic!("an altitude outside the atmosphere must be an error")
    };
    assert!(message.contains("altitude_m"), "{message}");
    let unknown_field = serde_json::json!({"mach": 6.0, "altitude_m": 24000.0, "machh": 1});
    let Answer::Error { error: message, .. }: Answer<TrimAnswer> =
        call(aeroprop::wasm::trim, unknown_field)
    else {
        panic!("an unknown field must be an error")
    };
    assert!(message.contains("machh"), "{message}");
}

/// The same outcome as the native `critical_engine_*` tests, through the page's binding:
/// typed-array columns, events, and the known divergence (no coupled unstart) alike.
#[wasm_bindgen_test]
fn critical_engine_preset_through_the_binding() {
    use aeroprop::wasm::SimulationHandle;
    use js_sys::{Array, Float64Array, Reflect};
    let get = |v: &JsValue, k: &str| Reflect::get(v, &JsValue::from_str(k)).unwrap();
    let scenario = get(&aeroprop::wasm::preset("critical-engine"), "ok")
        .as_string()
        .unwrap();
    let handle = SimulationHandle::from_json(&scenario).unwrap();
    let result = handle.result();
    let runs = Array::from(&get(&result, "runs"));
    assert_eq!(runs.length(), 2);
    for run in runs.iter() {
        let columns = get(&run, "columns");
        let margin = Float64Array::from(get(&columns, "margin")).to_vec();
        let t = Float64Array::from(get(&columns, "t_s")).to_vec();
        assert_eq!(margin.len(), 601);
        assert_eq!(t[300], 15.0);
        let at = |time: f64| margin[(time / 0.05).round() as usize];
        assert!(at(0.0) < 0.2 && at(15.0) > at(0.0) && at(30.0) > at(15.0));
        let events = Array::from(&get(&run, "events"));
        let unstarts = events
            .iter()
            .filter(|e| get(e, "kind").as_string().as_deref() == Some("unstart"))
            .count();
        assert_eq!(unstarts, 0, "{:?}", get(&run, "model"));
        // mode is a column, as the CLI writes it.
        let modes = Array::from(&get(&columns, "mode"));
        assert_eq!(modes.get(0).as_string().as_deref(), Some("ram"));
    }
    // The CSV the page exports is the command line's.
    let csv = handle.csv();
    assert!(csv.starts_with("t_s,mach,velocity_m_s,altitude_m,altitude_ref_m,alpha_deg"));
    assert_eq!(csv.lines().count(), 1 + 2 * 601);
}

#[wasm_bindgen_test]
fn a_bad_scenario_answers_an_error_naming_the_field() {
    let get = |v: &JsValue, k: &str| Reflect::get(v, &JsValue::from_str(k)).unwrap();
    use js_sys::Reflect;
    let bad = r#"{"version": 1, "initial": {"mach": 9.0, "altitude_m": 22000}}"#;
    let answer = aeroprop::wasm::simulate(bad);
    assert_eq!(
        get(&answer, "field").as_string().as_deref(),
        Some("initial.mach")
    );
    assert!(get(&answer, "error")
        .as_string()
        .unwrap()
        .contains("[4, 7]"));
}

#[wasm_bindgen_test]
fn operability_map_through_the_binding() {
    use js_sys::{Array, Reflect};
    let get = |v: &JsValue, k: &str| Reflect::get(v, &JsValue::from_str(k)).unwrap();
    let query =
        r#"{"mach": 5, "altitude_m": 22000, "alpha_deg": [2, 2.5, 2], "phi1": [0.5, 0.7, 5]}"#;
    let map = get(&aeroprop::wasm::operability_map(query), "ok");
    let boundary = Array::from(&get(&get(&map, "boundary"), "phi1_unstart"));
    let b0 = boundary.get(0).as_f64().unwrap();
    // The same boundary as the native map (crate/tests/cli.rs, engine::operability tests):
    // the unstart near phi1 0.56 at these alphas, falling as alpha rises.
    assert!((0.55..0.65).contains(&b0), "{b0}");
    assert!(boundary.get(1).as_f64().unwrap() < b0);
    let bad =
        aeroprop::wasm::operability_map(r#"{"mach": 5, "altitude_m": 22000, "phi1": [1, 0, 5]}"#);
    assert!(get(&bad, "error").as_string().unwrap().contains("phi1"));
}

/// Every number as an f64 (JS has no integers: 1.0 may come back as the integer 1).
fn as_f64(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Number(n) => serde_json::json!(n.as_f64().unwrap()),
        Value::Array(a) => Value::Array(a.into_iter().map(as_f64).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, v)| (k, as_f64(v))).collect()),
        other => other,
    }
}

/// The margins answer through the binding is the core's, and the handle's is the same.
#[wasm_bindgen_test]
fn margins_through_the_binding() {
    use js_sys::Reflect;
    let get = |v: &JsValue, k: &str| Reflect::get(v, &JsValue::from_str(k)).unwrap();
    let scenario = aeroprop::sim::presets::preset("critical-engine")
        .unwrap()
        .to_json();
    let core = serde_json::to_value(aeroprop::api::margins_report(&scenario).unwrap()).unwrap();
    let page: serde_json::Value =
        serde_wasm_bindgen::from_value(get(&aeroprop::wasm::margins(&scenario), "ok")).unwrap();
    let core = as_f64(core);
    assert_eq!(as_f64(page), core);
    let handle = aeroprop::wasm::SimulationHandle::from_json(&scenario).unwrap();
    let from_handle: serde_json::Value =
        serde_wasm_bindgen::from_value(get(&handle.margins(), "ok")).unwrap();
    assert_eq!(as_f64(from_handle), core);
    let bode = get(&handle.loop_responses(), "ok");
    let omega: Vec<f64> =
        serde_wasm_bindgen::from_value(get(&get(&bode, "coupled"), "omega_rad_s")).unwrap();
    assert_eq!(omega.len(), 301);
    let bad = aeroprop::wasm::margins(
        r#"{"version": 1, "initial": {"mach": 5, "altitude_m": 22000}, "controller": {"r": 0}}"#,
    );
    assert_eq!(
        get(&bad, "field").as_string().as_deref(),
        Some("controller.r")
    );
}

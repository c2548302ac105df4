//! The controller's design model (`controller.design_model`, docs/model.md section 7): the
//! paper's airframe-only model has no engine terms, a constant-thrust engine makes the two
//! design models one, the flown loops are those of the time loop, and refusals name the field.
#![cfg(not(target_arch = "wasm32"))]

use aeroprop::api;
use aeroprop::control::lqr::{self, LqrWeights};
use aeroprop::control::{linearize_as, DesignModel, ThrustView};
use aeroprop::engine::{FlightCondition, Fuel, Mode, Propulsion, ThrustModel};
use aeroprop::sim::{presets, Scenario, Simulation};
use aeroprop::vehicle::{trim, TrimKind, Vehicle};
use aeroprop::Error;

#[path = "common/trim_request.rs"]
mod trim_request;
use trim_request::trim_request;

fn with_design(name: &str, design_model: DesignModel) -> Scenario {
    let mut s = presets::preset(name).unwrap();
    s.controller.design_model = design_model;
    s
}

#[test]
fn the_presets_use_the_papers_airframe_design_model() {
    for name in presets::NAMES {
        let s = presets::preset(name).unwrap();
        assert_eq!(s.controller.design_model, DesignModel::Airframe, "{name}");
    }
    // The default travels in the scenario JSON and a scenario without it reads as airframe.
    let json = presets::preset("fuel-step").unwrap().to_json();
    assert!(json.contains("\"design_model\": \"airframe\""), "{json}");
    let bare = r#"{"version": 1, "initial": {"mach": 5, "altitude_m": 22000}}"#;
    let s = Scenario::from_json(bare).unwrap();
    assert_eq!(s.controller.design_model, DesignModel::Airframe);
    let other = r#"{"version": 1, "initial": {"mach": 5, "altitude_m": 22000},
                    "controller": {"design_model": "with-engine"}}"#;
    assert_eq!(
        Scenario::from_json(other).unwrap().controller.design_model,
        DesignModel::WithEngine
    );
}

#[test]
fn the_airframe_design_model_has_no_engine_terms() {
    for name in presets::NAMES {
        let airframe = Simulation::new(&with_design(name, DesignModel::Airframe)).unwrap();
        let lin = &airframe.design_linearization;
        // Thrust and thrust moment frozen at trim: every derivative exactly zero, and the
        // fuel column of B with them (phi1 acts only through the thrust).
        assert_eq!(lin.thrust_derivatives, [[0.0; 7]; 2], "{name}");
        assert!(
            lin.b.column(1).iter().all(|&v| v == 0.0),
            "{name}: {}",
            lin.b
        );
        // The engine-aware model has them: the one-d engine's thrust moves with alpha and V.
        let engine = Simulation::new(&with_design(name, DesignModel::WithEngine)).unwrap();
        let d = &engine.design_linearization.thrust_derivatives;
        assert!(
            d[0][0] != 0.0 && d[0][1] != 0.0 && d[1][1] != 0.0,
            "{name}: {d:?}"
        );
        assert_ne!(
            airframe.design.controller.gain,
            engine.design.controller.gain
        );
    }
}

/// A test double: thrust proportional to the fuel alone, whatever the flight condition.
struct ConstantThrust;

impl ThrustModel for ConstantThrust {
    fn propulsion(&self, _flight: &FlightCondition, fuel: Fuel) -> Result<Propulsion, Error> {
        let thrust = 2.0e5 * fuel.total();
        Ok(Propulsion {
            thrust_n_per_m: thrust,
            thrust_moment_nm_per_m: 2.5 * thrust,
            mdot_air_kg_s_per_m: None,
            margin: None,
            mode: Mode::Unmodelled,
        })
    }
}

#[test]
fn with_a_constant_thrust_engine_both_design_models_give_the_same_gain() {
    let vehicle = Vehicle::default();
    let request = trim_request(5.0, 22_000.0, TrimKind::FixedFuel, 0.33);
    let t = trim(&vehicle, &ConstantThrust, &request).unwrap();
    let weights = LqrWeights::default();
    let gain = |view: ThrustView| {
        let lin = linearize_as(&vehicle, &ConstantThrust, &t, view).unwrap();
        let d = lqr::design(&lin, &t, &weights, 0.5).unwrap();
        (lin.a, d.controller.gain)
    };
    let (a_frozen, k_frozen) = gain(ThrustView::Frozen);
    let (a_engine, k_engine) = gain(ThrustView::Coupled);
    assert_eq!(a_frozen, a_engine);
    assert_eq!(k_frozen, k_engine);
    // The check can fail: with the Parker fit (thrust cubic in alpha) at the same point the
    // two gains differ.
    let parker = aeroprop::engine::ParkerFit::new(2.5);
    let t = trim(&vehicle, &parker, &request).unwrap();
    let k = |view| {
        let lin = linearize_as(&vehicle, &parker, &t, view).unwrap();
        lqr::design(&lin, &t, &weights, 0.5)
            .unwrap()
            .controller
            .gain
    };
    let (kf, kc) = (k(ThrustView::Frozen), k(ThrustView::Coupled));
    assert!((kf[1] - kc[1]).abs() > 1e-3 * kc[1].abs(), "{kf:?} {kc:?}");
}

#[test]
fn an_engine_aware_design_flown_coupled_is_its_own_design_model() {
    // The with-engine design model is the coupled plant: its design poles are the coupled
    // flown loop's eigenvalues (to rounding: the loop's are computed after balancing). The
    // uncoupled loop's, and the airframe design's, differ by far more.
    // The largest distance between matching eigenvalues, relative to the spectral radius
    // (the slow speed mode near 0 is the most sensitive to rounding).
    let gap = |a: &[api::ComplexNumber], b: &[api::ComplexNumber]| {
        let modulus = |z: &api::ComplexNumber| (z.re * z.re + z.im * z.im).sqrt();
        let radius = a.iter().map(modulus).fold(0.0, f64::max);
        a.iter()
            .zip(b)
            .map(|(x, y)| ((x.re - y.re).powi(2) + (x.im - y.im).powi(2)).sqrt() / radius)
            .fold(0.0, f64::max)
    };
    for name in presets::NAMES {
        let r = api::margins_report(&with_design(name, DesignModel::WithEngine).to_json()).unwrap();
        assert!(
            gap(&r.design_poles, &r.closed_loop.coupled.eigenvalues) < 1e-9,
            "{name}: {:e}",
            gap(&r.design_poles, &r.closed_loop.coupled.eigenvalues)
        );
        assert!(
            gap(&r.design_poles, &r.closed_loop.uncoupled.eigenvalues) > 1e-3,
            "{name}"
        );
        let r = api::margins_report(&with_design(name, DesignModel::Airframe).to_json()).unwrap();
        assert!(
            gap(&r.design_poles, &r.closed_loop.coupled.eigenvalues) > 1e-3,
            "{name}"
        );
    }
}

#[test]
fn an_unstable_flown_loop_is_a_result_with_its_eigenvalue() {
    // Every preset's loop has the slow speed mode (V unweighted, K_V = 0) on the right of the
    // axis: a result, its eigenvalue first, not an error.
    let r = api::margins_report(&presets::preset("critical-engine").unwrap().to_json()).unwrap();
    for flown in [&r.closed_loop.coupled, &r.closed_loop.uncoupled] {
        let first = flown.eigenvalues[0];
        assert!(
            first.re > 0.0 && first.re < 0.01 && first.im == 0.0,
            "{first:?}"
        );
        assert!(flown.eigenvalues[1..].iter().all(|z| z.re < 0.0));
        assert!(flown.phase_margin_deg.is_some() && flown.delay_margin_s.is_some());
    }
}

#[test]
fn bad_weights_and_unstabilisable_designs_name_the_field() {
    let field_of = |e: Error| e.report().field;
    let mut s = presets::preset("elevator-disturbance").unwrap();
    s.controller.r = 0.0;
    let e = api::margins_report(&s.to_json()).unwrap_err();
    assert_eq!(field_of(e).as_deref(), Some("controller.r"));
    let mut s = presets::preset("elevator-disturbance").unwrap();
    s.controller.q_diag[2] = -1.0;
    let e = api::margins_report(&s.to_json()).unwrap_err();
    assert_eq!(field_of(e).as_deref(), Some("controller.q_diag[2]"));
    // No weight on any state: the unstable short-period mode is left unpenalised, and the
    // design is refused at `controller` (for both design models).
    for design in [DesignModel::Airframe, DesignModel::WithEngine] {
        let mut s = with_design("elevator-disturbance", design);
        s.controller.q_diag = [0.0; 6];
        let e = api::margins_report(&s.to_json()).unwrap_err();
        let report = e.report();
        assert_eq!(
            report.field.as_deref(),
            Some("controller"),
            "{}",
            report.message
        );
        assert_eq!(
            report.kind,
            aeroprop::error::ErrorKind::Infeasible,
            "{}",
            report.message
        );
    }
    let e = Scenario::from_json(
        r#"{"version": 1, "initial": {"mach": 5, "altitude_m": 22000},
            "controller": {"design_model": "engine"}}"#,
    )
    .unwrap_err();
    assert_eq!(field_of(e).as_deref(), Some("controller.design_model"));
}

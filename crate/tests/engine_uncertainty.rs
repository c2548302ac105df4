//! How far to trust the margin (docs/engine.md, "How far to trust the margin"): the margin at
//! the critical state (Mach 5 / 22 km, phi1 0.56 at its trim alpha) at each end of every
//! uncertain constant's plausible range, and its sensitivity to it, as the table prints them.
//! A characterisation of this model: the numbers are the model's own, not a reference's.

use aeroprop::api::{self, EngineQuery};

/// The critical trim's alpha (engine_calibration's trim, to the digits the table uses).
const CRITICAL_ALPHA_DEG: f64 = 2.2256102309960917;

fn query(engine_params: serde_json::Value) -> EngineQuery {
    serde_json::from_value(serde_json::json!({
        "mach": 5.0, "altitude_m": 22000.0, "alpha_deg": CRITICAL_ALPHA_DEG, "phi1": 0.56,
        "engine_params": engine_params}))
    .unwrap()
}

/// The margin as the table prints it: to three decimals, "unstart" when unstarted.
fn shown(engine_params: serde_json::Value) -> String {
    let r = api::engine_report(&query(engine_params)).unwrap();
    if r.shock_train.holds {
        format!("{:.3}", r.shock_train.margin)
    } else {
        "unstart".into()
    }
}

#[test]
fn the_margin_at_each_end_of_the_closures_ranges() {
    use serde_json::json;
    let sensitivities = api::engine_sensitivities(&query(json!({}))).unwrap();
    // (parameter, sensitivity key, low, high, margin at low, at high, d margin per unit).
    let rows = [
        (
            "combustion_efficiency",
            "combustion_efficiency",
            json!({"combustion_efficiency": 0.85}),
            json!({"combustion_efficiency": 0.95}),
            "0.303",
            "unstart",
            "-6.35",
        ),
        (
            "mixing length, stage 1",
            "mixing_lengths_m[0]",
            json!({"mixing_lengths_m": [0.5, 0.6]}),
            json!({"mixing_lengths_m": [0.7, 0.6]}),
            "unstart",
            "0.363",
            "5.34",
        ),
        (
            "combustor_area_ratio",
            "combustor_area_ratio",
            json!({"combustor_area_ratio": 1.9}),
            json!({"combustor_area_ratio": 2.1}),
            "unstart",
            "0.318",
            "3.74",
        ),
        (
            "fuel_temperature_k",
            "fuel_temperature_k",
            json!({"fuel_temperature_k": 600.0}),
            json!({"fuel_temperature_k": 1000.0}),
            "0.121",
            "unstart",
            "-0.00047",
        ),
        (
            "momentum_thickness_m",
            "momentum_thickness_m",
            json!({"momentum_thickness_m": 0.0025}),
            json!({"momentum_thickness_m": 0.0035}),
            "0.073",
            "0.008",
            "-64.5",
        ),
        (
            "skin_friction_coefficient",
            "skin_friction_coefficient",
            json!({"skin_friction_coefficient": 0.0015}),
            json!({"skin_friction_coefficient": 0.0025}),
            "0.042",
            "0.035",
            "-7.44",
        ),
        (
            "mixing_exponent",
            "mixing_exponent",
            json!({"mixing_exponent": 1.5}),
            json!({"mixing_exponent": 2.5}),
            "0.372",
            "unstart",
            "-1.02",
        ),
        (
            "wall_temperature_k",
            "wall_temperature_k",
            json!({"wall_temperature_k": 800.0}),
            json!({"wall_temperature_k": 1200.0}),
            "0.044",
            "0.032",
            "-0.00003",
        ),
        (
            "reynolds_analogy_factor",
            "reynolds_analogy_factor",
            json!({"reynolds_analogy_factor": 1.0}),
            json!({"reynolds_analogy_factor": 1.5}),
            "0.034",
            "0.043",
            "0.017",
        ),
    ];
    for (name, key, low, high, at_low, at_high, slope) in rows {
        let d = sensitivities[&format!("engine_params.{key}")].d_margin;
        let decimals = slope.split('.').nth(1).map_or(0, str::len);
        let row = [shown(low), shown(high), format!("{d:.decimals$}")];
        println!("{name}: {row:?}");
        assert_eq!(row, [at_low, at_high, slope], "{name}");
    }
}

/// The engine view's row: at a run's sample, the three parameters whose 1 % moves the margin
/// most, largest first, each the sensitivity's d margin times 1 % of the parameter.
#[test]
fn the_largest_closure_effects_at_a_sample_are_the_sensitivities() {
    use aeroprop::sim::{presets, Model, Simulation};
    let sim = Simulation::new(&presets::preset("critical-engine").unwrap()).unwrap();
    let run = sim.run(Model::Coupled);
    let effects = api::closure_effects_at(&sim, &run, 0).unwrap();
    assert_eq!(effects.len(), 3);
    let input = run.engine_inputs[0];
    let query = EngineQuery {
        mach: input.flight.mach,
        alpha_deg: input.flight.alpha_rad.to_degrees(),
        ..query(serde_json::json!({}))
    };
    let sensitivities = api::engine_sensitivities(&query).unwrap();
    let params = serde_json::to_value(aeroprop::engine::ScramjetParams::default()).unwrap();
    let mut expected: Vec<(String, f64)> = sensitivities
        .iter()
        .filter_map(|(name, s)| {
            let key = name.strip_prefix("engine_params.")?;
            let value = match key.split_once('[') {
                Some((k, i)) => {
                    params[k][i.trim_end_matches(']').parse::<usize>().unwrap()].as_f64()
                }
                None => params[key].as_f64(),
            }?;
            Some((name.clone(), s.d_margin * 0.01 * value.abs()))
        })
        .collect();
    expected.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    for (effect, (name, value)) in effects.iter().zip(&expected) {
        assert_eq!(&effect.name, name);
        assert!(
            (effect.d_margin_per_percent - value).abs() <= 1e-12 * value.abs(),
            "{name}"
        );
    }
    assert!(api::closure_effects_at(&sim, &run, run.engine_inputs.len()).is_err());
}

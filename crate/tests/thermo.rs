//! The thermally perfect gas against Cantera 3.2 on the same NASA data
//! (`tools/fixtures/make_thermo.py` writes the fixture; no Python is needed here).

use aeroprop::physics::thermo::species::{ARGON, CARBON_DIOXIDE, JET_A, NITROGEN, OXYGEN, WATER};
use aeroprop::physics::thermo::{self, Composition, Thermo};
use serde_json::Value;

fn fixture() -> Value {
    serde_json::from_str(include_str!("../../tools/fixtures/thermo.json")).unwrap()
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

mod common;

#[test]
fn the_species_constants_are_the_data_files() {
    let f = fixture();
    for s in [NITROGEN, OXYGEN, ARGON, CARBON_DIOXIDE, WATER, JET_A] {
        let d = &f["species"][s.name];
        let c: Vec<Vec<f64>> = d["coefficients"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r.as_array().unwrap().iter().map(num).collect())
            .collect();
        let (low, high) = if c.len() == 1 {
            (&c[0], &c[0])
        } else {
            (&c[0], &c[1])
        };
        // serde_json's default float parsing may differ from the text by an ulp.
        let same = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .all(|(x, y)| common::relative_error(*x, *y) <= 4e-16)
        };
        assert!(same(&s.low, low), "{} low: {:?} vs {low:?}", s.name, s.low);
        assert!(
            same(&s.high, high),
            "{} high: {:?} vs {high:?}",
            s.name,
            s.high
        );
        assert_eq!(
            s.molar_mass_kg_kmol,
            num(&d["molar_mass_kg_kmol"]),
            "{}",
            s.name
        );
        let ranges = d["temperature_ranges_K"].as_array().unwrap();
        // [low, mid, high], or [low, high] for a single range (argon).
        assert_eq!(s.t_mid_k, num(&ranges[1]), "{}", s.name);
    }
}

/// The fixture's stoichiometric ratio and heating value follow from the same data.
#[test]
fn stoichiometry_and_heating_value_of_jet_a_agree_with_cantera() {
    let f = fixture();
    let fst = thermo::jet_a_stoichiometric_fuel_air_ratio();
    let lhv = thermo::jet_a_lower_heating_value_j_kg();
    println!("Jet-A: f_st {fst:.6}, LHV {:.4} MJ/kg", lhv / 1e6);
    assert!(common::relative_error(fst, num(&f["stoichiometric_fuel_air_ratio"])) < 1e-12);
    assert!(common::relative_error(lhv, num(&f["lower_heating_value_J_kg"])) < 1e-9);
    // Published heating values of Jet-A are 43.0-43.5 MJ/kg.
    assert!((43.0e6..43.5e6).contains(&lhv));
}

/// cp, sensible enthalpy and entropy differences of the three constituents and of mixtures, per
/// kilogram, within 1e-10 relative of Cantera (rounding: both evaluate the same polynomials).
#[test]
fn constituents_and_mixtures_agree_with_cantera() {
    let f = fixture();
    let fst = num(&f["stoichiometric_fuel_air_ratio"]);
    let th = Thermo::thermally_perfect(fst);
    let burned = |fm: f64, fb: f64| Composition {
        fuel_air_ratio: fm,
        burned_fuel_air_ratio: fb,
    };
    // The constituents as mixtures: air; all air burned (products); pure vapour is not a
    // mixture of this model, so the fuel is checked through the mixtures with f_m > f_b.
    let cases = [("air", th.air()), ("products", th.gas(burned(fst, fst)))];
    let mut worst: f64 = 0.0;
    for (name, gas) in cases {
        let rows = f["constituents"][name].as_array().unwrap();
        let s_ref = num(&rows[0]["s"]);
        let t_ref = num(&rows[0]["T_K"]);
        for row in rows {
            let t = num(&row["T_K"]);
            worst = worst.max(common::relative_error(gas.cp(t), num(&row["cp"])));
            worst = worst.max(common::relative_error(gas.r, num(&row["r"])));
            let h = num(&row["h"]);
            worst = worst.max((gas.enthalpy(t) - h).abs() / h.abs().max(1e4));
            let ds = gas.entropy(t) - gas.entropy(t_ref);
            worst = worst.max((ds - (num(&row["s"]) - s_ref)).abs() / 1e3);
        }
    }
    for row in f["mixtures"].as_array().unwrap() {
        let gas = th.gas(burned(
            num(&row["fuel_air_ratio"]),
            num(&row["burned_fuel_air_ratio"]),
        ));
        let t = num(&row["T_K"]);
        worst = worst.max(common::relative_error(gas.cp(t), num(&row["cp"])));
        worst = worst.max(common::relative_error(gas.r, num(&row["r"])));
        worst = worst.max(common::relative_error(gas.enthalpy(t), num(&row["h"])));
    }
    println!("worst relative difference from Cantera: {worst:.1e}");
    assert!(worst < 1e-10, "{worst}");
}

/// Air at the isolator's total temperature and Jet-A vapour at 800 K, burned completely at
/// constant enthalpy: the complete-combustion temperature within 1e-9 relative of Cantera's
/// (the same data, the same frozen products). Cantera's equilibrium, which dissociates, is
/// lower: printed for the record, the difference is the price of the frozen model.
#[test]
fn complete_combustion_temperatures_agree_with_cantera() {
    let f = fixture();
    let fst = num(&f["stoichiometric_fuel_air_ratio"]);
    let lhv = num(&f["lower_heating_value_J_kg"]);
    let th = Thermo::thermally_perfect(fst);
    let mut gaps = Vec::new();
    for row in f["flames"].as_array().unwrap() {
        let (tt3, phi, t_fuel) = (num(&row["tt3_K"]), num(&row["phi"]), num(&row["fuel_T_K"]));
        let fm = phi * fst;
        let energy = th.air().enthalpy(tt3) + fm * th.fuel_enthalpy(t_fuel) + lhv * fm.min(fst);
        let gas = th.gas(Composition {
            fuel_air_ratio: fm,
            burned_fuel_air_ratio: fm.min(fst),
        });
        let t = gas
            .temperature_from_enthalpy(energy / (1.0 + fm), 2000.0)
            .unwrap();
        let want = num(&row["complete_combustion_T_K"]);
        let eq = num(&row["equilibrium_T_K"]);
        println!(
            "Tt3 {tt3} K, phi {phi}: {t:.2} K (Cantera frozen {want:.2}, equilibrium {eq:.2})"
        );
        assert!(common::relative_error(t, want) < 1e-9, "{t} vs {want}");
        gaps.push(format!("{:.0}", want - eq));
    }
    // What the frozen model leaves out (docs/engine.md): dissociation lowers the temperature by
    // 84 K at phi 0.56 from 1233.5 K and by 304 K at the validation condition.
    assert_eq!(gaps[1], "84");
    assert_eq!(gaps[2], "304");
}

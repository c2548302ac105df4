//! Thermally perfect gas: cp(T), h(T) and s(T) of air and of the burned kerosene-air mixture at
//! its local fuel-air ratio, from NASA 7-coefficient polynomials.
//!
//! Data: McBride, Gordon & Reno, "Coefficients for Calculating Thermodynamic and Transport
//! Properties of Individual Species", NASA TM-4513 (1993), as distributed in Cantera's
//! `nasa_gas.yaml` (the species below, copied to full precision; a test checks them against
//! `tools/fixtures/thermo.json`, which `tools/fixtures/make_thermo.py` writes from that file).
//!
//! The mixture is frozen: at any point of the duct it is made of three constituents whose
//! amounts follow from how much fuel has mixed and how much of that has burned, per kilogram of
//! air, f_m and f_b:
//! - air left unburned, 1 - f_b / f_st;
//! - products of complete stoichiometric combustion of Jet-A (C12H23 + 17.75 O2 -> 12 CO2 +
//!   11.5 H2O, with the air's N2, Ar and CO2), f_b (1 + f_st) / f_st;
//! - fuel vapour mixed but not burned, f_m - f_b.
//!
//! The polynomials are linear in their coefficients, so every property of the mixture is the
//! same polynomial with blended coefficients: one evaluation costs as much as one species'.
//! Enthalpies are sensible, zero at 298.15 K for every constituent; the heat of reaction enters
//! the energy balance separately as the fuel's lower heating value (the default value is the
//! one these data give, so that the two are consistent).
//!
//! A calorically perfect gas (the first version's cold air) is the same machinery with a
//! constant cp for every constituent: [`Thermo::calorically_perfect`].
//!
//! Files: [`species`] (the data and their polynomials per kilogram) and this one (Jet-A's
//! stoichiometry and heating value from them, the mixture, and the gas at a point).

use crate::error::Error;
use crate::numerics::roots::{self, Tolerance};
use serde::{Deserialize, Serialize};
use species::{
    air_molar_mass, stoichiometric_products, Poly, Species, AIR_MOLE_FRACTIONS, JET_A,
    R_UNIVERSAL_J_KMOL_K, T_REFERENCE_K,
};

pub mod species;

/// Range of the polynomial fits; every temperature iterate is kept inside it.
pub const T_MIN_K: f64 = 200.0;
pub const T_MAX_K: f64 = 6000.0;

/// How much fuel has mixed and burned, per kilogram of air.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Composition {
    /// Fuel mixed into the stream, kg per kg of air (f_m).
    pub fuel_air_ratio: f64,
    /// Of it, burned, kg per kg of air (f_b <= f_m).
    pub burned_fuel_air_ratio: f64,
}

impl Composition {
    pub const AIR: Composition = Composition {
        fuel_air_ratio: 0.0,
        burned_fuel_air_ratio: 0.0,
    };
}

/// Which gas the engine is computed with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GasModel {
    /// NASA polynomials, frozen complete-combustion products (this module).
    #[default]
    ThermallyPerfect,
    /// One constant gamma and gas constant everywhere (the engine parameters `gamma` and
    /// `gas_constant_j_kg_k`): the first version's cold air, kept for comparison and for
    /// checks against calorically perfect references.
    CaloricallyPerfect,
}

/// The constituents of the engine's gas, per kilogram, from which every mixture is blended.
#[derive(Debug, Clone, PartialEq)]
pub struct Thermo {
    air: Constituent,
    /// What burning one kilogram of (mixed) fuel adds: (1 + f_st)/f_st of products, less
    /// 1/f_st of air and 1 of fuel vapour.
    burn: Constituent,
    fuel: Constituent,
    stoichiometric_fuel_air_ratio: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Constituent {
    poly: Poly,
    r: f64,
}

impl Constituent {
    fn of_moles(moles: &[(Species, f64)]) -> Constituent {
        let mass: f64 = moles.iter().map(|(s, n)| n * s.molar_mass_kg_kmol).sum();
        let poly = moles.iter().fold(Poly::ZERO, |acc, (s, n)| {
            acc.plus(n * s.molar_mass_kg_kmol / mass, &Poly::of_species(s))
        });
        let kmol: f64 = moles.iter().map(|(_, n)| n).sum();
        Constituent {
            poly,
            r: R_UNIVERSAL_J_KMOL_K * kmol / mass,
        }
    }

    fn plus(&self, k: f64, other: &Constituent) -> Constituent {
        Constituent {
            poly: self.poly.plus(k, &other.poly),
            r: self.r + k * other.r,
        }
    }
}

/// Stoichiometric fuel/air mass ratio of Jet-A (C12H23) in this air, from the data: 0.06817.
pub fn jet_a_stoichiometric_fuel_air_ratio() -> f64 {
    let (air_moles, _) = stoichiometric_products();
    JET_A.molar_mass_kg_kmol / (air_moles * air_molar_mass())
}

/// Lower heating value of Jet-A vapour at 298.15 K from the data (water as vapour), J/kg:
/// 43.35 MJ/kg. The engine's default heating value, so that the heat release and the
/// sensible enthalpies describe the same reaction.
pub fn jet_a_lower_heating_value_j_kg() -> f64 {
    let (air_moles, products) = stoichiometric_products();
    let formation = |s: &Species| {
        // h(298.15)/(R T) with a6 in place: the enthalpy of formation, J/kmol.
        let a = &s.low;
        let t = T_REFERENCE_K;
        R_UNIVERSAL_J_KMOL_K
            * (a[5]
                + t * (a[0]
                    + t * (0.5 * a[1] + t * (a[2] / 3.0 + t * (0.25 * a[3] + t * 0.2 * a[4])))))
    };
    let total: f64 = AIR_MOLE_FRACTIONS.iter().map(|(_, x)| x).sum();
    let reactants = formation(&JET_A)
        + AIR_MOLE_FRACTIONS
            .iter()
            .map(|(s, x)| air_moles * x / total * formation(s))
            .sum::<f64>();
    let products: f64 = products.iter().map(|(s, n)| n * formation(s)).sum();
    (reactants - products) / JET_A.molar_mass_kg_kmol
}

impl Thermo {
    /// The NASA-polynomial gas. `fst` is the stoichiometric fuel/air ratio the engine uses for
    /// its equivalence ratios: it sets how much air a kilogram of burned fuel turns into
    /// products (whose composition is Jet-A's).
    pub fn thermally_perfect(fst: f64) -> Thermo {
        let total: f64 = AIR_MOLE_FRACTIONS.iter().map(|(_, x)| x).sum();
        let air_moles: Vec<(Species, f64)> = AIR_MOLE_FRACTIONS
            .iter()
            .map(|(s, x)| (*s, x / total))
            .collect();
        let air = Constituent::of_moles(&air_moles);
        let (_, products) = stoichiometric_products();
        let products = Constituent::of_moles(&products);
        let fuel = Constituent::of_moles(&[(JET_A, 1.0)]);
        Thermo::from_constituents(air, products, fuel, fst)
    }

    /// One constant gamma and gas constant for air, products and fuel alike.
    pub fn calorically_perfect(gamma: f64, r: f64) -> Thermo {
        let c = Constituent {
            poly: Poly::constant(gamma * r / (gamma - 1.0)),
            r,
        };
        Thermo::from_constituents(c, c, c, 0.068)
    }

    fn from_constituents(
        air: Constituent,
        products: Constituent,
        fuel: Constituent,
        fst: f64,
    ) -> Thermo {
        let per_fuel = (1.0 + fst) / fst;
        let burn = Constituent {
            poly: products.poly.scaled(per_fuel),
            r: products.r * per_fuel,
        }
        .plus(-1.0 / fst, &air)
        .plus(-1.0, &fuel);
        Thermo {
            air,
            burn,
            fuel,
            stoichiometric_fuel_air_ratio: fst,
        }
    }

    pub fn air(&self) -> Gas {
        Gas {
            poly: self.air.poly,
            r: self.air.r,
        }
    }

    /// The frozen mixture at a composition, per kilogram of mixture.
    pub fn gas(&self, c: Composition) -> Gas {
        let k = 1.0 / (1.0 + c.fuel_air_ratio);
        let (kb, kf) = (c.burned_fuel_air_ratio * k, c.fuel_air_ratio * k);
        let (a, b, f) = (&self.air, &self.burn, &self.fuel);
        // One pass over the coefficients (this runs at every point of every evaluation).
        let blend = |x: &[f64; 7], y: &[f64; 7], z: &[f64; 7]| -> [f64; 7] {
            std::array::from_fn(|i| k * x[i] + kb * y[i] + kf * z[i])
        };
        Gas {
            poly: Poly {
                low: blend(&a.poly.low, &b.poly.low, &f.poly.low),
                high: blend(&a.poly.high, &b.poly.high, &f.poly.high),
            },
            r: k * a.r + kb * b.r + kf * f.r,
        }
    }

    /// How a mixture's properties change along x at fixed temperature when fuel mixes at
    /// d f_m/dx and burns at d f_b/dx: (d cp/dx, d h/dx, d R/dx) at T, per kilogram of mixture.
    pub fn composition_slopes(
        &self,
        gas: &Gas,
        c: Composition,
        dfm: f64,
        dfb: f64,
        t: f64,
    ) -> (f64, f64, f64) {
        let s = gas.state(t);
        self.composition_slopes_at(gas, &s, c, dfm, dfb, t)
    }

    /// As [`Thermo::composition_slopes`] with the mixture's own cp and h at t known.
    #[inline]
    pub fn composition_slopes_at(
        &self,
        gas: &Gas,
        mixture: &GasState,
        c: Composition,
        dfm: f64,
        dfb: f64,
        t: f64,
    ) -> (f64, f64, f64) {
        if dfm == 0.0 && dfb == 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let per_mixture = 1.0 / (1.0 + c.fuel_air_ratio);
        let (b, f) = (&self.burn, &self.fuel);
        let (b_cp, _, b_h) = b.poly.cp_slope_enthalpy(t);
        let (f_cp, _, f_h) = f.poly.cp_slope_enthalpy(t);
        let slope = |burn: f64, fuel: f64, mixture: f64| {
            per_mixture * (dfb * burn + dfm * (fuel - mixture))
        };
        (
            slope(b_cp, f_cp, mixture.cp),
            slope(b_h, f_h, mixture.h),
            slope(b.r, f.r, gas.r),
        )
    }

    /// Sensible enthalpy of fuel vapour at temperature t, J/kg.
    pub fn fuel_enthalpy(&self, t: f64) -> f64 {
        self.fuel.poly.enthalpy(t)
    }

    /// The enthalpies of air, of burning (per kilogram of fuel burned) and of fuel vapour at
    /// one temperature, J/kg: a mixture's enthalpy there is
    /// (h_air + f_b h_burn + f_m h_fuel) / (1 + f_m) ([`Thermo::mixture_enthalpy`]).
    pub fn constituent_enthalpies(&self, t: f64) -> [f64; 3] {
        [
            self.air.poly.enthalpy(t),
            self.burn.poly.enthalpy(t),
            self.fuel.poly.enthalpy(t),
        ]
    }

    /// A mixture's enthalpy from [`Thermo::constituent_enthalpies`] at the same temperature.
    pub fn mixture_enthalpy(h: &[f64; 3], c: Composition) -> f64 {
        (h[0] + c.burned_fuel_air_ratio * h[1] + c.fuel_air_ratio * h[2]) / (1.0 + c.fuel_air_ratio)
    }

    pub fn stoichiometric_fuel_air_ratio(&self) -> f64 {
        self.stoichiometric_fuel_air_ratio
    }
}

/// Newton on temperature: relative step 1e-13, at most 50 steps.
const TEMPERATURE_TOLERANCE: Tolerance = Tolerance::new(1e-13, 0.0, 50);

/// A mixture of frozen composition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gas {
    poly: Poly,
    /// Gas constant, J/(kg K).
    pub r: f64,
}

/// Properties and enthalpy at one temperature (see [`Gas::state`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasState {
    pub cp: f64,
    /// Sensible enthalpy, J/kg.
    pub h: f64,
    pub gamma: f64,
    pub theta: f64,
}

/// The properties a flow equation needs at one temperature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Properties {
    pub cp: f64,
    pub gamma: f64,
    /// theta = (T/gamma) dgamma/dT: how fast gamma falls as the gas heats (about -0.05 at
    /// 1000 K; 0 for a calorically perfect gas).
    pub theta: f64,
}

impl Gas {
    pub fn cp(&self, t: f64) -> f64 {
        self.poly.cp(t)
    }

    pub fn enthalpy(&self, t: f64) -> f64 {
        self.poly.enthalpy(t)
    }

    pub fn entropy(&self, t: f64) -> f64 {
        self.poly.entropy(t)
    }

    pub fn gamma(&self, t: f64) -> f64 {
        let cp = self.poly.cp(t);
        cp / (cp - self.r)
    }

    pub fn sound_speed(&self, t: f64) -> f64 {
        (self.gamma(t) * self.r * t).sqrt()
    }

    /// Everything the flow equations need at one temperature.
    #[inline]
    pub fn state(&self, t: f64) -> GasState {
        let (cp, slope, h) = self.poly.cp_slope_enthalpy(t);
        let cv = cp - self.r;
        let inv = 1.0 / (cp * cv);
        GasState {
            cp,
            h,
            gamma: cp * cp * inv,
            theta: -t * slope * self.r * inv,
        }
    }

    pub fn properties(&self, t: f64) -> Properties {
        let cp = self.poly.cp(t);
        let cv = cp - self.r;
        Properties {
            cp,
            gamma: cp / cv,
            theta: -t * self.poly.cp_slope(t) * self.r / (cp * cv),
        }
    }

    /// Temperature at which the sensible enthalpy is `h`, J/kg.
    pub fn temperature_from_enthalpy(&self, h: f64, hint: f64) -> Result<f64, Error> {
        self.check_enthalpy(h, "static enthalpy")?;
        roots::newton(
            |t| (self.poly.enthalpy(t) - h, self.poly.cp(t)),
            hint,
            T_MIN_K,
            T_MAX_K,
            TEMPERATURE_TOLERANCE,
            "temperature from enthalpy",
        )
    }

    /// Static temperature of a flow at u = M^2 whose total (sensible) enthalpy is `h_total`:
    /// h(T) + gamma(T) R T u / 2 = h_total.
    pub fn static_temperature(&self, h_total: f64, u: f64, hint: f64) -> Result<f64, Error> {
        self.check_enthalpy(h_total, "total enthalpy")?;
        let half_ru = 0.5 * self.r * u;
        roots::newton(
            |t| {
                let p = self.properties(t);
                (
                    self.poly.enthalpy(t) + half_ru * p.gamma * t - h_total,
                    p.cp + half_ru * p.gamma * (1.0 + p.theta),
                )
            },
            hint,
            T_MIN_K,
            T_MAX_K,
            TEMPERATURE_TOLERANCE,
            "static temperature",
        )
    }

    /// Refuses an enthalpy outside the range of the data's temperatures (a flow of this
    /// total enthalpy keeps every temperature inside it).
    pub fn check_enthalpy(&self, h: f64, what: &str) -> Result<(), Error> {
        let (lo, hi) = (self.poly.enthalpy(T_MIN_K), self.poly.enthalpy(T_MAX_K));
        if h.is_finite() && h >= lo && h <= hi {
            Ok(())
        } else {
            Err(Error::OutOfRange {
                what: format!("{what}, J/kg (the gas data cover {T_MIN_K}-{T_MAX_K} K)"),
                value: h,
                min: lo,
                max: hi,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_calorically_perfect_gas_has_the_textbook_relations() {
        let gas = Thermo::calorically_perfect(1.4, 287.0).air();
        let cp = 1.4 * 287.0 / 0.4;
        assert!((gas.cp(1234.0) - cp).abs() < 1e-12 * cp);
        assert!((gas.gamma(300.0) - 1.4).abs() < 1e-14);
        assert!((gas.enthalpy(1298.15) - cp * 1000.0).abs() < 1e-9 * cp * 1000.0);
        // h + g R T M^2 / 2 = cp Tt: T = Tt / (1 + 0.2 M^2).
        let t = gas
            .static_temperature(gas.enthalpy(1500.0), 4.0, 900.0)
            .unwrap();
        let want = 1500.0 / 1.8;
        assert!((t - want).abs() < 1e-9 * want, "{t} vs {want}");
        assert_eq!(gas.properties(1000.0).theta, 0.0);
    }

    #[test]
    fn sensible_enthalpies_vanish_at_the_reference_temperature() {
        let thermo = Thermo::thermally_perfect(0.068);
        let burned = Composition {
            fuel_air_ratio: 0.04,
            burned_fuel_air_ratio: 0.035,
        };
        for gas in [thermo.air(), thermo.gas(burned)] {
            assert!(
                gas.enthalpy(T_REFERENCE_K).abs() < 1e-8,
                "{}",
                gas.enthalpy(T_REFERENCE_K)
            );
        }
    }

    #[test]
    fn the_temperature_inverses_invert() {
        let gas = Thermo::thermally_perfect(0.068).gas(Composition {
            fuel_air_ratio: 0.03,
            burned_fuel_air_ratio: 0.027,
        });
        // At 1000 K the data's two ranges meet with a small jump in h (about 1e-9 of it), so
        // there the inverse is checked by the enthalpy it gives back.
        for t in [350.0, 999.0, 1000.0, 1700.0, 3200.0] {
            let h = gas.enthalpy(t);
            let back = gas.temperature_from_enthalpy(h, 1500.0).unwrap();
            if t == 1000.0 {
                assert!((back - t).abs() < 2e-9 * t, "{t}: {back}");
                continue;
            }
            assert!((back - t).abs() < 1e-10 * t, "{t}: {back}");
            let u = 2.3;
            let h_total = gas.enthalpy(t) + 0.5 * gas.gamma(t) * gas.r * t * u;
            let back = gas.static_temperature(h_total, u, 600.0).unwrap();
            assert!((back - t).abs() < 1e-10 * t, "{t}: {back}");
        }
        assert!(gas.temperature_from_enthalpy(1e12, 1000.0).is_err());
    }
}

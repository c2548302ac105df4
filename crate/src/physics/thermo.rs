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

use crate::error::Error;
use crate::numerics::math;
use crate::numerics::roots::{self, Tolerance};
use serde::{Deserialize, Serialize};

/// Molar gas constant, J/(kmol K) (CODATA 2018, exact).
pub const R_UNIVERSAL_J_KMOL_K: f64 = 8_314.462_618_153_24;
/// Reference temperature of the sensible enthalpies, K.
pub const T_REFERENCE_K: f64 = 298.15;
/// Range of the polynomial fits; every temperature iterate is kept inside it.
pub const T_MIN_K: f64 = 200.0;
pub const T_MAX_K: f64 = 6000.0;
/// Where each fit changes from its low- to its high-temperature coefficients, K.
const T_MID_K: f64 = 1000.0;

/// One species of the data set: a_1..a_7 of cp/R = a1 + a2 T + a3 T^2 + a4 T^3 + a5 T^4,
/// h/(RT) = a1 + a2 T/2 + ... + a6/T, s/R = a1 ln T + a2 T + ... + a7, in two ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Species {
    pub name: &'static str,
    pub molar_mass_kg_kmol: f64,
    /// The data file's range boundary (argon has one range: 6000 K).
    pub t_mid_k: f64,
    pub low: [f64; 7],
    pub high: [f64; 7],
}

pub const NITROGEN: Species = Species {
    name: "N2",
    molar_mass_kg_kmol: 28.014,
    t_mid_k: 1000.0,
    low: [
        3.53100528,
        -0.000123660987,
        -5.02999437e-07,
        2.43530612e-09,
        -1.40881235e-12,
        -1046.97628,
        2.96747468,
    ],
    high: [
        2.95257626,
        0.00139690057,
        -4.92631691e-07,
        7.86010367e-11,
        -4.60755321e-15,
        -923.948645,
        5.87189252,
    ],
};

pub const OXYGEN: Species = Species {
    name: "O2",
    molar_mass_kg_kmol: 31.998,
    t_mid_k: 1000.0,
    low: [
        3.78245636,
        -0.00299673415,
        9.847302e-06,
        -9.68129508e-09,
        3.24372836e-12,
        -1063.94356,
        3.65767573,
    ],
    high: [
        3.66096083,
        0.000656365523,
        -1.41149485e-07,
        2.05797658e-11,
        -1.29913248e-15,
        -1215.97725,
        3.41536184,
    ],
};

pub const ARGON: Species = Species {
    name: "Ar",
    molar_mass_kg_kmol: 39.95,
    t_mid_k: 6000.0,
    low: [2.5, 0.0, 0.0, 0.0, 0.0, -745.375, 4.37967491],
    high: [2.5, 0.0, 0.0, 0.0, 0.0, -745.375, 4.37967491],
};

pub const CARBON_DIOXIDE: Species = Species {
    name: "CO2",
    molar_mass_kg_kmol: 44.009,
    t_mid_k: 1000.0,
    low: [
        2.35677352,
        0.00898459677,
        -7.12356269e-06,
        2.45919022e-09,
        -1.43699548e-13,
        -48371.9697,
        9.90105222,
    ],
    high: [
        4.63659493,
        0.00274131991,
        -9.95828531e-07,
        1.60373011e-10,
        -9.16103468e-15,
        -49024.9341,
        -1.93534855,
    ],
};

pub const WATER: Species = Species {
    name: "H2O",
    molar_mass_kg_kmol: 18.015,
    t_mid_k: 1000.0,
    low: [
        4.19864056,
        -0.0020364341,
        6.52040211e-06,
        -5.48797062e-09,
        1.77197817e-12,
        -30293.7267,
        -0.849032208,
    ],
    high: [
        2.67703787,
        0.00297318329,
        -7.7376969e-07,
        9.44336689e-11,
        -4.26900959e-15,
        -29885.8938,
        6.88255571,
    ],
};

/// Jet-A vapour, C12H23 (its fit starts at 273.15 K and ends at 5000 K).
pub const JET_A: Species = Species {
    name: "Jet-A(g)",
    molar_mass_kg_kmol: 167.316,
    t_mid_k: 1000.0,
    low: [
        2.0869217,
        0.13314965,
        -8.1157452e-05,
        2.9409286e-08,
        -6.5195213e-12,
        -35912.814,
        27.3552972,
    ],
    high: [
        24.880201,
        0.078250048,
        -3.1550973e-05,
        5.78789e-09,
        -3.9827968e-13,
        -43110.684,
        -93.6552468,
    ],
};

/// Dry air by mole: the four largest constituents of the U.S. Standard Atmosphere 1976,
/// normalised.
pub const AIR_MOLE_FRACTIONS: [(Species, f64); 4] = [
    (NITROGEN, 0.78084),
    (OXYGEN, 0.209476),
    (ARGON, 0.00934),
    (CARBON_DIOXIDE, 0.000314),
];

/// Carbon and hydrogen atoms of the fuel molecule (Jet-A as C12H23).
const FUEL_C: f64 = 12.0;
const FUEL_H: f64 = 23.0;

/// A NASA-7 polynomial per unit mass: the species' a_i times its gas constant, so that cp is in
/// J/(kg K) and h in J/kg. a6 is shifted so that h(298.15 K) = 0 (sensible enthalpy).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poly {
    low: [f64; 7],
    high: [f64; 7],
}

impl Poly {
    const ZERO: Poly = Poly {
        low: [0.0; 7],
        high: [0.0; 7],
    };

    /// The species' polynomial per kilogram, sensible enthalpy.
    fn of_species(s: &Species) -> Poly {
        let r = R_UNIVERSAL_J_KMOL_K / s.molar_mass_kg_kmol;
        let mut p = Poly {
            low: s.low.map(|a| a * r),
            high: s.high.map(|a| a * r),
        };
        // Argon's single range is stored twice; its a6 is the same in both.
        let offset = p.enthalpy(T_REFERENCE_K);
        p.low[5] -= offset;
        p.high[5] -= offset;
        p
    }

    /// A gas of constant cp (J/(kg K)), sensible enthalpy zero at 298.15 K.
    fn constant(cp: f64) -> Poly {
        let a = [cp, 0.0, 0.0, 0.0, 0.0, -cp * T_REFERENCE_K, 0.0];
        Poly { low: a, high: a }
    }

    /// self + k other.
    fn plus(&self, k: f64, other: &Poly) -> Poly {
        let mut out = *self;
        for i in 0..7 {
            out.low[i] += k * other.low[i];
            out.high[i] += k * other.high[i];
        }
        out
    }

    fn scaled(&self, k: f64) -> Poly {
        Poly::ZERO.plus(k, self)
    }

    #[inline]
    fn range(&self, t: f64) -> &[f64; 7] {
        if t < T_MID_K {
            &self.low
        } else {
            &self.high
        }
    }

    /// cp, J/(kg K).
    #[inline]
    pub fn cp(&self, t: f64) -> f64 {
        let a = self.range(t);
        a[0] + t * (a[1] + t * (a[2] + t * (a[3] + t * a[4])))
    }

    /// dcp/dT, J/(kg K^2).
    #[inline]
    pub fn cp_slope(&self, t: f64) -> f64 {
        let a = self.range(t);
        a[1] + t * (2.0 * a[2] + t * (3.0 * a[3] + t * 4.0 * a[4]))
    }

    /// Sensible enthalpy h(T) - h(298.15 K), J/kg.
    #[inline]
    pub fn enthalpy(&self, t: f64) -> f64 {
        let a = self.range(t);
        a[5] + t * (a[0] + t * (0.5 * a[1] + t * (a[2] / 3.0 + t * (0.25 * a[3] + t * 0.2 * a[4]))))
    }

    /// cp, dcp/dT and the sensible enthalpy together, from shared powers of T (the flow
    /// equations need all three at every stage).
    #[inline]
    pub fn cp_slope_enthalpy(&self, t: f64) -> (f64, f64, f64) {
        let a = self.range(t);
        let (t2, t3) = (t * t, t * t * t);
        let t4 = t2 * t2;
        let cp = a[0] + a[1] * t + a[2] * t2 + a[3] * t3 + a[4] * t4;
        let slope = a[1] + 2.0 * a[2] * t + 3.0 * a[3] * t2 + 4.0 * a[4] * t3;
        let h = a[5]
            + a[0] * t
            + 0.5 * a[1] * t2
            + (1.0 / 3.0) * a[2] * t3
            + 0.25 * a[3] * t4
            + 0.2 * a[4] * t4 * t;
        (cp, slope, h)
    }

    /// Standard-state entropy s(T) at 1 bar, J/(kg K) (only differences are used).
    pub fn entropy(&self, t: f64) -> f64 {
        let a = self.range(t);
        a[0] * math::ln(t)
            + t * (a[1] + t * (0.5 * a[2] + t * (a[3] / 3.0 + t * 0.25 * a[4])))
            + a[6]
    }
}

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

/// Moles of air per mole of fuel at stoichiometry, and the products (per mole of fuel).
fn stoichiometric_products() -> (f64, Vec<(Species, f64)>) {
    let oxygen = FUEL_C + FUEL_H / 4.0;
    let total: f64 = AIR_MOLE_FRACTIONS.iter().map(|(_, x)| x).sum();
    let air_moles = oxygen / (AIR_MOLE_FRACTIONS[1].1 / total);
    let mut products: Vec<(Species, f64)> = AIR_MOLE_FRACTIONS
        .iter()
        .filter(|(s, _)| s.name != "O2")
        .map(|(s, x)| (*s, air_moles * x / total))
        .collect();
    for (s, n) in products.iter_mut() {
        if s.name == "CO2" {
            *n += FUEL_C;
        }
    }
    products.push((WATER, FUEL_H / 2.0));
    (air_moles, products)
}

/// Molar mass of air, kg/kmol.
fn air_molar_mass() -> f64 {
    let total: f64 = AIR_MOLE_FRACTIONS.iter().map(|(_, x)| x).sum();
    AIR_MOLE_FRACTIONS
        .iter()
        .map(|(s, x)| x / total * s.molar_mass_kg_kmol)
        .sum()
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

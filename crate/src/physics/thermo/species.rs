//! The data the gas is built from: the NASA TM-4513 7-coefficient polynomials of the species
//! (as the parent module describes), the air's composition, the products of Jet-A's
//! stoichiometric combustion, and the polynomial per kilogram the species give.

use crate::numerics::math;

/// Molar gas constant, J/(kmol K) (CODATA 2018, exact).
pub const R_UNIVERSAL_J_KMOL_K: f64 = 8_314.462_618_153_24;
/// Reference temperature of the sensible enthalpies, K.
pub const T_REFERENCE_K: f64 = 298.15;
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
    pub(super) low: [f64; 7],
    pub(super) high: [f64; 7],
}

impl Poly {
    pub(super) const ZERO: Poly = Poly {
        low: [0.0; 7],
        high: [0.0; 7],
    };

    /// The species' polynomial per kilogram, sensible enthalpy.
    pub(super) fn of_species(s: &Species) -> Poly {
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
    pub(super) fn constant(cp: f64) -> Poly {
        let a = [cp, 0.0, 0.0, 0.0, 0.0, -cp * T_REFERENCE_K, 0.0];
        Poly { low: a, high: a }
    }

    /// self + k other.
    pub(super) fn plus(&self, k: f64, other: &Poly) -> Poly {
        let mut out = *self;
        for i in 0..7 {
            out.low[i] += k * other.low[i];
            out.high[i] += k * other.high[i];
        }
        out
    }

    pub(super) fn scaled(&self, k: f64) -> Poly {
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

/// Moles of air per mole of fuel at stoichiometry, and the products (per mole of fuel).
pub(super) fn stoichiometric_products() -> (f64, Vec<(Species, f64)>) {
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
pub(super) fn air_molar_mass() -> f64 {
    let total: f64 = AIR_MOLE_FRACTIONS.iter().map(|(_, x)| x).sum();
    AIR_MOLE_FRACTIONS
        .iter()
        .map(|(s, x)| x / total * s.molar_mass_kg_kmol)
        .sum()
}

//! The atmosphere the vehicle flies in: the U.S. Standard Atmosphere 1976 (default) and the
//! exponential density law of the source model (Parker et al. 2007), kept so that its published
//! reference trim can be reproduced.

use crate::error::Error;
use crate::numerics::math;
use crate::numerics::units::{FT, G0, SLUG};
use crate::physics::gas::{GAMMA_AIR, R_AIR};
use crate::range::Range;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Free-stream thermodynamic state at one altitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AirState {
    pub pressure_pa: f64,
    pub temperature_k: f64,
    pub density_kg_m3: f64,
    pub speed_of_sound_m_s: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Atmosphere {
    /// U.S. Standard Atmosphere 1976, 0-86 km geometric.
    #[default]
    Us76,
    /// rho = rho0 exp(-(h - h0)/hs) with the source model's constants. Temperature (and so the
    /// speed of sound and, through p = rho R T, the pressure) is taken from US76: the source gives
    /// a density law only.
    Exponential,
}

/// Departures of the air flown from the atmosphere model, at every altitude: the density
/// scaled and the temperature offset, independently (as dispersions of the two are given),
/// with the pressure from the perfect-gas law p = rho R T so that the state stays consistent
/// and the speed of sound from the temperature. The defaults (1 and 0) leave the model's air
/// bit for bit as it is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct AtmosphereParams {
    /// Factor on the density.
    #[schemars(title = "Density factor")]
    pub density_scale: f64,
    /// Added to the temperature, K.
    #[schemars(title = "Temperature offset")]
    pub temperature_offset_k: f64,
}

impl Default for AtmosphereParams {
    fn default() -> Self {
        AtmosphereParams {
            density_scale: 1.0,
            temperature_offset_k: 0.0,
        }
    }
}

/// The departures' ranges: half to twice the density, 50 K either way (a tropical or polar day
/// at 20-30 km departs from the standard by up to about 15 %, 20 K). The scenario's ranges
/// (`SCENARIO_RANGES`) and the queries' checks are these.
pub const DENSITY_SCALE: Range = Range::new("atmosphere_params.density_scale", 0.5, 2.0, "");
pub const TEMPERATURE_OFFSET: Range =
    Range::new("atmosphere_params.temperature_offset_k", -50.0, 50.0, "K");

impl AtmosphereParams {
    pub fn is_standard(&self) -> bool {
        *self == AtmosphereParams::default()
    }

    /// Each departure within its range, an error naming it as the scenario does
    /// (`atmosphere_params.density_scale`): for the queries that take them beside a scenario's
    /// (`aeroprop map`, `engine`, `trim`, `linearize`).
    pub fn validate(&self) -> Result<(), Error> {
        DENSITY_SCALE.check(self.density_scale)?;
        TEMPERATURE_OFFSET.check(self.temperature_offset_k)?;
        Ok(())
    }

    /// `air` (the model's) with the departures applied.
    fn apply(&self, air: AirState) -> AirState {
        if self.is_standard() {
            return air;
        }
        let temperature_k = air.temperature_k + self.temperature_offset_k;
        let density_kg_m3 = air.density_kg_m3 * self.density_scale;
        AirState {
            pressure_pa: density_kg_m3 * R_AIR * temperature_k,
            temperature_k,
            density_kg_m3,
            speed_of_sound_m_s: (GAMMA_AIR * R_AIR * temperature_k).sqrt(),
        }
    }
}

/// The air a run flies in: the atmosphere model and the scenario's departures from it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Air {
    pub model: Atmosphere,
    pub params: AtmosphereParams,
}

impl Air {
    pub fn at(&self, altitude_m: f64) -> Result<AirState, Error> {
        Ok(self.params.apply(self.model.at(altitude_m)?))
    }
}

impl From<Atmosphere> for Air {
    /// The model's own air.
    fn from(model: Atmosphere) -> Air {
        Air {
            model,
            params: AtmosphereParams::default(),
        }
    }
}

/// Earth radius used by US76 to turn geometric into geopotential altitude, m.
const EARTH_RADIUS_M: f64 = 6_356_766.0;
/// Highest geometric altitude of the seven-layer model, m.
pub const MAX_ALTITUDE_M: f64 = 86_000.0;

/// US76 layers: base geopotential altitude (m), base temperature (K), lapse rate (K/m).
/// Base temperatures and pressures are derived from the sea-level values below by the layer
/// relations, as the standard itself defines them.
const LAYERS: [(f64, f64); 7] = [
    (0.0, -0.0065),
    (11_000.0, 0.0),
    (20_000.0, 0.001),
    (32_000.0, 0.0028),
    (47_000.0, 0.0),
    (51_000.0, -0.0028),
    (71_000.0, -0.002),
];
const SEA_LEVEL_T_K: f64 = 288.15;
const SEA_LEVEL_P_PA: f64 = 101_325.0;

/// Exponential law constants (Parker et al. 2007), converted to SI.
const EXP_RHO0: f64 = 6.7429e-5 * SLUG / (FT * FT * FT);
const EXP_H0_M: f64 = 85_000.0 * FT;
const EXP_HS_M: f64 = 21_358.8 * FT;

impl Atmosphere {
    pub fn at(self, altitude_m: f64) -> Result<AirState, Error> {
        Error::check_range("altitude_m", altitude_m, 0.0, MAX_ALTITUDE_M)?;
        let us76 = us76(altitude_m);
        Ok(match self {
            Atmosphere::Us76 => us76,
            Atmosphere::Exponential => {
                let rho = EXP_RHO0 * math::exp(-(altitude_m - EXP_H0_M) / EXP_HS_M);
                AirState {
                    density_kg_m3: rho,
                    pressure_pa: rho * R_AIR * us76.temperature_k,
                    ..us76
                }
            }
        })
    }
}

/// Base temperature and pressure of each layer, from the sea-level values by the layer
/// relations (computed once: the vehicle asks for the atmosphere at every stage of every step).
fn layer_bases() -> &'static [(f64, f64); 7] {
    static BASES: std::sync::OnceLock<[(f64, f64); 7]> = std::sync::OnceLock::new();
    BASES.get_or_init(|| {
        let mut bases = [(SEA_LEVEL_T_K, SEA_LEVEL_P_PA); 7];
        for layer in 1..LAYERS.len() {
            let (h0, lapse) = LAYERS[layer - 1];
            let dh = LAYERS[layer].0 - h0;
            let (t_base, p_base) = bases[layer - 1];
            bases[layer] = (
                t_base + lapse * dh,
                layer_pressure(p_base, t_base, lapse, dh),
            );
        }
        bases
    })
}

fn us76(altitude_m: f64) -> AirState {
    let h = EARTH_RADIUS_M * altitude_m / (EARTH_RADIUS_M + altitude_m);
    let layer = LAYERS.partition_point(|&(h0, _)| h0 < h).saturating_sub(1);
    let (t_base, p_base) = layer_bases()[layer];
    let (h0, lapse) = LAYERS[layer];
    let temperature_k = t_base + lapse * (h - h0);
    let pressure_pa = layer_pressure(p_base, t_base, lapse, h - h0);
    AirState {
        pressure_pa,
        temperature_k,
        density_kg_m3: pressure_pa / (R_AIR * temperature_k),
        speed_of_sound_m_s: (GAMMA_AIR * R_AIR * temperature_k).sqrt(),
    }
}

/// Hydrostatic pressure at `dh` above a layer base, for a linear (or zero) lapse rate.
fn layer_pressure(p_base: f64, t_base: f64, lapse: f64, dh: f64) -> f64 {
    if lapse == 0.0 {
        p_base * math::exp(-G0 * dh / (R_AIR * t_base))
    } else {
        p_base * math::powf(t_base / (t_base + lapse * dh), G0 / (R_AIR * lapse))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values printed in the U.S. Standard Atmosphere 1976 tables (NOAA-S/T 76-1562).
    #[test]
    fn us76_matches_the_printed_tables() {
        // (geometric altitude m, T K, p Pa, rho kg/m^3)
        let table = [
            (0.0, 288.150, 101_325.0, 1.2250),
            (11_000.0, 216.774, 22_699.9, 0.364_801),
            (20_000.0, 216.650, 5_529.29, 0.088_910_3),
            (24_000.0, 220.560, 2_971.74, 0.046_936_4),
            (32_000.0, 228.490, 889.063, 0.013_555_3),
            (50_000.0, 270.650, 79.7787, 0.001_026_9),
        ];
        for (z, t, p, rho) in table {
            let a = Atmosphere::Us76.at(z).unwrap();
            assert!(
                (a.temperature_k - t).abs() < 0.01,
                "T at {z}: {}",
                a.temperature_k
            );
            assert!(
                (a.pressure_pa / p - 1.0).abs() < 2e-4,
                "p at {z}: {}",
                a.pressure_pa
            );
            assert!((a.density_kg_m3 / rho - 1.0).abs() < 2e-4, "rho at {z}");
        }
    }

    #[test]
    fn exponential_law_reproduces_its_anchor() {
        let a = Atmosphere::Exponential.at(EXP_H0_M).unwrap();
        assert!(
            (a.density_kg_m3 / 0.034_751 - 1.0).abs() < 1e-3,
            "{}",
            a.density_kg_m3
        );
    }

    #[test]
    fn departures_scale_the_density_offset_the_temperature_and_keep_the_gas_law() {
        let standard = Atmosphere::Us76.at(22_000.0).unwrap();
        let same: Air = Atmosphere::Us76.into();
        assert_eq!(
            same.at(22_000.0).unwrap(),
            standard,
            "bit for bit by default"
        );
        let air = Air {
            model: Atmosphere::Us76,
            params: AtmosphereParams {
                density_scale: 1.2,
                temperature_offset_k: 15.0,
            },
        }
        .at(22_000.0)
        .unwrap();
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-14;
        assert!(close(air.density_kg_m3, 1.2 * standard.density_kg_m3));
        assert!(close(air.temperature_k, standard.temperature_k + 15.0));
        // p = rho R T: both factors on the pressure.
        let t_ratio = (standard.temperature_k + 15.0) / standard.temperature_k;
        assert!(close(air.pressure_pa, standard.pressure_pa * 1.2 * t_ratio));
        assert!(close(
            air.speed_of_sound_m_s,
            standard.speed_of_sound_m_s * t_ratio.sqrt()
        ));
    }

    #[test]
    fn altitude_outside_the_model_is_an_error() {
        assert!(Atmosphere::Us76.at(-1.0).is_err());
        assert!(Atmosphere::Us76.at(90_000.0).is_err());
        assert!(Atmosphere::Us76.at(f64::NAN).is_err());
    }
}

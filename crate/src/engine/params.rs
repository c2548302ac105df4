//! The engine's geometry and model parameters, in one struct a scenario can override field by
//! field (`"engine_params": {...}`; every field has a default, unknown fields are refused).
//!
//! The engine is two-dimensional like the vehicle: every area is per metre of span, so an area
//! in m^2/m is a duct height in m. x runs from the isolator entrance (station 2) downstream.

use crate::error::Error;
use crate::physics::gas::{GAMMA_AIR, R_AIR};
use crate::physics::thermo::{self, GasModel, Thermo};
use crate::range::{Bound, Range};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The engine's parameters (docs/engine.md); each numeric one has a physical range
/// ([`PARAM_RANGES`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct ScramjetParams {
    /// The gas: thermally perfect (NASA polynomials for air, Jet-A products and vapour; the
    /// default) or calorically perfect with `gamma` and `gas_constant_j_kg_k` below.
    pub gas_model: GasModel,
    /// Ratio of specific heats of the calorically perfect gas (unused otherwise).
    pub gamma: f64,
    /// Specific gas constant of the calorically perfect gas, J/(kg K) (unused otherwise).
    pub gas_constant_j_kg_k: f64,

    /// Isolator height = isolator entrance area A2 per metre of span, m.
    pub isolator_height_m: f64,
    /// Isolator length L_iso (constant area), m.
    pub isolator_length_m: f64,
    /// Boundary-layer momentum thickness at the isolator entrance (Waltrup-Billig), m.
    pub momentum_thickness_m: f64,

    /// Combustor length, station 3 to station 4, m.
    pub combustor_length_m: f64,
    /// A4/A3: the combustor diverges linearly from A3 = A2 to A4.
    pub combustor_area_ratio: f64,
    /// Injector stations of stages 1 and 2, measured from the combustor entrance, m.
    pub injector_stations_m: [f64; 2],
    /// Length over which each stage's fuel mixes (mixing efficiency 0 -> 1), m.
    pub mixing_lengths_m: [f64; 2],
    /// Shape of the mixing curve eta = 1 - (1 - xi)^k, xi = (x - x_inj)/L_mix: k > 1 mixes
    /// fastest at the injector and ends with zero slope (no kink in the heat release).
    pub mixing_exponent: f64,
    /// Axial velocity of the injected fuel as a fraction of the stream's (0: normal injection).
    pub fuel_axial_velocity_ratio: f64,

    /// Stoichiometric fuel/air mass ratio of kerosene (default: Jet-A, C12H23, in this air,
    /// from the thermodynamic data: 0.06817).
    pub stoichiometric_fuel_air_ratio: f64,
    /// Lower heating value of kerosene at 298.15 K, J/kg (default: Jet-A vapour from the
    /// thermodynamic data, 43.35 MJ/kg, so that heat release and enthalpies agree).
    pub fuel_lower_heating_value_j_kg: f64,
    /// Fraction of the mixed fuel's heating value released.
    pub combustion_efficiency: f64,
    /// Temperature of the fuel as it leaves the cooling channels, K.
    pub fuel_temperature_k: f64,

    /// Skin-friction coefficient of isolator and combustor walls.
    pub skin_friction_coefficient: f64,
    /// Wall temperature held by the regenerative cooling, K.
    pub wall_temperature_k: f64,
    /// Stanton number / (cf/2) (Reynolds analogy; about Pr^(-2/3) = 1.24 for air).
    pub reynolds_analogy_factor: f64,

    /// A10/A4: aft-body expansion from the combustor exit to the nozzle exit.
    pub nozzle_area_ratio: f64,
    /// Nozzle length (used for the axial profile only), m.
    pub nozzle_length_m: f64,
    /// Nozzle efficiency on the static-enthalpy drop (actual / isentropic).
    pub nozzle_efficiency: f64,

    /// Thrust moment arm z_T about the centre of gravity, m (docs/model.md section 1).
    pub thrust_moment_arm_m: f64,

    /// An unstarted engine restarts only once the started solution would have at least this
    /// margin (hysteresis; the margin is 0 at the unstart boundary whichever criterion
    /// governs): fuel must be cut back well below the unstart point. An assumption of the
    /// model (docs/engine.md, "Restart").
    pub restart_margin: f64,
    /// Fraction of the started air mass flow an unstarted inlet still swallows. At least 0.05:
    /// an unstarted inlet spills part of its flow ahead of the expelled shock, not all of it
    /// (and the unstarted engine's thrust, a fraction of the started thrust, needs air).
    pub unstart_capture_fraction: f64,
    /// Fraction of the started engine's thrust an unstarted engine keeps.
    pub unstart_thrust_fraction: f64,

    /// Time constant of the first-order lag between commanded and burning fuel, s.
    pub fuel_lag_time_constant_s: f64,

    /// Runge-Kutta cells along the combustor (the cost of an evaluation scales with it; the
    /// scenario's work budget counts them too).
    pub combustor_cells: usize,
}

impl Default for ScramjetParams {
    fn default() -> Self {
        ScramjetParams {
            gas_model: GasModel::ThermallyPerfect,
            gamma: GAMMA_AIR,
            gas_constant_j_kg_k: R_AIR,
            isolator_height_m: 0.15,
            isolator_length_m: 0.8,
            momentum_thickness_m: 3.0e-3,
            combustor_length_m: 1.2,
            combustor_area_ratio: 2.0,
            injector_stations_m: [0.05, 0.6],
            mixing_lengths_m: [0.6, 0.6],
            mixing_exponent: 2.0,
            fuel_axial_velocity_ratio: 0.0,
            stoichiometric_fuel_air_ratio: thermo::jet_a_stoichiometric_fuel_air_ratio(),
            fuel_lower_heating_value_j_kg: thermo::jet_a_lower_heating_value_j_kg(),
            combustion_efficiency: 0.9,
            fuel_temperature_k: 800.0,
            skin_friction_coefficient: 0.002,
            wall_temperature_k: 1000.0,
            reynolds_analogy_factor: 1.24,
            nozzle_area_ratio: 4.0,
            nozzle_length_m: 3.0,
            nozzle_efficiency: 0.95,
            thrust_moment_arm_m: 2.5481,
            restart_margin: 0.3,
            unstart_capture_fraction: 0.6,
            unstart_thrust_fraction: 0.2,
            fuel_lag_time_constant_s: 0.2,
            combustor_cells: 30,
        }
    }
}

impl ScramjetParams {
    /// The gas the engine is computed with.
    pub fn thermo(&self) -> Thermo {
        match self.gas_model {
            GasModel::ThermallyPerfect => {
                Thermo::thermally_perfect(self.stoichiometric_fuel_air_ratio)
            }
            GasModel::CaloricallyPerfect => {
                Thermo::calorically_perfect(self.gamma, self.gas_constant_j_kg_k)
            }
        }
    }

    /// Combustor entrance x (end of the isolator), m.
    pub fn combustor_start_m(&self) -> f64 {
        self.isolator_length_m
    }

    pub fn combustor_end_m(&self) -> f64 {
        self.isolator_length_m + self.combustor_length_m
    }

    /// Refuses parameters outside their physical range ([`PARAM_RANGES`]), naming the field.
    /// The ranges are wide (other engines than this one's geometry and fuel), but each bounds
    /// a quantity where the model's relations still hold.
    pub fn validate(&self) -> Result<(), Error> {
        for param in &PARAM_RANGES {
            let range = &param.range;
            let (min, max) = (self.bound(range.min), self.bound(range.max));
            for (i, value) in (param.values)(self).into_iter().enumerate() {
                range.check_within(&range.at(i), value, min, max)?;
            }
        }
        if 2.0 * self.momentum_thickness_m >= self.isolator_height_m {
            return Err(Error::invalid(
                "engine_params.momentum_thickness_m",
                format!(
                    "{} m is more than half the isolator height ({} m)",
                    self.momentum_thickness_m, self.isolator_height_m
                ),
            ));
        }
        Ok(())
    }

    /// The value of a bound: a number, or the parameter it names.
    fn bound(&self, bound: Bound) -> f64 {
        match bound {
            Bound::At(value) => value,
            Bound::Field(name) => PARAM_RANGES
                .iter()
                .find(|r| r.name() == name)
                .and_then(|r| (r.values)(self).first().copied())
                // An unknown name refuses every value (the tests check each bound resolves).
                .unwrap_or(f64::NAN),
        }
    }
}

/// The declared range of one numeric engine parameter and the parameter's value (or an
/// array's elements): the one place where its bounds and unit are written.
/// [`ScramjetParams::validate`] checks every entry of [`PARAM_RANGES`], and the scenario's
/// schema (`crate::sim::schema`, `aeroprop schema`) publishes them.
#[derive(Debug, Clone, Copy)]
pub struct ParamRange {
    /// The range; its path is `engine_params.NAME` (`NAME[]` for every element of an array).
    pub range: Range,
    values: fn(&ScramjetParams) -> Vec<f64>,
}

impl ParamRange {
    /// The parameter's name inside `engine_params`.
    pub fn name(&self) -> &'static str {
        self.range.path.trim_start_matches("engine_params.")
    }
}

const fn physical(
    path: &'static str,
    min: f64,
    max: f64,
    unit: &'static str,
    values: fn(&ScramjetParams) -> Vec<f64>,
) -> ParamRange {
    ParamRange {
        range: Range::new(path, min, max, unit),
        values,
    }
}

/// The range of the scalar parameter `field`: its path is `engine_params.<field>`.
macro_rules! scalar {
    ($field:ident, $min:expr, $max:expr, $unit:expr) => {
        physical(
            concat!("engine_params.", stringify!($field)),
            $min,
            $max,
            $unit,
            |p| vec![p.$field],
        )
    };
}

/// Most combustor cells an engine may have (160 cells move the margin by 6e-5 from 30: more
/// buys nothing but cost).
pub const MAX_COMBUSTOR_CELLS: usize = 400;

/// The physical range of every numeric parameter, in the order they are checked.
pub const PARAM_RANGES: [ParamRange; 27] = [
    scalar!(gamma, 1.1, 1.67, ""),
    scalar!(gas_constant_j_kg_k, 150.0, 1000.0, "J/(kg K)"),
    scalar!(isolator_height_m, 0.03, 0.6, "m"),
    scalar!(isolator_length_m, 0.1, 3.0, "m"),
    scalar!(momentum_thickness_m, 1e-4, 0.03, "m"),
    scalar!(combustor_length_m, 0.3, 4.0, "m"),
    scalar!(combustor_area_ratio, 1.0, 5.0, ""),
    scalar!(mixing_exponent, 1.0, 20.0, ""),
    scalar!(fuel_axial_velocity_ratio, 0.0, 1.0, ""),
    scalar!(stoichiometric_fuel_air_ratio, 0.02, 0.1, ""),
    scalar!(fuel_lower_heating_value_j_kg, 1.0e7, 1.3e8, "J/kg"),
    scalar!(combustion_efficiency, 0.0, 1.0, ""),
    scalar!(fuel_temperature_k, 200.0, 1500.0, "K"),
    scalar!(skin_friction_coefficient, 0.0, 0.01, ""),
    scalar!(wall_temperature_k, 200.0, 3000.0, "K"),
    scalar!(reynolds_analogy_factor, 0.0, 5.0, ""),
    scalar!(nozzle_area_ratio, 1.0, 50.0, ""),
    scalar!(nozzle_length_m, 0.1, 20.0, "m"),
    scalar!(nozzle_efficiency, 0.5, 1.0, ""),
    scalar!(thrust_moment_arm_m, -10.0, 10.0, "m"),
    scalar!(restart_margin, 0.0, 1.0, ""),
    scalar!(unstart_capture_fraction, 0.05, 1.0, ""),
    scalar!(unstart_thrust_fraction, 0.0, 1.0, ""),
    scalar!(fuel_lag_time_constant_s, 0.0, 10.0, "s"),
    // Measured from the combustor entrance: anywhere along the combustor.
    ParamRange {
        range: Range::between(
            "engine_params.injector_stations_m[]",
            Bound::At(0.0),
            Bound::Field("combustor_length_m"),
            "m",
        ),
        values: |p| p.injector_stations_m.to_vec(),
    },
    physical("engine_params.mixing_lengths_m[]", 0.05, 5.0, "m", |p| {
        p.mixing_lengths_m.to_vec()
    }),
    ParamRange {
        range: Range::new(
            "engine_params.combustor_cells",
            4.0,
            MAX_COMBUSTOR_CELLS as f64,
            "",
        )
        .whole(),
        values: |p| vec![p.combustor_cells as f64],
    },
];

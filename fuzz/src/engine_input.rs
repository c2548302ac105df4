//! The engine target's input: a flight condition, fuel and a full set of engine parameters.
//!
//! Two encodings of the same [`EngineCase`] (an [`aeroprop::api::EngineQuery`]):
//! - JSON, when the bytes start with `{`: `{"mach", "altitude_m", "alpha_deg", "phi1",
//!   "phi2"?, "atmosphere"?, "was_unstarted"?, "engine_params"?}` with the names of
//!   `aeroprop engine`'s flags and of the scenario's `engine_params`, so that a reproducer
//!   reads as the command it stands for (the committed seeds are written so);
//! - compact binary otherwise, which libFuzzer explores far faster than JSON text: a flags
//!   byte (bit 0 was_unstarted, bit 1 the exponential atmosphere, bit 2 the calorically perfect
//!   gas), then one [`number`] per slot of [`slots`] in order, then the combustor
//!   cells, then the air's density factor and temperature offset. Bytes that run out leave the
//!   rest at their base values.
//!
//! [`number`]: Reader::number

use aeroprop::api::EngineQuery;
use aeroprop::engine::ScramjetParams;
use aeroprop::physics::atmosphere::{Atmosphere, AtmosphereParams};
use aeroprop::physics::thermo::GasModel;

/// The case is the query `aeroprop engine` and the page's engine view answer
/// ([`aeroprop::api::engine_report`]): one shape for the three.
pub type EngineCase = EngineQuery;

/// Values a binary slot may pick by index (tags 224-255): boundaries and non-finite numbers.
const SPECIALS: [f64; 32] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    2.0,
    0.5,
    1e-300,
    -1e-300,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    f64::EPSILON,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e155,
    1e-155,
    1e6,
    1e-6,
    100.0,
    0.01,
    4.0,
    7.0,
    1.05,
    1.01,
    1.8,
    86_000.0,
    30.0,
    -10.0,
    5000.0,
];

/// Reads the binary form.
struct Reader<'a> {
    bytes: &'a [u8],
}

impl Reader<'_> {
    fn byte(&mut self) -> Option<u8> {
        let (&b, rest) = self.bytes.split_first()?;
        self.bytes = rest;
        Some(b)
    }

    /// One number around `base` with a typical `span`, chosen by a tag byte:
    /// 0-63 the base; 64-127 base + span x (signed next byte) / 127; 128-159 base x
    /// 2^((signed next byte) / 8); 160-223 the next 8 bytes as a little-endian f64; 224-255
    /// one of [`SPECIALS`].
    fn number(&mut self, base: f64, span: f64) -> f64 {
        let Some(tag) = self.byte() else { return base };
        match tag {
            0..=63 => base,
            64..=127 => base + span * f64::from(self.byte().unwrap_or(0) as i8) / 127.0,
            128..=159 => base * 2f64.powf(f64::from(self.byte().unwrap_or(0) as i8) / 8.0),
            160..=223 => {
                let mut raw = [0u8; 8];
                for b in &mut raw {
                    *b = self.byte().unwrap_or(0);
                }
                f64::from_le_bytes(raw)
            }
            224..=255 => SPECIALS[usize::from(tag - 224)],
        }
    }
}

/// The base case: the fuel-step preset's trim point with the default engine.
pub fn base() -> EngineCase {
    EngineCase {
        mach: 6.0,
        altitude_m: 24_000.0,
        alpha_deg: 2.3,
        phi1: 0.33,
        phi2: 0.0,
        atmosphere: Atmosphere::Us76,
        was_unstarted: false,
        engine_params: ScramjetParams::default(),
        sensitivities: false,
        atmosphere_params: AtmosphereParams::default(),
    }
}

/// The case the bytes stand for (see the module's documentation); `None` for JSON that is not
/// a query.
pub fn decode(data: &[u8]) -> Option<EngineCase> {
    if data.first() == Some(&b'{') {
        return serde_json::from_slice(data).ok();
    }
    let mut r = Reader { bytes: data };
    let mut case = base();
    let flags = r.byte().unwrap_or(0);
    case.was_unstarted = flags & 1 != 0;
    if flags & 2 != 0 {
        case.atmosphere = Atmosphere::Exponential;
    }
    if flags & 4 != 0 {
        case.engine_params.gas_model = GasModel::CaloricallyPerfect;
    }
    for (slot, span) in slots(&mut case) {
        *slot = r.number(*slot, span);
    }
    case.engine_params.combustor_cells = match r.byte() {
        None | Some(0..=127) => case.engine_params.combustor_cells,
        Some(_) => usize::from(u16::from_le_bytes([
            r.byte().unwrap_or(0),
            r.byte().unwrap_or(0),
        ])),
    };
    // The air's departures come last, so that the committed binary seeds keep their meaning.
    let air = &mut case.atmosphere_params;
    air.density_scale = r.number(air.density_scale, 1.0);
    air.temperature_offset_k = r.number(air.temperature_offset_k, 50.0);
    Some(case)
}

/// Every number of the case with its typical span, in the binary form's order.
fn slots(case: &mut EngineCase) -> Vec<(&mut f64, f64)> {
    let p = &mut case.engine_params;
    let [inj1, inj2] = &mut p.injector_stations_m;
    let [mix1, mix2] = &mut p.mixing_lengths_m;
    vec![
        (&mut case.mach, 3.0),
        (&mut case.altitude_m, 24_000.0),
        (&mut case.alpha_deg, 12.0),
        (&mut case.phi1, 1.5),
        (&mut case.phi2, 1.5),
        (&mut p.gamma, 0.4),
        (&mut p.gas_constant_j_kg_k, 287.0),
        (&mut p.isolator_height_m, 0.15),
        (&mut p.isolator_length_m, 0.8),
        (&mut p.momentum_thickness_m, 3e-3),
        (&mut p.combustor_length_m, 1.2),
        (&mut p.combustor_area_ratio, 2.0),
        (inj1, 0.6),
        (inj2, 0.6),
        (mix1, 0.6),
        (mix2, 0.6),
        (&mut p.mixing_exponent, 2.0),
        (&mut p.fuel_axial_velocity_ratio, 1.0),
        (&mut p.stoichiometric_fuel_air_ratio, 0.07),
        (&mut p.fuel_lower_heating_value_j_kg, 4e7),
        (&mut p.combustion_efficiency, 1.0),
        (&mut p.fuel_temperature_k, 800.0),
        (&mut p.skin_friction_coefficient, 0.002),
        (&mut p.wall_temperature_k, 1000.0),
        (&mut p.reynolds_analogy_factor, 1.24),
        (&mut p.nozzle_area_ratio, 4.0),
        (&mut p.nozzle_length_m, 3.0),
        (&mut p.nozzle_efficiency, 1.0),
        (&mut p.thrust_moment_arm_m, 2.5),
        (&mut p.restart_margin, 1.0),
        (&mut p.unstart_capture_fraction, 1.0),
        (&mut p.unstart_thrust_fraction, 1.0),
        (&mut p.fuel_lag_time_constant_s, 0.2),
    ]
}

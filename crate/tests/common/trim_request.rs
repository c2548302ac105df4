//! A trim request at a flight Mach number, shared by the tests and the benches (each includes
//! this file with `#[path]`).

use aeroprop::vehicle::{TrimKind, TrimRequest, Vehicle};

/// The request to trim at `mach` (in the default vehicle's atmosphere) and `altitude_m`, stage 1
/// at `phi1` and stage 2 unfuelled.
pub fn trim_request(mach: f64, altitude_m: f64, kind: TrimKind, phi1: f64) -> TrimRequest {
    let air = Vehicle::default().atmosphere.at(altitude_m).unwrap();
    TrimRequest {
        velocity_m_s: mach * air.speed_of_sound_m_s,
        altitude_m,
        kind,
        phi1,
        phi2: 0.0,
    }
}

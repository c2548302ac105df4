//! Inlet: the paper's CFD table of isolator-entrance Mach M2 and total-pressure recovery
//! sigma = pt2/pt0 (Table 1), bilinear in (flight Mach, alpha), and the air it captures.
//!
//! Outside the table (Mach outside 4-7, alpha outside -2..8 deg: [`TABLE_MACH_RANGE`],
//! [`TABLE_ALPHA_RANGE_DEG`]; or the missing Mach 4 / 8 deg corner) the table is evaluated at the nearest point of its domain and the result is
//! flagged `in_table = false`: never a silent extrapolation, and a clear reason for the
//! simulation to warn or stop, while trim and linearisation keep a continuous function.

use super::FlightCondition;
use crate::error::Error;
use crate::numerics::math;
use crate::physics::gas;
use crate::physics::thermo::Thermo;
use serde::Serialize;

/// Flight Mach numbers the table covers: the one-d engine's range (the operability map's, the
/// time loop's inlet-table stop and the scenario's initial Mach all read it from here).
pub const TABLE_MACH_RANGE: (f64, f64) = (4.0, 7.0);
/// Angles of attack at the intake the table covers, deg (the Mach 4 / 8 deg corner is
/// missing; `in_table` is false there).
pub const TABLE_ALPHA_RANGE_DEG: (f64, f64) = (-2.0, 8.0);

/// The table's nodes: its interpolation has a kink at each (the sensitivities do not difference
/// across them).
pub const MACHS: [f64; 4] = [TABLE_MACH_RANGE.0, 5.0, 6.0, TABLE_MACH_RANGE.1];
pub const ALPHAS_DEG: [f64; 6] = [
    TABLE_ALPHA_RANGE_DEG.0,
    0.0,
    2.0,
    4.0,
    6.0,
    TABLE_ALPHA_RANGE_DEG.1,
];
/// Paper Table 1. The Mach 4 / 8 deg entries are missing (NaN marks them; never read).
const M2: [[f64; 6]; 4] = [
    [1.85, 1.76, 1.66, 1.56, 1.45, f64::NAN],
    [2.35, 2.25, 2.15, 2.05, 1.92, 1.79],
    [2.71, 2.61, 2.51, 2.41, 2.26, 2.11],
    [2.88, 2.78, 2.66, 2.54, 2.39, 2.24],
];
const SIGMA: [[f64; 6]; 4] = [
    [0.693, 0.692, 0.691, 0.683, 0.664, f64::NAN],
    [0.594, 0.590, 0.579, 0.561, 0.532, 0.493],
    [0.519, 0.504, 0.478, 0.439, 0.401, 0.358],
    [0.442, 0.388, 0.337, 0.291, 0.254, 0.228],
];

/// What the inlet delivers to the isolator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InletState {
    pub m2: f64,
    pub sigma: f64,
    /// False when (Mach, alpha) lies outside the CFD table: the values are those of the
    /// nearest point of the table, not an extrapolation.
    pub in_table: bool,
}

/// Table lookup. Mach and alpha must be finite; anything else is an error.
pub fn inlet_state(mach: f64, alpha_rad: f64) -> Result<InletState, Error> {
    Error::check_range("flight Mach", mach, 0.0, 50.0)?;
    Error::check_range("alpha_rad", alpha_rad, -1.5, 1.5)?;
    let alpha_deg = alpha_rad.to_degrees();
    let m = mach.clamp(MACHS[0], MACHS[3]);
    let mut a = alpha_deg.clamp(ALPHAS_DEG[0], ALPHAS_DEG[5]);
    let (i, tm) = cell(&MACHS, m);
    // The missing corner: the only cell with a NaN is Mach 4-5 / alpha 6-8 deg. Inside it the
    // Mach 4 edge has no data; project onto alpha = 6 deg.
    if i == 0 && a > 6.0 && tm < 1.0 {
        a = 6.0;
    }
    let (j, ta) = cell(&ALPHAS_DEG, a);
    let in_table = m == mach && a == alpha_deg;
    Ok(InletState {
        m2: bilinear(&M2, i, j, tm, ta),
        sigma: bilinear(&SIGMA, i, j, tm, ta),
        in_table,
    })
}

/// Index of the cell holding v and the fraction across it.
fn cell(nodes: &[f64], v: f64) -> (usize, f64) {
    let i = nodes
        .iter()
        .rposition(|&n| n <= v)
        .unwrap_or(0)
        .min(nodes.len() - 2);
    (i, (v - nodes[i]) / (nodes[i + 1] - nodes[i]))
}

/// Bilinear interpolation; a corner with weight zero is never multiplied (the NaN corner).
fn bilinear(t: &[[f64; 6]; 4], i: usize, j: usize, tm: f64, ta: f64) -> f64 {
    let corners = [
        (t[i][j], (1.0 - tm) * (1.0 - ta)),
        (t[i + 1][j], tm * (1.0 - ta)),
        (t[i][j + 1], (1.0 - tm) * ta),
        (t[i + 1][j + 1], tm * ta),
    ];
    corners
        .iter()
        .filter(|(_, w)| *w != 0.0)
        .map(|(v, w)| v * w)
        .sum()
}

/// Free-stream and isolator-entrance state for one flight condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capture {
    pub inlet: InletState,
    /// Total (sensible) enthalpy of the free stream, conserved through the inlet, J/kg.
    pub total_enthalpy_j_kg: f64,
    /// Total temperature, from the total enthalpy: h(Tt) = H.
    pub total_temperature_k: f64,
    pub free_stream_total_pressure_pa: f64,
    /// Station 2 static pressure and temperature.
    pub p2_pa: f64,
    pub t2_k: f64,
    /// Air mass flow through A2 by continuity, kg/(s m).
    pub mdot_air_kg_s: f64,
    /// Free-stream tube of the captured air, A0 = mdot/(rho0 V0), m^2/m.
    pub free_stream_area_m2: f64,
}

/// The air the inlet delivers to A2: total enthalpy conserved, pt2 = sigma pt0, and M2 from
/// the table; static states from the gas's isentropic relations
/// (s(T) - R ln p = s(Tt) - R ln pt), the mass flow by continuity at A2.
pub fn capture(flight: &FlightCondition, area2_m2: f64, thermo: &Thermo) -> Result<Capture, Error> {
    Error::check_range("velocity_m_s", flight.velocity_m_s, 1.0, 2.0e4)?;
    let inlet = inlet_state(flight.mach, flight.alpha_rad)?;
    let air = &flight.air;
    let gas = thermo.air();
    let t0 = air.temperature_k;
    let h_total = gas.enthalpy(t0) + 0.5 * flight.velocity_m_s * flight.velocity_m_s;
    let tt0 = gas.temperature_from_enthalpy(h_total, t0 * gas::psi(1.4, flight.mach))?;
    let pt0 = air.pressure_pa * math::exp((gas.entropy(tt0) - gas.entropy(t0)) / gas.r);
    let pt2 = inlet.sigma * pt0;
    let t2 = gas.static_temperature(h_total, inlet.m2 * inlet.m2, tt0 / gas::psi(1.4, inlet.m2))?;
    let p2 = pt2 * math::exp(-(gas.entropy(tt0) - gas.entropy(t2)) / gas.r);
    let v2 = inlet.m2 * gas.sound_speed(t2);
    let mdot = p2 / (gas.r * t2) * v2 * area2_m2;
    Ok(Capture {
        inlet,
        total_enthalpy_j_kg: h_total,
        total_temperature_k: tt0,
        free_stream_total_pressure_pa: pt0,
        p2_pa: p2,
        t2_k: t2,
        mdot_air_kg_s: mdot,
        free_stream_area_m2: mdot / (air.density_kg_m3 * flight.velocity_m_s),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_nodes_are_reproduced_exactly() {
        let s = inlet_state(5.0, 2f64.to_radians()).unwrap();
        assert!((s.m2 - 2.15).abs() < 1e-12 && (s.sigma - 0.579).abs() < 1e-12);
        assert!(s.in_table);
        let s = inlet_state(7.0, 8f64.to_radians()).unwrap();
        assert!((s.m2 - 2.24).abs() < 1e-12 && s.in_table);
    }

    #[test]
    fn interpolation_is_bilinear_between_nodes() {
        let s = inlet_state(5.5, 3f64.to_radians()).unwrap();
        let want = 0.25 * (2.15 + 2.05 + 2.51 + 2.41);
        assert!((s.m2 - want).abs() < 1e-12, "{}", s.m2);
    }

    #[test]
    fn outside_the_table_is_flagged_and_clamped() {
        let s = inlet_state(7.5, 0.0).unwrap();
        assert!(!s.in_table);
        assert!((s.m2 - 2.78).abs() < 1e-12);
        let corner = inlet_state(4.2, 7f64.to_radians()).unwrap();
        assert!(!corner.in_table && corner.m2.is_finite() && corner.sigma.is_finite());
        assert!(inlet_state(f64::NAN, 0.0).is_err());
    }
}

//! The designs of a gain schedule (`controller.schedule`): at each design Mach a trim of the
//! initial trim's kind and fuel (not a fuel schedule's demand there, which may lie past the
//! level trim's unstart, as the acceleration cases' does), at the altitude the schedule's law
//! gives, its linearisation on the design model and the LQR design there (control::schedule
//! has the law that flies them).

use crate::control::lqr;
use crate::control::schedule::{DesignAltitude, DesignPoint, GainSchedule, ScheduledLaw};
use crate::control::{linearize_as, LqrWeights};
use crate::engine::ThrustModel;
use crate::error::Error;
use crate::physics::atmosphere::Air;
use crate::vehicle::{trim, Trim, TrimRequest, Vehicle};

use super::super::scenario::INITIAL_ALTITUDE_RANGE_M;

/// Every design of `schedule`, in its order; a design that fails (no trim, no stabilising
/// solution) is refused at `controller.schedule.mach[i]` with its Mach and altitude.
pub(super) fn design_schedule(
    schedule: &GainSchedule,
    weights: &LqrWeights,
    vehicle: &Vehicle,
    engine: &dyn ThrustModel,
    initial: &InitialTrim,
) -> Result<ScheduledLaw, Error> {
    let points = schedule
        .mach
        .iter()
        .enumerate()
        .map(|(i, &mach)| {
            design_point(schedule.altitude, mach, weights, vehicle, engine, initial).map_err(
                |(altitude_m, e)| Error::AtField {
                    field: format!("controller.schedule.mach[{i}]"),
                    cause: Box::new(Error::Infeasible(format!(
                        "no design at Mach {mach}{}: {e}",
                        altitude_m.map_or(String::new(), |h| format!(", altitude {h:.0} m"))
                    ))),
                },
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ScheduledLaw { points })
}

/// The initial trim: the scenario's initial Mach, its request and the trim found.
pub(super) struct InitialTrim<'a> {
    pub(super) mach: f64,
    pub(super) request: &'a TrimRequest,
    pub(super) trim: &'a Trim,
}

/// The design at one Mach; on failure the altitude it was sought at (if one was found).
fn design_point(
    law: DesignAltitude,
    mach: f64,
    weights: &LqrWeights,
    vehicle: &Vehicle,
    engine: &dyn ThrustModel,
    initial: &InitialTrim,
) -> Result<DesignPoint, (Option<f64>, Error)> {
    // At the initial Mach the request is the initial trim's own, so that this design is the
    // unscheduled one, bit for bit.
    let at_point = if mach == initial.mach {
        *initial.request
    } else {
        let altitude_m =
            design_altitude(law, mach, &vehicle.atmosphere, initial).map_err(|e| (None, e))?;
        let air = vehicle
            .atmosphere
            .at(altitude_m)
            .map_err(|e| (Some(altitude_m), e))?;
        TrimRequest {
            velocity_m_s: mach * air.speed_of_sound_m_s,
            altitude_m,
            ..*initial.request
        }
    };
    let fail = |e: Error| (Some(at_point.altitude_m), e);
    let trimmed = trim(vehicle, engine, &at_point).map_err(fail)?;
    let view = weights.design_model.thrust_view();
    let lin = linearize_as(vehicle, engine, &trimmed, view).map_err(fail)?;
    let design =
        lqr::design(&lin, &trimmed, weights, vehicle.params.elevator_limit_rad).map_err(fail)?;
    Ok(DesignPoint {
        mach,
        q_pa: dynamic_pressure(&vehicle.atmosphere, &trimmed).map_err(fail)?,
        trim: trimmed,
        design,
    })
}

fn dynamic_pressure(air: &Air, t: &Trim) -> Result<f64, Error> {
    let state = air.at(t.state.altitude_m)?;
    Ok(0.5 * state.density_kg_m3 * t.state.velocity_m_s * t.state.velocity_m_s)
}

/// The altitude of the design at `mach`: the initial one, or where `mach` has the initial
/// trim's dynamic pressure (bisected within the initial altitude's range; at a given Mach q
/// falls with altitude).
fn design_altitude(
    law: DesignAltitude,
    mach: f64,
    air: &Air,
    initial: &InitialTrim,
) -> Result<f64, Error> {
    if law == DesignAltitude::Initial {
        return Ok(initial.request.altitude_m);
    }
    let q0 = dynamic_pressure(air, initial.trim)?;
    let q_at = |h: f64| -> Result<f64, Error> {
        let s = air.at(h)?;
        let v = mach * s.speed_of_sound_m_s;
        Ok(0.5 * s.density_kg_m3 * v * v)
    };
    let (mut lo, mut hi) = INITIAL_ALTITUDE_RANGE_M;
    if q_at(lo)? < q0 || q_at(hi)? > q0 {
        return Err(Error::Infeasible(format!(
            "the initial dynamic pressure, {q0:.0} Pa, is not reached at Mach {mach} between \
             {lo} and {hi} m"
        )));
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if q_at(mid)? > q0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

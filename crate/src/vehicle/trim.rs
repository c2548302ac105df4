//! Trim: the steady level-flight condition at a given speed and altitude.
//!
//! - Full trim solves alpha (= theta, level flight), de and phi1 for Vdot = alphadot = qdot = 0.
//! - Fixed-fuel trim takes phi1 as given and solves alpha and de for alphadot = qdot = 0; the
//!   remaining Vdot is reported (the paper cruises at fixed phi1 and lets the vehicle accelerate).
//!
//! Both use Newton's method with a forward-difference Jacobian and a backtracking line search on
//! the scaled residual norm. The iterates see the engine's started solution; the trim found
//! is checked to be started (past the unstart boundary it is an error that says so).

use super::dynamics::{State, Vehicle, VehicleParams};
use crate::engine::{Fuel, ParkerFit, Propulsion, ThrustModel};
use crate::error::Error;
use crate::numerics::units::FT;
use crate::physics::atmosphere::Atmosphere;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrimKind {
    #[default]
    Full,
    FixedFuel,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimRequest {
    pub velocity_m_s: f64,
    pub altitude_m: f64,
    pub kind: TrimKind,
    /// Given stage-1 equivalence ratio for a fixed-fuel trim; first guess for a full trim.
    pub phi1: f64,
    /// Stage-2 equivalence ratio, held at this value in both kinds.
    pub phi2: f64,
}

/// A trimmed operating point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Trim {
    pub state: State,
    pub mach: f64,
    pub delta_e_rad: f64,
    pub fuel: Fuel,
    /// Residual acceleration: zero for a full trim, the cruise acceleration for a fixed-fuel one.
    pub vdot_m_s2: f64,
    pub propulsion: Propulsion,
}

const MAX_ITERATIONS: usize = 60;
/// Convergence on the residuals scaled by `residual_scale` (dimensionless).
const TOLERANCE: f64 = 1e-11;
const FD_STEP: f64 = 1e-7;
const ALPHA_BOUNDS_RAD: (f64, f64) = (-0.2, 0.3);
const PHI_BOUNDS: (f64, f64) = (0.0, 2.0);

/// The first guess of phi1 a full trim falls back to when the caller's own guess fails.
const DEFAULT_PHI1_GUESS: f64 = 0.3;

pub fn trim(vehicle: &Vehicle, engine: &dyn ThrustModel, req: &TrimRequest) -> Result<Trim, Error> {
    let first = trim_from(vehicle, engine, req);
    // A full trim's phi1 is only a first guess: one far from the answer (past the unstart
    // boundary, where the started solution's thrust barely moves with fuel) can stall Newton's
    // method, so a failed guess is retried from the default one before giving up.
    if first.is_err() && req.kind == TrimKind::Full && req.phi1 != DEFAULT_PHI1_GUESS {
        let retry = TrimRequest {
            phi1: DEFAULT_PHI1_GUESS,
            ..*req
        };
        if let Ok(t) = trim_from(vehicle, engine, &retry) {
            return Ok(t);
        }
    }
    first
}

fn trim_from(
    vehicle: &Vehicle,
    engine: &dyn ThrustModel,
    req: &TrimRequest,
) -> Result<Trim, Error> {
    Error::check_range("velocity_m_s", req.velocity_m_s, 1.0, 1.0e4)?;
    Error::check_range("phi1", req.phi1, PHI_BOUNDS.0, PHI_BOUNDS.1)?;
    Error::check_range("phi2", req.phi2, PHI_BOUNDS.0, PHI_BOUNDS.1)?;
    // Any atmosphere error (altitude out of range) surfaces here, before iterating.
    vehicle.atmosphere.at(req.altitude_m)?;

    let unknowns = match req.kind {
        TrimKind::Full => DVector::from_vec(vec![0.03, 0.2, req.phi1.max(0.05)]),
        TrimKind::FixedFuel => DVector::from_vec(vec![0.03, 0.2]),
    };
    let point = |u: &DVector<f64>| operating_point(vehicle, engine, req, u);
    let residual = |u: &DVector<f64>| -> Result<DVector<f64>, Error> {
        let (_, _, xdot) = point(u)?;
        let scaled = residual_scale(vehicle, &xdot);
        Ok(match req.kind {
            TrimKind::Full => DVector::from_vec(scaled.to_vec()),
            TrimKind::FixedFuel => DVector::from_vec(scaled[1..].to_vec()),
        })
    };
    let solution = newton(residual, unknowns)?;
    let (x, fuel, xdot) = point(&solution)?;
    let delta_e_rad = solution[1];
    let limit = vehicle.params.elevator_limit_rad;
    if delta_e_rad.abs() > limit {
        return Err(Error::Infeasible(format!(
            "trim needs an elevator deflection of {:.2} deg, beyond its limit of {:.1} deg",
            delta_e_rad.to_degrees(),
            limit.to_degrees()
        )));
    }
    let flight = vehicle.flight_condition(&x, x.alpha_rad)?;
    engine.check_started(&flight, fuel)?;
    Ok(Trim {
        state: x,
        mach: flight.mach,
        delta_e_rad,
        fuel,
        vdot_m_s2: xdot.velocity_m_s,
        propulsion: engine.propulsion(&flight, fuel)?,
    })
}

/// State, fuel and state derivative for the trim unknowns [alpha, de, (phi1)].
fn operating_point(
    vehicle: &Vehicle,
    engine: &dyn ThrustModel,
    req: &TrimRequest,
    u: &DVector<f64>,
) -> Result<(State, Fuel, State), Error> {
    let alpha = u[0];
    if !(ALPHA_BOUNDS_RAD.0..=ALPHA_BOUNDS_RAD.1).contains(&alpha) {
        return Err(Error::Infeasible(format!(
            "no trim: the solver was driven to alpha = {:.1} deg",
            alpha.to_degrees()
        )));
    }
    let phi1 = if u.len() > 2 { u[2] } else { req.phi1 };
    if phi1 < PHI_BOUNDS.0 {
        return Err(Error::Infeasible(format!(
            "no level-flight trim with phi1 >= 0: with phi2 = {} alone the engine's thrust \
             exceeds the drag (lower phi2)",
            req.phi2
        )));
    }
    let fuel = Fuel {
        phi1,
        phi2: req.phi2,
    };
    let x = State {
        velocity_m_s: req.velocity_m_s,
        alpha_rad: alpha,
        altitude_m: req.altitude_m,
        theta_rad: alpha,
        q_rad_s: 0.0,
    };
    let flight = vehicle.flight_condition(&x, alpha)?;
    let thrust = engine.propulsion(&flight, fuel)?;
    let xdot = vehicle.derivatives(
        &x,
        u[1],
        thrust.thrust_n_per_m,
        thrust.thrust_moment_nm_per_m,
    )?;
    Ok((x, fuel, xdot))
}

/// [Vdot/g, alphadot, qdot] in comparable units: accelerations in g, rates in rad/s (per s).
fn residual_scale(vehicle: &Vehicle, xdot: &State) -> [f64; 3] {
    [
        xdot.velocity_m_s / vehicle.params.gravity_m_s2,
        xdot.alpha_rad,
        xdot.q_rad_s,
    ]
}

/// Damped Newton iteration on a square system, forward-difference Jacobian.
fn newton<F>(f: F, mut u: DVector<f64>) -> Result<DVector<f64>, Error>
where
    F: Fn(&DVector<f64>) -> Result<DVector<f64>, Error>,
{
    let mut r = f(&u)?;
    for _ in 0..MAX_ITERATIONS {
        if r.amax() < TOLERANCE {
            return Ok(u);
        }
        let jacobian = forward_jacobian(&f, &u, &r)?;
        let step = jacobian
            .lu()
            .solve(&(-&r))
            .ok_or_else(|| Error::NoConvergence {
                what: "trim".into(),
                detail: "singular Jacobian: the controls have no authority over the residuals"
                    .into(),
            })?;
        let (next_u, next_r) = line_search(&f, &u, &r, &step)?;
        u = next_u;
        r = next_r;
        if u.len() > 2 && !(PHI_BOUNDS.0..=PHI_BOUNDS.1).contains(&u[2]) {
            return Err(Error::Infeasible(format!(
                "no trim: it would need phi1 = {:.3}, outside [{}, {}]",
                u[2], PHI_BOUNDS.0, PHI_BOUNDS.1
            )));
        }
    }
    Err(Error::NoConvergence {
        what: "trim".into(),
        detail: format!(
            "largest scaled residual {:.2e} after {MAX_ITERATIONS} iterations",
            r.amax()
        ),
    })
}

fn forward_jacobian<F>(f: &F, u: &DVector<f64>, r: &DVector<f64>) -> Result<DMatrix<f64>, Error>
where
    F: Fn(&DVector<f64>) -> Result<DVector<f64>, Error>,
{
    let mut jacobian = DMatrix::zeros(r.len(), u.len());
    for j in 0..u.len() {
        let mut shifted = u.clone();
        shifted[j] += FD_STEP;
        let column = (f(&shifted)? - r) / FD_STEP;
        jacobian.set_column(j, &column);
    }
    Ok(jacobian)
}

/// Halves the Newton step until the residual norm falls (or accepts the smallest step tried).
fn line_search<F>(
    f: &F,
    u: &DVector<f64>,
    r: &DVector<f64>,
    step: &DVector<f64>,
) -> Result<(DVector<f64>, DVector<f64>), Error>
where
    F: Fn(&DVector<f64>) -> Result<DVector<f64>, Error>,
{
    let mut scale = 1.0;
    let mut last_error = None;
    for _ in 0..12 {
        let candidate = u + step * scale;
        match f(&candidate) {
            Ok(rc) if rc.norm() < r.norm() => return Ok((candidate, rc)),
            Ok(_) => {}
            Err(e) => last_error = Some(e),
        }
        scale *= 0.5;
    }
    Err(last_error.unwrap_or(Error::NoConvergence {
        what: "trim".into(),
        detail: format!("no descent from a scaled residual of {:.2e}", r.amax()),
    }))
}

/// The source model's own setting for its published reference trim (docs/model.md section 5):
/// exponential atmosphere, g = 32.17 ft/s^2, Parker's thrust fit, level flight at 85 000 ft and
/// 7702.0808 ft/s. Published: alpha 1.6443 deg, de 12.539 deg, Phi 0.26807.
pub fn parker_reference() -> (Vehicle, ParkerFit, TrimRequest) {
    let params = VehicleParams {
        gravity_m_s2: 32.17 * FT,
        ..VehicleParams::default()
    };
    let vehicle = Vehicle {
        params,
        atmosphere: Atmosphere::Exponential.into(),
    };
    let request = TrimRequest {
        velocity_m_s: 7702.0808 * FT,
        altitude_m: 85_000.0 * FT,
        kind: TrimKind::Full,
        phi1: 0.3,
        phi2: 0.0,
    };
    let arm = crate::engine::ScramjetParams::default().thrust_moment_arm_m;
    (vehicle, ParkerFit::new(arm), request)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_trim_reproduces_the_published_reference() {
        let (vehicle, engine, request) = parker_reference();
        let t = trim(&vehicle, &engine, &request).unwrap();
        // Published to 5 significant figures: alpha 1.6443 deg, de 12.539 deg, Phi 0.26807.
        assert!(
            (t.state.alpha_rad.to_degrees() - 1.6443).abs() < 1e-3,
            "{t:?}"
        );
        assert!((t.delta_e_rad.to_degrees() - 12.539).abs() < 2e-3, "{t:?}");
        assert!((t.fuel.phi1 - 0.26807).abs() < 2e-5, "{t:?}");
        assert_eq!(t.state.theta_rad, t.state.alpha_rad);
        assert!(t.vdot_m_s2.abs() < 1e-9);
    }

    #[test]
    fn fixed_fuel_trim_reports_the_acceleration() {
        let (vehicle, engine, mut request) = parker_reference();
        request.kind = TrimKind::FixedFuel;
        request.phi1 = 0.26807;
        let at_reference = trim(&vehicle, &engine, &request).unwrap();
        assert!(at_reference.vdot_m_s2.abs() < 2e-3, "{at_reference:?}");
        request.phi1 = 0.35;
        let richer = trim(&vehicle, &engine, &request).unwrap();
        // More fuel at the same alpha and de: dT/dPhi ~ 6.4e3 lbf/ft per unit Phi, so
        // Vdot ~ 0.082 * 6.4e3 * 14.59 / 14364 ~ 0.53 m/s^2 before the small alpha/de change.
        assert!(
            richer.vdot_m_s2 > 0.4 && richer.vdot_m_s2 < 0.7,
            "{richer:?}"
        );
        assert_eq!(richer.fuel.phi1, 0.35);
    }

    #[test]
    fn trim_beyond_the_elevator_stop_is_an_error() {
        let (mut vehicle, engine, request) = parker_reference();
        vehicle.params.elevator_limit_rad = 5f64.to_radians();
        let err = trim(&vehicle, &engine, &request).unwrap_err();
        assert!(err.to_string().contains("beyond its limit"), "{err}");
    }

    #[test]
    fn trim_out_of_the_atmosphere_is_an_error() {
        let (vehicle, engine, mut request) = parker_reference();
        request.altitude_m = 120_000.0;
        assert!(matches!(
            trim(&vehicle, &engine, &request),
            Err(Error::OutOfRange { .. })
        ));
    }
}

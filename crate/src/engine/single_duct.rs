//! The single-duct solver of `aeroprop duct`: the [`super::flow_ode`] march on a user's grid.
//!
//! A single quasi-1-D duct on the user's grid: the component-level solver behind
//! `aeroprop duct`, for studying one component and for verifying the march against the
//! classical flows (isentropic area change, Rayleigh heat addition, Fanno friction).
//!
//! Area, prescribed total temperature and hydraulic diameter are linear between the user's
//! nodes; each user cell is divided into `SUBSTEPS` Runge-Kutta steps. When the prescribed
//! inflow cannot pass (heat or friction drive it to M = 1 before the end), the result says
//! `choked` and ends where the flow became sonic.
//!
//! Every input has a range (in the doc comment of its field), checked before the march. The
//! march itself refuses a flow whose static temperature leaves [`T_MIN_K`]..[`T_MAX_K`], the
//! range in which the shared march solves for the temperature (outside it the temperature would
//! be held at the bound and the Mach number come out wrong: strong cooling of a supersonic flow,
//! whose Mach number grows without bound, ends so). A solution is returned only if every number
//! in it is finite and p, T and pt are positive; anything else is an error.

use super::flow_ode::{march_variable, rk4_step, sonic_point, stage_x, Side, Station};
use crate::error::{shown, Error};
use crate::physics::gas;
use crate::physics::thermo::{Composition, Gas, Thermo, T_MAX_K, T_MIN_K};
use serde::{Deserialize, Serialize};

/// Runge-Kutta steps per user cell.
const SUBSTEPS: usize = 32;
/// Largest number of nodes (x_m and the arrays beside it): about 12 us each natively, 0.12 s at
/// the cap.
pub const MAX_NODES: usize = 10_001;
/// Range of x, m.
pub const X_RANGE_M: (f64, f64) = (-1.0e3, 1.0e3);
/// Shortest cell, m.
pub const MIN_CELL_M: f64 = 1.0e-6;
/// Range of an area, m^2 (per metre of span for a two-dimensional channel).
pub const AREA_RANGE_M2: (f64, f64) = (1.0e-6, 1.0e4);
/// Range of a prescribed total temperature, K.
pub const TT_RANGE_K: (f64, f64) = (T_MIN_K, 1.0e6);
/// Range of a hydraulic diameter, m.
pub const HYDRAULIC_DIAMETER_RANGE_M: (f64, f64) = (1.0e-6, 1.0e3);
/// Range of the inflow Mach number (either side of 1).
pub const INFLOW_MACH_RANGE: (f64, f64) = (1.0e-3, 20.0);
/// Range of the skin-friction coefficient.
pub const CF_RANGE: (f64, f64) = (0.0, 0.1);

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inflow {
    /// Mach number, 0.001 to 20 (either side of 1; exactly 1 marches on the supersonic side).
    pub mach: f64,
    /// Static pressure, Pa, 1e-6 to 1e9.
    #[serde(rename = "p_Pa")]
    pub p_pa: f64,
    /// Static temperature, K, 200 to 6000 (the range of the march's temperature solve, which
    /// the flow's static temperature must keep all along the duct).
    #[serde(rename = "T_K")]
    pub t_k: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DuctProblem {
    /// Ratio of specific heats of the calorically perfect gas, 1.01 to 1.8.
    pub gamma: f64,
    pub inflow: Inflow,
    /// Stations, m: 2 to [`MAX_NODES`] values, strictly increasing, within -1000..1000, cells at
    /// least 1e-6 m long.
    pub x_m: Vec<f64>,
    /// Area at each station, m^2, 1e-6 to 1e4 (as many values as x_m).
    pub area_m2: Vec<f64>,
    /// Prescribed total temperature (heat addition or loss), K, 200 to 1e6 at each station;
    /// constant if absent. Its first value must be the inflow's total temperature.
    #[serde(rename = "Tt_K", default)]
    pub tt_k: Option<Vec<f64>>,
    /// Skin-friction coefficient, 0 to 0.1.
    #[serde(default)]
    pub cf: f64,
    /// Hydraulic diameter, m, 1e-6 to 1e3 at each station; if absent, that of a
    /// two-dimensional channel per metre of span, D_h = 2 A (the engine's convention).
    #[serde(default)]
    pub hydraulic_diameter_m: Option<Vec<f64>>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DuctSolution {
    pub x_m: Vec<f64>,
    pub mach: Vec<f64>,
    #[serde(rename = "p_Pa")]
    pub p_pa: Vec<f64>,
    #[serde(rename = "T_K")]
    pub t_k: Vec<f64>,
    #[serde(rename = "pt_Pa")]
    pub pt_pa: Vec<f64>,
    /// The flow reached M = 1 before the end of the duct; the arrays end at that x.
    pub choked: bool,
}

/// Linear data of one user cell.
struct Cell {
    x0: f64,
    len: f64,
    a: (f64, f64),
    tt: (f64, f64),
    dh: (f64, f64),
    cf: f64,
}

impl Cell {
    fn lerp((v0, v1): (f64, f64), t: f64) -> f64 {
        v0 + (v1 - v0) * t
    }

    /// The station at x: a calorically perfect gas whose total enthalpy cp Tt follows the
    /// prescribed total temperature.
    fn station(&self, gas: &Gas, x: f64) -> Station {
        let t = ((x - self.x0) / self.len).clamp(0.0, 1.0);
        let a = Self::lerp(self.a, t);
        let tt = Self::lerp(self.tt, t);
        let cp = gas.cp(tt);
        Station {
            dln_area: (self.a.1 - self.a.0) / self.len / a,
            friction: 4.0 * self.cf / Self::lerp(self.dh, t),
            dln_mass: 0.0,
            injectant_velocity_ratio: 0.0,
            h_total: gas.enthalpy(tt),
            dh_total: cp * (self.tt.1 - self.tt.0) / self.len,
            gas: *gas,
            composition: Composition::AIR,
            dfm: 0.0,
            dfb: 0.0,
        }
    }
}

impl DuctProblem {
    fn validate(&self) -> Result<(), Error> {
        Error::check_range("gamma", self.gamma, 1.01, 1.8)?;
        let (m0, m1) = INFLOW_MACH_RANGE;
        Error::check_range("inflow.mach", self.inflow.mach, m0, m1)?;
        Error::check_range("inflow.p_Pa", self.inflow.p_pa, 1e-6, 1e9)?;
        Error::check_range("inflow.T_K", self.inflow.t_k, T_MIN_K, T_MAX_K)?;
        Error::check_range("cf", self.cf, CF_RANGE.0, CF_RANGE.1)?;
        let n = self.x_m.len();
        if !(2..=MAX_NODES).contains(&n) {
            return Err(Error::invalid(
                "x_m",
                format!("has {n} stations: give 2 to {MAX_NODES}"),
            ));
        }
        let same_length = |name: &str, v: &[f64]| {
            if v.len() == n {
                Ok(())
            } else {
                Err(Error::invalid(
                    name,
                    format!("has {} values, x_m has {n}", v.len()),
                ))
            }
        };
        same_length("area_m2", &self.area_m2)?;
        within("x_m", &self.x_m, X_RANGE_M, "m")?;
        // Written so that NaN fails too.
        if let Some(i) = (1..n).find(|&i| {
            let cell = self.x_m[i] - self.x_m[i - 1];
            cell.is_nan() || cell < MIN_CELL_M
        }) {
            return Err(Error::invalid(
                format!("x_m[{i}]"),
                format!(
                    "stations must increase by at least {MIN_CELL_M:e} m; x_m[{}] = {}, x_m[{i}] = {}",
                    i - 1,
                    shown(self.x_m[i - 1]),
                    shown(self.x_m[i])
                ),
            ));
        }
        within("area_m2", &self.area_m2, AREA_RANGE_M2, "m^2")?;
        if let Some(tt) = &self.tt_k {
            same_length("Tt_K", tt)?;
            within("Tt_K", tt, TT_RANGE_K, "K")?;
            let inflow_tt = self.inflow.t_k * gas::psi(self.gamma, self.inflow.mach);
            if (tt[0] / inflow_tt - 1.0).abs() > 1e-3 {
                return Err(Error::invalid(
                    "Tt_K",
                    format!(
                        "its first value {} K must be the inflow's total temperature \
                         T (1 + (g-1)/2 M^2) = {inflow_tt:.3} K",
                        tt[0]
                    ),
                ));
            }
        }
        if let Some(dh) = &self.hydraulic_diameter_m {
            same_length("hydraulic_diameter_m", dh)?;
            within("hydraulic_diameter_m", dh, HYDRAULIC_DIAMETER_RANGE_M, "m")?;
        }
        Ok(())
    }

    /// The field that drives the flow across cell `i` (from station i to i + 1), named by an
    /// error the march meets there: the heat exchange if Tt changes, else the area change, else
    /// the friction, else the cell itself.
    fn driving_field(&self, i: usize) -> String {
        let changes = |v: &[f64]| v[i + 1] != v[i];
        match &self.tt_k {
            Some(tt) if changes(tt) => format!("Tt_K[{}]", i + 1),
            _ if changes(&self.area_m2) => format!("area_m2[{}]", i + 1),
            _ if self.cf > 0.0 => "cf".into(),
            _ => format!("x_m[{}]", i + 1),
        }
    }

    fn cell(&self, i: usize) -> Cell {
        let pair = |v: &[f64]| (v[i], v[i + 1]);
        let inflow_tt = self.inflow.t_k * gas::psi(self.gamma, self.inflow.mach);
        Cell {
            x0: self.x_m[i],
            len: self.x_m[i + 1] - self.x_m[i],
            a: pair(&self.area_m2),
            tt: self.tt_k.as_deref().map_or((inflow_tt, inflow_tt), pair),
            dh: self
                .hydraulic_diameter_m
                .as_deref()
                .map_or((2.0 * self.area_m2[i], 2.0 * self.area_m2[i + 1]), pair),
            cf: self.cf,
        }
    }
}

/// Every value of `v` finite and within `[min, max]`; the error names the first that is not.
fn within(name: &str, v: &[f64], (min, max): (f64, f64), unit: &str) -> Result<(), Error> {
    match v
        .iter()
        .position(|x| !(x.is_finite() && *x >= min && *x <= max))
    {
        None => Ok(()),
        Some(i) => Err(Error::invalid(
            format!("{name}[{i}]"),
            format!(
                "{} is outside [{}, {}] {unit}",
                shown(v[i]),
                shown(min),
                shown(max)
            ),
        )),
    }
}

/// Gas constant of the duct's gas, J/(kg K): the ratios it reports do not depend on it.
const R_DUCT: f64 = 287.0;

/// Solves the duct; the output is on the user's grid.
pub fn solve_duct(problem: &DuctProblem) -> Result<DuctSolution, Error> {
    problem.validate()?;
    let g = problem.gamma;
    let thermo = Thermo::calorically_perfect(g, R_DUCT);
    let gas = thermo.air();
    let inflow = &problem.inflow;
    let m0 = inflow.mach;
    let side = Side::of(m0 * m0);
    let mut out = DuctSolution {
        x_m: Vec::new(),
        mach: Vec::new(),
        p_pa: Vec::new(),
        t_k: Vec::new(),
        pt_pa: Vec::new(),
        choked: false,
    };
    // Mass flow per unit of sqrt(R): p A M sqrt(g / T).
    let mass = inflow.p_pa * problem.area_m2[0] * m0 * (g / inflow.t_k).sqrt();
    let mut w = march_variable(m0 * m0);
    let mut hint = inflow.t_k;
    let first = problem.cell(0);
    record(&mut out, g, mass, first.x0, w, side, first.a.0, first.tt.0);
    for i in 0..problem.x_m.len() - 1 {
        let cell = problem.cell(i);
        let at = |x: f64| cell.station(&gas, x);
        let h = cell.len / SUBSTEPS as f64;
        for k in 0..SUBSTEPS {
            let x = cell.x0 + k as f64 * h;
            match rk4_step(&thermo, |s| at(stage_x(x, h, s)), w, h, side, &mut hint) {
                Some(next) => {
                    w = next;
                    let t = (k + 1) as f64 / SUBSTEPS as f64;
                    check_temperature(g, x + h, side.mach_squared(w), Cell::lerp(cell.tt, t))
                        .map_err(|e| e.at_field(&problem.driving_field(i)))?;
                }
                None => {
                    let (fraction, wc) = sonic_point(&thermo, at, x, w, h, side, hint)?;
                    let xc = x + fraction * h;
                    let mach = side.mach_squared(wc).sqrt();
                    // The march also stops when a temperature fails to converge; a stop that is
                    // not at M = 1 is that failure, not choking.
                    if mach.is_nan() || (mach - 1.0).abs() > SONIC_TOLERANCE {
                        return Err(Error::invalid(
                            format!("x_m[{}]", i + 1),
                            format!(
                                "the duct march stopped at x = {} m with M = {mach:.4} instead \
                                 of reaching M = 1: the friction, heat or area change there is \
                                 too steep for the grid (give x_m more stations there)",
                                shown(xc)
                            ),
                        ));
                    }
                    let t = (xc - cell.x0) / cell.len;
                    check_temperature(g, xc, side.mach_squared(wc), Cell::lerp(cell.tt, t))
                        .map_err(|e| e.at_field(&problem.driving_field(i)))?;
                    record(
                        &mut out,
                        g,
                        mass,
                        xc,
                        wc,
                        side,
                        Cell::lerp(cell.a, t),
                        Cell::lerp(cell.tt, t),
                    );
                    out.choked = true;
                    return out.checked(problem.x_m.len());
                }
            }
        }
        record(
            &mut out,
            g,
            mass,
            // The user's station itself: x0 + (x1 - x0) need not round back to x1.
            problem.x_m[i + 1],
            w,
            side,
            cell.a.1,
            cell.tt.1,
        );
    }
    out.checked(problem.x_m.len())
}

/// How far from 1 the Mach number at a sonic stop may be (the sonic point is bisected to 2^-40
/// of a step; near M = 1, M^2 - 1 grows as the square root of the distance).
const SONIC_TOLERANCE: f64 = 0.1;

/// The march's temperature solve keeps every iterate within [T_MIN_K, T_MAX_K]: a flow whose
/// static temperature T = Tt / psi(M) leaves that range is refused, rather than marched on with
/// the temperature held at the bound.
fn check_temperature(g: f64, x: f64, u: f64, tt: f64) -> Result<(), Error> {
    let t = tt / gas::psi(g, u.sqrt());
    // A hair of tolerance: the bound itself is reached by clamped iterates.
    if (T_MIN_K * (1.0 - 1e-9)..=T_MAX_K * (1.0 + 1e-9)).contains(&t) {
        return Ok(());
    }
    Err(Error::OutOfRange {
        what: format!(
            "the duct flow's static temperature (K) at x = {} m (M = {:.4})",
            shown(x),
            u.sqrt()
        ),
        value: t,
        min: T_MIN_K,
        max: T_MAX_K,
    })
}

impl DuctSolution {
    /// The solution if every number in it is finite, M >= 0 and p, T, pt > 0, else an error.
    fn checked(self, n_user: usize) -> Result<DuctSolution, Error> {
        // (column, lower bound, whether the bound itself is allowed)
        let columns = [
            ("x_m", &self.x_m, f64::NEG_INFINITY, true),
            ("mach", &self.mach, 0.0, true),
            ("p_Pa", &self.p_pa, 0.0, false),
            ("T_K", &self.t_k, 0.0, false),
            ("pt_Pa", &self.pt_pa, 0.0, false),
        ];
        for (name, column, min, inclusive) in columns {
            let ok = |v: f64| v.is_finite() && (v > min || inclusive && v == min);
            if let Some(i) = column.iter().position(|&v| !ok(v)) {
                // The solution's stations are the user's, but for a last sonic point.
                let station = i.min(n_user - 1);
                return Err(Error::invalid(
                    format!("x_m[{station}]"),
                    format!(
                        "the duct march gives {name} = {} at x = {} m: the input is too extreme \
                         for the march there",
                        column[i],
                        shown(self.x_m[i])
                    ),
                ));
            }
        }
        Ok(self)
    }
}

/// Appends the state at x: M from w, T from Tt, p from mass (p A M sqrt(g / T) constant).
#[allow(clippy::too_many_arguments)]
fn record(
    out: &mut DuctSolution,
    g: f64,
    mass: f64,
    x: f64,
    w: f64,
    side: Side,
    area: f64,
    tt: f64,
) {
    let m = side.mach_squared(w).sqrt();
    let t = tt / gas::psi(g, m);
    let p = mass / (area * m * (g / t).sqrt());
    out.x_m.push(x);
    out.mach.push(m);
    out.p_pa.push(p);
    out.t_k.push(t);
    out.pt_pa.push(p / gas::p_over_pt(g, m));
}

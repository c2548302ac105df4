//! What one evaluation of the one-dimensional engine answers: the state at the isolator
//! entrance it starts from, the duct's flow, the stations, the nozzle exit, the report and the
//! axial profile a plot draws.

use super::isolator::ShockTrain;
use super::{InletState, Mode, Propulsion};
use serde::Serialize;
/// The state at the isolator entrance: what the component-level entry point takes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IsolatorEntrance {
    pub mach: f64,
    pub p_pa: f64,
    pub tt_k: f64,
}

/// Axial distributions through isolator, combustor and nozzle (x from station 2). Where the
/// core is separated (behind the shock train, and in the combustor until it reattaches) the
/// Mach number and temperature are the core's and `core_area_fraction` is below 1.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Profile {
    pub x_m: Vec<f64>,
    #[serde(rename = "p_Pa")]
    pub p_pa: Vec<f64>,
    pub mach: Vec<f64>,
    #[serde(rename = "T_K")]
    pub t_k: Vec<f64>,
    #[serde(rename = "Tt_K")]
    pub tt_k: Vec<f64>,
    pub core_area_fraction: Vec<f64>,
}

impl Profile {
    pub(super) fn push(&mut self, x: f64, p: f64, mach: f64, t: f64, tt: f64, fraction: f64) {
        self.x_m.push(x);
        self.p_pa.push(p);
        self.mach.push(mach);
        self.t_k.push(t);
        self.tt_k.push(tt);
        self.core_area_fraction.push(fraction);
    }
}

/// Axial stations a plot marks, m from the isolator entrance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stations {
    pub isolator_start_m: f64,
    pub isolator_end_m: f64,
    pub injectors_m: [f64; 2],
    pub combustor_end_m: f64,
    pub nozzle_exit_m: f64,
    /// The first thermal throat (when the flow passes one).
    pub thermal_throat_m: Option<f64>,
    /// Every thermal throat, upstream to downstream.
    pub thermal_throats_m: Vec<f64>,
    /// Where the separated core fills the duct again.
    pub reattachment_m: Option<f64>,
    /// Normal shocks standing in the combustor.
    pub combustor_shocks_m: Vec<f64>,
}

/// Combustor entrance and exit, the two states the rest of the engine sees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CombustorSummary {
    /// Mach number of the core leaving the isolator, and the back pressure.
    pub m3: f64,
    pub p3_pa: f64,
    /// A3c/A3: the part of the isolator exit the core fills.
    pub core_area_fraction3: f64,
    pub m4: f64,
    pub p4_pa: f64,
    /// Combustor-exit total temperature, from the total enthalpy (h(Tt4) = H4).
    pub tt4_k: f64,
    /// Ratio of specific heats at the combustor exit's static temperature.
    pub gamma4: f64,
    pub peak_pressure_pa: f64,
    /// Fuel / air mass ratio that mixed by the combustor exit.
    pub fuel_air_ratio: f64,
}

/// Nozzle exit (station 10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExitState {
    pub mach: f64,
    pub p_pa: f64,
    pub t_k: f64,
    pub velocity_m_s: f64,
    pub area_m2_per_m: f64,
}

/// The internal flow from station 2 on: everything the duct alone determines.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DuctFlow {
    pub mode: Mode,
    /// The mode of the started solution (scram or ram), unstarted or not.
    pub started_mode: Mode,
    /// Margin (0 when unstarted; the started solution's is `shock_train.margin`).
    pub margin: f64,
    pub mdot_air_kg_s_per_m: f64,
    pub shock_train: ShockTrain,
    pub combustor: CombustorSummary,
    pub exit: ExitState,
    /// Mass flow through the nozzle exit, kg/(s m).
    pub exit_mdot_kg_s_per_m: f64,
    pub stations: Stations,
}

/// One evaluation for a flight condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScramjetReport {
    pub propulsion: Propulsion,
    /// The started solution's (equal to `propulsion` while started).
    pub started: Propulsion,
    pub inlet: InletState,
    /// Free-stream tube of the captured air, A0 = mdot / (rho0 V0), m^2 per m of span.
    pub capture_area_m2_per_m: f64,
    /// A0 / A2: the inlet's contraction, a sanity figure.
    pub capture_area_ratio: f64,
    pub duct: DuctFlow,
}

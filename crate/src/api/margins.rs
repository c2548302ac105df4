//! The controller: a general LQR problem (`aeroprop lqr`), and the scenario's design with the
//! margins and frequency responses of the loops it flies (`aeroprop margins`, the page's
//! margins and Bode plot).

use super::shapes::{matrix, rows, ComplexNumber};
use crate::control::margins::{FrequencyResponse, LoopMargins};
use crate::control::{riccati, DesignModel};
use crate::error::Error;
use serde::{Deserialize, Serialize};

/// `aeroprop lqr` input: a general continuous-time LQR problem, matrices as rows.
///
/// Limits (checked by [`riccati::solve_care`], errors name the matrix): A is n x n, B n x m, Q
/// n x n, R m x m with 1 <= n, m <= [`riccati::MAX_DIMENSION`] (50); every entry finite with
/// magnitude at most [`riccati::MAX_ENTRY`] (1e12), and R's diagonal at least
/// [`riccati::MIN_R_DIAGONAL`] (1e-12).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct LqrProblem {
    pub A: Vec<Vec<f64>>,
    pub B: Vec<Vec<f64>>,
    pub Q: Vec<Vec<f64>>,
    pub R: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct LqrReport {
    pub K: Vec<Vec<f64>>,
    pub P: Vec<Vec<f64>>,
    pub closed_loop_eigenvalues: Vec<ComplexNumber>,
    pub residual: f64,
}

pub fn lqr_report(problem: &LqrProblem) -> Result<LqrReport, Error> {
    let a = matrix("A", &problem.A)?;
    let b = matrix("B", &problem.B)?;
    let q = matrix("Q", &problem.Q)?;
    let r = matrix("R", &problem.R)?;
    let solution = riccati::solve_care(&a, &b, &q, &r)?;
    Ok(LqrReport {
        K: rows(&solution.k),
        P: rows(&solution.p),
        closed_loop_eigenvalues: solution
            .closed_loop_eigenvalues
            .into_iter()
            .map(Into::into)
            .collect(),
        residual: solution.relative_residual,
    })
}

/// `aeroprop margins` and the page's `margins`: the controller's design and the linearised
/// closed loop of each model flown (docs/model.md section 7), with its classical margins at
/// the elevator. A flown loop that is unstable is a result (its eigenvalue with positive real
/// part first in `eigenvalues`), not an error.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginsReport {
    pub design_model: DesignModel,
    /// K on [V, alpha, h, theta, q, w] (SI, rad).
    pub gain: [f64; 6],
    /// The design model's closed loop, all six states.
    pub design_poles: Vec<ComplexNumber>,
    pub closed_loop: FlownLoops,
    /// With `controller.schedule`: each design point's trim, gains, design poles and flown
    /// loops, in ascending Mach (absent without a schedule).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub schedule: Option<Vec<DesignPointReport>>,
}

/// One design point of a gain schedule: where it was trimmed, the gains designed there, and
/// the loops flown about that trim with those gains (as [`MarginsReport`] at the initial trim).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignPointReport {
    pub mach: f64,
    pub altitude_m: f64,
    pub q_pa: f64,
    pub alpha_deg: f64,
    pub delta_e_deg: f64,
    pub phi1: f64,
    /// K on [V, alpha, h, theta, q, w] (SI, rad).
    pub gain: [f64; 6],
    pub design_poles: Vec<ComplexNumber>,
    pub closed_loop: FlownLoops,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlownLoops {
    pub coupled: FlownLoopReport,
    pub uncoupled: FlownLoopReport,
}

/// One flown loop: closed-loop eigenvalues (decreasing real part) and the margins of the loop
/// broken at the elevator, null where one does not exist (control::margins has the
/// conventions: python-control's).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlownLoopReport {
    pub eigenvalues: Vec<ComplexNumber>,
    pub gain_margin_db: Option<f64>,
    pub phase_margin_deg: Option<f64>,
    pub gain_crossover_rad_s: Option<f64>,
    pub phase_crossover_rad_s: Option<f64>,
    pub delay_margin_s: Option<f64>,
}

impl From<&LoopMargins> for FlownLoopReport {
    fn from(m: &LoopMargins) -> Self {
        FlownLoopReport {
            eigenvalues: m.eigenvalues.iter().map(|&z| z.into()).collect(),
            gain_margin_db: m.gain_margin_db,
            phase_margin_deg: m.phase_margin_deg,
            gain_crossover_rad_s: m.gain_crossover_rad_s,
            phase_crossover_rad_s: m.phase_crossover_rad_s,
            delay_margin_s: m.delay_margin_s,
        }
    }
}

/// The margins of a simulation's loops.
pub fn margins_of(simulation: &crate::sim::Simulation) -> Result<MarginsReport, Error> {
    Ok(margins_from(simulation, &simulation.loop_analysis()?))
}

/// The margins report of a loop analysis already made.
pub fn margins_from(
    simulation: &crate::sim::Simulation,
    analysis: &crate::sim::loops::LoopAnalysis,
) -> MarginsReport {
    MarginsReport {
        design_model: simulation.scenario.controller.design_model,
        gain: simulation.design.controller.gain,
        design_poles: poles(analysis),
        closed_loop: flown_loops(analysis),
        schedule: simulation.schedule.as_ref().map(|schedule| {
            schedule
                .points
                .iter()
                .zip(&analysis.schedule)
                .map(|(p, a)| DesignPointReport {
                    mach: p.mach,
                    altitude_m: p.trim.state.altitude_m,
                    q_pa: p.q_pa,
                    alpha_deg: p.trim.state.alpha_rad.to_degrees(),
                    delta_e_deg: p.trim.delta_e_rad.to_degrees(),
                    phi1: p.trim.fuel.phi1,
                    gain: p.design.controller.gain,
                    design_poles: poles(a),
                    closed_loop: flown_loops(a),
                })
                .collect()
        }),
    }
}

fn poles(analysis: &crate::sim::loops::LoopAnalysis) -> Vec<ComplexNumber> {
    analysis.design_poles.iter().map(|&z| z.into()).collect()
}

fn flown_loops(analysis: &crate::sim::loops::LoopAnalysis) -> FlownLoops {
    FlownLoops {
        coupled: (&analysis.coupled.margins).into(),
        uncoupled: (&analysis.uncoupled.margins).into(),
    }
}

/// [`margins_of`] the scenario's simulation (parsed, validated, trimmed, designed; not run).
pub fn margins_report(scenario_json: &str) -> Result<MarginsReport, Error> {
    let scenario = crate::sim::Scenario::from_json(scenario_json)?;
    margins_of(&crate::sim::Simulation::new(&scenario)?)
}

/// The broken loops' frequency responses, for a Bode plot: `{coupled, uncoupled}`, each
/// `{omega_rad_s, magnitude_db, phase_deg}` (sim::loops::RESPONSE_RANGE_RAD_S).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopResponses {
    pub coupled: FrequencyResponse,
    pub uncoupled: FrequencyResponse,
}

pub fn loop_responses_of(simulation: &crate::sim::Simulation) -> Result<LoopResponses, Error> {
    loop_responses_from(&simulation.loop_analysis()?)
}

pub fn loop_responses_from(
    analysis: &crate::sim::loops::LoopAnalysis,
) -> Result<LoopResponses, Error> {
    let (coupled, uncoupled) = analysis.responses()?;
    Ok(LoopResponses { coupled, uncoupled })
}

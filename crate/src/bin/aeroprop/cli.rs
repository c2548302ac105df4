//! The commands and their flags (clap derive): each builds a request of `aeroprop::api` and
//! serialises the answer. The flag names and forms are an interface scripts rely on: extend,
//! never rename.

use crate::{ensemble_cmd, json, parse_input, read_stdin, sim_cmd};
use aeroprop::api::args::{choice, finite, json_object};
use aeroprop::api::{
    self, Atmosphere, AtmosphereParams, Axis, CorridorQuery, EngineDuctQuery, EngineKind,
    EngineQuery, Error, LinearizeQuery, LqrProblem, MapQuery, MapXAxis, Model, OperatingPointQuery,
    ScramjetParams,
};
use clap::{Args, Parser, Subcommand};

/// The coupled airframe / dual-mode scramjet simulator's command line: the same core, requests
/// and answers as the page. Output is JSON (or CSV where asked) on stdout.
#[derive(Debug, Parser)]
#[command(name = "aeroprop", version, arg_required_else_help = true)]
pub struct Cli {
    /// How a failure is written on stderr: a sentence, or the object the page receives,
    /// {"error", "kind", "field"?, "reason"} (kind: invalid-input, infeasible,
    /// did-not-converge, internal).
    #[arg(long, global = true, value_enum, default_value_t = ErrorFormat::Text)]
    pub error_format: ErrorFormat,
    #[command(subcommand)]
    pub command: Command,
}

/// The form of the error on stderr.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ErrorFormat {
    Text,
    Json,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Trims the vehicle in level flight: a full trim solves for phi1, a fixed-fuel trim (with
    /// --phi1) for the acceleration.
    Trim(OperatingPointQuery),
    /// The linearisation about the trimmed point: A, B (inputs de, phi1), the open-loop
    /// eigenvalues and the thrust derivatives the model sees.
    Linearize(LinearizeQuery),
    /// A general continuous-time LQR problem, {"A", "B", "Q", "R"} (matrices as rows) on
    /// stdin: the stabilising Riccati solution P, the gain K and the closed loop.
    Lqr,
    /// Lists the paper's cases.
    Presets,
    /// Prints a preset's scenario JSON.
    Preset {
        /// One of `aeroprop presets`.
        name: String,
    },
    /// Runs a scenario (a file, or - for stdin): trim, controller design, every model.
    Run(RunArgs),
    /// The scenario's controller (a file, or - for stdin) and the linearised closed loop of
    /// each model flown: eigenvalues and the margins of the loop broken at the elevator.
    Margins {
        /// The scenario file, or - for stdin.
        scenario: String,
    },
    /// One evaluation of the scramjet at a flight condition: performance, inlet, isolator,
    /// combustor, nozzle and the axial profile.
    Engine(EngineArgs),
    /// The engine's duct from a given isolator-entrance state (station 2).
    EngineDuct(EngineDuctArgs),
    /// The quasi-one-dimensional solver on a duct given on stdin: {"gamma", "inflow": {"mach",
    /// "p_Pa", "T_K"}, "x_m", "area_m2", "Tt_K"?, "cf"?, "hydraulic_diameter_m"?}.
    Duct,
    /// The engine's operability map over (alpha, phi1) at one flight condition, with the
    /// unstart boundary.
    Map(MapArgs),
    /// The flight corridor over flight Mach and dynamic pressure (or altitude): per cell the
    /// trim of a flight law (level by default), why it does not trim where it does not, the
    /// margin, Tt4 and the largest acceleration with the margin kept; the boundaries bisected.
    Corridor(CorridorArgs),
    /// Prints the scenario format's JSON Schema (ranges, units, defaults, choices).
    Schema,
    /// Runs an ensemble (a file, or - for stdin): a sweep of one or two scenario fields or a
    /// Monte Carlo of dispersed fields; each run's outcomes per model and their aggregates.
    Ensemble(EnsembleArgs),
    /// Combines the JSON reports of an ensemble's shards (`ensemble --shard K/N`) into the
    /// report one process gives.
    EnsembleMerge(EnsembleMergeArgs),
}

/// An ensemble run.
#[derive(Debug, Args)]
pub struct EnsembleArgs {
    /// The ensemble spec, or - for stdin.
    spec: String,
    /// json (runs and aggregates) or csv (one row per run and model).
    #[arg(long, default_value = "json", value_parser = ["json", "csv"])]
    format: String,
    /// Threads, 1 to 256 (default: one per core); no more are started than there are runs.
    #[arg(long, value_parser = clap::value_parser!(usize))]
    jobs: Option<usize>,
    /// Only the runs whose index is K modulo N.
    #[arg(long)]
    shard: Option<String>,
}

/// Shard reports to merge.
#[derive(Debug, Args)]
pub struct EnsembleMergeArgs {
    /// The shards' JSON reports.
    #[arg(required = true)]
    reports: Vec<String>,
    /// json or csv.
    #[arg(long, default_value = "json", value_parser = ["json", "csv"])]
    format: String,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The scenario file, or - for stdin.
    scenario: String,
    /// json (trim, controller and runs) or csv (one row per sample, the models stacked).
    #[arg(long, default_value = "json", value_parser = ["json", "csv"])]
    format: String,
    /// Only this model: coupled or uncoupled.
    #[arg(long, value_parser = choice::<Model>)]
    model: Option<Model>,
    /// Instead of the runs: the engine's report and axial profile at the sample nearest this
    /// time, s, for each model.
    #[arg(long, value_parser = finite, allow_negative_numbers = true)]
    profile_at: Option<f64>,
}

/// One engine evaluation.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct EngineArgs {
    /// Flight Mach number (the inlet table covers 4 to 7).
    #[arg(long, value_parser = finite)]
    mach: f64,
    /// Altitude, m.
    #[arg(long, value_parser = finite)]
    altitude_m: f64,
    /// Angle of attack the intake sees, deg.
    #[arg(long, value_parser = finite)]
    alpha_deg: f64,
    /// Stage-1 equivalence ratio.
    #[arg(long, value_parser = finite)]
    phi1: f64,
    /// Stage-2 equivalence ratio.
    #[arg(long, value_parser = finite, default_value_t = 0.0)]
    phi2: f64,
    /// us76 or exponential.
    #[arg(long, value_parser = choice::<Atmosphere>, default_value = "us76")]
    atmosphere: Atmosphere,
    /// Departures from the atmosphere as JSON, a scenario's atmosphere_params
    /// ({"density_scale", "temperature_offset_k"}).
    #[arg(long, value_parser = json_object::<AtmosphereParams>, default_value = "{}")]
    atmosphere_params: AtmosphereParams,
    #[command(flatten)]
    history: EngineHistory,
    /// Add "sensitivities": d margin and d thrust per unit of mach, alpha_deg, altitude_m,
    /// phi1, phi2 and every engine parameter (one-sided where a central difference would
    /// cross the unstart boundary).
    #[arg(long)]
    sensitivities: bool,
}

/// What the engine carries over: its unstart latch and its parameters.
#[derive(Debug, Args)]
pub struct EngineHistory {
    /// Whether the engine was unstarted just before (restart needs the margin's hysteresis):
    /// true or false.
    #[arg(long, default_value = "false", action = clap::ArgAction::Set,
          value_parser = clap::builder::BoolishValueParser::new())]
    was_unstarted: bool,
    /// Engine parameters as JSON, over the defaults (the scenario's `engine_params`).
    #[arg(long, value_parser = engine_params, default_value = "{}")]
    engine_params: ScramjetParams,
}

/// The duct from a given isolator-entrance state.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct EngineDuctArgs {
    /// Isolator-entrance Mach number.
    #[arg(long, value_parser = finite)]
    m2: f64,
    /// Isolator-entrance static pressure, Pa.
    #[arg(long = "p2-pa", value_parser = finite)]
    p2_pa: f64,
    /// Isolator-entrance total temperature, K.
    #[arg(long = "tt2-k", value_parser = finite)]
    tt2_k: f64,
    /// Stage-1 equivalence ratio.
    #[arg(long, value_parser = finite)]
    phi1: f64,
    /// Stage-2 equivalence ratio.
    #[arg(long, value_parser = finite, default_value_t = 0.0)]
    phi2: f64,
    #[command(flatten)]
    history: EngineHistory,
}

/// An operability map.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct MapArgs {
    /// Flight Mach number, 4 to 7.
    #[arg(long, value_parser = finite)]
    mach: f64,
    /// Altitude, m.
    #[arg(long, value_parser = finite)]
    altitude_m: f64,
    /// Stage-2 equivalence ratio, 0 to 2 (default 0); the alpha map only (the phi2 map's is
    /// --phi2-axis).
    #[arg(long, value_parser = finite)]
    phi2: Option<f64>,
    /// The alpha axis START:END:COUNT, deg (default -2:8:21); the alpha map only. Read and checked by the core,
    /// so that a bad axis is refused as a query is (exit 1), not as a usage error.
    #[arg(long, allow_hyphen_values = true)]
    alpha_deg: Option<String>,
    /// The phi1 axis START:END:COUNT (default 0:1:41).
    #[arg(long, allow_hyphen_values = true)]
    phi1: Option<String>,
    /// us76 or exponential.
    #[arg(long, value_parser = choice::<Atmosphere>, default_value = "us76")]
    atmosphere: Atmosphere,
    /// Departures from the atmosphere as JSON, a scenario's atmosphere_params
    /// ({"density_scale", "temperature_offset_k"}).
    #[arg(long, value_parser = json_object::<AtmosphereParams>, default_value = "{}")]
    atmosphere_params: AtmosphereParams,
    /// Engine parameters as JSON, over the defaults.
    #[arg(long, value_parser = engine_params, default_value = "{}")]
    engine_params: ScramjetParams,
    /// The x axis: alpha_deg (default) or phi2 (margin over phi2 x phi1 at --alpha-at-deg).
    #[arg(long, value_parser = choice::<MapXAxis>, default_value = "alpha_deg")]
    x_axis: MapXAxis,
    /// With --x-axis phi2: the intake's alpha, deg (default 0).
    #[arg(long, value_parser = finite)]
    alpha_at_deg: Option<f64>,
    /// With --x-axis phi2: the phi2 axis START:END:COUNT (default 0:1:21).
    #[arg(long, allow_hyphen_values = true)]
    phi2_axis: Option<String>,
}

/// A flight corridor.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct CorridorArgs {
    /// The Mach axis START:END:COUNT within 4..7 (default 4:7:13).
    #[arg(long, allow_hyphen_values = true)]
    mach: Option<String>,
    /// The dynamic-pressure axis START:END:COUNT, Pa (default 30000:110000:9).
    #[arg(long, allow_hyphen_values = true)]
    q_pa: Option<String>,
    /// The altitude axis START:END:COUNT, m (instead of --q-pa).
    #[arg(long, allow_hyphen_values = true)]
    altitude_m: Option<String>,
    /// A fixed-fuel law: each cell trimmed at this stage-1 equivalence ratio.
    #[arg(long, value_parser = finite)]
    phi1: Option<f64>,
    /// An accelerating law: each cell trimmed for this acceleration, m/s^2 (phi1 solved).
    #[arg(long, value_parser = finite)]
    accel_m_s2: Option<f64>,
    /// Stage-2 equivalence ratio (default 0).
    #[arg(long, value_parser = finite, default_value_t = 0.0)]
    phi2: f64,
    /// The margin the largest acceleration keeps, 0 to 0.9 (default 0.15).
    #[arg(long, value_parser = finite)]
    margin_min: Option<f64>,
    /// The richest phi1 the largest acceleration may burn (default 1).
    #[arg(long, value_parser = finite)]
    phi1_max: Option<f64>,
    /// one-d or parker-fit.
    #[arg(long, value_parser = choice::<EngineKind>, default_value = "one-d")]
    engine: EngineKind,
    /// Engine parameters as JSON, over the defaults.
    #[arg(long, value_parser = engine_params, default_value = "{}")]
    engine_params: ScramjetParams,
    /// us76 or exponential.
    #[arg(long, value_parser = choice::<Atmosphere>, default_value = "us76")]
    atmosphere: Atmosphere,
    /// Departures from the atmosphere as JSON, a scenario's atmosphere_params.
    #[arg(long, value_parser = json_object::<AtmosphereParams>, default_value = "{}")]
    atmosphere_params: AtmosphereParams,
    /// json (axes, cells and boundaries) or csv (one row per cell).
    #[arg(long, default_value = "json", value_parser = ["json", "csv"])]
    format: String,
    /// Threads, 1 to 256 (default: one per core); the answer does not depend on it.
    #[arg(long, value_parser = clap::value_parser!(usize))]
    jobs: Option<usize>,
}

impl CorridorArgs {
    fn run(self) -> Result<String, Error> {
        let query = CorridorQuery {
            mach: axis("--mach", self.mach.as_deref())?,
            q_pa: axis("--q-pa", self.q_pa.as_deref())?,
            altitude_m: axis("--altitude-m", self.altitude_m.as_deref())?,
            phi1: self.phi1,
            accel_m_s2: self.accel_m_s2,
            phi2: self.phi2,
            margin_min: self.margin_min,
            phi1_max: self.phi1_max,
            engine: self.engine,
            engine_params: self.engine_params,
            atmosphere: self.atmosphere,
            atmosphere_params: self.atmosphere_params,
        };
        let report = api::corridor(&query, self.jobs).map_err(as_flag)?;
        match self.format.as_str() {
            "csv" => Ok(api::corridor_csv(&report)),
            _ => json(&report),
        }
    }
}

/// A refusal of one of the corridor's own fields named by its flag, as typed (`q_pa` ->
/// `--q-pa`); the fields of --engine-params and --atmosphere-params keep their JSON names.
fn as_flag(e: Error) -> Error {
    const FLAGS: [&str; 9] = [
        "mach",
        "q_pa",
        "altitude_m",
        "phi1",
        "accel_m_s2",
        "phi2",
        "margin_min",
        "phi1_max",
        "jobs",
    ];
    match e {
        Error::InvalidInput { field, reason } if FLAGS.contains(&field.as_str()) => {
            Error::invalid(format!("--{}", field.replace('_', "-")), reason)
        }
        other => other,
    }
}

impl Command {
    /// The command's name as typed, for error messages.
    pub fn name(&self) -> &'static str {
        match self {
            Command::Trim(_) => "trim",
            Command::Linearize(_) => "linearize",
            Command::Lqr => "lqr",
            Command::Presets => "presets",
            Command::Preset { .. } => "preset",
            Command::Run(_) => "run",
            Command::Margins { .. } => "margins",
            Command::Engine(_) => "engine",
            Command::EngineDuct(_) => "engine-duct",
            Command::Duct => "duct",
            Command::Map(_) => "map",
            Command::Corridor(_) => "corridor",
            Command::Schema => "schema",
            Command::Ensemble(_) => "ensemble",
            Command::EnsembleMerge(_) => "ensemble-merge",
        }
    }

    /// Runs the command; the text it prints.
    pub fn run(self) -> Result<String, Error> {
        match self {
            Command::Trim(point) => json(&api::trim_report(&point)?),
            Command::Linearize(query) => json(&api::linearization_report(&query)?),
            Command::Lqr => {
                let problem: LqrProblem = parse_input("lqr input", &read_stdin()?)?;
                json(&api::lqr_report(&problem)?)
            }
            Command::Presets => sim_cmd::list_presets(),
            Command::Preset { name } => sim_cmd::preset(&name),
            Command::Margins { scenario } => {
                json(&api::margins_report(&sim_cmd::read_scenario(&scenario)?)?)
            }
            Command::Run(args) => {
                sim_cmd::run(&args.scenario, &args.format, args.model, args.profile_at)
            }
            Command::Engine(a) => json(&api::engine_report(&EngineQuery {
                mach: a.mach,
                altitude_m: a.altitude_m,
                alpha_deg: a.alpha_deg,
                phi1: a.phi1,
                phi2: a.phi2,
                atmosphere: a.atmosphere,
                atmosphere_params: a.atmosphere_params,
                was_unstarted: a.history.was_unstarted,
                engine_params: a.history.engine_params,
                sensitivities: a.sensitivities,
            })?),
            Command::EngineDuct(a) => json(&api::engine_duct_report(&EngineDuctQuery {
                m2: a.m2,
                p2_pa: a.p2_pa,
                tt2_k: a.tt2_k,
                phi1: a.phi1,
                phi2: a.phi2,
                was_unstarted: a.history.was_unstarted,
                engine_params: a.history.engine_params,
            })?),
            Command::Duct => json(&api::duct_report(&parse_input(
                "duct input",
                &read_stdin()?,
            )?)?),
            Command::Map(a) => json(&api::map(&MapQuery {
                mach: a.mach,
                altitude_m: a.altitude_m,
                phi2: a.check_plane()?.phi2.unwrap_or(0.0),
                alpha_deg: axis("--alpha-deg", a.alpha_deg.as_deref())?,
                phi1: axis("--phi1", a.phi1.as_deref())?,
                atmosphere: a.atmosphere,
                atmosphere_params: a.atmosphere_params,
                engine_params: a.engine_params,
                x_axis: a.x_axis,
                alpha_at_deg: a.alpha_at_deg.unwrap_or(0.0),
                phi2_axis: axis("--phi2-axis", a.phi2_axis.as_deref())?,
            })?),
            Command::Corridor(a) => a.run(),
            Command::Schema => json(&api::scenario_schema()),
            Command::Ensemble(a) => {
                ensemble_cmd::run(&a.spec, &a.format, a.jobs, a.shard.as_deref())
            }
            Command::EnsembleMerge(a) => ensemble_cmd::merge(&a.reports, &a.format),
        }
    }
}

impl MapArgs {
    /// Refuses a flag of the other plane (it would be ignored): --phi2 and --alpha-deg are the
    /// alpha map's, --alpha-at-deg and --phi2-axis the phi2 map's.
    fn check_plane(&self) -> Result<&MapArgs, Error> {
        let phi2_map = self.x_axis == MapXAxis::Phi2;
        let (stray, plane) = if phi2_map {
            let stray = [
                ("--phi2", self.phi2.is_some()),
                ("--alpha-deg", self.alpha_deg.is_some()),
            ];
            (stray, "the alpha map's (give --x-axis alpha_deg)")
        } else {
            let stray = [
                ("--alpha-at-deg", self.alpha_at_deg.is_some()),
                ("--phi2-axis", self.phi2_axis.is_some()),
            ];
            (stray, "the phi2 map's (give --x-axis phi2)")
        };
        match stray.iter().find(|(_, given)| *given) {
            Some((flag, _)) => Err(Error::invalid(*flag, format!("is {plane}"))),
            None => Ok(self),
        }
    }
}

fn engine_params(text: &str) -> Result<ScramjetParams, String> {
    json_object(text)
}

/// START:END:COUNT as the core reads an axis.
fn axis(flag: &str, text: Option<&str>) -> Result<Option<(f64, f64, usize)>, Error> {
    text.map(|t| Axis::parse(flag, t).map(|a| (a.start, a.end, a.count)))
        .transpose()
}

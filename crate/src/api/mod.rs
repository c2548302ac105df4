//! The operations the command line and the page share, with their JSON shapes: the one door
//! to the core. The browser binding (`wasm`) and the command line (`bin/`) import this module
//! and nothing else of the crate; what they need from below is a function here or a type
//! re-exported here.
//!
//! Field names here are an interface other tools rely on: extend, never rename.
//! Angles are in degrees at this interface, everything else SI.
//!
//! One file a topic: [`point`] (trim and linearisation at an operating point), [`engine`] (the
//! engine alone, its duct, the single-duct solver), [`run`] (a scenario's runs, their report,
//! CSV and engine profiles), [`map`](mod@map) (the operability map and a run's path on it),
//! [`margins`] (the LQR problem, the controller's margins and responses), [`ensemble`],
//! [`corridor`](mod@corridor) (where the vehicle trims over Mach and dynamic pressure),
//! [`errors`], and [`shapes`] (complex numbers and matrices as JSON writes them).

pub mod args;
pub mod corridor;
pub mod engine;
pub mod ensemble;
pub mod errors;
pub mod map;
pub mod margins;
pub mod point;
pub mod run;
pub mod shapes;

/// Enum names as JSON writes them, both ways.
pub use crate::names::{name, parse as parse_name};
pub use corridor::{
    corridor, corridor_csv, corridor_paths, CorridorPath, CorridorQuery, CorridorReport,
    CORRIDOR_COLUMNS,
};
pub use engine::{
    duct_report, engine_duct_report, engine_report, engine_sensitivities, largest_closure_effects,
    ClosureEffect, DuctProblem, DuctSolution, EngineDuctQuery, EngineDuctReport, EngineQuery,
    EngineReport,
};
pub use ensemble::{
    bands, ensemble_aggregates_of, ensemble_csv, merge_ensembles, prepare_ensemble, records_csv,
    run_ensemble, EnsembleReport, EnsembleSpec, PreparedEnsemble, RunRecord, Shard,
    BAND_PERCENTILES, OUTCOME_COLUMNS, TRACE_LEN, TRACE_MODELS, TRACE_POINTS, TRACE_SIGNALS,
};
pub use errors::{parse, Error, ErrorAnswer, ErrorKind};
pub use map::{
    map, map_paths, operability_map, Axis, MapAnswer, MapPath, MapPathsReport, MapQuery, MapXAxis,
    PathPoint,
};
pub use margins::{
    loop_responses_from, loop_responses_of, lqr_report, margins_from, margins_of, margins_report,
    DesignPointReport, FlownLoopReport, FlownLoops, LoopResponses, LqrProblem, LqrReport,
    MarginsReport,
};
pub use point::{
    linearization_report, trim_report, LinearizationReport, LinearizeQuery, OperatingPoint,
    OperatingPointQuery, ThrustDerivatives, TrimReport, TrimSummary,
};
pub use run::{
    check_scenario, closure_effects_at, controller_summary, instant_sample, preset, profile_report,
    run_report, runs_csv, sample_at, scenario_schema, simulate, ControllerSummary, LoopAnalysis,
    Model, ProfileReport, Run, RunReport, Scenario, Simulation, CATEGORY_COLUMNS, COLUMNS,
    PRESET_NAMES, SCENARIO_SCHEMA_JSON,
};
pub use shapes::{matrix, rows, ComplexNumber};

/// The types the queries are made of, for a face to build one.
pub use crate::control::DesignModel;
pub use crate::engine::{EngineKind, ScramjetParams};
pub use crate::physics::atmosphere::{Atmosphere, AtmosphereParams};

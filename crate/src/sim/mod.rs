//! The integrated model in time (paper section 3.2): scenarios, schedules, the coupled loop,
//! result columns and events, and the paper's four cases as presets.

pub mod export;
pub mod loops;
pub mod paths;
pub mod presets;
pub mod protection;
pub mod result;
pub mod run;
pub mod scenario;
pub mod schedule;
pub mod schema;
pub mod shaping;

pub use result::{Columns, Event, EventKind, Run};
pub use run::Simulation;
pub use scenario::{CouplingChoice, Model, Scenario};
pub use schema::{scenario_schema, SCENARIO_SCHEMA_JSON};

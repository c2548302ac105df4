//! aeroprop: the coupled airframe / dual-mode scramjet model of an air-breathing hypersonic
//! vehicle (Lv, Chang, Dong, Ma, Xu 2020), as plain Rust that runs natively and in the browser.
//!
//! Data flows one way: scenario -> trim -> controller -> time loop (vehicle <-> engine) ->
//! result columns. Each module mirrors one part of the physics, which docs/model.md (the vehicle,
//! coupling, trim, controller and time loop) and docs/engine.md (the engine) describe. Units
//! inside are SI and radians; degrees appear only at the edges (CLI, scenario files, page).

pub mod api;
pub mod atmosphere;
pub mod control;
pub mod engine;
pub mod ensemble;
pub mod error;
pub mod gas;
pub(crate) mod math;
pub mod numerics;
pub mod sim;
pub mod thermo;
pub mod units;
pub mod vehicle;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use error::Error;

//! aeroprop: the coupled airframe / dual-mode scramjet model of an air-breathing hypersonic
//! vehicle (Lv, Chang, Dong, Ma, Xu 2020), as plain Rust that runs natively and in the browser.
//!
//! Data flows one way: scenario -> trim -> controller -> time loop (vehicle <-> engine) ->
//! result columns. Each module mirrors one part of the physics, which docs/model.md (the vehicle,
//! coupling, trim, controller and time loop) and docs/engine.md (the engine) describe. Units
//! inside are SI and radians; degrees appear only at the edges (CLI, scenario files, page).
//!
//! The layers, from the ground up: [`error`], [`range`] (declared input ranges) and [`names`] (enum names); [`numerics`] (solvers, linear algebra, math,
//! units); [`physics`] (gas, thermodynamics, atmosphere); the models ([`engine`], [`vehicle`],
//! [`control`]); the coupled run ([`sim`]) and its [`ensemble`]s; [`api`], the one door the
//! browser binding (`wasm`) and the command line go through.

pub mod api;
pub mod control;
pub mod engine;
pub mod ensemble;
pub mod error;
pub mod names;
pub mod numerics;
pub mod physics;
pub mod range;
pub mod sim;
pub mod vehicle;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use error::Error;

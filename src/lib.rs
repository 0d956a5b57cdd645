//! # geardyn
//!
//! Nonlinear vibration of a two-stage spur-gear reducer inside its gearbox housing and base,
//! after Zhang, *Sci. Rep.* 14:5584 (2024), with the model specified in `MODEL.md`.
//!
//! Layers, from the bottom up:
//! - [`design`]: parameter sets read from TOML design files (the built-in ones are embedded);
//! - [`model`]: the lumped model, its reduced dimensionless ODEs and their SI observables;
//! - [`solver`]: RK4 and adaptive Dormand-Prince 5(4) with contact events;
//! - [`dynamics`]: a checked simulation loop that streams outputs;
//! - [`analysis`]: linear modes, amplitude measures, the analytic box response;
//! - [`geometry`]: parry3d meshes of gears, box and base, and their mass properties;
//! - [`record`]: Rerun recordings of all of it.
//!
//! The physics layers (`model`, `solver`, `dynamics`, `analysis`) know nothing of Rerun, parry or files.
#![warn(missing_docs)]

pub mod analysis;
pub mod csv;
pub mod demo;
pub mod design;
pub mod dynamics;
pub mod geometry;
mod math;
pub mod model;
pub mod output;
pub mod record;
pub mod reference;
pub mod solver;
pub mod study;

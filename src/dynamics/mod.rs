//! Running the model: a checked simulation set-up, the integration loop and its outputs.
//!
//! A [`Simulation`] validates its options against the model (the step must resolve the fastest
//! mode and the mesh period), then [`Simulation::run`] streams a [`Response`] at every output
//! time to an observer, which may stop the run early. Nothing is stored unless the caller keeps
//! it, so memory does not grow with the duration.

mod options;
mod run;

pub use options::{IntegratorKind, SimOptions, SimulationError};
pub use run::{Outcome, Output, RunReport, Simulation};

pub use crate::model::Response;

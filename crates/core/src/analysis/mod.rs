//! Analyses built on runs of the model: speed sweeps, vibrational resonance, parameter studies,
//! the analytic box response, spectra, the linear receptance, the computed mesh stiffness's
//! report, and the computations behind the teaching demo.

mod box_compare;
mod box_response;
pub mod demo;
pub mod mesh_stiffness;
pub mod receptance;
pub mod spectrum;
pub mod study;
pub mod sweep;
pub mod vr;

pub use box_compare::{BoxComparison, BoxComponent, BoxMass, analytic_box, compare_box_response};
pub use box_response::BoxResponse;

//! The simulation engine: a checked simulation of one model, the one loop that integrates it,
//! and the observers that watch its outputs.
//!
//! A [`Simulation`] validates its options against the model (the step must resolve the fastest
//! excitation and keep RK4 stable: [`step_limit`] is the query), then [`Simulation::run`] or
//! [`Simulation::run_from`] hands every output to an [`Observer`]: the amplitude summary
//! ([`RunningSummary`]), a [`Sampler`], an [`Envelope`], [`CsvRows`], a [`StopFlag`], the analyses' own
//! accumulators, or a tuple of them. Nothing is stored unless an observer keeps it, so memory
//! does not grow with the duration. [`warnings`] lists the legal but suspicious values of a
//! simulation (a coarse step, resonance, a floating shaft, heavy damping).

mod batch;
mod envelope;
mod observers;
mod options;
mod run;
mod step_limit;
mod summary;
mod warnings;

pub use batch::{BATCH_LANES, batch_groups, batchable, run_batch};
pub use envelope::{Envelope, MAX_BUCKETS, SignalFn, SignalPoints};
pub use observers::{
    CollectError, Collected, ContactChanges, CsvRows, Sample, Sampler, StopFlag, collect,
    collect_with,
};
pub use options::{Horizon, IntegratorKind, RunError, SimOptions, SimulationError};
pub use run::{MAX_STEPS, Observer, Outcome, Output, RunReport, Simulation, Start};
pub(crate) use step_limit::step_limit_given;
pub use step_limit::{
    MIN_STEPS_PER_EXCITATION_PERIOD, RK4_STABILITY_MARGIN, StepLimit, rk4_stability_limit,
    step_limit,
};
pub use summary::{Amplitude, RunningSummary, Summary};
pub use warnings::{
    FLOATING_CLEARANCE_RATIO, MAX_MODAL_DAMPING_RATIO, MIN_STEPS_PER_MESH_PERIOD,
    MIN_STEPS_PER_MODE_PERIOD, ModalDamping, RESONANCE_BAND, modal_damping_ratios, warnings,
};

//! The command-line interface (clap derive).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use geardyn::design::Joint;
use geardyn::dynamics::IntegratorKind;
use geardyn::model::InitialCondition;

/// geardyn: nonlinear vibration of a two-stage spur-gear reducer in its gearbox and base,
/// recorded for the Rerun viewer (after Zhang 2024, Sci. Rep. 14:5584).
#[derive(Debug, Parser)]
#[command(version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The teaching demonstration: six chapters (the machine, a mesh cycle, start-up, box and
    /// base, resonance, ordinary against lightweight) in one recording that plays in order.
    Demo(super::demo::DemoArgs),
    /// List or show designs (built-in or design files).
    #[command(subcommand)]
    Designs(DesignsCommand),
    /// Simulate one design: summary table, optional CSV, Rerun recording.
    Simulate(SimulateArgs),
    /// Simulate two or three designs under the same load and record them side by side.
    Compare(CompareArgs),
    /// Parameter study: one design key over a list of values (or several designs), amplitudes
    /// tabulated and time series overlaid.
    Study(super::analyses::StudyArgs),
    /// The analytic box response (m56, K_n, C_n) over the simulated rigid-joint box.
    BoxResponse(super::analyses::BoxResponseArgs),
    /// Speed sweep up and down: amplitude curves, bifurcation diagram, Poincaré section, spectrum.
    Sweep(super::analyses::SweepArgs),
    /// Vibrational resonance: Q over a (ω_H, ω_L) grid, per design (MODEL.md 8, Formula 13).
    VrMap(super::resonance::VrMapArgs),
    /// Vibrational resonance: Q over a list of F_H at fixed ω_H, ω_L (the resonance signature).
    VrCurve(super::resonance::VrCurveArgs),
    /// Natural frequencies and mode shapes of the linearised model, animated in 3D.
    Modes(super::modes::ModesArgs),
}

/// `geardyn designs ...`
#[derive(Debug, Subcommand)]
pub enum DesignsCommand {
    /// List the built-in designs.
    List,
    /// Show a design's parameters and derived quantities.
    Show {
        /// A built-in design name or a path to a design file.
        design: String,
        /// Also show the 3D parts' masses and inertias next to the model's.
        #[arg(long)]
        geometry: bool,
        /// Print the design as a TOML design file instead (a template to edit).
        #[arg(long)]
        toml: bool,
    },
}

/// Options shared by `simulate` and `compare`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Box-base joint; default: each design's own.
    #[arg(long, value_parser = parse_joint)]
    pub joint: Option<Joint>,
    /// Simulated time in seconds.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    pub duration: f64,
    /// Step in dimensionless time τ = ω_n t (RK4), or output spacing (DOPRI5).
    #[arg(long = "dt-tau", default_value_t = 0.01, allow_negative_numbers = true)]
    pub dt_tau: f64,
    /// Integrator: rk4 (the paper's, fixed step) or dopri5 (adaptive, contact events located).
    #[arg(long, default_value = "rk4", value_parser = parse_integrator)]
    pub integrator: IntegratorKind,
    /// Initial condition: rest (the paper's X0 = 0) or static (the static equilibrium).
    #[arg(long, default_value = "rest", value_parser = parse_init)]
    pub init: InitialCondition,
    /// DOPRI5 relative and absolute tolerance.
    #[arg(long, default_value_t = 1e-9, allow_negative_numbers = true)]
    pub tolerance: f64,
    /// Save the Rerun recording here (.rrd). Without it, a viewer is spawned when `rerun` is on
    /// PATH, else the recording is saved to a default file.
    #[arg(long)]
    pub save: Option<PathBuf>,
    /// Magnification of the vertical displacements in the 3D view (default: automatic).
    #[arg(long, allow_negative_numbers = true)]
    pub magnify: Option<f64>,
}

/// `geardyn simulate ...`
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// A built-in design name or a path to a design file.
    #[arg(long)]
    pub design: String,
    /// Write every output to this CSV (first columns t_s,tau,delta1_m,...,x6_m).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write an output every N steps.
    #[arg(long, default_value_t = 1)]
    pub every: usize,
    /// Shared options.
    #[command(flatten)]
    pub run: RunArgs,
}

/// `geardyn compare ...`
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Two or three designs (names or paths), comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "ordinary,lightweight")]
    pub designs: Vec<String>,
    /// Shared options.
    #[command(flatten)]
    pub run: RunArgs,
}

/// A command-line value that is out of range (exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadArgument(pub String);

pub(super) fn parse_joint(s: &str) -> Result<Joint, String> {
    s.parse()
}

fn parse_integrator(s: &str) -> Result<IntegratorKind, String> {
    s.parse()
}

fn parse_init(s: &str) -> Result<InitialCondition, String> {
    s.parse()
}

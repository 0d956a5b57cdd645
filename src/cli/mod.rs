//! Argument parsing, dispatch, and the mapping of errors to exit codes.

mod analyses;
mod args;
mod designs;
mod resonance;
mod run;

use std::process::ExitCode;

use clap::Parser;

pub use args::{Cli, Command};

/// Exit code for bad input (a design file, an option, an output path): fix the input.
const EXIT_BAD_INPUT: u8 = 2;
/// Exit code when the numerics failed (divergence, step-size collapse).
const EXIT_NUMERICS: u8 = 3;

/// Parses the arguments, runs the command and turns errors into messages and exit codes.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Designs(a) => designs::run(a),
        Command::Simulate(a) => run::simulate(a),
        Command::Compare(a) => run::compare(a),
        Command::Study(a) => analyses::study(a),
        Command::BoxResponse(a) => analyses::box_response(a),
        Command::Sweep(a) => analyses::sweep_cmd(a),
        Command::VrMap(a) => resonance::vr_map(a),
        Command::VrCurve(a) => resonance::vr_curve(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(exit_code(&e))
        }
    }
}

/// Bad input gives 2, numerical trouble 3, anything else 1.
fn exit_code(e: &anyhow::Error) -> u8 {
    use geardyn::dynamics::SimulationError;
    for cause in e.chain() {
        if cause.is::<geardyn::design::DesignError>()
            || cause.is::<geardyn::geometry::GeometryError>()
            || cause.is::<args::BadArgument>()
        {
            return EXIT_BAD_INPUT;
        }
        let output = cause
            .downcast_ref::<geardyn::output::OutputError>()
            .or_else(
                || match cause.downcast_ref::<geardyn::record::RecordError>() {
                    Some(geardyn::record::RecordError::Output(o)) => Some(o),
                    _ => None,
                },
            );
        if matches!(output, Some(geardyn::output::OutputError::Create { .. })) {
            return EXIT_BAD_INPUT;
        }
        if let Some(s) = cause.downcast_ref::<geardyn::study::StudyError>() {
            return if s.is_bad_input() {
                EXIT_BAD_INPUT
            } else if matches!(
                s,
                geardyn::study::StudyError::Simulation {
                    source: SimulationError::Stopped { .. },
                    ..
                }
            ) {
                EXIT_NUMERICS
            } else {
                1
            };
        }
    }
    1
}

//! Argument parsing, dispatch, and the mapping of errors to exit codes.

mod analyses;
mod args;
mod demo;
mod designs;
mod modes;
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
    quiet_on_closed_stdout();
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
        Command::Modes(a) => modes::run(a),
        Command::Demo(a) => demo::run(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(exit_code(&e))
        }
    }
}

/// `geardyn ... | head` closes stdout early: end quietly (exit 141, as for SIGPIPE) instead of
/// printing a panic. Output files not yet renamed into place stay absent, as after Ctrl-C twice.
fn quiet_on_closed_stdout() {
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.contains("failed printing to stdout") {
            std::process::exit(141);
        }
        default_hook(info);
    }));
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

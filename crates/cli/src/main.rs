//! The `dualspin` command-line tool: design, analysis and simulation of the attitude stability
//! system of a prolate dual-spin satellite (Palapa B2R) after Muliadi, Jenie & Budiyono.
//!
//! Every user error (bad argument, unreadable or invalid scenario, failed output) is printed as
//! one clear message on stderr with exit code 2; clap's own usage errors also exit with 2. A
//! closed standard output (`dualspin … | head`) ends the command quietly with code 0.

mod args;
mod commands;
mod output;
mod pdf;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of standard output went away (`| head`): end quietly, as Unix tools do.
        Err(e) if e.is::<output::StdoutClosed>() => ExitCode::SUCCESS,
        Err(e) => {
            use std::io::Write;
            // A closed standard error cannot be reported anywhere: ignore that failure.
            let _ = writeln!(std::io::stderr(), "error: {e:#}");
            ExitCode::from(2)
        }
    }
}

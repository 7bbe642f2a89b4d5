//! The `dualspin` command-line tool: design, analysis and simulation of the attitude stability
//! system of a prolate dual-spin satellite (Palapa B2R) after Muliadi, Jenie & Budiyono.
//!
//! Every user error (bad argument, unreadable or invalid scenario, failed output) is printed as
//! one clear message on stderr with exit code 2; clap's own usage errors also exit with 2.

mod args;
mod commands;
mod output;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

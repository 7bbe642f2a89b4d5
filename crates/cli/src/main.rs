//! The `dualspin` command-line tool: design, analysis and simulation of the attitude stability
//! system of a prolate dual-spin satellite (Palapa B2R) after Muliadi, Jenie & Budiyono.
//!
//! Every user error (bad argument, unreadable or invalid scenario, failed output) is printed as
//! one clear message on stderr with exit code 2; clap's own usage errors also exit with 2. A
//! closed standard output (`dualspin … | head`) ends the command quietly with code 0.

mod args;
mod commands;
mod cpu;
mod output;
mod pdf;

use clap::Parser;
use std::process::ExitCode;

/// Whether `e` is standard output, or an output written through to a pipe, closed by its reader.
fn reader_went_away(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<output::StdoutClosed>()
            || matches!(
                c.downcast_ref::<sim::SimError>(),
                Some(sim::SimError::OutputClosed { .. })
            )
    })
}

fn main() -> ExitCode {
    // First: a CPU without the instructions of this build gets a message, not SIGILL.
    cpu::ensure_supported();
    // SIGINT/SIGTERM: remove the temporaries of outputs being written (the targets are only
    // ever replaced by a rename, so they hold the old file), then exit as a shell expects
    // (128 + SIGINT). Failing to install the handler leaves the default behaviour.
    let _ = ctrlc::set_handler(|| {
        sim::output::temporaries::remove_all();
        std::process::exit(130);
    });
    let cli = args::Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of standard output went away (`| head`): end quietly, as Unix tools do.
        Err(e) if reader_went_away(&e) => ExitCode::SUCCESS,
        Err(e) => {
            use std::io::Write;
            // A closed standard error cannot be reported anywhere: ignore that failure.
            // Messages echo user text (a value from a file, a file name): escape control
            // characters so that nothing can rewrite the terminal.
            let message = format!("{e:#}");
            let _ = writeln!(
                std::io::stderr(),
                "error: {}",
                scenario::text::escape_control_keep_lines(&message)
            );
            ExitCode::from(2)
        }
    }
}

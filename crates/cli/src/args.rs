//! Command-line arguments.

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// dualspin: the attitude stability system of a prolate dual-spin satellite in an inclined
/// elliptical orbit (Palapa B2R, after Muliadi, Jenie & Budiyono).
#[derive(Debug, Parser)]
#[command(name = "dualspin", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open-loop modes of every model and closed-loop poles and verdicts of every loop.
    Analyze {
        /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Print one JSON document instead of tables.
        #[arg(long)]
        json: bool,
    },
    /// The nonlinear model's finite-difference Jacobian at the circular nominal: A, B, the roll
    /// bias and the eigenvalues (x = [p q r φ θ ψ δΩ], u = [δe δn]).
    Linearize {
        /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Print one JSON document instead of tables.
        #[arg(long)]
        json: bool,
    },
    /// Scenario files.
    Scenario {
        /// What to do with scenarios.
        #[command(subcommand)]
        action: ScenarioAction,
    },
}

/// Scenario subcommands.
#[derive(Debug, Subcommand)]
pub enum ScenarioAction {
    /// Print the embedded default scenario as a commented starting file.
    Show,
    /// Validate a scenario file and report the first problem.
    Check {
        /// The scenario file.
        file: PathBuf,
    },
}

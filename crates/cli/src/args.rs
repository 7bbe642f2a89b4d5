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
    /// Closed-loop simulation of one loop in an (inclined, elliptical) orbit: metrics of the
    /// loop's attitude angle, optionally the full time series as CSV.
    Simulate(SimulateArgs),
    /// A grid of closed-loop runs over eccentricity and inclination, in parallel: one CSV row of
    /// metrics per case.
    Sweep(SweepArgs),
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
    /// The whole report: the paper's figures reproduced and its claims checked, the model
    /// audited, a corrected design; DIR/index.html (self-contained), DIR/report.md and the data.
    Report(ReportArgs),
    /// Root locus of one loop (features as a table or JSON, the locus as SVG), or the paper's
    /// whole root-locus figure set with --all.
    Rlocus(RlocusArgs),
    /// The paper's classical design of one loop reproduced (criterion, every closed-loop mode,
    /// best gain, the longitudinal zero sweep) and, with --tune, the automatic tuner's design.
    Design(DesignArgs),
    /// Floquet stability of one loop in the elliptical orbit: the monodromy's multipliers, the
    /// characteristic exponents paired with the circular-orbit poles, the verdict; over a range
    /// of e, a stability chart (--svg).
    Floquet(FloquetArgs),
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

/// Settings shared by `simulate` and `sweep`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// The loop: longitudinal (θ-feedback), lateral (p-feedback) or directional (r-feedback).
    #[arg(long = "loop")]
    pub loop_name: String,
    /// Plant model: paper (Eq. 6, time-varying), paper_eq2 (no gravity gradient), physical
    /// (consistent 7-state model), nonlinear (`simulate` only: quaternion platform–rotor model,
    /// shown side by side with physical).
    #[arg(long, default_value = "paper")]
    pub model: String,
    /// Reference frame of the physical model: equatorial (spin axis parallel to the pole) or lvlh.
    #[arg(long, default_value = "equatorial")]
    pub frame: String,
    /// Duration, s (default: the scenario's).
    #[arg(long, conflicts_with = "orbits", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Duration in orbital periods.
    #[arg(long, allow_negative_numbers = true)]
    pub orbits: Option<f64>,
    /// Output step, s (default: the scenario's).
    #[arg(long, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// δe_ref: doublet, impulse, step, none, or a CSV file of `t,value` samples.
    #[arg(long)]
    pub input: Option<String>,
    /// Input amplitude, V (area in V·s for an impulse; default: the scenario's).
    #[arg(long, allow_negative_numbers = true)]
    pub amplitude: Option<f64>,
    /// Width of each half of the doublet, s (default: the scenario's).
    #[arg(long, allow_negative_numbers = true)]
    pub width: Option<f64>,
    /// Integrator: auto, exact, dop853 or magnus4.
    #[arg(long, default_value = "auto")]
    pub integrator: String,
    /// DOP853 relative tolerance.
    #[arg(long, allow_negative_numbers = true, default_value_t = sim::closed_loop::run::DEFAULT_RTOL)]
    pub rtol: f64,
    /// DOP853 absolute tolerance.
    #[arg(long, allow_negative_numbers = true, default_value_t = sim::closed_loop::run::DEFAULT_ATOL)]
    pub atol: f64,
    /// Largest Magnus 4 step, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = sim::closed_loop::run::MAGNUS_STEP_S)]
    pub magnus_step: f64,
    /// Initial state: equilibrium (balances the physical model's roll bias) or zero.
    #[arg(long, default_value = "equilibrium")]
    pub initial: String,
    /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

/// `dualspin simulate`.
#[derive(Debug, Clone, clap::Args)]
pub struct SimulateArgs {
    /// Shared run settings.
    #[command(flatten)]
    pub run: RunArgs,
    /// Eccentricity, 0 <= e < 1 (default: the scenario's).
    #[arg(long, allow_negative_numbers = true)]
    pub e: Option<f64>,
    /// Inclination, deg (default: the scenario's).
    #[arg(long = "i-deg", allow_negative_numbers = true)]
    pub i_deg: Option<f64>,
    /// Write the time series to this CSV file (streamed; renamed into place at the end).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `dualspin sweep`.
#[derive(Debug, Clone, clap::Args)]
pub struct SweepArgs {
    /// Shared run settings.
    #[command(flatten)]
    pub run: RunArgs,
    /// Eccentricities: a value or start:stop:step (default: the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    pub e: Option<String>,
    /// Inclinations, deg: a value or start:stop:step (default: the scenario's).
    #[arg(long = "i-deg", allow_hyphen_values = true)]
    pub i_deg: Option<String>,
    /// Write the metrics CSV to this file instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `dualspin report`.
#[derive(Debug, Clone, clap::Args)]
pub struct ReportArgs {
    /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Output directory (replaced atomically).
    #[arg(long, default_value = "report")]
    pub out: PathBuf,
    /// A short smoke version: every figure, short simulation runs.
    #[arg(long)]
    pub quick: bool,
}

/// `dualspin rlocus`.
#[derive(Debug, Clone, clap::Args)]
pub struct RlocusArgs {
    /// The loop: longitudinal, lateral or directional.
    #[arg(long = "loop", required_unless_present = "all")]
    pub loop_name: Option<String>,
    /// Gains to sweep: pos (k >= 0), neg (k <= 0) or both.
    #[arg(long, default_value = "both")]
    pub gain_sign: String,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write the locus as SVG to this file.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Zoom window of the SVG: RE_MIN,RE_MAX,IM_MIN,IM_MAX.
    #[arg(long, allow_hyphen_values = true, requires = "svg")]
    pub zoom: Option<String>,
    /// Draw the paper's whole root-locus figure set (Figs 5–12, 17–21, 24–26) into --out.
    #[arg(long, conflicts_with = "loop_name")]
    pub all: bool,
    /// Output directory for --all.
    #[arg(long, requires = "all")]
    pub out: Option<PathBuf>,
    /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

/// `dualspin design`.
#[derive(Debug, Clone, clap::Args)]
pub struct DesignArgs {
    /// The loop: longitudinal (θ-feedback), lateral (p-feedback) or directional (r-feedback).
    #[arg(long = "loop")]
    pub loop_name: String,
    /// Run the automatic tuner (seeded with the paper's design, both gain signs).
    #[arg(long)]
    pub tune: bool,
    /// Plant model: paper_eq2, paper_eq6 or physical (default: the loop's own).
    #[arg(long)]
    pub model: Option<String>,
    /// Tuner criterion: nutation_damping (the paper's), stable_nutation_damping (the paper's
    /// with no slow mode diverging), all_modes_damping or decay_rate (default: the first two).
    #[arg(long)]
    pub criterion: Option<String>,
    /// Number of real compensator zeros to tune (default: the paper's).
    #[arg(long)]
    pub zeros: Option<usize>,
    /// Number of real compensator poles to tune (default: the paper's).
    #[arg(long)]
    pub poles: Option<usize>,
    /// Largest |K| the tuner may use (default 1e9).
    #[arg(long)]
    pub max_gain: Option<f64>,
    /// Print one JSON document instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

/// `dualspin floquet`.
#[derive(Debug, Clone, clap::Args)]
pub struct FloquetArgs {
    /// The loop: longitudinal (θ-feedback), lateral (p-feedback) or directional (r-feedback).
    #[arg(long = "loop")]
    pub loop_name: String,
    /// Plant model: paper (Eq. 6, time-varying), paper_eq2 (no gravity gradient) or physical.
    #[arg(long, default_value = "paper")]
    pub model: String,
    /// Reference frame of the physical model: equatorial or lvlh.
    #[arg(long, default_value = "equatorial")]
    pub frame: String,
    /// Eccentricity: a value or start:stop:step, 0 <= e < 1 (default: the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    pub e: Option<String>,
    /// Inclination, deg (default: the scenario's).
    #[arg(long = "i-deg", allow_negative_numbers = true)]
    pub i_deg: Option<f64>,
    /// Write the stability chart (largest real exponent against e) as SVG to this file.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Print one JSON document instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

//! Command-line arguments.

use clap::{Parser, Subcommand};
use design::tune::evaluate::Criterion;
use lti::rlocus::GainSign;
use model::{ModelId, ReferenceFrame};
use scenario::{Fault, InputChoice, InputKind, LoopId, OrbitPreset};
use sim::{InitialKind, IntegratorKind, Overrides, Span};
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
    /// Every claim of the paper's Sections 5–7: value measured, method, verdict (reproduced,
    /// differs, contradicted, not_measured); --json for {"claims": [...]}.
    Claims(crate::commands::claims::ClaimsArgs),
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
    /// audited, a corrected design, the attitude stability system flown in three orbits;
    /// DIR/index.html (self-contained), DIR/report.md and the data.
    Report(ReportArgs),
    /// Root locus of one loop (features as a table or JSON, the locus as SVG), or the paper's
    /// whole root-locus figure set with --all.
    Rlocus(RlocusArgs),
    /// The paper's classical design of one loop reproduced (criterion, every closed-loop mode,
    /// best gain, the longitudinal zero sweep) and, with --tune, the automatic tuner's design.
    Design(DesignArgs),
    /// A shell completion script for dualspin on standard output (e.g. `dualspin completions
    /// bash > /etc/bash_completion.d/dualspin`).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// The manual pages of dualspin and each subcommand (roff), written into DIR (the
    /// repository keeps them in docs/cli/).
    Manpages {
        /// Output directory (created if missing; only dualspin*.1 files are written).
        dir: PathBuf,
    },
    /// Floquet stability of one loop in the elliptical orbit: the monodromy's multipliers, the
    /// characteristic exponents paired with the circular-orbit poles, the verdict; over a range
    /// of e, a stability chart (--svg).
    Floquet(FloquetArgs),
    /// Dispersion Monte Carlo of the nonlinear closed loop: run cases (in shards, resumably),
    /// merge the shards (pass rate with its Wilson interval, worst cases, rank correlations),
    /// re-run one case, or print a Slurm job-array script.
    Montecarlo {
        /// What to do.
        #[command(subcommand)]
        action: MonteCarloAction,
    },
    /// The interactive design studio: a local web page (root locus with draggable zeros and
    /// poles, requirement regions, poles table, doublet response, Bode margins, the verdict in
    /// the elliptical orbit) and its JSON API; prints its URL, serves until Ctrl-C.
    Studio(StudioArgs),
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
    /// The loop: longitudinal (θ-feedback), lateral (p-feedback) or directional (r-feedback)
    /// [default: lateral, as in `floquet` and `montecarlo`; not with `simulate --system`].
    #[arg(long = "loop", value_enum)]
    pub loop_id: Option<LoopId>,
    /// Plant model: paper_eq6 (the paper's Eq. 6 with its time-varying terms; `paper` is the
    /// same), paper_eq2 (no gravity gradient), physical (consistent 7-state model), nonlinear
    /// (`simulate` only: quaternion platform–rotor model, shown side by side with physical; the
    /// only model of `simulate --system`) [default: paper_eq6].
    #[arg(long, value_enum)]
    pub model: Option<ModelId>,
    /// Reference frame of the physical and nonlinear models: equatorial (spin axis parallel to
    /// the pole) or lvlh.
    #[arg(long, value_enum, default_value_t = ReferenceFrame::Equatorial)]
    pub frame: ReferenceFrame,
    /// Duration, s (default: the scenario's).
    #[arg(long, conflicts_with = "orbits", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Duration in orbital periods.
    #[arg(long, allow_negative_numbers = true)]
    pub orbits: Option<f64>,
    /// Output step, s (default: the scenario's).
    #[arg(long, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// δe_ref: a kind, or a CSV file of `t,value` samples (default: the scenario's).
    #[arg(long, value_parser = InputParser)]
    pub input: Option<InputChoice>,
    /// Input amplitude, V (area in V·s for an impulse; default: the scenario's).
    #[arg(long, allow_negative_numbers = true)]
    pub amplitude: Option<f64>,
    /// Width of each half of the doublet, s (default: the scenario's).
    #[arg(long, allow_negative_numbers = true)]
    pub width: Option<f64>,
    /// Integrator: auto (exact for time-invariant linear runs, else DOP853), exact, dop853,
    /// magnus4 or periodic (linear models: one-step transitions tabulated over the orbit's
    /// phase, e ≤ 0.5) or rk4 (nonlinear model, fixed step min(--dt, 0.01 s)).
    #[arg(long, value_enum, default_value_t = IntegratorKind::Auto)]
    pub integrator: IntegratorKind,
    /// DOP853 relative tolerance, 1e-14 to 1e-3 [default: 1e-10; nonlinear model: 1e-12 with
    /// auto].
    #[arg(long, allow_negative_numbers = true)]
    pub rtol: Option<f64>,
    /// DOP853 absolute tolerance, rad(/s), 1e-20 to 1e-8 [default: 1e-14].
    #[arg(long, allow_negative_numbers = true)]
    pub atol: Option<f64>,
    /// Largest Magnus 4 step, s (at most 1e8 steps per run) [default: 1].
    #[arg(long, allow_negative_numbers = true)]
    pub magnus_step: Option<f64>,
    /// Largest step of the grid the metrics are taken on, s [default: resolved to the loop's
    /// fastest mode, 0.3 rad of it]; at least the output step makes the metrics the output
    /// samples' (what a peer that only samples the output computes).
    #[arg(long, allow_negative_numbers = true)]
    pub metrics_step: Option<f64>,
    /// Initial state: equilibrium (balances the physical model's roll bias) or zero.
    #[arg(long, value_enum, default_value_t = InitialKind::Equilibrium)]
    pub initial: InitialKind,
    /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

impl RunArgs {
    /// The loop of the run: `--loop`, or the lateral loop (the default of every run command).
    pub fn loop_id(&self) -> LoopId {
        self.loop_id.unwrap_or(LoopId::Lateral)
    }

    /// The input files of the run: the scenario and a `--input` CSV file.
    pub fn input_files(&self) -> [Option<&std::path::Path>; 2] {
        let csv = match &self.input {
            Some(InputChoice::File(p)) => Some(p.as_path()),
            _ => None,
        };
        [self.scenario.as_deref(), csv]
    }

    /// The study overrides these arguments give, for eccentricity `e` and inclination `i_deg`.
    pub fn overrides(&self, e: Option<f64>, i_deg: Option<f64>) -> Overrides {
        Overrides {
            e,
            i_deg,
            span: match (self.duration, self.orbits) {
                (Some(d), _) => Some(Span::Seconds(d)),
                (None, Some(n)) => Some(Span::Orbits(n)),
                (None, None) => None,
            },
            dt_s: self.dt,
            input: self.input.clone(),
            amplitude_v: self.amplitude,
            width_s: self.width,
            model: Some(self.model.unwrap_or(ModelId::PaperEq6)),
            frame: Some(self.frame),
            integrator: Some(self.integrator),
            rtol: self.rtol,
            atol: self.atol,
            magnus_step_s: self.magnus_step,
            metrics_step_s: self.metrics_step,
            initial: Some(self.initial),
            compensator: None,
            sensor: None,
            initial_offset: None,
        }
    }
}

/// `--input`: a kind (listed in `--help`) or a file path.
#[derive(Debug, Clone, Copy)]
pub struct InputParser;

impl clap::builder::TypedValueParser for InputParser {
    type Value = InputChoice;

    fn parse_ref(
        &self,
        _cmd: &clap::Command,
        _arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<InputChoice, clap::Error> {
        let Ok(v) = value.to_string_lossy().parse();
        Ok(v)
    }

    fn possible_values(
        &self,
    ) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        Some(Box::new(
            InputKind::NAMES
                .iter()
                .map(|n| clap::builder::PossibleValue::new(*n))
                .chain([clap::builder::PossibleValue::new("FILE.csv")]),
        ))
    }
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
    /// Write a figure of the run's φ, θ, ψ to this SVG file (log10 |angle| when the run
    /// diverges; the run is recorded a second time for it).
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Fly the complete attitude stability system (the despin controller of `design --system`,
    /// thrusters with ANC and spin-axis control) on the nonlinear model, for `[system]
    /// evaluation] orbits` orbits (or --duration / --orbits).
    #[arg(long, conflicts_with_all = ["loop_id", "e", "i_deg"])]
    pub system: bool,
    /// The evaluation orbit of --system: paper (7225.67 s, e = 0.2, i = 30°; perigee 84 km,
    /// inside the atmosphere), e02 (e = 0.2, perigee 622 km) or molniya (e = 0.74, i = 63.4°)
    /// [default: paper].
    #[arg(long, value_enum)]
    pub orbit: Option<OrbitPreset>,
    /// A fault of --system at `[system.faults] at_s`: none, dande_fails, motor_stuck or
    /// motor_saturated [default: none].
    #[arg(long, value_enum)]
    pub fault: Option<Fault>,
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
    /// Write a map of the cases within / outside the pointing budget (after the transient)
    /// over e × i to this SVG file.
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// `dualspin report`.
#[derive(Debug, Clone, clap::Args)]
pub struct ReportArgs {
    /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Output directory (replaced atomically when dualspin wrote it; a non-empty directory it
    /// did not write is refused).
    #[arg(long, default_value = "report")]
    pub out: PathBuf,
    /// A short smoke version: every figure, short simulation runs.
    #[arg(long)]
    pub quick: bool,
    /// Also print the page to DIR/report.pdf with headless Chromium (`chromium`, or $CHROMIUM),
    /// figures and tables never cut by a page break.
    #[arg(long, conflicts_with = "figures_only")]
    pub pdf: bool,
    /// Write only the figures, each a standalone SVG with its caption in <title> and <desc>,
    /// into DIR (instead of the whole report in --out; the same marker rule: a non-empty
    /// directory dualspin did not write is refused).
    #[arg(long, value_name = "DIR", conflicts_with = "out")]
    pub figures_only: Option<PathBuf>,
    /// Add the Monte Carlo section (pass rate with its Wilson interval, worst cases, rank
    /// correlations, histograms, scatter plots) of the campaign in this result directory
    /// (`dualspin montecarlo run --out DIR`; its shards are merged and checked complete).
    #[arg(long, value_name = "DIR")]
    pub montecarlo: Option<PathBuf>,
}

/// `dualspin rlocus`.
#[derive(Debug, Clone, clap::Args)]
pub struct RlocusArgs {
    /// The loop: longitudinal, lateral or directional.
    #[arg(long = "loop", value_enum, required_unless_present = "all")]
    pub loop_id: Option<LoopId>,
    /// Gains to sweep: positive (k >= 0, also `pos`), negative (k <= 0, `neg`) or both.
    #[arg(long, value_enum, default_value_t = GainSign::Both)]
    pub gain_sign: GainSign,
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
    #[arg(long, conflicts_with = "loop_id")]
    pub all: bool,
    /// Output directory for --all.
    #[arg(long, requires = "all")]
    pub out: Option<PathBuf>,
    /// The compensator's zeros instead of the loop's: comma-separated, each real (`-0.498`) or
    /// a complex pair given once (`-1+2j` means -1±2j); `""` for none.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "all")]
    pub zeros: Option<String>,
    /// The compensator's poles instead of the loop's (same form as --zeros).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "all")]
    pub poles: Option<String>,
    /// The compensator gain K instead of the loop's.
    #[arg(long, allow_negative_numbers = true, conflicts_with = "all")]
    pub gain: Option<f64>,
    /// The feedback sign instead of the loop's: negative (δe = δe_ref − C y) or positive.
    #[arg(long, value_enum, conflicts_with = "all")]
    pub feedback: Option<lti::FeedbackSign>,
    /// The gains where a branch crosses the damping ratio ζ = Z (0 to 1), each with every
    /// closed-loop pole there.
    #[arg(long, allow_negative_numbers = true, conflicts_with = "all")]
    pub at_zeta: Option<f64>,
    /// The gain that puts a closed-loop pole at RE,IM (rlocfind), with every closed-loop pole
    /// there.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "all")]
    pub at_point: Option<String>,
    /// The gains where a branch crosses the 2 % settling-time line Re s = −4/S (S in s), each
    /// with every closed-loop pole there.
    #[arg(long, allow_negative_numbers = true, conflicts_with = "all")]
    pub at_settling: Option<f64>,
    /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

/// `dualspin design`.
#[derive(Debug, Clone, clap::Args)]
pub struct DesignArgs {
    /// The loop: longitudinal (θ-feedback), lateral (p-feedback) or directional (r-feedback).
    #[arg(long = "loop", value_enum, required_unless_present = "system")]
    pub loop_id: Option<LoopId>,
    /// The complete attitude stability system's despin controller (pitch pointing and DANDE on
    /// δe, designed jointly on the consistent model from `[system.despin]`): every closed-loop
    /// mode with its motor reach, the margins at each break point, the requirement checks.
    #[arg(long, conflicts_with_all = ["loop_id", "tune", "model", "criterion", "zeros", "poles", "max_gain"])]
    pub system: bool,
    /// Run the automatic tuner (seeded with the paper's design, both gain signs).
    #[arg(long)]
    pub tune: bool,
    /// Plant model: paper_eq2, paper_eq6 or physical (default: the loop's own; the nonlinear
    /// model has no transfer function).
    #[arg(long, value_enum)]
    pub model: Option<ModelId>,
    /// Tuner criterion: nutation_damping (the paper's), stable_nutation_damping (the paper's
    /// with no slow mode diverging), all_modes_damping or decay_rate (default: the first two).
    #[arg(long, value_enum)]
    pub criterion: Option<Criterion>,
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

/// `dualspin studio`.
#[derive(Debug, Clone, clap::Args)]
pub struct StudioArgs {
    /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Port (0: any free port).
    #[arg(long, default_value_t = studio::DEFAULT_PORT)]
    pub port: u16,
    /// Address to listen on; anything but a loopback address exposes the studio to the network.
    #[arg(long, default_value = "127.0.0.1")]
    pub bind: std::net::IpAddr,
}

/// `dualspin floquet`.
#[derive(Debug, Clone, clap::Args)]
pub struct FloquetArgs {
    /// The loop: longitudinal (θ-feedback), lateral (p-feedback) or directional (r-feedback).
    #[arg(long = "loop", value_enum, required_unless_present = "system")]
    pub loop_id: Option<LoopId>,
    /// The despin controller's joint loop instead (pitch lead and DANDE of `design --system`)
    /// on the physical model in the LVLH frame.
    #[arg(long, conflicts_with_all = ["loop_id", "model", "frame"])]
    pub system: bool,
    /// Plant model: paper_eq6 (`paper`, Eq. 6 time-varying), paper_eq2 (no gravity gradient) or
    /// physical (the nonlinear model has no Floquet analysis).
    #[arg(long, value_enum, default_value_t = ModelId::PaperEq6)]
    pub model: ModelId,
    /// Reference frame of the physical model: equatorial or lvlh.
    #[arg(long, value_enum, default_value_t = ReferenceFrame::Equatorial)]
    pub frame: ReferenceFrame,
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

/// `dualspin montecarlo` subcommands.
#[derive(Debug, Subcommand)]
pub enum MonteCarloAction {
    /// Run the cases of one shard (default: from SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT or
    /// JOB_COMPLETION_INDEX/DUALSPIN_SHARD_COUNT, else all) into DIR/shard-K-of-M.parquet;
    /// an interrupted run resumes, computing only the missing cases.
    Run(MonteCarloRunArgs),
    /// Merge the shard tables of DIR into DIR/merged.parquet and print the summary.
    Merge(MonteCarloMergeArgs),
    /// Run one case k of a campaign and print its parameters and metrics.
    Case(MonteCarloCaseArgs),
    /// Print an sbatch job-array script that runs a campaign's shards, then merges them.
    Slurm(MonteCarloSlurmArgs),
}

/// What defines a campaign (except its size).
#[derive(Debug, Clone, clap::Args)]
pub struct CampaignArgs {
    /// Scenario file (TOML) with the [montecarlo] section; the embedded Palapa B2R scenario
    /// (no dispersion) if absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// The loop flown.
    #[arg(long = "loop", value_enum, default_value_t = LoopId::Lateral)]
    pub loop_id: LoopId,
    /// The compensator: the scenario's (paper) or the one re-tuned on the consistent model
    /// (tuned, as in the report's Part 3).
    #[arg(long, value_enum, default_value_t = montecarlo::DesignChoice::Tuned)]
    pub design: montecarlo::DesignChoice,
    /// Seed (default: the scenario's [montecarlo] seed, else 0).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Orbital periods per case, in (0, 100].
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub orbits: f64,
    /// Output step of each case, s.
    #[arg(long, default_value_t = montecarlo::campaign::DEFAULT_DT_S, allow_negative_numbers = true)]
    pub dt: f64,
    /// Nominal eccentricity (default: the scenario's).
    #[arg(long, allow_negative_numbers = true)]
    pub e: Option<f64>,
    /// Nominal inclination, deg (default: the scenario's; with --system, the orbit preset's).
    #[arg(long = "i-deg", allow_negative_numbers = true)]
    pub i_deg: Option<f64>,
    /// Fly the complete attitude stability system (despin controller designed on the nominal
    /// vehicle, thrusters, ANC, spin-axis control) instead of one loop; --loop, --design and
    /// --dt are then not used. The span (--orbits) must exceed [system.evaluation] transient_s.
    #[arg(long)]
    pub system: bool,
    /// The orbit preset of --system: paper, e02 or molniya [default: paper].
    #[arg(long, value_enum, requires = "system")]
    pub orbit: Option<OrbitPreset>,
    /// The fault of --system at [system.faults] at_s [default: none].
    #[arg(long, value_enum, requires = "system")]
    pub fault: Option<Fault>,
}

/// `dualspin montecarlo run`.
#[derive(Debug, Clone, clap::Args)]
pub struct MonteCarloRunArgs {
    /// The campaign.
    #[command(flatten)]
    pub campaign: CampaignArgs,
    /// Number of cases, 1 to 1000000.
    #[arg(long)]
    pub cases: u64,
    /// Shard K of M (0-based), e.g. 3/4.
    #[arg(long)]
    pub shard: Option<String>,
    /// Result directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Cases per checkpoint file (results are the same for any value).
    #[arg(long, default_value_t = montecarlo::execute::DEFAULT_CHUNK_CASES)]
    pub chunk_cases: u64,
}

/// `dualspin montecarlo merge`.
#[derive(Debug, Clone, clap::Args)]
pub struct MonteCarloMergeArgs {
    /// The result directory.
    pub dir: PathBuf,
    /// Print the summary as one JSON document.
    #[arg(long)]
    pub json: bool,
    /// Also write the campaign's report (histograms, scatter plots, tables; HTML and
    /// Markdown with the data) into this directory.
    #[arg(long)]
    pub report: Option<PathBuf>,
}

/// `dualspin montecarlo case`.
#[derive(Debug, Clone, clap::Args)]
pub struct MonteCarloCaseArgs {
    /// The case number k.
    pub k: u64,
    /// The campaign.
    #[command(flatten)]
    pub campaign: CampaignArgs,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// `dualspin montecarlo slurm`.
#[derive(Debug, Clone, clap::Args)]
pub struct MonteCarloSlurmArgs {
    /// The campaign.
    #[command(flatten)]
    pub campaign: CampaignArgs,
    /// Number of cases, 1 to 1000000.
    #[arg(long)]
    pub cases: u64,
    /// Array tasks (shards), 1 to 100000.
    #[arg(long)]
    pub tasks: u64,
    /// Result directory on a file system every node sees.
    #[arg(long)]
    pub out: PathBuf,
    /// CPUs per task (rayon threads).
    #[arg(long, default_value_t = 1)]
    pub cpus_per_task: u32,
    /// Slurm partition (default: the cluster's).
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit per task, as Slurm reads it (e.g. 01:00:00).
    #[arg(long)]
    pub time: Option<String>,
    /// The dualspin binary the nodes run (default: this one).
    #[arg(long)]
    pub binary: Option<PathBuf>,
}

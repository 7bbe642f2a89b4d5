//! Dispatch of the subcommands.

mod analyze;
pub(crate) mod claims;
mod design;
mod floquet;
mod linearize;
pub mod manpages;
pub mod montecarlo;
mod report;
mod rlocus;
mod simulate;
mod sweep;
pub(crate) mod system;

use crate::args::{Cli, Command, ScenarioAction};
use crate::output::{out, outln};
use anyhow::{Context, Result};
use scenario::Scenario;
use std::path::Path;

/// Runs one parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Analyze { scenario, json } => analyze::run(&load(scenario.as_deref())?, json),
        Command::Claims(a) => claims::run(&a),
        Command::Report(a) => report::run(
            &load(a.scenario.as_deref())?,
            &report::Request {
                out: &a.out,
                quick: a.quick,
                pdf: a.pdf,
                figures_only: a.figures_only.as_deref(),
                montecarlo: a.montecarlo.as_deref(),
            },
        ),
        Command::Rlocus(a) => rlocus::run(
            &load(a.scenario.as_deref())?,
            &rlocus::Request {
                loop_id: a.loop_id,
                gain_sign: a.gain_sign,
                json: a.json,
                svg: a.svg.as_deref(),
                zoom: a.zoom.as_deref(),
                all: a.all,
                out: a.out.as_deref(),
                design: rlocus::DesignFlags {
                    zeros: a.zeros.as_deref(),
                    poles: a.poles.as_deref(),
                    gain: a.gain,
                    feedback: a.feedback,
                },
                queries: rlocus::QueryFlags {
                    at_zeta: a.at_zeta,
                    at_point: a.at_point.as_deref(),
                    at_settling: a.at_settling,
                },
            },
        ),
        Command::Design(a) if a.system => system::design(&load(a.scenario.as_deref())?, a.json),
        Command::Design(a) => design::run(
            &load(a.scenario.as_deref())?,
            &design::Request {
                loop_id: a.loop_id.context("--loop: required (or --system)")?,
                tune: a.tune,
                model: a.model,
                criterion: a.criterion,
                zeros: a.zeros,
                poles: a.poles,
                max_gain: a.max_gain,
                json: a.json,
            },
        ),
        Command::Simulate(args) if args.system => system::simulate(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Floquet(args) => floquet::run(&args),
        Command::Studio(a) => studio_cmd(&a),
        Command::Linearize { scenario, json } => linearize::run(&load(scenario.as_deref())?, json),
        Command::Completions { shell } => {
            let mut cmd = <Cli as clap::CommandFactory>::command();
            let mut text = Vec::new();
            clap_complete::generate(shell, &mut cmd, "dualspin", &mut text);
            out!("{}", String::from_utf8_lossy(&text));
            Ok(())
        }
        Command::Manpages { dir } => {
            let pages = manpages::pages()?;
            std::fs::create_dir_all(&dir).with_context(|| format!("DIR {}", dir.display()))?;
            for (name, roff) in &pages {
                let path = dir.join(name);
                sim::output::write_file(&path, roff)
                    .with_context(|| format!("writing {}", path.display()))?;
            }
            outln!("wrote {} manual pages to {}", pages.len(), dir.display());
            Ok(())
        }
        Command::Montecarlo { action } => montecarlo::run(&action),
        Command::Scenario { action } => match action {
            ScenarioAction::Show => {
                out!("{}", scenario::DEFAULT_TOML);
                Ok(())
            }
            ScenarioAction::Check { file } => {
                let s = load(Some(&file))?;
                outln!("{}: valid scenario \"{}\"", file.display(), s.name);
                Ok(())
            }
        },
    }
}

/// `dualspin studio`: serves until Ctrl-C.
fn studio_cmd(a: &crate::args::StudioArgs) -> Result<()> {
    let mut config = match &a.scenario {
        None => studio::Config::paper_default(a.port)?,
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .with_context(|| format!("--scenario {}", p.display()))?;
            studio::Config::from_text(text, a.port)
                .with_context(|| format!("scenario {}", p.display()))?
        }
    };
    config.bind = a.bind;
    studio::serve(config, |url| {
        // The URL is the one line a user (or a test) waits for: print it and flush.
        let _ = crate::output::write_out(format_args!("dualspin studio: {url} (Ctrl-C stops)\n"));
    })?;
    Ok(())
}

/// The scenario from `path`, or the embedded default.
pub fn load(path: Option<&Path>) -> Result<Scenario> {
    match path {
        None => Ok(Scenario::paper_default()),
        Some(p) => Scenario::from_file(p).with_context(|| format!("scenario {}", p.display())),
    }
}

/// A study's error, with an override named by its command-line flag (`e` → `--e`).
pub fn study_error(e: sim::SimError) -> anyhow::Error {
    match e {
        sim::SimError::InvalidOverride {
            field,
            expected,
            found,
        } => anyhow::anyhow!("{}: expected {expected}, found {found}", flag(field)),
        other => other.into(),
    }
}

/// The flag of a [`sim::Overrides`] field.
fn flag(field: &str) -> &str {
    match field {
        "e" => "--e",
        "i_deg" => "--i-deg",
        "duration_s" => "--duration",
        "orbits" => "--orbits",
        "dt_s" => "--dt",
        "input" => "--input",
        "amplitude_v" => "--amplitude",
        "width_s" => "--width",
        "integrator" => "--integrator",
        "rtol" => "--rtol",
        "atol" => "--atol",
        "magnus_step_s" => "--magnus-step",
        "metrics_step_s" => "--metrics-step",
        other => other,
    }
}

/// Refuses an output path that is one of the run's input files (`--csv my.toml` with
/// `--scenario my.toml` would replace the scenario it just read).
pub fn refuse_input_as_output(
    flag: &str,
    output: &Path,
    inputs: &[Option<&Path>],
) -> anyhow::Result<()> {
    let Ok(out) = std::fs::canonicalize(output) else {
        return Ok(()); // does not exist yet: it is no input
    };
    for input in inputs.iter().flatten() {
        if std::fs::canonicalize(input).is_ok_and(|i| i == out) {
            anyhow::bail!(
                "{flag} {}: that is an input of this run ({}); write the output elsewhere",
                output.display(),
                input.display()
            );
        }
    }
    Ok(())
}

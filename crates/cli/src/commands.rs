//! Dispatch of the subcommands.

mod analyze;
mod design;
mod floquet;
mod linearize;
mod report;
mod rlocus;
mod simulate;
mod simulate_nonlinear;
mod sweep;

use crate::args::{Cli, Command, ScenarioAction};
use anyhow::{Context, Result};
use scenario::Scenario;
use std::path::Path;

/// Runs one parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Analyze { scenario, json } => analyze::run(&load(scenario.as_deref())?, json),
        Command::Report(a) => report::run(&load(a.scenario.as_deref())?, &a.out, a.quick),
        Command::Rlocus(a) => rlocus::run(
            &load(a.scenario.as_deref())?,
            &rlocus::Request {
                loop_name: a.loop_name.as_deref(),
                gain_sign: &a.gain_sign,
                json: a.json,
                svg: a.svg.as_deref(),
                zoom: a.zoom.as_deref(),
                all: a.all,
                out: a.out.as_deref(),
            },
        ),
        Command::Design(a) => design::run(
            &load(a.scenario.as_deref())?,
            &design::Request {
                loop_name: &a.loop_name,
                tune: a.tune,
                model: a.model.as_deref(),
                criterion: a.criterion.as_deref(),
                zeros: a.zeros,
                poles: a.poles,
                max_gain: a.max_gain,
                json: a.json,
            },
        ),
        Command::Simulate(args) => simulate::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Floquet(args) => floquet::run(&args),
        Command::Linearize { scenario, json } => linearize::run(&load(scenario.as_deref())?, json),
        Command::Scenario { action } => match action {
            ScenarioAction::Show => {
                print!("{}", scenario::DEFAULT_TOML);
                Ok(())
            }
            ScenarioAction::Check { file } => {
                let s = load(Some(&file))?;
                println!("{}: valid scenario \"{}\"", file.display(), s.name);
                Ok(())
            }
        },
    }
}

/// The scenario from `path`, or the embedded default.
pub fn load(path: Option<&Path>) -> Result<Scenario> {
    match path {
        None => Ok(Scenario::paper_default()),
        Some(p) => Scenario::from_file(p).with_context(|| format!("scenario {}", p.display())),
    }
}

//! `dualspin sweep`: the (e, i) grid of [`sim::Study`] runs in parallel (rayon), one CSV row of
//! metrics per case, streamed in grid order (e slowest) as soon as a case and every earlier one
//! are done ([`sim::sweep::run_ordered`]), so an interrupted sweep keeps its finished rows. A
//! case whose run fails is a row with its error in the `error` column; a case that diverges is a
//! row with `diverged = true`. Every case is built (and so validated) before any runs. When
//! stderr is a terminal a progress bar there counts the samples of all cases.

use crate::args::SweepArgs;
use crate::commands::{load, study_error};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use sim::closed_loop::report::RunReport;
use sim::output::OutputFile;
use sim::sweep::{check_grid_size, grid, parse_range, run_ordered};
use sim::{Study, StudyResult};
use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// The sweep's progress bar on stderr (samples of all cases), when stderr is a terminal.
fn progress_bar(total_samples: u64, cases: usize) -> Option<ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = ProgressBar::new(total_samples);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {percent}% eta {eta} {msg}")
            .expect("the template is valid"),
    );
    bar.set_message(format!("0/{cases} cases"));
    Some(bar)
}

const COLUMNS: &str = "e,i_deg,angle,peak_deg,peak_time_s,damping_time_2pct_s,damping_time_1e_s,\
transient_end_s,long_period_min_deg,long_period_max_deg,final_deg,max_abs_deg,diverged,\
ns_max_abs_deg,ew_max_abs_deg,ns_after_transient_deg,ew_after_transient_deg,samples,integrator,\
n_rhs,wall_s,error";

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| x.to_string())
}

fn row(e: f64, i: f64, r: &RunReport, wall_s: f64) -> String {
    let m = &r.metrics;
    let p = &r.pointing;
    format!(
        "{e},{i},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{wall_s:.3},",
        r.header.angle,
        m.peak_deg,
        m.peak_time_s,
        opt(m.damping_time_2pct_s),
        opt(m.damping_time_1e_s),
        opt(m.transient_end_s),
        m.long_period_min_deg,
        m.long_period_max_deg,
        m.final_deg,
        m.max_abs_deg,
        r.diverged,
        p.ns_max_abs_deg,
        p.ew_max_abs_deg,
        p.ns_after_transient_max_abs_deg,
        p.ew_after_transient_max_abs_deg,
        r.samples,
        r.integrator.method,
        r.integrator.n_rhs,
    )
}

/// A failed case: its coordinates, empty metrics and the error (quoted, commas kept).
fn failed_row(e: f64, i: f64, error: &str) -> String {
    let empty = COLUMNS.split(',').count() - 3;
    format!(
        "{e},{i}{}\"{}\"",
        ",".repeat(empty + 1),
        error.replace('"', "'")
    )
}

/// Where the rows go: standard output or an [`OutputFile`] (renamed into place at the end).
enum Rows {
    Stdout,
    File(OutputFile),
}

impl Rows {
    fn open(out: Option<&Path>) -> Result<Self> {
        Ok(match out {
            None => Rows::Stdout,
            Some(p) => {
                Rows::File(OutputFile::create(p).with_context(|| format!("--out {}", p.display()))?)
            }
        })
    }
    fn line(&mut self, text: &str) -> Result<()> {
        match self {
            Rows::Stdout => crate::output::write_out(format_args!("{text}\n")),
            Rows::File(f) => Ok(f.write_all(format!("{text}\n").as_bytes())?),
        }
    }
    fn finish(self) -> Result<()> {
        if let Rows::File(f) = self {
            f.finish().context("--out")?;
        }
        Ok(())
    }
}

/// Runs `dualspin sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let loop_id = args.run.loop_id();
    let scenario = load(args.run.scenario.as_deref())?;
    let e_values = match &args.e {
        Some(s) => parse_range("--e", s)?,
        None => vec![scenario.orbit.e],
    };
    let i_values = match &args.i_deg {
        Some(s) => parse_range("--i-deg", s)?,
        None => vec![scenario.orbit.i_deg],
    };
    if let Some(out) = &args.out {
        crate::commands::refuse_input_as_output("--out", out, &args.run.input_files())?;
    }
    if let Some(svg) = &args.svg {
        crate::commands::refuse_input_as_output("--svg", svg, &args.run.input_files())?;
    }
    check_grid_size(e_values.len(), i_values.len())?;
    let cases = grid(&e_values, &i_values);
    // Build every case first, so a bad argument fails before any work.
    let studies = cases
        .iter()
        .map(|&(e, i)| Study::new(&scenario, loop_id, &args.run.overrides(Some(e), Some(i))))
        .collect::<Result<Vec<_>, _>>()
        .map_err(study_error)?;
    let planned: Vec<u64> = studies.iter().map(Study::samples).collect();
    let bar = progress_bar(planned.iter().sum(), studies.len());
    let finished = AtomicU64::new(0);
    let mut rows = Rows::open(args.out.as_deref())?;
    rows.line(COLUMNS)?;
    let run_case = |k: usize, study: &Study| {
        let t0 = Instant::now();
        // Samples of this case already counted on the bar.
        let counted = AtomicU64::new(0);
        let progress = |index: u64| {
            if let Some(b) = &bar {
                let before = counted.swap(index, Ordering::Relaxed);
                b.inc(index.saturating_sub(before));
            }
        };
        let r = study.run(None, &progress);
        if let Some(b) = &bar {
            b.inc(planned[k].saturating_sub(counted.load(Ordering::Relaxed)));
            let done = finished.fetch_add(1, Ordering::Relaxed) + 1;
            b.set_message(format!("{done}/{} cases", studies.len()));
        }
        r.map(|r| (r, t0.elapsed().as_secs_f64()))
    };
    let mut budget = Vec::with_capacity(cases.len());
    let written = run_ordered(&studies, run_case, |k, r| {
        let (e, i) = cases[k];
        let within = |rep: &RunReport| rep.pointing.within_budget_after_transient;
        let (text, within_budget) = match r {
            Ok((StudyResult::Linear(report), wall)) => {
                (row(e, i, &report, wall), Some(within(&report)))
            }
            Ok((other, wall)) => (
                row(e, i, other.linear(), wall),
                Some(within(other.linear())),
            ),
            Err(err) => (failed_row(e, i, &err.to_string()), None),
        };
        budget.push(report::content::runs_view::BudgetCase {
            e,
            i_deg: i,
            within_budget,
        });
        rows.line(&text)
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    written?;
    rows.finish()?;
    if let Some(path) = &args.svg {
        let title = format!(
            "{} loop on the {} model: pointing budget after the transient",
            loop_id,
            args.run.model.unwrap_or(model::ModelId::PaperEq6)
        );
        let fig = report::content::runs_view::budget_map(&title, &budget);
        sim::output::write_file(path, &fig.to_svg()?)
            .with_context(|| format!("--svg {}", path.display()))?;
    }
    Ok(())
}

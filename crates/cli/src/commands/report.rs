//! `dualspin report`: the paper reproduced, audited and corrected, written to a directory.
//!
//! The report is built in memory ([`report::content::build::build_report`]) and written
//! atomically ([`report::document::writer::write`]): a failed run leaves the previous report
//! (or nothing) in place. A progress bar is drawn on stderr when stderr is a terminal.

use crate::output::outln;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use report::content::build::{MergedCampaign, ReportOptions, build_report_with};
use scenario::Scenario;
use std::io::IsTerminal;
use std::path::Path;

/// What `dualspin report` writes.
pub struct Request<'a> {
    /// The report's directory.
    pub out: &'a Path,
    /// The short smoke version.
    pub quick: bool,
    /// Also print DIR/report.pdf.
    pub pdf: bool,
    /// Only the figures, into this directory.
    pub figures_only: Option<&'a Path>,
    /// A Monte Carlo result directory whose merged campaign gets the report's Monte Carlo
    /// section.
    pub montecarlo: Option<&'a Path>,
}

/// Builds and writes the report of `scenario` as `req` asks.
pub fn run(scenario: &Scenario, req: &Request) -> Result<()> {
    let (out, quick) = (req.out, req.quick);
    // Checked before any work: a missing browser is a user error named with its flag.
    let browser = if req.pdf {
        Some(crate::pdf::chromium().context("--pdf")?)
    } else {
        None
    };
    // The campaign is read (and checked complete) before the report's work starts.
    let campaign = match req.montecarlo {
        Some(dir) => {
            let table = montecarlo::merge::merge_dir(dir)
                .with_context(|| format!("--montecarlo {}", dir.display()))?;
            let summary = montecarlo::Summary::of(&table);
            Some((table, summary))
        }
        None => None,
    };
    let started = std::time::Instant::now();
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = ProgressBar::new(report::content::build::STEPS.len() as u64);
        b.set_style(
            ProgressStyle::with_template("{spinner} [{bar:30}] {pos}/{len} {msg}")
                .expect("the template is valid")
                .progress_chars("=> "),
        );
        b
    });
    let doc = build_report_with(
        scenario,
        &ReportOptions { quick },
        campaign
            .as_ref()
            .map(|(table, summary)| MergedCampaign { table, summary }),
        &mut |done, _total, next| {
            if let Some(b) = &bar {
                b.set_position(done as u64);
                b.set_message(next.to_string());
            }
        },
    )
    .context("building the report")?;
    if let Some(b) = &bar {
        b.set_message("writing");
    }
    if let Some(dir) = req.figures_only {
        let written = report::document::writer::write_figures(&doc, dir)
            .with_context(|| format!("--figures-only {}", dir.display()))?;
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        outln!(
            "wrote {} standalone figures (SVG, caption in <title>/<desc>) to {} in {:.1} s",
            written.files.len(),
            written.dir.display(),
            started.elapsed().as_secs_f64()
        );
        return Ok(());
    }
    let written = report::document::writer::write(&doc, out)
        .with_context(|| format!("writing the report to {}", out.display()))?;
    if let Some(browser) = browser {
        if let Some(b) = &bar {
            b.set_message("printing the PDF");
        }
        let pdf = crate::pdf::print(&browser, &written.dir)?;
        outln!("printed {}", pdf.display());
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let figures = doc.figures().count();
    outln!(
        "wrote {} ({} figures, {} files) in {:.1} s: open {}",
        written.dir.display(),
        figures,
        written.files.len(),
        started.elapsed().as_secs_f64(),
        written.dir.join("index.html").display()
    );
    Ok(())
}

//! `dualspin sweep`: the (e, i) grid in parallel (rayon), one CSV row of metrics per case, in
//! grid order (e slowest). A case that fails to build stops the sweep with its message; a case
//! that diverges is a row with `diverged = true`. When stderr is a terminal a progress bar
//! there counts the samples of all cases (and the cases finished).

use crate::args::SweepArgs;
use crate::commands::load;
use crate::commands::simulate::build_case;
use anyhow::{Context, Result, anyhow};
use indicatif::{ProgressBar, ProgressStyle};
use sim::closed_loop::report::{RunReport, run_with_metrics};
use sim::closed_loop::run::sample_count;
use sim::sweep::{grid, parse_range, run_parallel};
use std::io::{IsTerminal, Write};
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
n_rhs,wall_s";

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| x.to_string())
}

fn row(e: f64, i: f64, r: &RunReport, wall_s: f64) -> String {
    let m = &r.metrics;
    let p = &r.pointing;
    format!(
        "{e},{i},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{wall_s:.3}",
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

/// Runs `dualspin sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let scenario = load(args.run.scenario.as_deref())?;
    let e_values = match &args.e {
        Some(s) => parse_range("--e", s)?,
        None => vec![scenario.orbit.e],
    };
    let i_values = match &args.i_deg {
        Some(s) => parse_range("--i-deg", s)?,
        None => vec![scenario.orbit.i_deg],
    };
    let cases = grid(&e_values, &i_values);
    // Build every case first, so a bad argument fails before any work.
    let built = cases
        .iter()
        .map(|&(e, i)| build_case(&args.run, &scenario, e, i))
        .collect::<Result<Vec<_>>>()?;
    let planned = built
        .iter()
        .map(|c| sample_count(&c.config))
        .collect::<Result<Vec<_>, _>>()?;
    let bar = progress_bar(planned.iter().sum(), built.len());
    let finished = AtomicU64::new(0);
    let results = run_parallel(&built, |k, case| {
        let t0 = Instant::now();
        // Samples of this case already counted on the bar.
        let counted = AtomicU64::new(0);
        let progress = |index: u64| {
            if let Some(b) = &bar {
                let before = counted.swap(index, Ordering::Relaxed);
                b.inc(index.saturating_sub(before));
            }
        };
        let r = run_with_metrics(
            &case.closed_loop,
            &case.orbit,
            &case.config,
            None,
            &progress,
        );
        if let Some(b) = &bar {
            b.inc(planned[k].saturating_sub(counted.load(Ordering::Relaxed)));
            let done = finished.fetch_add(1, Ordering::Relaxed) + 1;
            b.set_message(format!("{done}/{} cases", built.len()));
        }
        r.map(|r| (r, t0.elapsed().as_secs_f64()))
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let mut text = String::from(COLUMNS);
    text.push('\n');
    for ((e, i), r) in cases.iter().zip(results) {
        let (report, wall) = r.map_err(|err| anyhow!("case e = {e}, i = {i} deg: {err}"))?;
        text += &row(*e, *i, &report, wall);
        text.push('\n');
    }
    match &args.out {
        Some(path) => {
            std::fs::write(path, text).with_context(|| format!("--out {}", path.display()))?
        }
        None => std::io::stdout().write_all(text.as_bytes())?,
    }
    Ok(())
}

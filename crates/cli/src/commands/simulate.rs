//! `dualspin simulate`: one closed-loop run ([`sim::Study`]); metrics as a table or JSON,
//! optional CSV. With `--model nonlinear` the nonlinear run is shown beside its linear twin (the
//! same loop on the physical model).
//!
//! The study validates every argument; its errors name the flag (`--e`, `--duration`, …) and
//! exit with code 2 (see `main.rs`).

use crate::args::SimulateArgs;
use crate::commands::{load, study_error};
use crate::output::num;
use crate::output::outln;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use sim::closed_loop::report::RunReport;
use sim::metrics::AngleMetrics;
use sim::nonlinear::report::NonlinearReport;
use sim::{Study, StudyResult};
use std::io::IsTerminal;

/// A progress bar on stderr when it is a terminal and the run is long, else nothing.
pub fn progress_bar(samples: u64) -> Option<ProgressBar> {
    if !std::io::stderr().is_terminal() || samples < 1_000_000 {
        return None;
    }
    let bar = ProgressBar::new(samples);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {percent}% eta {eta}")
            .expect("the template is valid"),
    );
    Some(bar)
}

/// Runs `dualspin simulate`.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let scenario = load(args.run.scenario.as_deref())?;
    if args.orbit.is_some() || args.fault.is_some() {
        anyhow::bail!("--orbit and --fault: only with --system (the complete system's evaluation)");
    }
    let loop_id = args.run.loop_id();
    let study = Study::new(&scenario, loop_id, &args.run.overrides(args.e, args.i_deg))
        .map_err(study_error)?;
    if let Some(svg) = &args.svg {
        crate::commands::refuse_input_as_output("--svg", svg, &args.run.input_files())?;
    }
    let mut csv = match &args.csv {
        Some(path) => Some({
            crate::commands::refuse_input_as_output("--csv", path, &args.run.input_files())?;
            study
                .csv_writer(path)
                .with_context(|| format!("--csv {}", path.display()))?
        }),
        None => None,
    };
    let bar = progress_bar(study.samples());
    let result = study.run(csv.as_mut(), &|k| {
        if let Some(b) = &bar {
            b.set_position(k);
        }
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let result = result.map_err(study_error)?;
    if let Some(w) = csv {
        w.finish().context("--csv")?;
    }
    if let Some(path) = &args.svg {
        write_svg(&study, &result, path)?;
    }
    if args.json {
        crate::output::print_json(&result)?;
        return Ok(());
    }
    match &result {
        StudyResult::Linear(report) => print_linear(report),
        StudyResult::Nonlinear { nonlinear, linear } => print_nonlinear(&study, nonlinear, linear),
    }
}

/// The figure of the run's angles (`report::content::runs_view`), written atomically.
fn write_svg(study: &Study, result: &StudyResult, path: &std::path::Path) -> Result<()> {
    let rec = study.record().map_err(study_error)?;
    let (angles, diverged, what) = match (&rec.nonlinear, result) {
        (Some((nl, deg)), _) => (deg.as_slice(), nl.diverged, "nonlinear model".to_string()),
        (None, r) => (
            rec.linear.angles_deg.as_slice(),
            r.linear().diverged,
            format!("{} model", study.model()),
        ),
    };
    let title = format!(
        "{} loop, {what}, e = {}, i = {} deg",
        study.loop_id(),
        study.e(),
        study.i_deg()
    );
    let fig =
        report::content::runs_view::run_angles_plot(&title, &rec.linear.t_s, angles, diverged);
    sim::output::write_file(path, &fig.to_svg()?)
        .with_context(|| format!("--svg {}", path.display()))?;
    Ok(())
}

fn print_linear(report: &RunReport) -> Result<()> {
    let h = &report.header;
    outln!(
        "dualspin simulate: {} loop on the {} model ({} frame), e = {}, i = {} deg, {} s at dt {} s, input {}",
        h.loop_name,
        h.model,
        h.frame,
        h.e,
        h.i_deg,
        h.duration_s,
        h.dt_s,
        h.input
    );
    let i = &report.integrator;
    outln!(
        "integrator {}{}: {} samples, {} steps, {} evaluations{}",
        i.method,
        i.rtol
            .map(|r| format!(" (rtol {r:e}, atol {:e})", i.atol.unwrap_or(0.0)))
            .unwrap_or_default(),
        report.samples,
        i.n_steps,
        i.n_rhs,
        report
            .failure
            .as_ref()
            .map(|f| format!("; stopped early: {f}"))
            .unwrap_or_default()
    );
    outln!("\n{:>10} {}", "", metrics_header());
    for (name, m) in [
        ("phi_S", &report.angles.phi),
        ("theta_S", &report.angles.theta),
        ("psi_S", &report.angles.psi),
    ] {
        let mark = if name == h.angle { "*" } else { " " };
        outln!("{mark}{name:>9} {}", metrics_row(m));
    }
    let p = &report.pointing;
    outln!(
        "\npointing (budget {} deg; roll = N-S, pitch = E-W, yaw is not a pointing error): N-S max {} deg ({} after transient), E-W max {} deg ({} after transient): {}",
        p.budget_deg,
        num(p.ns_max_abs_deg),
        num(p.ns_after_transient_max_abs_deg),
        num(p.ew_max_abs_deg),
        num(p.ew_after_transient_max_abs_deg),
        if p.within_budget_after_transient {
            "within budget after the transient"
        } else {
            "OUTSIDE budget after the transient"
        }
    );
    outln!("diverged: {}", report.diverged);
    Ok(())
}

fn print_nonlinear(study: &Study, nl: &NonlinearReport, linear: &RunReport) -> Result<()> {
    outln!(
        "dualspin simulate: {} loop on the nonlinear model ({} frame), e = {}, i = {} deg, {} s at dt {} s, input {}",
        nl.loop_name,
        study.frame(),
        nl.e,
        nl.i_deg,
        nl.duration_s,
        nl.dt_s,
        nl.input
    );
    outln!(
        "integrator {}: {} steps, {} evaluations; linear twin: physical model, {} steps",
        nl.integrator.describe(),
        nl.n_steps,
        nl.n_rhs,
        linear.integrator.n_steps
    );
    match &nl.nutation {
        Some(f) => outln!(
            "nutation (fit to p): {} rad/s, amplitude rate {} 1/s; nutation angle max {} deg, final {} deg",
            num(f.frequency_rad_s),
            num(f.decay_rate_per_s),
            num(nl.nutation_angle_max_deg),
            num(nl.nutation_angle_final_deg)
        ),
        None => outln!(
            "nutation: no oscillation to fit; nutation angle max {} deg, final {} deg",
            num(nl.nutation_angle_max_deg),
            num(nl.nutation_angle_final_deg)
        ),
    }
    outln!(
        "\n{:>8} {:>10} {:>12} {:>10} {:>10} {:>12} {:>12} {:>12}",
        "angle",
        "model",
        "peak_deg",
        "t_2pct_s",
        "t_1/e_s",
        "lp_min_deg",
        "lp_max_deg",
        "final_deg"
    );
    for (name, a, b) in [
        ("phi_S", &nl.angles.phi, &linear.angles.phi),
        ("theta_S", &nl.angles.theta, &linear.angles.theta),
        ("psi_S", &nl.angles.psi, &linear.angles.psi),
    ] {
        outln!("{name:>8} {:>10} {}", "nonlinear", short_row(a));
        outln!("{:>8} {:>10} {}", "", "linear", short_row(b));
    }
    outln!(
        "\npointing after the transient (nonlinear): N-S {} deg, E-W {} deg (budget {} deg); diverged: nonlinear {}, linear {}",
        num(nl.pointing.ns_after_transient_max_abs_deg),
        num(nl.pointing.ew_after_transient_max_abs_deg),
        nl.pointing.budget_deg,
        nl.diverged,
        linear.diverged
    );
    Ok(())
}

fn short_row(m: &AngleMetrics) -> String {
    format!(
        "{:>12} {:>10} {:>10} {:>12} {:>12} {:>12}",
        num(m.peak_deg),
        opt(m.damping_time_2pct_s),
        opt(m.damping_time_1e_s),
        num(m.long_period_min_deg),
        num(m.long_period_max_deg),
        num(m.final_deg)
    )
}

fn metrics_header() -> String {
    format!(
        "{:>12} {:>10} {:>10} {:>10} {:>12} {:>12} {:>12} {:>12} {:>5}",
        "peak_deg",
        "t_peak_s",
        "t_2pct_s",
        "t_1/e_s",
        "lp_min_deg",
        "lp_max_deg",
        "final_deg",
        "max_abs_deg",
        "div"
    )
}

fn opt(v: Option<f64>) -> String {
    v.map_or("-".into(), num)
}

fn metrics_row(m: &AngleMetrics) -> String {
    format!(
        "{:>12} {:>10} {:>10} {:>10} {:>12} {:>12} {:>12} {:>12} {:>5}",
        num(m.peak_deg),
        num(m.peak_time_s),
        opt(m.damping_time_2pct_s),
        opt(m.damping_time_1e_s),
        num(m.long_period_min_deg),
        num(m.long_period_max_deg),
        num(m.final_deg),
        num(m.max_abs_deg),
        m.diverged
    )
}

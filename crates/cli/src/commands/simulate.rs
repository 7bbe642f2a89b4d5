//! `dualspin simulate`: one closed-loop run; metrics as a table or JSON, optional CSV.
//!
//! Every argument is validated here with a message that names it (`--e`, `--duration`, …);
//! errors exit with code 2 (see `main.rs`).

use crate::args::{RunArgs, SimulateArgs};
use crate::commands::load;
use crate::output::num;
use anyhow::{Context, Result, anyhow, bail};
use model::timevarying::{PaperTimeVarying, PhysicalTimeVarying, ReferenceFrame};
use indicatif::{ProgressBar, ProgressStyle};
use orbit::{AnomalyAtEpoch, Orbit};
use scenario::{InputSpec, Scenario};
use sim::closed_loop::report::{csv_columns, header, header_lines, run_with_metrics};
use sim::closed_loop::run::sample_count;
use sim::closed_loop::{AttitudeModel, ClosedLoop, InitialState, Integrator, RunConfig};
use sim::input::ReferenceInput;
use sim::metrics::AngleMetrics;
use sim::output::CsvWriter;
use std::io::IsTerminal;
use std::path::Path;

/// A fully built case: the loop, the orbit and the run settings.
pub struct Case {
    /// The closed loop.
    pub closed_loop: ClosedLoop,
    /// The orbit.
    pub orbit: Orbit,
    /// The run settings.
    pub config: RunConfig,
    /// The inclination as the user gave it, deg: shown in headers and JSON (the orbit holds
    /// radians, whose conversion back would print 30° as 29.999999999999996).
    pub i_deg: f64,
}

fn positive(flag: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        bail!("{flag}: expected a positive number, found {v}")
    }
}

/// The reference input from `--input`, `--amplitude`, `--width` and the scenario's defaults.
pub fn reference_input(args: &RunArgs, scenario: &Scenario) -> Result<ReferenceInput> {
    let (def_amp, def_width) = match scenario.simulation.input {
        InputSpec::Impulse { area_v_s } => (area_v_s, 1.0),
        InputSpec::Step { amplitude_v } => (amplitude_v, 1.0),
        InputSpec::Doublet {
            amplitude_v,
            width_s,
        } => (amplitude_v, width_s),
        InputSpec::None => (1.0, 1.0),
    };
    let amp = args.amplitude.unwrap_or(def_amp);
    if !amp.is_finite() {
        bail!("--amplitude: expected a finite number, found {amp}");
    }
    let width = positive("--width", args.width.unwrap_or(def_width))?;
    let kind = match &args.input {
        None => match scenario.simulation.input {
            InputSpec::None => "none",
            InputSpec::Impulse { .. } => "impulse",
            InputSpec::Step { .. } => "step",
            InputSpec::Doublet { .. } => "doublet",
        },
        Some(s) => s.as_str(),
    };
    Ok(match kind {
        "none" => ReferenceInput::None,
        "impulse" => ReferenceInput::Impulse { area_v_s: amp },
        "step" => ReferenceInput::Step { amplitude_v: amp },
        "doublet" => ReferenceInput::Doublet {
            amplitude_v: amp,
            width_s: width,
        },
        file => ReferenceInput::from_csv_file(Path::new(file)).with_context(|| {
            format!("--input {file}: not doublet|impulse|step|none, and not a readable `t,value` CSV file")
        })?,
    })
}

/// Builds the case for eccentricity `e` and inclination `i_deg`.
pub fn build_case(args: &RunArgs, scenario: &Scenario, e: f64, i_deg: f64) -> Result<Case> {
    let o = &scenario.orbit;
    if !(e.is_finite() && (0.0..1.0).contains(&e)) {
        bail!("--e: eccentricity must satisfy 0 <= e < 1, found {e}");
    }
    if !(i_deg.is_finite() && (0.0..=180.0).contains(&i_deg)) {
        bail!("--i-deg: inclination must be in [0, 180] deg, found {i_deg}");
    }
    let orbit = Orbit::from_period(
        o.period_s,
        e,
        i_deg.to_radians(),
        o.raan_deg.to_radians(),
        o.argp_deg.to_radians(),
        AnomalyAtEpoch::Mean(o.mean_anomaly_deg.to_radians()),
    )
    .map_err(|err| anyhow!("--e/--i-deg: {err}"))?;
    let spec = scenario.loops.get(&args.loop_name).ok_or_else(|| {
        anyhow!(
            "--loop: unknown loop `{}` (valid: {})",
            args.loop_name,
            scenario::Loops::NAMES.join(", ")
        )
    })?;
    let n0 = orbit.mean_motion_rad_s();
    let mu = orbit.mu_km3_s2();
    let elements = scenario.spacecraft.paper_elements;
    let model = match args.model.as_str() {
        "paper" | "paper_eq6" => AttitudeModel::Paper(PaperTimeVarying::new(&elements, n0, mu)?),
        "paper_eq2" => AttitudeModel::Paper(PaperTimeVarying::new(
            &elements.without_gravity_gradient(),
            n0,
            mu,
        )?),
        "physical" => {
            let frame = match args.frame.as_str() {
                "equatorial" => ReferenceFrame::Equatorial,
                "lvlh" => ReferenceFrame::Lvlh,
                other => bail!("--frame: unknown frame `{other}` (valid: equatorial, lvlh)"),
            };
            AttitudeModel::Physical(PhysicalTimeVarying::new(
                &scenario.spacecraft.physical,
                frame,
            )?)
        }
        other => bail!("--model: unknown model `{other}` (valid: paper, paper_eq2, physical)"),
    };
    let closed_loop = ClosedLoop::new(
        &args.loop_name,
        model,
        spec.sensed,
        spec.compensator.clone(),
        spec.feedback,
    )?;
    let duration_s = match (args.duration, args.orbits) {
        (Some(d), _) => positive("--duration", d)?,
        (None, Some(n)) => positive("--orbits", n)? * orbit.period_s(),
        (None, None) => scenario.simulation.duration_s,
    };
    let dt_s = positive("--dt", args.dt.unwrap_or(scenario.simulation.dt_s))?;
    if dt_s > duration_s {
        bail!("--dt: the output step {dt_s} s exceeds the duration {duration_s} s");
    }
    let integrator = match args.integrator.as_str() {
        "auto" => Integrator::Auto,
        "exact" => Integrator::Exact,
        "dop853" => Integrator::Dop853 {
            rtol: positive("--rtol", args.rtol)?,
            atol: positive("--atol", args.atol)?,
        },
        "magnus4" => Integrator::Magnus4 {
            step_s: positive("--magnus-step", args.magnus_step)?,
        },
        other => {
            bail!(
                "--integrator: unknown integrator `{other}` (valid: auto, exact, dop853, magnus4)"
            )
        }
    };
    let initial = match args.initial.as_str() {
        "equilibrium" => InitialState::Equilibrium,
        "zero" => InitialState::Zero,
        other => bail!("--initial: unknown initial state `{other}` (valid: equilibrium, zero)"),
    };
    let config = RunConfig {
        duration_s,
        dt_s,
        input: reference_input(args, scenario)?,
        integrator,
        initial,
    };
    sample_count(&config)?;
    Ok(Case {
        closed_loop,
        orbit,
        config,
        i_deg,
    })
}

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
    if args.run.model == "nonlinear" {
        return super::simulate_nonlinear::run(args, &scenario);
    }
    let e = args.e.unwrap_or(scenario.orbit.e);
    let i_deg = args.i_deg.unwrap_or(scenario.orbit.i_deg);
    let case = build_case(&args.run, &scenario, e, i_deg)?;
    let mut csv = match &args.csv {
        Some(path) => {
            let mut h = header(&case.closed_loop, &case.orbit, &case.config);
            h.i_deg = case.i_deg;
            Some(
                CsvWriter::create(
                    path,
                    &header_lines(&h, &case.config.integrator),
                    &csv_columns(&case.closed_loop),
                )
                .with_context(|| format!("--csv {}", path.display()))?,
            )
        }
        None => None,
    };
    let bar = progress_bar(sample_count(&case.config)?);
    let mut report = run_with_metrics(
        &case.closed_loop,
        &case.orbit,
        &case.config,
        csv.as_mut(),
        &|k| {
            if let Some(b) = &bar {
                b.set_position(k);
            }
        },
    )?;
    report.header.i_deg = case.i_deg;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if let Some(w) = csv {
        w.finish().context("--csv")?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        let h = &report.header;
        println!(
            "dualspin simulate: {} loop on the {} model ({:?} frame), e = {}, i = {} deg, {} s at dt {} s, input {}",
            h.loop_name, h.model, h.frame, h.e, h.i_deg, h.duration_s, h.dt_s, h.input
        );
        let i = &report.integrator;
        println!(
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
        println!("\n{:>10} {}", "", metrics_header());
        for (name, m) in [
            ("phi_S", &report.angles.phi),
            ("theta_S", &report.angles.theta),
            ("psi_S", &report.angles.psi),
        ] {
            let mark = if name == h.angle { "*" } else { " " };
            println!("{mark}{name:>9} {}", metrics_row(m));
        }
        let p = &report.pointing;
        println!(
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
        println!("diverged: {}", report.diverged);
    }
    Ok(())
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

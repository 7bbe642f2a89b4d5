//! `dualspin simulate --model nonlinear`: the scenario's loop closed on the nonlinear plant
//! (model::nonlinear, sim::nonlinear), side by side with the same loop on the time-varying
//! linear physical model.
//!
//! Settings shared with the linear runs: `--loop`, `--e`, `--i-deg`, `--frame`, `--duration` /
//! `--orbits`, `--dt` (output step), `--input`, `--amplitude`, `--width`, `--initial`
//! (equilibrium: the linear twin's closed-loop equilibrium [x, x_C], which balances the roll
//! bias; zero: the nominal), `--scenario`. `--integrator`: auto (DOP853 at rtol 1e-12, atol 1e-14),
//! dop853 (with `--rtol`, `--atol`) or rk4 (fixed step min(`--dt`, 0.01 s)).
//! `--csv` writes the nonlinear time series.

use super::simulate::{build_case, reference_input};
use crate::args::{RunArgs, SimulateArgs};
use crate::output::num;
use anyhow::{Context, Result, anyhow, bail};
use model::nonlinear::{EulerSequence, NonlinearModel, StabilityFrame};
use orbit::{AnomalyAtEpoch, Orbit};
use scenario::Scenario;
use sim::closed_loop::report::run_with_metrics;
use sim::metrics::AngleMetrics;
use sim::nonlinear::report::run_nonlinear_report;
use sim::nonlinear::{NonlinearIntegrator, NonlinearRun, NonlinearSetup};
use std::io::Write;

/// Runs the nonlinear case and its linear twin.
pub fn run(args: &SimulateArgs, scenario: &Scenario) -> Result<()> {
    let r = &args.run;
    let e = args.e.unwrap_or(scenario.orbit.e);
    let i_deg = args.i_deg.unwrap_or(scenario.orbit.i_deg);
    // The linear twin: the same case on the physical (consistent, time-varying) model. Building
    // it first validates every shared argument with the linear runs' messages.
    let linear_args = RunArgs {
        model: "physical".into(),
        ..r.clone()
    };
    let case = build_case(&linear_args, scenario, e, i_deg)?;
    let o = &scenario.orbit;
    let orbit = Orbit::from_period(
        o.period_s,
        e,
        i_deg.to_radians(),
        o.raan_deg.to_radians(),
        o.argp_deg.to_radians(),
        AnomalyAtEpoch::Mean(o.mean_anomaly_deg.to_radians()),
    )
    .map_err(|err| anyhow!("--e/--i-deg: {err}"))?;
    let frame = match r.frame.as_str() {
        "equatorial" => StabilityFrame::Equatorial,
        "lvlh" => StabilityFrame::Lvlh,
        other => bail!("--frame: unknown frame `{other}` (valid: equatorial, lvlh)"),
    };
    let params = &scenario.spacecraft.physical;
    let setup = NonlinearSetup {
        model: NonlinearModel::from_params(params).context("nonlinear model")?,
        orbit,
        frame,
        sequence: EulerSequence::Euler321,
    };
    let lp = scenario
        .loop_named(&r.loop_name)
        .with_context(|| format!("--loop {}", r.loop_name))?;
    let integrator = match r.integrator.as_str() {
        "auto" => NonlinearIntegrator::default(),
        "dop853" => NonlinearIntegrator::Dop853 {
            rtol: r.rtol,
            atol: r.atol,
        },
        "rk4" => NonlinearIntegrator::Rk4 {
            step_s: case.config.dt_s.min(0.01),
        },
        other => bail!(
            "--integrator: `{other}` is not available with --model nonlinear (valid: auto, dop853, rk4)"
        ),
    };
    // The same initial state as the linear twin: its closed-loop equilibrium [x, x_C] (which
    // balances the roll bias) or zero.
    let z0 = match r.initial.as_str() {
        "zero" => Vec::new(),
        _ => case.closed_loop.equilibrium().unwrap_or_default(),
    };
    let n = model::states::CONSISTENT_STATES;
    let mut x0 = model::consistent::ConsistentVector::zeros();
    for (k, v) in z0.iter().take(n).enumerate() {
        x0[k] = *v;
    }
    let xc0 = z0.get(n..).unwrap_or(&[]);
    let run = NonlinearRun {
        duration_s: case.config.duration_s,
        integrator,
        output_step_s: case.config.dt_s,
    };
    let input = reference_input(r, scenario)?;
    let (mut nl, traj) = run_nonlinear_report(&setup, Some(&lp), &input, &x0, xc0, &run)?;
    let mut linear = run_with_metrics(&case.closed_loop, &case.orbit, &case.config, None, &|_| {})?;
    // The user's degrees, not their round trip through radians.
    nl.i_deg = i_deg;
    linear.header.i_deg = i_deg;
    if let Some(path) = &args.csv {
        let mut f = std::io::BufWriter::new(
            std::fs::File::create(path).with_context(|| format!("--csv {}", path.display()))?,
        );
        writeln!(
            f,
            "# dualspin nonlinear simulation: loop {}, e = {e}, i = {i_deg} deg, {}",
            nl.loop_name, nl.input
        )?;
        writeln!(
            f,
            "t_s,p_rad_s,q_rad_s,r_rad_s,phi_deg,theta_deg,psi_deg,delta_omega_rad_s,nutation_deg,delta_e_v"
        )?;
        for k in 0..traj.t_s.len() {
            let s = &traj.states[k];
            writeln!(
                f,
                "{},{},{},{},{},{},{},{},{},{}",
                traj.t_s[k],
                s[0],
                s[1],
                s[2],
                s[3].to_degrees(),
                s[4].to_degrees(),
                s[5].to_degrees(),
                s[6],
                traj.nutation_rad[k].to_degrees(),
                traj.delta_e_v[k]
            )?;
        }
        f.flush()
            .with_context(|| format!("--csv {}", path.display()))?;
    }
    if args.json {
        let doc = serde_json::json!({ "nonlinear": nl, "linear": linear });
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    println!(
        "dualspin simulate: {} loop on the nonlinear model ({:?} frame), e = {e}, i = {i_deg} deg, {} s at dt {} s, input {}",
        nl.loop_name, frame, nl.duration_s, nl.dt_s, nl.input
    );
    println!(
        "integrator {:?}: {} steps, {} evaluations; linear twin: physical model, {} steps",
        nl.integrator, nl.n_steps, nl.n_rhs, linear.integrator.n_steps
    );
    match &nl.nutation {
        Some(f) => println!(
            "nutation (fit to p): {} rad/s, amplitude rate {} 1/s; nutation angle max {} deg, final {} deg",
            num(f.frequency_rad_s),
            num(f.decay_rate_per_s),
            num(nl.nutation_angle_max_deg),
            num(nl.nutation_angle_final_deg)
        ),
        None => println!(
            "nutation: no oscillation to fit; nutation angle max {} deg, final {} deg",
            num(nl.nutation_angle_max_deg),
            num(nl.nutation_angle_final_deg)
        ),
    }
    println!(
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
        println!("{name:>8} {:>10} {}", "nonlinear", row(a));
        println!("{:>8} {:>10} {}", "", "linear", row(b));
    }
    println!(
        "\npointing after the transient (nonlinear): N-S {} deg, E-W {} deg (budget {} deg); diverged: nonlinear {}, linear {}",
        num(nl.pointing.ns_after_transient_max_abs_deg),
        num(nl.pointing.ew_after_transient_max_abs_deg),
        nl.pointing.budget_deg,
        nl.diverged,
        linear.diverged
    );
    Ok(())
}

fn row(m: &AngleMetrics) -> String {
    let opt = |v: Option<f64>| v.map_or("-".into(), num);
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

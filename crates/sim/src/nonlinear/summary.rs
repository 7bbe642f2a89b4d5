//! A nonlinear closed-loop run measured on the fly, with no trajectory kept: what one case of a
//! Monte Carlo campaign records.
//!
//! The samples stream through [`AngleTracker`]s ([`crate::metrics`]: turning points only) for
//! φ, θ, ψ and for the roll rate p, whose oscillation is the nutation:
//! * pointing: N–S = φ, E–W = θ, largest |angle| after each angle's transient, and within the
//!   budget [`crate::metrics::POINTING_BUDGET_DEG`] ([`Pointing`]);
//! * nutation damping time: the 1/e envelope decay time of p from its peak (for
//!   p = e^(−σt) sin ωt exactly 1/σ; `None` if the run ends before the envelope falls that far);
//! * peak voltage max |δe|, V; the largest nutation angle, deg;
//! * divergence: any of φ, θ, ψ diverged by the metrics' rules.
//!
//! Memory: the trackers' turning points, two per nutation period per signal (about 16 bytes
//! each: 0.2 MB per orbit of the paper's vehicle), nothing per sample.

use super::plant::NonlinearSetup;
use super::run::{NonlinearRun, NonlinearSample, NonlinearStart, simulate_nonlinear_streaming};
use super::sensor::Sensor;
use crate::SimError;
use crate::metrics::{AngleTracker, MetricsConfig, Pointing};
use design::Loop;
use model::states::{P, PHI, PSI, THETA};
use scenario::ReferenceInput;
use serde::Serialize;

/// What a streamed nonlinear run measured (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NonlinearSummary {
    /// Pointing errors (roll → N–S, pitch → E–W).
    pub pointing: Pointing,
    /// 1/e envelope decay time of the nutation (roll rate p) from its peak, s.
    pub nutation_damping_time_s: Option<f64>,
    /// Largest nutation angle, deg.
    pub nutation_angle_max_deg: f64,
    /// Largest |δe|, V.
    pub peak_voltage_v: f64,
    /// Whether φ, θ or ψ diverged.
    pub diverged: bool,
    /// Right-hand-side evaluations.
    pub n_rhs: u64,
}

/// Runs `setup` closed by `lp` from `start` under `input` with the controller reading through
/// `sensor`, and measures it (module docs). An impulse input is applied as the state jump it
/// causes at t = 0⁺, as in [`super::report::run_nonlinear_report`].
pub fn run_nonlinear_summary(
    setup: &NonlinearSetup,
    lp: &Loop,
    input: &ReferenceInput,
    start: &NonlinearStart<'_>,
    sensor: &Sensor,
    run: &NonlinearRun,
) -> Result<NonlinearSummary, SimError> {
    input.validate()?;
    let x0 = super::report::impulse_start(setup, input, start.x0);
    let cfg = MetricsConfig::new(run.duration_s);
    let mut trackers = [
        AngleTracker::new(cfg),
        AngleTracker::new(cfg),
        AngleTracker::new(cfg),
        AngleTracker::new(cfg),
    ];
    let (mut nut_max, mut volt_max) = (0.0f64, 0.0f64);
    let stats = simulate_nonlinear_streaming(
        setup,
        Some(lp),
        |t| input.value_at(t),
        &NonlinearStart {
            x0: &x0,
            xc0: start.xc0,
        },
        sensor,
        run,
        |s: &NonlinearSample| {
            for (tr, idx) in trackers.iter_mut().zip([PHI, THETA, PSI, P]) {
                tr.push(s.t_s, s.state[idx].to_degrees());
            }
            nut_max = nut_max.max(s.nutation_rad);
            volt_max = volt_max.max(s.delta_e_v.abs());
        },
    )?;
    let [phi, theta, psi, p] = trackers.map(|t| t.finish());
    Ok(NonlinearSummary {
        pointing: Pointing::from_metrics(&phi, &theta),
        nutation_damping_time_s: p.damping_time_1e_s,
        nutation_angle_max_deg: nut_max.to_degrees(),
        peak_voltage_v: volt_max,
        diverged: phi.diverged || theta.diverged || psi.diverged,
        n_rhs: stats.n_rhs,
    })
}

//! A run with its metrics and optional CSV output: what `dualspin simulate` and `sweep` do.
//!
//! The metrics are taken on the loop's attitude angle, chosen by the sensed state: p or φ
//! feedback → φ_S (lateral), q or θ → θ_S (longitudinal), r or ψ → ψ_S (directional). All three
//! angles are tracked, so the pointing errors (roll → N–S, pitch → E–W; yaw is not one) and the
//! divergence of any angle come from every run.
//!
//! # Metric resolution
//! The metrics do not depend on the output step: they are taken on a grid of step
//! `dt / m` with `m = ⌈dt / h⌉`, `h = 0.3 / ω_max` and ω_max the largest |λ| of the nominal
//! closed loop, so the fastest mode is sampled at least 2π/0.3 ≈ 21 times per period (a sampled
//! peak within 1 − cos(π/21) = 1.1 % of the true one), while the CSV keeps one row per output
//! step. The fine grid is capped at [`MAX_METRIC_SAMPLES`] samples per run (then `m` is smaller
//! and [`RunReport::metrics_step_s`] says which step was used). At the default 0.01 s output
//! step every loop here has m = 1 (ω_max ≤ 26 rad/s).

use super::modal::{Basis, run_exact_blocks};
use super::run::{exact_info, initial_state, resolve_integrator, sample_count};
use super::{ClosedLoop, Integrator, RunConfig, RunInfo, Sample, simulate_while};
use crate::SimError;
use crate::metrics::{AngleMetrics, AngleTracker, MetricsConfig, Pointing};
use crate::output::CsvWriter;
use design::SensedState;
use lti::FeedbackSign;
use model::ModelId;
use model::states::{PHI, PSI, THETA};
use model::timevarying::TimeVaryingModel;
use orbit::Orbit;
use serde::Serialize;
use std::ops::ControlFlow;

/// What a run was (recorded in every output).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunHeader {
    /// The plant model.
    pub model: ModelId,
    /// Reference frame of the angles.
    pub frame: model::timevarying::ReferenceFrame,
    /// Loop name.
    pub loop_name: String,
    /// Sensed state.
    pub sensed: SensedState,
    /// Feedback sign.
    pub feedback: FeedbackSign,
    /// Compensator gain.
    pub gain: f64,
    /// The angle the metrics are taken on.
    pub angle: &'static str,
    /// Eccentricity.
    pub e: f64,
    /// Inclination, deg.
    pub i_deg: f64,
    /// Orbital period, s.
    pub period_s: f64,
    /// Input.
    pub input: String,
    /// Duration, s.
    pub duration_s: f64,
    /// Output step, s.
    pub dt_s: f64,
}

/// Metrics of every angle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AllAngles {
    /// Roll φ.
    pub phi: AngleMetrics,
    /// Pitch θ.
    pub theta: AngleMetrics,
    /// Yaw ψ.
    pub psi: AngleMetrics,
}

/// Largest number of samples the metrics grid of one run may have (module docs).
pub const MAX_METRIC_SAMPLES: f64 = 2e8;

/// Largest metric step relative to the fastest mode's time scale 1/ω_max (module docs), rad.
const METRIC_STEP_RAD: f64 = 0.3;

/// The number of metric samples per output step for `cl` at `cfg` (module docs).
pub fn metric_substeps(cl: &ClosedLoop, cfg: &RunConfig) -> u64 {
    let wanted = match cfg.metrics_step_s {
        Some(step_s) => (cfg.dt_s / step_s - 1e-9).ceil().max(1.0),
        None => {
            let omega_max = cl
                .nominal()
                .poles()
                .map(|p| p.iter().fold(0.0f64, |a, z| a.max(z.norm())))
                .unwrap_or(0.0);
            if !(omega_max.is_finite() && omega_max > 0.0) {
                return 1;
            }
            (cfg.dt_s * omega_max / METRIC_STEP_RAD).ceil().max(1.0)
        }
    };
    let outputs = (cfg.duration_s / cfg.dt_s).floor() + 1.0;
    let allowed = (MAX_METRIC_SAMPLES / outputs).floor().max(1.0);
    wanted.min(allowed) as u64
}

/// A finished run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    /// What was run.
    pub header: RunHeader,
    /// Metrics of the loop's angle.
    pub metrics: AngleMetrics,
    /// Whether the run diverged: any of the three angles diverged ([`AngleMetrics::diverged`];
    /// a loop can hold its own angle while another runs away) or the integration failed.
    pub diverged: bool,
    /// Samples emitted (output rows).
    pub samples: u64,
    /// Step of the grid the metrics were taken on, s (module docs, "Metric resolution").
    pub metrics_step_s: f64,
    /// The integrator and its work.
    pub integrator: super::IntegratorInfo,
    /// Why the run ended early, if it did.
    pub failure: Option<String>,
    /// Pointing errors.
    pub pointing: Pointing,
    /// Metrics of all three angles.
    pub angles: AllAngles,
}

/// The state index and name of the angle a loop's metrics use.
pub fn loop_angle(sensed: SensedState) -> (usize, &'static str) {
    match sensed {
        SensedState::P | SensedState::Phi => (PHI, "phi_S"),
        SensedState::Q | SensedState::Theta => (THETA, "theta_S"),
        SensedState::R | SensedState::Psi => (PSI, "psi_S"),
    }
}

/// CSV column names for `cl`.
pub fn csv_columns(cl: &ClosedLoop) -> Vec<String> {
    let mut c: Vec<String> = [
        "t_s",
        "p_rad_s",
        "q_rad_s",
        "r_rad_s",
        "phi_deg",
        "theta_deg",
        "psi_deg",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if cl.n_plant_states() > 6 {
        c.push("delta_omega_rad_s".into());
    }
    for k in 0..cl.n_states() - cl.n_plant_states() {
        c.push(format!("x_c{}", k + 1));
    }
    c.extend(["delta_e_v", "delta_e_ref_v", "delta_n_rad_s"].map(String::from));
    c
}

/// The header of a run.
pub fn header(cl: &ClosedLoop, orbit: &Orbit, cfg: &RunConfig) -> RunHeader {
    RunHeader {
        model: cl.model().model_id(),
        frame: cl.model().frame(),
        loop_name: cl.name().to_string(),
        sensed: cl.sensed(),
        feedback: cl.feedback(),
        gain: cl.compensator().gain(),
        angle: loop_angle(cl.sensed()).1,
        e: orbit.eccentricity(),
        i_deg: orbit.inclination_rad().to_degrees(),
        period_s: orbit.period_s(),
        input: cfg.input.describe(),
        duration_s: cfg.duration_s,
        dt_s: cfg.dt_s,
    }
}

/// Header lines for a CSV file.
pub fn header_lines(h: &RunHeader, integrator: &super::Integrator) -> Vec<String> {
    vec![
        "dualspin closed-loop simulation".into(),
        format!(
            "model {} (frame {}), loop {} ({}-feedback, {} sign, gain {})",
            h.model, h.frame, h.loop_name, h.sensed, h.feedback, h.gain
        ),
        format!(
            "orbit e = {}, i = {} deg, period {} s",
            h.e, h.i_deg, h.period_s
        ),
        format!(
            "input {}; duration {} s, dt {} s",
            h.input, h.duration_s, h.dt_s
        ),
        format!("integrator {integrator}"),
    ]
}

/// Runs `cl` with metrics on all angles, writing every sample to `csv` if given, and calling
/// `progress(k)` every 2^16 samples. Time-invariant runs go through
/// [`run_exact_with_metrics`] by the dense recurrence in blocks, its settled part by powers
/// of Φ forming only the requested rows (independent products, vectorised over the samples:
/// 4× less CPU than the step-by-step recurrence on the 10-orbit headline run, bench/README.md,
/// issue 16). The modal basis is on request: on the baseline x86-64 build (SSE2, 16 vector
/// registers) its fused kernel spills its lanes and measured slower.
pub fn run_with_metrics(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
    csv: Option<&mut CsvWriter>,
    progress: &dyn Fn(u64),
) -> Result<RunReport, SimError> {
    if resolve_integrator(cl, orbit, cfg)? == Integrator::Exact {
        return run_exact_with_metrics(cl, orbit, cfg, csv, progress, false).map(|(r, _)| r);
    }
    run_with_metrics_while(cl, orbit, cfg, csv, &mut |s| {
        if s.index & 0xffff == 0 {
            progress(s.index);
        }
        ControlFlow::Continue(())
    })
}

/// [`run_with_metrics`] by the per-sample path (every integrator, the time-invariant one too),
/// handing every output sample (at `cfg.dt_s`, after its CSV row) to `observe`, which may stop
/// the run: `ControlFlow::Break` ends it with
/// [`SimError::Cancelled`] (the CSV, if any, is left unfinished for the caller to drop).
pub fn run_with_metrics_while(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
    mut csv: Option<&mut CsvWriter>,
    observe: &mut dyn FnMut(&Sample<'_>) -> ControlFlow<()>,
) -> Result<RunReport, SimError> {
    let mc = MetricsConfig::new(cfg.duration_s);
    let mut trackers = [
        AngleTracker::new(mc),
        AngleTracker::new(mc),
        AngleTracker::new(mc),
    ];
    let np = cl.n_plant_states();
    let mut row = vec![0.0; csv_columns(cl).len()];
    let mut csv_error: Option<SimError> = None;
    // Metrics on the fine grid, one output row every `sub` samples (module docs).
    let sub = metric_substeps(cl, cfg);
    let fine = RunConfig {
        dt_s: cfg.dt_s / sub as f64,
        ..cfg.clone()
    };
    let mut rows = 0u64;
    let mut info: RunInfo = simulate_while(cl, orbit, &fine, |s| {
        let deg = |i: usize| s.z[i].to_degrees();
        trackers[0].push(s.t_s, deg(PHI));
        trackers[1].push(s.t_s, deg(THETA));
        trackers[2].push(s.t_s, deg(PSI));
        if !s.index.is_multiple_of(sub) {
            return ControlFlow::Continue(());
        }
        let s = &Sample {
            index: s.index / sub,
            t_s: (s.index / sub) as f64 * cfg.dt_s,
            ..*s
        };
        rows += 1;
        if let Some(w) = csv.as_deref_mut()
            && csv_error.is_none()
        {
            row[0] = s.t_s;
            for i in 0..s.z.len() {
                row[1 + i] = if (PHI..=PSI).contains(&i) {
                    deg(i)
                } else {
                    s.z[i]
                };
            }
            let m = 1 + s.z.len();
            row[m] = cl.delta_e_v(s.z, s.delta_e_ref_v);
            row[m + 1] = s.delta_e_ref_v;
            row[m + 2] = s.delta_n_rad_s;
            if let Err(e) = w.row(&row) {
                csv_error = Some(e);
            }
        }
        observe(s)
    })?;
    debug_assert!(np <= cl.n_states());
    info.samples = rows;
    info.integrator.output_step_s = cfg.dt_s;
    if let Some(e) = csv_error {
        return Err(e);
    }
    Ok(finish_report(cl, orbit, cfg, fine.dt_s, &trackers, info))
}

/// [`run_with_metrics`] of a time-invariant run by the exact recurrence in blocks
/// ([`super::modal`]): in the modal basis when `modal` and the loop has a well-conditioned one,
/// else densely. The metrics take the three angles only; the other states are formed only
/// for a CSV file. Returns the basis used.
pub fn run_exact_with_metrics(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
    mut csv: Option<&mut CsvWriter>,
    progress: &dyn Fn(u64),
    modal: bool,
) -> Result<(RunReport, Basis), SimError> {
    let mc = MetricsConfig::new(cfg.duration_s);
    let mut trackers = [
        AngleTracker::new(mc),
        AngleTracker::new(mc),
        AngleTracker::new(mc),
    ];
    let sub = metric_substeps(cl, cfg);
    let fine = RunConfig {
        dt_s: cfg.dt_s / sub as f64,
        ..cfg.clone()
    };
    let n_fine = sample_count(&fine)?;
    let z0 = initial_state(cl, &fine)?;
    let n = cl.n_states();
    // Rows: the three angles in degrees (the metrics), then every state for a CSV file.
    let deg = 180.0 / std::f64::consts::PI;
    let mut rows = vec![(PHI, deg), (THETA, deg), (PSI, deg)];
    if csv.is_some() {
        rows.extend((0..n).map(|i| (i, 1.0)));
    }
    let mut row = vec![0.0; csv_columns(cl).len()];
    let mut z = vec![0.0; n];
    let mut csv_error: Option<SimError> = None;
    let mut emitted = 0u64;
    let (stats, basis) = run_exact_blocks(
        cl,
        &z0,
        fine.dt_s,
        n_fine,
        &cfg.input,
        &rows,
        modal,
        |blk| {
            for (tr, r) in trackers.iter_mut().zip(blk.rows) {
                tr.push_block(blk.k0, fine.dt_s, &r[..blk.len]);
            }
            emitted += blk.len as u64;
            let end = blk.k0 + blk.len as u64;
            // progress(index) at every output index that is a multiple of 2^16.
            let step = sub * 0x10000;
            let mut next = blk.k0.div_ceil(step) * step;
            while next < end {
                progress(next / sub);
                next += step;
            }
            let Some(w) = csv.as_deref_mut() else {
                return;
            };
            for i in 0..blk.len {
                let k = blk.k0 + i as u64;
                if !k.is_multiple_of(sub) {
                    continue;
                }
                let index = k / sub;
                if csv_error.is_some() {
                    continue;
                }
                for (s, zs) in z.iter_mut().enumerate() {
                    *zs = blk.rows[3 + s][i];
                }
                row[0] = index as f64 * cfg.dt_s;
                for s in 0..n {
                    row[1 + s] = if (PHI..=PSI).contains(&s) {
                        z[s].to_degrees()
                    } else {
                        z[s]
                    };
                }
                row[1 + n] = cl.delta_e_v(&z, blk.u[i]);
                row[2 + n] = blk.u[i];
                row[3 + n] = 0.0;
                if let Err(e) = w.row(&row) {
                    csv_error = Some(e);
                }
            }
        },
    )?;
    if let Some(e) = csv_error {
        return Err(e);
    }
    let mut info = exact_info(emitted, n_fine, fine.dt_s, &stats);
    info.samples = emitted.div_ceil(sub);
    info.integrator.output_step_s = cfg.dt_s;
    Ok((
        finish_report(cl, orbit, cfg, fine.dt_s, &trackers, info),
        basis,
    ))
}

/// The report of a run from its trackers (φ, θ, ψ) and its work.
fn finish_report(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
    metrics_step_s: f64,
    trackers: &[AngleTracker; 3],
    info: RunInfo,
) -> RunReport {
    let [phi, theta, psi] = [0, 1, 2].map(|j| trackers[j].finish());
    let which = match loop_angle(cl.sensed()).0 {
        PHI => &phi,
        THETA => &theta,
        _ => &psi,
    };
    let metrics = which.clone();
    RunReport {
        header: header(cl, orbit, cfg),
        diverged: phi.diverged || theta.diverged || psi.diverged || info.failure.is_some(),
        metrics,
        samples: info.samples,
        metrics_step_s,
        integrator: info.integrator,
        failure: info.failure,
        pointing: Pointing::from_metrics(&phi, &theta),
        angles: AllAngles { phi, theta, psi },
    }
}

//! A nonlinear run with the same metrics as the linear runs ([`crate::metrics`]): what
//! `dualspin simulate --model nonlinear` reports.
//!
//! The reference input is a [`ReferenceInput`]; an impulse of area A (V·s) is applied as the
//! state jump it causes at t = 0⁺, the rates changed by B_δe·A with B_δe the consistent model's
//! δe column (the motor's torque impulse b·A on the rotor and −b·A on the platform, exact for
//! the nonlinear model too: an impulse leaves the attitude unchanged). Discontinuities of the
//! doublet are stepped over by DOP853's error control (rejections), not hit exactly.

use super::compare::{OscillationFit, OscillationTracker};
use super::plant::NonlinearSetup;
use super::run::{
    NonlinearIntegrator, NonlinearRun, NonlinearSample, NonlinearStart, NonlinearTrajectory,
    simulate_nonlinear_streaming,
};
use super::sensor::Sensor;
use crate::SimError;
use crate::closed_loop::report::AllAngles;
use crate::integrate::Stats;
use crate::metrics::{AngleTracker, MetricsConfig, Pointing};
use design::Loop;
use model::states::{CONSISTENT_STATES, DELTA_E, P, PHI, PSI, THETA};
use model::{ConsistentModel, ModelId};
use nalgebra::SVector;
use scenario::ReferenceInput;
use serde::Serialize;

/// A finished nonlinear run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NonlinearReport {
    /// [`ModelId::Nonlinear`].
    pub model: ModelId,
    /// Loop name ("open loop" without one).
    pub loop_name: String,
    /// Eccentricity.
    pub e: f64,
    /// Inclination, deg.
    pub i_deg: f64,
    /// Input description.
    pub input: String,
    /// Duration, s.
    pub duration_s: f64,
    /// Output step, s.
    pub dt_s: f64,
    /// The integrator.
    pub integrator: NonlinearIntegrator,
    /// Accepted steps.
    pub n_steps: u64,
    /// Right-hand-side evaluations.
    pub n_rhs: u64,
    /// Metrics of all three angles (deg).
    pub angles: AllAngles,
    /// Pointing errors (roll → N–S, pitch → E–W).
    pub pointing: Pointing,
    /// Nutation fitted to the roll rate p (frequency, decay rate).
    pub nutation: Option<OscillationFit>,
    /// Largest nutation angle atan(|H_⊥|/H_y), deg.
    pub nutation_angle_max_deg: f64,
    /// Final nutation angle, deg.
    pub nutation_angle_final_deg: f64,
    /// Whether any angle diverged (|angle| beyond the metrics' limit).
    pub diverged: bool,
}

/// The start `x0` with an impulse input's state jump at t = 0⁺ applied (module docs).
pub(crate) fn impulse_start(
    setup: &NonlinearSetup,
    input: &ReferenceInput,
    x0: &SVector<f64, CONSISTENT_STATES>,
) -> SVector<f64, CONSISTENT_STATES> {
    let b = ConsistentModel::with_angles(setup.model.params(), setup.sequence.into()).b();
    let area = input.impulse_area_v_s();
    let mut start = *x0;
    for i in 0..CONSISTENT_STATES {
        start[i] += b[(i, DELTA_E)] * area;
    }
    start
}

/// Runs `setup` closed by `lp` from the linear-model state `x0` and compensator state `xc0`
/// ([`super::run::simulate_nonlinear_from`]) under `input`, and measures it.
pub fn run_nonlinear_report(
    setup: &NonlinearSetup,
    lp: Option<&Loop>,
    input: &ReferenceInput,
    x0: &SVector<f64, CONSISTENT_STATES>,
    xc0: &[f64],
    run: &NonlinearRun,
) -> Result<(NonlinearReport, NonlinearTrajectory), SimError> {
    run_nonlinear_report_sensed(
        setup,
        lp,
        input,
        &NonlinearStart { x0, xc0 },
        &Sensor::IDEAL,
        run,
    )
}

/// [`run_nonlinear_report`] with the controller reading through `sensor`.
pub fn run_nonlinear_report_sensed(
    setup: &NonlinearSetup,
    lp: Option<&Loop>,
    input: &ReferenceInput,
    start: &NonlinearStart<'_>,
    sensor: &Sensor,
    run: &NonlinearRun,
) -> Result<(NonlinearReport, NonlinearTrajectory), SimError> {
    let mut traj = NonlinearTrajectory {
        t_s: Vec::new(),
        states: Vec::new(),
        nutation_rad: Vec::new(),
        delta_e_v: Vec::new(),
        stats: Stats::default(),
    };
    let (report, stats) = run_nonlinear_measured(setup, lp, input, start, sensor, run, |s| {
        traj.t_s.push(s.t_s);
        traj.states.push(s.state);
        traj.nutation_rad.push(s.nutation_rad);
        traj.delta_e_v.push(s.delta_e_v);
    })?;
    traj.stats = stats;
    Ok((report, traj))
}

/// [`run_nonlinear_report_sensed`] measuring as the samples arrive and handing each to
/// `on_sample` (a CSV writer, say) instead of keeping the trajectory: memory stays constant
/// whatever the run length (the nutation fit keeps only the roll rate's extrema,
/// [`OscillationTracker`]).
pub fn run_nonlinear_measured(
    setup: &NonlinearSetup,
    lp: Option<&Loop>,
    input: &ReferenceInput,
    start: &NonlinearStart<'_>,
    sensor: &Sensor,
    run: &NonlinearRun,
    mut on_sample: impl FnMut(&NonlinearSample),
) -> Result<(NonlinearReport, Stats), SimError> {
    input.validate()?;
    let x0 = impulse_start(setup, input, start.x0);
    let start = NonlinearStart {
        x0: &x0,
        xc0: start.xc0,
    };
    let cfg = MetricsConfig::new(run.duration_s);
    let mut trackers = [
        AngleTracker::new(cfg),
        AngleTracker::new(cfg),
        AngleTracker::new(cfg),
    ];
    let mut nutation = OscillationTracker::default();
    let (mut nut_max, mut nut_final) = (0.0f64, 0.0);
    let stats = simulate_nonlinear_streaming(
        setup,
        lp,
        |t| input.value_at(t),
        &start,
        sensor,
        run,
        |s| {
            for (tr, idx) in trackers.iter_mut().zip([PHI, THETA, PSI]) {
                tr.push(s.t_s, s.state[idx].to_degrees());
            }
            nutation.push(s.t_s, s.state[P]);
            nut_max = nut_max.max(s.nutation_rad);
            nut_final = s.nutation_rad;
            on_sample(s);
        },
    )?;
    let [phi, theta, psi] = trackers.map(|t| t.finish());
    let pointing = Pointing::from_metrics(&phi, &theta);
    let diverged = phi.diverged || theta.diverged || psi.diverged;
    let orbit = &setup.orbit;
    let report = NonlinearReport {
        model: ModelId::Nonlinear,
        loop_name: lp.map_or("open loop".to_string(), |l| l.name().to_string()),
        e: orbit.eccentricity(),
        i_deg: orbit.inclination_rad().to_degrees(),
        input: input.describe(),
        duration_s: run.duration_s,
        dt_s: run.output_step_s,
        integrator: run.integrator,
        n_steps: stats.n_accepted,
        n_rhs: stats.n_rhs,
        nutation: nutation.fit(),
        nutation_angle_max_deg: nut_max.to_degrees(),
        nutation_angle_final_deg: nut_final.to_degrees(),
        angles: AllAngles { phi, theta, psi },
        pointing,
        diverged,
    };
    Ok((report, stats))
}

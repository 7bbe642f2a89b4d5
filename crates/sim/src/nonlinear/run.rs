//! Running the nonlinear closed loop: integrator choice, output sampling, trajectory.
//!
//! Integrators ([`crate::integrate`]):
//! * [`NonlinearIntegrator::Rk4`]: fixed step (docs/physics.md §6 suggests 5–10 ms; the paper's
//!   Simulink runs and Basilisk use fixed steps). Output every `output_step_s` (rounded to a
//!   multiple of the step).
//! * [`NonlinearIntegrator::Dop853`]: Hairer's 8(5,3) pair with error control and dense output
//!   at `output_step_s`; the default (rtol 1e-12, atol 1e-14, see [`NonlinearIntegrator::default`]).
//!
//! Outputs per sample: time, the linear models' state [p q r φ θ ψ δΩ] of the plant
//! ([`model::nonlinear::NonlinearModel::linear_state`]), the nutation angle, δe, and the
//! compensator states are not reported.

use super::controller::RealisedCompensator;
use super::plant::{NonlinearClosedLoop, NonlinearSetup, OrbitCache, plant_state};
use super::sensor::Sensor;
use crate::SimError;
use crate::integrate::{AdaptiveConfig, AdaptiveRk, DOP853, FixedRk, OdeSystem, Output, Stats};
use design::Loop;
use model::nonlinear::NONLINEAR_STATES;
use model::states::CONSISTENT_STATES;
use nalgebra::SVector;
use serde::Serialize;

/// Which integrator a nonlinear run uses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "method")]
pub enum NonlinearIntegrator {
    /// Classical RK4 at a fixed step.
    Rk4 {
        /// Step, s.
        step_s: f64,
    },
    /// DOP853 with error control.
    Dop853 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

impl NonlinearIntegrator {
    /// A short description for output headers (`dop853 (rtol 1e-12, atol 1e-14)`, `rk4 (step 0.01 s)`).
    pub fn describe(&self) -> String {
        match self {
            NonlinearIntegrator::Rk4 { step_s } => format!("rk4 (step {step_s} s)"),
            NonlinearIntegrator::Dop853 { rtol, atol } => {
                format!("dop853 (rtol {rtol:e}, atol {atol:e})")
            }
        }
    }
}

impl Default for NonlinearIntegrator {
    /// DOP853 at rtol 1e-12, atol 1e-14. The attitude lives in the quaternion, whose components
    /// are O(1), so rtol is in effect an *absolute* attitude tolerance per step: at the rtol 1e-10
    /// once suggested (docs/physics.md §6.6, §9) the attitude error of a 200 s run reaches 1e-8
    /// rad (1 % of a 1e-6 rad pitch response, against 3e-12 rad at 1e-12), too much for the 1e-8
    /// rad long-period motions the paper reports. 8th order makes the 100× tighter tolerance cost
    /// only ~1.8× the steps.
    fn default() -> Self {
        NonlinearIntegrator::Dop853 {
            rtol: 1e-12,
            atol: 1e-14,
        }
    }
}

/// Duration, integrator and output spacing of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NonlinearRun {
    /// End time, s (start at t = 0).
    pub duration_s: f64,
    /// The integrator.
    pub integrator: NonlinearIntegrator,
    /// Output spacing, s.
    pub output_step_s: f64,
}

/// A sampled nonlinear trajectory.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NonlinearTrajectory {
    /// Sample times, s.
    pub t_s: Vec<f64>,
    /// [p q r φ θ ψ δΩ] per sample (rad/s, rad).
    pub states: Vec<[f64; CONSISTENT_STATES]>,
    /// Nutation angle atan(|H_⊥|/H_y) per sample, rad.
    pub nutation_rad: Vec<f64>,
    /// Armature-voltage deviation δe per sample, V.
    pub delta_e_v: Vec<f64>,
    /// Work counters.
    #[serde(skip)]
    pub stats: Stats,
}

impl NonlinearTrajectory {
    /// The time series of state `index` ([`model::states`]).
    pub fn series(&self, index: usize) -> Vec<f64> {
        self.states.iter().map(|s| s[index]).collect()
    }
}

/// Simulates `setup` closed by `lp` (`None`: open loop) under reference δe_ref(t) = `reference`,
/// from the linear-model state `x0` ([p q r φ θ ψ δΩ] at t = 0; compensator states 0).
pub fn simulate_nonlinear<F: Fn(f64) -> f64 + Clone>(
    setup: &NonlinearSetup,
    lp: Option<&Loop>,
    reference: F,
    x0: &SVector<f64, CONSISTENT_STATES>,
    run: &NonlinearRun,
) -> Result<NonlinearTrajectory, SimError> {
    simulate_nonlinear_from(setup, lp, reference, x0, &[], run)
}

/// [`simulate_nonlinear`] with initial compensator states `xc0` (the controllable-canonical
/// realisation of [`RealisedCompensator`], as in the linear closed loops' [x, x_C]; missing
/// entries are 0).
pub fn simulate_nonlinear_from<F: Fn(f64) -> f64 + Clone>(
    setup: &NonlinearSetup,
    lp: Option<&Loop>,
    reference: F,
    x0: &SVector<f64, CONSISTENT_STATES>,
    xc0: &[f64],
    run: &NonlinearRun,
) -> Result<NonlinearTrajectory, SimError> {
    simulate_nonlinear_sensed(
        setup,
        lp,
        reference,
        &NonlinearStart { x0, xc0 },
        &Sensor::IDEAL,
        run,
    )
}

/// [`simulate_nonlinear_from`] with the controller reading through `sensor`.
pub fn simulate_nonlinear_sensed<F: Fn(f64) -> f64 + Clone>(
    setup: &NonlinearSetup,
    lp: Option<&Loop>,
    reference: F,
    start: &NonlinearStart<'_>,
    sensor: &Sensor,
    run: &NonlinearRun,
) -> Result<NonlinearTrajectory, SimError> {
    let mut traj = NonlinearTrajectory {
        t_s: Vec::new(),
        states: Vec::new(),
        nutation_rad: Vec::new(),
        delta_e_v: Vec::new(),
        stats: Stats::default(),
    };
    traj.stats = simulate_nonlinear_streaming(setup, lp, reference, start, sensor, run, |s| {
        traj.t_s.push(s.t_s);
        traj.states.push(s.state);
        traj.nutation_rad.push(s.nutation_rad);
        traj.delta_e_v.push(s.delta_e_v);
    })?;
    Ok(traj)
}

/// Where a nonlinear run starts: the linear-model state [p q r φ θ ψ δΩ] and the compensator
/// states ([`simulate_nonlinear_from`]).
#[derive(Debug, Clone, Copy)]
pub struct NonlinearStart<'a> {
    /// The plant, as the linear models' state at t = 0.
    pub x0: &'a SVector<f64, CONSISTENT_STATES>,
    /// The compensator states (missing entries are 0).
    pub xc0: &'a [f64],
}

/// One output sample of a nonlinear run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonlinearSample {
    /// Time, s.
    pub t_s: f64,
    /// [p q r φ θ ψ δΩ] (rad/s, rad).
    pub state: [f64; CONSISTENT_STATES],
    /// Nutation angle atan(|H_⊥|/H_y), rad.
    pub nutation_rad: f64,
    /// Armature-voltage deviation δe, V.
    pub delta_e_v: f64,
}

/// The nonlinear run with the controller reading through `sensor` ([`super::sensor`]), each
/// output sample handed to `sink` and none kept (memory independent of the run's length).
pub fn simulate_nonlinear_streaming<F: Fn(f64) -> f64 + Clone>(
    setup: &NonlinearSetup,
    lp: Option<&Loop>,
    reference: F,
    start: &NonlinearStart<'_>,
    sensor: &Sensor,
    run: &NonlinearRun,
    mut sink: impl FnMut(&NonlinearSample),
) -> Result<Stats, SimError> {
    let (x0, xc0) = (start.x0, start.xc0);
    if !(run.duration_s.is_finite() && run.duration_s > 0.0) {
        return Err(SimError::InvalidArgument {
            what: "duration_s",
            expected: "a finite duration > 0",
            found: run.duration_s.to_string(),
        });
    }
    if !(run.output_step_s.is_finite() && run.output_step_s > 0.0) {
        return Err(SimError::InvalidArgument {
            what: "output_step_s",
            expected: "a finite output step > 0",
            found: run.output_step_s.to_string(),
        });
    }
    let controller = lp.map(RealisedCompensator::new).transpose()?;
    let mut sys =
        NonlinearClosedLoop::new(setup, controller, reference.clone()).with_sensor(*sensor);
    let mut x = vec![0.0; sys.dim()];
    let mut cache0 = OrbitCache::new(setup.orbit, setup.frame);
    let plant0 = setup
        .model
        .state_from_linear(x0, cache0.at(0.0), setup.sequence);
    x[..NONLINEAR_STATES].copy_from_slice(&plant0);
    if xc0.len() > x.len() - NONLINEAR_STATES {
        return Err(SimError::Dimension {
            what: "initial compensator state",
            expected: x.len() - NONLINEAR_STATES,
            found: xc0.len(),
        });
    }
    x[NONLINEAR_STATES..NONLINEAR_STATES + xc0.len()].copy_from_slice(xc0);

    // The sink evaluates outputs with its own copy of the loop (own orbit cache).
    let mut probe = NonlinearClosedLoop::new(
        setup,
        lp.map(RealisedCompensator::new).transpose()?,
        reference,
    )
    .with_sensor(*sensor);
    let mut out_cache = OrbitCache::new(setup.orbit, setup.frame);
    let mut record = |t: f64, x: &[f64]| {
        let plant = plant_state(x);
        let orbit = *out_cache.at(t);
        let lin = setup.model.linear_state(&plant, &orbit, setup.sequence);
        let mut state = [0.0; CONSISTENT_STATES];
        state.copy_from_slice(lin.as_slice());
        sink(&NonlinearSample {
            t_s: t,
            state,
            nutation_rad: setup.model.nutation_angle_rad(&plant),
            delta_e_v: probe.delta_e_v(t, x),
        });
    };
    let stats = match run.integrator {
        NonlinearIntegrator::Rk4 { step_s } => {
            if !(step_s.is_finite() && step_s > 0.0) {
                return Err(SimError::InvalidArgument {
                    what: "step_s",
                    expected: "a finite step > 0",
                    found: step_s.to_string(),
                });
            }
            let n_steps = (run.duration_s / step_s).round() as u64;
            let every = ((run.output_step_s / step_s).round() as u64).max(1);
            // Steps to the next output (a countdown, not a division per step): outputs at
            // steps 0, every, 2 every, … and at the last step.
            let (mut count, mut until) = (0u64, 0u64);
            let mut rk = FixedRk::rk4(sys.dim());
            rk.integrate(&mut sys, 0.0, &mut x, step_s, n_steps, |t, x| {
                if until == 0 || count == n_steps {
                    record(t, x);
                    until = every;
                }
                until -= 1;
                count += 1;
            })?
        }
        NonlinearIntegrator::Dop853 { rtol, atol } => {
            let mut rk = AdaptiveRk::new(DOP853, sys.dim(), AdaptiveConfig::new(rtol, atol))?;
            rk.integrate(
                &mut sys,
                0.0,
                &mut x,
                run.duration_s,
                Output::Uniform {
                    step_s: run.output_step_s,
                },
                record,
            )?
        }
    };
    Ok(stats)
}

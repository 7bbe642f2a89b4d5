//! Nonlinear against linear runs: the same loop, input, initial state and integrator on the
//! nonlinear plant and on the consistent 7-state model, and the features a reviewer compares —
//! nutation frequency, decay rate and long-period motion.
//!
//! # Linear reference
//! ẋ = A x + B_δe δe + bias with A, B, bias of [`model::ConsistentModel::circular`] for the
//! run's Euler sequence (the linearisation of the nonlinear model about the circular nominal),
//! closed by the same [`RealisedCompensator`]: δe = δe_ref + σ (C_C x_C + D_C y). For an
//! elliptic orbit this LTI reference holds only near the mean motion; the time-varying linear
//! runs belong to the linear simulator.
//!
//! # Features ([`fit_oscillation`])
//! Local maxima and minima of a signal are located by parabolic interpolation through the three
//! samples around each extremum. The frequency is 2π (n − 1)/(t_last − t_first) over the n maxima;
//! the decay rate is the least-squares slope of ln A_k against t_k with the half peak-to-peak
//! amplitudes A_k = (max_k − min_k)/2 of consecutive maximum/minimum pairs (so a slow offset does
//! not bias it). Positive means growing.

use super::controller::RealisedCompensator;
use super::plant::NonlinearSetup;
use super::run::NonlinearIntegrator;
use super::run::{NonlinearRun, NonlinearTrajectory, simulate_nonlinear};
use crate::SimError;
use crate::integrate::{AdaptiveConfig, AdaptiveRk, DOP853, FixedRk, OdeSystem, Output};
use design::Loop;
use model::ConsistentModel;
use model::states::{CONSISTENT_STATES, DELTA_E, PHI, PSI, THETA};
use nalgebra::SVector;
use serde::Serialize;

const N: usize = CONSISTENT_STATES;

/// The consistent model closed by a realised compensator, as an ODE system.
#[derive(Debug, Clone)]
pub struct LinearClosedLoop<F> {
    a: [[f64; N]; N],
    b_e: [f64; N],
    bias: [f64; N],
    controller: Option<RealisedCompensator>,
    reference: F,
}

impl<F: Fn(f64) -> f64> LinearClosedLoop<F> {
    /// The circular-orbit consistent model of `setup` (its parameters and Euler sequence).
    pub fn new(
        setup: &NonlinearSetup,
        controller: Option<RealisedCompensator>,
        reference: F,
    ) -> Self {
        let m =
            ConsistentModel::with_angles(setup.model.params(), setup.sequence.into()).circular();
        let a = std::array::from_fn(|i| std::array::from_fn(|j| m.a[(i, j)]));
        let b_e = std::array::from_fn(|i| m.b[(i, DELTA_E)]);
        let bias = std::array::from_fn(|i| m.bias[i]);
        Self {
            a,
            b_e,
            bias,
            controller,
            reference,
        }
    }

    /// δe at time `t_s` and state `x`, V.
    pub fn delta_e_v(&self, t_s: f64, x: &[f64]) -> f64 {
        let r = (self.reference)(t_s);
        self.controller
            .as_ref()
            .map_or(r, |c| r + c.feedback_v(&x[N..], x[c.sensed().index()]))
    }
}

impl<F: Fn(f64) -> f64> OdeSystem for LinearClosedLoop<F> {
    fn dim(&self) -> usize {
        N + self
            .controller
            .as_ref()
            .map_or(0, RealisedCompensator::order)
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let de = self.delta_e_v(t, x);
        for (i, (d, row)) in dx.iter_mut().zip(&self.a).enumerate() {
            let ax: f64 = row.iter().zip(x).map(|(a, x)| a * x).sum();
            *d = self.bias[i] + self.b_e[i] * de + ax;
        }
        if let Some(c) = &self.controller {
            c.state_rate(&x[N..], x[c.sensed().index()], &mut dx[N..]);
        }
    }
}

/// Runs the linear reference with the same arguments as [`simulate_nonlinear`]. The nutation
/// angle is that of the body-axis momentum built from the linear state's rates.
pub fn simulate_linear<F: Fn(f64) -> f64 + Clone>(
    setup: &NonlinearSetup,
    lp: Option<&Loop>,
    reference: F,
    x0: &SVector<f64, N>,
    run: &NonlinearRun,
) -> Result<NonlinearTrajectory, SimError> {
    let controller = lp.map(RealisedCompensator::new).transpose()?;
    let mut sys = LinearClosedLoop::new(setup, controller.clone(), reference.clone());
    let probe = LinearClosedLoop::new(setup, controller, reference);
    let mut x = vec![0.0; sys.dim()];
    x[..N].copy_from_slice(x0.as_slice());
    let mut traj = NonlinearTrajectory {
        t_s: Vec::new(),
        states: Vec::new(),
        nutation_rad: Vec::new(),
        delta_e_v: Vec::new(),
        stats: Default::default(),
    };
    let model = &setup.model;
    let n0 = model.params().mean_motion_rad_s();
    let om0 = model.params().rotor_rate_rel_platform_rad_s();
    let mut record = |t: f64, x: &[f64]| {
        let mut s = [0.0; N];
        s.copy_from_slice(&x[..N]);
        let plant = [1.0, 0.0, 0.0, 0.0, s[0], n0 + s[1], s[2], om0 + s[6]];
        traj.t_s.push(t);
        traj.states.push(s);
        traj.nutation_rad.push(model.nutation_angle_rad(&plant));
        traj.delta_e_v.push(probe.delta_e_v(t, x));
    };
    let stats = match run.integrator {
        NonlinearIntegrator::Rk4 { step_s } => {
            let n_steps = (run.duration_s / step_s).round() as u64;
            let every = ((run.output_step_s / step_s).round() as u64).max(1);
            let mut count = 0u64;
            FixedRk::rk4(sys.dim()).integrate(&mut sys, 0.0, &mut x, step_s, n_steps, |t, x| {
                if count.is_multiple_of(every) {
                    record(t, x);
                }
                count += 1;
            })?
        }
        NonlinearIntegrator::Dop853 { rtol, atol } => {
            AdaptiveRk::new(DOP853, sys.dim(), AdaptiveConfig::new(rtol, atol))?.integrate(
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
    traj.stats = stats;
    Ok(traj)
}

/// Frequency and exponential rate of an oscillation (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OscillationFit {
    /// Angular frequency, rad/s.
    pub frequency_rad_s: f64,
    /// Exponential rate of the amplitude, 1/s (negative: decaying).
    pub decay_rate_per_s: f64,
    /// Number of maxima used.
    pub maxima: usize,
}

/// Interpolated extrema of a uniformly sampled signal, found as the samples arrive: what
/// [`fit_oscillation`] needs, kept at two points per oscillation period instead of every sample.
///
/// A sample b between neighbours a, c with b > a and b ≥ c (for minima on −y) is an extremum;
/// its time and value are the vertex of the parabola through the three samples.
#[derive(Debug, Clone, Default)]
pub struct OscillationTracker {
    window: [(f64, f64); 3],
    seen: usize,
    maxima: Vec<(f64, f64)>,
    minima: Vec<(f64, f64)>,
}

impl OscillationTracker {
    /// Adds the sample y(t) (times increasing, equally spaced).
    pub fn push(&mut self, t: f64, y: f64) {
        self.window = [self.window[1], self.window[2], (t, y)];
        self.seen += 1;
        if self.seen < 3 {
            return;
        }
        let [(_, a), (tb, b), (tc, c)] = self.window;
        for (s, out) in [(1.0, &mut self.maxima), (-1.0, &mut self.minima)] {
            let (a, b, c) = (s * a, s * b, s * c);
            if b > a && b >= c {
                // Parabola through three equally spaced samples: vertex offset in steps.
                let den = a - 2.0 * b + c;
                let off = if den != 0.0 { 0.5 * (a - c) / den } else { 0.0 };
                out.push((tb + off * (tc - tb), s * (b - 0.25 * (a - c) * off)));
            }
        }
    }

    /// The fit of the samples so far ([`fit_oscillation`]).
    pub fn fit(&self) -> Option<OscillationFit> {
        fit_extrema(&self.maxima, &self.minima)
    }
}

/// Oscillation amplitudes below this fraction of the largest one are not fitted: a decayed
/// oscillation sinks into the slow modes and the integrator's error floor (≈ 1e-10 relative at
/// the default tolerances), where extrema are no longer the oscillation's.
pub const FIT_AMPLITUDE_FLOOR: f64 = 1e-6;

/// Fits frequency and decay rate to the oscillation `y(t)` (module docs), stopping at the first
/// amplitude below [`FIT_AMPLITUDE_FLOOR`] of the largest; `None` with fewer than three usable
/// maxima.
pub fn fit_oscillation(t: &[f64], y: &[f64]) -> Option<OscillationFit> {
    let mut tracker = OscillationTracker::default();
    for (t, y) in t.iter().zip(y) {
        tracker.push(*t, *y);
    }
    tracker.fit()
}

/// The fit of the interpolated `maxima` and `minima` (t, value), in time order.
fn fit_extrema(maxima: &[(f64, f64)], minima: &[(f64, f64)]) -> Option<OscillationFit> {
    // Pair each maximum with the next minimum: (time of the maximum, mid time, amplitude).
    let mut pairs = Vec::new();
    let mut j = 0;
    for &(tm, vm) in maxima {
        while j < minima.len() && minima[j].0 < tm {
            j += 1;
        }
        if j < minima.len() {
            pairs.push((tm, 0.5 * (tm + minima[j].0), 0.5 * (vm - minima[j].1)));
        }
    }
    let largest = pairs.iter().fold(0.0f64, |a, p| a.max(p.2));
    let usable = pairs
        .iter()
        .position(|p| p.2.is_nan() || p.2 <= FIT_AMPLITUDE_FLOOR * largest)
        .unwrap_or(pairs.len());
    let pairs = &pairs[..usable];
    if pairs.len() < 3 {
        return None;
    }
    let (t0, t1) = (pairs[0].0, pairs[pairs.len() - 1].0);
    let frequency = std::f64::consts::TAU * (pairs.len() - 1) as f64 / (t1 - t0);
    let pts: Vec<(f64, f64)> = pairs.iter().map(|p| (p.1, p.2.ln())).collect();
    let n = pts.len() as f64;
    let (mt, ml) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |(a, b), p| {
        (a + (p.0 - mt) * (p.1 - ml), b + (p.0 - mt).powi(2))
    });
    Some(OscillationFit {
        frequency_rad_s: frequency,
        decay_rate_per_s: sxy / sxx,
        maxima: pairs.len(),
    })
}

/// The features of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunFeatures {
    /// Nutation fitted to the roll rate p(t) over the whole run.
    pub nutation: Option<OscillationFit>,
    /// Minimum of (φ, θ, ψ) over the long-period window, rad.
    pub angle_min_rad: [f64; 3],
    /// Maximum of (φ, θ, ψ) over the long-period window, rad.
    pub angle_max_rad: [f64; 3],
}

/// Features of `traj`; the long-period window starts at `long_period_from_s`.
pub fn features(traj: &NonlinearTrajectory, long_period_from_s: f64) -> RunFeatures {
    let p = traj.series(model::states::P);
    let nutation = fit_oscillation(&traj.t_s, &p);
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (t, s) in traj.t_s.iter().zip(&traj.states) {
        if *t >= long_period_from_s {
            for (k, idx) in [PHI, THETA, PSI].into_iter().enumerate() {
                lo[k] = lo[k].min(s[idx]);
                hi[k] = hi[k].max(s[idx]);
            }
        }
    }
    RunFeatures {
        nutation,
        angle_min_rad: lo,
        angle_max_rad: hi,
    }
}

/// Nonlinear and linear runs side by side.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelComparison {
    /// Features of the nonlinear run.
    pub nonlinear: RunFeatures,
    /// Features of the linear run.
    pub linear: RunFeatures,
    /// Largest |nonlinear − linear| per state over the run.
    pub max_difference: [f64; N],
    /// Largest |linear| per state over the run (the scale of the difference).
    pub max_linear: [f64; N],
}

/// Runs both models and compares them (module docs).
pub fn compare_models<F: Fn(f64) -> f64 + Clone>(
    setup: &NonlinearSetup,
    lp: Option<&Loop>,
    reference: F,
    x0: &SVector<f64, N>,
    run: &NonlinearRun,
    long_period_from_s: f64,
) -> Result<(ModelComparison, NonlinearTrajectory, NonlinearTrajectory), SimError> {
    let nl = simulate_nonlinear(setup, lp, reference.clone(), x0, run)?;
    let li = simulate_linear(setup, lp, reference, x0, run)?;
    let mut max_difference = [0.0f64; N];
    let mut max_linear = [0.0f64; N];
    for (a, b) in nl.states.iter().zip(&li.states) {
        for k in 0..N {
            max_difference[k] = max_difference[k].max((a[k] - b[k]).abs());
            max_linear[k] = max_linear[k].max(b[k].abs());
        }
    }
    let cmp = ModelComparison {
        nonlinear: features(&nl, long_period_from_s),
        linear: features(&li, long_period_from_s),
        max_difference,
        max_linear,
    };
    Ok((cmp, nl, li))
}

//! Floquet stability of periodic linear systems, for closed loops in elliptical orbits.
//!
//! # The equations
//! In an orbit of eccentricity e > 0 (or in the equatorial frame at i > 0) the closed loop
//! `ż = A(t) z` ([`crate::closed_loop`]) has `A(t + T) = A(t)` with T the orbital period. Its
//! transition matrix over one period, the **monodromy** `M = Φ(T, 0)`, decides stability
//! (Floquet's theorem: `Φ(t, 0) = P(t) e^(F t)` with P T-periodic): the **multipliers** λ are
//! the eigenvalues of M, the **characteristic exponents** `μ = ln(λ) / T` (1/s) the
//! eigenvalues of F. The loop is asymptotically stable iff every |λ| < 1 (Re μ < 0). μ is
//! defined modulo `i 2π/T`; each exponent is reported on the branch nearest the eigenvalue of
//! the circular-orbit loop it continues ([`modes`]): at e = 0 (and in LVLH frames) A is
//! constant and the exponents *are* the closed-loop poles.
//!
//! # The numerical problem and the algorithm
//! Over T = 7225.67 s the paper's lateral loop has multipliers from e^-186000 (its compensator
//! pole at −25.8 1/s) through e^-1900 (the damped nutation) to e^+8.4 (its slow divergence):
//! one integrated Φ(T) keeps nothing below 1e-16 of the largest. So M is never formed:
//! 1. **Transition matrices** of K equal intervals, `Φ_k = Φ(kh, (k−1)h)`, h = T/K, each one
//!    4th-order Magnus step with an exact exponential ([`transition`], in parallel). The step
//!    obeys `h ≤ max_step_s` (accuracy of the time variation: 8 s, divided by the perigee rate
//!    in an eccentric orbit, resolves the orbit-rate variation to below the target, tested by
//!    comparison with 0.5 s) and `h·ρ ≤ stiffness_limit` with ρ the largest |Re| of an
//!    eigenvalue of A(t) (so no factor spans more than e^20 and its smallest modulus keeps its
//!    accuracy).
//! 2. **Periodic orthogonal iteration** on the factored product with deflation into clusters
//!    ([`periodic_qr`], after Bojanczyk–Golub–Van Dooren 1992): ln λ as sums of logarithms of
//!    the triangular factors' diagonals; the multipliers the iteration cannot separate (complex
//!    pairs, equal moduli) from each cluster's scaled product.
//! 3. **A fast mode by the determinant.** When the eigenvalue of A(t) with the smallest real
//!    part is real, simple and below the others at the sampled instants (the lateral loop's
//!    compensator pole at −25.8 1/s, ten times faster than its next mode, −2.24), the limit of
//!    step 1 is applied to the *other* eigenvalues only, `h·ρ_retained ≤ min(stiffness_limit,
//!    DETERMINANT_SPAN_LIMIT = 10)`. The factors then do not resolve that mode (e^(−25.8 h) is
//!    below their rounding), but they do not need to: the QR keeps the n − 1 dominant
//!    directions accurate, and Liouville's formula gives the rest exactly,
//!    ```text
//!    ln det M = ∫_0^T tr A(t) dt = Σ_k tr Ω_k = Σ_j ln λ_j   ⇒   ln λ_fast = Σ_k tr Ω_k − Σ_(j≠fast) ln λ_j
//!    ```
//!    (tr Ω_k = (h/2)(tr A1 + tr A2), the same Gauss rule as the Magnus step). Its error is
//!    the sum of the other exponents' errors. W's row of the fast mode is then only decoupled
//!    to the factors' rounding of that direction (≈ ε e^(h ρ_retained)), so it is accepted at
//!    [`periodic_qr::DECOUPLED_FAST`]. The rule is checked, not assumed: if the iteration does
//!    not converge, the fast mode does not end alone in the last cluster, or its exponent is
//!    not nearer the fastest instantaneous real part than the next one, the spectrum is
//!    recomputed with factors that resolve every mode (steps 1–2). For the lateral loop at
//!    e = 0.2 this takes 1620 intervals instead of 9309; the two agree to 2e-5 of the
//!    tolerance (`fast_mode_by_determinant_matches_fully_resolved_factors`).
//!
//! # Accuracy (stated and tested)
//! Target: every exponent to 1e-6 relative or 1e-10 1/s absolute, whichever is larger.
//! Sources of error: the Magnus step's truncation of the *variation* of A(t) (none for
//! constant A); the factors' rounding (O(ε/h) absolute in μ, ×e^(ρh) for the fastest mode
//! relative to its own size); the clusters (ε e^12/T); under the determinant rule, the fast
//! exponent carries the sum of the others' errors. Tests (`crates/sim/tests/floquet.rs`):
//! constant systems (exponents = eigenvalues, any period, to 1e-12 relative), a triangular
//! periodic system (the period means of the diagonal, closed form), the Mathieu equation's
//! stability boundaries against Abramowitz & Stegun Table 20.1, the paper's loops at e = 0
//! against their closed-loop poles and at e = 0.2 against an independent scipy computation
//! (`tests/oracles/floquet_paper.py`: QR re-orthonormalised variational equations).
//!
//! # API
//! [`PeriodicSystem`] (dimension, period, A(t)) is the one input: [`ConstantSystem`],
//! [`PeriodicFn`], [`ClosedLoopPeriodic`] implement it. [`spectrum`] returns the multipliers'
//! logarithms ([`Spectrum`]); [`modes::FloquetAnalysis`] pairs them with circular-orbit poles
//! and classifies; [`closed_loop_floquet`] does both for a [`ClosedLoop`] in an [`Orbit`];
//! [`chart::stability_chart`] over many orbits in parallel.

pub mod chart;
pub mod despin;
pub mod modes;
pub mod periodic_qr;
pub mod system;
pub mod transition;

pub use chart::{ChartPoint, stability_chart};
pub use despin::{DespinPeriodic, despin_floquet};
pub use modes::{FloquetAnalysis, FloquetMode, MARGINAL_TOL, Stability};
pub use system::{ClosedLoopPeriodic, ConstantSystem, PeriodicFn, PeriodicSystem};

use crate::SimError;
use crate::closed_loop::ClosedLoop;
use lti::Complex64;
use nalgebra::DMatrix;
use orbit::Orbit;

/// Settings of the Floquet computation (module docs give the reasons for each default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloquetOptions {
    /// Longest interval h, s. Default 8 s: in a circular orbit the variation turns by
    /// n0·h = 7e-3 rad per step, and [`closed_loop_floquet`] divides it by ν̇_max/n0 =
    /// √(1+e)/(1−e)^(3/2) (the perigee rate) in an eccentric one; h = 0.5 s then moves the
    /// paper loops' exponents at e = 0.2 by < 0.1 of the tolerance (tested,
    /// `exponents_are_converged_in_the_interval_length`; Magnus 4's error falls as h⁴). Systems
    /// with faster variation (Mathieu: unit frequency) need a smaller step.
    pub max_step_s: f64,
    /// Largest h·ρ, ρ = max |Re λ(A(t))|: a factor then spans at most e^20 in modulus, which
    /// bounds the fastest mode's relative error by ~ε e^20/(ρh) ≈ 5e-9 (observed on the
    /// lateral loop's −25.76: 2e-10; 3e-7 at a limit of 24 before balancing).
    pub stiffness_limit: f64,
    /// Most period sweeps of orthogonal iteration before giving up (the paper's loops need 2–4).
    pub max_periods: usize,
    /// Let the stiffness limit ignore an isolated fastest real mode and take that mode's
    /// multiplier from `ln det M` (module docs, step 3). Default on; off, every factor
    /// resolves every mode (the reference the rule is tested against).
    pub fast_mode_by_determinant: bool,
}

impl Default for FloquetOptions {
    fn default() -> Self {
        Self {
            max_step_s: 8.0,
            stiffness_limit: 20.0,
            max_periods: 64,
            fast_mode_by_determinant: true,
        }
    }
}

/// Largest `h ρ_retained` under the determinant rule (module docs, step 3): the rounding of the
/// unresolved fast direction, ε e^(h ρ_retained) ≈ 5e-12, stays below the
/// [`periodic_qr::DECOUPLED_FAST`] the iteration's last row must reach.
pub const DETERMINANT_SPAN_LIMIT: f64 = 10.0;

/// Largest number of intervals per period (memory: K n² values twice, 2·1e6·100·8 B = 1.6 GB
/// at n = 10 would be too much; 2e5 intervals are 320 MB at n = 10).
pub const MAX_INTERVALS: usize = 200_000;

/// The multipliers of a periodic system.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// The period T, s.
    pub period_s: f64,
    /// Intervals K of the factored monodromy.
    pub intervals: usize,
    /// Interval length h = T/K, s.
    pub step_s: f64,
    /// Period sweeps of orthogonal iteration used.
    pub sweeps: usize,
    /// Sizes of the decoupled clusters.
    pub clusters: Vec<usize>,
    /// ln λ of each multiplier (real part ln|λ|, imaginary part arg λ ∈ (−π, π]), by
    /// decreasing |λ|.
    pub log_multipliers: Vec<Complex64>,
    /// Whether the fastest mode's multiplier came from `ln det M` (module docs, step 3).
    pub fast_by_determinant: bool,
}

impl Spectrum {
    /// The multipliers λ = e^(ln λ) (underflow to 0 below e^-745, overflow to ∞ above e^709:
    /// use [`Self::log_multipliers`] for those).
    pub fn multipliers(&self) -> Vec<Complex64> {
        self.log_multipliers.iter().map(|l| l.exp()).collect()
    }
    /// The exponents on the principal branch, `ln λ / T` with Im in (−π/T, π/T].
    pub fn principal_exponents(&self) -> Vec<Complex64> {
        self.log_multipliers
            .iter()
            .map(|l| l / self.period_s)
            .collect()
    }
}

/// How stiff `A(t)` is, from its eigenvalues at four instants of the period (t = 0, T/4, T/2,
/// 3T/4), 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stiffness {
    /// ρ: the largest |Re λ|.
    pub all: f64,
    /// The largest |Re λ| without the one eigenvalue of smallest real part, when that one is
    /// real, simple and strictly below the others at every instant (else [`Self::all`]).
    pub retained: f64,
    /// That fastest eigenvalue's real part and the next one's, averaged over the instants
    /// (`None` when it is not isolated).
    pub fast: Option<(f64, f64)>,
}

/// The stiffness of `sys` (see [`Stiffness`]).
pub fn stiffness<S: PeriodicSystem>(sys: &S) -> Stiffness {
    let n = sys.dim();
    let mut s = sys.clone();
    let mut a = DMatrix::zeros(n, n);
    let t = sys.period_s();
    let (mut all, mut retained): (f64, f64) = (0.0, 0.0);
    let (mut fast_sum, mut next_sum, mut isolated) = (0.0, 0.0, n > 1);
    for q in 0..4 {
        s.a_at(q as f64 * t / 4.0, &mut a);
        let ev = nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, 1000 * n)
            .map(|sc| sc.complex_eigenvalues());
        match ev {
            Some(ev) => {
                let mut ev: Vec<Complex64> = ev.iter().copied().collect();
                ev.sort_by(|x, y| x.re.total_cmp(&y.re));
                all = ev.iter().fold(all, |r, l| r.max(l.re.abs()));
                retained = ev[1.min(n - 1)..]
                    .iter()
                    .fold(retained, |r, l| r.max(l.re.abs()));
                if n > 1 && ev[0].im == 0.0 && ev[0].re < ev[1].re {
                    fast_sum += ev[0].re;
                    next_sum += ev[1].re;
                } else {
                    isolated = false;
                }
            }
            // No Schur form: the 1-norm bounds every |λ|.
            None => {
                all = all.max(a.column_iter().map(|c| c.abs().sum()).fold(0.0, f64::max));
                isolated = false;
            }
        }
    }
    Stiffness {
        all,
        retained: if isolated { retained } else { all },
        fast: isolated.then_some((fast_sum / 4.0, next_sum / 4.0)),
    }
}

/// The number of intervals for stiffness `rho` (1/s) under `opts`.
fn intervals_at<S: PeriodicSystem>(
    sys: &S,
    rho: f64,
    opts: &FloquetOptions,
) -> Result<usize, SimError> {
    let h = if rho > 0.0 {
        opts.max_step_s.min(opts.stiffness_limit / rho)
    } else {
        opts.max_step_s
    };
    let k = (sys.period_s() / h).ceil().max(1.0);
    if k.is_nan() || k > MAX_INTERVALS as f64 {
        return Err(SimError::InvalidArgument {
            what: "intervals per period",
            expected: "at most 200000 (period / step)",
            found: format!("{k}"),
        });
    }
    Ok(k as usize)
}

fn check_options(opts: &FloquetOptions) -> Result<(), SimError> {
    for (what, v) in [
        ("max_step_s", opts.max_step_s),
        ("stiffness_limit", opts.stiffness_limit),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(SimError::InvalidArgument {
                what,
                expected: "a finite number > 0",
                found: v.to_string(),
            });
        }
    }
    Ok(())
}

/// The number of intervals for `sys` under `opts` when every factor resolves every mode
/// (module docs, step 1).
pub fn intervals_for<S: PeriodicSystem>(sys: &S, opts: &FloquetOptions) -> Result<usize, SimError> {
    check_options(opts)?;
    intervals_at(sys, stiffness(sys).all, opts)
}

/// The Floquet multipliers of `sys` (module docs). If the iteration does not converge within
/// [`FIRST_ATTEMPT_SWEEPS`], it is repeated once on shorter factors ([`RETRY_STEP_DIVISOR`]).
pub fn spectrum<S: PeriodicSystem>(sys: &S, opts: &FloquetOptions) -> Result<Spectrum, SimError> {
    let first = FloquetOptions {
        max_periods: opts.max_periods.min(FIRST_ATTEMPT_SWEEPS),
        ..*opts
    };
    match spectrum_once(sys, &first) {
        Err(SimError::FloquetNoConvergence { .. }) => spectrum_once(
            sys,
            &FloquetOptions {
                max_step_s: opts.max_step_s / RETRY_STEP_DIVISOR,
                stiffness_limit: opts.stiffness_limit / 2.0,
                ..*opts
            },
        ),
        other => other,
    }
}

/// Most sweeps of [`spectrum`]'s first attempt (the paper's loops need 2–5): an iteration
/// stalled at a rounding floor stops there and is retried on shorter factors with the full
/// [`FloquetOptions::max_periods`].
pub const FIRST_ATTEMPT_SWEEPS: usize = 16;

/// The retry of [`spectrum`] divides the longest interval by this and halves the stiffness
/// limit: shorter factors are closer to the identity, so their rounding — which sets the floor
/// W's coupling entries reach — is smaller where A(t) is far from normal (a re-tuned loop's
/// near-triple real pole at −1.23 1/s, for instance, stalls at h = 4–8 s and converges at 1 s).
pub const RETRY_STEP_DIVISOR: f64 = 8.0;

fn spectrum_once<S: PeriodicSystem>(sys: &S, opts: &FloquetOptions) -> Result<Spectrum, SimError> {
    system::validate(sys)?;
    check_options(opts)?;
    let balanced = system::Balanced::new(sys);
    let st = stiffness(&balanced);
    let k_all = intervals_at(sys, st.all, opts)?;
    if let Some((fast, next)) = st.fast.filter(|_| opts.fast_mode_by_determinant) {
        let rule = FloquetOptions {
            stiffness_limit: opts.stiffness_limit.min(DETERMINANT_SPAN_LIMIT),
            ..*opts
        };
        let k = intervals_at(sys, st.retained, &rule)?;
        if k < k_all {
            let tr = transition_matrices(&balanced, k)?;
            // Not converged or not isolated: the rule does not apply, resolve every mode.
            if let Ok(Some(logs)) = periodic_qr::log_multipliers_fast_by_determinant(&tr, opts) {
                // The rule holds if the mode it found continues the fastest eigenvalue: its
                // exponent nearer the instantaneous fastest real part than the next one.
                let mu = logs.log_multipliers.last().map_or(f64::NAN, |l| l.re) / sys.period_s();
                if (mu - fast).abs() <= 0.5 * (next - fast) {
                    return Ok(Spectrum::from_logs(sys.period_s(), &tr, logs, true));
                }
            }
        }
    }
    let tr = transition_matrices(&balanced, k_all)?;
    let logs = periodic_qr::log_multipliers(&tr, opts)?;
    Ok(Spectrum::from_logs(sys.period_s(), &tr, logs, false))
}

fn transition_matrices<S: PeriodicSystem>(
    sys: &S,
    k: usize,
) -> Result<transition::Transitions, SimError> {
    let tr = transition::transitions(sys, k);
    if tr.data.iter().any(|v| !v.is_finite()) {
        return Err(SimError::NonFiniteState {
            t_s: sys.period_s(),
        });
    }
    Ok(tr)
}

impl Spectrum {
    fn from_logs(
        period_s: f64,
        tr: &transition::Transitions,
        logs: periodic_qr::LogSpectrum,
        fast_by_determinant: bool,
    ) -> Self {
        Spectrum {
            period_s,
            intervals: tr.intervals,
            step_s: tr.step_s,
            sweeps: logs.sweeps,
            clusters: logs.clusters,
            log_multipliers: logs.log_multipliers,
            fast_by_determinant,
        }
    }
}

/// The Floquet analysis of the closed loop `cl` in `orbit`, each exponent paired with the
/// pole of the nominal (circular equatorial) loop it continues.
pub fn closed_loop_floquet(
    cl: &ClosedLoop,
    orbit: &Orbit,
    opts: &FloquetOptions,
) -> Result<FloquetAnalysis, SimError> {
    let sys = ClosedLoopPeriodic::new(cl, *orbit);
    in_orbit(&sys, orbit, opts, &cl.nominal().poles()?)
}

/// The analysis of `sys`, periodic in `orbit`, paired with the circular loop's `poles`: the
/// longest interval `opts.max_step_s` divided by the perigee's rate relative to the mean
/// motion, `√(1 + e)/(1 − e)^1.5`, so the time variation is resolved where it is fastest.
pub(crate) fn in_orbit<S: PeriodicSystem>(
    sys: &S,
    orbit: &Orbit,
    opts: &FloquetOptions,
    poles: &[Complex64],
) -> Result<FloquetAnalysis, SimError> {
    let e = orbit.eccentricity();
    let perigee_rate = (1.0 + e).sqrt() / (1.0 - e).powf(1.5);
    let opts = FloquetOptions {
        max_step_s: opts.max_step_s / perigee_rate,
        ..*opts
    };
    FloquetAnalysis::pair(&spectrum(sys, &opts)?, poles)
}

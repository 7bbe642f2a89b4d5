//! Running a closed loop over an orbit: settings, integrator choice, streamed samples.
//!
//! Samples are emitted at `t_k = k·dt` for `k = 0..n`, `n = ⌊duration/dt⌋ + 1`, to a sink that
//! keeps what it wants (metrics, a CSV row); nothing is collected here.
//!
//! # Integrator choice ([`Integrator::Auto`])
//! * coefficients constant (e = 0, and i = 0 or an LVLH frame): [`Integrator::Exact`];
//! * otherwise [`Integrator::Dop853`] at [`DEFAULT_RTOL`], [`DEFAULT_ATOL`] with dense output
//!   at the output step: error-controlled whatever the loop. Its step controller has Hairer's
//!   `dop853.f` defaults ([`AdaptiveConfig::hairer`]: the I controller, ratio in [0.333, 6]):
//!   on the lateral loop at e = 0.2 this takes 17 % fewer evaluations than the PI controller
//!   (β = 0.04) at the same tolerances — as many as scipy's DOP853 (7.13 million over 10
//!   orbits) — with an error (6.0e-12 of the largest state over a quarter orbit, 1.9e-12 over
//!   3000 s, against rtol 1e-13) below scipy's (3.3e-11, 1.0e-11; bench/compare_sim.sh).
//!
//! [`Integrator::Magnus4`] (exact exponential, steps of at most `step_s` aligned with the output
//! grid) is available on request. It is twice as fast at h = 1 s and accurate to 1.6e-11 of the
//! largest state on the lateral loop over 3000 s at e = 0.2, but only 1.6e-5 on the
//! longitudinal loop, whose undamped roll–yaw integrators (eigenvalues 0, 0 of the paper's
//! Eq. 6 loop) accumulate its 4th-order truncation error (measured 4.4e-4 of θ at h = 1 s and
//! 1.1e-6 at 0.25 s): so it is not the default (tests/closed_loop_accuracy.rs).
//!
//! [`Integrator::Periodic`] (on request, linear time-varying runs with e ≤ 0.5) steps the output
//! grid by one-step transitions tabulated over the orbit's phase ([`super::periodic`]): on the
//! lateral loop at e = 0.2 over 3000 s 3.2e-13 of the largest state (DOP853 at the default
//! tolerances 1.9e-12; on the longitudinal loop 5.0e-11 against 1.72e-10), and ten orbits at
//! dt = 1 s in a tenth of DOP853's time, since no step resolves the −25.8 1/s pole. Its cost is
//! per output step: with the metrics resolved to the fastest mode ([`RunConfig::metrics_step_s`]
//! `None`, 86 metric samples per second on that loop) DOP853's dense output is cheaper.
//!
//! Piecewise-constant inputs switch at segment boundaries: DOP853 restarts there, Magnus splits
//! the step there. An integration that fails (non-finite state, step-size underflow, step
//! budget) ends the run early and is reported in [`RunInfo::failure`], not as an error: a
//! diverging closed loop is a result.
//!
//! # Identical runs ([`fingerprint`])
//! A time-varying run is a deterministic function of what its integration reads: the settings,
//! the initial state and the compiled right-hand side (the closed-loop matrices, the live
//! time-varying entries and the one-period table of the model's quantities, sampled at the
//! orbit's Kepler nodes). Two runs whose fingerprints — all of these, bit for bit — are equal
//! emit the same sample times and states bit for bit, so a caller may integrate one and use
//! its samples for both: e.g. the paper-fidelity models in LVLH axes at two inclinations
//! (inclination does not enter them, so their tables are equal). Bits, not values, are
//! compared: a +0 where the other has −0 makes two fingerprints differ (such runs may differ in
//! the sign of an exact zero).

use super::ClosedLoop;
use super::exact::run_exact;
use super::periodic::PhaseTable;
use super::varying::{OrbitSource, VaryingClosedLoop};
use crate::SimError;
use crate::integrate::{AdaptiveConfig, AdaptiveRk, DOP853, Magnus4, Output, Stats};
use model::timevarying::{ReferenceFrame, TimeVaryingModel, Variation};
use orbit::Orbit;
use scenario::ReferenceInput;
use serde::Serialize;
use std::ops::ControlFlow;

/// Relative tolerance of DOP853 runs by default (the peer comparison's scipy setting).
pub const DEFAULT_RTOL: f64 = 1e-10;
/// Absolute tolerance of DOP853 runs by default: 1e-14 rad(/s) is far below the smallest
/// attitude deviation of interest (the paper's 1e-12 deg ≈ 2e-14 rad is the rounding level).
pub const DEFAULT_ATOL: f64 = 1e-14;
/// Magnus 4's default largest step, s, when it is requested (module docs).
pub const MAGNUS_STEP_S: f64 = 1.0;

/// Breakpoints within this fraction of a step of a grid point are on it.
const GRID_SNAP: f64 = 1e-9;

/// Which integrator to use.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Integrator {
    /// Chosen by the run (module docs).
    Auto,
    /// Exact discretisation (time-invariant runs only).
    Exact,
    /// Adaptive Dormand–Prince 8(5,3) with dense output.
    Dop853 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
    /// 4th-order Magnus with steps of at most `step_s` (aligned with the output grid).
    Magnus4 {
        /// Largest step, s.
        step_s: f64,
    },
    /// The periodic hold (time-varying runs): one-step transitions over the output step
    /// tabulated over the orbit's phase ([`super::periodic`]), after DOP853 at the default
    /// tolerances until the input settles.
    Periodic,
}

/// `auto`, `exact`, `dop853 (rtol 1e-10, atol 1e-14)`, `magnus4 (step ≤ 0.5 s)`: the wording
/// of run headers (never Rust's debug form).
impl std::fmt::Display for Integrator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Integrator::Auto => write!(f, "auto"),
            Integrator::Exact => write!(f, "exact"),
            Integrator::Dop853 { rtol, atol } => {
                write!(f, "dop853 (rtol {rtol:e}, atol {atol:e})")
            }
            Integrator::Magnus4 { step_s } => write!(f, "magnus4 (step ≤ {step_s} s)"),
            Integrator::Periodic => write!(f, "periodic hold"),
        }
    }
}

/// The initial closed-loop state.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialState {
    /// z = 0.
    Zero,
    /// The nominal closed loop's steady state with no input (balances the consistent model's
    /// roll torque bias; zero for the paper model), or 0 if A_cl0 is singular.
    Equilibrium,
    /// A given closed-loop state [x, x_C].
    Given(Vec<f64>),
}

/// Settings of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// Duration, s (> 0).
    pub duration_s: f64,
    /// Output step, s (> 0, ≤ duration).
    pub dt_s: f64,
    /// δe_ref(t).
    pub input: ReferenceInput,
    /// The integrator.
    pub integrator: Integrator,
    /// Initial state.
    pub initial: InitialState,
    /// Largest step of the grid the metrics are taken on, s: `None` resolves the loop's
    /// fastest mode ([`super::report::metric_substeps`]); `Some(s)` refines the output grid
    /// only to at most `s` (the output step itself when `s ≥ dt`).
    pub metrics_step_s: Option<f64>,
}

/// One output sample.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Index k.
    pub index: u64,
    /// Time t_k = k·dt, s.
    pub t_s: f64,
    /// Closed-loop state [x, x_C].
    pub z: &'a [f64],
    /// δe_ref(t_k+), V.
    pub delta_e_ref_v: f64,
    /// The drift rate driving the δn input at t_k, rad/s.
    pub delta_n_rad_s: f64,
}

/// What an integrator did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IntegratorInfo {
    /// `exact_hold`, `dop853` or `magnus4`.
    pub method: &'static str,
    /// Whether the run's coefficients were constant.
    pub time_invariant: bool,
    /// DOP853 relative tolerance.
    pub rtol: Option<f64>,
    /// DOP853 absolute tolerance.
    pub atol: Option<f64>,
    /// Magnus step (or the exact method's step), s.
    pub step_s: Option<f64>,
    /// Output step, s.
    pub output_step_s: f64,
    /// Right-hand-side (or A(t)) evaluations.
    pub n_rhs: u64,
    /// Steps taken (accepted).
    pub n_steps: u64,
    /// Rejected steps.
    pub n_rejected: u64,
}

/// The outcome of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunInfo {
    /// Samples emitted.
    pub samples: u64,
    /// Samples a complete run emits.
    pub samples_planned: u64,
    /// The integrator and its work.
    pub integrator: IntegratorInfo,
    /// Why the run ended early, if it did.
    pub failure: Option<String>,
}

/// Whether the loop's coefficients are constant in `orbit`.
pub fn is_time_invariant(cl: &ClosedLoop, orbit: &Orbit) -> bool {
    orbit.eccentricity() == 0.0
        && (cl.model().frame() == ReferenceFrame::Lvlh || orbit.inclination_rad() == 0.0)
}

fn invalid(what: &'static str, expected: &'static str, found: f64) -> SimError {
    SimError::InvalidArgument {
        what,
        expected,
        found: readable(found),
    }
}

/// `x` as written by hand: plain between 1e-4 and 1e15, else in exponent form (so that a step
/// of 1e-300 s is not printed as three hundred zeros).
fn readable(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

/// Validates `cfg` and returns the number of samples.
pub fn sample_count(cfg: &RunConfig) -> Result<u64, SimError> {
    if !(cfg.duration_s.is_finite() && cfg.duration_s > 0.0) {
        return Err(invalid(
            "duration_s",
            "a finite duration > 0 s",
            cfg.duration_s,
        ));
    }
    if !(cfg.dt_s.is_finite() && cfg.dt_s > 0.0 && cfg.dt_s <= cfg.duration_s) {
        return Err(invalid(
            "dt_s",
            "a finite step > 0 s, at most the duration",
            cfg.dt_s,
        ));
    }
    cfg.input.validate()?;
    let n = (cfg.duration_s / cfg.dt_s + GRID_SNAP).floor() + 1.0;
    if n > 1e12 {
        return Err(SimError::InvalidArgument {
            what: "dt_s",
            expected: "at most 1e12 samples per run (duration / dt_s): a shorter span or a larger step",
            found: format!(
                "dt_s = {} s over {} s, {n:e} samples",
                readable(cfg.dt_s),
                readable(cfg.duration_s)
            ),
        });
    }
    Ok(n as u64)
}

/// The initial closed-loop state of `cfg` for `cl`.
pub(crate) fn initial_state(cl: &ClosedLoop, cfg: &RunConfig) -> Result<Vec<f64>, SimError> {
    let n = cl.n_states();
    Ok(match &cfg.initial {
        InitialState::Zero => vec![0.0; n],
        InitialState::Equilibrium => cl.equilibrium().unwrap_or_else(|| vec![0.0; n]),
        InitialState::Given(v) => {
            if v.len() != n {
                return Err(SimError::Dimension {
                    what: "initial state",
                    expected: n,
                    found: v.len(),
                });
            }
            v.clone()
        }
    })
}

/// The integrator `cfg` asks for, [`Integrator::Auto`] resolved (module docs); `exact` on a
/// time-varying run is an error.
pub(crate) fn resolve_integrator(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
) -> Result<Integrator, SimError> {
    let ti = is_time_invariant(cl, orbit);
    Ok(match cfg.integrator {
        Integrator::Auto if ti => Integrator::Exact,
        Integrator::Auto => Integrator::Dop853 {
            rtol: DEFAULT_RTOL,
            atol: DEFAULT_ATOL,
        },
        Integrator::Exact if !ti => {
            return Err(SimError::InvalidArgument {
                what: "integrator",
                expected: "a time-invariant run (e = 0, and i = 0 or an LVLH frame) for `exact`",
                found: format!(
                    "e = {}, i = {} deg",
                    orbit.eccentricity(),
                    orbit.inclination_rad().to_degrees()
                ),
            });
        }
        other => other,
    })
}

/// The [`RunInfo`] of an exact run at output step `dt_s` that emitted `samples` of
/// `samples_planned` with work `stats`.
pub(crate) fn exact_info(
    samples: u64,
    samples_planned: u64,
    dt_s: f64,
    stats: &super::exact::ExactStats,
) -> RunInfo {
    RunInfo {
        samples,
        samples_planned,
        integrator: IntegratorInfo {
            method: "exact_hold",
            time_invariant: true,
            rtol: None,
            atol: None,
            step_s: Some(dt_s),
            output_step_s: dt_s,
            n_rhs: 0,
            n_steps: stats.steps,
            n_rejected: 0,
        },
        failure: stats
            .non_finite_at_s
            .map(|t_s| SimError::NonFiniteState { t_s }.to_string()),
    }
}

/// A time-varying run's fingerprint: its settings and every value its integration reads, bit
/// for bit ([`fingerprint`]). Equal fingerprints mean the same sample times and states.
#[derive(Clone, PartialEq)]
pub struct RunFingerprint {
    /// The settings.
    pub config: RunConfig,
    /// The integrator, resolved.
    pub integrator: Integrator,
    /// Whether the coefficients are constant, the output count, the initial state (after an
    /// impulse input's jump), then the compiled right-hand side, as bits.
    pub bits: Vec<u64>,
}

/// Its settings and size (the bits are not printed).
impl std::fmt::Debug for RunFingerprint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunFingerprint")
            .field("config", &self.config)
            .field("integrator", &self.integrator)
            .field("bits", &format_args!("[{} words]", self.bits.len()))
            .finish()
    }
}

/// The fingerprint of the run of `cl` in `orbit` with `cfg` (module docs, "Identical runs"), or
/// `None` for a run not fingerprinted: time-invariant runs (exact discretisation, cheap) and
/// runs that solve the orbit per call (e > [`super::orbit_table::TABLE_MAX_E`]). Errors as
/// [`simulate`] does on invalid settings.
///
/// What two equal fingerprints guarantee: [`simulate`] emits the same number of samples with
/// the same `index`, `t_s`, `z` and `delta_e_ref_v`, bit for bit, and the same [`RunInfo`].
/// Not covered: each sample's `delta_n_rad_s`, which is evaluated from the orbit for output
/// only (and is the same for orbits that differ only in inclination in LVLH axes, but that is
/// not what is compared).
pub fn fingerprint(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
) -> Result<Option<RunFingerprint>, SimError> {
    let n_samples = sample_count(cfg)?;
    let integrator = resolve_integrator(cl, orbit, cfg)?;
    if integrator == Integrator::Exact {
        return Ok(None);
    }
    let mut z = initial_state(cl, cfg)?;
    let area = cfg.input.impulse_area_v_s();
    for (zi, bi) in z.iter_mut().zip(&cl.b_ref) {
        *zi += bi * area;
    }
    let mut bits = vec![
        u64::from(is_time_invariant(cl, orbit)),
        n_samples,
        z.len() as u64,
    ];
    bits.extend(z.iter().map(|v| v.to_bits()));
    if !VaryingClosedLoop::new(cl, *orbit, &cfg.input).encode(&mut bits) {
        return Ok(None);
    }
    Ok(Some(RunFingerprint {
        config: cfg.clone(),
        integrator,
        bits,
    }))
}

/// Runs `cl` in `orbit` with `cfg`, calling `sink` once per sample (module docs).
pub fn simulate<F: FnMut(&Sample<'_>)>(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
    mut sink: F,
) -> Result<RunInfo, SimError> {
    simulate_while(cl, orbit, cfg, |s| {
        sink(s);
        ControlFlow::Continue(())
    })
}

/// [`simulate`] for a sink that reads only each sample's index, time, state and δe_ref: on a
/// time-varying run every sample's `delta_n_rad_s` is NaN (it is not evaluated, and no orbit
/// table is built for it; a time-invariant run's is 0 as in [`simulate`]). The samples are
/// otherwise those of [`simulate`], bit for bit (the same integration).
pub fn simulate_states<F: FnMut(&Sample<'_>)>(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
    mut sink: F,
) -> Result<RunInfo, SimError> {
    simulate_with(cl, orbit, cfg, false, |s| {
        sink(s);
        ControlFlow::Continue(())
    })
}

/// [`simulate`] with a sink that may stop the run: when it returns `ControlFlow::Break` after
/// a sample, the run ends there (no further step is taken) and returns
/// [`SimError::Cancelled`] with that sample's time. Every integrator honours it at each
/// output sample; the cost is one branch per sample.
pub fn simulate_while<F: FnMut(&Sample<'_>) -> ControlFlow<()>>(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
    sink: F,
) -> Result<RunInfo, SimError> {
    simulate_with(cl, orbit, cfg, true, sink)
}

/// [`simulate_while`], the samples' δn evaluated when `delta_n` (else NaN).
fn simulate_with<F: FnMut(&Sample<'_>) -> ControlFlow<()>>(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
    delta_n: bool,
    mut sink: F,
) -> Result<RunInfo, SimError> {
    let n_samples = sample_count(cfg)?;
    let n = cl.n_states();
    let mut z = initial_state(cl, cfg)?;
    let ti = is_time_invariant(cl, orbit);
    let integrator = resolve_integrator(cl, orbit, cfg)?;
    if integrator == Integrator::Exact {
        let mut count = 0;
        let stats = run_exact(cl, &z, cfg.dt_s, n_samples, &cfg.input, |k, t, z, u| {
            count += 1;
            sink(&Sample {
                index: k,
                t_s: t,
                z,
                delta_e_ref_v: u,
                delta_n_rad_s: 0.0,
            })
        })?;
        return Ok(exact_info(count, n_samples, cfg.dt_s, &stats));
    }
    let mut info = RunInfo {
        samples: 0,
        samples_planned: n_samples,
        integrator: IntegratorInfo {
            method: "exact_hold",
            time_invariant: ti,
            rtol: None,
            atol: None,
            step_s: None,
            output_step_s: cfg.dt_s,
            n_rhs: 0,
            n_steps: 0,
            n_rejected: 0,
        },
        failure: None,
    };
    let area = cfg.input.impulse_area_v_s();
    for (zi, bi) in z.iter_mut().zip(&cl.b_ref) {
        *zi += bi * area;
    }
    let mut out_prop = delta_n.then(|| OrbitSource::for_orbit(*orbit));
    let mut out_var = Variation::default();
    let mut emit = |k: u64, z: &[f64], count: &mut u64| {
        let t = k as f64 * cfg.dt_s;
        let delta_n_rad_s = match out_prop.as_mut() {
            Some(p) => {
                cl.model().eval(&p.rates_at(t), &mut out_var);
                out_var.delta_n_rad_s
            }
            None => f64::NAN,
        };
        *count += 1;
        sink(&Sample {
            index: k,
            t_s: t,
            z,
            delta_e_ref_v: cfg.input.value_at(t + GRID_SNAP * cfg.dt_s),
            delta_n_rad_s,
        })
    };
    let mut count = 0;
    if emit(0, &z, &mut count).is_break() {
        return Err(SimError::Cancelled { t_s: 0.0 });
    }
    let t_end = (n_samples - 1) as f64 * cfg.dt_s;
    let mut sys = VaryingClosedLoop::new(cl, *orbit, &cfg.input);
    let result = match integrator {
        Integrator::Dop853 { rtol, atol } => {
            info.integrator.method = "dop853";
            info.integrator.rtol = Some(rtol);
            info.integrator.atol = Some(atol);
            let mut stats = Stats::default();
            let res = dop853_run(
                &mut sys,
                &mut z,
                cfg,
                (rtol, atol),
                t_end,
                &mut stats,
                &mut |k, z| emit(k, z, &mut count),
            );
            info.integrator.n_rhs = stats.n_rhs;
            info.integrator.n_steps = stats.n_accepted;
            info.integrator.n_rejected = stats.n_rejected;
            res
        }
        Integrator::Periodic => {
            info.integrator.method = "periodic_hold";
            info.integrator.rtol = Some(DEFAULT_RTOL);
            info.integrator.atol = Some(DEFAULT_ATOL);
            info.integrator.step_s = Some(cfg.dt_s);
            // DOP853 up to the first grid point from which the input is constant.
            let settled = cfg
                .input
                .breakpoints()
                .iter()
                .fold(0.0f64, |a, b| a.max(*b));
            let k1 = ((settled / cfg.dt_s - GRID_SNAP).ceil().max(0.0) as u64).min(n_samples - 1);
            let mut stats = Stats::default();
            let mut res = dop853_run(
                &mut sys,
                &mut z,
                cfg,
                (DEFAULT_RTOL, DEFAULT_ATOL),
                k1 as f64 * cfg.dt_s,
                &mut stats,
                &mut |k, z| emit(k, z, &mut count),
            );
            if res.is_ok() && k1 + 1 < n_samples {
                sys.start_segment(k1 as f64 * cfg.dt_s + GRID_SNAP * cfg.dt_s);
                let table =
                    PhaseTable::new(&sys, n, orbit.period_s(), orbit.eccentricity(), cfg.dt_s)?;
                let t = table.stats();
                stats.n_rhs += t.n_rhs;
                let (mut buf, mut next) = (vec![0.0; n * (n + 1)], vec![0.0; n]);
                for k in k1..n_samples - 1 {
                    table.step(k as f64 * cfg.dt_s, &mut z, &mut buf, &mut next);
                    stats.n_accepted += 1;
                    let t1 = (k + 1) as f64 * cfg.dt_s;
                    if z.iter().any(|v| !v.is_finite()) {
                        res = Err(SimError::NonFiniteState { t_s: t1 });
                        break;
                    }
                    if emit(k + 1, &z, &mut count).is_break() {
                        res = Err(SimError::Cancelled { t_s: t1 });
                        break;
                    }
                }
            }
            info.integrator.n_rhs = stats.n_rhs;
            info.integrator.n_steps = stats.n_accepted;
            info.integrator.n_rejected = stats.n_rejected;
            res
        }
        Integrator::Magnus4 { step_s } => {
            if !(step_s.is_finite() && step_s > 0.0) {
                return Err(invalid("magnus step_s", "a finite step > 0 s", step_s));
            }
            info.integrator.method = "magnus4";
            let m = (cfg.dt_s / step_s - GRID_SNAP).ceil().max(1.0);
            let h = cfg.dt_s / m;
            info.integrator.step_s = Some(h);
            let mut mag = Magnus4::new(n);
            let breaks = cfg.input.breakpoints();
            let mut res = Ok(());
            let mut cuts: Vec<f64> = Vec::new();
            'outer: for k in 0..n_samples - 1 {
                let t0 = k as f64 * cfg.dt_s;
                let t1 = (k + 1) as f64 * cfg.dt_s;
                cuts.clear();
                for j in 1..m as u64 {
                    cuts.push(t0 + j as f64 * h);
                }
                let snap = GRID_SNAP * h;
                cuts.extend(
                    breaks
                        .iter()
                        .copied()
                        .filter(|b| *b > t0 + snap && *b < t1 - snap),
                );
                cuts.sort_by(f64::total_cmp);
                cuts.push(t1);
                let mut ta = t0;
                for &tb in &cuts {
                    if tb - ta <= snap {
                        continue;
                    }
                    sys.start_segment(ta + snap);
                    mag.step(&mut sys, ta, &mut z, tb - ta);
                    info.integrator.n_steps += 1;
                    info.integrator.n_rhs += 2;
                    ta = tb;
                }
                if z.iter().any(|v| !v.is_finite()) {
                    res = Err(SimError::NonFiniteState { t_s: t1 });
                    break 'outer;
                }
                if emit(k + 1, &z, &mut count).is_break() {
                    res = Err(SimError::Cancelled { t_s: t1 });
                    break 'outer;
                }
            }
            res
        }
        Integrator::Auto | Integrator::Exact => unreachable!("resolved above"),
    };
    info.samples = count;
    match result {
        Ok(()) => Ok(info),
        Err(
            e @ (SimError::NonFiniteState { .. }
            | SimError::StepSizeTooSmall { .. }
            | SimError::MaxStepsExceeded { .. }),
        ) => {
            info.failure = Some(e.to_string());
            Ok(info)
        }
        Err(e) => Err(e),
    }
}

fn on_grid(t: f64, dt: f64) -> Option<u64> {
    let g = t / dt;
    let r = g.round();
    ((g - r).abs() < GRID_SNAP).then_some(r as u64)
}

/// Integrates from `t` to `b` with DOP853, emitting the grid samples in (t, b].
/// DOP853 from `(0, z)` to `t_end` (≤ the run's end) in segments between the input's
/// breakpoints, emitting the grid samples after the first; its work is added to `stats`.
fn dop853_run(
    sys: &mut VaryingClosedLoop<'_>,
    z: &mut [f64],
    cfg: &RunConfig,
    (rtol, atol): (f64, f64),
    t_end: f64,
    stats: &mut Stats,
    emit: &mut dyn FnMut(u64, &[f64]) -> ControlFlow<()>,
) -> Result<(), SimError> {
    if t_end <= 0.0 {
        return Ok(());
    }
    let mut rk = AdaptiveRk::new(DOP853, z.len(), AdaptiveConfig::hairer(&DOP853, rtol, atol))?;
    let mut bounds: Vec<f64> = cfg
        .input
        .breakpoints()
        .into_iter()
        .filter(|b| *b > 0.0 && *b < t_end)
        .collect();
    bounds.dedup();
    bounds.push(t_end);
    let mut t = 0.0;
    for b in bounds {
        sys.start_segment(t);
        let s = dop853_segment(&mut rk, sys, z, t, b, cfg.dt_s, emit)?;
        *stats += s;
        t = b;
    }
    Ok(())
}

fn dop853_segment(
    rk: &mut AdaptiveRk,
    sys: &mut VaryingClosedLoop<'_>,
    z: &mut [f64],
    t: f64,
    b: f64,
    dt: f64,
    emit: &mut dyn FnMut(u64, &[f64]) -> ControlFlow<()>,
) -> Result<Stats, SimError> {
    let mut stats = Stats::default();
    let mut start = t;
    let k0 = match on_grid(t, dt) {
        Some(k) => k,
        None => {
            let k = (t / dt).ceil() as u64;
            let tg = k as f64 * dt;
            if tg >= b {
                let s = rk.integrate(sys, t, z, b, Output::Ends, |_, _| {})?;
                return Ok(s);
            }
            let s = rk.integrate(sys, t, z, tg, Output::Ends, |_, _| {})?;
            stats += s;
            if emit(k, z).is_break() {
                return Err(SimError::Cancelled { t_s: tg });
            }
            start = tg;
            k
        }
    };
    if b - start <= GRID_SNAP * dt {
        return Ok(stats);
    }
    let mut j: u64 = 0;
    let s = rk.integrate_while(sys, start, z, b, Output::Uniform { step_s: dt }, |_, x| {
        let flow = if j > 0 {
            emit(k0 + j, x)
        } else {
            ControlFlow::Continue(())
        };
        j += 1;
        flow
    })?;
    stats += s;
    Ok(stats)
}

//! Adaptive embedded Runge–Kutta with PI step-size control and dense output.
//!
//! **Error norm** (Hairer–Nørsett–Wanner I, §II.4, eq. (4.11)): with
//! `sc_i = atol + rtol·max(|x_i|, |x_new_i|)`, `err = sqrt(mean((e_i / sc_i)²))`, where `e` is
//! the embedded error estimate of the tableau (for DOP853 Hairer's blended 5th/3rd-order
//! estimate). A step is accepted when `err ≤ 1`.
//!
//! **Step control** (the Lund-stabilised PI controller of HNW I §II.4 and Hairer's
//! `dopri5.f`/`dop853.f`, Gustafsson 1991):
//!
//! ```text
//! h_new = h · clamp( safety · err^{−α} · err_prev^{β},  fac_min, fac_max ),
//! α = 1/q − 0.75 β,   q = the tableau's controller order (5 for DP5(4), 8 for DOP853),
//! ```
//!
//! with `err_prev` the error of the last accepted step (floored at 1e-4, as Hairer does).
//! After a rejection the step shrinks by `max(fac_min, safety·err^{−1/q})`, and the next
//! accepted step may not grow. Non-finite stage values count as `err = ∞` (a rejection with
//! `fac_min`), so a too-large step into a singular region is retried smaller; a state that
//! is still non-finite when the step underflows ends the run with
//! [`SimError::StepSizeTooSmall`].
//!
//! **Discontinuities** (a doublet's switch, a controller mode change): integrate piecewise,
//! one [`AdaptiveRk::integrate`] call per smooth segment; each call restarts the controller.
//!
//! **Output**: [`Output::Uniform`] emits samples at `t0 + k·Δ` by the method's dense output
//! without restricting the step (DOP853 spends its three extra stages only in steps that
//! contain a sample).

use super::dense::Dense;
use super::dop853_coeffs as d8;
use super::kernel::Kernel;
use super::tableau::{DenseOutput, ErrorEstimator, Tableau};
use super::{OdeSystem, Stats, combine_sparse, nonzeros};
use crate::SimError;
use std::ops::ControlFlow;

/// Tolerances and controller settings of an adaptive run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveConfig {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// First step; `None` selects it by Hairer's `hinit` (HNW I §II.4, p. 169).
    pub h_init_s: Option<f64>,
    /// Largest step allowed (default ∞).
    pub h_max_s: f64,
    /// Budget of steps, accepted plus rejected (default 10⁸: a 10-orbit run at DOP853's
    /// typical 1–2 s steps needs ~10⁵; the cap only stops runaways).
    pub max_steps: u64,
    /// Safety factor (default 0.9, Hairer's `safe`): aims the next error at 0.9^q of the
    /// tolerance so that few steps are rejected.
    pub safety: f64,
    /// Smallest step ratio (default 0.2, Hairer's `1/fac1` of DOPRI5).
    pub fac_min: f64,
    /// Largest step ratio (default 10, Hairer's `1/fac2` of DOPRI5).
    pub fac_max: f64,
    /// PI memory exponent β (default 0.04, Hairer's recommended stabilisation for DOPRI5; 0
    /// gives the classical I controller).
    pub beta: f64,
}

impl AdaptiveConfig {
    /// Defaults (see the fields) with the given tolerances.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            h_init_s: None,
            h_max_s: f64::INFINITY,
            max_steps: 100_000_000,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta: 0.04,
        }
    }

    /// The defaults of Hairer's codes for `tableau`, with the given tolerances: for DOP853
    /// those of `dop853.f` (safety 0.9, step ratio in [0.333, 6], β = 0: the plain I
    /// controller, whose error target 0.9⁸ ≈ 0.43 is also scipy's), otherwise those of
    /// `dopri5.f` ([`AdaptiveConfig::new`]: ratio in [0.2, 10], β = 0.04).
    ///
    /// `dop853.f` couples its memory exponent as α = 1/8 − 0.2 β, [`AdaptiveConfig::new`]'s
    /// engine as α = 1/q − 0.75 β (dopri5's); with β = 0 both are 1/8.
    pub fn hairer(tableau: &Tableau, rtol: f64, atol: f64) -> Self {
        let base = Self::new(rtol, atol);
        match tableau.error {
            ErrorEstimator::Dop853 => Self {
                fac_min: 0.333,
                fac_max: 6.0,
                beta: 0.0,
                ..base
            },
            _ => base,
        }
    }

    fn validate(&self) -> Result<(), SimError> {
        let bad = |what, expected, v: f64| {
            Err(SimError::InvalidArgument {
                what,
                expected,
                found: v.to_string(),
            })
        };
        if !(self.rtol.is_finite() && self.rtol >= 0.0) {
            return bad("rtol", "a finite tolerance >= 0", self.rtol);
        }
        if !(self.atol.is_finite() && self.atol >= 0.0) || self.atol + self.rtol == 0.0 {
            return bad("atol", "a finite tolerance >= 0, not both zero", self.atol);
        }
        if let Some(h) = self.h_init_s
            && !(h.is_finite() && h > 0.0)
        {
            return bad("h_init_s", "a finite step > 0", h);
        }
        if self.h_max_s.is_nan() || self.h_max_s <= 0.0 {
            return bad("h_max_s", "a step > 0", self.h_max_s);
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return bad("safety", "a factor in (0, 1]", self.safety);
        }
        if !(self.fac_min > 0.0 && self.fac_min < 1.0 && self.fac_max > 1.0) {
            return bad("fac_min", "0 < fac_min < 1 < fac_max", self.fac_min);
        }
        if !(0.0..0.2).contains(&self.beta) {
            return bad("beta", "a PI exponent in [0, 0.2)", self.beta);
        }
        Ok(())
    }
}

/// Where an adaptive run emits samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Output {
    /// At `t0` and at the end of every accepted step.
    Steps,
    /// At `t0 + k·step_s` for every such time up to `t_end`, by dense output (requires a
    /// tableau with a continuous extension).
    Uniform {
        /// Output spacing, seconds.
        step_s: f64,
    },
    /// Only at `t0` and `t_end`.
    Ends,
}

/// An adaptive integrator: a tableau, its settings and preallocated buffers.
#[derive(Debug, Clone)]
pub struct AdaptiveRk {
    tableau: Tableau,
    config: AdaptiveConfig,
    /// The stages, one after another ([`super::combine`]).
    k: Vec<f64>,
    y_new: Vec<f64>,
    scratch: Vec<f64>,
    /// DOP853's two error vectors (2 × dim) and a zero vector, for [`Self::error_norm`].
    err_vectors: Vec<f64>,
    zeros: Vec<f64>,
    /// The tableau's stage rows, weights and DOP853 error weights as nonzero (stage, weight)
    /// pairs (built once: the stage loop skips no zeros at run time).
    a_nz: Vec<Vec<(usize, f64)>>,
    b_nz: Vec<(usize, f64)>,
    e5_nz: Vec<(usize, f64)>,
    e3_nz: Vec<(usize, f64)>,
    /// DOP853's sums with the dimension and weights fixed at compile time, for dimensions
    /// 1–16 (the same values as the lists above, faster; [`super::kernel`]).
    kernel: Option<Kernel>,
    dense: Dense,
}

pub(crate) fn check_dims(sys_dim: usize, x_len: usize, work_dim: usize) -> Result<(), SimError> {
    if sys_dim != work_dim {
        return Err(SimError::Dimension {
            what: "system",
            expected: work_dim,
            found: sys_dim,
        });
    }
    if x_len != work_dim {
        return Err(SimError::Dimension {
            what: "x",
            expected: work_dim,
            found: x_len,
        });
    }
    Ok(())
}

/// `sqrt(mean((v_i / sc_i)²))` with `sc_i = atol + rtol·max(|a_i|, |b_i|)`.
fn rms_scaled(v: &[f64], a: &[f64], b: &[f64], c: &AdaptiveConfig) -> f64 {
    let s: f64 = v
        .iter()
        .zip(a.iter().zip(b))
        .map(|(vi, (ai, bi))| {
            let sc = c.atol + c.rtol * ai.abs().max(bi.abs());
            (vi / sc).powi(2)
        })
        .sum();
    (s / v.len() as f64).sqrt()
}

impl AdaptiveRk {
    /// An integrator for systems of dimension `dim`. Errors if the tableau has no error
    /// estimator or the settings are out of range.
    pub fn new(tableau: Tableau, dim: usize, config: AdaptiveConfig) -> Result<Self, SimError> {
        if tableau.error == ErrorEstimator::None {
            return Err(SimError::InvalidArgument {
                what: "tableau",
                expected: "an embedded pair",
                found: tableau.name.to_string(),
            });
        }
        config.validate()?;
        let n_k = match tableau.dense {
            DenseOutput::Dop853 => 16,
            _ => tableau.stages() + 1,
        };
        Ok(Self {
            tableau,
            config,
            k: vec![0.0; dim * n_k],
            y_new: vec![0.0; dim],
            scratch: vec![0.0; dim],
            err_vectors: vec![0.0; 2 * dim],
            zeros: vec![0.0; dim],
            a_nz: tableau.a.iter().map(|row| nonzeros(row)).collect(),
            b_nz: nonzeros(tableau.b),
            e5_nz: nonzeros(&d8::E5),
            e3_nz: nonzeros(&d8::B3),
            kernel: if tableau == super::DOP853 {
                Kernel::for_dim(dim)
            } else {
                None
            },
            dense: Dense::new(&tableau, dim),
        })
    }

    /// The method.
    pub fn tableau(&self) -> &Tableau {
        &self.tableau
    }

    /// The settings.
    pub fn config(&self) -> &AdaptiveConfig {
        &self.config
    }

    /// Local error norm of the step just computed (stages in `k`, result in `y_new`).
    fn error_norm(&mut self, x: &[f64], h: f64) -> f64 {
        let s = self.tableau.stages();
        let n = x.len();
        let err = match self.tableau.error {
            ErrorEstimator::None => 0.0,
            ErrorEstimator::Embedded { e } => {
                self.scratch.fill(0.0);
                for (ej, kj) in e.iter().zip(self.k.chunks_exact(n).take(s + 1)) {
                    for (v, ki) in self.scratch.iter_mut().zip(kj) {
                        *v += h * ej * ki;
                    }
                }
                rms_scaled(&self.scratch, x, &self.y_new, &self.config)
            }
            ErrorEstimator::Dop853 => {
                // e5 = Σ_j E5_j k_j and e3 = Σ_j B_j k_j − Σ BHH_j k_j (stage-wise sums over
                // whole vectors, so the small-dimension kernels of `combine` apply), then the
                // scaled norms.
                let (atol, rtol) = (self.config.atol, self.config.rtol);
                let (e5, e3) = match self.kernel {
                    Some(kern) => kern.error(x, &self.y_new, &self.k, atol, rtol),
                    None => {
                        let (e5v, e3v) = self.err_vectors.split_at_mut(n);
                        combine_sparse(e5v, &self.zeros, 1.0, &self.e5_nz, &self.k);
                        combine_sparse(e3v, &self.zeros, 1.0, &self.e3_nz, &self.k);
                        let (mut e5, mut e3) = (0.0, 0.0);
                        for (i, (xi, yi)) in x.iter().zip(&self.y_new).enumerate() {
                            let sc = atol + rtol * xi.abs().max(yi.abs());
                            e5 += (e5v[i] / sc).powi(2);
                            e3 += (e3v[i] / sc).powi(2);
                        }
                        (e5, e3)
                    }
                };
                let deno = e5 + 0.01 * e3;
                let deno = if deno > 0.0 { deno } else { 1.0 };
                h.abs() * e5 / (n as f64 * deno).sqrt()
            }
        };
        if err.is_finite() { err } else { f64::INFINITY }
    }

    /// Hairer's starting step (HNW I §II.4, "automatic selection of the initial step").
    fn initial_step<S: OdeSystem>(&mut self, sys: &mut S, t0: f64, x: &[f64], span: f64) -> f64 {
        let c = self.config;
        let f0 = &self.k[..x.len()];
        let d0 = rms_scaled(x, x, x, &c);
        let d1 = rms_scaled(f0, x, x, &c);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let h0 = h0.min(span);
        for i in 0..x.len() {
            self.scratch[i] = x[i] + h0 * f0[i];
        }
        sys.rhs(t0 + h0, &self.scratch, &mut self.y_new);
        for i in 0..x.len() {
            self.y_new[i] -= self.k[i];
        }
        let d2 = rms_scaled(&self.y_new, x, x, &c) / h0;
        let q = f64::from(self.tableau.order);
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / q)
        };
        (100.0 * h0).min(h1).min(c.h_max_s).min(span)
    }

    /// Integrates from `(t0_s, x)` to `t_end_s`, leaving the final state in `x` and calling
    /// `sink(t, x)` per [`Output`]. Allocation-free after [`AdaptiveRk::new`].
    pub fn integrate<S: OdeSystem, F: FnMut(f64, &[f64])>(
        &mut self,
        sys: &mut S,
        t0_s: f64,
        x: &mut [f64],
        t_end_s: f64,
        output: Output,
        mut sink: F,
    ) -> Result<Stats, SimError> {
        self.integrate_while(sys, t0_s, x, t_end_s, output, |t, x| {
            sink(t, x);
            ControlFlow::Continue(())
        })
    }

    /// [`Self::integrate`] with a sink that may stop the run: when it returns
    /// `ControlFlow::Break`, the integration ends there with [`SimError::Cancelled`] at that
    /// output's time (`x` holds the state of the last accepted step).
    pub fn integrate_while<S: OdeSystem, F: FnMut(f64, &[f64]) -> ControlFlow<()>>(
        &mut self,
        sys: &mut S,
        t0_s: f64,
        x: &mut [f64],
        t_end_s: f64,
        output: Output,
        mut sink: F,
    ) -> Result<Stats, SimError> {
        let cancelled = |t_s: f64| Err(SimError::Cancelled { t_s });
        check_dims(sys.dim(), x.len(), self.y_new.len())?;
        if !(t0_s.is_finite() && t_end_s.is_finite() && t_end_s > t0_s) {
            return Err(SimError::InvalidArgument {
                what: "t_end_s",
                expected: "a finite end time after t0_s",
                found: format!("t0 = {t0_s}, t_end = {t_end_s}"),
            });
        }
        let out_step = match output {
            Output::Uniform { step_s } => {
                if !(step_s.is_finite() && step_s > 0.0) {
                    return Err(SimError::InvalidArgument {
                        what: "output step_s",
                        expected: "a finite step > 0",
                        found: step_s.to_string(),
                    });
                }
                if self.tableau.dense == DenseOutput::None {
                    return Err(SimError::InvalidArgument {
                        what: "output",
                        expected: "a tableau with dense output for Output::Uniform",
                        found: self.tableau.name.to_string(),
                    });
                }
                Some(step_s)
            }
            _ => None,
        };
        if x.iter().any(|v| !v.is_finite()) {
            return Err(SimError::NonFiniteState { t_s: t0_s });
        }
        let tab = self.tableau;
        let s = tab.stages();
        let c = self.config;
        let mut stats = Stats::default();
        let n = x.len();
        sys.rhs(t0_s, x, &mut self.k[..n]);
        stats.n_rhs += 1;
        if self.k[..n].iter().any(|v| !v.is_finite()) {
            return Err(SimError::NonFiniteState { t_s: t0_s });
        }
        let span = t_end_s - t0_s;
        let mut h = match c.h_init_s {
            Some(h) => h.min(span),
            None => {
                stats.n_rhs += 1;
                self.initial_step(sys, t0_s, x, span)
            }
        };
        if sink(t0_s, x).is_break() {
            return cancelled(t0_s);
        }
        let mut next_out: u64 = 1;
        let q = f64::from(tab.controller_order);
        let alpha = 1.0 / q - 0.75 * c.beta;
        let mut err_prev: f64 = 1e-4;
        let mut rejected_last = false;
        let mut t = t0_s;
        loop {
            if stats.n_accepted + stats.n_rejected >= c.max_steps {
                return Err(SimError::MaxStepsExceeded {
                    t_s: t,
                    max_steps: c.max_steps,
                });
            }
            // Hairer's test: the step must change t in its last bits (0.1|h| > ε|t|).
            if 0.1 * h.abs() <= f64::EPSILON * t.abs() || h < f64::MIN_POSITIVE {
                return Err(SimError::StepSizeTooSmall { t_s: t, step_s: h });
            }
            // Last step lands exactly on t_end; also absorb a sliver (< 1e-3 h) left over.
            let last = t + h * 1.001 >= t_end_s;
            if last {
                h = t_end_s - t;
            }
            if let Some(kern) = self.kernel {
                // DOP853's 11 stages after the first, each call site with its row fixed.
                macro_rules! stages {
                    ($($i:literal)*) => {$({
                        let (done, rest) = self.k.split_at_mut($i * n);
                        kern.stage::<$i>(&mut self.scratch, x, h, done);
                        sys.rhs(t + tab.c[$i] * h, &self.scratch, &mut rest[..n]);
                    })*};
                }
                stages!(1 2 3 4 5 6 7 8 9 10 11);
                kern.stage::<12>(&mut self.y_new, x, h, &self.k);
            } else {
                for i in 1..s {
                    let (done, rest) = self.k.split_at_mut(i * n);
                    combine_sparse(&mut self.scratch, x, h, &self.a_nz[i], done);
                    sys.rhs(t + tab.c[i] * h, &self.scratch, &mut rest[..n]);
                }
                combine_sparse(&mut self.y_new, x, h, &self.b_nz, &self.k);
            }
            let t_new = if last { t_end_s } else { t + h };
            // The last stage f(t_new, y_new) (the next step's first): an embedded pair's e may
            // weigh it, so it comes before the error; DOP853's estimate reads only the 12
            // stages before it, so there it is evaluated after the error and only when the step
            // is accepted, as in Hairer's dop853.f (a rejected step costs 11 evaluations, not
            // 12; the same steps and values).
            let fsal_after_error = tab.error == ErrorEstimator::Dop853;
            if !fsal_after_error {
                sys.rhs(t_new, &self.y_new, &mut self.k[s * n..(s + 1) * n]);
                stats.n_rhs += 1;
            }
            stats.n_rhs += s as u64 - 1;
            let err = self.error_norm(x, h);
            if err <= 1.0 {
                if fsal_after_error {
                    sys.rhs(t_new, &self.y_new, &mut self.k[s * n..(s + 1) * n]);
                    stats.n_rhs += 1;
                }
                stats.n_accepted += 1;
                if let Some(dt) = out_step {
                    let mut prepared = false;
                    loop {
                        let t_out = t0_s + next_out as f64 * dt;
                        // 1e-12 relative: output times equal to t_new up to rounding use y_new.
                        let tol = 1e-12 * t_new.abs().max(dt);
                        if t_out > t_new + tol || t_out > t_end_s + tol {
                            break;
                        }
                        if (t_out - t_new).abs() <= tol {
                            if sink(t_out, &self.y_new).is_break() {
                                return cancelled(t_out);
                            }
                        } else {
                            if !prepared {
                                stats.n_rhs += self.dense.prepare(
                                    &tab,
                                    sys,
                                    t,
                                    h,
                                    x,
                                    &self.y_new,
                                    &mut self.k,
                                    &mut self.scratch,
                                );
                                prepared = true;
                            }
                            self.dense.eval(&tab, (t_out - t) / h, x, &mut self.scratch);
                            if sink(t_out, &self.scratch).is_break() {
                                return cancelled(t_out);
                            }
                        }
                        next_out += 1;
                    }
                }
                x.copy_from_slice(&self.y_new);
                // FSAL: the last stage is the next step's first.
                self.k.copy_within(s * n..(s + 1) * n, 0);
                t = t_new;
                if sys.project(t, x) {
                    sys.rhs(t, x, &mut self.k[..n]);
                    stats.n_rhs += 1;
                }
                if (output == Output::Steps || (last && output == Output::Ends))
                    && sink(t, x).is_break()
                {
                    return cancelled(t);
                }
                if last {
                    return Ok(stats);
                }
                // β = 0 (the I controller) needs no second power: one `pow` per step.
                let memory = if c.beta == 0.0 {
                    1.0
                } else {
                    err_prev.powf(c.beta)
                };
                // err^(−1/8) (DOP853's I controller) as three square roots: the same value to
                // rounding, without a `pow` call per step.
                let shrink = if alpha == 0.125 {
                    1.0 / err.sqrt().sqrt().sqrt()
                } else {
                    err.powf(-alpha)
                };
                let fac = c.safety * shrink * memory;
                let mut fac = fac.clamp(c.fac_min, c.fac_max);
                if rejected_last {
                    fac = fac.min(1.0);
                }
                err_prev = err.max(1e-4);
                h = (h * fac).min(c.h_max_s);
                rejected_last = false;
            } else {
                stats.n_rejected += 1;
                let fac = if err.is_finite() {
                    c.safety * err.powf(-1.0 / q)
                } else {
                    0.0
                };
                h *= fac.max(c.fac_min);
                rejected_last = true;
            }
        }
    }
}

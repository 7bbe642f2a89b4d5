//! ODE integrators: one explicit Runge–Kutta engine driven by Butcher tableaux, and a
//! Magnus exponential integrator for linear time-varying systems.
//!
//! - [`FixedRk`]: any tableau at a fixed step (RK4 for the paper-style runs; also DP5 and
//!   DOP853 without error control, for convergence studies).
//! - [`AdaptiveRk`]: embedded pairs with error control — Dormand–Prince 5(4) ([`DP54`]) and
//!   8(5,3) ([`DOP853`], Hairer's coefficients, blended error estimator, 7th-order dense
//!   output). PI step-size control, see [`AdaptiveConfig`].
//! - [`Magnus4`]: `x' = A(t) x + g(t)` by the 4th-order Magnus method with two Gauss points
//!   and an exact matrix exponential (see its module for why it suits the orbit-scale
//!   time variation of the closed loop).
//!
//! Systems implement [`OdeSystem`]; the state is a `&[f64]` of length [`OdeSystem::dim`] and
//! the derivative is written into a caller-owned buffer, so nothing allocates per call. The
//! stages are kept one after another in one buffer; for DOP853 and RK4 with 1–16 states the
//! stage sums run as functions with the dimension and the weights fixed at compile time
//! (`kernel`, the same sums as the general path bit for bit).
//!
//! Why not a crate (checked December 2026): `ode_solvers` 0.6.2 (DOP853, DOPRI5) takes `&self`
//! systems, stores every output in vectors and ties the state to its own nalgebra types;
//! `diffsol` 0.19 offers BDF, SDIRK and an explicit RK whose only tableau is Tsitouras 5(4)
//! (no DOP853), with a heavy dependency tree (faer, diffsl). Neither streams samples to a
//! callback at a fixed output step without restricting the step, nor has a Magnus method, so
//! the engine is written once here, tableau-driven.
//!
//! Time runs forward only (`t_end > t0`).
//!
//! ```
//! use sim::integrate::{AdaptiveConfig, AdaptiveRk, DOP853, OdeSystem, Output};
//!
//! struct Oscillator; // x'' = -x
//! impl OdeSystem for Oscillator {
//!     fn dim(&self) -> usize { 2 }
//!     fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
//!         dx[0] = x[1];
//!         dx[1] = -x[0];
//!     }
//! }
//!
//! let mut rk = AdaptiveRk::new(DOP853, 2, AdaptiveConfig::new(1e-10, 1e-14))?;
//! let mut x = [1.0, 0.0];
//! let mut rows = Vec::new(); // or write CSV lines here
//! let stats = rk.integrate(&mut Oscillator, 0.0, &mut x, 10.0, Output::Uniform { step_s: 0.5 },
//!     |t, x| rows.push((t, x[0])))?;
//! assert_eq!(rows.len(), 21);
//! assert!((x[0] - 10f64.cos()).abs() < 1e-8);
//! assert!(stats.n_accepted > 0);
//! # Ok::<(), sim::SimError>(())
//! ```

pub mod adaptive;
mod dense;
pub mod dop853_coeffs;
pub mod expm;
pub mod fixed;
mod kernel;
pub mod magnus;
pub mod tableau;

pub use adaptive::{AdaptiveConfig, AdaptiveRk, Output};
pub use fixed::FixedRk;
pub use magnus::{LinearTimeVarying, LtvOde, Magnus4};
pub use tableau::{DOP853, DP54, RK4, Tableau};

/// A first-order system `x' = f(t, x)`.
pub trait OdeSystem {
    /// Dimension of the state.
    fn dim(&self) -> usize;
    /// Writes `f(t, x)` into `dx` (both of length [`OdeSystem::dim`]). Must not allocate in
    /// hot loops; may update internal caches (hence `&mut self`).
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]);
    /// Projects an accepted state back onto an invariant manifold (e.g. renormalises a
    /// quaternion) and returns whether it changed `x`. Called after every accepted step:
    /// uniform-grid samples inside the step come from the unprojected interpolant, step-end
    /// samples are the projected state. When it returns `true` the adaptive engine
    /// re-evaluates `f(t, x)` for the next step (one extra RHS call). Default: no projection.
    fn project(&mut self, _t: f64, _x: &mut [f64]) -> bool {
        false
    }
}

/// Work counters of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand-side evaluations.
    pub n_rhs: u64,
    /// Accepted steps.
    pub n_accepted: u64,
    /// Rejected steps.
    pub n_rejected: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, s: Stats) {
        self.n_rhs += s.n_rhs;
        self.n_accepted += s.n_accepted;
        self.n_rejected += s.n_rejected;
    }
}

/// `y = x + h Σ_j a_j k_j` over the given stages (no allocation). Zero weights are skipped.
/// The stages are stored one after another in `k` (stage j at `k[j·n..(j+1)·n]`, n = `y.len()`);
/// `a` may be shorter than the number of stages. Small dimensions (≤ 16: every closed loop and
/// the nonlinear plant) run a copy with the dimension known at compile time, whose sums stay in
/// registers.
#[inline]
pub(crate) fn combine(y: &mut [f64], x: &[f64], h: f64, a: &[f64], k: &[f64]) {
    macro_rules! dispatch {
        ($($m:literal)*) => {
            match y.len() {
                $($m => combine_fixed::<$m>(y, x, h, a, k),)*
                _ => combine_any(y, x, h, a, k),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
}

#[inline(always)]
fn combine_fixed<const N: usize>(y: &mut [f64], x: &[f64], h: f64, a: &[f64], k: &[f64]) {
    let (k, _) = k.as_chunks::<N>();
    let mut acc = [0.0; N];
    for (aj, kj) in a.iter().zip(k) {
        if *aj == 0.0 {
            continue;
        }
        for i in 0..N {
            acc[i] += aj * kj[i];
        }
    }
    let x: &[f64; N] = x.try_into().expect("x has the state's dimension");
    let y: &mut [f64; N] = y.try_into().expect("y has the state's dimension");
    for i in 0..N {
        y[i] = x[i] + h * acc[i];
    }
}

fn combine_any(y: &mut [f64], x: &[f64], h: f64, a: &[f64], k: &[f64]) {
    y.copy_from_slice(x);
    for (aj, kj) in a.iter().zip(k.chunks_exact(y.len())) {
        if *aj == 0.0 {
            continue;
        }
        let f = h * aj;
        for (yi, ki) in y.iter_mut().zip(kj) {
            *yi += f * ki;
        }
    }
}

/// The nonzero weights of a row of a tableau as (stage, weight) pairs, for [`combine_sparse`].
pub(crate) fn nonzeros(a: &[f64]) -> Vec<(usize, f64)> {
    a.iter()
        .enumerate()
        .filter(|(_, w)| **w != 0.0)
        .map(|(j, w)| (j, *w))
        .collect()
}

/// [`combine`] over the nonzero weights only (`a` from [`nonzeros`]; DOP853's stage rows are a
/// quarter zeros): the same sums in the same order.
#[inline]
pub(crate) fn combine_sparse(y: &mut [f64], x: &[f64], h: f64, a: &[(usize, f64)], k: &[f64]) {
    macro_rules! dispatch {
        ($($m:literal)*) => {
            match y.len() {
                $($m => combine_sparse_fixed::<$m>(y, x, h, a, k),)*
                _ => {
                    let n = y.len();
                    y.copy_from_slice(x);
                    for &(j, aj) in a {
                        let f = h * aj;
                        for (yi, ki) in y.iter_mut().zip(&k[j * n..(j + 1) * n]) {
                            *yi += f * ki;
                        }
                    }
                }
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
}

#[inline(always)]
fn combine_sparse_fixed<const N: usize>(
    y: &mut [f64],
    x: &[f64],
    h: f64,
    a: &[(usize, f64)],
    k: &[f64],
) {
    let (k, _) = k.as_chunks::<N>();
    let mut acc = [0.0; N];
    for &(j, aj) in a {
        let kj = &k[j];
        for i in 0..N {
            acc[i] += aj * kj[i];
        }
    }
    let x: &[f64; N] = x.try_into().expect("x has the state's dimension");
    let y: &mut [f64; N] = y.try_into().expect("y has the state's dimension");
    for i in 0..N {
        y[i] = x[i] + h * acc[i];
    }
}

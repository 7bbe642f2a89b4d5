//! The transition matrices `Φ_k = Φ(t_k, t_(k−1))` of K equal intervals of one period.
//!
//! Each is one step of the 4th-order Magnus method with an exact exponential (the homogeneous
//! form of [`Magnus4`](crate::integrate::Magnus4), same nodes and formula):
//! ```text
//! t_(1,2) = t_(k−1) + (1/2 ∓ √3/6) h,   Ω = (h/2)(A1 + A2) + (√3/12) h² [A2, A1],   Φ_k = e^Ω
//! ```
//! exact for constant `A` whatever `h`, local error O(h⁵) in the variation of `A(t)` only.
//! The intervals are independent, so they are computed in parallel (rayon, chunks of
//! [`CHUNK`] intervals, one copy of the system and one exponential workspace per chunk).
//!
//! Each interval also records `tr Ω = (h/2)(tr A1 + tr A2)` (the commutator is traceless):
//! `det Φ_k = e^(tr Ω)` exactly for the Magnus factor (Liouville's formula with the same
//! two-point Gauss rule), so `Σ_k tr Ω_k = ln det M` whatever the rounding of the factors'
//! fastest direction ([`super::periodic_qr`] uses it for a fast mode the factors do not resolve).

use super::system::PeriodicSystem;
use crate::integrate::expm::{Expm, matmul};
use nalgebra::DMatrix;
use rayon::prelude::*;

/// Intervals per parallel task: large enough that the per-task setup (a copy of the system,
/// the workspace) is negligible, small enough to balance two to eight cores.
pub const CHUNK: usize = 256;

/// The K transition matrices of one period, column-major `n × n` each, interval k at
/// `k·n² .. (k+1)·n²`.
#[derive(Debug, Clone)]
pub struct Transitions {
    /// Dimension n.
    pub n: usize,
    /// Number of intervals K.
    pub intervals: usize,
    /// Interval length h = T/K, s.
    pub step_s: f64,
    /// The matrices.
    pub data: Vec<f64>,
    /// `tr Ω_k = ln det Φ_k` of each interval (module docs).
    pub log_det: Vec<f64>,
}

impl Transitions {
    /// `ln det M = Σ_k tr Ω_k`, summed in interval order (deterministic).
    pub fn log_det_total(&self) -> f64 {
        self.log_det.iter().sum()
    }

    /// Φ_k as a slice (column-major).
    pub fn factor(&self, k: usize) -> &[f64] {
        let nn = self.n * self.n;
        &self.data[k * nn..(k + 1) * nn]
    }
}

/// The transition matrices of `intervals` equal intervals of one period of `sys`.
pub fn transitions<S: PeriodicSystem>(sys: &S, intervals: usize) -> Transitions {
    let n = sys.dim();
    let nn = n * n;
    let h = sys.period_s() / intervals as f64;
    let mut data = vec![0.0; intervals * nn];
    let mut log_det = vec![0.0; intervals];
    data.par_chunks_mut(CHUNK * nn)
        .zip(log_det.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(c, (out, traces))| {
            let mut s = sys.clone();
            let mut a1 = DMatrix::zeros(n, n);
            let mut a2 = DMatrix::zeros(n, n);
            let mut omega = DMatrix::zeros(n, n);
            let mut phi = DMatrix::zeros(n, n);
            let mut p12 = DMatrix::zeros(n, n);
            let mut p21 = DMatrix::zeros(n, n);
            let mut expm = Expm::new(n);
            let d = 3f64.sqrt() / 6.0;
            let k_comm = 3f64.sqrt() / 12.0 * h * h;
            for (j, (slot, tr)) in out.chunks_exact_mut(nn).zip(traces).enumerate() {
                let k = c * CHUNK + j;
                // t_(k−1) = k·h exactly from the index (no accumulated rounding of t).
                let t0 = k as f64 * h;
                s.a_at(t0 + (0.5 - d) * h, &mut a1);
                s.a_at(t0 + (0.5 + d) * h, &mut a2);
                *tr = 0.5 * h * (a1.trace() + a2.trace());
                omega.copy_from(&a1);
                omega += &a2;
                omega *= 0.5 * h;
                matmul(&a2, &a1, &mut p21);
                matmul(&a1, &a2, &mut p12);
                for ((o, x), y) in omega.iter_mut().zip(p21.iter()).zip(p12.iter()) {
                    *o += k_comm * (x - y);
                }
                expm.exp_into(&omega, &mut phi);
                slot.copy_from_slice(phi.as_slice());
            }
        });
    Transitions {
        n,
        intervals,
        step_s: h,
        data,
        log_det,
    }
}

//! The settled part of a time-invariant run by powers of Φ: only the requested rows are formed.
//!
//! Once the input has settled (after its last breakpoint, [`super::exact::GridInput`]) the
//! exact-hold recurrence is `z_(k+1) = Φ z_k + Γ0 u` with a constant `u`, so from the state at
//! `k` the next [`CHUNK`] samples are independent products
//!
//! ```text
//! z_(k+j) = Φ^j z_k + F_j u,    F_j = Σ_(i<j) Φ^i Γ0,    j = 1 … C,
//! ```
//!
//! and a row `r` of them (an angle, times its factor) is `W_r,j · z_k + f F_j[r] u` with the
//! row weights `W_r,j = f Φ^j[r, :]` computed once. A chunk then costs `rows × n` multiply–adds
//! per sample, all independent (vectorised over `j`), plus one advance `z_(k+C) = Φ^C z_k +
//! F_C u` per chunk, instead of the `n × n` of a dense step per sample on one dependent chain:
//! for the three angles of an 8-state loop 24 instead of 64, and no other state is formed.
//!
//! # Rounding
//! `Φ^j` and `F_j` are formed by `j` products (relative error ≲ `j n ε` each, Higham, *Accuracy
//! and Stability of Numerical Algorithms*, §3.5), used `N / C` times over a run of `N` steps
//! instead of `Φ` used `N` times: the accumulated rounding is of the same order as the
//! step-by-step recurrence's (`N n ε` relative to the largest state for a loop whose modes are
//! all slow on the step), which the tests bound against [`super::exact::run_exact`].
//!
//! # Non-finite states
//! A chunk whose rows or end state are not all finite is redone step by step from its start,
//! so the run ends at the first sample with a non-finite state exactly as the dense path does.

use super::exact::{ExactStats, fixed_matrix, matvec};
use super::modal::{BLOCK_LEN, SampleBlock};
use nalgebra::DMatrix;

/// Samples per chunk (a divisor of [`BLOCK_LEN`]; the row weights, `rows × n × C` doubles,
/// 6 kB for three rows of 8 states, stay in the first-level cache).
pub const CHUNK: usize = 32;

const _: () = assert!(BLOCK_LEN.is_multiple_of(CHUNK));

/// Samples gathered into blocks of [`BLOCK_LEN`] for a [`SampleBlock`] sink.
pub(super) struct Gather {
    /// `out[r][i]`: row `r` at sample `k0 + i`.
    pub out: Vec<[f64; BLOCK_LEN]>,
    /// δe_ref at each sample.
    pub u: [f64; BLOCK_LEN],
    /// Index of the block's first sample.
    pub k0: u64,
    /// Samples in the block so far.
    pub len: usize,
}

impl Gather {
    pub(super) fn new(rows: usize) -> Self {
        Self {
            out: vec![[0.0; BLOCK_LEN]; rows],
            u: [0.0; BLOCK_LEN],
            k0: 0,
            len: 0,
        }
    }

    /// Adds sample `k` (state `z`, input `uk`), handing the block on when it is full.
    #[inline]
    pub(super) fn push<S: FnMut(&SampleBlock<'_>)>(
        &mut self,
        k: u64,
        z: &[f64],
        uk: f64,
        rows: &[(usize, f64)],
        sink: &mut S,
    ) {
        if self.len == 0 {
            self.k0 = k;
        }
        for (o, &(r, f)) in self.out.iter_mut().zip(rows) {
            o[self.len] = z[r] * f;
        }
        self.u[self.len] = uk;
        self.len += 1;
        if self.len == BLOCK_LEN {
            self.flush(sink);
        }
    }

    /// Hands on the samples gathered so far, if any.
    pub(super) fn flush<S: FnMut(&SampleBlock<'_>)>(&mut self, sink: &mut S) {
        if self.len > 0 {
            sink(&SampleBlock {
                k0: self.k0,
                len: self.len,
                rows: &self.out,
                u: &self.u[..self.len],
            });
            self.len = 0;
        }
    }
}

/// The settled recurrence: `Φ` (column-major), `Γ0 u` and the row weights of a chunk.
struct Settled<const N: usize> {
    phi: [[f64; N]; N],
    /// `Γ0 u`.
    f1: [f64; N],
    /// `Φ^C` and `F_C u`.
    phi_c: [[f64; N]; N],
    f_c: [f64; N],
    /// Per row: `w[c][j] = f Φ^(j+1)[r, c]`, and `bias[j] = f F_(j+1)[r] u`.
    w: Vec<[[f64; CHUNK]; N]>,
    bias: Vec<[f64; CHUNK]>,
}

impl<const N: usize> Settled<N> {
    fn new(phi: &DMatrix<f64>, g0: &[f64], u: f64, rows: &[(usize, f64)]) -> Self {
        let p = fixed_matrix::<N>(phi);
        let mut f1 = [0.0; N];
        for (f, g) in f1.iter_mut().zip(g0) {
            *f = g * u;
        }
        let mut w = vec![[[0.0; CHUNK]; N]; rows.len()];
        let mut bias = vec![[0.0; CHUNK]; rows.len()];
        // P = Φ^j and F = F_j u, from j = 1.
        let mut pj = p;
        let mut fj = f1;
        for j in 0..CHUNK {
            for (ri, &(r, f)) in rows.iter().enumerate() {
                for c in 0..N {
                    w[ri][c][j] = f * pj[c][r];
                }
                bias[ri][j] = f * fj[r];
            }
            if j + 1 < CHUNK {
                let next_f = matvec(&p, &fj);
                for i in 0..N {
                    fj[i] = next_f[i] + f1[i];
                }
                let prev = pj;
                for (col, prev_col) in pj.iter_mut().zip(&prev) {
                    *col = matvec(&p, prev_col);
                }
            }
        }
        Self {
            phi: p,
            f1,
            phi_c: pj,
            f_c: fj,
            w,
            bias,
        }
    }

    #[inline]
    fn step(&self, x: &[f64; N]) -> [f64; N] {
        let mut y = matvec(&self.phi, x);
        for (yi, fi) in y.iter_mut().zip(&self.f1) {
            *yi += fi;
        }
        y
    }

    /// The rows of the chunk after `x` into `out[r][at .. at + C]`, its end state, and the
    /// sum of the rows: not finite if any row is not (or, rarely, if the finite rows' sum
    /// overflows: a screen, [`run_settled`] then redoes the chunk step by step).
    #[inline(never)]
    fn chunk(&self, x: &[f64; N], out: &mut [[f64; BLOCK_LEN]], at: usize) -> ([f64; N], f64) {
        let mut screen = [0.0; 8];
        for ((o, w), b) in out.iter_mut().zip(&self.w).zip(&self.bias) {
            let o: &mut [f64; CHUNK] = (&mut o[at..at + CHUNK]).try_into().expect("a chunk");
            // Eight samples at a time, their sums in four SSE2 registers while the columns
            // stream past (constant bounds: unrolled over the columns, vectorised over the
            // samples).
            for g in 0..CHUNK / 8 {
                let mut acc = [0.0; 8];
                acc.copy_from_slice(&b[g * 8..g * 8 + 8]);
                for c in 0..N {
                    let xc = x[c];
                    let wc = &w[c];
                    for t in 0..8 {
                        acc[t] += wc[g * 8 + t] * xc;
                    }
                }
                for t in 0..8 {
                    screen[t] += acc[t];
                }
                o[g * 8..g * 8 + 8].copy_from_slice(&acc);
            }
        }
        let mut y = matvec(&self.phi_c, x);
        for (yi, fi) in y.iter_mut().zip(&self.f_c) {
            *yi += fi;
        }
        (y, screen.iter().sum())
    }
}

/// The run from sample `k` (augmented state `z`, length `N`) to the last sample `n_samples −
/// 1` under the settled input `u`, every sample's `rows` gathered into `gather` and handed to
/// `sink`. Steps and a non-finite end go into `stats` as in [`super::exact::run_exact`].
#[allow(clippy::too_many_arguments)] // the run's pieces, one call site
pub(super) fn run_settled<const N: usize, S: FnMut(&SampleBlock<'_>)>(
    phi: &DMatrix<f64>,
    g0: &[f64],
    u: f64,
    z: &[f64],
    mut k: u64,
    n_samples: u64,
    dt_s: f64,
    rows: &[(usize, f64)],
    gather: &mut Gather,
    sink: &mut S,
    stats: &mut ExactStats,
) {
    let s = Settled::<N>::new(phi, g0, u, rows);
    let mut x = [0.0; N];
    x.copy_from_slice(z);
    let last = n_samples - 1;
    // One step at a time up to a block boundary, chunks while they fit, then the tail.
    let mut chunks_ok = true;
    while k < last {
        if chunks_ok && gather.len.is_multiple_of(CHUNK) && k + CHUNK as u64 <= last {
            let at = gather.len;
            let (y, screen) = s.chunk(&x, &mut gather.out, at);
            if screen.is_finite() && y.iter().all(|v| v.is_finite()) {
                if at == 0 {
                    gather.k0 = k + 1;
                }
                gather.u[at..at + CHUNK].fill(u);
                gather.len += CHUNK;
                if gather.len == BLOCK_LEN {
                    gather.flush(sink);
                }
                x = y;
                k += CHUNK as u64;
                stats.steps += CHUNK as u64;
                continue;
            }
            // Redo this chunk (and the rest) step by step: it stops at the first non-finite
            // state.
            chunks_ok = false;
        }
        x = s.step(&x);
        k += 1;
        stats.steps += 1;
        if !x.iter().all(|v| v.is_finite()) {
            stats.non_finite_at_s = Some(k as f64 * dt_s);
            break;
        }
        gather.push(k, &x, u, rows, sink);
    }
    gather.flush(sink);
}

//! Time-invariant runs in blocks of samples, in the loop's real modal basis when it has a
//! well-conditioned one ([`lti::timeresp::modal`]), else by the dense recurrence of [`super::exact`]
//! (its settled part by powers of Φ, `super::powers`: the headline path, see
//! [`super::report::run_with_metrics`]).
//!
//! The same exact-hold recurrence as [`super::exact`] (the bias augmentation, the impulse's
//! jump, the split of steps at interior breakpoints, the first-order hold of sampled inputs),
//! with the state in modal coordinates `w = T⁻¹ z`, laid out as one `(x_b, y_b)` pair per
//! diagonal block `b` (a real mode has `y_b ≡ 0` and a zero coupling), so that a step is
//!
//! ```text
//! x_b ← a_b x_b + c_b y_b + f_b,    y_b ← d_b x_b + e_b y_b + g_b        (all blocks b at once)
//! ```
//!
//! with the forcing `(f, g) = Γ0_m u_k + Γ1_m (u_(k+1) − u_k)` computed off the dependent chain
//! (constant once the input has settled after its last breakpoint). The states are stored
//! per block of [`BLOCK_LEN`] samples, and only the rows the caller asks for are formed,
//! `z_r = Σ_b T[r, x_b] x_b + T[r, y_b] y_b`, as one vectorised pass over the block: a run
//! that only needs its three angles (the metrics) never forms the other states. A step
//! containing an interior breakpoint is taken in the original coordinates (`z = T w`, the
//! exact split sub-steps, `w = T⁻¹ z`).
//!
//! The modal basis is used for loops without a bias state (the paper models; the physical
//! model's bias is balanced at equilibrium by modal components that cancel in `z = T w`,
//! measured 1.9e-9 of the largest angle off the dense run over 300 s, so those run densely)
//! when [`lti::timeresp::ModalHold`] accepts the basis and its drift from the dense
//! recurrence, measured on a probe of 2000 steps ([`ModalHold::drift_per_step`]), is at most
//! `n ε` per step relative to the largest state: the rounding the dense recurrence itself
//! adds per step (an `n`-term inner product per state, Higham, *Accuracy and Stability of
//! Numerical Algorithms*, §3.1). Both paths then accumulate rounding at the same rate; the
//! paper's lateral loop drifts 1.0e-15 per step (n ε = 1.8e-15), so over the 60,000 steps of
//! the tests the two agree to ~6e-11, and over the 7.2 million steps of ten orbits to ~7e-9
//! of the largest state, the order of either path's own rounding there.
//!
//! Non-finite states end the run at the first sample with a non-finite modal coordinate or
//! requested row (that sample and the later ones are not emitted).

use super::ClosedLoop;
use super::exact::{
    ExactStats, GridInput, MAX_FIXED, augmented, hold, initial_augmented, interior_breaks,
    run_exact, split_step,
};
use super::powers::{Gather, run_settled};
use crate::SimError;
use lti::timeresp::{ModalBlock, ModalHold};
use scenario::ReferenceInput;

/// Samples per block handed to the sink (the block's states, 2 × blocks × 128 f64, stay in
/// the first-level cache).
pub const BLOCK_LEN: usize = 128;

/// Most diagonal blocks of the modal path (a larger loop runs densely).
pub const MAX_BLOCKS: usize = 12;

/// Steps of the probe that measures the modal recurrence's drift from the dense one.
const PROBE_STEPS: usize = 2000;

/// Which basis a block run used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Basis {
    /// The real modal basis.
    Modal,
    /// The dense recurrence ([`super::exact`]): the modal basis was refused or not asked for.
    Dense,
}

/// A block of consecutive samples `k0 .. k0 + len`.
#[derive(Debug)]
pub struct SampleBlock<'a> {
    /// Index of the first sample.
    pub k0: u64,
    /// Number of samples (≤ [`BLOCK_LEN`]).
    pub len: usize,
    /// `rows[r][i]`: the requested state row `r` (scaled) at sample `k0 + i`.
    pub rows: &'a [[f64; BLOCK_LEN]],
    /// δe_ref at each sample (the right limit for piecewise-constant inputs), `len` values.
    pub u: &'a [f64],
}

/// Runs the nominal loop `cl` from `z0` for `n_samples` samples at `dt_s`, handing blocks of
/// samples with the state rows `rows` (each `(state index, factor)`: the row times the factor)
/// to `sink`. `modal = false` forces the dense recurrence (for comparisons).
#[allow(clippy::too_many_arguments)] // the run's pieces, one call site per caller
pub fn run_exact_blocks<S: FnMut(&SampleBlock<'_>)>(
    cl: &ClosedLoop,
    z0: &[f64],
    dt_s: f64,
    n_samples: u64,
    input: &ReferenceInput,
    rows: &[(usize, f64)],
    modal: bool,
    mut sink: S,
) -> Result<(ExactStats, Basis), SimError> {
    let (a, b, with_bias) = augmented(cl);
    let d = hold(&a, &b, dt_s)?;
    // A bias state (the physical model's roll torque, a constant 1 with eigenvalue 0) is
    // balanced at equilibrium by modal components that cancel in z = T w; that cancellation
    // costs more than the probe shows (θ of the physical directional loop: 1.9e-9 of the
    // largest angle off the dense run over 300 s), so such runs stay dense.
    let m = if modal && !with_bias {
        ModalHold::new(&d)?
    } else {
        None
    };
    // The modal run may drift from the dense one per step no more than the dense recurrence's
    // own rounding per step (module docs).
    let accept = |m: &ModalHold| {
        m.blocks().len() <= MAX_BLOCKS
            && m.drift_per_step(&d, PROBE_STEPS) <= a.nrows() as f64 * f64::EPSILON
    };
    let Some(m) = m.filter(accept) else {
        return dense_blocks(cl, z0, dt_s, n_samples, input, rows, sink);
    };
    let na = a.nrows();
    let mut z = initial_augmented(z0, &b, with_bias, input);
    // Block layout (module docs): coordinate of x_b and y_b (None for a real mode).
    let nb = m.blocks().len();
    let coords: Vec<(usize, Option<usize>)> = m
        .blocks()
        .iter()
        .map(|blk| match *blk {
            ModalBlock::Real { index, .. } => (index, None),
            ModalBlock::Pair { index, .. } => (index, Some(index + 1)),
        })
        .collect();
    let mut p = Params::default();
    for (bi, blk) in m.blocks().iter().enumerate() {
        let (ix, iy) = coords[bi];
        match *blk {
            ModalBlock::Real { a, .. } => p.a[bi] = a,
            ModalBlock::Pair { a, .. } => {
                p.a[bi] = a[0];
                p.c[bi] = a[1];
                p.d[bi] = a[2];
                p.e[bi] = a[3];
            }
        }
        p.g0x[bi] = m.gamma0()[(ix, 0)];
        p.g1x[bi] = m.gamma1()[(ix, 0)];
        if let Some(iy) = iy {
            p.g0y[bi] = m.gamma0()[(iy, 0)];
            p.g1y[bi] = m.gamma1()[(iy, 0)];
        }
    }
    if input.is_piecewise_constant() {
        // Zero-order hold: no first-order term (as the dense path).
        p.g1x = [0.0; MAX_BLOCKS];
        p.g1y = [0.0; MAX_BLOCKS];
    }
    // Output rows in block coordinates, the factor folded in.
    let tr: Vec<([f64; MAX_BLOCKS], [f64; MAX_BLOCKS])> = rows
        .iter()
        .map(|&(r, f)| {
            let mut tx = [0.0; MAX_BLOCKS];
            let mut ty = [0.0; MAX_BLOCKS];
            for (bi, &(ix, iy)) in coords.iter().enumerate() {
                tx[bi] = m.t()[(r, ix)] * f;
                if let Some(iy) = iy {
                    ty[bi] = m.t()[(r, iy)] * f;
                }
            }
            (tx, ty)
        })
        .collect();
    let to_modal = |z: &[f64], x: &mut [f64; MAX_BLOCKS], y: &mut [f64; MAX_BLOCKS]| {
        let w = m.t_inv() * nalgebra::DVector::from_column_slice(z);
        for (bi, &(ix, iy)) in coords.iter().enumerate() {
            x[bi] = w[ix];
            y[bi] = iy.map_or(0.0, |iy| w[iy]);
        }
    };
    let to_state = |x: &[f64; MAX_BLOCKS], y: &[f64; MAX_BLOCKS], z: &mut [f64]| {
        let mut w = nalgebra::DVector::zeros(na);
        for (bi, &(ix, iy)) in coords.iter().enumerate() {
            w[ix] = x[bi];
            if let Some(iy) = iy {
                w[iy] = y[bi];
            }
        }
        z.copy_from_slice((m.t() * w).as_slice());
    };
    let mut x = [0.0; MAX_BLOCKS];
    let mut y = [0.0; MAX_BLOCKS];
    to_modal(&z, &mut x, &mut y);
    let interior = interior_breaks(input, dt_s, n_samples);
    let mut next_split = interior.iter().peekable();
    let grid = GridInput::new(input, dt_s);
    let (settled_k, u_settled) = (grid.settled_k, grid.u_settled);
    let (fx_settled, fy_settled) = p.forcing(u_settled, 0.0);
    let mut xs = [[0.0; BLOCK_LEN]; MAX_BLOCKS];
    let mut ys = [[0.0; BLOCK_LEN]; MAX_BLOCKS];
    let mut out = vec![[0.0; BLOCK_LEN]; rows.len()];
    let mut u = [0.0; BLOCK_LEN + 1];
    let mut stats = ExactStats::default();
    let mut k0: u64 = 0;
    while k0 < n_samples {
        let len = (n_samples - k0).min(BLOCK_LEN as u64) as usize;
        for (i, ui) in u.iter_mut().enumerate().take(len + 1) {
            let k = k0 + i as u64;
            *ui = grid.at(k);
        }
        let settled = k0 >= settled_k;
        let mut split_at = next_split.peek().map_or(u64::MAX, |(ks, _)| *ks);
        let end = k0 + len as u64;
        let mut fused = false;
        if settled && split_at >= end && end < n_samples {
            // The hot path: constant forcing, no split, a full step after every sample; with
            // the three rows of the metrics, the rows formed in the same pass (fused).
            let (fx, fy) = (&fx_settled, &fy_settled);
            if let Ok(t3) = <&[_; 3]>::try_from(tr.as_slice()) {
                fused = true;
                match nb {
                    0..=4 => fused_block::<4>(&p, &mut x, &mut y, fx, fy, t3, &mut out, len),
                    5..=8 => fused_block::<8>(&p, &mut x, &mut y, fx, fy, t3, &mut out, len),
                    _ => fused_block::<MAX_BLOCKS>(&p, &mut x, &mut y, fx, fy, t3, &mut out, len),
                }
            } else {
                match nb {
                    0..=4 => settled_block::<4>(&p, &mut x, &mut y, fx, fy, &mut xs, &mut ys, len),
                    5..=8 => settled_block::<8>(&p, &mut x, &mut y, fx, fy, &mut xs, &mut ys, len),
                    _ => settled_block::<MAX_BLOCKS>(
                        &p, &mut x, &mut y, fx, fy, &mut xs, &mut ys, len,
                    ),
                }
            }
            stats.steps += len as u64;
        } else {
            for i in 0..len {
                for bi in 0..nb {
                    xs[bi][i] = x[bi];
                    ys[bi][i] = y[bi];
                }
                let k = k0 + i as u64;
                if k + 1 == n_samples {
                    break;
                }
                if k == split_at {
                    let (_, bps) = next_split.next().expect("peeked");
                    to_state(&x, &y, &mut z);
                    split_step(&a, &b, input, dt_s, k, &mut z, bps)?;
                    to_modal(&z, &mut x, &mut y);
                    stats.split_steps += 1;
                    split_at = next_split.peek().map_or(u64::MAX, |(ks, _)| *ks);
                } else if settled {
                    p.step(&mut x, &mut y, &fx_settled, &fy_settled);
                } else {
                    let (fx, fy) = p.forcing(u[i], u[i + 1] - u[i]);
                    p.step(&mut x, &mut y, &fx, &fy);
                }
                stats.steps += 1;
            }
        }
        for (o, (tx, ty)) in out.iter_mut().zip(&tr).filter(|_| !fused) {
            o[..len].fill(0.0);
            for bi in 0..nb {
                let (cx, cy) = (tx[bi], ty[bi]);
                for ((oi, xi), yi) in o[..len].iter_mut().zip(&xs[bi][..len]).zip(&ys[bi][..len]) {
                    *oi += cx * xi + cy * yi;
                }
            }
        }
        // The first non-finite sample (a modal coordinate or a requested row) ends the run.
        // One pass of independent tests (vectorised) screens the block.
        let mut screen_bad = false;
        if !fused {
            // (Fused blocks stored no states: a non-finite state makes every row formed from
            // it non-finite, inf·0 included, so the rows are screened alone.)
            for bi in 0..nb {
                for (x, y) in xs[bi][..len].iter().zip(&ys[bi][..len]) {
                    screen_bad |= !(x.is_finite() & y.is_finite());
                }
            }
        }
        for o in &out {
            for v in &o[..len] {
                screen_bad |= !v.is_finite();
            }
        }
        let bad = if screen_bad {
            (0..len).find(|&i| {
                (!fused && (0..nb).any(|bi| !(xs[bi][i].is_finite() && ys[bi][i].is_finite())))
                    || out.iter().any(|o| !o[i].is_finite())
            })
        } else {
            None
        };
        let emit = bad.unwrap_or(len);
        if emit > 0 {
            sink(&SampleBlock {
                k0,
                len: emit,
                rows: &out,
                u: &u[..emit],
            });
        }
        if let Some(i) = bad {
            // As the dense path: the steps that reached the first non-finite sample.
            stats.non_finite_at_s = Some((k0 + i as u64) as f64 * dt_s);
            stats.steps = k0 + i as u64;
            return Ok((stats, Basis::Modal));
        }
        k0 += len as u64;
    }
    Ok((stats, Basis::Modal))
}

/// The modal recurrence's coefficients, one lane per diagonal block (module docs).
#[derive(Debug, Default)]
struct Params {
    a: [f64; MAX_BLOCKS],
    c: [f64; MAX_BLOCKS],
    d: [f64; MAX_BLOCKS],
    e: [f64; MAX_BLOCKS],
    g0x: [f64; MAX_BLOCKS],
    g0y: [f64; MAX_BLOCKS],
    g1x: [f64; MAX_BLOCKS],
    g1y: [f64; MAX_BLOCKS],
}

type Lanes = [f64; MAX_BLOCKS];

impl Params {
    #[inline]
    fn forcing(&self, u: f64, du: f64) -> (Lanes, Lanes) {
        let mut fx = [0.0; MAX_BLOCKS];
        let mut fy = [0.0; MAX_BLOCKS];
        for bi in 0..MAX_BLOCKS {
            fx[bi] = self.g0x[bi] * u + self.g1x[bi] * du;
            fy[bi] = self.g0y[bi] * u + self.g1y[bi] * du;
        }
        (fx, fy)
    }

    /// One step of every block (all `MAX_BLOCKS` lanes: the unused ones hold zeros, and a
    /// fixed width vectorises).
    #[inline]
    fn step(&self, x: &mut Lanes, y: &mut Lanes, fx: &Lanes, fy: &Lanes) {
        for bi in 0..MAX_BLOCKS {
            let (xo, yo) = (x[bi], y[bi]);
            x[bi] = self.a[bi] * xo + self.c[bi] * yo + fx[bi];
            y[bi] = self.d[bi] * xo + self.e[bi] * yo + fy[bi];
        }
    }
}

/// `len` steps of the first `NB` lanes with constant forcing `(fx, fy)`, the state before each
/// step stored in `xs`, `ys` (lanes beyond the blocks hold zeros and stay zero). The lanes
/// live in registers: `NB` is a compile-time width.
#[allow(clippy::too_many_arguments)] // the recurrence's pieces, one call site
#[inline(never)]
fn settled_block<const NB: usize>(
    p: &Params,
    x: &mut Lanes,
    y: &mut Lanes,
    fx: &Lanes,
    fy: &Lanes,
    xs: &mut [[f64; BLOCK_LEN]; MAX_BLOCKS],
    ys: &mut [[f64; BLOCK_LEN]; MAX_BLOCKS],
    len: usize,
) {
    let mut a = [0.0; NB];
    let mut c = [0.0; NB];
    let mut d = [0.0; NB];
    let mut e = [0.0; NB];
    let mut gx = [0.0; NB];
    let mut gy = [0.0; NB];
    let mut xr = [0.0; NB];
    let mut yr = [0.0; NB];
    for b in 0..NB {
        (a[b], c[b], d[b], e[b]) = (p.a[b], p.c[b], p.d[b], p.e[b]);
        (gx[b], gy[b]) = (fx[b], fy[b]);
        (xr[b], yr[b]) = (x[b], y[b]);
    }
    for i in 0..len.min(BLOCK_LEN) {
        for b in 0..NB {
            xs[b][i] = xr[b];
            ys[b][i] = yr[b];
        }
        for b in 0..NB {
            let (xo, yo) = (xr[b], yr[b]);
            xr[b] = a[b] * xo + c[b] * yo + gx[b];
            yr[b] = d[b] * xo + e[b] * yo + gy[b];
        }
    }
    x[..NB].copy_from_slice(&xr);
    y[..NB].copy_from_slice(&yr);
}

/// [`settled_block`] forming the three rows `t3` (`z_r = Σ_b tx_b x_b + ty_b y_b`) at each
/// sample into `out` instead of storing the states: one pass over the block, in registers.
#[allow(clippy::too_many_arguments)] // the recurrence's pieces, one call site
#[inline(never)]
fn fused_block<const NB: usize>(
    p: &Params,
    x: &mut Lanes,
    y: &mut Lanes,
    fx: &Lanes,
    fy: &Lanes,
    t3: &[(Lanes, Lanes); 3],
    out: &mut [[f64; BLOCK_LEN]],
    len: usize,
) {
    let mut a = [0.0; NB];
    let mut c = [0.0; NB];
    let mut d = [0.0; NB];
    let mut e = [0.0; NB];
    let mut gx = [0.0; NB];
    let mut gy = [0.0; NB];
    let mut xr = [0.0; NB];
    let mut yr = [0.0; NB];
    let mut tx = [[0.0; NB]; 3];
    let mut ty = [[0.0; NB]; 3];
    for b in 0..NB {
        (a[b], c[b], d[b], e[b]) = (p.a[b], p.c[b], p.d[b], p.e[b]);
        (gx[b], gy[b]) = (fx[b], fy[b]);
        (xr[b], yr[b]) = (x[b], y[b]);
        for r in 0..3 {
            (tx[r][b], ty[r][b]) = (t3[r].0[b], t3[r].1[b]);
        }
    }
    let [o0, o1, o2] = out else {
        unreachable!("three rows")
    };
    for i in 0..len.min(BLOCK_LEN) {
        let mut s = [0.0; 3];
        for b in 0..NB {
            for r in 0..3 {
                s[r] += tx[r][b] * xr[b] + ty[r][b] * yr[b];
            }
        }
        (o0[i], o1[i], o2[i]) = (s[0], s[1], s[2]);
        for b in 0..NB {
            let (xo, yo) = (xr[b], yr[b]);
            xr[b] = a[b] * xo + c[b] * yo + gx[b];
            yr[b] = d[b] * xo + e[b] * yo + gy[b];
        }
    }
    x[..NB].copy_from_slice(&xr);
    y[..NB].copy_from_slice(&yr);
}

/// The dense recurrence with its samples gathered into blocks: [`run_exact`] step by step up
/// to the sample from which the input is settled and no step is split, then by powers of Φ
/// ([`super::powers`]), which forms only the requested rows.
fn dense_blocks<S: FnMut(&SampleBlock<'_>)>(
    cl: &ClosedLoop,
    z0: &[f64],
    dt_s: f64,
    n_samples: u64,
    input: &ReferenceInput,
    rows: &[(usize, f64)],
    mut sink: S,
) -> Result<(ExactStats, Basis), SimError> {
    let (a, b, with_bias) = augmented(cl);
    let grid = GridInput::new(input, dt_s);
    let after_splits = interior_breaks(input, dt_s, n_samples)
        .last()
        .map_or(0, |(k, _)| k + 1);
    // The last sample of the step-by-step part (all of them for a loop too large for the
    // compile-time kernels).
    let last = n_samples.saturating_sub(1);
    let k1 = if a.nrows() <= MAX_FIXED {
        grid.settled_k.max(after_splits).min(last)
    } else {
        last
    };
    let mut gather = Gather::new(rows.len());
    let n = cl.n_states();
    let mut z = vec![0.0; a.nrows()];
    if with_bias {
        z[n] = 1.0;
    }
    let mut stats = run_exact(cl, z0, dt_s, k1 + 1, input, |k, _, zk, uk| {
        gather.push(k, zk, uk, rows, &mut sink);
        z[..n].copy_from_slice(zk);
        std::ops::ControlFlow::Continue(())
    })?;
    if stats.non_finite_at_s.is_none() && k1 + 1 < n_samples {
        let d = hold(&a, &b, dt_s)?;
        let g0: Vec<f64> = d.gamma0().column(0).iter().copied().collect();
        macro_rules! settled {
            ($($m:literal)*) => {
                match a.nrows() {
                    $($m => run_settled::<$m, _>(
                        d.phi(), &g0, grid.u_settled, &z, k1, n_samples, dt_s, rows,
                        &mut gather, &mut sink, &mut stats,
                    ),)*
                    _ => unreachable!("k1 is the last sample for loops beyond MAX_FIXED"),
                }
            };
        }
        settled!(1 2 3 4 5 6 7 8 9 10 11 12);
    }
    gather.flush(&mut sink);
    Ok((stats, Basis::Dense))
}

//! Time-invariant runs by exact discretisation on the output grid (no truncation error).
//!
//! The constant bias of the consistent model is folded in by augmenting the state with a
//! constant 1 (`ż_(n) = 0`, bias in column n of A), so the whole run is
//! `z_(k+1) = Φ z_k + Γ0 u_k + Γ1 (u_(k+1) − u_k)` with `(Φ, Γ0, Γ1)` the exact hold matrices
//! of [`lti::timeresp::Discretized`] for the step h (Van Loan's block exponential). δn ≡ 0 in a circular
//! orbit, so the only input is δe_ref:
//! * piecewise-constant inputs (step, doublet) are exact: zero-order hold, and a breakpoint
//!   strictly inside a step splits it into exact sub-steps (breakpoints within 1e-9 h of a grid
//!   point are taken on it);
//! * sampled inputs use the first-order hold, exact for an input linear between grid points
//!   (file samples off the grid are represented by their values at the grid points);
//! * the impulse is the jump `z(0+) = z(0) + b_ref·area`.
//!
//! The recurrence runs on fixed-size arrays (the dimension dispatched at compile time for up to
//! [`MAX_FIXED`] states), so a step is one small dense matrix–vector product.

use super::ClosedLoop;
use crate::SimError;
use lti::StateSpace;
use lti::timeresp::Discretized;
use nalgebra::DMatrix;
use scenario::ReferenceInput;
use std::ops::ControlFlow;

/// Largest augmented dimension with a compile-time specialised loop; larger ones use the
/// general loop.
pub const MAX_FIXED: usize = 12;

/// Steps per block of the constant-input fast path.
const BLOCK: usize = 4;

/// `Φ v` for a column-major `[[f64; N]; N]`.
#[inline]
pub(super) fn matvec<const N: usize>(p: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
    let mut y = [0.0; N];
    for (c, vc) in v.iter().enumerate() {
        for i in 0..N {
            y[i] += p[c][i] * vc;
        }
    }
    y
}

/// `m` (N × N) as a column-major fixed-size array.
pub(super) fn fixed_matrix<const N: usize>(m: &DMatrix<f64>) -> [[f64; N]; N] {
    let mut p = [[0.0; N]; N];
    for (j, col) in p.iter_mut().enumerate() {
        for (i, v) in col.iter_mut().enumerate() {
            *v = m[(i, j)];
        }
    }
    p
}

/// Breakpoints within this fraction of a step from a grid point are on it (as in lti).
const GRID_SNAP: f64 = 1e-9;

/// Work counters of an exact run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ExactStats {
    /// Steps taken on the grid.
    pub steps: u64,
    /// Steps split at an interior breakpoint.
    pub split_steps: u64,
    /// The time of the first sample whose state was not finite (the run stopped there; that
    /// sample and the later ones were not emitted), if one was.
    pub non_finite_at_s: Option<f64>,
}

/// The augmented nominal closed loop `(A, b_ref)` and whether a bias state was added.
pub(super) fn augmented(cl: &ClosedLoop) -> (DMatrix<f64>, DMatrix<f64>, bool) {
    let n = cl.n_states();
    let bias = cl.nominal_bias();
    let with_bias = bias.iter().any(|v| *v != 0.0);
    let na = if with_bias { n + 1 } else { n };
    let mut a = DMatrix::zeros(na, na);
    a.view_mut((0, 0), (n, n))
        .copy_from(&DMatrix::from_column_slice(n, n, &cl.a0));
    if with_bias {
        for (i, b) in bias.iter().enumerate() {
            a[(i, n)] = *b;
        }
    }
    let mut b = DMatrix::zeros(na, 1);
    for (i, v) in cl.b_ref.iter().enumerate() {
        b[(i, 0)] = *v;
    }
    (a, b, with_bias)
}

/// The augmented initial state: `z0`, the bias state 1 when there is one, and an impulse
/// input's area applied through the reference column of `b` (the augmented input matrix).
pub(super) fn initial_augmented(
    z0: &[f64],
    b: &DMatrix<f64>,
    with_bias: bool,
    input: &ReferenceInput,
) -> Vec<f64> {
    let n = z0.len();
    let mut z = vec![0.0; b.nrows()];
    z[..n].copy_from_slice(z0);
    if with_bias {
        z[n] = 1.0;
    }
    let area = input.impulse_area_v_s();
    for (zi, bi) in z.iter_mut().zip(b.column(0).iter()) {
        *zi += bi * area;
    }
    z
}

pub(super) fn hold(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> Result<Discretized, SimError> {
    let n = a.nrows();
    let sys = StateSpace::new(
        a.clone(),
        b.clone(),
        DMatrix::zeros(1, n),
        DMatrix::zeros(1, 1),
    )?;
    Ok(Discretized::new(&sys, h)?)
}

/// Runs `n_samples` samples at spacing `dt_s` from `z0` (closed-loop state, length n), calling
/// `sink(k, t, z, δe_ref)` per sample. Requires a nominal (time-invariant) run. A sink
/// returning `ControlFlow::Break` ends the run there with [`SimError::Cancelled`].
pub fn run_exact<S: FnMut(u64, f64, &[f64], f64) -> ControlFlow<()>>(
    cl: &ClosedLoop,
    z0: &[f64],
    dt_s: f64,
    n_samples: u64,
    input: &ReferenceInput,
    mut sink: S,
) -> Result<ExactStats, SimError> {
    let n = cl.n_states();
    let (a, b, with_bias) = augmented(cl);
    let d = hold(&a, &b, dt_s)?;
    let na = a.nrows();
    let mut z = initial_augmented(z0, &b, with_bias, input);
    let pc = input.is_piecewise_constant();
    let interior = interior_breaks(input, dt_s, n_samples);
    let phi = d.phi().clone();
    let g0: Vec<f64> = d.gamma0().column(0).iter().copied().collect();
    let g1: Vec<f64> = if pc {
        vec![0.0; na]
    } else {
        d.gamma1().column(0).iter().copied().collect()
    };
    let grid = GridInput::new(input, dt_s);
    let u_at = |k: u64| grid.at(k);
    let mut stats = ExactStats::default();
    let mut split = |k: u64, z: &mut [f64], bps: &[f64]| split_step(&a, &b, input, dt_s, k, z, bps);
    let r = Recurrence {
        phi: &phi,
        g0: &g0,
        g1: &g1,
        n,
        dt_s,
        n_samples,
        u_at: &u_at,
        interior: &interior,
    };
    macro_rules! fixed {
        ($($m:literal)*) => {
            match na {
                $($m => run_fixed::<$m, _, _, _>(&r, &mut z, &mut split, &mut sink, &mut stats)?,)*
                _ => run_general(&r, &mut z, &mut split, &mut sink, &mut stats)?,
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8 9 10 11 12);
    Ok(stats)
}

/// The steps containing an interior breakpoint of a piecewise-constant input, as (step index,
/// breakpoints inside), in order (none for sampled inputs: the first-order hold is exact
/// between grid points).
pub(super) fn interior_breaks(
    input: &ReferenceInput,
    dt_s: f64,
    n_samples: u64,
) -> Vec<(u64, Vec<f64>)> {
    let mut interior: Vec<(u64, Vec<f64>)> = Vec::new();
    if input.is_piecewise_constant() {
        for bp in input.breakpoints() {
            let g = bp / dt_s;
            let r = g.round();
            if (g - r).abs() >= GRID_SNAP {
                let k = g.floor() as u64;
                if k + 1 < n_samples {
                    match interior.last_mut() {
                        Some((kk, v)) if *kk == k => v.push(bp),
                        _ => interior.push((k, vec![bp])),
                    }
                }
            }
        }
    }
    interior
}

/// Step `k` (from `k·dt` to `(k+1)·dt`) of the augmented loop `(a, b)` split at the interior
/// breakpoints `bps` into exact zero-order-hold sub-steps, `z` advanced in place.
pub(super) fn split_step(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    input: &ReferenceInput,
    dt_s: f64,
    k: u64,
    z: &mut [f64],
    bps: &[f64],
) -> Result<(), SimError> {
    let t0 = k as f64 * dt_s;
    let mut ta = t0;
    for tb in bps.iter().copied().chain(std::iter::once(t0 + dt_s)) {
        let sub = hold(a, b, tb - ta)?;
        let u = input.value_at(ta + GRID_SNAP * dt_s);
        let mut next = sub.phi() * nalgebra::DVector::from_column_slice(z);
        next += sub.gamma0().column(0) * u;
        z.copy_from_slice(next.as_slice());
        ta = tb;
    }
    Ok(())
}

/// The input at grid point `k` as the exact recurrence holds it: the right limit for a
/// piecewise-constant input (zero-order hold), the value for a sampled one (first-order hold).
#[inline]
pub(super) fn input_at(input: &ReferenceInput, dt_s: f64, k: u64) -> f64 {
    let t = k as f64 * dt_s;
    if input.is_piecewise_constant() {
        input.value_at(t + GRID_SNAP * dt_s)
    } else {
        input.value_at(t)
    }
}

/// The input on the grid, `u_k` ([`input_at`]), with its final value cached: after the last
/// breakpoint (and one step) every input holds that value (a step or doublet its last level,
/// samples their last value), so the recurrences read it without evaluating the input.
pub(super) struct GridInput<'a> {
    input: &'a ReferenceInput,
    dt_s: f64,
    /// The first grid index from which `u_k` is constant.
    pub settled_k: u64,
    /// `u_k` for `k ≥ settled_k`.
    pub u_settled: f64,
}

impl<'a> GridInput<'a> {
    pub(super) fn new(input: &'a ReferenceInput, dt_s: f64) -> Self {
        let last = input.breakpoints().iter().fold(0.0f64, |t, b| t.max(*b));
        let settled_k = last.div_euclid(dt_s) as u64 + 2;
        Self {
            input,
            dt_s,
            settled_k,
            u_settled: input_at(input, dt_s, settled_k),
        }
    }

    /// `u_k`.
    #[inline]
    pub(super) fn at(&self, k: u64) -> f64 {
        if k >= self.settled_k {
            self.u_settled
        } else {
            input_at(self.input, self.dt_s, k)
        }
    }
}

/// The read-only pieces of one exact-hold run: the discretised closed loop (Φ, Γ0, Γ1), the
/// number of plant states `n` (outputs are the first `n` states), the grid, the input at each
/// grid point and the grid steps that contain interior breakpoints.
struct Recurrence<'a, U> {
    phi: &'a DMatrix<f64>,
    g0: &'a [f64],
    g1: &'a [f64],
    n: usize,
    dt_s: f64,
    n_samples: u64,
    u_at: &'a U,
    interior: &'a [(u64, Vec<f64>)],
}

fn run_fixed<const N: usize, U, P, S>(
    r: &Recurrence<'_, U>,
    z: &mut [f64],
    split: &mut P,
    sink: &mut S,
    stats: &mut ExactStats,
) -> Result<(), SimError>
where
    U: Fn(u64) -> f64,
    P: FnMut(u64, &mut [f64], &[f64]) -> Result<(), SimError>,
    S: FnMut(u64, f64, &[f64], f64) -> ControlFlow<()>,
{
    let &Recurrence {
        phi,
        g0,
        g1,
        n,
        dt_s,
        n_samples,
        u_at,
        interior,
    } = r;
    // A block needs the input constant over its steps: u_(k+1..k+B−1) = u_k for a
    // piecewise-constant input (zero-order hold), and also u_(k+B) for a sampled one (the
    // first-order-hold term of the block's last step vanishes only then).
    let foh = g1.iter().any(|v| *v != 0.0);
    let need = if foh { BLOCK as u64 } else { BLOCK as u64 - 1 };
    let p = fixed_matrix::<N>(phi);
    let mut a0 = [0.0; N];
    let mut a1 = [0.0; N];
    a0.copy_from_slice(g0);
    a1.copy_from_slice(g1);
    // Powers Φ^j and forcing sums F_j = Σ_{i<j} Φ^i Γ0 for blocks of BLOCK steps with a
    // constant input: x_(k+j) = Φ^j x_k + F_j u are independent products, so the block runs at
    // the machine's multiply-add throughput instead of the latency of one dependent chain.
    let mut pw = [[[0.0; N]; N]; BLOCK];
    let mut fw = [[0.0; N]; BLOCK];
    pw[0] = p;
    fw[0] = a0;
    for b in 1..BLOCK {
        let prev = pw[b - 1];
        for (col, prev_col) in pw[b].iter_mut().zip(&prev) {
            *col = matvec(&p, prev_col);
        }
        let pf = matvec(&p, &fw[b - 1]);
        for i in 0..N {
            fw[b][i] = pf[i] + a0[i];
        }
    }
    let mut x = [0.0; N];
    x.copy_from_slice(z);
    let mut next_split = interior.iter().peekable();
    let mut k: u64 = 0;
    let mut u = u_at(0);
    if sink(0, 0.0, &x[..n], u).is_break() {
        return Err(SimError::Cancelled { t_s: 0.0 });
    }
    while k + 1 < n_samples {
        let split_at = next_split.peek().map_or(u64::MAX, |(ks, _)| *ks);
        if k + (BLOCK as u64) < n_samples
            && split_at >= k + BLOCK as u64
            && (1..=need).all(|j| u_at(k + j) == u)
        {
            let mut ys = [[0.0; N]; BLOCK];
            if u != 0.0 {
                for b in 0..BLOCK {
                    for i in 0..N {
                        ys[b][i] = fw[b][i] * u;
                    }
                }
            }
            // One product at a time (its 8 accumulators in 4 registers, the column and x_c
            // broadcast beside them): with the block index innermost the 32 accumulators took
            // every SSE2 register and spilled (275 against 207 ms of CPU for the 10-orbit run).
            for (y, pb) in ys.iter_mut().zip(&pw) {
                for (col, xc) in pb.iter().zip(&x) {
                    for i in 0..N {
                        y[i] += col[i] * xc;
                    }
                }
            }
            for (b, y) in ys.iter().enumerate() {
                let kb = k + 1 + b as u64;
                if !y.iter().all(|v| v.is_finite()) {
                    stats.non_finite_at_s = Some(kb as f64 * dt_s);
                    return Ok(());
                }
                let ub = if b + 1 == BLOCK { u_at(kb) } else { u };
                if sink(kb, kb as f64 * dt_s, &y[..n], ub).is_break() {
                    return Err(SimError::Cancelled {
                        t_s: kb as f64 * dt_s,
                    });
                }
            }
            x = ys[BLOCK - 1];
            k += BLOCK as u64;
            stats.steps += BLOCK as u64;
            u = u_at(k);
            continue;
        }
        let u_next = u_at(k + 1);
        if split_at == k {
            let bps = &next_split.next().expect("peeked").1;
            split(k, &mut x, bps)?;
            stats.split_steps += 1;
        } else {
            let du = u_next - u;
            // Four partial sums over the columns break the FMA dependency chain.
            let mut y = [[0.0; N]; 4];
            if u != 0.0 || du != 0.0 {
                for i in 0..N {
                    y[0][i] = a0[i] * u + a1[i] * du;
                }
            }
            let mut j = 0;
            while j + 4 <= N {
                let (x0, x1, x2, x3) = (x[j], x[j + 1], x[j + 2], x[j + 3]);
                let (c0, c1, c2, c3) = (&p[j], &p[j + 1], &p[j + 2], &p[j + 3]);
                for i in 0..N {
                    y[0][i] += c0[i] * x0;
                    y[1][i] += c1[i] * x1;
                    y[2][i] += c2[i] * x2;
                    y[3][i] += c3[i] * x3;
                }
                j += 4;
            }
            while j < N {
                let xj = x[j];
                for i in 0..N {
                    y[0][i] += p[j][i] * xj;
                }
                j += 1;
            }
            for i in 0..N {
                x[i] = (y[0][i] + y[1][i]) + (y[2][i] + y[3][i]);
            }
        }
        stats.steps += 1;
        k += 1;
        u = u_next;
        if !x.iter().all(|v| v.is_finite()) {
            stats.non_finite_at_s = Some(k as f64 * dt_s);
            return Ok(());
        }
        if sink(k, k as f64 * dt_s, &x[..n], u).is_break() {
            return Err(SimError::Cancelled {
                t_s: k as f64 * dt_s,
            });
        }
    }
    z.copy_from_slice(&x);
    Ok(())
}

fn run_general<U, P, S>(
    r: &Recurrence<'_, U>,
    z: &mut [f64],
    split: &mut P,
    sink: &mut S,
    stats: &mut ExactStats,
) -> Result<(), SimError>
where
    U: Fn(u64) -> f64,
    P: FnMut(u64, &mut [f64], &[f64]) -> Result<(), SimError>,
    S: FnMut(u64, f64, &[f64], f64) -> ControlFlow<()>,
{
    let &Recurrence {
        phi,
        g0,
        g1,
        n,
        dt_s,
        n_samples,
        u_at,
        interior,
    } = r;
    let na = z.len();
    let mut y = vec![0.0; na];
    let mut next_split = interior.iter().peekable();
    let mut u = u_at(0);
    for k in 0..n_samples {
        if !z.iter().all(|v| v.is_finite()) {
            stats.non_finite_at_s = Some(k as f64 * dt_s);
            return Ok(());
        }
        if sink(k, k as f64 * dt_s, &z[..n], u).is_break() {
            return Err(SimError::Cancelled {
                t_s: k as f64 * dt_s,
            });
        }
        if k + 1 == n_samples {
            break;
        }
        let u_next = u_at(k + 1);
        if let Some((ks, bps)) = next_split.peek()
            && *ks == k
        {
            split(k, z, bps)?;
            next_split.next();
            stats.split_steps += 1;
        } else {
            let du = u_next - u;
            for (i, yi) in y.iter_mut().enumerate() {
                *yi = g0[i] * u + g1[i] * du;
            }
            for (j, zj) in z.iter().enumerate() {
                let col = &phi.as_slice()[j * na..(j + 1) * na];
                for (yi, c) in y.iter_mut().zip(col) {
                    *yi += c * zj;
                }
            }
            z.copy_from_slice(&y);
        }
        stats.steps += 1;
        u = u_next;
    }
    Ok(())
}

//! Time-varying runs on a uniform grid by one-step transitions tabulated over the orbit's
//! phase (the *periodic hold*).
//!
//! Once the input has settled (a constant δe_ref after its last breakpoint), the closed loop
//! `ż = A(t) z + g(t)` has coefficients that depend on t only through the mean anomaly, so
//! they are periodic with the orbital period T (as [`super::orbit_table`] uses). Its exact
//! transition over one output step h,
//!
//! ```text
//! z_(k+1) = Φ_h(t_k) z_k + γ_h(t_k),      d/ds [Φ γ] = A(s) [Φ γ] + [0 g(s)],  [Φ γ](t_k) = [I 0],
//! ```
//!
//! depends on t_k only through its phase t_k mod T, analytically. The `n(n+1)` entries of
//! `[Φ_h γ_h]` are computed at M equally spaced phases τ_j = jT/M by DOP853 on the matrix
//! equation at [`NODE_RTOL`] and interpolated to any phase by the degree-7 periodic table
//! ([`PeriodicTable`]), the nodes in parallel (rayon). A step is then one interpolation and one
//! product, whatever the loop's
//! fast modes: the compensator's −25.8 1/s pole that holds an explicit integrator's step near
//! 0.13 s on the lateral loop is inside Φ_h.
//!
//! # Accuracy
//! * The nodes: DOP853 at rtol [`NODE_RTOL`], atol [`NODE_ATOL`] (1000× below the default
//!   run's tolerance, so the table is not what limits a run).
//! * The interpolation: the coefficients are analytic in a strip of half-width δ = acosh(1/e)
//!   in the mean anomaly, so the degree-7 error decays like (2π/(M δ))^8 (orbit_table docs). M
//!   is the power of two ≥ [`NODES_PER_STRIP`]/δ (256 at e = 0.2). Measured on the lateral
//!   loop at e = 0.2 over 3000 s against DOP853 at rtol 1e-13: 128 nodes (M δ = 293) 1.5e-11
//!   of the largest state, 256 nodes (M δ = 586) 3.2e-13, 512 nodes 2.4e-13, 1024 nodes
//!   2.8e-13 (the nodes' own error); the (2π/(Mδ))^8 law puts M δ = 550 within 1e-13 of the
//!   converged table. A guard
//!   checks the table: at [`CHECKS`] phases halfway between nodes, spread over the period,
//!   the transition is computed directly and compared with the interpolant; M doubles while
//!   the largest difference exceeds [`TABLE_TOL`] of the largest entry, up to [`MAX_NODES`]
//!   (then the run is refused, with the measured error). (The nodes' own error, ~5e-12 of the
//!   largest entry, is the floor of that check, so it guards against a gross failure of the
//!   rule, not the last digits.)
//! * The recurrence adds rounding of order `n ε` per step, as the exact hold of a
//!   time-invariant run does.
//!
//! The part before the input settles runs by DOP853 at the run's tolerances.

use super::orbit_table::{PeriodicTable, TABLE_MAX_E};
use super::varying::VaryingClosedLoop;
use crate::SimError;
use crate::integrate::{
    AdaptiveConfig, AdaptiveRk, DOP853, LinearTimeVarying, OdeSystem, Output, Stats,
};
use nalgebra::DMatrix;
use rayon::prelude::*;

/// DOP853 relative tolerance of the node transitions.
pub const NODE_RTOL: f64 = 1e-13;
/// DOP853 absolute tolerance of the node transitions (entries of Φ are O(1) on the diagonal;
/// 1e-16 took 1.6× the evaluations for the same run error, 1.47e-11 against 1.49e-11 at 128
/// nodes).
pub const NODE_ATOL: f64 = 1e-13;
/// Largest difference accepted at the check phases, relative to the largest entry of the
/// transition (the default DOP853 run's rtol; the nodes' own error is ~5e-12 of it).
pub const TABLE_TOL: f64 = 1e-10;
/// The least M δ (module docs).
pub const NODES_PER_STRIP: f64 = 550.0;
/// Fewest nodes per period.
pub const MIN_NODES: usize = 64;
/// Most nodes per period (8 · 8192 · n(n+1) coefficients: 4.7 MB for n = 8).
pub const MAX_NODES: usize = 8192;
/// Check phases per table.
pub const CHECKS: usize = 16;

/// The top `n` rows of the augmented system `d/ds [X x] = A(s) [X x] + [0 g(s)]`, column-major
/// `n × (n+1)` in the state vector.
struct MatrixOde<'s, 'a> {
    sys: &'s mut VaryingClosedLoop<'a>,
    n: usize,
    a: DMatrix<f64>,
    g: Vec<f64>,
}

impl OdeSystem for MatrixOde<'_, '_> {
    fn dim(&self) -> usize {
        self.n * (self.n + 1)
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.sys.eval(t, &mut self.a, &mut self.g);
        let (a, g) = (self.a.as_slice(), self.g.as_slice());
        macro_rules! dispatch {
            ($($m:literal)*) => {
                match self.n {
                    $($m => matrix_rhs_fixed::<$m>(a, g, x, dx),)*
                    n => matrix_rhs_any(n, a, g, x, dx),
                }
            };
        }
        dispatch!(1 2 3 4 5 6 7 8 9 10 11 12);
    }
}

/// `dX = A X (+ g in the last column)` for the n × (n+1) state `x`, column-major, with `n`
/// known at compile time (each column's sums in registers).
#[inline(always)]
fn matrix_rhs_fixed<const N: usize>(a: &[f64], g: &[f64], x: &[f64], dx: &mut [f64]) {
    let mut cols = [[0.0; N]; N];
    for (col, src) in cols.iter_mut().zip(a.chunks_exact(N)) {
        col.copy_from_slice(src);
    }
    for (c, (xc, dc)) in x.chunks_exact(N).zip(dx.chunks_exact_mut(N)).enumerate() {
        let mut acc = [0.0; N];
        if c == N {
            acc.copy_from_slice(g);
        }
        for (col, xj) in cols.iter().zip(xc) {
            for i in 0..N {
                acc[i] += col[i] * xj;
            }
        }
        dc.copy_from_slice(&acc);
    }
}

/// [`matrix_rhs_fixed`] for any `n`.
fn matrix_rhs_any(n: usize, a: &[f64], g: &[f64], x: &[f64], dx: &mut [f64]) {
    for (c, (xc, dc)) in x.chunks_exact(n).zip(dx.chunks_exact_mut(n)).enumerate() {
        if c == n {
            dc.copy_from_slice(g);
        } else {
            dc.fill(0.0);
        }
        for (col, xj) in a.chunks_exact(n).zip(xc) {
            for (d, aij) in dc.iter_mut().zip(col) {
                *d += aij * xj;
            }
        }
    }
}

/// The one-step transitions over one period (module docs).
pub struct PhaseTable {
    table: PeriodicTable,
    n: usize,
    /// Largest interpolation error at the check phases, relative to the largest entry.
    check_error: f64,
    /// Work of the node and check transitions.
    stats: Stats,
}

impl std::fmt::Debug for PhaseTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PhaseTable")
            .field("nodes", &self.nodes())
            .field("check_error", &self.check_error)
            .finish()
    }
}

/// Node transitions per parallel task.
const NODES_PER_TASK: usize = 32;

/// `[Φ_h γ_h]` at each of `times` into `out` (`times.len()` blocks of n(n+1)), in parallel
/// (rayon, a copy of `sys` per task); returns the DOP853 work.
fn transitions_at(
    sys: &VaryingClosedLoop<'_>,
    n: usize,
    h_s: f64,
    times: &[f64],
    out: &mut [f64],
) -> Result<Stats, SimError> {
    let fields = n * (n + 1);
    let tasks: Vec<Stats> = out
        .par_chunks_mut(NODES_PER_TASK * fields)
        .zip(times.par_chunks(NODES_PER_TASK))
        .map(|(block, ts)| {
            let mut local = sys.clone();
            let mut ode = MatrixOde {
                sys: &mut local,
                n,
                a: DMatrix::zeros(n, n),
                g: vec![0.0; n],
            };
            let mut rk = AdaptiveRk::new(
                DOP853,
                fields,
                AdaptiveConfig::hairer(&DOP853, NODE_RTOL, NODE_ATOL),
            )?;
            let mut stats = Stats::default();
            for (x, &t) in block.chunks_exact_mut(fields).zip(ts) {
                x.fill(0.0);
                for i in 0..n {
                    x[i * n + i] = 1.0;
                }
                stats += rk.integrate(&mut ode, t, x, t + h_s, Output::Ends, |_, _| {})?;
            }
            Ok(stats)
        })
        .collect::<Result<_, SimError>>()?;
    Ok(tasks.into_iter().fold(Stats::default(), |mut a, s| {
        a += s;
        a
    }))
}

impl PhaseTable {
    /// The table of `sys` (its input settled) for steps of `h_s` in an orbit of period
    /// `period_s` and eccentricity `e` (module docs).
    pub fn new(
        sys: &VaryingClosedLoop<'_>,
        n: usize,
        period_s: f64,
        e: f64,
        h_s: f64,
    ) -> Result<Self, SimError> {
        if e > TABLE_MAX_E {
            return Err(SimError::InvalidArgument {
                what: "integrator",
                expected: "an eccentricity ≤ 0.5 for `periodic` (use dop853 beyond)",
                found: format!("e = {e}"),
            });
        }
        let delta = if e > 0.0 {
            (1.0 / e).acosh()
        } else {
            f64::INFINITY
        };
        let first = (NODES_PER_STRIP / delta).ceil().max(MIN_NODES as f64);
        let mut m = (first as usize).next_power_of_two();
        let fields = n * (n + 1);
        let node_times = |m: usize, offset: f64| -> Vec<f64> {
            (0..m)
                .map(|j| (j as f64 + offset) * period_s / m as f64)
                .collect()
        };
        let mut values = vec![0.0; m * fields];
        let mut stats = transitions_at(sys, n, h_s, &node_times(m, 0.0), &mut values)?;
        let mut checks = vec![0.0; CHECKS * fields];
        let mut interp = vec![0.0; fields];
        loop {
            let table = PeriodicTable::from_nodes(period_s / m as f64, fields, &values);
            // Halfway between nodes, at CHECKS phases spread over the period (perigee first).
            let check_times: Vec<f64> = (0..CHECKS)
                .map(|c| ((c * m / CHECKS) as f64 + 0.5) * period_s / m as f64)
                .collect();
            let s = transitions_at(sys, n, h_s, &check_times, &mut checks)?;
            stats.n_rhs += s.n_rhs;
            let scale = values.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let mut worst = 0.0f64;
            for (direct, &t) in checks.chunks_exact(fields).zip(&check_times) {
                table.eval_into(t, &mut interp);
                for (d, i) in direct.iter().zip(&interp) {
                    worst = worst.max((d - i).abs());
                }
            }
            let check_error = worst / scale;
            if check_error <= TABLE_TOL {
                return Ok(Self {
                    table,
                    n,
                    check_error,
                    stats,
                });
            }
            if 2 * m > MAX_NODES {
                return Err(SimError::InvalidArgument {
                    what: "integrator",
                    expected: "a transition table within 1e-10 for `periodic` (use dop853)",
                    found: format!("interpolation error {check_error:.1e} with {m} nodes"),
                });
            }
            // Double: the old nodes are the even ones of the new table.
            let mut mid = vec![0.0; m * fields];
            let s = transitions_at(sys, n, h_s, &node_times(m, 0.5), &mut mid)?;
            stats.n_rhs += s.n_rhs;
            let mut doubled = Vec::with_capacity(2 * m * fields);
            for (even, odd) in values.chunks_exact(fields).zip(mid.chunks_exact(fields)) {
                doubled.extend_from_slice(even);
                doubled.extend_from_slice(odd);
            }
            values = doubled;
            m *= 2;
        }
    }

    /// Nodes per period.
    pub fn nodes(&self) -> usize {
        self.table.nodes()
    }

    /// Work of the node and check transitions.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// One step from `t_s`: `z ← Φ_h(t_s) z + γ_h(t_s)`, with `buf` (length n(n+1)) and `next`
    /// (length n) as workspace.
    #[inline]
    pub fn step(&self, t_s: f64, z: &mut [f64], buf: &mut [f64], next: &mut [f64]) {
        let n = self.n;
        self.table.eval_into(t_s, buf);
        next.copy_from_slice(&buf[n * n..]);
        for (col, zj) in buf[..n * n].chunks_exact(n).zip(z.iter()) {
            for (y, c) in next.iter_mut().zip(col) {
                *y += c * zj;
            }
        }
        z.copy_from_slice(next);
    }
}

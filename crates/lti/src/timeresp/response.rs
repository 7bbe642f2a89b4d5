//! Streaming and collected time responses on a uniform grid `t_k = k h`, `k = 0..n_samples`.
//!
//! Every response is exact up to the matrix exponential (no integration error):
//! - sampled inputs are taken piecewise linear between samples (first-order hold), which is
//!   what scipy's `lsim` and python-control's `forced_response` assume;
//! - piecewise-constant inputs (step, doublet) switch exactly at their breakpoints: a
//!   breakpoint on a grid point (within `1e-9 h`) switches there, one strictly inside a step
//!   splits that step in two exact zero-order-hold sub-steps;
//! - the impulse `area·δ(t)` on input `j` is applied as the jump `x(0+) = x0 + B e_j area`,
//!   after which the input is zero.
//!
//! Outputs are `y_k = C x_k + D u(t_k+)`: the input value just after `t_k`, so a unit step gives
//! `y_0 = D`. For an impulse the Dirac part `D δ(t)` of the output is not representable and
//! is left out (`y_0 = C x(0+)`), as in MATLAB's `impulse` and python-control's
//! `impulse_response`.
//!
//! The streaming functions call `sink(t_s, x, y)` once per sample and keep nothing, so a
//! caller can write a CSV of any length; [`Response`] collects the same samples.

use super::discretize::{Discretized, hold_matrices, mat_vec_add};
use crate::{LtiError, StateSpace};
use nalgebra::DMatrix;

/// A uniform time grid `t_k = k·step_s` for `k = 0..n_samples`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeGrid {
    step_s: f64,
    n_samples: usize,
}

impl TimeGrid {
    /// A grid of `n_samples ≥ 1` points spaced `step_s > 0` apart, starting at 0.
    pub fn new(step_s: f64, n_samples: usize) -> Result<Self, LtiError> {
        super::discretize::check_step(step_s)?;
        if n_samples == 0 {
            return Err(LtiError::InvalidArgument {
                what: "n_samples",
                expected: "at least one sample",
                found: "0".to_string(),
            });
        }
        Ok(Self { step_s, n_samples })
    }

    /// The grid `0, h, …, t_final_s` with `round(t_final_s / h) + 1` points.
    pub fn until(t_final_s: f64, step_s: f64) -> Result<Self, LtiError> {
        super::discretize::check_step(step_s)?;
        if !(t_final_s.is_finite() && t_final_s >= 0.0) {
            return Err(LtiError::InvalidArgument {
                what: "t_final_s",
                expected: "a finite time >= 0",
                found: t_final_s.to_string(),
            });
        }
        Self::new(step_s, (t_final_s / step_s).round() as usize + 1)
    }

    /// Spacing in seconds.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }
    /// Number of samples.
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }
    /// Time of sample `k` in seconds.
    pub fn time_s(&self, k: usize) -> f64 {
        k as f64 * self.step_s
    }
}

/// One switch of a piecewise-constant input: the input takes `value` from `start_s` on (until
/// the next breakpoint). Before the first breakpoint the input is zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Breakpoint {
    /// Switching time in seconds.
    pub start_s: f64,
    /// Value from then on.
    pub value: f64,
}

/// A collected response: row `k` of `x` and `y` is the sample at `t_s[k]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Sample times, seconds.
    pub t_s: Vec<f64>,
    /// States, `n_samples × n`.
    pub x: DMatrix<f64>,
    /// Outputs, `n_samples × p`.
    pub y: DMatrix<f64>,
}

impl Response {
    /// Runs `stream` (any of the `*_stream` functions with its sink argument left open) and
    /// collects what it emits.
    pub fn collect<F>(n_states: usize, n_outputs: usize, stream: F) -> Result<Self, LtiError>
    where
        F: FnOnce(&mut dyn FnMut(f64, &[f64], &[f64])) -> Result<(), LtiError>,
    {
        let mut t_s = Vec::new();
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        stream(&mut |t, x, y| {
            t_s.push(t);
            xs.extend_from_slice(x);
            ys.extend_from_slice(y);
        })?;
        let k = t_s.len();
        Ok(Self {
            t_s,
            x: DMatrix::from_row_slice(k, n_states, &xs),
            y: DMatrix::from_row_slice(k, n_outputs, &ys),
        })
    }

    /// Output `j` as a series.
    pub fn output(&self, j: usize) -> Vec<f64> {
        self.y.column(j).iter().copied().collect()
    }
}

fn check_len(what: &'static str, len: usize, expected: usize) -> Result<(), LtiError> {
    if len != expected {
        return Err(LtiError::Dimension {
            what,
            expected_rows: expected,
            expected_cols: 1,
            rows: len,
            cols: 1,
        });
    }
    Ok(())
}

fn check_input(input: usize, m: usize) -> Result<(), LtiError> {
    if input >= m {
        return Err(LtiError::InvalidArgument {
            what: "input",
            expected: "an input index < number of inputs",
            found: input.to_string(),
        });
    }
    Ok(())
}

/// Breakpoints within this fraction of a step of a grid point are taken to lie on it: far
/// above the rounding of `k·h` (~1e-16 k relative) and far below any physical resolution.
const GRID_SNAP: f64 = 1e-9;

impl Discretized {
    /// Streams the response to a sampled input, linear between samples. `input(k, u)` writes
    /// the input at `t_k` into `u` (length m); `x0` is the initial state. Allocates its few
    /// buffers once, then runs allocation-free.
    pub fn run_sampled<F, S>(
        &self,
        x0: &[f64],
        n_samples: usize,
        mut input: F,
        mut sink: S,
    ) -> Result<(), LtiError>
    where
        F: FnMut(usize, &mut [f64]),
        S: FnMut(f64, &[f64], &[f64]),
    {
        let (n, m, p) = (self.n_states(), self.n_inputs(), self.n_outputs());
        check_len("x0", x0.len(), n)?;
        let mut x = x0.to_vec();
        let mut x_next = vec![0.0; n];
        let mut u = vec![0.0; m];
        let mut u_next = vec![0.0; m];
        let mut y = vec![0.0; p];
        input(0, &mut u);
        for k in 0..n_samples {
            self.output(&x, &u, &mut y);
            sink(k as f64 * self.step_s(), &x, &y);
            if k + 1 < n_samples {
                input(k + 1, &mut u_next);
                self.advance(&x, &u, &u_next, &mut x_next);
                std::mem::swap(&mut x, &mut x_next);
                std::mem::swap(&mut u, &mut u_next);
            }
        }
        Ok(())
    }

    /// Streams the response to a piecewise-constant signal on input `input` (the others zero),
    /// switching exactly at each breakpoint (see the module docs). Breakpoints must be sorted
    /// by time and finite.
    pub fn run_piecewise_constant<S>(
        &self,
        x0: &[f64],
        input: usize,
        pieces: &[Breakpoint],
        n_samples: usize,
        mut sink: S,
    ) -> Result<(), LtiError>
    where
        S: FnMut(f64, &[f64], &[f64]),
    {
        let (n, m, p) = (self.n_states(), self.n_inputs(), self.n_outputs());
        check_len("x0", x0.len(), n)?;
        check_input(input, m)?;
        if let Some(bp) = pieces
            .iter()
            .find(|bp| !(bp.start_s.is_finite() && bp.value.is_finite()))
        {
            return Err(LtiError::NotFinite {
                what: "breakpoint",
                value: bp.start_s + bp.value,
            });
        }
        if pieces.windows(2).any(|w| w[1].start_s < w[0].start_s) {
            return Err(LtiError::InvalidArgument {
                what: "pieces",
                expected: "breakpoints sorted by start time",
                found: format!("{pieces:?}"),
            });
        }
        let h = self.step_s();
        // Breakpoints in grid units, snapped onto grid points when within GRID_SNAP.
        let snapped: Vec<(f64, f64)> = pieces
            .iter()
            .map(|bp| {
                let g = bp.start_s / h;
                let r = g.round();
                (if (g - r).abs() < GRID_SNAP { r } else { g }, bp.value)
            })
            .collect();
        let value_at = |g: f64| -> f64 {
            snapped
                .iter()
                .take_while(|(s, _)| *s <= g)
                .last()
                .map_or(0.0, |(_, v)| *v)
        };
        let mut x = x0.to_vec();
        let mut x_next = vec![0.0; n];
        let mut u = vec![0.0; m];
        let mut y = vec![0.0; p];
        // Φ and C by rows: each new state and output is one dot product accumulated in a
        // register, in the same order (j ascending) as `advance` and `output` add their
        // columns, so the samples are the same numbers (up to the sign of an exact zero).
        let phi_rows = self.phi().transpose();
        let c_rows = self.c().transpose();
        for k in 0..n_samples {
            let gk = k as f64;
            u[input] = value_at(gk);
            rows_times(c_rows.as_slice(), &x, &mut y);
            mat_vec_add(self.d(), &u, &mut y);
            sink(gk * h, &x, &y);
            if k + 1 == n_samples {
                break;
            }
            let inside = |s: &f64| *s > gk && *s < gk + 1.0;
            if !snapped.iter().any(|(s, _)| inside(s)) {
                // The held input's step: `advance(x, u, u)` (its Γ1 term is zero).
                rows_times(phi_rows.as_slice(), &x, &mut x_next);
                mat_vec_add(self.gamma0(), &u, &mut x_next);
            } else {
                // Split the step at each interior breakpoint into exact ZOH sub-steps (this
                // allocates, but only in the few steps that hold a switch).
                let mut g0 = gk;
                x_next.copy_from_slice(&x);
                let ends = snapped
                    .iter()
                    .map(|(s, _)| *s)
                    .filter(inside)
                    .chain(std::iter::once(gk + 1.0));
                for g1 in ends {
                    let (phi, gamma0, _) = hold_matrices(self.a(), self.b(), (g1 - g0) * h);
                    let v = value_at(g0);
                    let mut tmp = vec![0.0; n];
                    mat_vec_add(&phi, &x_next, &mut tmp);
                    let col = gamma0.column(input);
                    for (t, g) in tmp.iter_mut().zip(col.iter()) {
                        *t += g * v;
                    }
                    x_next = tmp;
                    g0 = g1;
                }
            }
            std::mem::swap(&mut x, &mut x_next);
        }
        Ok(())
    }
}

/// `out[i] = Σ_j m[i][j] v[j]` for a matrix stored by rows (`m.len() = out.len() · v.len()`).
fn rows_times(rows: &[f64], v: &[f64], out: &mut [f64]) {
    if v.is_empty() {
        out.fill(0.0);
        return;
    }
    for (o, row) in out.iter_mut().zip(rows.chunks_exact(v.len().max(1))) {
        *o = row.iter().zip(v).fold(0.0, |acc, (a, b)| acc + a * b);
    }
}

/// Streams the response to an arbitrary sampled input `u` (`n_samples × m`, row k at
/// `t_k = k step_s`, linear between rows) from the initial state `x0`.
pub fn lsim_stream<S>(
    sys: &StateSpace,
    u: &DMatrix<f64>,
    step_s: f64,
    x0: &[f64],
    sink: S,
) -> Result<(), LtiError>
where
    S: FnMut(f64, &[f64], &[f64]),
{
    if u.ncols() != sys.n_inputs() {
        return Err(LtiError::Dimension {
            what: "u",
            expected_rows: u.nrows(),
            expected_cols: sys.n_inputs(),
            rows: u.nrows(),
            cols: u.ncols(),
        });
    }
    let grid = TimeGrid::new(step_s, u.nrows())?;
    let dis = Discretized::new(sys, grid.step_s())?;
    dis.run_sampled(
        x0,
        grid.n_samples(),
        |k, out| {
            for (j, o) in out.iter_mut().enumerate() {
                *o = u[(k, j)];
            }
        },
        sink,
    )
}

/// [`lsim_stream`], collected.
pub fn lsim(
    sys: &StateSpace,
    u: &DMatrix<f64>,
    step_s: f64,
    x0: &[f64],
) -> Result<Response, LtiError> {
    Response::collect(sys.n_states(), sys.n_outputs(), |sink| {
        lsim_stream(sys, u, step_s, x0, sink)
    })
}

/// Streams the unit-step response on input `input` from rest.
pub fn step_stream<S>(
    sys: &StateSpace,
    input: usize,
    grid: &TimeGrid,
    sink: S,
) -> Result<(), LtiError>
where
    S: FnMut(f64, &[f64], &[f64]),
{
    let dis = Discretized::new(sys, grid.step_s())?;
    let x0 = vec![0.0; sys.n_states()];
    let pieces = [Breakpoint {
        start_s: 0.0,
        value: 1.0,
    }];
    dis.run_piecewise_constant(&x0, input, &pieces, grid.n_samples(), sink)
}

/// [`step_stream`], collected.
pub fn step_response(
    sys: &StateSpace,
    input: usize,
    grid: &TimeGrid,
) -> Result<Response, LtiError> {
    Response::collect(sys.n_states(), sys.n_outputs(), |sink| {
        step_stream(sys, input, grid, sink)
    })
}

/// Streams the doublet response on input `input` from rest: `+amplitude` on `[0, width_s)`,
/// `−amplitude` on `[width_s, 2 width_s)`, zero afterwards. Both switches are exact wherever
/// they fall relative to the grid.
pub fn doublet_stream<S>(
    sys: &StateSpace,
    input: usize,
    amplitude: f64,
    width_s: f64,
    grid: &TimeGrid,
    sink: S,
) -> Result<(), LtiError>
where
    S: FnMut(f64, &[f64], &[f64]),
{
    if !(width_s.is_finite() && width_s > 0.0) {
        return Err(LtiError::InvalidArgument {
            what: "width_s",
            expected: "a finite width > 0",
            found: width_s.to_string(),
        });
    }
    let dis = Discretized::new(sys, grid.step_s())?;
    let x0 = vec![0.0; sys.n_states()];
    let pieces = [
        Breakpoint {
            start_s: 0.0,
            value: amplitude,
        },
        Breakpoint {
            start_s: width_s,
            value: -amplitude,
        },
        Breakpoint {
            start_s: 2.0 * width_s,
            value: 0.0,
        },
    ];
    dis.run_piecewise_constant(&x0, input, &pieces, grid.n_samples(), sink)
}

/// [`doublet_stream`], collected.
pub fn doublet_response(
    sys: &StateSpace,
    input: usize,
    amplitude: f64,
    width_s: f64,
    grid: &TimeGrid,
) -> Result<Response, LtiError> {
    Response::collect(sys.n_states(), sys.n_outputs(), |sink| {
        doublet_stream(sys, input, amplitude, width_s, grid, sink)
    })
}

/// Streams the response to the impulse `area·δ(t)` on input `input`, from `x0` (before the
/// impulse): `x(0+) = x0 + B e_input area`, then free motion.
pub fn impulse_stream<S>(
    sys: &StateSpace,
    input: usize,
    area: f64,
    x0: &[f64],
    grid: &TimeGrid,
    sink: S,
) -> Result<(), LtiError>
where
    S: FnMut(f64, &[f64], &[f64]),
{
    check_input(input, sys.n_inputs())?;
    check_len("x0", x0.len(), sys.n_states())?;
    let dis = Discretized::new(sys, grid.step_s())?;
    let x_plus: Vec<f64> = x0
        .iter()
        .zip(sys.b().column(input).iter())
        .map(|(x, b)| x + b * area)
        .collect();
    dis.run_sampled(&x_plus, grid.n_samples(), |_, u| u.fill(0.0), sink)
}

/// [`impulse_stream`] of unit area from rest, collected.
pub fn impulse_response(
    sys: &StateSpace,
    input: usize,
    grid: &TimeGrid,
) -> Result<Response, LtiError> {
    let x0 = vec![0.0; sys.n_states()];
    Response::collect(sys.n_states(), sys.n_outputs(), |sink| {
        impulse_stream(sys, input, 1.0, &x0, grid, sink)
    })
}

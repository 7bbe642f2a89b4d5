//! Continuous extensions of an accepted step `[t, t + h]`, prepared once per step (only for
//! steps that contain output times) and evaluated at any `θ = (τ − t)/h ∈ [0, 1]`.

use super::dop853_coeffs as d8;
use super::tableau::{DenseOutput, Tableau};
use super::{OdeSystem, combine};

/// Coefficient rows of the interpolating polynomial of the current step.
#[derive(Debug, Clone)]
pub(crate) struct Dense {
    /// DP5: `Q_p = h Σ_j k_j P_jp` (4 rows). DOP853: Hairer's `F0 … F6` (7 rows).
    rows: Vec<Vec<f64>>,
}

impl Dense {
    pub(crate) fn new(tableau: &Tableau, dim: usize) -> Self {
        let n_rows = match tableau.dense {
            DenseOutput::None => 0,
            DenseOutput::Polynomial { p } => p[0].len(),
            DenseOutput::Dop853 => 7,
        };
        Self {
            rows: vec![vec![0.0; dim]; n_rows],
        }
    }

    /// Prepares the polynomial of the step from `(t, x_old)` to `x_new` of size `h`, given the
    /// stages `k` (one after another, [`super::combine`]; FSAL stage at index
    /// `tableau.stages()`). DOP853 evaluates its three extra
    /// stages here (into `k[13..16]`, using `scratch`); returns the RHS calls spent.
    #[allow(clippy::too_many_arguments)] // one call site; the pieces are the step's state
    pub(crate) fn prepare<S: OdeSystem>(
        &mut self,
        tableau: &Tableau,
        sys: &mut S,
        t: f64,
        h: f64,
        x_old: &[f64],
        x_new: &[f64],
        k: &mut [f64],
        scratch: &mut [f64],
    ) -> u64 {
        match tableau.dense {
            DenseOutput::None => 0,
            DenseOutput::Polynomial { p } => {
                let n = x_old.len();
                for (col, row) in self.rows.iter_mut().enumerate() {
                    row.fill(0.0);
                    for (j, kj) in k.chunks_exact(n).take(p.len()).enumerate() {
                        let f = h * p[j][col];
                        if f != 0.0 {
                            for (r, ki) in row.iter_mut().zip(kj) {
                                *r += f * ki;
                            }
                        }
                    }
                }
                0
            }
            DenseOutput::Dop853 => {
                let n = x_old.len();
                for s in 13..16 {
                    let (done, rest) = k.split_at_mut(s * n);
                    combine(scratch, x_old, h, d8::A[s], done);
                    sys.rhs(t + d8::C[s] * h, scratch, &mut rest[..n]);
                }
                let (f_old, f_new) = (&k[..n], &k[12 * n..13 * n]);
                for i in 0..x_old.len() {
                    let dy = x_new[i] - x_old[i];
                    self.rows[0][i] = dy;
                    self.rows[1][i] = h * f_old[i] - dy;
                    self.rows[2][i] = 2.0 * dy - h * (f_new[i] + f_old[i]);
                }
                // row = h Σ_j d_j k_j: `combine` from zero (`scratch`, free after the extra
                // stages), so its small-dimension kernels apply.
                scratch.fill(0.0);
                for (r, d) in d8::D.iter().enumerate() {
                    combine(&mut self.rows[3 + r], scratch, h, d, k);
                }
                3
            }
        }
    }

    /// The interpolant at `θ`, written into `out`.
    pub(crate) fn eval(&self, tableau: &Tableau, theta: f64, x_old: &[f64], out: &mut [f64]) {
        match tableau.dense {
            DenseOutput::None => out.copy_from_slice(x_old),
            DenseOutput::Polynomial { .. } => {
                // x_old + Σ_p Q_p θ^{p+1}, Horner in θ.
                for (i, o) in out.iter_mut().enumerate() {
                    let mut acc = 0.0;
                    for row in self.rows.iter().rev() {
                        acc = (acc + row[i]) * theta;
                    }
                    *o = x_old[i] + acc;
                }
            }
            DenseOutput::Dop853 => {
                // Hairer's contd8: x_old + θ(F0 + θ'(F1 + θ(F2 + θ'(F3 + θ(F4 + θ'(F5 + θF6)))))),
                // θ' = 1 − θ.
                let th1 = 1.0 - theta;
                let f = &self.rows;
                for (i, o) in out.iter_mut().enumerate() {
                    let v = f[4][i] + th1 * (f[5][i] + theta * f[6][i]);
                    let v = f[2][i] + th1 * (f[3][i] + theta * v);
                    *o = x_old[i] + theta * (f[0][i] + th1 * (f[1][i] + theta * v));
                }
            }
        }
    }
}

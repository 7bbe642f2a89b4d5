//! Allocation-free matrix exponential for the small dense matrices of [`Magnus4`](super::Magnus4).
//!
//! Scaling and squaring with the diagonal [13/13] Padé approximant (N. J. Higham, "The scaling
//! and squaring method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl.
//! 26(4), 2005, Algorithm 2.3):
//!
//! ```text
//! s = max(0, ⌈log2(‖A‖₁ / θ13)⌉),  θ13 = 5.371920351148152,  B = A / 2^s
//! U = B [B6 (b13 B6 + b11 B4 + b9 B2) + b7 B6 + b5 B4 + b3 B2 + b1 I]
//! V =    B6 (b12 B6 + b10 B4 + b8 B2) + b6 B6 + b4 B4 + b2 B2 + b0 I
//! r13(B) = (V − U)⁻¹ (V + U),   e^A = r13(B)^(2^s)
//! ```
//!
//! For `‖B‖₁ ≤ θ13` the backward error is below the unit roundoff (Higham's Table 2.2). Unlike
//! nalgebra's `Matrix::exp` (Al-Mohy & Higham 2009: it also tries degrees 3–9 and estimates
//! norms of matrix powers), this always uses degree 13 — a few extra products for small
//! norms, none of the norm estimation, and no allocation: the Magnus step's exponentials
//! have norms ~25 (fast poles × 1 s), where degree 13 is what either algorithm picks.
//! The solve is Gaussian elimination with partial pivoting in preallocated storage.

use nalgebra::DMatrix;

const THETA13: f64 = 5.371920351148152;
const B: [f64; 14] = [
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
];

/// Workspace for `n × n` exponentials.
#[derive(Debug, Clone)]
pub struct Expm {
    b: DMatrix<f64>,
    b2: DMatrix<f64>,
    b4: DMatrix<f64>,
    b6: DMatrix<f64>,
    u: DMatrix<f64>,
    v: DMatrix<f64>,
    tmp: DMatrix<f64>,
}

impl Expm {
    /// Buffers for `n × n` matrices.
    pub fn new(n: usize) -> Self {
        let z = DMatrix::zeros(n, n);
        Self {
            b: z.clone(),
            b2: z.clone(),
            b4: z.clone(),
            b6: z.clone(),
            u: z.clone(),
            v: z.clone(),
            tmp: z,
        }
    }

    /// Writes `e^a` into `out` (both `n × n`). Non-finite input gives non-finite output.
    pub fn exp_into(&mut self, a: &DMatrix<f64>, out: &mut DMatrix<f64>) {
        let n = a.nrows();
        let norm1 = (0..n)
            .map(|j| a.column(j).iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let s = if norm1 > THETA13 {
            (norm1 / THETA13).log2().ceil() as i32
        } else {
            0
        };
        self.b.copy_from(a);
        self.b *= 0.5f64.powi(s);
        matmul(&self.b, &self.b, &mut self.b2);
        matmul(&self.b2, &self.b2, &mut self.b4);
        matmul(&self.b4, &self.b2, &mut self.b6);
        // U inner: b13 B6 + b11 B4 + b9 B2, times B6, + b7 B6 + b5 B4 + b3 B2 + b1 I; then B·.
        combo(
            &mut self.tmp,
            [B[13], B[11], B[9]],
            &self.b6,
            &self.b4,
            &self.b2,
            0.0,
        );
        matmul(&self.b6, &self.tmp, &mut self.u);
        add_combo(
            &mut self.u,
            [B[7], B[5], B[3]],
            &self.b6,
            &self.b4,
            &self.b2,
            B[1],
        );
        matmul(&self.b, &self.u, &mut self.tmp);
        std::mem::swap(&mut self.u, &mut self.tmp);
        // V
        combo(
            &mut self.tmp,
            [B[12], B[10], B[8]],
            &self.b6,
            &self.b4,
            &self.b2,
            0.0,
        );
        matmul(&self.b6, &self.tmp, &mut self.v);
        add_combo(
            &mut self.v,
            [B[6], B[4], B[2]],
            &self.b6,
            &self.b4,
            &self.b2,
            B[0],
        );
        // Solve (V − U) X = (V + U): tmp ← V − U (LHS), out ← V + U (RHS).
        for ((t, o), (v, u)) in self
            .tmp
            .iter_mut()
            .zip(out.iter_mut())
            .zip(self.v.iter().zip(self.u.iter()))
        {
            *t = v - u;
            *o = v + u;
        }
        solve_in_place(&mut self.tmp, out);
        for _ in 0..s {
            matmul(out, out, &mut self.tmp);
            out.copy_from(&self.tmp);
        }
    }
}

/// `out = a b` for column-major `n × n` slices with n known at compile time: the column of
/// `out` is accumulated in a local array (registers), the inner loop unrolls and vectorises.
#[inline(always)]
fn matmul_fixed<const N: usize>(a: &[f64], b: &[f64], out: &mut [f64]) {
    for j in 0..N {
        let mut acc = [0.0; N];
        for k in 0..N {
            let bkj = b[j * N + k];
            let col: &[f64; N] = a[k * N..(k + 1) * N]
                .try_into()
                .expect("a is N × N, column-major");
            for i in 0..N {
                acc[i] += col[i] * bkj;
            }
        }
        out[j * N..(j + 1) * N].copy_from_slice(&acc);
    }
}

/// `out = a b` for square matrices of the same size (`out` distinct from both), dispatched on
/// the dimension to [`matmul_fixed`] up to 12 (the closed loops' sizes), nalgebra's `gemm`
/// above. Shared by the exponential and the Floquet transition matrices.
pub(crate) fn matmul(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = a.nrows();
    macro_rules! dispatch {
        ($($m:literal)*) => {
            match n {
                $($m => matmul_fixed::<$m>(a.as_slice(), b.as_slice(), out.as_mut_slice()),)*
                _ => out.gemm(1.0, a, b, 0.0),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12);
}

/// `m = c[0] x6 + c[1] x4 + c[2] x2 + d I`.
fn combo(
    m: &mut DMatrix<f64>,
    c: [f64; 3],
    x6: &DMatrix<f64>,
    x4: &DMatrix<f64>,
    x2: &DMatrix<f64>,
    d: f64,
) {
    m.fill(0.0);
    add_combo(m, c, x6, x4, x2, d);
}

/// `m += c[0] x6 + c[1] x4 + c[2] x2 + d I`.
fn add_combo(
    m: &mut DMatrix<f64>,
    c: [f64; 3],
    x6: &DMatrix<f64>,
    x4: &DMatrix<f64>,
    x2: &DMatrix<f64>,
    d: f64,
) {
    for (((mi, a), b), e) in m.iter_mut().zip(x6.iter()).zip(x4.iter()).zip(x2.iter()) {
        *mi += c[0] * a + c[1] * b + c[2] * e;
    }
    for i in 0..m.nrows() {
        m[(i, i)] += d;
    }
}

/// Solves `L X = R` for X in place (`R` becomes X, `L` is destroyed) by Gaussian elimination
/// with partial pivoting. `L = V − U` is well conditioned for `‖B‖₁ ≤ θ13` (Higham 2005, §2).
fn solve_in_place(l: &mut DMatrix<f64>, r: &mut DMatrix<f64>) {
    let n = l.nrows();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| l[(i, k)].abs().total_cmp(&l[(j, k)].abs()))
            .expect("k < n, so the range is not empty");
        if p != k {
            l.swap_rows(k, p);
            r.swap_rows(k, p);
        }
        let piv = l[(k, k)];
        for i in (k + 1)..n {
            let f = l[(i, k)] / piv;
            if f == 0.0 {
                continue;
            }
            for j in (k + 1)..n {
                l[(i, j)] -= f * l[(k, j)];
            }
            for j in 0..r.ncols() {
                r[(i, j)] -= f * r[(k, j)];
            }
        }
    }
    for k in (0..n).rev() {
        let piv = l[(k, k)];
        for j in 0..r.ncols() {
            let mut v = r[(k, j)];
            for i in (k + 1)..n {
                v -= l[(k, i)] * r[(i, j)];
            }
            r[(k, j)] = v / piv;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against nalgebra's independent implementation (Al-Mohy–Higham 2009) on matrices of
    /// norm 1e-3 to 300: both are backward stable, so they agree to ~1e-13 relative.
    #[test]
    fn matches_nalgebra_exp() {
        for (n, scale) in [(2, 1e-3), (5, 1.0), (10, 26.0), (10, 300.0)] {
            let a = DMatrix::from_fn(n, n, |i, j| {
                scale * ((3 * i + 5 * j) as f64).sin() / n as f64
                    - if i == j { scale * 0.2 } else { 0.0 }
            });
            let mut out = DMatrix::zeros(n, n);
            Expm::new(n).exp_into(&a, &mut out);
            let reference = a.exp();
            let err = (&out - &reference).abs().max() / reference.abs().max().max(1e-300);
            assert!(err < 1e-12, "n={n} scale={scale}: {err:e}");
        }
    }

    /// e^{[[0, w], [-w, 0]] t} is a rotation by w t (closed form).
    #[test]
    fn rotation_closed_form() {
        let w = 3.87 * 1.0;
        let a = DMatrix::from_row_slice(2, 2, &[0.0, w, -w, 0.0]);
        let mut out = DMatrix::zeros(2, 2);
        Expm::new(2).exp_into(&a, &mut out);
        assert!((out[(0, 0)] - w.cos()).abs() < 1e-15);
        assert!((out[(0, 1)] - w.sin()).abs() < 1e-15);
        assert!((out[(1, 0)] + w.sin()).abs() < 1e-15);
    }
}

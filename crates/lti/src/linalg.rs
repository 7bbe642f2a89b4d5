//! Dense linear-algebra helpers shared by the state-space code: balanced eigenvalues, sorted
//! SVD with an iteration cap, rank tolerances and orthonormal completions.

use crate::{Complex64, LtiError};
use nalgebra::{DMatrix, Dyn, SVD, Schur};

/// Sweeps cap for the implicit-shift QR (Schur) and SVD iterations, per matrix dimension.
/// LAPACK allows 30 iterations per eigenvalue; `100 n` is a generous margin that still turns a
/// non-converging input into an error instead of a hang.
const ITERATIONS_PER_DIM: usize = 100;

/// Eigenvalues of a real square matrix, sorted by increasing real part then imaginary part.
///
/// The matrix is first balanced (diagonal similarity by powers of two, Parlett & Reinsch 1969,
/// as LAPACK `dgebal` without permutations), which is exact in floating point and reduces the
/// norm that scales the eigenvalue errors; then the real Schur form (nalgebra, implicit double
/// shift QR) gives the eigenvalues of what remains after exact isolation (see `isolate`). Conjugate pairs come from 2x2 blocks, so they are exactly
/// conjugate.
pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex64>, LtiError> {
    let (mut ev, active) = isolate(a);
    if !active.is_empty() {
        let sub = a.select_rows(&active).select_columns(&active);
        let max_iter = ITERATIONS_PER_DIM * active.len();
        let schur = Schur::try_new(balance(&sub), f64::EPSILON, max_iter).ok_or(
            LtiError::NoConvergence {
                algorithm: "real Schur decomposition",
                iterations: max_iter,
            },
        )?;
        ev.extend(schur.complex_eigenvalues().iter().copied());
    }
    crate::poly::roots::sort_roots(&mut ev);
    Ok(ev)
}

/// The rounding floor of [`eigenvalues`], 1/s for a system matrix: `n²·ε·‖Â‖_F` with `Â` the
/// balanced active part (after exact isolation) of order `n`, and 0 when nothing is left.
///
/// The implicit double-shift QR algorithm is backward stable: its eigenvalues are exactly those
/// of `Â + E` with `‖E‖_F ≤ p(n)·ε·‖Â‖_F`, `p(n)` a modest polynomial (Golub & Van Loan,
/// *Matrix Computations*, 4th ed., §7.5.6), so a well-conditioned eigenvalue is off by about
/// `‖E‖`. `p(n) = n` is too tight (a perfectly conditioned 7×7 test spectrum came out
/// 1.3× beyond it, `tests/pole_noise_floor.rs`); `p(n) = n²` is the floor used. A real part within it is rounding noise, not a rate (an
/// ill-conditioned eigenvalue can be off by more: the PBH strengths and the residual check
/// say how well a pole is determined). Isolated eigenvalues are exact and add nothing.
pub(crate) fn eigenvalue_noise_floor(a: &DMatrix<f64>) -> f64 {
    let (_, active) = isolate(a);
    if active.is_empty() {
        return 0.0;
    }
    let sub = a.select_rows(&active).select_columns(&active);
    let n = active.len() as f64;
    n * n * f64::EPSILON * balance(&sub).norm()
}

/// Exact deflation of isolated eigenvalues (the permutation step of LAPACK `dgebal`): while
/// some active column (or row) has no nonzero off-diagonal entry within the active set, its
/// diagonal entry is an eigenvalue (expand `det(sI - A)` along it) and it leaves the active set.
/// Returns those eigenvalues and the remaining active indices. For the dualspin plants, whose
/// angle states enter no equation but their own kinematics, this yields the exact zero
/// eigenvalues instead of `1e-15`-sized rounding.
fn isolate(a: &DMatrix<f64>) -> (Vec<Complex64>, Vec<usize>) {
    let mut active: Vec<usize> = (0..a.nrows()).collect();
    let mut isolated = Vec::new();
    loop {
        let found = active.iter().position(|&j| {
            let col_clear = active.iter().all(|&i| i == j || a[(i, j)] == 0.0);
            let row_clear = active.iter().all(|&i| i == j || a[(j, i)] == 0.0);
            col_clear || row_clear
        });
        match found {
            Some(k) => {
                let j = active.remove(k);
                isolated.push(Complex64::new(a[(j, j)], 0.0));
            }
            None => return (isolated, active),
        }
    }
}

/// Diagonal balancing `D^-1 A D` with `D` a power of two per row/column (no rounding error).
pub(crate) fn balance(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut m = a.clone();
    // LAPACK dgebal's convergence factor: stop when a sweep improves no row/column pair by 5%.
    let factor = 0.95;
    let radix = 2.0f64;
    let mut converged = false;
    let mut sweeps = 0;
    while !converged && sweeps < 100 {
        converged = true;
        sweeps += 1;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&j| j != i).map(|j| m[(j, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| m[(i, j)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            let s = c + r;
            while cc < rr / radix {
                cc *= radix;
                rr /= radix;
                f *= radix;
            }
            while cc >= rr * radix {
                cc /= radix;
                rr *= radix;
                f /= radix;
            }
            if (cc + rr) < factor * s {
                converged = false;
                for j in 0..n {
                    m[(i, j)] /= f;
                    m[(j, i)] *= f;
                }
            }
        }
    }
    m
}

/// SVD with singular values sorted in descending order (full thin factors `U`, `V^T`).
pub(crate) fn svd(m: DMatrix<f64>) -> Result<SVD<f64, Dyn, Dyn>, LtiError> {
    let max_iter = ITERATIONS_PER_DIM * m.nrows().max(m.ncols()).max(1);
    SVD::try_new(m, true, true, f64::EPSILON, max_iter).ok_or(LtiError::NoConvergence {
        algorithm: "singular value decomposition",
        iterations: max_iter,
    })
}

/// Singular values (descending) of a complex matrix.
pub(crate) fn singular_values_complex(m: DMatrix<Complex64>) -> Result<Vec<f64>, LtiError> {
    let max_iter = ITERATIONS_PER_DIM * m.nrows().max(m.ncols()).max(1);
    let s =
        SVD::try_new(m, false, false, f64::EPSILON, max_iter).ok_or(LtiError::NoConvergence {
            algorithm: "complex singular value decomposition",
            iterations: max_iter,
        })?;
    Ok(s.singular_values.iter().copied().collect())
}

/// An orthonormal basis (n x (n-k)) of the orthogonal complement of the span of the
/// orthonormal columns `q` (n x k): the last `n - k` columns of the Householder QR of `[q, I]`.
pub(crate) fn orthonormal_complement(q: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, k) = q.shape();
    let mut aug = DMatrix::zeros(n, k + n);
    aug.columns_mut(0, k).copy_from(q);
    aug.columns_mut(k, n).fill_with_identity();
    let full = aug.qr().q();
    full.columns(k, n - k).into_owned()
}

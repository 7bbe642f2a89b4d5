//! The continuous algebraic Riccati equation (CARE) and the Lyapunov equation.
//!
//! # CARE
//! ```text
//! Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0,      Q = Qᵀ ⪰ 0,  R = Rᵀ ≻ 0,
//! ```
//! its stabilising solution X = Xᵀ ⪰ 0 (A − B K Hurwitz, K = R⁻¹ Bᵀ X), which exists when (A, B)
//! is stabilisable and (A, Q) has no unobservable mode on the imaginary axis (Kučera 1972;
//! Laub 1979). Solved in two stages:
//!
//! 1. **Matrix sign function** of the Hamiltonian (Roberts 1971; Byers 1987):
//!    ```text
//!    H = [[A, −G], [−Q, −Aᵀ]],  G = B R⁻¹ Bᵀ;    Z₀ = H,  Z_{k+1} = (Z_k/c_k + c_k Z_k⁻¹)/2,
//!    c_k = |det Z_k|^{1/2n}   (determinant scaling; Byers 1987)
//!    ```
//!    converges quadratically to W = sign(H) when H has no eigenvalue on the imaginary axis
//!    (which the conditions above guarantee). W + I annihilates the stable invariant subspace,
//!    spanned by [I; X]: [W₁₂; W₂₂ + I] X = −[W₁₁ + I; W₂₁], an overdetermined consistent system
//!    solved in the least-squares sense (SVD), then symmetrised.
//! 2. **Newton–Kleinman refinement** (Kleinman 1968) from that stabilising X: with
//!    K = R⁻¹BᵀX, solve the Lyapunov equation (A − BK)ᵀ X⁺ + X⁺ (A − BK) = −(Q + Kᵀ R K); each
//!    step is quadratically convergent and keeps A − BK Hurwitz; up to eight steps, until the
//!    residual is at rounding level, take the sign function's rounding to the equation's own
//!    conditioning.
//!
//! The result is checked: every eigenvalue of A − B K strictly in the left half plane and the
//! relative residual ‖Aᵀ X + X A − X G X + Q‖_F / (‖Q‖_F + 2 ‖A‖_F ‖X‖_F + ‖G‖_F ‖X‖²_F) below
//! [`CARE_RESIDUAL_TOL`]; otherwise an error, never a silent wrong answer.
//!
//! # Lyapunov
//! Aᵀ X + X A + Q = 0 by the Kronecker form (I ⊗ Aᵀ + Aᵀ ⊗ I) vec X = −vec Q with an LU
//! solve (n² unknowns; the systems here have n ≤ 12, the cost is refused above
//! [`LYAPUNOV_MAX_STATES`]).

use crate::LtiError;
use nalgebra::DMatrix;

/// Largest relative CARE residual accepted (module docs). After the Newton refinement the
/// residual is a few ε times the equation's scale (measured ≤ 1e−14 on the oracle systems,
/// tests/oracles/lti_care.json); 1e−9 leaves five orders for ill-conditioned inputs and still
/// rejects any wrong subspace (whose residual is O(1)).
pub const CARE_RESIDUAL_TOL: f64 = 1e-9;

/// Largest state dimension for the Kronecker Lyapunov solve (n² = 1600 unknowns, a 20 MB LU).
pub const LYAPUNOV_MAX_STATES: usize = 40;

/// Sign-function iterations at most (quadratic convergence with determinant scaling takes
/// 10–20 on well-posed problems; Byers 1987).
const SIGN_MAX_ITERATIONS: usize = 100;

/// Relative step ‖Z_{k+1} − Z_k‖_F/‖Z_{k+1}‖_F at which the sign iteration stops.
const SIGN_TOL: f64 = 1e-12;

/// Newton–Kleinman refinement steps after the sign function.
const NEWTON_STEPS: usize = 8;

/// The stabilising solution of a CARE, with what was checked.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// X = Xᵀ ⪰ 0.
    pub x: DMatrix<f64>,
    /// The optimal gain K = R⁻¹ Bᵀ X (u = −K x).
    pub k: DMatrix<f64>,
    /// The relative residual (module docs).
    pub residual: f64,
    /// Sign-function iterations taken.
    pub iterations: usize,
}

fn square(what: &'static str, m: &DMatrix<f64>, n: usize) -> Result<(), LtiError> {
    if m.nrows() != n || m.ncols() != n {
        return Err(LtiError::Dimension {
            what,
            expected_rows: n,
            expected_cols: n,
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    if let Some(v) = m.iter().find(|v| !v.is_finite()) {
        return Err(LtiError::NotFinite { what, value: *v });
    }
    Ok(())
}

fn symmetric(what: &'static str, m: &DMatrix<f64>) -> Result<(), LtiError> {
    let asym = (m - m.transpose()).norm();
    if asym > 1e-12 * m.norm().max(f64::MIN_POSITIVE) {
        return Err(LtiError::InvalidArgument {
            what,
            expected: "a symmetric matrix",
            found: format!("‖M − Mᵀ‖_F = {asym:e}"),
        });
    }
    Ok(())
}

/// The relative CARE residual of `x` (module docs).
pub fn care_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let r = a.transpose() * x + x * a - x * g * x + q;
    let scale = q.norm() + 2.0 * a.norm() * x.norm() + g.norm() * x.norm() * x.norm();
    r.norm() / scale.max(f64::MIN_POSITIVE)
}

/// Solves Aᵀ X + X A + Q = 0 (module docs); A must have no two eigenvalues summing to zero.
pub fn solve_lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, LtiError> {
    let n = a.nrows();
    square("A", a, n)?;
    square("Q", q, n)?;
    if n > LYAPUNOV_MAX_STATES {
        return Err(LtiError::InvalidArgument {
            what: "A",
            expected: "at most 40 states for the Kronecker Lyapunov solve",
            found: n.to_string(),
        });
    }
    let at = a.transpose();
    // vec is column-major: vec(Aᵀ X) = (I ⊗ Aᵀ) vec X, vec(X A) = (Aᵀ ⊗ I) vec X.
    let mut m = DMatrix::zeros(n * n, n * n);
    for j in 0..n {
        for i in 0..n {
            let row = i + j * n;
            for k in 0..n {
                m[(row, i + k * n)] += a[(k, j)]; // (X A)_{ij} = Σ_k X_{ik} A_{kj}
                m[(row, k + j * n)] += at[(i, k)]; // (Aᵀ X)_{ij} = Σ_k Aᵀ_{ik} X_{kj}
            }
        }
    }
    let rhs = nalgebra::DVector::from_iterator(n * n, q.iter().map(|v| -v));
    let sol = m.lu().solve(&rhs).ok_or(LtiError::InvalidArgument {
        what: "A",
        expected: "no two eigenvalues of A summing to zero (the Lyapunov operator is singular)",
        found: "a singular Lyapunov operator".into(),
    })?;
    let x = DMatrix::from_column_slice(n, n, sol.as_slice());
    Ok(0.5 * (&x + x.transpose()))
}

fn hurwitz(m: &DMatrix<f64>) -> Result<bool, LtiError> {
    Ok(crate::linalg::eigenvalues(m)?.iter().all(|l| l.re < 0.0))
}

/// The stabilising solution of Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0 (module docs).
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<CareSolution, LtiError> {
    let n = a.nrows();
    square("A", a, n)?;
    square("Q", q, n)?;
    if b.nrows() != n {
        return Err(LtiError::Dimension {
            what: "B",
            expected_rows: n,
            expected_cols: b.ncols(),
            rows: b.nrows(),
            cols: b.ncols(),
        });
    }
    let m = b.ncols();
    square("R", r, m)?;
    symmetric("Q", q)?;
    symmetric("R", r)?;
    let r_chol = r.clone().cholesky().ok_or(LtiError::InvalidArgument {
        what: "R",
        expected: "a positive definite matrix",
        found: "not positive definite (Cholesky failed)".into(),
    })?;
    let r_inv_bt = r_chol.solve(&b.transpose());
    let g = b * &r_inv_bt;
    // 1. Sign function of the Hamiltonian.
    let mut z = DMatrix::zeros(2 * n, 2 * n);
    z.view_mut((0, 0), (n, n)).copy_from(a);
    z.view_mut((0, n), (n, n)).copy_from(&(-&g));
    z.view_mut((n, 0), (n, n)).copy_from(&(-q));
    z.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let mut iterations = 0;
    let mut converged = false;
    let mut last_change = f64::INFINITY;
    while iterations < SIGN_MAX_ITERATIONS {
        iterations += 1;
        let lu = z.clone().lu();
        let det = lu.determinant();
        let inv = lu.try_inverse().ok_or(LtiError::InvalidArgument {
            what: "(A, B, Q)",
            expected: "a Hamiltonian with no eigenvalue on the imaginary axis \
                       ((A, B) stabilisable, (A, Q) without undamped unobservable modes)",
            found: "a singular sign-function iterate".into(),
        })?;
        let c = det.abs().powf(-0.5 / n as f64);
        let c = if c.is_finite() && c > 0.0 { c } else { 1.0 };
        let next = 0.5 * (&z * c + inv / c);
        let change = (&next - &z).norm() / next.norm();
        z = next;
        // Converged when the step is at rounding level, or once small when it stops shrinking
        // (rounding of an ill-conditioned H; the Newton refinement removes what is left).
        if change < SIGN_TOL || (change < 1e-6 && change >= 0.5 * last_change) {
            converged = true;
            break;
        }
        last_change = change;
    }
    if !converged {
        return Err(LtiError::NoConvergence {
            algorithm: "matrix sign function of the Hamiltonian",
            iterations,
        });
    }
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&z.view((0, n), (n, n)));
    let mut w22 = z.view((n, n), (n, n)).clone_owned();
    w22 += DMatrix::identity(n, n);
    lhs.view_mut((n, 0), (n, n)).copy_from(&w22);
    let mut rhs = DMatrix::zeros(2 * n, n);
    let mut w11 = z.view((0, 0), (n, n)).clone_owned();
    w11 += DMatrix::identity(n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-w11));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-z.view((n, 0), (n, n)).clone_owned()));
    let svd = crate::linalg::svd(lhs)?;
    let x = svd
        .solve(&rhs, 1e-12 * svd.singular_values.max())
        .map_err(|e| LtiError::InvalidArgument {
            what: "(A, B, Q)",
            expected: "a stable invariant subspace of the form [I; X]",
            found: e.to_string(),
        })?;
    let mut x = 0.5 * (&x + x.transpose());
    // 2. Newton–Kleinman refinement (only while it keeps A − BK Hurwitz, which it does from a
    // stabilising start).
    for _ in 0..NEWTON_STEPS {
        if care_residual(a, &g, q, &x) < 16.0 * f64::EPSILON {
            break;
        }
        let k = &r_inv_bt * &x;
        let acl = a - b * &k;
        if !hurwitz(&acl)? {
            break;
        }
        let rhs_q = q + k.transpose() * r * &k;
        let next = solve_lyapunov(&acl, &rhs_q)?;
        if care_residual(a, &g, q, &next) <= care_residual(a, &g, q, &x) {
            x = next;
        }
    }
    let k = &r_inv_bt * &x;
    let residual = care_residual(a, &g, q, &x);
    if residual.is_nan() || residual > CARE_RESIDUAL_TOL || !hurwitz(&(a - b * &k))? {
        return Err(LtiError::InvalidArgument {
            what: "(A, B, Q, R)",
            expected: "a stabilising CARE solution with a relative residual below 1e-9",
            found: format!("residual {residual:e}"),
        });
    }
    Ok(CareSolution {
        x,
        k,
        residual,
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The double integrator with Q = I, R = 1 has the closed form X = [[√3, 1], [1, √3]]
    /// (Anderson & Moore, Optimal Control, §3.3): K = [1, √3].
    #[test]
    fn double_integrator_closed_form() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let s = solve_care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
        let s3 = 3f64.sqrt();
        let want = DMatrix::from_row_slice(2, 2, &[s3, 1.0, 1.0, s3]);
        // 1e-12: the equation is well conditioned (κ ≈ 4), the refinement leaves rounding.
        assert!((&s.x - want).norm() < 1e-12, "{}", s.x);
        assert!((s.k[(0, 1)] - s3).abs() < 1e-12);
    }

    /// The scalar Lyapunov equation 2 a x + q = 0: x = −q/(2a).
    #[test]
    fn scalar_lyapunov() {
        let x = solve_lyapunov(
            &DMatrix::from_element(1, 1, -0.5),
            &DMatrix::from_element(1, 1, 3.0),
        )
        .unwrap();
        assert!((x[(0, 0)] - 3.0).abs() < 1e-15);
    }

    /// An uncontrollable undamped mode (ẋ₂ = 0, not reached by u) has no stabilising solution:
    /// an error, not a wrong X.
    #[test]
    fn unstabilisable_is_an_error() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 0.0]);
        let e = solve_care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1));
        assert!(e.is_err(), "{e:?}");
    }
}

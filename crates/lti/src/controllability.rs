//! Controllability and observability: subspace dimensions by an orthogonal staircase, and a
//! per-mode Popov–Belevitch–Hautus (PBH) test that says *which* mode is uncontrollable.
//!
//! - **Rank** ([`StateSpace::controllability_rank`]): the dimension of the controllable subspace
//!   `span[B, AB, ..., A^(n-1) B]`, computed by block Arnoldi with orthogonal deflation (the
//!   controllability staircase form, Van Dooren 1981) rather than by the SVD of the explicit
//!   Krylov matrix, whose columns scale like `||A||^k` and lose the small directions. A new
//!   direction counts when its singular value after orthogonalisation exceeds
//!   `tol = n * eps * max(||A||_F, ||B||_F)`, the numerical-rank threshold of the step's matrices.
//! - **PBH** ([`StateSpace::controllability_modes`]): for each eigenvalue `λ` of `A`,
//!   `sigma = σ_min([A - λI, B]) / σ_max([A - λI, B])`; the mode is reported uncontrollable when
//!   `sigma <= tol`. Default [`PBH_DEFAULT_TOL`].
//! - Observability is the dual: `(A^T, C^T)`.

use crate::{Complex64, LtiError, StateSpace, linalg};
use nalgebra::DMatrix;
use serde::Serialize;

/// Default threshold on the normalised PBH singular value.
///
/// Why `1e-10`: an exactly uncontrollable simple mode gives `sigma ≈ eps · cond(λ)`, `1e-16` to
/// `1e-13` for the paper's matrices; the weakest genuinely controllable mode there (the nutation
/// mode through the motor voltage δe of Eq. 2) gives `1.6e-6`. `1e-10` leaves three or more decades
/// on either side. Limit: for a *defective* uncontrollable eigenvalue (Jordan block of size `k`)
/// the computed eigenvalue is off by `~eps^(1/k)`, so `sigma` may be `1e-8` or more and the mode
/// would be reported controllable; the reported `sigma` lets the caller judge.
pub const PBH_DEFAULT_TOL: f64 = 1e-10;

/// PBH result for one eigenvalue of `A`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeTest {
    /// The eigenvalue `λ`, as `[re, im]`.
    #[serde(serialize_with = "crate::serde_complex::one")]
    pub eigenvalue: Complex64,
    /// `σ_min / σ_max` of `[A - λI, B]` (controllability) or `[A - λI; C]` (observability).
    pub sigma_normalized: f64,
    /// Whether `sigma_normalized <= tol`: the mode is uncontrollable (unobservable).
    pub deficient: bool,
}

impl StateSpace {
    /// Dimension of the controllable subspace (`n` when controllable); see the module docs.
    pub fn controllability_rank(&self) -> Result<usize, LtiError> {
        staircase_rank(self.a(), self.b())
    }

    /// Dimension of the observable subspace (`n` when observable), by duality.
    pub fn observability_rank(&self) -> Result<usize, LtiError> {
        staircase_rank(&self.a().transpose(), &self.c().transpose())
    }

    /// PBH controllability test of every eigenvalue of `A` (sorted like [`Self::poles`]).
    pub fn controllability_modes(&self, tol: f64) -> Result<Vec<ModeTest>, LtiError> {
        pbh(self.a(), self.b(), tol)
    }

    /// PBH observability test of every eigenvalue of `A` (sorted like [`Self::poles`]).
    pub fn observability_modes(&self, tol: f64) -> Result<Vec<ModeTest>, LtiError> {
        pbh(&self.a().transpose(), &self.c().transpose(), tol)
    }
}

fn staircase_rank(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<usize, LtiError> {
    let n = a.nrows();
    if n == 0 {
        return Ok(0);
    }
    let tol = n as f64 * f64::EPSILON * a.norm().max(b.norm());
    let mut basis = DMatrix::<f64>::zeros(n, 0);
    let mut block = b.clone();
    while basis.ncols() < n {
        // Orthogonalise against the basis twice (classical Gram-Schmidt "twice is enough").
        for _ in 0..2 {
            block -= &basis * (basis.transpose() * &block);
        }
        if block.ncols() == 0 {
            break;
        }
        let svd = linalg::svd(block)?;
        let r = svd.singular_values.iter().filter(|s| **s > tol).count();
        if r == 0 {
            break;
        }
        let u = svd.u.as_ref().expect("linalg::svd computes U");
        let new = u.columns(0, r.min(n - basis.ncols())).into_owned();
        let k = basis.ncols();
        basis = basis.insert_columns(k, new.ncols(), 0.0);
        basis.columns_mut(k, new.ncols()).copy_from(&new);
        block = a * new;
    }
    Ok(basis.ncols())
}

fn pbh(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> Result<Vec<ModeTest>, LtiError> {
    let n = a.nrows();
    let m = b.ncols();
    linalg::eigenvalues(a)?
        .into_iter()
        .map(|lam| {
            let mut pencil = DMatrix::<Complex64>::zeros(n, n + m);
            for i in 0..n {
                for j in 0..n {
                    pencil[(i, j)] = Complex64::new(a[(i, j)], 0.0);
                }
                pencil[(i, i)] -= lam;
                for j in 0..m {
                    pencil[(i, n + j)] = Complex64::new(b[(i, j)], 0.0);
                }
            }
            let s = linalg::singular_values_complex(pencil)?;
            let (max, min) = (s.first().copied(), s.get(n - 1).copied());
            let sigma = match (max, min) {
                (Some(max), Some(min)) if max > 0.0 => min / max,
                _ => 0.0,
            };
            Ok(ModeTest {
                eigenvalue: lam,
                sigma_normalized: sigma,
                deficient: sigma <= tol,
            })
        })
        .collect()
}

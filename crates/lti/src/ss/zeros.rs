//! Transmission (invariant) zeros of square systems by orthogonal pencil reduction.
//!
//! The zeros are the finite values `s` where the Rosenbrock system pencil
//! `P(s) = [[A - s I, B], [C, D]]` loses rank. Following Emami-Naeini & Van Dooren (1982,
//! "Computation of zeros of linear multivariable systems", Automatica 18(4)), the pencil is
//! reduced by orthogonal transformations and rank decisions until its feedthrough is invertible:
//!
//! 1. Row-compress `D` by its SVD, `W D = [[D2], [0]]` with `D2` of full row rank `sigma`;
//!    split `W C = [[C2], [C1]]` accordingly. If `sigma = p` (square system: `D` invertible), stop:
//!    the zeros are the eigenvalues of `A - B D^-1 C`.
//! 2. `C1` must have full row rank `k = p - sigma` (otherwise a combination of outputs is
//!    identically zero and the pencil is singular for every `s`: [`LtiError::SingularPencil`]).
//!    Change state coordinates orthogonally, `x = V1 z1 + V2 z2`, with `V2` spanning the row space of
//!    `C1` and `V1` its null space. The rows `[0, C1 V2, 0]` of the pencil are constant with
//!    `C1 V2` invertible, so a unimodular row operation and the removal of those rows and of the
//!    `z2` columns leave the pencil of the smaller system
//!    `(V1' A V1, V1' B, [[V2' A V1], [C2 V1]], [[V2' B], [D2]])` with the same finite zeros.
//! 3. Repeat; each pass removes `k >= 1` states. With no states left and `D` still singular the
//!    pencil is singular.
//!
//! Every step is an orthogonal transformation or a rank decision, so the computed zeros are exact
//! for a system within `O(eps ||P||)` of the given one (no polynomial expansion, no powers of
//! `A`). Rank decisions on `C1` and on the *given* `D` count singular values above
//! `tol = max(n + p, n + m) * eps * ||[[A, B], [C, D]]||_F`, the usual numerical-rank threshold
//! (that of MATLAB's `rank`) scaled to the whole pencil, so entries of `B` as small as `1e-5` of
//! the norm are structurally present.
//!
//! The *reduced* feedthroughs `V2' B` need a looser test. Rounding in the computed row space of
//! `C1` (an angle of a few `eps`, growing from pass to pass with the relative degree) leaks into
//! `V2' B` as `angle * ||B||`: structurally zero "Markov parameters" come out as `1e-15..1e-12`
//! of `||B||` (measured for relative degrees 6 to 10), and treating such noise as full rank gives
//! a spurious finite zero of size `~1/noise` and ruins the others (MATLAB's `tzero` docs warn of
//! "large finite zeros instead of infinite"). So after the first pass a singular value of the
//! reduced `D` counts only above `max(tol, sqrt(eps) ||B_k||_F)`. `sqrt(eps) = 1.5e-8` leaves
//! four decades over that noise, and for the paper's plants the reduced feedthroughs are of the
//! order of `||B_k||` itself. The price: a genuine zero larger than about
//! `||A|| / sqrt(eps) ≈ 7e7 ||A||` is reported as infinite (dropped), which at working precision it
//! is.
//!
//! Only square systems (`m = p`, including SISO) are handled; for them the pencil is square and
//! its reduced form has an invertible feedthrough.

use super::StateSpace;
use crate::{Complex64, LtiError, linalg};
use nalgebra::DMatrix;

impl StateSpace {
    /// Transmission zeros of a square system (SISO included), sorted like the poles. Decoupling
    /// zeros (uncontrollable or unobservable modes) are included, as for the pencil definition.
    /// See the [module docs](self) for the method and the rank tolerance.
    ///
    /// Errors: [`LtiError::InvalidArgument`] for a non-square system,
    /// [`LtiError::SingularPencil`] if the transfer matrix is singular for every `s` (for a SISO
    /// channel: identically zero).
    pub fn zeros(&self) -> Result<Vec<Complex64>, LtiError> {
        if self.n_inputs() != self.n_outputs() || self.n_inputs() == 0 {
            return Err(LtiError::InvalidArgument {
                what: "zeros: system",
                expected: "a square system (as many inputs as outputs, at least one)",
                found: format!("{} inputs, {} outputs", self.n_inputs(), self.n_outputs()),
            });
        }
        let (n, m, p) = (self.n_states(), self.n_inputs(), self.n_outputs());
        let norm = pencil_norm(self);
        let dims = (n + p).max(n + m) as f64;
        let floor = f64::EPSILON * norm;
        let mut first_pass = true;
        let (mut a, mut b, mut c, mut d) = (
            self.a().clone(),
            self.b().clone(),
            self.c().clone(),
            self.d().clone(),
        );
        loop {
            let n = a.nrows();
            let svd_d = linalg::svd(d.clone())?;
            let tol_d = if first_pass {
                dims * floor
            } else {
                (dims * floor).max(f64::EPSILON.sqrt() * b.norm())
            };
            first_pass = false;
            let sigma = svd_d.singular_values.iter().filter(|s| **s > tol_d).count();
            if sigma == p {
                if n == 0 {
                    return Ok(Vec::new());
                }
                let dinv = d.clone().try_inverse().ok_or(LtiError::SingularPencil)?;
                return linalg::eigenvalues(&(&a - &b * dinv * &c));
            }
            if n == 0 {
                return Err(LtiError::SingularPencil);
            }
            let ut = svd_d
                .u
                .as_ref()
                .expect("linalg::svd computes U")
                .transpose();
            // p = m, so the thin U of the p x m matrix D is p x p: W = U^T is orthogonal.
            let cw = &ut * &c;
            let dw = &ut * &d;
            let k = p - sigma;
            let c1 = cw.rows(sigma, k).into_owned();
            let c2 = cw.rows(0, sigma).into_owned();
            let d2 = dw.rows(0, sigma).into_owned();
            let svd_c = linalg::svd(c1)?;
            let tol_c = dims * floor;
            let rho = svd_c.singular_values.iter().filter(|s| **s > tol_c).count();
            if rho < k {
                return Err(LtiError::SingularPencil);
            }
            let v_t = svd_c.v_t.as_ref().expect("linalg::svd computes V^T");
            let v2 = v_t.rows(0, k).transpose();
            let v1 = linalg::orthonormal_complement(&v2);
            let v1t = v1.transpose();
            let a_next = &v1t * &a * &v1;
            let b_next = &v1t * &b;
            let mut c_next = DMatrix::zeros(p, n - k);
            c_next
                .rows_mut(0, k)
                .copy_from(&(v2.transpose() * &a * &v1));
            c_next.rows_mut(k, sigma).copy_from(&(&c2 * &v1));
            let mut d_next = DMatrix::zeros(p, m);
            d_next.rows_mut(0, k).copy_from(&(v2.transpose() * &b));
            d_next.rows_mut(k, sigma).copy_from(&d2);
            (a, b, c, d) = (a_next, b_next, c_next, d_next);
        }
    }
}

fn pencil_norm(sys: &StateSpace) -> f64 {
    let sq = |m: &DMatrix<f64>| m.norm_squared();
    (sq(sys.a()) + sq(sys.b()) + sq(sys.c()) + sq(sys.d())).sqrt()
}

//! Exact zero- and first-order-hold discretisation by one block matrix exponential.
//!
//! Over one step `[t_k, t_k + h]` the solution of `x' = A x + B u` is (variation of constants)
//!
//! ```text
//! x_{k+1} = e^{Ah} x_k + ∫_0^h e^{A(h-τ)} B u(t_k + τ) dτ.
//! ```
//!
//! With the input linear between samples, `u(t_k + τ) = u_k + (τ/h)(u_{k+1} - u_k)`, this is
//! exactly
//!
//! ```text
//! x_{k+1} = Φ x_k + Γ0 u_k + Γ1 (u_{k+1} - u_k),
//! Φ  = e^{Ah},
//! Γ0 = ∫_0^h e^{Aσ} dσ B                (zero-order-hold input matrix),
//! Γ1 = (1/h) ∫_0^h e^{A(h-τ)} τ dτ B    (first-order-hold correction).
//! ```
//!
//! All three come from one exponential of the augmented matrix (Van Loan, "Computing integrals
//! involving the matrix exponential", IEEE TAC 23(3), 1978, Thm 1; the same construction is used
//! by MATLAB's `c2d(..,'foh')` and scipy's `lsim`):
//!
//! ```text
//!        ⎡ Ah  Bh  0 ⎤     ⎡ Φ  Γ0  Γ1 ⎤
//! exp ⎜  ⎢ 0   0   I ⎥ ⎟ = ⎢ 0  I   I  ⎥ .
//!        ⎣ 0   0   0 ⎦     ⎣ 0  0   I  ⎦
//! ```
//!
//! Proof: `z = (x, u, w)` with `x' = Ax + Bu`, `u' = w/h`, `w' = 0` is that matrix (divided by
//! `h`) applied to `z`; starting from `(x_k, u_k, u_{k+1} - u_k)` it produces the linear input
//! above and reaches `x_{k+1}` at `t_k + h`.
//!
//! The exponential is nalgebra's `Matrix::exp`, a port of scipy's `expm`: the scaling-and-squaring
//! algorithm with Padé approximants of degree 3–13 chosen by the 1-norm bounds of Al-Mohy &
//! Higham, SIAM J. Matrix Anal. Appl. 31(3), 2009. That is backward stable to about unit
//! roundoff in `‖M‖`, which the closed-form tests in `tests/timeresp_discretize.rs` confirm
//! (agreement to 1e-13 relative), so no own Padé-13 implementation is needed.

use crate::{LtiError, StateSpace};
use nalgebra::DMatrix;

/// An exact discretisation of a continuous-time system for one fixed step `h`.
///
/// Reusable for arbitrarily long runs: [`Discretized::advance`] and [`Discretized::output`] work
/// on caller-provided slices and never allocate.
#[derive(Debug, Clone, PartialEq)]
pub struct Discretized {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    phi: DMatrix<f64>,
    gamma0: DMatrix<f64>,
    gamma1: DMatrix<f64>,
    step_s: f64,
}

/// `(Φ, Γ0, Γ1)` for step `h`; see the module docs.
pub(crate) fn hold_matrices(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    h: f64,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let m = b.ncols();
    let size = n + 2 * m;
    let mut aug = DMatrix::<f64>::zeros(size, size);
    aug.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    aug.view_mut((0, n), (n, m)).copy_from(&(b * h));
    for i in 0..m {
        aug[(n + i, n + m + i)] = 1.0;
    }
    let e = aug.exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
        e.view((0, n + m), (n, m)).into_owned(),
    )
}

/// `out = M v` for a column-major matrix, without allocation.
#[inline]
pub(crate) fn mat_vec_add(m: &DMatrix<f64>, v: &[f64], out: &mut [f64]) {
    let rows = m.nrows();
    for (j, vj) in v.iter().enumerate() {
        if *vj == 0.0 {
            continue;
        }
        let col = &m.as_slice()[j * rows..(j + 1) * rows];
        for (o, mij) in out.iter_mut().zip(col) {
            *o += mij * vj;
        }
    }
}

pub(crate) fn check_step(step_s: f64) -> Result<(), LtiError> {
    if !(step_s.is_finite() && step_s > 0.0) {
        return Err(LtiError::InvalidArgument {
            what: "step_s",
            expected: "a finite step > 0",
            found: step_s.to_string(),
        });
    }
    Ok(())
}

impl Discretized {
    /// Discretises `sys` for the step `step_s` (> 0, finite).
    pub fn new(sys: &StateSpace, step_s: f64) -> Result<Self, LtiError> {
        check_step(step_s)?;
        let (phi, gamma0, gamma1) = hold_matrices(sys.a(), sys.b(), step_s);
        for (what, m) in [("Phi", &phi), ("Gamma0", &gamma0), ("Gamma1", &gamma1)] {
            if let Some(v) = m.iter().find(|v| !v.is_finite()) {
                return Err(LtiError::NotFinite { what, value: *v });
            }
        }
        Ok(Self {
            a: sys.a().clone(),
            b: sys.b().clone(),
            c: sys.c().clone(),
            d: sys.d().clone(),
            phi,
            gamma0,
            gamma1,
            step_s,
        })
    }

    /// State transition matrix `Φ = e^{Ah}`.
    pub fn phi(&self) -> &DMatrix<f64> {
        &self.phi
    }
    /// Zero-order-hold input matrix `Γ0 = ∫_0^h e^{Aσ} dσ B`.
    pub fn gamma0(&self) -> &DMatrix<f64> {
        &self.gamma0
    }
    /// First-order-hold correction `Γ1 = (1/h) ∫_0^h e^{A(h-τ)} τ dτ B`.
    pub fn gamma1(&self) -> &DMatrix<f64> {
        &self.gamma1
    }
    /// The step `h` in seconds.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }
    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.phi.nrows()
    }
    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.gamma0.ncols()
    }
    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }
    /// The continuous-time state matrix the discretisation was made from.
    pub(crate) fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    /// The continuous-time input matrix.
    pub(crate) fn b(&self) -> &DMatrix<f64> {
        &self.b
    }
    /// The output matrix.
    pub(crate) fn c(&self) -> &DMatrix<f64> {
        &self.c
    }
    /// The feedthrough matrix.
    pub(crate) fn d(&self) -> &DMatrix<f64> {
        &self.d
    }

    /// One exact step with the input linear from `u_k` to `u_next`:
    /// `x_next = Φ x + Γ0 u_k + Γ1 (u_next − u_k)`. Pass `u_next = u_k` for a held input.
    ///
    /// Slices must have lengths n, m, m, n (checked by `debug_assert`; this is the allocation-free
    /// hot path, callers size the buffers once with [`Discretized::n_states`] and friends).
    #[inline]
    pub fn advance(&self, x: &[f64], u_k: &[f64], u_next: &[f64], x_next: &mut [f64]) {
        debug_assert_eq!(x.len(), self.n_states());
        debug_assert_eq!(u_k.len(), self.n_inputs());
        debug_assert_eq!(u_next.len(), self.n_inputs());
        x_next.iter_mut().for_each(|v| *v = 0.0);
        mat_vec_add(&self.phi, x, x_next);
        mat_vec_add(&self.gamma0, u_k, x_next);
        let rows = self.gamma1.nrows();
        for (j, (u1, u0)) in u_next.iter().zip(u_k).enumerate() {
            let du = u1 - u0;
            if du == 0.0 {
                continue;
            }
            let col = &self.gamma1.as_slice()[j * rows..(j + 1) * rows];
            for (o, g) in x_next.iter_mut().zip(col) {
                *o += g * du;
            }
        }
    }

    /// `y = C x + D u` into `y` (length p), without allocation.
    #[inline]
    pub fn output(&self, x: &[f64], u: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        mat_vec_add(&self.c, x, y);
        mat_vec_add(&self.d, u, y);
    }
}

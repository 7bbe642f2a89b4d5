//! 4th-order Magnus integrator for linear time-varying systems `x' = A(t) x + g(t)`.
//!
//! The forcing is folded in by augmenting the state with a constant 1:
//! `z = (x, 1)`, `z' = Ã(t) z`, `Ã = [[A, g], [0, 0]]`. One step of size `h` from `t` is
//! (Iserles & Nørsett, Phil. Trans. R. Soc. A 357, 1999; Blanes, Casas & Ros, BIT 40, 2000,
//! eq. (4.3); Hairer–Lubich–Wanner, *Geometric Numerical Integration*, §IV.7.5):
//!
//! ```text
//! t_{1,2} = t + (1/2 ∓ √3/6) h        (2-point Gauss–Legendre nodes)
//! Ω = (h/2)(Ã1 + Ã2) + (√3/12) h² [Ã2, Ã1],     Ãi = Ã(t_i),  [X, Y] = XY − YX
//! z(t + h) ≈ exp(Ω) z(t)              local error O(h⁵)
//! ```
//!
//! The exponential is exact to rounding ([`expm`](super::expm): scaling and squaring with
//! Padé 13), so the constant part of `A` — the fast nutation and
//! controller dynamics of the closed loop — is propagated without truncation error whatever
//! the step; only the *variation* of `A(t)` over a step is approximated. The method's error
//! constant involves `[A, A']`-type commutators and `A''`, which are tiny when the time
//! variation is slow (orbit rate) and small (gravity gradient ~1e-6 s⁻²). For the same
//! reason it remains exact for constant `A` and `g`, and for `A(t)` that commute at all times
//! (then `exp(∫A)` is the solution and Gauss quadrature of `∫A` is 4th order).
//!
//! Cost per step: two evaluations of `A(t), g(t)`, one commutator and one `(n+1)²`
//! exponential; nothing allocates after [`Magnus4::new`].
//!
//! **Step size.** On the 9-state orbit-like model of `tests/integrate_orbit.rs` (nutation
//! 3.9 rad/s, a pole at −26 s⁻¹, gravity-gradient-size variation over a 7225.67 s orbit of
//! eccentricity 0.2) the maximum error over one orbit, relative to the largest state, is
//! 1.1e-11 at h = 0.5 s, 1.3e-10 at 1 s, 6.8e-9 at 2 s and 5e-8 at 10 s, against 1.9e-9 for
//! DOP853 at rtol 1e-10, atol 1e-14 (and 5.3e-9 for scipy's DOP853 at those tolerances,
//! `tests/oracles/timeresp_orbit_scipy.py`). h = 1 s is the recommended step for such runs;
//! 10 orbits then take ~0.54 s (`benches/integrate_orbit.rs`).
//!
//! **Discontinuous forcing** (a doublet in `g`): the Gauss nodes never see the switch, so put
//! each switch on a step boundary (run [`Magnus4::integrate`] once per segment, or choose `h`
//! to divide the switching times).

use super::{OdeSystem, Stats, expm::Expm};
use crate::SimError;
use nalgebra::{DMatrix, DVector};

/// A linear time-varying system `x' = A(t) x + g(t)`; `g` holds `B(t) u(t)` and any other
/// forcing.
pub trait LinearTimeVarying {
    /// Dimension of the state.
    fn dim(&self) -> usize;
    /// Writes `A(t)` into `a` (`dim × dim`, preallocated) and `g(t)` into `g` (length `dim`).
    fn eval(&mut self, t: f64, a: &mut DMatrix<f64>, g: &mut [f64]);
}

/// The 4th-order Magnus integrator with preallocated buffers.
#[derive(Debug, Clone)]
pub struct Magnus4 {
    a: DMatrix<f64>,
    g: Vec<f64>,
    aug1: DMatrix<f64>,
    aug2: DMatrix<f64>,
    omega: DMatrix<f64>,
    z: DVector<f64>,
    z_new: DVector<f64>,
    phi: DMatrix<f64>,
    expm: Expm,
}

impl Magnus4 {
    /// An integrator for systems of dimension `dim`.
    pub fn new(dim: usize) -> Self {
        Self {
            a: DMatrix::zeros(dim, dim),
            g: vec![0.0; dim],
            aug1: DMatrix::zeros(dim + 1, dim + 1),
            aug2: DMatrix::zeros(dim + 1, dim + 1),
            omega: DMatrix::zeros(dim + 1, dim + 1),
            z: DVector::zeros(dim + 1),
            z_new: DVector::zeros(dim + 1),
            phi: DMatrix::zeros(dim + 1, dim + 1),
            expm: Expm::new(dim + 1),
        }
    }

    fn load<S: LinearTimeVarying>(&mut self, sys: &mut S, t: f64, second: bool) {
        let n = self.g.len();
        sys.eval(t, &mut self.a, &mut self.g);
        let aug = if second {
            &mut self.aug2
        } else {
            &mut self.aug1
        };
        aug.view_mut((0, 0), (n, n)).copy_from(&self.a);
        for i in 0..n {
            aug[(i, n)] = self.g[i];
        }
    }

    /// One step of size `h` from `(t, x)`, overwriting `x`.
    pub fn step<S: LinearTimeVarying>(&mut self, sys: &mut S, t: f64, x: &mut [f64], h: f64) {
        let n = x.len();
        self.factor(sys, t, h);
        self.z.as_mut_slice()[..n].copy_from_slice(x);
        self.z[n] = 1.0;
        self.z_new.gemv(1.0, &self.phi, &self.z, 0.0);
        x.copy_from_slice(&self.z_new.as_slice()[..n]);
    }

    /// The augmented one-step factor `e^Ω` of the step of size `h` from `t`, `(n+1) × (n+1)`
    /// (module docs): the step's approximate transition of `z = (x, 1)`.
    pub fn transition<S: LinearTimeVarying>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
    ) -> &DMatrix<f64> {
        self.factor(sys, t, h);
        &self.phi
    }

    /// `e^Ω` of the step from `t` of size `h` into `self.phi`.
    fn factor<S: LinearTimeVarying>(&mut self, sys: &mut S, t: f64, h: f64) {
        let d = 3f64.sqrt() / 6.0;
        self.load(sys, t + (0.5 - d) * h, false);
        self.load(sys, t + (0.5 + d) * h, true);
        // Ω = h/2 (Ã1 + Ã2) + √3/12 h² (Ã2 Ã1 − Ã1 Ã2)
        self.omega.copy_from(&self.aug1);
        self.omega += &self.aug2;
        self.omega *= 0.5 * h;
        let k = 3f64.sqrt() / 12.0 * h * h;
        self.omega.gemm(k, &self.aug2, &self.aug1, 1.0);
        self.omega.gemm(-k, &self.aug1, &self.aug2, 1.0);
        self.expm.exp_into(&self.omega, &mut self.phi);
    }

    /// `n_steps` steps of `step_s` from `(t0_s, x)`; `x` holds the final state; `sink(t, x)`
    /// is called at `t0_s` and after every step. `Stats::n_rhs` counts evaluations of `A(t)`.
    pub fn integrate<S: LinearTimeVarying, F: FnMut(f64, &[f64])>(
        &mut self,
        sys: &mut S,
        t0_s: f64,
        x: &mut [f64],
        step_s: f64,
        n_steps: u64,
        mut sink: F,
    ) -> Result<Stats, SimError> {
        super::adaptive::check_dims(sys.dim(), x.len(), self.g.len())?;
        if !(step_s.is_finite() && step_s > 0.0) {
            return Err(SimError::InvalidArgument {
                what: "step_s",
                expected: "a finite step > 0",
                found: step_s.to_string(),
            });
        }
        let mut stats = Stats::default();
        sink(t0_s, x);
        for n in 1..=n_steps {
            let t = t0_s + (n - 1) as f64 * step_s;
            self.step(sys, t, x, step_s);
            stats.n_rhs += 2;
            stats.n_accepted += 1;
            let t_new = t0_s + n as f64 * step_s;
            if x.iter().any(|v| !v.is_finite()) {
                return Err(SimError::NonFiniteState { t_s: t_new });
            }
            sink(t_new, x);
        }
        Ok(stats)
    }
}

/// Views a [`LinearTimeVarying`] system as an [`OdeSystem`] (`f = A(t) x + g(t)`), e.g. to
/// run the same model through [`AdaptiveRk`](super::AdaptiveRk) for comparison.
#[derive(Debug, Clone)]
pub struct LtvOde<S> {
    /// The wrapped system.
    pub system: S,
    a: DMatrix<f64>,
    g: Vec<f64>,
}

impl<S: LinearTimeVarying> LtvOde<S> {
    /// Wraps `system`, allocating its `A` and `g` buffers once.
    pub fn new(system: S) -> Self {
        let n = system.dim();
        Self {
            system,
            a: DMatrix::zeros(n, n),
            g: vec![0.0; n],
        }
    }
}

impl<S: LinearTimeVarying> OdeSystem for LtvOde<S> {
    fn dim(&self) -> usize {
        self.system.dim()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.system.eval(t, &mut self.a, &mut self.g);
        let n = x.len();
        dx.copy_from_slice(&self.g);
        let a = self.a.as_slice();
        for (j, xj) in x.iter().enumerate() {
            for (d, aij) in dx.iter_mut().zip(&a[j * n..(j + 1) * n]) {
                *d += aij * xj;
            }
        }
    }
}

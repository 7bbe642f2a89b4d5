//! Fixed-step explicit Runge–Kutta.

use super::kernel::Kernel;
use super::{OdeSystem, Stats, Tableau, combine, tableau::RK4};
use crate::SimError;

/// A fixed-step integrator for any [`Tableau`]; buffers are allocated once in
/// [`FixedRk::new`], steps never allocate.
#[derive(Debug, Clone)]
pub struct FixedRk {
    tableau: Tableau,
    /// The stages, one after another ([`super::combine`]).
    k: Vec<f64>,
    y: Vec<f64>,
    /// RK4's sums with the dimension and weights fixed at compile time, for dimensions 1–16
    /// (the same values as [`combine`], faster; [`super::kernel`]).
    kernel: Option<Kernel>,
}

impl FixedRk {
    /// An integrator for systems of dimension `dim` using `tableau`'s propagated solution
    /// (error estimate and dense output, if any, are ignored).
    pub fn new(tableau: Tableau, dim: usize) -> Self {
        Self {
            tableau,
            k: vec![0.0; dim * tableau.stages()],
            y: vec![0.0; dim],
            kernel: if tableau == RK4 {
                Kernel::for_dim(dim)
            } else {
                None
            },
        }
    }

    /// The classical RK4 for dimension `dim`.
    pub fn rk4(dim: usize) -> Self {
        Self::new(RK4, dim)
    }

    /// The method.
    pub fn tableau(&self) -> &Tableau {
        &self.tableau
    }

    /// One step of size `h` from `(t, x)`, overwriting `x`; returns the number of RHS calls.
    pub fn step<S: OdeSystem>(&mut self, sys: &mut S, t: f64, x: &mut [f64], h: f64) -> u64 {
        let tab = self.tableau;
        let n = x.len();
        if let Some(kern) = self.kernel {
            sys.rhs(t, x, &mut self.k[..n]);
            macro_rules! stages {
                ($($i:literal)*) => {$({
                    let (done, rest) = self.k.split_at_mut($i * n);
                    kern.rk4::<$i>(&mut self.y, x, h, done);
                    sys.rhs(t + tab.c[$i] * h, &self.y, &mut rest[..n]);
                })*};
            }
            stages!(1 2 3);
            kern.rk4::<4>(&mut self.y, x, h, &self.k);
            x.copy_from_slice(&self.y);
            return 4;
        }
        for i in 0..tab.stages() {
            let (done, rest) = self.k.split_at_mut(i * n);
            combine(&mut self.y, x, h, tab.a[i], done);
            sys.rhs(t + tab.c[i] * h, &self.y, &mut rest[..n]);
        }
        let y = &mut self.y;
        combine(y, x, h, tab.b, &self.k);
        x.copy_from_slice(y);
        tab.stages() as u64
    }

    /// `n_steps` steps of `step_s` from `(t0_s, x)`; `x` holds the final state. Calls
    /// [`OdeSystem::project`] and then `sink(t, x)` after every step (and `sink` at `t0_s`). Errors on a dimension mismatch, a
    /// non-positive step, or a state that stops being finite.
    pub fn integrate<S: OdeSystem, F: FnMut(f64, &[f64])>(
        &mut self,
        sys: &mut S,
        t0_s: f64,
        x: &mut [f64],
        step_s: f64,
        n_steps: u64,
        mut sink: F,
    ) -> Result<Stats, SimError> {
        crate::integrate::adaptive::check_dims(sys.dim(), x.len(), self.y.len())?;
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
            // t from the step count, not by accumulation: no drift over 10^7 steps.
            let t = t0_s + (n - 1) as f64 * step_s;
            stats.n_rhs += self.step(sys, t, x, step_s);
            stats.n_accepted += 1;
            let t_new = t0_s + n as f64 * step_s;
            sys.project(t_new, x);
            if x.iter().any(|v| !v.is_finite()) {
                return Err(SimError::NonFiniteState { t_s: t_new });
            }
            sink(t_new, x);
        }
        Ok(stats)
    }
}

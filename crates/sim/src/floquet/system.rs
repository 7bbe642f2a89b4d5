//! What the Floquet analysis needs of a system: `ż = A(t) z`, `A(t + T) = A(t)`.
//!
//! [`PeriodicSystem`] is the one trait: the dimension, the period and `A(t)`. Implemented here
//! for a constant matrix ([`ConstantSystem`]), a closure ([`PeriodicFn`], for closed forms and
//! tests) and any [`ClosedLoop`] in an orbit ([`ClosedLoopPeriodic`]: the homogeneous part of
//! [`VaryingClosedLoop`], period = the orbit's). A future combined attitude system implements
//! the same three methods.

use crate::SimError;
use crate::closed_loop::ClosedLoop;
use crate::closed_loop::varying::VaryingClosedLoop;
use crate::integrate::LinearTimeVarying;
use nalgebra::DMatrix;
use orbit::Orbit;
use scenario::ReferenceInput;

/// A periodic linear system `ż = A(t) z` with `A(t + T) = A(t)`.
///
/// `Clone + Send + Sync` so that the transition matrices of disjoint intervals can be computed in
/// parallel, each thread with its own copy (evaluations may keep warm-start state, hence
/// `&mut self`).
pub trait PeriodicSystem: Clone + Send + Sync {
    /// Dimension n of the state.
    fn dim(&self) -> usize;
    /// The period T, s (> 0, finite).
    fn period_s(&self) -> f64;
    /// Writes `A(t)` (`n × n`) into `a`.
    fn a_at(&mut self, t_s: f64, a: &mut DMatrix<f64>);
}

/// Checks the period and dimension of `sys` once, before any work.
pub(crate) fn validate<S: PeriodicSystem>(sys: &S) -> Result<(), SimError> {
    let t = sys.period_s();
    if !(t.is_finite() && t > 0.0) {
        return Err(SimError::InvalidArgument {
            what: "period_s",
            expected: "a finite period > 0",
            found: t.to_string(),
        });
    }
    if sys.dim() == 0 {
        return Err(SimError::Dimension {
            what: "periodic system",
            expected: 1,
            found: 0,
        });
    }
    Ok(())
}

/// A constant matrix seen as a periodic system of any period.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantSystem {
    a: DMatrix<f64>,
    period_s: f64,
}

impl ConstantSystem {
    /// `ż = A z` with the (arbitrary) period `period_s`; `A` must be square.
    pub fn new(a: DMatrix<f64>, period_s: f64) -> Result<Self, SimError> {
        if !a.is_square() {
            return Err(SimError::Dimension {
                what: "A (square)",
                expected: a.nrows(),
                found: a.ncols(),
            });
        }
        Ok(Self { a, period_s })
    }
}

impl PeriodicSystem for ConstantSystem {
    fn dim(&self) -> usize {
        self.a.nrows()
    }
    fn period_s(&self) -> f64 {
        self.period_s
    }
    fn a_at(&mut self, _t_s: f64, a: &mut DMatrix<f64>) {
        a.copy_from(&self.a);
    }
}

/// A periodic system given by a closure `f(t, A)` that writes `A(t)`.
#[derive(Debug, Clone)]
pub struct PeriodicFn<F> {
    dim: usize,
    period_s: f64,
    f: F,
}

impl<F: Fn(f64, &mut DMatrix<f64>) + Clone + Send + Sync> PeriodicFn<F> {
    /// The system of dimension `dim` and period `period_s` whose `A(t)` is written by `f`.
    pub fn new(dim: usize, period_s: f64, f: F) -> Self {
        Self { dim, period_s, f }
    }
}

impl<F: Fn(f64, &mut DMatrix<f64>) + Clone + Send + Sync> PeriodicSystem for PeriodicFn<F> {
    fn dim(&self) -> usize {
        self.dim
    }
    fn period_s(&self) -> f64 {
        self.period_s
    }
    fn a_at(&mut self, t_s: f64, a: &mut DMatrix<f64>) {
        (self.f)(t_s, a);
    }
}

/// No reference input: the Floquet analysis needs only the homogeneous part.
static NO_INPUT: ReferenceInput = ReferenceInput::None;

/// A [`ClosedLoop`] in an orbit as a periodic system: `A(t) = A_cl0 + P ΔA(t) Pᵀ` of
/// [`VaryingClosedLoop`] (its forcing — δe_ref, δn, the bias — does not enter the stability
/// of the loop and is dropped), `T` = the orbit's period.
#[derive(Debug, Clone)]
pub struct ClosedLoopPeriodic<'a> {
    system: VaryingClosedLoop<'a>,
    period_s: f64,
    g: Vec<f64>,
}

impl<'a> ClosedLoopPeriodic<'a> {
    /// The closed loop `cl` in `orbit`.
    pub fn new(cl: &'a ClosedLoop, orbit: Orbit) -> Self {
        let period_s = orbit.period_s();
        Self {
            system: VaryingClosedLoop::new(cl, orbit, &NO_INPUT),
            period_s,
            g: vec![0.0; cl.n_states()],
        }
    }
}

impl PeriodicSystem for ClosedLoopPeriodic<'_> {
    fn dim(&self) -> usize {
        self.g.len()
    }
    fn period_s(&self) -> f64 {
        self.period_s
    }
    fn a_at(&mut self, t_s: f64, a: &mut DMatrix<f64>) {
        self.system.eval(t_s, a, &mut self.g);
    }
}

/// `sys` in balanced coordinates `z = D z̃`: `Ã(t) = D⁻¹ A(t) D` with D the Parlett–Reinsch
/// balancing of A(0) (powers of two: the similarity is exact). The monodromy becomes
/// `D⁻¹ M D`, with the same multipliers; the exponentials of the intervals get norms near
/// the spectral scale instead of the compensator realisation's (fewer squarings, smaller
/// rounding).
#[derive(Debug, Clone)]
pub struct Balanced<S> {
    inner: S,
    /// `d[j] / d[i]` for entry (i, j), column-major.
    ratio: Vec<f64>,
}

impl<S: PeriodicSystem> Balanced<S> {
    /// Balances `sys` on its A(0).
    pub fn new(sys: &S) -> Self {
        let n = sys.dim();
        let mut inner = sys.clone();
        let mut a = DMatrix::zeros(n, n);
        inner.a_at(0.0, &mut a);
        let d = if a.iter().all(|v| v.is_finite()) {
            nalgebra::linalg::balancing::balance_parlett_reinsch(&mut a)
        } else {
            nalgebra::DVector::from_element(n, 1.0)
        };
        let ratio = (0..n)
            .flat_map(|j| (0..n).map(move |i| (i, j)))
            .map(|(i, j)| d[j] / d[i])
            .collect();
        Self { inner, ratio }
    }
}

impl<S: PeriodicSystem> PeriodicSystem for Balanced<S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn period_s(&self) -> f64 {
        self.inner.period_s()
    }
    fn a_at(&mut self, t_s: f64, a: &mut DMatrix<f64>) {
        self.inner.a_at(t_s, a);
        for (v, r) in a.iter_mut().zip(&self.ratio) {
            *v *= r;
        }
    }
}

//! The time-varying closed loop as an ODE: `ż = (A_cl0 + P ΔA(t) Pᵀ) z + b_ref δe_ref(t) +
//! b_δn δn(t) + P bias(t)` (see [`super`]).
//!
//! One evaluation: the orbit's cheap rates at t, interpolated from a one-period table
//! ([`super::orbit_table`]; a warm-started Kepler solve for e > 0.5), the model's few varying entries ([`TimeVaryingModel::eval`]), one
//! dense `n × n` product and the sparse corrections. It implements both [`OdeSystem`] (for the
//! adaptive Runge–Kutta engine) and [`LinearTimeVarying`] (for Magnus 4).

use super::ClosedLoop;
use super::orbit_table::{DEFAULT_NODES, OrbitTable, TABLE_MAX_E};
use crate::input::ReferenceInput;
use crate::integrate::{LinearTimeVarying, OdeSystem};
use dualspin::timevarying::{TimeVaryingModel, Variation};
use nalgebra::DMatrix;
use orbit::{Orbit, OrbitRates, Propagator};

/// Where the orbit's rates come from.
#[derive(Debug, Clone)]
pub enum OrbitSource {
    /// Interpolated from a one-period table ([`OrbitTable`], e ≤ [`TABLE_MAX_E`]).
    Table(OrbitTable),
    /// A warm-started Kepler solve per evaluation.
    Direct(Box<Propagator>),
}

impl OrbitSource {
    /// The table for e ≤ [`TABLE_MAX_E`], else the direct solve.
    pub fn for_orbit(orbit: Orbit) -> Self {
        if orbit.eccentricity() <= TABLE_MAX_E {
            OrbitSource::Table(OrbitTable::new(&orbit, DEFAULT_NODES))
        } else {
            OrbitSource::Direct(Box::new(Propagator::new(orbit)))
        }
    }

    /// The rates at `t_s`.
    #[inline]
    pub fn rates_at(&mut self, t_s: f64) -> OrbitRates {
        match self {
            OrbitSource::Table(t) => t.rates_at(t_s),
            OrbitSource::Direct(p) => p.rates_at(t_s),
        }
    }
}

/// The closed loop with its orbit and input, ready to integrate.
#[derive(Debug, Clone)]
pub struct VaryingClosedLoop<'a> {
    cl: &'a ClosedLoop,
    input: &'a ReferenceInput,
    prop: OrbitSource,
    var: Variation,
    /// δe_ref inside the current segment, for piecewise-constant inputs.
    segment_value_v: f64,
    n: usize,
}

impl<'a> VaryingClosedLoop<'a> {
    /// The system for loop `cl` in `orbit` driven by `input`.
    pub fn new(cl: &'a ClosedLoop, orbit: Orbit, input: &'a ReferenceInput) -> Self {
        Self {
            cl,
            input,
            prop: OrbitSource::for_orbit(orbit),
            var: Variation::default(),
            segment_value_v: 0.0,
            n: cl.n_states(),
        }
    }

    /// Sets δe_ref for the segment starting at `t_s` (piecewise-constant inputs switch only at
    /// segment boundaries, so the integrators never step across a discontinuity).
    pub fn start_segment(&mut self, t_s: f64) {
        self.segment_value_v = self.input.value_at(t_s);
    }

    #[inline]
    fn u_ref(&self, t: f64) -> f64 {
        if self.input.is_piecewise_constant() {
            self.segment_value_v
        } else {
            self.input.value_at(t)
        }
    }

    #[inline]
    fn update(&mut self, t: f64) {
        let rates = self.prop.rates_at(t);
        self.cl.model().eval(&rates, &mut self.var);
    }

    /// Writes the forcing g(t) = b_ref δe_ref + b_δn δn + P bias into `g` (after
    /// [`Self::update`]).
    #[inline]
    fn forcing(&self, t: f64, g: &mut [f64]) {
        let u = self.u_ref(t);
        let dn = self.var.delta_n_rad_s;
        for ((gi, br), bd) in g.iter_mut().zip(&self.cl.b_ref).zip(&self.cl.b_dn) {
            *gi = br * u + bd * dn;
        }
        let np = self.cl.n_plant_states();
        for (gi, b) in g[..np].iter_mut().zip(&self.var.bias) {
            *gi += b;
        }
    }
}

/// `dz += A z` for a column-major `n × n` matrix `a`, with the dimension known at compile time
/// (the inner loop unrolls and vectorises).
#[inline(always)]
fn matvec_add_fixed<const N: usize>(a: &[f64], z: &[f64], dz: &mut [f64]) {
    let dz: &mut [f64; N] = dz.try_into().expect("dz has the system's dimension");
    for (col, zj) in a.chunks_exact(N).zip(z) {
        let col: &[f64; N] = col.try_into().expect("chunks_exact yields N values");
        for i in 0..N {
            dz[i] += col[i] * zj;
        }
    }
}

/// `dz += A z`, dispatched on the dimension.
#[inline]
fn matvec_add(n: usize, a: &[f64], z: &[f64], dz: &mut [f64]) {
    macro_rules! dispatch {
        ($($m:literal)*) => {
            match n {
                $($m => matvec_add_fixed::<$m>(a, z, dz),)*
                _ => {
                    for (col, zj) in a.chunks_exact(n).zip(z) {
                        for (d, aij) in dz.iter_mut().zip(col) {
                            *d += aij * zj;
                        }
                    }
                }
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12);
}

impl OdeSystem for VaryingClosedLoop<'_> {
    fn dim(&self) -> usize {
        self.n
    }

    #[inline]
    fn rhs(&mut self, t: f64, z: &[f64], dz: &mut [f64]) {
        self.update(t);
        self.forcing(t, dz);
        matvec_add(self.n, &self.cl.a0, z, dz);
        for (e, &(i, j)) in self.cl.entries.iter().enumerate() {
            dz[i] += self.var.delta_a[e] * z[j];
        }
    }
}

impl LinearTimeVarying for VaryingClosedLoop<'_> {
    fn dim(&self) -> usize {
        self.n
    }

    fn eval(&mut self, t: f64, a: &mut DMatrix<f64>, g: &mut [f64]) {
        self.update(t);
        a.as_mut_slice().copy_from_slice(&self.cl.a0);
        for (e, &(i, j)) in self.cl.entries.iter().enumerate() {
            a[(i, j)] += self.var.delta_a[e];
        }
        self.forcing(t, g);
    }
}

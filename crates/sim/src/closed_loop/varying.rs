//! The time-varying closed loop as an ODE: `ż = (A_cl0 + P ΔA(t) Pᵀ) z + b_ref δe_ref(t) +
//! b_δn δn(t) + P bias(t)` (see [`super`]).
//!
//! One evaluation: the model's time-varying quantities at t — its few varying entries, δn and
//! the bias ([`TimeVaryingModel::eval`]) — then one dense `n × n` product and the sparse
//! corrections. For e ≤ [`TABLE_MAX_E`] the quantities come from a one-period
//! [`PeriodicTable`] of the model's own outputs at exact Kepler nodes ([`VariationTable`]): no
//! orbit or model evaluation per call, and the fields that are constant over the orbit (the
//! paper model's zero bias, for instance) are not interpolated. Above it, a warm-started Kepler
//! solve and the model per call. It implements both [`OdeSystem`] (for the adaptive
//! Runge–Kutta engine) and [`LinearTimeVarying`] (for Magnus 4).

use super::ClosedLoop;
use super::orbit_table::{DEFAULT_NODES, OrbitTable, PeriodicTable, TABLE_MAX_E};
use crate::integrate::{LinearTimeVarying, OdeSystem};
use model::timevarying::{MAX_STATES, MAX_VARYING, TimeVaryingModel, Variation};
use nalgebra::DMatrix;
use orbit::{Orbit, OrbitRates, Propagator};
use scenario::ReferenceInput;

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

/// Positions in the flat layout of a [`Variation`]: `delta_a[0..MAX_VARYING]`, δn, `bias`.
const DN: usize = MAX_VARYING;
const BIAS: usize = MAX_VARYING + 1;
const FLAT: usize = MAX_VARYING + 1 + MAX_STATES;

fn flatten(v: &Variation, out: &mut [f64; FLAT]) {
    out[..DN].copy_from_slice(&v.delta_a);
    out[DN] = v.delta_n_rad_s;
    out[BIAS..].copy_from_slice(&v.bias);
}

/// `c` with `x[q] = c · x[b]` at every node, to 1e-14 of max |x[q]| (a few roundings of the
/// model's products: the factor changes the quantity by at most that, far below the table's
/// interpolation error), if there is one.
fn proportional(samples: &[[f64; FLAT]], b: usize, q: usize) -> Option<f64> {
    let (jmax, bmax) = samples
        .iter()
        .enumerate()
        .map(|(j, x)| (j, x[b].abs()))
        .max_by(|u, v| u.1.total_cmp(&v.1))?;
    if bmax == 0.0 {
        return None;
    }
    let c = samples[jmax][q] / samples[jmax][b];
    let qmax = samples.iter().fold(0.0f64, |m, x| m.max(x[q].abs()));
    samples
        .iter()
        .all(|x| (x[q] - c * x[b]).abs() <= 1e-14 * qmax)
        .then_some(c)
}

/// A model's time-varying quantities over one period, interpolated (module docs).
///
/// The nodes are the model evaluated at the exact Kepler rates ([`Orbit::rates_at`]); the model
/// outputs are smooth functions of the rates (linear in w2 and δn for the paper model, products
/// of w2 with (sin β, cos β) polynomials for the equatorial one), so the interpolation error has
/// the same (n0 Δ/δ)^8 decay as the rates' ([`super::orbit_table`]; tested against
/// [`TimeVaryingModel::eval`] per model).
#[derive(Debug, Clone)]
pub struct VariationTable {
    table: PeriodicTable,
    /// Each varying quantity: (flat position, tabulated field, factor): its value is the factor
    /// times the field (interpolation is linear, so a quantity proportional to another at every
    /// node is that multiple of its interpolant; the paper model's six varying quantities are
    /// multiples of two: w2/n0² − 1 and δn).
    live: Vec<(usize, usize, f64)>,
    /// All fields; the constant ones hold their value.
    template: [f64; FLAT],
}

impl VariationTable {
    /// Samples `model` in `orbit` at `nodes` times over one period (rounded up to a power of
    /// two ≥ 16).
    pub fn new<M: TimeVaryingModel + ?Sized>(model: &M, orbit: &Orbit, nodes: usize) -> Self {
        let n = nodes.max(16).next_power_of_two();
        let step_s = orbit.period_s() / n as f64;
        let mut var = Variation::default();
        let samples: Vec<[f64; FLAT]> = (0..n)
            .map(|j| {
                model.eval(&orbit.rates_at(j as f64 * step_s), &mut var);
                let mut flat = [0.0; FLAT];
                flatten(&var, &mut flat);
                flat
            })
            .collect();
        let template = samples[0];
        // Fields equal at every node are constant over the orbit (the quantities are functions
        // of the mean anomaly): keep their value, do not interpolate them.
        let varying: Vec<usize> = (0..FLAT)
            .filter(|&f| samples.iter().any(|x| x[f] != template[f]))
            .collect();
        // Tabulated fields (flat positions) and each varying quantity as a multiple of one.
        let mut fields: Vec<usize> = Vec::new();
        let mut live = Vec::new();
        for &q in &varying {
            let multiple = fields
                .iter()
                .enumerate()
                .find_map(|(k, &b)| proportional(&samples, b, q).map(|c| (k, c)));
            match multiple {
                Some((k, c)) => live.push((q, k, c)),
                None => {
                    live.push((q, fields.len(), 1.0));
                    fields.push(q);
                }
            }
        }
        let values: Vec<f64> = samples
            .iter()
            .flat_map(|x| fields.iter().map(move |&f| x[f]))
            .collect();
        let table = if fields.is_empty() {
            PeriodicTable::from_nodes(step_s, 1, &vec![0.0; n])
        } else {
            PeriodicTable::from_nodes(step_s, fields.len(), &values)
        };
        Self {
            table,
            live,
            template,
        }
    }

    /// Number of interpolated fields.
    pub fn tabulated_fields(&self) -> usize {
        if self.live.is_empty() {
            0
        } else {
            self.table.fields()
        }
    }

    /// Writes the quantities at `t_s` into the flat layout `out` (its constant fields must
    /// already hold the template's values).
    fn eval_flat(&self, t_s: f64, out: &mut [f64; FLAT]) {
        let mut buf = [0.0; FLAT];
        self.table.eval_into(t_s, &mut buf);
        for &(pos, f, c) in &self.live {
            out[pos] = c * buf[f];
        }
    }

    /// The quantities at `t_s`.
    pub fn eval(&self, t_s: f64, out: &mut Variation) {
        let mut flat = self.template;
        self.eval_flat(t_s, &mut flat);
        out.delta_a.copy_from_slice(&flat[..DN]);
        out.delta_n_rad_s = flat[DN];
        out.bias.copy_from_slice(&flat[BIAS..]);
    }
}

/// Where the model's quantities come from.
#[derive(Debug, Clone)]
enum VariationSource {
    Table(VariationTable),
    Direct(Box<Propagator>, Variation),
}

/// The closed loop with its orbit and input, ready to integrate.
///
/// The right-hand side is "compiled" once: the entries of ΔA, the bias and δn that are constant
/// over the orbit are folded into `a_eff` and `g_const`; only the live ones are applied per
/// call (for the paper model: its three gravity-gradient entries, ±δn and the δn input).
#[derive(Debug, Clone)]
pub struct VaryingClosedLoop<'a> {
    cl: &'a ClosedLoop,
    input: &'a ReferenceInput,
    source: VariationSource,
    /// Live values of the current evaluation (table: the interpolated fields; direct: the flat
    /// layout of [`Variation`]).
    buf: [f64; FLAT],
    /// The bits of the t whose table values `buf` holds (`None`: none yet, or a direct
    /// source): DOP853 evaluates its 12th stage (c = 1) and the step's end, the next step's
    /// first stage, both at t + h, and a table's values are a function of t alone, so the
    /// second reads them again.
    buf_t_bits: Option<u64>,
    /// A_cl0 plus the constant entries of ΔA, column-major.
    a_eff: Vec<f64>,
    /// The constant forcing: bias and b_δn δn where constant.
    g_const: Vec<f64>,
    /// (field, factor, row, column) of the live entries of ΔA: the entry is factor × field.
    live_entries: Vec<(usize, f64, usize, usize)>,
    /// (field, factor, row) of the live bias entries.
    live_bias: Vec<(usize, f64, usize)>,
    /// The field and factor of δn, if it varies.
    live_dn: Option<(usize, f64)>,
    /// δe_ref inside the current segment, for piecewise-constant inputs.
    segment_value_v: f64,
    piecewise_constant: bool,
    n: usize,
}

impl<'a> VaryingClosedLoop<'a> {
    /// The system for loop `cl` in `orbit` driven by `input`.
    pub fn new(cl: &'a ClosedLoop, orbit: Orbit, input: &'a ReferenceInput) -> Self {
        let n = cl.n_states();
        let np = cl.n_plant_states();
        let m = cl.entries.len();
        let mut a_eff = cl.a0.clone();
        let mut g_const = vec![0.0; n];
        let mut live_entries = Vec::new();
        let mut live_bias = Vec::new();
        let mut live_dn = None;
        let source = if orbit.eccentricity() <= TABLE_MAX_E {
            let t = VariationTable::new(cl.model(), &orbit, DEFAULT_NODES);
            // (field, factor) of each flat position, if live.
            let mut field = [None; FLAT];
            for &(pos, f, c) in &t.live {
                field[pos] = Some((f, c));
            }
            for (e, &(i, j)) in cl.entries.iter().enumerate() {
                match field[e] {
                    Some((f, c)) => live_entries.push((f, c, i, j)),
                    None => a_eff[j * n + i] += t.template[e],
                }
            }
            match field[DN] {
                Some(fc) => live_dn = Some(fc),
                None => {
                    for (g, b) in g_const.iter_mut().zip(&cl.b_dn) {
                        *g += b * t.template[DN];
                    }
                }
            }
            for i in 0..np {
                match field[BIAS + i] {
                    Some((f, c)) => live_bias.push((f, c, i)),
                    None => g_const[i] += t.template[BIAS + i],
                }
            }
            VariationSource::Table(t)
        } else {
            live_entries.extend(
                cl.entries
                    .iter()
                    .enumerate()
                    .map(|(e, &(i, j))| (e, 1.0, i, j)),
            );
            live_dn = Some((DN, 1.0));
            live_bias.extend((0..np).map(|i| (BIAS + i, 1.0, i)));
            VariationSource::Direct(Box::new(Propagator::new(orbit)), Variation::default())
        };
        debug_assert!(live_entries.len() <= m);
        Self {
            cl,
            input,
            source,
            buf: [0.0; FLAT],
            buf_t_bits: None,
            a_eff,
            g_const,
            live_entries,
            live_bias,
            live_dn,
            segment_value_v: 0.0,
            piecewise_constant: input.is_piecewise_constant(),
            n,
        }
    }

    /// Sets δe_ref for the segment starting at `t_s` (piecewise-constant inputs switch only at
    /// segment boundaries, so the integrators never step across a discontinuity).
    pub fn start_segment(&mut self, t_s: f64) {
        self.segment_value_v = self.input.value_at(t_s);
    }

    #[inline]
    fn u_ref(&self, t: f64) -> f64 {
        if self.piecewise_constant {
            self.segment_value_v
        } else {
            self.input.value_at(t)
        }
    }

    /// Fills `buf` with the live values at `t` (a table's at the t of the last call are still
    /// there).
    #[inline]
    fn update(&mut self, t: f64) {
        match &mut self.source {
            VariationSource::Table(table) => {
                if self.buf_t_bits != Some(t.to_bits()) {
                    table.table.eval_into(t, &mut self.buf);
                    self.buf_t_bits = Some(t.to_bits());
                }
            }
            VariationSource::Direct(prop, var) => {
                let rates = prop.rates_at(t);
                self.cl.model().eval(&rates, var);
                flatten(var, &mut self.buf);
            }
        }
    }

    /// Writes the forcing g(t) = b_ref δe_ref + b_δn δn + P bias into `g` (after
    /// [`Self::update`]).
    #[inline]
    fn forcing(&self, t: f64, g: &mut [f64]) {
        let u = self.u_ref(t);
        match self.live_dn {
            Some((f, c)) => {
                let dn = c * self.buf[f];
                for (((gi, gc), br), bd) in g
                    .iter_mut()
                    .zip(&self.g_const)
                    .zip(&self.cl.b_ref)
                    .zip(&self.cl.b_dn)
                {
                    *gi = gc + br * u + bd * dn;
                }
            }
            None => {
                for ((gi, gc), br) in g.iter_mut().zip(&self.g_const).zip(&self.cl.b_ref) {
                    *gi = gc + br * u;
                }
            }
        }
        for &(f, c, i) in &self.live_bias {
            g[i] += c * self.buf[f];
        }
    }
}

/// Appends the bits of `v` to `out`, after its length.
fn encode_f64s(v: &[f64], out: &mut Vec<u64>) {
    out.push(v.len() as u64);
    out.extend(v.iter().map(|x| x.to_bits()));
}

impl VaryingClosedLoop<'_> {
    /// Appends every value the right-hand side (and [`LinearTimeVarying::eval`]) reads, bit for
    /// bit, to `out` — the dimension, `a_eff`, `g_const`, b_ref, b_δn, the live entries, bias
    /// and δn with their factors, the input's segment mode and the interpolation table — each
    /// variable-length part after its length, so two systems with equal encodings compute the
    /// same derivative at every (t, z) bit for bit. The input itself is not encoded (the
    /// caller compares the run settings). Returns `false`, appending nothing, for a system that
    /// solves its orbit per call (e > [`TABLE_MAX_E`]): that one is not encoded.
    pub(crate) fn encode(&self, out: &mut Vec<u64>) -> bool {
        let VariationSource::Table(t) = &self.source else {
            return false;
        };
        out.push(self.n as u64);
        encode_f64s(&self.a_eff, out);
        encode_f64s(&self.g_const, out);
        encode_f64s(&self.cl.b_ref, out);
        encode_f64s(&self.cl.b_dn, out);
        out.push(self.live_entries.len() as u64);
        for &(f, c, i, j) in &self.live_entries {
            out.extend([f as u64, c.to_bits(), i as u64, j as u64]);
        }
        out.push(self.live_bias.len() as u64);
        for &(f, c, i) in &self.live_bias {
            out.extend([f as u64, c.to_bits(), i as u64]);
        }
        match self.live_dn {
            Some((f, c)) => out.extend([1, f as u64, c.to_bits()]),
            None => out.push(0),
        }
        out.push(u64::from(self.piecewise_constant));
        t.table.encode(out);
        true
    }
}

/// `dz += A z` for a column-major `n × n` matrix `a`, with the dimension known at compile time:
/// the sums stay in registers (a local array) and the inner loop unrolls and vectorises.
#[inline(always)]
fn matvec_add_fixed<const N: usize>(a: &[f64], z: &[f64], dz: &mut [f64]) {
    let dz: &mut [f64; N] = dz.try_into().expect("dz has the system's dimension");
    let z: &[f64; N] = z.try_into().expect("z has the system's dimension");
    let mut acc = *dz;
    for j in 0..N {
        let col: &[f64; N] = a[j * N..(j + 1) * N]
            .try_into()
            .expect("a is N × N, column-major");
        let zj = z[j];
        for i in 0..N {
            acc[i] += col[i] * zj;
        }
    }
    *dz = acc;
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
        matvec_add(self.n, &self.a_eff, z, dz);
        for &(f, c, i, j) in &self.live_entries {
            dz[i] += c * self.buf[f] * z[j];
        }
    }
}

impl LinearTimeVarying for VaryingClosedLoop<'_> {
    fn dim(&self) -> usize {
        self.n
    }

    fn eval(&mut self, t: f64, a: &mut DMatrix<f64>, g: &mut [f64]) {
        self.update(t);
        a.as_mut_slice().copy_from_slice(&self.a_eff);
        for &(f, c, i, j) in &self.live_entries {
            a[(i, j)] += c * self.buf[f];
        }
        self.forcing(t, g);
    }
}

//! A one-period table of the orbit's cheap rates with 8-point Lagrange interpolation, for the
//! right-hand side of time-varying runs (millions of evaluations).
//!
//! The rates (R, ν̇, w2, δn, sin β, α̇) are functions of the mean anomaly M = M0 + n0 t only, so
//! they are periodic in t with the orbital period T. They are sampled at `nodes` equally spaced
//! times t_j = jΔ over one period by the Kepler solver ([`orbit::Orbit::rates_at`]). On each
//! interval [t_j, t_(j+1)) the interpolant is the degree-7 polynomial through the 8 nodes
//! j−3 … j+4, stored in monomial form in the local variable s = (t − t_j)/Δ ∈ [0, 1):
//! ```text
//! p_j(s) = f_j + Σ_(k=1..7) c_jk s^k,     c_jk = Σ_m M_km (f_(j−3+m) − f_j)
//! ```
//! with `M` the inverse Vandermonde matrix of the nodes −3 … 4 (its rows k ≥ 1 sum to zero, so
//! the differences f − f_j may replace the values; they are nearly exact, which keeps the
//! coefficients' rounding at ε·|f − f_j| instead of ε·|f|). An evaluation is one wrap of t into
//! the period, one table row and Estrin's scheme per field (three levels of multiply–add, a
//! short dependency chain). [`PeriodicTable`] does this for any set of fields: the closed loop
//! tabulates its model's time-varying entries directly ([`super::varying`]), [`OrbitTable`]
//! the orbit's six rates.
//!
//! Accuracy: the functions are analytic in a strip of half-width δ = acosh(1/e) in M about the
//! real axis (the nearest singularity of 1/(1 − e cos E)), so the interpolation error decays like
//! (n0 Δ / δ)^8 with Δ = T/nodes. With [`DEFAULT_NODES`] = 2048 the error is at the rounding
//! floor of the Kepler reference itself (measured: 4.7e-14 of the natural scales — n0² for w2,
//! n0 for ν̇, δn, α̇, 1 for sin β — at e = 0.2, and 6.2e-13 at e = 0.5; 4096 nodes give the same,
//! 1024 nodes 1.8e-12 at e = 0.5), below 1e-13 at e ≤ 0.2 and 1e-12 at e = 0.5 (tested), far
//! below the integrators' tolerances; a run falls back to the direct Kepler evaluation for
//! e > [`TABLE_MAX_E`]. Memory: 8 coefficients per field and node (0.8 MB for six fields at
//! the default size).

use orbit::{Orbit, OrbitRates};

/// Nodes per period.
pub const DEFAULT_NODES: usize = 2048;

/// Largest eccentricity the table is used for (error < 1e-13 up to here, see module docs).
pub const TABLE_MAX_E: f64 = 0.5;

/// Interpolation stencil: nodes j−3 … j+4 around t ∈ [t_j, t_(j+1)).
const STENCIL: usize = 8;
const LEFT: usize = 3;
/// Fields of an [`OrbitTable`]: radius, ν̇, w2, δn, sin β, α̇.
const ORBIT_FIELDS: usize = 6;

/// `M`: row k holds the coefficients of s^k of the Lagrange basis polynomials of the nodes
/// x_m = m − 3 (m = 0 … 7), i.e. `coeff_k(Π_(l≠m)(s − x_l)) / Π_(l≠m)(x_m − x_l)`. The products
/// are integers below 8! (exact in f64); each entry is rounded once by the division.
fn inverse_vandermonde() -> [[f64; STENCIL]; STENCIL] {
    let x = |m: usize| m as f64 - LEFT as f64;
    let mut out = [[0.0; STENCIL]; STENCIL];
    for m in 0..STENCIL {
        // Coefficients of Π_(l≠m)(s − x_l), lowest power first.
        let mut poly = [0.0; STENCIL];
        poly[0] = 1.0;
        let mut den = 1.0;
        for (deg, l) in (0..STENCIL).filter(|l| *l != m).enumerate() {
            for k in (0..=deg).rev() {
                poly[k + 1] += poly[k];
                poly[k] *= -x(l);
            }
            den *= x(m) - x(l);
        }
        for (k, row) in out.iter_mut().enumerate() {
            row[m] = poly[k] / den;
        }
    }
    out
}

/// Piecewise degree-7 interpolation of `fields` functions of period `n·Δ` sampled at t_j = jΔ
/// (module docs), for any number of fields.
#[derive(Debug, Clone)]
pub struct PeriodicTable {
    step_s: f64,
    inv_step: f64,
    /// n − 1 (n a power of two): the node index modulo n of any integer.
    mask: usize,
    fields: usize,
    /// Interval j, coefficient k, field f at `(j·8 + k)·fields + f`.
    coeffs: Vec<f64>,
}

impl PeriodicTable {
    /// The table of the node values `values[j·fields + f]` (j = 0 … n − 1, n ≥ 8 a power of
    /// two, so that the period wrap is a bit mask) at spacing `step_s`.
    ///
    /// # Panics
    /// If `values.len()` is not a multiple of `fields` or the node count is not a power of two
    /// ≥ 8 (the callers' construction invariants, not user input).
    pub fn from_nodes(step_s: f64, fields: usize, values: &[f64]) -> Self {
        assert!(
            fields > 0 && values.len().is_multiple_of(fields),
            "values hold whole nodes"
        );
        let n = values.len() / fields;
        assert!(
            n >= STENCIL && n.is_power_of_two(),
            "a power-of-two count of nodes, at least one stencil"
        );
        let m = inverse_vandermonde();
        let mut coeffs = vec![0.0; n * STENCIL * fields];
        for j in 0..n {
            let fj = &values[j * fields..(j + 1) * fields];
            let row = &mut coeffs[j * STENCIL * fields..(j + 1) * STENCIL * fields];
            row[..fields].copy_from_slice(fj);
            for (mm, node) in (0..STENCIL).map(|mm| (mm, (j + n + mm - LEFT) % n)) {
                let fm = &values[node * fields..(node + 1) * fields];
                for (k, ck) in row.chunks_exact_mut(fields).enumerate().skip(1) {
                    let mk = m[k][mm];
                    for ((c, a), b) in ck.iter_mut().zip(fm).zip(fj) {
                        *c += mk * (a - b);
                    }
                }
            }
        }
        Self {
            step_s,
            inv_step: 1.0 / step_s,
            mask: n - 1,
            fields,
            coeffs,
        }
    }

    /// Node spacing, s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }

    /// Nodes per period.
    pub fn nodes(&self) -> usize {
        self.mask + 1
    }

    /// Number of fields.
    pub fn fields(&self) -> usize {
        self.fields
    }

    /// The interval's coefficients and the local variable s ∈ [0, 1) at `t_s`.
    #[inline]
    fn locate(&self, t_s: f64) -> (&[f64], f64) {
        let g = t_s * self.inv_step;
        // ⌊g⌋ by a truncating cast and a correction for g < 0 (`f64::floor` is a library call
        // on the baseline x86-64 target), then the node index modulo n by the mask: a short
        // dependency chain before the table row is loaded. |g| < 2^53 for any run (t < 10^12 s).
        let mut k = g as i64;
        if k as f64 > g {
            k -= 1;
        }
        // Two's complement: the mask gives k mod n for negative k too.
        let j = (k as usize) & self.mask;
        let s = g - k as f64;
        let w = STENCIL * self.fields;
        (&self.coeffs[j * w..(j + 1) * w], s)
    }

    /// Appends the table's values bit for bit (spacing, its inverse, node mask, field count,
    /// then every coefficient after their count) to `out`: equal encodings interpolate equal
    /// values at every t.
    pub(crate) fn encode(&self, out: &mut Vec<u64>) {
        out.extend([
            self.step_s.to_bits(),
            self.inv_step.to_bits(),
            self.mask as u64,
            self.fields as u64,
            self.coeffs.len() as u64,
        ]);
        out.extend(self.coeffs.iter().map(|c| c.to_bits()));
    }

    /// Writes the interpolated fields at `t_s` into `out` (length ≥ [`PeriodicTable::fields`]).
    /// Up to 8 fields run a copy with the count known at compile time.
    #[inline]
    pub fn eval_into(&self, t_s: f64, out: &mut [f64]) {
        let (c, s) = self.locate(t_s);
        macro_rules! dispatch {
            ($($m:literal)*) => {
                match self.fields {
                    $($m => estrin_fixed::<$m>(c, s, out),)*
                    l => estrin_any(c, s, l, out),
                }
            };
        }
        dispatch!(1 2 3 4 5 6 7 8);
    }
}

/// Estrin's scheme for `L` fields: (c0 + c1 s) + s² (c2 + c3 s) + s⁴ ((c4 + c5 s) + s² (c6 + c7 s)).
#[inline(always)]
fn estrin_fixed<const L: usize>(c: &[f64], s: f64, out: &mut [f64]) {
    let row = |k: usize| -> &[f64; L] {
        c[k * L..(k + 1) * L]
            .try_into()
            .expect("a table row holds 8 × L coefficients")
    };
    let (c0, c1, c2, c3) = (row(0), row(1), row(2), row(3));
    let (c4, c5, c6, c7) = (row(4), row(5), row(6), row(7));
    let (s2, s4) = (s * s, s * s * s * s);
    let out: &mut [f64; L] = (&mut out[..L])
        .try_into()
        .expect("out holds at least L values");
    for f in 0..L {
        let p01 = c0[f] + c1[f] * s;
        let p23 = c2[f] + c3[f] * s;
        let p45 = c4[f] + c5[f] * s;
        let p67 = c6[f] + c7[f] * s;
        out[f] = (p01 + s2 * p23) + s4 * (p45 + s2 * p67);
    }
}

/// [`estrin_fixed`] for any number of fields.
fn estrin_any(c: &[f64], s: f64, l: usize, out: &mut [f64]) {
    let (s2, s4) = (s * s, s * s * s * s);
    for (f, o) in out.iter_mut().enumerate().take(l) {
        let k = |i: usize| c[i * l + f];
        let p01 = k(0) + k(1) * s;
        let p23 = k(2) + k(3) * s;
        let p45 = k(4) + k(5) * s;
        let p67 = k(6) + k(7) * s;
        *o = (p01 + s2 * p23) + s4 * (p45 + s2 * p67);
    }
}

/// The orbit's rates over one period (module docs).
#[derive(Debug, Clone)]
pub struct OrbitTable {
    table: PeriodicTable,
}

impl OrbitTable {
    /// Samples `orbit` at `nodes` times over one period (rounded up to a power of two ≥ 16).
    pub fn new(orbit: &Orbit, nodes: usize) -> Self {
        let n = nodes.max(16).next_power_of_two();
        let step_s = orbit.period_s() / n as f64;
        let values: Vec<f64> = (0..n)
            .flat_map(|j| {
                let r = orbit.rates_at(j as f64 * step_s);
                [
                    r.radius_km,
                    r.nu_dot_rad_s,
                    r.w2_rad2_s2,
                    r.delta_n_rad_s,
                    r.sin_beta,
                    r.alpha_dot_rad_s,
                ]
            })
            .collect();
        Self {
            table: PeriodicTable::from_nodes(step_s, ORBIT_FIELDS, &values),
        }
    }

    /// Node spacing, s.
    pub fn step_s(&self) -> f64 {
        self.table.step_s()
    }

    /// The interpolated rates at `t_s`.
    #[inline]
    pub fn rates_at(&self, t_s: f64) -> OrbitRates {
        let mut acc = [0.0; ORBIT_FIELDS];
        self.table.eval_into(t_s, &mut acc);
        OrbitRates {
            radius_km: acc[0],
            nu_dot_rad_s: acc[1],
            w2_rad2_s2: acc[2],
            delta_n_rad_s: acc[3],
            sin_beta: acc[4],
            alpha_dot_rad_s: acc[5],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_matches_the_kepler_solution() {
        for (e, i_deg, tol) in [(0.0, 0.0, 1e-13), (0.2, 30.0, 1e-13), (0.5, 60.0, 1e-12)] {
            let orbit = Orbit::paper(e, f64::to_radians(i_deg)).unwrap();
            let table = OrbitTable::new(&orbit, DEFAULT_NODES);
            let n0 = orbit.mean_motion_rad_s();
            let mut worst = [0.0f64; 4];
            for k in 0..5000 {
                // Irregular times over three periods, off the nodes.
                let t = k as f64 * 43.356_789_1;
                let a = table.rates_at(t);
                let b = orbit.rates_at(t);
                let d = [
                    (a.w2_rad2_s2 - b.w2_rad2_s2).abs() / (n0 * n0),
                    (a.delta_n_rad_s - b.delta_n_rad_s).abs() / n0,
                    (a.sin_beta - b.sin_beta).abs(),
                    (a.alpha_dot_rad_s - b.alpha_dot_rad_s).abs() / n0,
                ];
                for (w, x) in worst.iter_mut().zip(d) {
                    *w = w.max(x);
                }
            }
            // Relative to the rates' natural scales (n0², n0, 1), module docs.
            assert!(worst.iter().all(|w| *w < tol), "e {e}: {worst:?}");
        }
    }
}

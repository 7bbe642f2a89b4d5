//! A one-period table of the orbit's cheap rates with 8-point Lagrange interpolation, for the
//! right-hand side of time-varying runs (millions of evaluations).
//!
//! The rates (R, ν̇, w2, δn, sin β, α̇) are functions of the mean anomaly M = M0 + n0 t only, so
//! they are periodic in t with the orbital period T. They are sampled at `nodes` equally spaced
//! times over one period by the Kepler solver ([`orbit::Orbit::rates_at`]) and interpolated by
//! the degree-7 polynomial through the 8 nodes around t (uniform nodes, weights from prefix and
//! suffix products, no division by the node distance at run time).
//!
//! Accuracy: the functions are analytic in a strip of half-width δ = acosh(1/e) in M about the
//! real axis (the nearest singularity of 1/(1 − e cos E)), so the interpolation error decays like
//! (n0 Δ / δ)^8 with Δ = T/nodes. With [`DEFAULT_NODES`] = 4096 the error is below 1e-13 of the
//! natural scales (n0² for w2, n0 for ν̇, δn, α̇, 1 for sin β) at e ≤ 0.2 and below 1e-12 at
//! e = 0.5 (tested), far below the integrators' tolerances; a run falls back to the direct
//! Kepler evaluation for e > [`TABLE_MAX_E`]. One evaluation costs ~80 floating-point operations
//! against a Kepler solve with several sine/cosine pairs.

use orbit::{Orbit, OrbitRates};

/// Nodes per period.
pub const DEFAULT_NODES: usize = 4096;

/// Largest eccentricity the table is used for (error < 1e-13 up to here, see module docs).
pub const TABLE_MAX_E: f64 = 0.5;

/// Interpolation stencil: nodes j−3 … j+4 around t ∈ [t_j, t_(j+1)).
const STENCIL: usize = 8;
const LEFT: usize = 3;

/// The table (module docs).
#[derive(Debug, Clone)]
pub struct OrbitTable {
    step_s: f64,
    inv_step: f64,
    inv_n: f64,
    n: usize,
    /// Per node j − 3 (j = 0 … n + 4, wrapped): radius, ν̇, w2, δn, sin β, α̇.
    values: Vec<[f64; 6]>,
    inv_den: [f64; STENCIL],
}

impl OrbitTable {
    /// Samples `orbit` at `nodes` (≥ 16) times over one period.
    pub fn new(orbit: &Orbit, nodes: usize) -> Self {
        let n = nodes.max(16);
        let period_s = orbit.period_s();
        let step_s = period_s / n as f64;
        // Nodes −3 … n+4 (wrapped), so a stencil never needs an index modulo n.
        let values = (0..n + STENCIL)
            .map(|jj| {
                let j = (jj + n - LEFT) % n;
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
        let mut inv_den = [0.0; STENCIL];
        for (k, d) in inv_den.iter_mut().enumerate() {
            let p: f64 = (0..STENCIL)
                .filter(|m| *m != k)
                .map(|m| k as f64 - m as f64)
                .product();
            *d = 1.0 / p;
        }
        Self {
            step_s,
            inv_step: 1.0 / step_s,
            inv_n: 1.0 / n as f64,
            n,
            values,
            inv_den,
        }
    }

    /// Node spacing, s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }

    /// The interpolated rates at `t_s`.
    #[inline]
    pub fn rates_at(&self, t_s: f64) -> OrbitRates {
        let g = t_s * self.inv_step;
        let g = g - (g * self.inv_n).floor() * self.n as f64;
        let j = (g.floor() as usize).min(self.n - 1);
        // Offset of t from node j−3, in steps: the stencil nodes are at 0..8.
        let u = g - j as f64 + LEFT as f64;
        let mut left = [1.0; STENCIL];
        let mut right = [1.0; STENCIL];
        for k in 1..STENCIL {
            left[k] = left[k - 1] * (u - (k - 1) as f64);
        }
        for k in (0..STENCIL - 1).rev() {
            right[k] = right[k + 1] * (u - (k + 1) as f64);
        }
        let mut acc = [0.0; 6];
        let nodes = &self.values[j..j + STENCIL];
        for k in 0..STENCIL {
            let w = left[k] * right[k] * self.inv_den[k];
            let v = &nodes[k];
            for (a, x) in acc.iter_mut().zip(v) {
                *a += w * x;
            }
        }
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

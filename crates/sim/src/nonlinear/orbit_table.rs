//! The orbit at the integrator's stage times, by quintic Hermite interpolation between exact
//! Kepler nodes.
//!
//! An explicit Runge–Kutta step evaluates the right-hand side at up to 13 distinct times, and an
//! exact Kepler evaluation ([`orbit::Propagator::state_at`]: Kepler solve, true anomaly, frames)
//! costs more than the rest of the dual-spin right-hand side. The orbit varies on its own time
//! scale (n0⁻¹ ≈ 1150 s), so it is interpolated instead, on intervals [t_i, t_i + Δ] between
//! nodes t_i = i Δ ([`NODE_SPACING_S`] = Δ = 2 s), s = (t − t_i)/Δ, by the quintic Hermite
//! polynomials that match value, first and second derivative at both nodes (`quintic`):
//! * the position r(s), from r, v and the Kepler acceleration a = −μ r/R³ at the nodes;
//! * u(s) = 1/R, from u, u' = −ρ u³ and u'' = −(v·v − μ u) u³ + 3 ρ² u⁵ (ρ = r·v, a from
//!   Kepler as above).
//!
//! Their error is ≤ Δ⁶ max|f⁽⁶⁾| / 46080 (the Hermite remainder of 2 × 3 conditions): with
//! |f⁽⁶⁾| ≲ 10 |f| ν̇_max⁶ (ν̇_max = 1.33e-3 rad/s at the perigee of the paper's e = 0.2 orbit),
//! below 1e-19 of |f|, far below rounding; measured against the exact orbit (tests
//! `interpolation_matches_the_exact_orbit`, `inverse_radius_is_one_over_the_exact_radius`):
//! 1/R to 6.7e-16 (paper) and 2.2e-15 (Molniya), r̂ to 1.7e-15 and 6.9e-15. Everything else is
//! products, with no trigonometry, square root or division: r̂ = r u, w2 = μ u³, the frame axes
//! (LVLH: Z = −r̂, Y = the constant orbit normal; equatorial: Y = Z_ECI, Z = −(x, y, 0)/ρ, which
//! keeps its square root) and the frame rates ν̇ = |r × v| u², α̇ = (r × v)_z/ρ² with the
//! constant angular momentum. Nodes are computed on demand and kept in a small direct-mapped
//! cache, so any time order works.
//!
//! Cost per evaluation (issue 16): the quintics of the current interval are kept in the power
//! basis of s (formed once per interval, `Segment`) and evaluated by Estrin's scheme, r and u
//! side by side, and the interval is looked up only when t leaves it. The sample sits at the
//! start of every right-hand side's chain of dependent operations, so its latency counts: the
//! cubic Hermite of r used before, then R = √(r·r) and a division for 1/R, made the nonlinear
//! closed loop about 10 % slower, and its 1/R was 200 times less accurate (1.4e-13,
//! bench/README.md).

use model::nonlinear::{OrbitSample, ReferenceFrame};
use nalgebra::{Matrix3, Vector3};
use orbit::{Orbit, Propagator};
use std::ops::{Add, Mul, Sub};

/// Node spacing Δ, s (module docs for the error bound).
pub const NODE_SPACING_S: f64 = 2.0;
/// Cached nodes (a step of up to 4 Δ touches at most 5 nodes).
const SLOTS: usize = 8;

#[derive(Debug, Clone, Copy)]
struct Node {
    index: i64,
    r_km: Vector3<f64>,
    v_km_s: Vector3<f64>,
}

/// The quintic Hermite polynomial on s ∈ [0, 1] in the power basis a_0 … a_5 with value, first
/// and second derivative (per unit of s) `y0`, `d0`, `dd0` at s = 0 and `y1`, `d1`, `dd1` at
/// s = 1: a0 = y0, a1 = d0, a2 = dd0/2 and, with e0 = (y1 − y0) − (a1 + a2),
/// e1 = d1 − (a1 + 2 a2), e2 = dd1 − 2 a2,
/// a3 = 10 e0 − 4 e1 + e2/2, a4 = −15 e0 + 7 e1 − e2, a5 = 6 e0 − 3 e1 + e2/2
/// (the conditions at s = 1 are a3 + a4 + a5 = e0, 3a3 + 4a4 + 5a5 = e1, 6a3 + 12a4 + 20a5 = e2).
/// y1 − y0 is formed first, so the large value enters only as a0.
fn quintic<T>(y0: T, d0: T, dd0: T, y1: T, d1: T, dd1: T) -> [T; 6]
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>,
{
    let (a1, a2) = (d0, dd0 * 0.5);
    let e0 = (y1 - y0) - (a1 + a2);
    let e1 = d1 - (a1 + a2 * 2.0);
    let e2 = dd1 - a2 * 2.0;
    [
        y0,
        a1,
        a2,
        e0 * 10.0 - e1 * 4.0 + e2 * 0.5,
        e0 * -15.0 + e1 * 7.0 - e2,
        e0 * 6.0 - e1 * 3.0 + e2 * 0.5,
    ]
}

/// `a` at s by Estrin's scheme (the three pairs side by side), the large a0 added last.
#[inline(always)]
fn estrin<T>(a: &[T; 6], s: f64) -> T
where
    T: Copy + Add<Output = T> + Mul<f64, Output = T>,
{
    let s2 = s * s;
    a[0] + (a[1] * s + ((a[2] + a[3] * s) + (a[4] + a[5] * s) * s2) * s2)
}

/// The interpolants of one interval [t_i, t_i + Δ] (module docs).
#[derive(Debug, Clone, Copy)]
struct Segment {
    /// t_i = i Δ, s (NaN before the first use).
    t0_s: f64,
    /// r(s), km.
    r_km: [Vector3<f64>; 6],
    /// u(s) = 1/R, 1/km.
    inv_r_per_km: [f64; 6],
}

/// A node's u = 1/R and its first two derivatives per unit of s (module docs), and r's second.
fn node_derivatives(n: &Node, mu_km3_s2: f64) -> ([f64; 3], Vector3<f64>) {
    let u = 1.0 / n.r_km.norm();
    let rho = n.r_km.dot(&n.v_km_s);
    let u3 = u * u * u;
    let du = -rho * u3;
    let ddu = -(n.v_km_s.norm_squared() - mu_km3_s2 * u) * u3 + 3.0 * rho * rho * u3 * u * u;
    let (d, d2) = (NODE_SPACING_S, NODE_SPACING_S * NODE_SPACING_S);
    let accel = n.r_km * (-mu_km3_s2 * u3);
    ([u, du * d, ddu * d2], accel * d2)
}

/// An orbit evaluator at arbitrary times (module docs), with a one-sample cache.
#[derive(Debug, Clone)]
pub struct OrbitCache {
    propagator: Propagator,
    frame: ReferenceFrame,
    nodes: [Option<Node>; SLOTS],
    segment: Segment,
    mu_km3_s2: f64,
    normal_eci: Vector3<f64>,
    h_km2_s: Vector3<f64>,
    /// |h|, the constant numerator of ν̇ = |h|/R² (computed once, not per sample).
    h_norm_km2_s: f64,
    t_s: f64,
    sample: OrbitSample,
}

impl OrbitCache {
    /// An evaluator for `orbit` with angles measured from `frame`.
    pub fn new(orbit: Orbit, frame: ReferenceFrame) -> Self {
        let mut propagator = Propagator::new(orbit);
        let st = propagator.state_at(0.0);
        let h = st.position_eci_km.cross(&st.velocity_eci_km_s);
        let mut out = Self {
            propagator,
            frame,
            nodes: [None; SLOTS],
            segment: Segment {
                t0_s: f64::NAN,
                r_km: [Vector3::zeros(); 6],
                inv_r_per_km: [0.0; 6],
            },
            mu_km3_s2: orbit.mu_km3_s2(),
            normal_eci: orbit.normal_eci(),
            h_km2_s: h,
            h_norm_km2_s: h.norm(),
            t_s: f64::NAN,
            sample: OrbitSample::new(&st, frame),
        };
        out.at(0.0);
        out
    }

    fn node(&mut self, index: i64) -> Node {
        let slot = index.rem_euclid(SLOTS as i64) as usize;
        match self.nodes[slot] {
            Some(n) if n.index == index => n,
            _ => {
                let st = self.propagator.state_at(index as f64 * NODE_SPACING_S);
                let n = Node {
                    index,
                    r_km: st.position_eci_km,
                    v_km_s: st.velocity_eci_km_s,
                };
                self.nodes[slot] = Some(n);
                n
            }
        }
    }

    /// Makes `self.segment` the interval of node `index` (cold path: once per Δ of time).
    #[cold]
    #[inline(never)]
    fn load_segment(&mut self, index: i64) {
        let (a, b) = (self.node(index), self.node(index + 1));
        let ((ua, acc_a), (ub, acc_b)) = (
            node_derivatives(&a, self.mu_km3_s2),
            node_derivatives(&b, self.mu_km3_s2),
        );
        let (va, vb) = (a.v_km_s * NODE_SPACING_S, b.v_km_s * NODE_SPACING_S);
        self.segment = Segment {
            t0_s: index as f64 * NODE_SPACING_S,
            r_km: quintic(a.r_km, va, acc_a, b.r_km, vb, acc_b),
            inv_r_per_km: quintic(ua[0], ua[1], ua[2], ub[0], ub[1], ub[2]),
        };
    }

    /// s = (t − t_i)/Δ in the interval holding `t_s`, loading it if t has left the current one.
    #[inline(always)]
    fn local(&mut self, t_s: f64) -> f64 {
        // One multiplication (Δ = 2 is a power of two: exact).
        const INV_SPACING: f64 = 1.0 / NODE_SPACING_S;
        let s = (t_s - self.segment.t0_s) * INV_SPACING;
        // Stage times of a step fall in the current interval nearly always; the NaN of the
        // first call is outside the range too.
        if (0.0..1.0).contains(&s) {
            return s;
        }
        self.load_segment((t_s * INV_SPACING).floor() as i64);
        (t_s - self.segment.t0_s) * INV_SPACING
    }

    /// The interpolated position at `t_s`, km.
    #[inline]
    pub fn position_eci_km(&mut self, t_s: f64) -> Vector3<f64> {
        let s = self.local(t_s);
        estrin(&self.segment.r_km, s)
    }

    /// The interpolated 1/R at `t_s`, 1/km (module docs).
    #[inline]
    pub fn inverse_radius_per_km(&mut self, t_s: f64) -> f64 {
        let s = self.local(t_s);
        estrin(&self.segment.inv_r_per_km, s)
    }

    /// The sample at `t_s` (module docs).
    #[inline]
    pub fn at(&mut self, t_s: f64) -> &OrbitSample {
        if t_s != self.t_s {
            self.refresh(t_s);
        }
        &self.sample
    }

    /// Recomputes the sample for `t_s`: r and 1/R side by side from their polynomials (no
    /// square root or division), then products.
    #[inline]
    fn refresh(&mut self, t_s: f64) {
        let s = self.local(t_s);
        let r = estrin(&self.segment.r_km, s);
        let inv_r = estrin(&self.segment.inv_r_per_km, s);
        let inv_r2 = inv_r * inv_r;
        let r_hat = r * inv_r;
        let (eci_from_stability, rate) = match self.frame {
            ReferenceFrame::Lvlh => {
                let z = -r_hat;
                let y = self.normal_eci;
                (
                    Matrix3::from_columns(&[y.cross(&z), y, z]),
                    self.h_norm_km2_s * inv_r2,
                )
            }
            ReferenceFrame::Equatorial => {
                let rho2 = r.x * r.x + r.y * r.y;
                let inv_rho2 = 1.0 / rho2;
                let inv_rho = rho2.sqrt() * inv_rho2;
                let z = Vector3::new(-r.x * inv_rho, -r.y * inv_rho, 0.0);
                let y = Vector3::z();
                (
                    Matrix3::from_columns(&[y.cross(&z), y, z]),
                    self.h_km2_s.z * inv_rho2,
                )
            }
        };
        self.sample = OrbitSample {
            w2_rad2_s2: self.mu_km3_s2 * (inv_r * inv_r2),
            r_hat_eci: r_hat,
            eci_from_stability,
            frame_rate_rad_s: rate,
        };
        self.t_s = t_s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's most eccentric orbit (e = 0.2, i = 30°) and a Molniya orbit (e = 0.74,
    /// i = 63.4°, argument of perigee 270°, the report's third orbit).
    fn orbits() -> [Orbit; 2] {
        let molniya = Orbit::from_period(
            43_082.0,
            0.74,
            63.4f64.to_radians(),
            0.0,
            270f64.to_radians(),
            orbit::AnomalyAtEpoch::Mean(0.0),
        );
        [
            Orbit::paper(0.2, 30f64.to_radians()).expect("valid"),
            molniya.expect("valid"),
        ]
    }

    /// Times over one period from before epoch, off the nodes and on them (k % 7 = 0).
    fn times(orbit: &Orbit) -> impl Iterator<Item = f64> {
        let period = orbit.period_s();
        (0..4000).map(move |k| -30.0 + period * (k as f64 / 4000.0) + 0.173 * (k % 7) as f64)
    }

    /// r̂, w2 (relative), the frame rate (relative), the frame.
    const TOLERANCES: [f64; 4] = [1.5e-14; 4];

    #[test]
    fn interpolation_matches_the_exact_orbit() {
        // Every field of the sample against the exact Kepler orbit. Module docs: the
        // interpolation error is below 1e-19, so what is left is rounding, of both sides (the
        // node derivatives, the power-basis coefficients, the exact side's Kepler solve).
        // Measured, maximum over LVLH and equatorial (r̂, w2, rate, frame): paper orbit 1.7e-15,
        // 1.6e-15, 1.6e-15, 2.0e-15; Molniya 6.9e-15, 6.4e-15, 4.2e-15, 6.9e-15 (its apogee
        // radius and perigee speed are larger, so are the coefficients' roundings). The cubic
        // Hermite of r used before was 100 times less accurate (1/R: 1.4e-13, test below).
        // Tolerance: 1.5e-14 on each.
        for orbit in orbits() {
            for frame in [ReferenceFrame::Lvlh, ReferenceFrame::Equatorial] {
                let mut cache = OrbitCache::new(orbit, frame);
                let mut worst = [0.0f64; 4];
                for t in times(&orbit) {
                    let exact = OrbitSample::new(&orbit.state_at(t), frame);
                    let got = *cache.at(t);
                    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
                    let errors = [
                        (got.r_hat_eci - exact.r_hat_eci).amax(),
                        rel(got.w2_rad2_s2, exact.w2_rad2_s2),
                        rel(got.frame_rate_rad_s, exact.frame_rate_rad_s),
                        (got.eci_from_stability - exact.eci_from_stability).amax(),
                    ];
                    for (w, e) in worst.iter_mut().zip(errors) {
                        *w = w.max(e);
                    }
                }
                for (w, tol) in worst.iter().zip(TOLERANCES) {
                    assert!(w < &tol, "T = {} s, {frame:?}: {worst:?}", orbit.period_s());
                }
            }
        }
    }

    #[test]
    fn inverse_radius_is_one_over_the_exact_radius() {
        // The quintic of 1/R, and 1/|r| of the interpolated position, against 1/|r| of the
        // exact orbit. Measured: 6.7e-16 and 4.4e-16 (paper), 2.2e-15 and 2.2e-15 (Molniya,
        // its larger node derivatives' roundings). The cubic Hermite of r used before, with
        // 1/R from its norm, was 1.4e-13 and 1.9e-13. Tolerance: 5e-15.
        for orbit in orbits() {
            let mut cache = OrbitCache::new(orbit, ReferenceFrame::Lvlh);
            for t in times(&orbit) {
                let exact = 1.0 / orbit.state_at(t).position_eci_km.norm();
                let u = cache.inverse_radius_per_km(t);
                assert!((u / exact - 1.0).abs() < 5e-15, "t = {t}: {u} vs {exact}");
                let from_r = 1.0 / cache.position_eci_km(t).norm();
                assert!((from_r / exact - 1.0).abs() < 5e-15, "t = {t}");
            }
        }
    }

    #[test]
    fn quintic_meets_its_six_conditions() {
        // A polynomial of degree 5 is its own quintic Hermite interpolant: p(s) = 1 + 2s − s² +
        // 0.5 s³ + 3 s⁴ − 2 s⁵ from its values and derivatives at 0 and 1.
        let c = [1.0, 2.0, -1.0, 0.5, 3.0, -2.0];
        let p = |s: f64| c.iter().rev().fold(0.0, |acc, a| acc * s + a);
        let dp = |s: f64| {
            (1..6)
                .map(|k| k as f64 * c[k] * s.powi(k as i32 - 1))
                .sum::<f64>()
        };
        let ddp = |s: f64| {
            (2..6)
                .map(|k| (k * (k - 1)) as f64 * c[k] * s.powi(k as i32 - 2))
                .sum::<f64>()
        };
        let got = quintic(p(0.0), dp(0.0), ddp(0.0), p(1.0), dp(1.0), ddp(1.0));
        for (g, w) in got.iter().zip(c) {
            assert!((g - w).abs() < 1e-14, "{got:?}");
        }
        assert!((estrin(&got, 0.3) - p(0.3)).abs() < 1e-15);
    }
}

//! The orbit at the integrator's stage times, by cubic Hermite interpolation between exact
//! Kepler nodes.
//!
//! An explicit Runge–Kutta step evaluates the right-hand side at up to 13 distinct times, and an
//! exact Kepler evaluation ([`orbit::Propagator::state_at`]: Kepler solve, true anomaly, frames)
//! costs more than the rest of the dual-spin right-hand side. The position varies on the orbit's
//! time scale (n0⁻¹ ≈ 1150 s), so it is interpolated instead:
//! ```text
//! r(t) = h00(s) r_i + h10(s) Δ v_i + h01(s) r_{i+1} + h11(s) Δ v_{i+1},   s = (t − t_i)/Δ
//! ```
//! (cubic Hermite, exact position and velocity at nodes t_i = i Δ, [`NODE_SPACING_S`] = Δ).
//! Its error is ≤ Δ⁴ max|r⁗| / 384 ≈ 1e-10 km at Δ = 2 s for the paper's e = 0.2 orbit
//! (|r⁗| ≲ 3 R ν̇_max⁴ = 8e-8 km/s⁴ at perigee): 1e-14 of the radius, far below every other
//! error. Everything else follows from r without trigonometry: R = |r|, w2 = μ/R³, the frame
//! axes (LVLH: Z = −r̂, Y = the constant orbit normal; equatorial: Y = Z_ECI, Z = −(x, y, 0)/ρ),
//! and the frame rates ν̇ = |r × v|/R², α̇ = (r × v)_z/ρ² with the constant angular momentum.
//! Nodes are computed on demand and kept in a small direct-mapped cache, so any time order works.
//!
//! Cost per evaluation (issue 16): the cubic of the current interval is kept in the power basis
//! of s (rewritten once per interval, `Segment`), so a sample is s by one multiplication, three
//! Horner steps per axis, then R = √(r·r) and 1/R² side by side (the square root and the
//! division need not wait for each other), 1/R = R · 1/R², and r̂, μ/R³ and ν̇ as products; the
//! interval is looked up only when t leaves it. The sample sits at the start of every
//! right-hand side's chain of dependent operations, so its latency counts: forming 1/R as
//! 1/√(r·r), the division after the square root, made the nonlinear closed loop 3 % slower
//! (bench/README.md). The same cubic as the Hermite form to rounding (3.8e-16 of |r|, test
//! `power_basis_matches_the_hermite_form`).

use model::nonlinear::{OrbitSample, ReferenceFrame};
use nalgebra::{Matrix3, Vector3};
use orbit::{Orbit, Propagator};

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

/// The cubic of one interval [t_i, t_i + Δ] in the power basis of s = (t − t_i)/Δ,
/// r(s) = p0 + s (m0 + s (c2 + s c3)): the Hermite cubic of the module docs rewritten once per
/// interval, with m0 = Δ v_i, d = r_{i+1} − r_i, c2 = 3 d − 2 m0 − m1, c3 = m0 + m1 − 2 d
/// (m1 = Δ v_{i+1}). The differences are formed before the large r_i is added back, so the
/// evaluation rounds like the Hermite form: to a few ulps of |r| (test
/// `power_basis_matches_the_hermite_form`).
#[derive(Debug, Clone, Copy)]
struct Segment {
    /// t_i = i Δ, s (NaN before the first use).
    t0_s: f64,
    p0: Vector3<f64>,
    m0: Vector3<f64>,
    c2: Vector3<f64>,
    c3: Vector3<f64>,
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
                p0: Vector3::zeros(),
                m0: Vector3::zeros(),
                c2: Vector3::zeros(),
                c3: Vector3::zeros(),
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
        let m0 = a.v_km_s * NODE_SPACING_S;
        let m1 = b.v_km_s * NODE_SPACING_S;
        let d = b.r_km - a.r_km;
        self.segment = Segment {
            t0_s: index as f64 * NODE_SPACING_S,
            p0: a.r_km,
            m0,
            c2: d * 3.0 - m0 * 2.0 - m1,
            c3: m0 + m1 - d * 2.0,
        };
    }

    /// The interpolated position at `t_s`, km.
    #[inline]
    pub fn position_eci_km(&mut self, t_s: f64) -> Vector3<f64> {
        // s = (t − t_i)/Δ by one multiplication (Δ = 2 is a power of two: exact).
        const INV_SPACING: f64 = 1.0 / NODE_SPACING_S;
        let mut s = (t_s - self.segment.t0_s) * INV_SPACING;
        // Stage times of a step fall in the current interval nearly always; `!(..)` also
        // catches the NaN of the first call.
        if !(0.0..1.0).contains(&s) {
            self.load_segment((t_s * INV_SPACING).floor() as i64);
            s = (t_s - self.segment.t0_s) * INV_SPACING;
        }
        let g = &self.segment;
        g.p0 + (g.m0 + (g.c2 + g.c3 * s) * s) * s
    }

    /// The sample at `t_s` (module docs).
    #[inline]
    pub fn at(&mut self, t_s: f64) -> &OrbitSample {
        if t_s != self.t_s {
            self.refresh(t_s);
        }
        &self.sample
    }

    /// Recomputes the sample for `t_s`: one square root and one division, in parallel (R and
    /// 1/R², then 1/R = R · 1/R² and products).
    #[inline]
    fn refresh(&mut self, t_s: f64) {
        let r = self.position_eci_km(t_s);
        let r2 = r.norm_squared();
        let inv_r2 = 1.0 / r2;
        let inv_r = r2.sqrt() * inv_r2;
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

    #[test]
    fn interpolation_matches_the_exact_orbit() {
        // The paper's most eccentric case, e = 0.2, i = 30°, around perigee and apogee.
        let orbit = Orbit::paper(0.2, 30f64.to_radians()).expect("valid");
        for frame in [ReferenceFrame::Lvlh, ReferenceFrame::Equatorial] {
            let mut cache = OrbitCache::new(orbit, frame);
            for k in 0..400 {
                let t = -50.0 + 0.37 * k as f64 + if k % 2 == 0 { 0.0 } else { 3612.8 };
                let exact = OrbitSample::new(&orbit.state_at(t), frame);
                let got = *cache.at(t);
                // Module docs: ~1e-14 of the radius; 1e-12 leaves room for rounding.
                assert!((got.r_hat_eci - exact.r_hat_eci).norm() < 1e-12, "t = {t}");
                assert!((got.w2_rad2_s2 / exact.w2_rad2_s2 - 1.0).abs() < 1e-12);
                assert!((got.frame_rate_rad_s / exact.frame_rate_rad_s - 1.0).abs() < 1e-12);
                assert!((got.eci_from_stability - exact.eci_from_stability).norm() < 1e-12);
            }
        }
    }

    /// The evaluator as first written (issue 5) from the same nodes: the Hermite basis at every
    /// call and the sample by divisions. The reference of `power_basis_matches_the_hermite_form`.
    fn hermite_sample(cache: &mut OrbitCache, t: f64) -> (Vector3<f64>, OrbitSample) {
        let x = t / NODE_SPACING_S;
        let i = x.floor();
        let s = x - i;
        let (a, b) = (cache.node(i as i64), cache.node(i as i64 + 1));
        let (s2, s3) = (s * s, s * s * s);
        let r = a.r_km * (2.0 * s3 - 3.0 * s2 + 1.0)
            + a.v_km_s * ((s3 - 2.0 * s2 + s) * NODE_SPACING_S)
            + b.r_km * (-2.0 * s3 + 3.0 * s2)
            + b.v_km_s * ((s3 - s2) * NODE_SPACING_S);
        let radius = r.norm();
        let r_hat = r / radius;
        let (eci_from_stability, rate) = match cache.frame {
            ReferenceFrame::Lvlh => {
                let (z, y) = (-r_hat, cache.normal_eci);
                let rate = cache.h_norm_km2_s / (radius * radius);
                (Matrix3::from_columns(&[y.cross(&z), y, z]), rate)
            }
            ReferenceFrame::Equatorial => {
                let rho2 = r.x * r.x + r.y * r.y;
                let rho = rho2.sqrt();
                let (z, y) = (Vector3::new(-r.x / rho, -r.y / rho, 0.0), Vector3::z());
                let rate = cache.h_km2_s.z / rho2;
                (Matrix3::from_columns(&[y.cross(&z), y, z]), rate)
            }
        };
        let sample = OrbitSample {
            w2_rad2_s2: cache.mu_km3_s2 / (radius * radius * radius),
            r_hat_eci: r_hat,
            eci_from_stability,
            frame_rate_rad_s: rate,
        };
        (r, sample)
    }

    #[test]
    fn power_basis_matches_the_hermite_form() {
        // The same cubic through the same nodes in two bases, and the sample by one reciprocal
        // instead of divisions: equal to rounding. Measured: the position and the unit vectors
        // and frame entries 3.8e-16 (relative / absolute, ≈ 1.7 ulps), w2 1.4e-15 and the frame
        // rate 8.9e-16 (relative: three times the radius' difference plus four roundings).
        // Tolerances: 1e-15 on the first three, 3e-15 on w2 and the rate.
        let orbit = Orbit::paper(0.2, 30f64.to_radians()).expect("valid");
        for frame in [ReferenceFrame::Lvlh, ReferenceFrame::Equatorial] {
            let mut cache = OrbitCache::new(orbit, frame);
            // Out of order and across intervals: perigee, apogee, back, negative times,
            // and the nodes themselves (s = 0).
            for k in 0..600 {
                let t = match k % 4 {
                    0 => 0.173 * k as f64,
                    1 => 3612.8 + 0.291 * k as f64,
                    2 => -20.0 + 0.057 * k as f64,
                    _ => NODE_SPACING_S * (k / 4) as f64,
                };
                let (r_old, old) = hermite_sample(&mut cache, t);
                let r_new = cache.position_eci_km(t);
                let new = *cache.at(t);
                let rel = |a: f64, b: f64| (a / b - 1.0).abs();
                assert!((r_new - r_old).norm() <= 1e-15 * r_old.norm(), "t = {t}");
                assert!((new.r_hat_eci - old.r_hat_eci).amax() <= 1e-15, "t = {t}");
                let frame_diff = (new.eci_from_stability - old.eci_from_stability).amax();
                assert!(frame_diff <= 1e-15, "t = {t}");
                assert!(rel(new.w2_rad2_s2, old.w2_rad2_s2) <= 3e-15, "t = {t}");
                assert!(
                    rel(new.frame_rate_rad_s, old.frame_rate_rad_s) <= 3e-15,
                    "t = {t}"
                );
            }
        }
    }
}

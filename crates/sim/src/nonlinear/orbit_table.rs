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

/// An orbit evaluator at arbitrary times (module docs), with a one-sample cache.
#[derive(Debug, Clone)]
pub struct OrbitCache {
    propagator: Propagator,
    frame: ReferenceFrame,
    nodes: [Option<Node>; SLOTS],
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

    /// The interpolated position at `t_s`, km.
    pub fn position_eci_km(&mut self, t_s: f64) -> Vector3<f64> {
        let x = t_s / NODE_SPACING_S;
        let i = x.floor();
        let s = x - i;
        let (a, b) = (self.node(i as i64), self.node(i as i64 + 1));
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        a.r_km * h00
            + a.v_km_s * (h10 * NODE_SPACING_S)
            + b.r_km * h01
            + b.v_km_s * (h11 * NODE_SPACING_S)
    }

    /// The sample at `t_s` (module docs).
    #[inline]
    pub fn at(&mut self, t_s: f64) -> &OrbitSample {
        if t_s != self.t_s {
            let r = self.position_eci_km(t_s);
            let radius = r.norm();
            let r_hat = r / radius;
            let (eci_from_stability, rate) = match self.frame {
                ReferenceFrame::Lvlh => {
                    let z = -r_hat;
                    let y = self.normal_eci;
                    (
                        Matrix3::from_columns(&[y.cross(&z), y, z]),
                        self.h_norm_km2_s / (radius * radius),
                    )
                }
                ReferenceFrame::Equatorial => {
                    let rho2 = r.x * r.x + r.y * r.y;
                    let rho = rho2.sqrt();
                    let z = Vector3::new(-r.x / rho, -r.y / rho, 0.0);
                    let y = Vector3::z();
                    (
                        Matrix3::from_columns(&[y.cross(&z), y, z]),
                        self.h_km2_s.z / rho2,
                    )
                }
            };
            self.sample = OrbitSample {
                w2_rad2_s2: self.mu_km3_s2 / (radius * radius * radius),
                r_hat_eci: r_hat,
                eci_from_stability,
                frame_rate_rad_s: rate,
            };
            self.t_s = t_s;
        }
        &self.sample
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
}

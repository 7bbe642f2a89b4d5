//! The orbit's state at a time: anomalies, radius, rates, the time-varying attitude-model
//! terms, inertial position and velocity, and the two stability frames.
//!
//! Units: km, s, rad. Time `t_s` is measured from the orbit's epoch.
//!
//! # Formulas (E from Kepler's equation; `1 - e cos E` evaluated without cancellation)
//! * `R = a(1 - e cos E) = p/(1 + e cos ν)` (Vallado §2.2; Curtis §2.9, §3.4; docs/physics.md §5).
//! * `cos ν = (cos E - e)/(1 - e cos E)`, `sin ν = sqrt(1-e²) sin E/(1 - e cos E)`
//!   (Vallado §2.2).
//! * `V_θ = h/R = sqrt(μ/p)(1 + e cos ν)`, `V_r = sqrt(μ/p) e sin ν` (Curtis §2.6–2.7).
//! * `ν̇ = h/R² = n0 (1 + e cos ν)²/(1-e²)^{3/2} = n0 sqrt(1-e²)/(1 - e cos E)²`
//!   (docs/physics.md §5).
//! * `w2 = μ/R³ = n0²(1 + e cos ν)³/(1-e²)³ = n0²/(1 - e cos E)³` (docs/physics.md §5).
//! * `δn = n0 - ν̇`, with n0 the mean motion, so δn has zero mean over an orbit
//!   (docs/physics.md §4.7; the paper's δn = n - n0 with its sign convention).
//! * argument of latitude `u = ω + ν`; `R_ZI = R sin i sin u` (the ECI Z component of the
//!   position); `sin β = R_ZI/R` (β = geocentric latitude).
//! * perifocal position `a(cos E - e, sqrt(1-e²) sin E, 0)` and velocity
//!   `(sqrt(μa)/R)(-sin E, sqrt(1-e²) cos E, 0)` (Vallado Algorithm 10 COE2RV and Curtis
//!   Algorithm 4.5, rewritten in E with the relations above), rotated to ECI by
//!   [`crate::Orbit::eci_from_perifocal`].
//! * frame rate of the equatorially referenced stability frame (its Y axis along the
//!   pole; the rate of the satellite's right ascension α):
//!   `α̇ = h_z/(x² + y²) = sqrt(μp) cos i/(R² cos²β)` (docs/physics.md §5). It is singular over
//!   the poles, which only an orbit with i = 90° reaches.
//! * derivatives from the conserved `h = R²ν̇` and `h_z = ρ²α̇` (ρ² = x² + y²):
//!   `ν̈ = -2ν̇ V_r/R`, `α̈ = -2α̇ (x ẋ + y ẏ)/ρ²`.
//!
//! Accuracy (tests): energy and |r × v| conserved to 1e-12 relative; positions agree with a
//! scipy DOP853 integration (rtol 1e-13) to 2e-8 km over five orbits at e = 0.2, i = 30°.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::Orbit;
use crate::kepler::{self, KeplerSolution, WarmStart};

/// The full state of the orbit at one time. All angles rad, lengths km, times s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitState {
    /// Time since epoch, s.
    pub t_s: f64,
    /// Mean anomaly M = M0 + n0 t, rad (not reduced).
    pub mean_anomaly_rad: f64,
    /// Eccentric anomaly E, rad, same revolution count as M.
    pub eccentric_anomaly_rad: f64,
    /// True anomaly ν, rad, same revolution count as M (so ν - M is periodic and small).
    pub true_anomaly_rad: f64,
    /// Argument of latitude u = ω + ν, rad.
    pub arg_latitude_rad: f64,
    /// Orbit radius R, km.
    pub radius_km: f64,
    /// Radial velocity V_r = dR/dt, km/s.
    pub radial_velocity_km_s: f64,
    /// Transverse velocity V_θ = h/R, km/s.
    pub transverse_velocity_km_s: f64,
    /// True-anomaly rate ν̇, rad/s.
    pub nu_dot_rad_s: f64,
    /// True-anomaly acceleration ν̈ = -2 ν̇ V_r/R, rad/s² (from h = R²ν̇ constant).
    pub nu_ddot_rad_s2: f64,
    /// Gravity-gradient rate squared w2 = μ/R³, rad²/s².
    pub w2_rad2_s2: f64,
    /// Orbital drift rate δn = n0 - ν̇, rad/s (zero mean over an orbit).
    pub delta_n_rad_s: f64,
    /// R_ZI: ECI Z component of the position, km.
    pub z_eci_km: f64,
    /// sin β = R_ZI/R (β: geocentric latitude).
    pub sin_beta: f64,
    /// Right ascension α = atan2(y, x) of the satellite, rad, in (-π, π]: the angle of the
    /// equatorial stability frame about the pole.
    pub right_ascension_rad: f64,
    /// Frame rate α̇ of the equatorially referenced stability frame, rad/s.
    pub alpha_dot_rad_s: f64,
    /// Its derivative α̈ = -2 α̇ (x ẋ + y ẏ)/(x² + y²), rad/s² (from h_z = ρ²α̇ constant).
    pub alpha_ddot_rad_s2: f64,
    /// Position in ECI, km.
    pub position_eci_km: Vector3<f64>,
    /// Velocity in ECI, km/s.
    pub velocity_eci_km_s: Vector3<f64>,
    /// Unit orbit normal in ECI (constant for a Keplerian orbit).
    pub normal_eci: Vector3<f64>,
}

/// The cheap subset of [`OrbitState`] that time-varying attitude models need in hot loops.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrbitRates {
    /// Orbit radius R, km.
    pub radius_km: f64,
    /// True-anomaly rate ν̇, rad/s.
    pub nu_dot_rad_s: f64,
    /// w2 = μ/R³, rad²/s².
    pub w2_rad2_s2: f64,
    /// δn = n0 - ν̇, rad/s.
    pub delta_n_rad_s: f64,
    /// sin β = R_ZI/R.
    pub sin_beta: f64,
    /// Equatorial stability-frame rate α̇, rad/s.
    pub alpha_dot_rad_s: f64,
}

impl OrbitState {
    /// Columns X_S, Y_S, Z_S (in ECI) of the orbit-referenced (LVLH) stability frame of
    /// docs/physics.md §1: Z_S = nadir = -R/|R|, Y_S = +orbit normal, X_S = Y_S × Z_S (against
    /// the velocity in a circular orbit). This is C_IS, mapping S coordinates to ECI. The
    /// frame rotates relative to ECI at ν̇ about +Y_S.
    pub fn eci_from_lvlh(&self) -> Matrix3<f64> {
        let z = -self.position_eci_km / self.radius_km;
        let y = self.normal_eci;
        let x = y.cross(&z);
        Matrix3::from_columns(&[x, y, z])
    }

    /// Columns X_S, Y_S, Z_S (in ECI) of the equatorially referenced stability frame
    /// (spin axis parallel to the pole, docs/physics.md §5): Y_S = +Z_ECI (the pole),
    /// Z_S = -(x, y, 0)/sqrt(x² + y²) (nadir projected on the equator), X_S = Y_S × Z_S.
    /// It rotates at α̇ about +Y_S. In these axes the nadir unit vector is
    /// (0, -sin β, cos β). Undefined (NaN) exactly over a pole.
    pub fn eci_from_equatorial_stability(&self) -> Matrix3<f64> {
        let r = self.position_eci_km;
        let rho = r.x.hypot(r.y);
        let z = Vector3::new(-r.x / rho, -r.y / rho, 0.0);
        let y = Vector3::z();
        let x = y.cross(&z);
        Matrix3::from_columns(&[x, y, z])
    }

    /// The cheap subset of this state.
    pub fn rates(&self) -> OrbitRates {
        OrbitRates {
            radius_km: self.radius_km,
            nu_dot_rad_s: self.nu_dot_rad_s,
            w2_rad2_s2: self.w2_rad2_s2,
            delta_n_rad_s: self.delta_n_rad_s,
            sin_beta: self.sin_beta,
            alpha_dot_rad_s: self.alpha_dot_rad_s,
        }
    }
}

/// Quantities shared by the full and the cheap evaluators.
struct Core {
    /// 1 - e cos E.
    ome: f64,
    radius_km: f64,
    cos_nu: f64,
    sin_nu: f64,
    rates: OrbitRates,
}

impl Orbit {
    fn core(&self, sol: &KeplerSolution) -> Core {
        let e = self.e;
        let ome = kepler::one_minus_e_cos(e, sol.sin_e, sol.cos_e);
        let radius_km = self.a_km * ome;
        let cos_nu = (sol.cos_e - e) / ome;
        let sin_nu = self.sqrt_1me2 * sol.sin_e / ome;
        let n = self.n_rad_s;
        let nu_dot = n * self.sqrt_1me2 / (ome * ome);
        let w2 = n * n / (ome * ome * ome);
        // sin β = sin i sin(ω + ν) = P_z cos ν + Q_z sin ν.
        let sin_beta = self.p_hat.z * cos_nu + self.q_hat.z * sin_nu;
        let cos2_beta = (1.0 - sin_beta) * (1.0 + sin_beta);
        let h_z = self.h_km2_s * self.w_hat.z;
        let alpha_dot = h_z / (radius_km * radius_km * cos2_beta);
        Core {
            ome,
            radius_km,
            cos_nu,
            sin_nu,
            rates: OrbitRates {
                radius_km,
                nu_dot_rad_s: nu_dot,
                w2_rad2_s2: w2,
                delta_n_rad_s: n - nu_dot,
                sin_beta,
                alpha_dot_rad_s: alpha_dot,
            },
        }
    }

    fn full_state(&self, t_s: f64, mean_anomaly_rad: f64, sol: &KeplerSolution) -> OrbitState {
        let c = self.core(sol);
        let ecc = sol.eccentric_anomaly_rad;
        let nu = kepler::true_from_eccentric_unchecked(ecc, self.e);
        let rx = self.a_km * (sol.cos_e - self.e);
        let ry = self.a_km * self.sqrt_1me2 * sol.sin_e;
        let vs = self.sqrt_mu_a / c.radius_km;
        let vx = -vs * sol.sin_e;
        let vy = vs * self.sqrt_1me2 * sol.cos_e;
        let position = self.p_hat * rx + self.q_hat * ry;
        let velocity = self.p_hat * vx + self.q_hat * vy;
        let v_theta = self.h_km2_s / c.radius_km;
        // V_r = sqrt(μ/p) e sin ν = sqrt(μ a) e sin E / R.
        let v_r = vs * self.e * sol.sin_e;
        let rho2 = position.x * position.x + position.y * position.y;
        let rho_rho_dot = position.x * velocity.x + position.y * velocity.y;
        let alpha_dot = c.rates.alpha_dot_rad_s;
        debug_assert!(c.ome > 0.0 && c.cos_nu.is_finite() && c.sin_nu.is_finite() || ecc.is_nan());
        OrbitState {
            t_s,
            mean_anomaly_rad,
            eccentric_anomaly_rad: ecc,
            true_anomaly_rad: nu,
            arg_latitude_rad: self.argp_rad + nu,
            radius_km: c.radius_km,
            radial_velocity_km_s: v_r,
            transverse_velocity_km_s: v_theta,
            nu_dot_rad_s: c.rates.nu_dot_rad_s,
            nu_ddot_rad_s2: -2.0 * c.rates.nu_dot_rad_s * v_r / c.radius_km,
            w2_rad2_s2: c.rates.w2_rad2_s2,
            delta_n_rad_s: c.rates.delta_n_rad_s,
            z_eci_km: position.z,
            sin_beta: c.rates.sin_beta,
            right_ascension_rad: position.y.atan2(position.x),
            alpha_dot_rad_s: alpha_dot,
            alpha_ddot_rad_s2: -2.0 * alpha_dot * rho_rho_dot / rho2,
            position_eci_km: position,
            velocity_eci_km_s: velocity,
            normal_eci: self.w_hat,
        }
    }

    /// The full state at `t_s` seconds after the epoch (cold Kepler solve).
    /// A non-finite `t_s` gives NaN fields.
    pub fn state_at(&self, t_s: f64) -> OrbitState {
        let m = self.mean_anomaly_at(t_s);
        let (sol, _) = kepler::solve_unchecked(m, self.e, None);
        self.full_state(t_s, m, &sol)
    }

    /// The cheap rates at `t_s` seconds after the epoch (cold Kepler solve; no atan2, no
    /// vectors). A non-finite `t_s` gives NaN fields.
    pub fn rates_at(&self, t_s: f64) -> OrbitRates {
        let (sol, _) = kepler::solve_unchecked(self.mean_anomaly_at(t_s), self.e, None);
        self.core(&sol).rates
    }
}

/// Mean-anomaly jump (rad) up to which a warm start is tried; beyond it (or across the
/// apogee wrap at M = ±π) the cold Markley starter is used. Within 0.1 rad the third-order
/// guess is close enough for the safeguarded Halley loop to finish in a few iterations
/// (tested up to e = 0.999); larger jumps are rare in time-stepping loops.
const WARM_START_MAX_DM_RAD: f64 = 0.1;

/// A warm-started evaluator for loops over nearby times (millions of calls): each Kepler
/// solve starts from a third-order expansion about the previous solution. Results agree with
/// [`Orbit::state_at`] to the solver's accuracy (1e-14 rad in E) whatever the call order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propagator {
    orbit: Orbit,
    /// Previous solution, reduced and signed.
    previous: Option<WarmStart>,
    last_iterations: u32,
}

impl Propagator {
    /// A propagator for `orbit`, with no previous solution.
    pub fn new(orbit: Orbit) -> Self {
        Self {
            orbit,
            previous: None,
            last_iterations: 0,
        }
    }

    /// The orbit being propagated.
    pub fn orbit(&self) -> &Orbit {
        &self.orbit
    }

    fn solve(&mut self, t_s: f64) -> (f64, KeplerSolution) {
        let m = self.orbit.mean_anomaly_at(t_s);
        let (m_red, _) = kepler::reduce_angle(m);
        let guess = self
            .previous
            .filter(|w| (m_red - w.m_rad).abs() <= WARM_START_MAX_DM_RAD);
        let (sol, reduced) = kepler::solve_unchecked(m, self.orbit.e, guess);
        self.last_iterations = sol.iterations;
        self.previous = reduced.ecc_rad.is_finite().then_some(reduced);
        (m, sol)
    }

    /// Kepler iterations taken by the last solve (0 when the warm or cold starter was
    /// already at the residual floor); for diagnostics and tests.
    pub fn last_iterations(&self) -> u32 {
        self.last_iterations
    }

    /// The full state at `t_s` (warm-started Kepler solve).
    pub fn state_at(&mut self, t_s: f64) -> OrbitState {
        let (m, sol) = self.solve(t_s);
        self.orbit.full_state(t_s, m, &sol)
    }

    /// The cheap rates (R, ν̇, w2, δn, sin β, α̇) at `t_s` (warm-started Kepler solve).
    pub fn rates_at(&mut self, t_s: f64) -> OrbitRates {
        let (_, sol) = self.solve(t_s);
        self.orbit.core(&sol).rates
    }
}

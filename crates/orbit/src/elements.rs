//! Classical (Keplerian) orbital elements and the validated [`Orbit`] built from them.
//!
//! Units: km, s, rad throughout; μ in km³/s².
//!
//! # Relations used (Vallado 4th ed. ch. 1–2; Curtis ch. 2–3; docs/physics.md §5)
//! * mean motion `n = sqrt(μ/a³)`, period `T = 2π/n` (Kepler's third law; Vallado §1.3,
//!   Curtis §2.9); from a period, `a = (μ/n²)^(1/3)`.
//! * semi-latus rectum `p = a(1-e²)`, computed as `a(1-e)(1+e)`.
//! * specific angular momentum `h = sqrt(μ p)`, specific energy `ε = -μ/(2a)`
//!   (vis-viva; Vallado §1.3, Curtis §2.9).
//! * perigee and apogee radii `a(1-e)`, `a(1+e)`.
//!
//! The epoch is `t = 0`; the mean anomaly is `M(t) = M0 + n t`.

use std::f64::consts::{PI, TAU};

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::OrbitError;
use crate::kepler::{self, check_eccentricity};

/// Earth's gravitational parameter, km³/s² (EGM-96 / WGS-84 value used by Vallado,
/// Table D-5: 398600.4418).
pub const EARTH_MU_KM3_S2: f64 = 398_600.441_8;

/// Earth's equatorial radius, km (WGS-84), used only to express altitudes.
pub const EARTH_EQUATORIAL_RADIUS_KM: f64 = 6378.137;

/// The paper's orbital period, s (Muliadi–Jenie–Budiyono: n0 = 2π/7225.67 s;
/// ten orbits = 72256.7 s).
pub const PAPER_PERIOD_S: f64 = 7225.67;

/// Which anomaly fixes the satellite's position at the epoch `t = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum AnomalyAtEpoch {
    /// Mean anomaly M0 at the epoch, rad.
    Mean(f64),
    /// True anomaly ν0 at the epoch, rad.
    True(f64),
}

/// The size of the orbit, given either way.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum OrbitSize {
    /// Semi-major axis a, km.
    SemiMajorAxisKm(f64),
    /// Orbital (anomalistic) period T, s.
    PeriodS(f64),
}

/// Classical orbital elements, unvalidated; [`Orbit::new`] validates them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Elements {
    /// Semi-major axis or period.
    pub size: OrbitSize,
    /// Eccentricity e, `0 <= e < 1`.
    pub e: f64,
    /// Inclination i, rad, in `[0, π]`.
    pub i_rad: f64,
    /// Right ascension of the ascending node Ω, rad.
    pub raan_rad: f64,
    /// Argument of perigee ω, rad.
    pub argp_rad: f64,
    /// Mean or true anomaly at the epoch `t = 0`.
    pub anomaly_at_epoch: AnomalyAtEpoch,
    /// Gravitational parameter μ, km³/s².
    pub mu_km3_s2: f64,
}

/// A validated elliptic Keplerian orbit with its derived constants.
///
/// Construct with [`Orbit::new`], [`Orbit::from_semi_major_axis`], [`Orbit::from_period`] or
/// [`Orbit::paper`]. Evaluate with [`Orbit::state_at`] / [`Orbit::rates_at`], or, in loops
/// over increasing time, with a warm-started [`crate::Propagator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    pub(crate) a_km: f64,
    pub(crate) e: f64,
    pub(crate) i_rad: f64,
    pub(crate) raan_rad: f64,
    pub(crate) argp_rad: f64,
    pub(crate) m0_rad: f64,
    pub(crate) mu_km3_s2: f64,
    pub(crate) n_rad_s: f64,
    pub(crate) p_km: f64,
    /// sqrt(1 - e²).
    pub(crate) sqrt_1me2: f64,
    /// sqrt(μ a), km²/s.
    pub(crate) sqrt_mu_a: f64,
    /// h = sqrt(μ p), km²/s.
    pub(crate) h_km2_s: f64,
    /// Perifocal axes P (to perigee), Q, W (orbit normal) in ECI.
    pub(crate) p_hat: Vector3<f64>,
    pub(crate) q_hat: Vector3<f64>,
    pub(crate) w_hat: Vector3<f64>,
}

fn finite(name: &'static str, value: f64) -> Result<f64, OrbitError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(OrbitError::NonFinite { name, value })
    }
}

impl Orbit {
    /// Builds an orbit from elements, validating every field.
    ///
    /// # Errors
    /// [`OrbitError::EccentricityOutOfRange`] unless `0 <= e < 1`;
    /// [`OrbitError::NonPositivePeriod`], [`OrbitError::NonPositiveSemiMajorAxis`],
    /// [`OrbitError::NonPositiveMu`]; [`OrbitError::InclinationOutOfRange`] unless
    /// `0 <= i <= π`; [`OrbitError::NonFinite`] naming any NaN/infinite field.
    pub fn new(elements: &Elements) -> Result<Self, OrbitError> {
        let mu = finite("mu_km3_s2", elements.mu_km3_s2)?;
        if mu <= 0.0 {
            return Err(OrbitError::NonPositiveMu { mu_km3_s2: mu });
        }
        let (a_km, n_rad_s) = match elements.size {
            OrbitSize::SemiMajorAxisKm(a_km) => {
                let a_km = finite("a_km", a_km)?;
                if a_km <= 0.0 {
                    return Err(OrbitError::NonPositiveSemiMajorAxis { a_km });
                }
                (a_km, (mu / (a_km * a_km * a_km)).sqrt())
            }
            OrbitSize::PeriodS(period_s) => {
                let period_s = finite("period_s", period_s)?;
                if period_s <= 0.0 {
                    return Err(OrbitError::NonPositivePeriod { period_s });
                }
                let n = TAU / period_s;
                ((mu / (n * n)).cbrt(), n)
            }
        };
        let e = elements.e;
        check_eccentricity(e)?;
        let i_rad = finite("i_rad", elements.i_rad)?;
        if !(0.0..=PI).contains(&i_rad) {
            return Err(OrbitError::InclinationOutOfRange { i_rad });
        }
        let raan_rad = finite("raan_rad", elements.raan_rad)?;
        let argp_rad = finite("argp_rad", elements.argp_rad)?;
        let m0_rad = match elements.anomaly_at_epoch {
            AnomalyAtEpoch::Mean(m0) => finite("mean_anomaly_at_epoch_rad", m0)?,
            AnomalyAtEpoch::True(nu0) => {
                let nu0 = finite("true_anomaly_at_epoch_rad", nu0)?;
                kepler::mean_from_eccentric_unchecked(
                    kepler::eccentric_from_true_unchecked(nu0, e),
                    e,
                )
            }
        };
        let one_me2 = (1.0 - e) * (1.0 + e);
        let p_km = a_km * one_me2;
        let (so, co) = raan_rad.sin_cos();
        let (sw, cw) = argp_rad.sin_cos();
        let (si, ci) = i_rad.sin_cos();
        // Columns of C_eci_from_perifocal = R3(-Ω) R1(-i) R3(-ω) (3-1-3 rotation; Vallado
        // Algorithm 10 COE2RV; Curtis Algorithm 4.5, the transpose of [Q]_xX).
        let p_hat = Vector3::new(co * cw - so * sw * ci, so * cw + co * sw * ci, sw * si);
        let q_hat = Vector3::new(-co * sw - so * cw * ci, -so * sw + co * cw * ci, cw * si);
        let w_hat = Vector3::new(so * si, -co * si, ci);
        Ok(Self {
            a_km,
            e,
            i_rad,
            raan_rad,
            argp_rad,
            m0_rad,
            mu_km3_s2: mu,
            n_rad_s,
            p_km,
            sqrt_1me2: one_me2.sqrt(),
            sqrt_mu_a: (mu * a_km).sqrt(),
            h_km2_s: (mu * p_km).sqrt(),
            p_hat,
            q_hat,
            w_hat,
        })
    }

    /// Earth orbit (μ = [`EARTH_MU_KM3_S2`]) from the semi-major axis, km.
    ///
    /// # Errors
    /// As [`Orbit::new`].
    pub fn from_semi_major_axis(
        a_km: f64,
        e: f64,
        i_rad: f64,
        raan_rad: f64,
        argp_rad: f64,
        anomaly_at_epoch: AnomalyAtEpoch,
    ) -> Result<Self, OrbitError> {
        Self::new(&Elements {
            size: OrbitSize::SemiMajorAxisKm(a_km),
            e,
            i_rad,
            raan_rad,
            argp_rad,
            anomaly_at_epoch,
            mu_km3_s2: EARTH_MU_KM3_S2,
        })
    }

    /// Earth orbit (μ = [`EARTH_MU_KM3_S2`]) from the period, s. The mean motion is exactly
    /// `2π/period_s`.
    ///
    /// # Errors
    /// As [`Orbit::new`].
    pub fn from_period(
        period_s: f64,
        e: f64,
        i_rad: f64,
        raan_rad: f64,
        argp_rad: f64,
        anomaly_at_epoch: AnomalyAtEpoch,
    ) -> Result<Self, OrbitError> {
        Self::new(&Elements {
            size: OrbitSize::PeriodS(period_s),
            e,
            i_rad,
            raan_rad,
            argp_rad,
            anomaly_at_epoch,
            mu_km3_s2: EARTH_MU_KM3_S2,
        })
    }

    /// The paper's orbit: period [`PAPER_PERIOD_S`] (a = 8078.1 km about Earth), given
    /// `e` and `i_rad`, with Ω = ω = 0 and the satellite at perigee at `t = 0` (M0 = 0).
    ///
    /// # Errors
    /// As [`Orbit::new`].
    pub fn paper(e: f64, i_rad: f64) -> Result<Self, OrbitError> {
        Self::from_period(
            PAPER_PERIOD_S,
            e,
            i_rad,
            0.0,
            0.0,
            AnomalyAtEpoch::Mean(0.0),
        )
    }

    /// The elements of this orbit (size as semi-major axis, anomaly as mean anomaly M0).
    pub fn elements(&self) -> Elements {
        Elements {
            size: OrbitSize::SemiMajorAxisKm(self.a_km),
            e: self.e,
            i_rad: self.i_rad,
            raan_rad: self.raan_rad,
            argp_rad: self.argp_rad,
            anomaly_at_epoch: AnomalyAtEpoch::Mean(self.m0_rad),
            mu_km3_s2: self.mu_km3_s2,
        }
    }

    /// Semi-major axis a, km.
    pub fn semi_major_axis_km(&self) -> f64 {
        self.a_km
    }
    /// Eccentricity e.
    pub fn eccentricity(&self) -> f64 {
        self.e
    }
    /// Inclination i, rad.
    pub fn inclination_rad(&self) -> f64 {
        self.i_rad
    }
    /// Right ascension of the ascending node Ω, rad.
    pub fn raan_rad(&self) -> f64 {
        self.raan_rad
    }
    /// Argument of perigee ω, rad.
    pub fn argp_rad(&self) -> f64 {
        self.argp_rad
    }
    /// Mean anomaly at the epoch M0, rad.
    pub fn mean_anomaly_at_epoch_rad(&self) -> f64 {
        self.m0_rad
    }
    /// Gravitational parameter μ, km³/s².
    pub fn mu_km3_s2(&self) -> f64 {
        self.mu_km3_s2
    }
    /// Mean motion n0 = 2π/T, rad/s (docs/physics.md §4.7: the paper's n0).
    pub fn mean_motion_rad_s(&self) -> f64 {
        self.n_rad_s
    }
    /// Period T = 2π/n, s.
    pub fn period_s(&self) -> f64 {
        TAU / self.n_rad_s
    }
    /// Semi-latus rectum p = a(1-e²), km.
    pub fn semi_latus_rectum_km(&self) -> f64 {
        self.p_km
    }
    /// Perigee radius a(1-e), km.
    pub fn perigee_radius_km(&self) -> f64 {
        self.a_km * (1.0 - self.e)
    }
    /// Apogee radius a(1+e), km.
    pub fn apogee_radius_km(&self) -> f64 {
        self.a_km * (1.0 + self.e)
    }
    /// Perigee altitude above [`EARTH_EQUATORIAL_RADIUS_KM`], km.
    pub fn perigee_altitude_km(&self) -> f64 {
        self.perigee_radius_km() - EARTH_EQUATORIAL_RADIUS_KM
    }
    /// Specific angular momentum h = sqrt(μp), km²/s.
    pub fn angular_momentum_km2_s(&self) -> f64 {
        self.h_km2_s
    }
    /// Specific orbital energy -μ/(2a), km²/s².
    pub fn specific_energy_km2_s2(&self) -> f64 {
        -self.mu_km3_s2 / (2.0 * self.a_km)
    }
    /// Mean anomaly M(t) = M0 + n t, rad (not reduced).
    pub fn mean_anomaly_at(&self, t_s: f64) -> f64 {
        self.m0_rad + self.n_rad_s * t_s
    }
    /// Unit orbit normal W = r×v/|r×v| in ECI: (sin Ω sin i, -cos Ω sin i, cos i).
    pub fn normal_eci(&self) -> Vector3<f64> {
        self.w_hat
    }
    /// Rotation matrix from perifocal (PQW) to ECI coordinates; columns P, Q, W.
    pub fn eci_from_perifocal(&self) -> Matrix3<f64> {
        Matrix3::from_columns(&[self.p_hat, self.q_hat, self.w_hat])
    }
}

//! The crate's one error type.

use thiserror::Error;

/// Why an orbit (or a Kepler-equation input) was rejected.
///
/// Every variant names the offending field and carries the value that was given.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum OrbitError {
    /// The eccentricity is outside the elliptic range `0 <= e < 1`
    /// (parabolic and hyperbolic orbits, `e >= 1`, are not supported).
    #[error("eccentricity `e` = {e} is outside the elliptic range 0 <= e < 1")]
    EccentricityOutOfRange {
        /// The rejected eccentricity.
        e: f64,
    },
    /// The orbital period is zero or negative.
    #[error("orbital period `period_s` = {period_s} s must be > 0")]
    NonPositivePeriod {
        /// The rejected period, s.
        period_s: f64,
    },
    /// The semi-major axis is zero or negative.
    #[error("semi-major axis `a_km` = {a_km} km must be > 0")]
    NonPositiveSemiMajorAxis {
        /// The rejected semi-major axis, km.
        a_km: f64,
    },
    /// The gravitational parameter is zero or negative.
    #[error("gravitational parameter `mu_km3_s2` = {mu_km3_s2} km^3/s^2 must be > 0")]
    NonPositiveMu {
        /// The rejected gravitational parameter, km^3/s^2.
        mu_km3_s2: f64,
    },
    /// The inclination is outside `[0, pi]`.
    #[error("inclination `i_rad` = {i_rad} rad is outside [0, pi]")]
    InclinationOutOfRange {
        /// The rejected inclination, rad.
        i_rad: f64,
    },
    /// An input is NaN or infinite.
    #[error("`{name}` = {value} is not finite")]
    NonFinite {
        /// The name of the offending parameter.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
}

//! The scenario's orbit as an [`orbit::Orbit`]: the one place a scenario's elements become an
//! orbit (every run, sweep and report section builds its orbit here).
//!
//! An orbit is accepted only if a satellite can fly it about the Earth (μ =
//! [`orbit::EARTH_MU_KM3_S2`]): the perigee radius a(1 − e) at least the equatorial radius
//! R⊕ = 6378.137 km, and the apogee a(1 + e) inside the Earth's Hill sphere, taken as
//! [`HILL_RADIUS_KM`] = 1.5e6 km (beyond it the Sun, not the Earth, holds the satellite), with
//! a = (μ T²/4π²)^(1/3). For a circular orbit the period is then between 5 063.5 s and about
//! 1.8e7 s; at the paper's period 7225.67 s (a = 8078.1 km) the largest e is 0.2104. The
//! perigee may still lie inside the atmosphere (the paper's e = 0.2 orbit: 84 km); that is
//! reported by the commands that fly the orbit, not refused.

use crate::{Scenario, ScenarioError};
use orbit::{AnomalyAtEpoch, EARTH_EQUATORIAL_RADIUS_KM, EARTH_MU_KM3_S2, Orbit};

/// Radius of the Earth's Hill sphere used as the largest apogee, km (a(1−μ_E/(3μ_S))^(1/3) with
/// the Earth–Sun distance 1.496e8 km gives 1.50e6 km).
pub const HILL_RADIUS_KM: f64 = 1.5e6;

/// Checks that the orbit of period `period_s` and eccentricity `e` (0 ≤ e < 1 already checked)
/// can be flown about the Earth (module docs); the error names `field`.
pub(crate) fn check_flyable(field: &str, period_s: f64, e: f64) -> Result<(), ScenarioError> {
    let n = std::f64::consts::TAU / period_s;
    let a_km = (EARTH_MU_KM3_S2 / (n * n)).cbrt();
    let perigee_km = a_km * (1.0 - e);
    if perigee_km.is_nan() || perigee_km < EARTH_EQUATORIAL_RADIUS_KM {
        let e_max = 1.0 - EARTH_EQUATORIAL_RADIUS_KM / a_km;
        let expected = if e_max > 0.0 {
            format!(
                "a perigee above the Earth's surface: with period {period_s} s (a = {a_km:.1} km) that is e < {e_max:.4}; a longer orbit.period_s allows more"
            )
        } else {
            format!(
                "a period of at least 5063.5 s (a = {a_km:.1} km is inside the Earth, radius {EARTH_EQUATORIAL_RADIUS_KM} km)"
            )
        };
        return Err(ScenarioError::OutOfRange {
            field: field.into(),
            expected,
            found: format!(
                "period {period_s} s, e = {e}: perigee {:.1} km below the surface",
                EARTH_EQUATORIAL_RADIUS_KM - perigee_km
            ),
        });
    }
    let apogee_km = a_km * (1.0 + e);
    if apogee_km.is_nan() || apogee_km > HILL_RADIUS_KM {
        return Err(ScenarioError::OutOfRange {
            field: field.into(),
            expected: format!(
                "an apogee inside the Earth's Hill sphere ({HILL_RADIUS_KM:e} km): a shorter period or smaller e"
            ),
            found: format!("period {period_s} s, e = {e}: apogee {apogee_km:.4e} km"),
        });
    }
    Ok(())
}

impl Scenario {
    /// The scenario's orbit (period, e, i, RAAN, argument of perigee, mean anomaly at t = 0).
    pub fn orbit(&self) -> Result<Orbit, ScenarioError> {
        self.orbit_at(self.orbit.e, self.orbit.i_deg)
    }

    /// The scenario's orbit with eccentricity `e` (0 ≤ e < 1) and inclination `i_deg`
    /// (0..=180°) in place of the file's; the other elements from the file.
    pub fn orbit_at(&self, e: f64, i_deg: f64) -> Result<Orbit, ScenarioError> {
        let o = &self.orbit;
        if !(e.is_finite() && (0.0..1.0).contains(&e)) {
            return Err(ScenarioError::OutOfRange {
                field: "orbit.e".into(),
                expected: "an eccentricity 0 <= e < 1".into(),
                found: e.to_string(),
            });
        }
        if !(i_deg.is_finite() && (0.0..=180.0).contains(&i_deg)) {
            return Err(ScenarioError::OutOfRange {
                field: "orbit.i_deg".into(),
                expected: "an inclination in [0, 180] deg".into(),
                found: i_deg.to_string(),
            });
        }
        check_flyable("orbit.e", o.period_s, e)?;
        Orbit::from_period(
            o.period_s,
            e,
            i_deg.to_radians(),
            o.raan_deg.to_radians(),
            o.argp_deg.to_radians(),
            AnomalyAtEpoch::Mean(o.mean_anomaly_deg.to_radians()),
        )
        .map_err(|err| ScenarioError::Model {
            field: "orbit".into(),
            reason: err.to_string(),
        })
    }
}

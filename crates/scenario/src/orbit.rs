//! The scenario's orbit as an [`orbit::Orbit`]: the one place a scenario's elements become an
//! orbit (every run, sweep and report section builds its orbit here).

use crate::{Scenario, ScenarioError};
use orbit::{AnomalyAtEpoch, Orbit};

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

//! One closed-loop run recorded as roll, pitch and yaw in degrees with their metrics, and the
//! scenario's orbit at a given eccentricity and inclination.

use crate::AuditError;
use model::states::{PHI, PSI, THETA};
use orbit::Orbit;
use scenario::Scenario;
use sim::SimError;
use sim::closed_loop::{ClosedLoop, RunConfig, RunInfo, simulate};
use sim::metrics::{AngleMetrics, AngleTracker, MetricsConfig};

/// The scenario's orbit with eccentricity `e` and inclination `i_deg`
/// ([`Scenario::orbit_at`]), named `what` in errors.
pub fn scenario_orbit(
    sc: &Scenario,
    e: f64,
    i_deg: f64,
    what: impl Into<String>,
) -> Result<Orbit, AuditError> {
    sc.orbit_at(e, i_deg).map_err(|source| AuditError::Orbit {
        what: what.into(),
        source,
    })
}

/// One closed-loop run recorded as roll, pitch and yaw (φ, θ, ψ) in degrees.
#[derive(Debug, Clone)]
pub struct RecordedAngles {
    /// Output times, s.
    pub t_s: Vec<f64>,
    /// φ, θ, ψ at `t_s`, deg.
    pub angles_deg: [Vec<f64>; 3],
    /// Their metrics over the run's duration ([`MetricsConfig::new`]).
    pub metrics: [AngleMetrics; 3],
    /// What the simulator used.
    pub info: RunInfo,
}

/// Runs `cl` in `orbit` with `cfg` and records φ, θ, ψ in degrees with their metrics.
pub fn record_angles(
    cl: &ClosedLoop,
    orbit: &Orbit,
    cfg: &RunConfig,
) -> Result<RecordedAngles, SimError> {
    let mc = MetricsConfig::new(cfg.duration_s);
    let mut trackers = [
        AngleTracker::new(mc),
        AngleTracker::new(mc),
        AngleTracker::new(mc),
    ];
    let mut t_s = Vec::new();
    let mut angles_deg: [Vec<f64>; 3] = Default::default();
    let info = simulate(cl, orbit, cfg, |s| {
        t_s.push(s.t_s);
        for (j, idx) in [PHI, THETA, PSI].into_iter().enumerate() {
            let v = s.z[idx].to_degrees();
            angles_deg[j].push(v);
            trackers[j].push(s.t_s, v);
        }
    })?;
    Ok(RecordedAngles {
        t_s,
        angles_deg,
        metrics: trackers.map(|t| t.finish()),
        info,
    })
}

//! Shared test fixtures for the closed-loop tests.

use model::timevarying::PaperTimeVarying;
use orbit::Orbit;
use scenario::Scenario;
use sim::closed_loop::{AttitudeModel, ClosedLoop};

/// The default scenario's loop `name` on the paper-fidelity time-varying model in `orbit`.
pub fn paper_loop(name: &str, orbit: &Orbit) -> ClosedLoop {
    let s = Scenario::paper_default();
    let spec = s.loops.get(name).expect("paper loop");
    let m = PaperTimeVarying::new(
        &s.spacecraft.paper_elements,
        orbit.mean_motion_rad_s(),
        orbit.mu_km3_s2(),
    )
    .expect("valid");
    ClosedLoop::new(
        name,
        AttitudeModel::Paper(m),
        spec.sensed,
        spec.compensator.clone(),
        spec.feedback,
    )
    .expect("closes")
}

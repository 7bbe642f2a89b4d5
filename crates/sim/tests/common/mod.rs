//! Shared test fixtures for the closed-loop tests.

use model::paper_form::PaperElements;
use model::timevarying::PaperTimeVarying;
use orbit::Orbit;
use scenario::Scenario;
use sim::closed_loop::{AttitudeModel, ClosedLoop};

/// The default scenario's loop `name` on the paper-fidelity time-varying model in `orbit`.
pub fn paper_loop(name: &str, orbit: &Orbit) -> ClosedLoop {
    paper_loop_with(
        name,
        &Scenario::paper_default().spacecraft.paper_elements,
        orbit,
    )
}

/// The default scenario's loop `name` on the paper-fidelity time-varying model of `elements`
/// (Eq. 6 as printed, or Eq. 2: `without_gravity_gradient()`) in `orbit`.
pub fn paper_loop_with(name: &str, elements: &PaperElements, orbit: &Orbit) -> ClosedLoop {
    let s = Scenario::paper_default();
    let spec = s.loops.get(name).expect("paper loop");
    let m = PaperTimeVarying::new(elements, orbit.mean_motion_rad_s(), orbit.mu_km3_s2())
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

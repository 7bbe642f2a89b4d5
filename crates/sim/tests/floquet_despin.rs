//! The Floquet verdict of the despin loop (sim::floquet::despin): the joint pitch + DANDE
//! closed loop of design::system on the time-varying consistent model.

use design::system::design_despin;
use model::ReferenceFrame;
use model::timevarying::PhysicalTimeVarying;
use orbit::{AnomalyAtEpoch, Orbit};
use scenario::{ModelId, Scenario};
use sim::closed_loop::{AttitudeModel, ClosedLoop};
use sim::floquet::{FloquetAnalysis, FloquetOptions, despin_floquet};

fn analysis(e: f64) -> FloquetAnalysis {
    let sc = Scenario::paper_default();
    let plant = sc.plant(ModelId::Physical).expect("plant");
    let d = design_despin(&plant, &sc.system.despin, &sc.system.requirements).expect("design");
    let model = AttitudeModel::Physical(
        PhysicalTimeVarying::new(&sc.spacecraft.physical, ReferenceFrame::Lvlh).expect("model"),
    );
    let pitch = ClosedLoop::from_loop(model, &d.pitch).expect("pitch loop");
    let joint = d.closed_loop().expect("joint loop");
    let o =
        Orbit::from_period(7225.67, e, 0.0, 0.0, 0.0, AnomalyAtEpoch::Mean(0.0)).expect("orbit");
    despin_floquet(&pitch, &joint, &o, &FloquetOptions::default()).expect("converges")
}

/// In the circular orbit A(t) is constant: the exponents are the joint loop's poles (the
/// design's, docs/attitude-system.md §2), to the floquet module's accuracy (the tolerance of
/// crates/sim/tests/floquet.rs: 1e-6 relative, at least 1e-10 absolute).
#[test]
fn at_zero_eccentricity_the_exponents_are_the_joint_poles() {
    let a = analysis(0.0);
    assert_eq!(a.modes.len(), 10);
    for m in &a.modes {
        let err = (m.exponent - m.circular_pole).norm();
        let tol = (1e-6 * m.circular_pole.norm()).max(1e-10);
        assert!(
            err <= tol,
            "{} vs {} ({err:e})",
            m.exponent,
            m.circular_pole
        );
    }
}

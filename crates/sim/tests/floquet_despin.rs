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

/// Over e (docs/attitude-system.md §4.1, the table printed by this test with `--nocapture`):
/// every exponent but the orbital roll–yaw pair's (±i n0, which the motor cannot reach: its
/// exponents sit at rounding, marginal) is strictly stable, up to Molniya's e = 0.74 at the
/// paper's period; the nutation keeps the design's decay (−0.2 1/s, to 1e-4: the orbit
/// enters only through the slow plant block).
#[test]
fn every_motor_reachable_exponent_stays_stable_up_to_molniya_eccentricity() {
    let n0 = std::f64::consts::TAU / 7225.67;
    for e in [0.0, 0.2, 0.5, 0.74] {
        let a = analysis(e);
        let orbital = |m: &sim::floquet::FloquetMode| {
            (m.circular_pole.im.abs() - n0).abs() < 1e-3 * n0 && m.circular_pole.re.abs() < 1e-9
        };
        assert_eq!(a.modes.iter().filter(|m| orbital(m)).count(), 2, "e = {e}");
        for m in a.modes.iter().filter(|m| !orbital(m)) {
            assert_eq!(
                m.stability,
                sim::floquet::Stability::Stable,
                "e = {e}: {}",
                m.exponent
            );
        }
        let nutation = a
            .modes
            .iter()
            .max_by(|x, y| x.exponent.im.total_cmp(&y.exponent.im))
            .expect("modes");
        assert!(
            (nutation.exponent.re + 0.2).abs() < 1e-4,
            "e = {e}: {}",
            nutation.exponent
        );
        let slow: Vec<String> = a
            .modes
            .iter()
            .filter(|m| !orbital(m))
            .map(|m| format!("{:.5e}", m.exponent))
            .collect();
        println!(
            "e = {e}: {:?}, largest Re μ {:.2e}; the other exponents {}",
            a.stability,
            a.max_real_exponent,
            slow.join(", ")
        );
    }
}

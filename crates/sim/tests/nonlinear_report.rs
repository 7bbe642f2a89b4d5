//! `dualspin simulate --model nonlinear`'s library path: the report's metrics against the linear
//! runs' (sim::closed_loop on the physical model) and the impulse input.

use model::nonlinear::{EulerSequence, NonlinearModel, ReferenceFrame};
use model::timevarying::PhysicalTimeVarying;
use nalgebra::SVector;
use orbit::Orbit;
use scenario::ReferenceInput;
use scenario::Scenario;
use sim::closed_loop::report::run_with_metrics;
use sim::closed_loop::{AttitudeModel, ClosedLoop, InitialState, Integrator, RunConfig};
use sim::nonlinear::compare::simulate_linear;
use sim::nonlinear::report::run_nonlinear_report;
use sim::nonlinear::{NonlinearIntegrator, NonlinearRun, NonlinearSetup};

fn setup(sc: &Scenario) -> NonlinearSetup {
    NonlinearSetup {
        model: NonlinearModel::from_params(&sc.spacecraft.physical).expect("k > 0"),
        orbit: Orbit::paper(0.0, 0.0).expect("paper orbit"),
        frame: ReferenceFrame::Lvlh,
        sequence: EulerSequence::Euler321,
    }
}

#[test]
fn report_metrics_match_the_linear_run_in_the_circular_orbit() {
    // The paper's longitudinal loop and 1 V doublet, 300 s, from the closed-loop equilibrium.
    let sc = Scenario::paper_default();
    let s = setup(&sc);
    let spec = sc.loops.get("longitudinal").expect("paper loop");
    let model = AttitudeModel::Physical(
        PhysicalTimeVarying::new(&sc.spacecraft.physical, ReferenceFrame::Lvlh).expect("valid"),
    );
    let cl = ClosedLoop::new(
        "longitudinal",
        model,
        spec.sensed,
        spec.compensator.clone(),
        spec.feedback,
    )
    .expect("closes");
    let input = ReferenceInput::Doublet {
        amplitude_v: 1.0,
        width_s: 1.0,
    };
    let cfg = RunConfig {
        duration_s: 300.0,
        dt_s: 0.05,
        input: input.clone(),
        integrator: Integrator::Auto,
        initial: InitialState::Equilibrium,
        metrics_step_s: None,
    };
    let linear = run_with_metrics(&cl, &s.orbit, &cfg, None, &|_| {}).expect("runs");
    let z0 = cl.equilibrium().expect("regular closed loop");
    let x0 = SVector::<f64, 7>::from_column_slice(&z0[..7]);
    let run = NonlinearRun {
        duration_s: 300.0,
        integrator: NonlinearIntegrator::default(),
        output_step_s: 0.05,
    };
    let lp = sc.loop_named("longitudinal").expect("paper loop");
    let (nl, _) = run_nonlinear_report(&s, Some(&lp), &input, &x0, &z0[7..], &run).expect("runs");
    // θ peaks at 5.3e-3° (1e-4 rad): second-order effects are ~1e-4 of it; 1e-3 relative.
    let (a, b) = (&nl.angles.theta, &linear.angles.theta);
    assert!(
        (a.peak_deg / b.peak_deg - 1.0).abs() < 1e-3,
        "{a:?} vs {b:?}"
    );
    let (ta, tb) = (
        a.damping_time_1e_s.expect("decays"),
        b.damping_time_1e_s.expect("decays"),
    );
    // Damping times from the sampled envelope: 1 % (the 0.05 s sampling resolves ~0.02 s).
    assert!((ta / tb - 1.0).abs() < 1e-2, "{ta} vs {tb}");
    // The roll offset that balances the roll bias is the same equilibrium in both (1e-3).
    let (fa, fb) = (nl.angles.phi.final_deg, linear.angles.phi.final_deg);
    assert!((fa / fb - 1.0).abs() < 1e-3, "{fa} vs {fb}");
    assert!(!nl.diverged && !linear.diverged);
    assert_eq!(nl.model.name(), "nonlinear");
}

#[test]
fn an_impulse_is_the_state_jump_b_times_its_area() {
    let sc = Scenario::paper_default();
    let s = setup(&sc);
    let area = 1e-2;
    let run = NonlinearRun {
        duration_s: 50.0,
        integrator: NonlinearIntegrator::default(),
        output_step_s: 0.1,
    };
    let (_, nl) = run_nonlinear_report(
        &s,
        None,
        &ReferenceInput::Impulse { area_v_s: area },
        &SVector::zeros(),
        &[],
        &run,
    )
    .expect("runs");
    // ẋ = A x + B δe_ref with δe_ref = A δ(t): x(0⁺) = B A (the consistent model's B, whose δe
    // column gives q(0⁺) = −J_z b A/Δ = −5.12e-6 rad/s here).
    let b = model::ConsistentModel::new(&sc.spacecraft.physical).b();
    let x0 = SVector::<f64, 7>::from_fn(|i, _| b[(i, 0)] * area);
    assert!((nl.states[0][1] - x0[1]).abs() < 1e-18);
    let li = simulate_linear(&s, None, |_| 0.0, &x0, &run).expect("runs");
    // Then the free response: linear and nonlinear agree to second order (amplitudes 1e-5).
    for (a, b) in nl.states.iter().zip(&li.states) {
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 1e-9, "{k}: {} vs {}", a[k], b[k]);
        }
    }
}

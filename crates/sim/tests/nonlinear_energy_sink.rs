//! Energy-sink behaviour in the nonlinear model: motor loop open with bearing friction, the
//! open motor circuit, and what the DANDE loops change.

use design::{Compensator, Loop, SensedState};
use lti::{FeedbackSign, StateSpace, TransferFunction};
use model::nonlinear::{
    EulerSequence, MotorDrive, NonlinearModel, NonlinearOptions, StabilityFrame,
    closed_loop_energy_sink, passive_energy_sink, split_motor,
};
use model::{ConsistentModel, dimensional_example};
use nalgebra::{DVector, SVector};
use orbit::Orbit;
use sim::nonlinear::{
    NonlinearIntegrator, NonlinearRun, NonlinearSetup, fit_oscillation, simulate_nonlinear,
};

fn setup(model: NonlinearModel) -> NonlinearSetup {
    NonlinearSetup {
        model,
        orbit: Orbit::paper(0.0, 0.0).expect("paper orbit"),
        frame: StabilityFrame::Lvlh,
        sequence: EulerSequence::Euler321,
    }
}

#[test]
fn open_motor_loop_with_friction_damps_nutation_at_the_energy_sink_rate() {
    let p = dimensional_example().expect("identifies");
    let k = p.motor_damping_nms_per_rad();
    // Half of k as bearing friction, half back-EMF: the same b, k, so the same dynamics.
    let motor = split_motor(&p, 0.5 * k).expect("c < k");
    let s = setup(NonlinearModel::new(&p, motor, NonlinearOptions::default()));
    let predicted = passive_energy_sink(&p, k).expect("analyses").modes[0];
    let mut x0 = SVector::<f64, 7>::zeros();
    x0[0] = 1e-4;
    let run = NonlinearRun {
        duration_s: 2000.0,
        integrator: NonlinearIntegrator::default(),
        output_step_s: 0.05,
    };
    let traj = simulate_nonlinear(&s, None, |_| 0.0, &x0, &run).expect("runs");
    let fit = fit_oscillation(&traj.t_s, &traj.series(0)).expect("oscillates");
    // Decaying (the prolate vehicle is stabilised by the platform-side sink), at the criterion's
    // rate to 1 % (the estimate matches the eigenvalue to 0.1 %; the nonlinear run's fit adds
    // the slow modes' beat).
    assert!(fit.decay_rate_per_s < 0.0);
    assert!(
        (fit.decay_rate_per_s / predicted.predicted_rate_per_s - 1.0).abs() < 1e-2,
        "{} vs {}",
        fit.decay_rate_per_s,
        predicted.predicted_rate_per_s
    );
    // The nutation angle decays in step: e^(σ·2000 s) = 0.9970.
    let (first, last) = (
        traj.nutation_rad[0],
        *traj.nutation_rad.last().expect("samples"),
    );
    assert!(last < first);
}

#[test]
fn open_motor_circuit_spins_the_platform_up_by_bearing_friction() {
    let p = dimensional_example().expect("identifies");
    let c = 0.02;
    let motor = split_motor(&p, c).expect("c < k");
    let model = NonlinearModel::new(
        &p,
        motor,
        NonlinearOptions {
            gravity_gradient: true,
            motor: MotorDrive::OpenCircuit,
        },
    );
    let s = setup(model);
    let run = NonlinearRun {
        duration_s: 10.0,
        integrator: NonlinearIntegrator::default(),
        output_step_s: 0.1,
    };
    let traj = simulate_nonlinear(&s, None, |_| 0.0, &SVector::zeros(), &run).expect("runs");
    // Exact: the rotor's inertial axial momentum I_S (ω_y + Ω) changes only by the friction
    // torque, Δh_r = −c ∫Ω dt (trapezoid over 0.1 s samples: error ~1e-9 relative here).
    let is = p.is_rotor_kgm2();
    let (n0, om0) = (p.mean_motion_rad_s(), p.rotor_rate_rel_platform_rad_s());
    let hr = |st: &[f64; 7]| is * (n0 + st[1] + om0 + st[6]);
    let omega: Vec<f64> = traj.states.iter().map(|st| om0 + st[6]).collect();
    let integral: f64 = (1..omega.len())
        .map(|i| 0.5 * (traj.t_s[i] - traj.t_s[i - 1]) * (omega[i] + omega[i - 1]))
        .sum();
    let dh = hr(traj.states.last().expect("samples")) - hr(&traj.states[0]);
    assert!(
        (dh / (-c * integral) - 1.0).abs() < 1e-6,
        "{dh} vs {}",
        -c * integral
    );
    // The platform receives +c Ω about Y and spins up at about J_z c Ω_R0 / Δ = 8.1e-4 rad/s²
    // (the spin-axis row of J_p⁻¹; the nutation the yaw share excites rides on it: 2 %).
    let want = p.jz_kgm2() * c * om0 / p.delta_kgm4();
    let q_end = traj.states.last().expect("samples")[1];
    assert!(
        (q_end / 10.0 / want - 1.0).abs() < 2e-2,
        "{} vs {want}",
        q_end / 10.0
    );
    // And friction alone is a (weaker) platform sink: σ ∝ c.
    let es = passive_energy_sink(&p, c).expect("analyses").modes[0];
    assert!(es.criterion_stable && es.eigenvalue.re < 0.0);
}

#[test]
fn dande_loops_turn_the_motor_into_a_strong_platform_sink() {
    let p = dimensional_example().expect("identifies");
    let plant = ConsistentModel::new(&p)
        .circular_state_space()
        .expect("finite");
    let passive = passive_energy_sink(&p, p.motor_damping_nms_per_rad())
        .expect("analyses")
        .modes[0];
    let loops = [
        (
            SensedState::Theta,
            Compensator::real(-29800.0, &[-0.498], &[-1.0]),
            FeedbackSign::Negative,
        ),
        (
            SensedState::P,
            Compensator::real(1.5e6, &[-4.1], &[-25.9, -2.63]),
            FeedbackSign::Positive,
        ),
        (
            SensedState::R,
            Compensator::gain_only(3e5),
            FeedbackSign::Negative,
        ),
    ];
    for (sensed, comp, sign) in loops {
        let comp = comp.expect("valid");
        let lp = Loop::new(
            "dande",
            "consistent",
            plant.clone(),
            sensed,
            comp.clone(),
            sign,
        )
        .expect("valid");
        let cl = lp.closed_loop().expect("closes");
        // δe = σ (C_C x_C + D_C y) with the same controllable-canonical realisation that the
        // closed loop uses (states [x, x_C]).
        let (num, den) = comp.unit_polynomials();
        let css =
            StateSpace::from_tf(&TransferFunction::new(num.scale(comp.gain()), den).expect("tf"))
                .expect("realises");
        let n = cl.n_states();
        let mut g = DVector::zeros(n);
        let f = sign.factor();
        g[sensed.index()] = f * css.d()[(0, 0)];
        for j in 0..css.n_states() {
            g[7 + j] = f * css.c()[(0, j)];
        }
        let es = closed_loop_energy_sink(&p, cl.a(), &g).expect("analyses");
        assert!(!es.modes.is_empty());
        for m in &es.modes {
            // The criterion's verdict agrees with the eigenvalue in every loop.
            assert_eq!(
                m.criterion_stable,
                m.eigenvalue.re < 0.0,
                "{sensed:?}: {m:?}"
            );
            // The loop drains the platform 1e5× harder than the passive motor.
            assert!(
                m.platform_power_w_per_rad2 < 1e5 * passive.platform_power_w_per_rad2,
                "{sensed:?}: {m:?}"
            );
        }
    }
}

//! Validation of the nonlinear model and closed loop: conservation laws, closed-form nutation
//! frequencies (tests/oracles/nonlinear_nutation.py), agreement with the linear runs at small
//! amplitude, and closed-loop nutation against the linear closed-loop eigenvalues.

use design::{Compensator, Loop, SensedState};
use lti::FeedbackSign;
use model::nonlinear::{
    EulerSequence, MotorDrive, NonlinearModel, NonlinearOptions, StabilityFrame,
};
use model::{ConsistentModel, PhysicalParams, dimensional_example};
use nalgebra::SVector;
use orbit::Orbit;
use sim::integrate::{AdaptiveConfig, AdaptiveRk, DOP853, OdeSystem, Output};
use sim::nonlinear::plant::plant_state;
use sim::nonlinear::{
    NonlinearClosedLoop, NonlinearIntegrator, NonlinearRun, NonlinearSetup, compare_models,
    fit_oscillation, simulate_nonlinear,
};

const ORACLE: &str = include_str!("../../../tests/oracles/nonlinear_nutation.json");

fn setup(params: &PhysicalParams, options: NonlinearOptions) -> NonlinearSetup {
    NonlinearSetup {
        model: NonlinearModel::from_params(params)
            .expect("k > 0")
            .with_options(options),
        orbit: Orbit::paper(0.0, 0.0).expect("paper orbit"),
        frame: StabilityFrame::Lvlh,
        sequence: EulerSequence::Euler321,
    }
}

const TORQUE_FREE: NonlinearOptions = NonlinearOptions {
    gravity_gradient: false,
    motor: MotorDrive::Off,
};

#[test]
fn torque_free_motor_off_conserves_momentum_energy_and_quaternion_norm() {
    let p = dimensional_example().expect("identifies");
    let s = setup(&p, TORQUE_FREE);
    let mut sys = NonlinearClosedLoop::new(&s, None, |_| 0.0);
    // A large nutation (p, r ~ 1e-2 rad/s, ~0.15° cone) from an arbitrary attitude.
    let x0 = SVector::<f64, 7>::from_column_slice(&[1e-2, 3e-3, -5e-3, 0.2, -0.1, 0.3, 0.05]);
    let mut cache = sim::nonlinear::plant::OrbitCache::new(s.orbit, s.frame);
    let start = s.model.state_from_linear(&x0, cache.at(0.0), s.sequence);
    let mut x = start.to_vec();
    let h0 = s.model.angular_momentum_inertial(&start);
    let t0 = s.model.kinetic_energy_j(&start);
    // DOP853 at rtol 1e-13: the global error over 10^4 s (~6000 nutation cycles) stays near
    // 1e-11, an order below the 1e-10 required.
    let mut rk = AdaptiveRk::new(DOP853, sys.dim(), AdaptiveConfig::new(1e-13, 1e-15))
        .expect("valid tolerances");
    let (mut worst_h, mut worst_t, mut worst_q) = (0.0f64, 0.0f64, 0.0f64);
    let model = s.model.clone();
    rk.integrate(
        &mut sys,
        0.0,
        &mut x,
        1e4,
        Output::Uniform { step_s: 50.0 },
        |_, x| {
            let st = plant_state(x);
            worst_h = worst_h.max((model.angular_momentum_inertial(&st) - h0).norm() / h0.norm());
            worst_t = worst_t.max((model.kinetic_energy_j(&st) - t0).abs() / t0);
            let qn = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]).sqrt();
            worst_q = worst_q.max((qn - 1.0).abs());
        },
    )
    .expect("integrates");
    assert!(worst_h < 1e-10, "momentum drift {worst_h:e}");
    assert!(worst_t < 1e-10, "energy drift {worst_t:e}");
    // Norm restored to rounding by the κ(1 − |q|²) term (1e-12: far below any attitude effect).
    assert!(worst_q < 1e-12, "quaternion norm drift {worst_q:e}");
}

fn oracle_case(name: &str) -> (f64, f64) {
    let v: serde_json::Value = serde_json::from_str(ORACLE).expect("oracle JSON");
    let c = &v["cases"][name];
    (
        c["rotor_rate_rel_platform_rad_s"].as_f64().expect("number"),
        c["linear_frequency_rad_s"].as_f64().expect("number"),
    )
}

#[test]
fn torque_free_nutation_frequency_matches_the_closed_forms_of_physics_md() {
    let base = dimensional_example().expect("identifies");
    for name in ["relative", "inertial_along", "inertial_against"] {
        let (omega, want) = oracle_case(name);
        let mut v = *base.values();
        v.rotor_rate_rel_platform_rad_s = omega;
        let p = PhysicalParams::new(v).expect("valid");
        let s = setup(&p, TORQUE_FREE);
        let mut x0 = SVector::<f64, 7>::zeros();
        x0[0] = 1e-5;
        let run = NonlinearRun {
            duration_s: 300.0,
            integrator: NonlinearIntegrator::Dop853 {
                rtol: 1e-12,
                atol: 1e-16,
            },
            output_step_s: 0.01,
        };
        let traj = simulate_nonlinear(&s, None, |_| 0.0, &x0, &run).expect("runs");
        let fit = fit_oscillation(&traj.t_s, &traj.series(0)).expect("oscillates");
        // The three readings differ by ≥ 1.6e-4 relative; 2e-7 separates them by three orders
        // (peak interpolation at 0.01 s sampling is good to ~1e-9 over 185 cycles).
        assert!(
            (fit.frequency_rad_s / want - 1.0).abs() < 2e-7,
            "{name}: {} vs {want}",
            fit.frequency_rad_s
        );
        // Torque-free: no decay (|rate| well below the 1e-6 /s passive damping of the motor).
        assert!(
            fit.decay_rate_per_s.abs() < 1e-8,
            "{name}: {}",
            fit.decay_rate_per_s
        );
    }
}

/// The paper's three loops (Eq. 5, 8, 9) with their damping signs (physics.md §4.10), closed on
/// the consistent model of `p`.
fn paper_loops(p: &PhysicalParams) -> Vec<Loop> {
    let plant = ConsistentModel::new(p)
        .circular_state_space()
        .expect("finite model");
    let mk = |name, sensed, comp: Compensator, sign| {
        Loop::new(name, "consistent", plant.clone(), sensed, comp, sign).expect("valid loop")
    };
    vec![
        mk(
            "longitudinal",
            SensedState::Theta,
            Compensator::real(-29800.0, &[-0.498], &[-1.0]).expect("valid"),
            FeedbackSign::Negative,
        ),
        mk(
            "lateral",
            SensedState::P,
            Compensator::real(1.5e6, &[-4.1], &[-25.9, -2.63]).expect("valid"),
            FeedbackSign::Positive,
        ),
        mk(
            "directional",
            SensedState::R,
            Compensator::gain_only(3e5).expect("valid"),
            FeedbackSign::Negative,
        ),
    ]
}

#[test]
fn small_amplitude_nonlinear_runs_agree_with_linear_runs() {
    let p = dimensional_example().expect("identifies");
    let s = setup(&p, NonlinearOptions::default());
    let loops = paper_loops(&p);
    let mut x0 = SVector::<f64, 7>::zeros();
    x0[0] = 1e-8;
    let run = NonlinearRun {
        duration_s: 200.0,
        integrator: NonlinearIntegrator::default(),
        output_step_s: 0.05,
    };
    let doublet = |t: f64| {
        if t < 1.0 {
            1e-5
        } else if t < 2.0 {
            -1e-5
        } else {
            0.0
        }
    };
    let mut cases: Vec<Option<&Loop>> = vec![None];
    cases.extend(loops.iter().map(Some));
    for lp in cases {
        let name = lp.map_or("open loop", Loop::name);
        // The directional (r) loop fights the yaw rate r = −n0 φ that the roll-bias offset
        // needs and so drives the pitch away (`directional_loop_drives_pitch_under_the_roll_bias`);
        // its amplitudes stay small (θ < 1e-3 rad) only for the first 15 s.
        let run = if name == "directional" {
            NonlinearRun {
                duration_s: 15.0,
                ..run
            }
        } else {
            run
        };
        let (cmp, _, _) = compare_models(&s, lp, doublet, &x0, &run, 0.0).expect("runs");
        // Differences are second order in the amplitude, so they are measured against the
        // largest peak of the same kind (rates p q r; angles φ θ ψ; δΩ): a state barely excited
        // at first order (θ in open loop) still sees the second-order products of the others.
        // 1e-3 of that scale bounds them with margin (amplitudes ≤ 1e-4).
        let groups: [&[usize]; 3] = [&[0, 1, 2], &[3, 4, 5], &[6]];
        for g in groups {
            let scale = g.iter().fold(0.0f64, |a, &k| a.max(cmp.max_linear[k]));
            for &k in g {
                assert!(
                    cmp.max_difference[k] <= 1e-3 * scale,
                    "{name}: state {k}: difference {:e}, scale {scale:e}",
                    cmp.max_difference[k]
                );
            }
        }
    }
}

#[test]
fn closed_loop_nutation_matches_the_linear_closed_loop_eigenvalues() {
    let p = dimensional_example().expect("identifies");
    let s = setup(&p, NonlinearOptions::default());
    // Open loop and the lateral (p) loop: one dominant nutation pair each.
    let lateral = paper_loops(&p).remove(1);
    for lp in [None, Some(&lateral)] {
        let poles = match lp {
            None => ConsistentModel::new(&p)
                .circular_state_space()
                .expect("finite")
                .poles(),
            Some(l) => l.closed_loop().expect("closes").poles(),
        }
        .expect("eigenvalues");
        let nut = poles
            .iter()
            .filter(|z| z.im > 1.0)
            .max_by(|a, b| a.re.total_cmp(&b.re))
            .expect("a nutation pair");
        let mut x0 = SVector::<f64, 7>::zeros();
        x0[0] = 1e-5;
        let run = NonlinearRun {
            // 20 s: the closed-loop nutation decays by e^-5 and still dominates the slow modes.
            duration_s: 20.0,
            integrator: NonlinearIntegrator::default(),
            output_step_s: 0.02,
        };
        let (_, nl, li) = compare_models(&s, lp, |_| 0.0, &x0, &run, 0.0).expect("runs");
        let fit = fit_oscillation(&nl.t_s, &nl.series(0)).expect("oscillates");
        let lin = fit_oscillation(&li.t_s, &li.series(0)).expect("oscillates");
        // Same fit on both runs: the other modes' contamination of the peak times cancels, so
        // the nonlinear run reproduces the linear one to 1e-6 in frequency and 1e-4 in rate
        // (second-order effects at 1e-5 rad/s amplitude), plus 1e-8 /s: the open-loop amplitude
        // changes by only 3e-5 in 20 s, so O(1e-5) nonlinear corrections move its rate by ~1e-9.
        assert!(
            (fit.frequency_rad_s / lin.frequency_rad_s - 1.0).abs() < 1e-6,
            "{fit:?} vs {lin:?}"
        );
        assert!(
            (fit.decay_rate_per_s - lin.decay_rate_per_s).abs() < 1e-8 + 1e-4 * nut.re.abs(),
            "{fit:?} vs {lin:?}"
        );
        // Against the eigenvalue: the slow and fast non-nutation modes shift peak times, which
        // bounds the fit's accuracy at ~2e-5 in frequency; the decay rate to 1e-8 /s plus 1e-3
        // relative (open loop −1.48e-6 /s, lateral loop −0.262 /s).
        assert!(
            (fit.frequency_rad_s / nut.im - 1.0).abs() < 5e-5,
            "{fit:?} vs {nut}"
        );
        assert!(
            (fit.decay_rate_per_s - nut.re).abs() < 1e-8 + 1e-3 * nut.re.abs(),
            "{fit:?} vs {nut}"
        );
    }
}

#[test]
fn directional_loop_drives_pitch_under_the_roll_bias() {
    // The consistent model's roll torque bias −(n0² + 3w2) I_YZ/J_x holds φ at an offset whose
    // equilibrium needs r = −n0 φ ≠ 0; the paper's r loop (δe = −3e5 r) answers with a steady
    // armature voltage, the motor torque accelerates the platform in pitch, and θ runs away in
    // both models (physics.md §4.10 shows the loop's slow unstable pair, +7.6e-4 ± 6.1e-4j here).
    let p = dimensional_example().expect("identifies");
    let s = setup(&p, NonlinearOptions::default());
    let directional = paper_loops(&p).remove(2);
    let run = NonlinearRun {
        duration_s: 200.0,
        integrator: NonlinearIntegrator::default(),
        output_step_s: 0.5,
    };
    let x0 = SVector::<f64, 7>::zeros();
    let (cmp, nl, li) =
        compare_models(&s, Some(&directional), |_| 0.0, &x0, &run, 0.0).expect("runs");
    // From rest, q reaches ~9e-4 rad/s (about n0) within 200 s in both models, and the two
    // agree to 10 % (θ is then 0.1 rad: nonlinear).
    assert!(cmp.max_linear[1] > 5e-4, "{}", cmp.max_linear[1]);
    assert!(cmp.max_difference[1] < 0.1 * cmp.max_linear[1]);
    let last = nl.states.len() - 1;
    assert!(nl.states[last][4].abs() > 1e-2 && li.states[last][4].abs() > 1e-2);
}

#[test]
fn inclination_has_no_effect_in_lvlh_axes() {
    // physics.md §4.9: with an LVLH reference and a point-mass Earth the attitude motion does
    // not see the inclination. The nonlinear runs at i = 0 and i = 30° (e = 0.2, the paper's
    // longitudinal loop) agree to the integrator's tolerance (1e-12 rad/s and rad: the orbit
    // frame differs only by a constant rotation, so only rounding separates them).
    let p = dimensional_example().expect("identifies");
    let longitudinal = paper_loops(&p).remove(0);
    let run = NonlinearRun {
        duration_s: 500.0,
        integrator: NonlinearIntegrator::default(),
        output_step_s: 1.0,
    };
    let traj = |i_deg: f64| {
        let s = NonlinearSetup {
            orbit: Orbit::paper(0.2, i_deg.to_radians()).expect("paper orbit"),
            ..setup(&p, NonlinearOptions::default())
        };
        let doublet = |t: f64| {
            if t < 1.0 {
                1.0
            } else if t < 2.0 {
                -1.0
            } else {
                0.0
            }
        };
        simulate_nonlinear(&s, Some(&longitudinal), doublet, &SVector::zeros(), &run).expect("runs")
    };
    let (a, b) = (traj(0.0), traj(30.0));
    for (x, y) in a.states.iter().zip(&b.states) {
        for k in 0..7 {
            assert!(
                (x[k] - y[k]).abs() < 1e-12,
                "state {k}: {} vs {}",
                x[k],
                y[k]
            );
        }
    }
}

//! Issue 5's performance target: ten orbits (72,256.7 s) of the nonlinear closed loop in about
//! 2 s, ≥ 50× faster than Basilisk 2.12.1's ≈ 111 s (65,000 fixed RK4 steps/s at dt = 0.01 s;
//! bench/nonlinear_basilisk.py runs the peer side by side).
//!
//! Workload: the paper's longitudinal loop (θ-feedback −29800 (s+0.498)/(s+1), 9 states) on the
//! nonlinear plant with full gravity gradient in the paper's inclined elliptical orbit
//! (e = 0.2, i = 30°), LVLH angles, doublet δe_ref, outputs every 10 s.
//! * `dop853_default`: DOP853 at rtol 1e-12, atol 1e-14 (the default; more accurate than RK4 at
//!   0.01 s, see bench/nonlinear_basilisk.py's accuracy table).
//! * `rk4_dt0.01`: the peer's method and step, for a steps-per-second comparison.
//!
//! Open loop, the case bench/nonlinear_basilisk.py runs in Basilisk: the same plant and orbit,
//! motor off (a free rotor, as Basilisk's reaction wheel at zero torque), 1e-3 rad/s initial
//! roll rate, group `nonlinear_open_loop_10_orbits`.
//!
//! Before timing, the accuracy of each method over 1000 s of the closed loop is printed against
//! DOP853 at rtol 1e-14 (max |Δθ|, |Δp|).

use criterion::{Criterion, criterion_group, criterion_main};
use design::{Compensator, Loop, SensedState};
use lti::FeedbackSign;
use model::nonlinear::{
    EulerSequence, MotorDrive, NonlinearModel, NonlinearOptions, ReferenceFrame,
};
use model::{ConsistentModel, dimensional_example};
use nalgebra::SVector;
use orbit::Orbit;
use sim::nonlinear::{NonlinearIntegrator, NonlinearRun, NonlinearSetup, simulate_nonlinear};
use std::hint::black_box;

/// Ten orbits of the paper's period, s.
const TEN_ORBITS_S: f64 = 72_256.7;

fn setup() -> (NonlinearSetup, Loop) {
    let p = dimensional_example().expect("identifies");
    let setup = NonlinearSetup {
        model: NonlinearModel::from_params(&p).expect("k > 0"),
        orbit: Orbit::paper(0.2, 30f64.to_radians()).expect("paper orbit"),
        frame: ReferenceFrame::Lvlh,
        sequence: EulerSequence::Euler321,
    };
    let plant = ConsistentModel::new(&p)
        .circular_state_space()
        .expect("finite");
    let lp = Loop::new(
        "longitudinal",
        "consistent",
        plant,
        SensedState::Theta,
        Compensator::real(-29800.0, &[-0.498], &[-1.0]).expect("valid"),
        FeedbackSign::Negative,
    )
    .expect("valid loop");
    (setup, lp)
}

fn doublet(t: f64) -> f64 {
    if t < 1.0 {
        1.0
    } else if t < 2.0 {
        -1.0
    } else {
        0.0
    }
}

/// Max |Δθ| and |Δp| of `integrator` against DOP853 at rtol 1e-14 over 1000 s.
fn accuracy(s: &NonlinearSetup, lp: &Loop, integrator: NonlinearIntegrator) -> (f64, f64) {
    let run = |integrator| NonlinearRun {
        duration_s: 1000.0,
        integrator,
        output_step_s: 1.0,
    };
    let reference = NonlinearIntegrator::Dop853 {
        rtol: 1e-14,
        atol: 1e-16,
    };
    let a =
        simulate_nonlinear(s, Some(lp), doublet, &SVector::zeros(), &run(reference)).expect("runs");
    let b = simulate_nonlinear(s, Some(lp), doublet, &SVector::zeros(), &run(integrator))
        .expect("runs");
    a.states
        .iter()
        .zip(&b.states)
        .fold((0.0, 0.0), |(t, p), (x, y)| {
            (
                f64::max(t, (x[4] - y[4]).abs()),
                f64::max(p, (x[0] - y[0]).abs()),
            )
        })
}

fn bench(c: &mut Criterion) {
    let (s, lp) = setup();
    for (name, integrator) in [
        ("dop853_default", NonlinearIntegrator::default()),
        ("rk4_dt0.01", NonlinearIntegrator::Rk4 { step_s: 0.01 }),
    ] {
        let (dt, dp) = accuracy(&s, &lp, integrator);
        println!(
            "accuracy over 1000 s, {name}: max |dtheta| = {dt:.2e} rad, max |dp| = {dp:.2e} rad/s"
        );
    }
    let open = NonlinearSetup {
        model: s.model.with_options(NonlinearOptions {
            gravity_gradient: true,
            motor: MotorDrive::Off,
        }),
        ..s.clone()
    };
    let mut x0 = SVector::zeros();
    x0[0] = 1e-3;
    let mut g = c.benchmark_group("nonlinear_open_loop_10_orbits");
    g.sample_size(10);
    for (name, integrator) in [
        ("dop853_default", NonlinearIntegrator::default()),
        ("rk4_dt0.01", NonlinearIntegrator::Rk4 { step_s: 0.01 }),
    ] {
        let run = NonlinearRun {
            duration_s: TEN_ORBITS_S,
            integrator,
            output_step_s: 10.0,
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                let traj = simulate_nonlinear(&open, None, |_| 0.0, &x0, &run).expect("runs");
                black_box(traj.stats)
            })
        });
    }
    g.finish();
    // The work of one closed-loop run, for the floor in bench/README.md.
    for (name, integrator) in [
        ("dop853_default", NonlinearIntegrator::default()),
        ("rk4_dt0.01", NonlinearIntegrator::Rk4 { step_s: 0.01 }),
    ] {
        let run = NonlinearRun {
            duration_s: TEN_ORBITS_S,
            integrator,
            output_step_s: 10.0,
        };
        let traj =
            simulate_nonlinear(&s, Some(&lp), doublet, &SVector::zeros(), &run).expect("runs");
        println!("closed loop, {name}: {:?}", traj.stats);
    }
    let mut g = c.benchmark_group("nonlinear_closed_loop_10_orbits");
    g.sample_size(10);
    for (name, integrator) in [
        ("dop853_default", NonlinearIntegrator::default()),
        ("rk4_dt0.01", NonlinearIntegrator::Rk4 { step_s: 0.01 }),
    ] {
        let run = NonlinearRun {
            duration_s: TEN_ORBITS_S,
            integrator,
            output_step_s: 10.0,
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                let traj = simulate_nonlinear(&s, Some(&lp), doublet, &SVector::zeros(), &run)
                    .expect("runs");
                black_box(traj.stats)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Accuracy of the time-varying integrators on the real workload (the paper model's lateral and
//! longitudinal loops at e = 0.2, i = 30°, 3000 s), against DOP853 at rtol 1e-13, atol 1e-20:
//! DOP853 at scipy's tolerances (rtol 1e-10, atol 1e-14; the automatic choice, with Hairer's
//! and scipy's I controller) stays within 2.5e-10 of the largest state on both loops. For
//! comparison, scipy 1.17.1 `solve_ivp` DOP853 at those tolerances on the same 3000 s
//! (bench/peers_sim.py, against the same reference; scipy at rtol 1e-13 agrees with that
//! reference to 5e-15 and 2e-14): 1.72e-10 on the longitudinal loop (ours: 1.72e-10, the same
//! steps) and 1.0e-11 on the lateral one (ours: 1.9e-12). Magnus 4 at h = 1 s matches that on the lateral loop but not on the
//! longitudinal one (undamped roll–yaw integrators accumulate its truncation error), which is
//! why it is not the automatic choice; the test pins both facts.

mod common;
use common::paper_loop;

use orbit::Orbit;
use scenario::ReferenceInput;
use sim::closed_loop::{InitialState, Integrator, RunConfig, simulate};

fn run(name: &str, integrator: Integrator) -> Vec<Vec<f64>> {
    let orbit = Orbit::paper(0.2, 30f64.to_radians()).unwrap();
    let cl = paper_loop(name, &orbit);
    let cfg = RunConfig {
        duration_s: 3000.0,
        dt_s: 1.0,
        input: ReferenceInput::Doublet {
            amplitude_v: 1.0,
            width_s: 1.0,
        },
        integrator,
        initial: InitialState::Zero,
        metrics_step_s: None,
    };
    let mut out = Vec::new();
    let info = simulate(&cl, &orbit, &cfg, |smp| out.push(smp.z[..6].to_vec())).unwrap();
    assert!(info.failure.is_none());
    out
}

fn error(run: &[Vec<f64>], reference: &[Vec<f64>]) -> f64 {
    let scale = reference
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    run.iter()
        .flatten()
        .zip(reference.iter().flatten())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / scale
}

#[test]
fn dop853_at_scipy_tolerances_is_accurate_and_magnus_only_on_damped_loops() {
    for name in ["lateral", "longitudinal"] {
        let reference = run(
            name,
            Integrator::Dop853 {
                rtol: 1e-13,
                atol: 1e-20,
            },
        );
        let magnus = run(name, Integrator::Magnus4 { step_s: 1.0 });
        let dop = run(
            name,
            Integrator::Dop853 {
                rtol: 1e-10,
                atol: 1e-14,
            },
        );
        let (em, ed) = (error(&magnus, &reference), error(&dop, &reference));
        // Measured: DOP853 1.9e-12 (lateral) and 1.72e-10 (longitudinal, scipy's error too):
        // a global error of a few rtol.
        assert!(ed < 2.5e-10, "{name}: DOP853 {ed:e}");
        if name == "lateral" {
            assert!(em < 5e-11, "{name}: Magnus {em:e}");
        } else {
            // 4th-order truncation error accumulated by the undamped integrators: 1.6e-5.
            assert!(em > 1e-7 && em < 1e-4, "{name}: Magnus {em:e}");
        }
    }
}

#[test]
fn the_periodic_hold_is_more_accurate_than_dop853_at_scipy_tolerances() {
    // The one-step transitions tabulated over the orbit's phase (closed_loop::periodic): nodes
    // by DOP853 at rtol 1e-13, degree-7 interpolation at M δ ≥ 550 (256 nodes at e = 0.2).
    // Measured 3.2e-13 on the lateral loop (DOP853 at scipy's tolerances 1.9e-12, scipy
    // 1.0e-11); the bound is the default DOP853 run's own error on each loop.
    for (name, bound) in [("lateral", 1.9e-12), ("longitudinal", 1.72e-10)] {
        let reference = run(
            name,
            Integrator::Dop853 {
                rtol: 1e-13,
                atol: 1e-20,
            },
        );
        let periodic = run(name, Integrator::Periodic);
        let ep = error(&periodic, &reference);
        eprintln!("{name}: periodic hold {ep:e}");
        assert!(ep < bound, "{name}: periodic hold {ep:e} ≥ {bound:e}");
    }
}

//! Issue 4's closed-loop workload, 10 orbits (72,256.7 s) of the paper's scenario.
//!
//! * `exact_lateral_dt0.01`: the time-invariant lateral loop (Eq. 6, circular equatorial orbit)
//!   by exact discretisation at dt = 0.01 s (7.2 million samples), samples discarded, and with
//!   the metrics of all three angles. Peer: python-control 0.10.1 `forced_response`, 10.9 s
//!   (target ≥ 100× faster); `bench/compare_sim.sh` measures both on this machine.
//!   `_metrics` is the headline path (dense recurrence in blocks, block metrics);
//!   `_metrics_modal` the same in the modal basis; `_no_sink` the per-sample dense
//!   recurrence alone.
//! * `dop853_*` / `magnus4_*`: the time-varying paper model at e = 0.2, i = 30°, output every
//!   1 s. Peer: scipy `solve_ivp` DOP853 at rtol 1e-10, atol 1e-14, 302 s (target ≥ 200×).
//!   DOP853 is the default for time-varying runs; Magnus 4 is on request (see
//!   `closed_loop::run`). Accuracy against a tight reference: `tests/closed_loop_accuracy.rs`
//!   and the comparison script.

use criterion::{Criterion, criterion_group, criterion_main};
use model::timevarying::PaperTimeVarying;
use orbit::Orbit;
use scenario::ReferenceInput;
use scenario::Scenario;
use sim::closed_loop::report::{run_exact_with_metrics, run_with_metrics};
use sim::closed_loop::{AttitudeModel, ClosedLoop, InitialState, Integrator, RunConfig, simulate};
use std::hint::black_box;

fn lateral(orbit: &Orbit) -> ClosedLoop {
    let s = Scenario::paper_default();
    let spec = s
        .loops
        .get("lateral")
        .expect("the paper scenario has a lateral loop");
    let m = PaperTimeVarying::new(
        &s.spacecraft.paper_elements,
        orbit.mean_motion_rad_s(),
        orbit.mu_km3_s2(),
    )
    .expect("valid");
    ClosedLoop::new(
        "lateral",
        AttitudeModel::Paper(m),
        spec.sensed,
        spec.compensator.clone(),
        spec.feedback,
    )
    .expect("the paper's lateral loop closes")
}

fn config(dt_s: f64, integrator: Integrator) -> RunConfig {
    RunConfig {
        duration_s: 10.0 * orbit::PAPER_PERIOD_S,
        dt_s,
        input: ReferenceInput::Doublet {
            amplitude_v: 1.0,
            width_s: 1.0,
        },
        integrator,
        initial: InitialState::Zero,
        metrics_step_s: None,
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("closed_loop_10_orbits");
    g.sample_size(10);
    let circular = Orbit::paper(0.0, 0.0).expect("valid");
    let cl = lateral(&circular);
    let cfg = config(0.01, Integrator::Exact);
    g.bench_function("exact_lateral_dt0.01_no_sink", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            simulate(&cl, &circular, &cfg, |s| acc += s.z[0]).expect("runs");
            black_box(acc)
        })
    });
    g.bench_function("exact_lateral_dt0.01_metrics", |b| {
        b.iter(|| black_box(run_with_metrics(&cl, &circular, &cfg, None, &|_| {}).expect("runs")))
    });
    let (_, basis) =
        run_exact_with_metrics(&cl, &circular, &cfg, None, &|_| {}, true).expect("runs");
    println!("exact_lateral_dt0.01_metrics_modal runs in the {basis:?} basis");
    g.bench_function("exact_lateral_dt0.01_metrics_modal", |b| {
        b.iter(|| {
            black_box(
                run_exact_with_metrics(&cl, &circular, &cfg, None, &|_| {}, true).expect("runs"),
            )
        })
    });
    let ecc = Orbit::paper(0.2, 30f64.to_radians()).expect("valid");
    let cl = lateral(&ecc);
    for (name, integ) in [
        (
            "dop853_lateral_e0.2_rtol1e-10",
            Integrator::Dop853 {
                rtol: 1e-10,
                atol: 1e-14,
            },
        ),
        (
            "magnus4_lateral_e0.2_h1s",
            Integrator::Magnus4 { step_s: 1.0 },
        ),
    ] {
        let cfg = config(1.0, integ);
        g.bench_function(name, |b| {
            b.iter(|| black_box(run_with_metrics(&cl, &ecc, &cfg, None, &|_| {}).expect("runs")))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

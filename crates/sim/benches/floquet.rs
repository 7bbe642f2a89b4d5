//! Issue 10's Floquet workloads on the paper's lateral loop (8 states: Eq. 6 plant and the
//! two-pole compensator, the stiffest loop: a pole at −25.8 1/s):
//!
//! * `monodromy_lateral_e0.2`: one Floquet analysis (transition matrices, periodic orthogonal
//!   iteration, pairing) at e = 0.2. Target < 50 ms.
//! * `chart_lateral_e0-0.5`: the stability chart over e = 0:0.5:0.005 (101 cases, rayon).
//!   Target < 5 s on 2 cores.
//!
//! Peer: `bench/floquet_scipy.py` (scipy's DOP853 on the variational equations with QR
//! re-orthonormalisation, the oracle's method) at the same accuracy, ratio printed there.

use criterion::{Criterion, criterion_group, criterion_main};
use model::timevarying::PaperTimeVarying;
use orbit::Orbit;
use scenario::Scenario;
use sim::closed_loop::{AttitudeModel, ClosedLoop};
use sim::floquet::{FloquetOptions, closed_loop_floquet, stability_chart};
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

fn bench(c: &mut Criterion) {
    let opts = FloquetOptions::default();
    let o = Orbit::paper(0.2, 0.0).expect("valid");
    let cl = lateral(&o);
    let mut g = c.benchmark_group("floquet");
    g.sample_size(10);
    g.bench_function("monodromy_lateral_e0.2", |b| {
        b.iter(|| black_box(closed_loop_floquet(&cl, &o, &opts).expect("converges")))
    });
    let orbits: Vec<Orbit> = (0..=100)
        .map(|k| Orbit::paper(k as f64 * 0.005, 0.0).expect("valid"))
        .collect();
    g.bench_function("chart_lateral_e0-0.5", |b| {
        b.iter(|| black_box(stability_chart(&cl, &orbits, &opts).expect("converges")))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Issue 4's workload: a 9-state LTV closed-loop-like model (fast constant part to 26 s⁻¹,
//! gravity-gradient-size variation on the 7225.67 s orbit) over 10 orbits (72,256.7 s).
//! Target: under 1.5 s at accuracy equal to or better than DOP853 at rtol 1e-10, atol 1e-14
//! (tests/integrate_orbit.rs checks the accuracy over one orbit).

use criterion::{Criterion, criterion_group, criterion_main};
use sim::integrate::{AdaptiveConfig, AdaptiveRk, DOP853, LtvOde, Magnus4, Output};
use std::hint::black_box;

#[allow(dead_code)]
#[path = "../tests/integrate_support/orbit_like.rs"]
mod orbit_like;
use orbit_like::{N, PERIOD_S, model, x0};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("orbit_like_10_orbits");
    g.sample_size(10);
    let t_end = 10.0 * PERIOD_S;
    g.bench_function("magnus4_h1s", |b| {
        let mut m = Magnus4::new(N);
        let mut sys = model();
        let n_steps = t_end.round() as u64;
        b.iter(|| {
            let mut x = x0();
            m.integrate(
                &mut sys,
                0.0,
                &mut x,
                t_end / n_steps as f64,
                n_steps,
                |_, _| {},
            )
            .unwrap();
            black_box(x)
        })
    });
    g.bench_function("dop853_rtol1e-10_atol1e-14", |b| {
        let mut rk = AdaptiveRk::new(DOP853, N, AdaptiveConfig::new(1e-10, 1e-14)).unwrap();
        let mut ode = LtvOde::new(model());
        b.iter(|| {
            let mut x = x0();
            let s = rk
                .integrate(&mut ode, 0.0, &mut x, t_end, Output::Ends, |_, _| {})
                .unwrap();
            black_box((x, s))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Hot paths: Kepler solve, cold and warm-started state/rates evaluation.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use orbit::{Orbit, Propagator, solve_kepler};

fn benches(c: &mut Criterion) {
    let orbit = Orbit::paper(0.2, 30f64.to_radians()).expect("paper orbit is valid");
    let period_s = orbit.period_s();
    // 1000 samples spread over one orbit (cold) and a 10 ms step (warm, like an RK4 loop).
    let times: Vec<f64> = (0..1000).map(|k| k as f64 * period_s / 1000.0).collect();

    for e in [0.2, 0.99] {
        c.bench_function(&format!("solve_kepler e={e} (1000 M over an orbit)"), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for &t in &times {
                    let m = orbit.mean_anomaly_at(t);
                    acc += solve_kepler(black_box(m), e).map_or(0.0, |s| s.eccentric_anomaly_rad);
                }
                acc
            })
        });
    }
    c.bench_function("Orbit::rates_at cold (1000 calls)", |b| {
        b.iter(|| {
            times
                .iter()
                .map(|&t| orbit.rates_at(black_box(t)).w2_rad2_s2)
                .sum::<f64>()
        })
    });
    c.bench_function("Orbit::state_at cold (1000 calls)", |b| {
        b.iter(|| {
            times
                .iter()
                .map(|&t| orbit.state_at(black_box(t)).radius_km)
                .sum::<f64>()
        })
    });
    c.bench_function("Propagator::rates_at warm, dt=10 ms (1000 calls)", |b| {
        let mut prop = Propagator::new(orbit);
        let mut t = 0.0;
        b.iter(|| {
            let mut acc = 0.0;
            for _ in 0..1000 {
                t += 0.01;
                acc += prop.rates_at(black_box(t)).w2_rad2_s2;
            }
            acc
        })
    });
    c.bench_function("Propagator::state_at warm, dt=10 ms (1000 calls)", |b| {
        let mut prop = Propagator::new(orbit);
        let mut t = 0.0;
        b.iter(|| {
            let mut acc = 0.0;
            for _ in 0..1000 {
                t += 0.01;
                acc += prop.state_at(black_box(t)).radius_km;
            }
            acc
        })
    });
}

criterion_group!(propagate, benches);
criterion_main!(propagate);

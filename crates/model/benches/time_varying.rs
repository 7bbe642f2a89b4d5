//! Hot-path cost of the time-varying model terms a simulator evaluates every step.

use criterion::{Criterion, criterion_group, criterion_main};
use model::consistent::ConsistentModel;
use model::identify::{identify_from_paper, paper_mean_motion_rad_s};
use model::paper::EQ6;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let id = identify_from_paper().expect("printed numbers identify");
    let m = ConsistentModel::new(&id.params);
    let n0 = paper_mean_motion_rad_s();
    let x = nalgebra::SVector::<f64, 7>::from_element(1e-3);
    c.bench_function("consistent A(w2, nu_dot) * x + bias", |b| {
        b.iter(|| {
            let w2 = black_box(1.2 * n0 * n0);
            m.a(w2, black_box(1.1 * n0)) * x + m.bias(w2)
        })
    });
    c.bench_function("paper time_varying(w2/n0^2, dn)", |b| {
        b.iter(|| EQ6.time_varying(black_box(1.2), black_box(1e-4)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! One tuner run per paper loop (the paper's structure, its design as seed, the paper's
//! criterion), and the longitudinal zero sweep of Figs 6–10.

use criterion::{Criterion as Bench, criterion_group, criterion_main};
use design::paper_designs::{LONGITUDINAL_SWEEP_ZEROS, paper_design};
use design::tune::evaluate::Criterion;
use design::tune::{GainSign, LoopStructure, TuneOptions, tune};
use scenario::Scenario;
use std::hint::black_box;

fn bench(c: &mut Bench) {
    let s = Scenario::paper_default();
    let mut group = c.benchmark_group("tune");
    group.sample_size(10);
    for name in ["longitudinal", "lateral", "directional"] {
        let lp = s.loop_named(name).expect("a paper loop");
        let mut structure = LoopStructure::like(lp.compensator());
        structure.gain_sign = GainSign::Both;
        let options = TuneOptions {
            seeds: vec![lp.compensator().clone()],
            ..TuneOptions::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                tune(
                    black_box(&lp),
                    &structure,
                    Criterion::NutationDamping,
                    &options,
                )
                .expect("the tuner runs on the paper's loops")
            })
        });
    }
    let lp = s.loop_named("longitudinal").expect("a paper loop");
    group.bench_function("longitudinal_zero_sweep", |b| {
        b.iter(|| paper_design(black_box(&lp), &LONGITUDINAL_SWEEP_ZEROS).expect("the sweep runs"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

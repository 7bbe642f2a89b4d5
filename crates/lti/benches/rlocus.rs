//! Complete root loci (both gain signs, all features) of the paper's three loops.
//!
//! Reference (python-control 0.10 `root_locus_map` on the same loops): 65 ms longitudinal,
//! 5.7 ms lateral (too coarse to be smooth), 1.28 s directional. Target here: < 5 ms each.

use criterion::{Criterion, criterion_group, criterion_main};
use lti::Polynomial;
use lti::rlocus::{RootLocus, RootLocusOptions};
use serde_json::Value;
use std::hint::black_box;

const ORACLE: &str = include_str!("../../../tests/oracles/rlocus_paper.json");

fn poly(v: &Value) -> Polynomial {
    Polynomial::new(
        v.as_array()
            .expect("coefficient array")
            .iter()
            .map(|x| x.as_f64().expect("number"))
            .collect(),
    )
}

fn bench(c: &mut Criterion) {
    let all: Value = serde_json::from_str(ORACLE).expect("oracle JSON parses");
    let options = RootLocusOptions::default();
    for name in ["longitudinal", "lateral", "directional"] {
        let num = poly(&all[name]["num_ascending"]);
        let den = poly(&all[name]["den_ascending"]);
        c.bench_function(&format!("rlocus_{name}"), |b| {
            b.iter(|| {
                RootLocus::compute(black_box(&num), black_box(&den), &options).expect("valid loop")
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

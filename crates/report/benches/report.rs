//! Benchmarks of the report's hot paths: the paper's root-locus figure set (16 figures, with
//! their zoom refinements and SVG) and the whole quick report (every figure, short runs).
//! The full report's wall time is printed by `dualspin report` itself.

use criterion::{Criterion, criterion_group, criterion_main};
use report::content::build::{ReportOptions, build_report};
use report::content::rlocus_set::root_locus_figures;
use scenario::Scenario;

fn benches(c: &mut Criterion) {
    let sc = Scenario::paper_default();
    c.bench_function("root-locus figure set (Figs 5-12, 17-21, 24-26)", |b| {
        b.iter(|| root_locus_figures(&sc).expect("the figure set builds"))
    });
    let mut g = c.benchmark_group("report");
    g.sample_size(10);
    g.bench_function("quick report", |b| {
        b.iter(|| {
            build_report(&sc, &ReportOptions { quick: true }, &mut |_, _, _| {})
                .expect("the quick report builds")
        })
    });
    g.finish();
}

criterion_group!(report_benches, benches);
criterion_main!(report_benches);

//! The metrics do not depend on the output step (sim::closed_loop::report, "Metric
//! resolution"): the same trajectory written every 0.01 s or every 10 s has the same peak and
//! damping time, because the metrics are taken on a grid fine enough for the fastest mode.

use scenario::{LoopId, Scenario};
use sim::{Overrides, Span, Study, StudyResult};

fn run(loop_id: LoopId, dt_s: f64) -> sim::closed_loop::report::RunReport {
    let o = Overrides {
        span: Some(Span::Seconds(500.0)),
        dt_s: Some(dt_s),
        ..Overrides::default()
    };
    let study = Study::new(&Scenario::paper_default(), loop_id, &o).unwrap();
    match study.run(None, &|_| {}).unwrap() {
        StudyResult::Linear(r) => r,
        _ => panic!("a linear study"),
    }
}

#[test]
fn peaks_and_damping_times_are_the_same_at_any_output_step() {
    for loop_id in [LoopId::Longitudinal, LoopId::Lateral] {
        let fine = run(loop_id, 0.01);
        let coarse = run(loop_id, 10.0);
        assert_eq!(coarse.samples, 51, "one row per 10 s output step");
        assert!(coarse.metrics_step_s <= 0.1, "{}", coarse.metrics_step_s);
        for (a, b) in [
            (&fine.angles.phi, &coarse.angles.phi),
            (&fine.angles.theta, &coarse.angles.theta),
            (&fine.angles.psi, &coarse.angles.psi),
        ] {
            // Both grids sample the fastest mode ≥ 21 times per period: peaks within 1.1 %
            // of the true one each, so within 2.2 % of each other.
            assert!(
                (a.peak_deg - b.peak_deg).abs() <= 0.022 * a.peak_deg.abs(),
                "{loop_id:?}: peak {} at 0.01 s, {} at 10 s",
                a.peak_deg,
                b.peak_deg
            );
            // The 2 % time is read off the same fine grids (steps 0.01 s and ≤ 0.1 s): within
            // 0.5 s (a few grid steps and one extremum of the envelope's interpolation).
            match (a.damping_time_2pct_s, b.damping_time_2pct_s) {
                (Some(x), Some(y)) => assert!((x - y).abs() <= 0.5, "{loop_id:?}: {x} vs {y}"),
                (x, y) => assert_eq!(x.is_some(), y.is_some(), "{loop_id:?}: {x:?} vs {y:?}"),
            }
        }
    }
}

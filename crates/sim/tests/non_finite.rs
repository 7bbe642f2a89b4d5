//! A run whose state overflows stops at the first non-finite sample and says so: no NaN rows,
//! no "final" value taken from an overflowed state, and the run is marked diverged.

use scenario::{LoopId, Scenario};
use sim::{Overrides, Span, Study, StudyResult};

#[test]
fn an_overflowing_exact_hold_run_stops_at_the_first_non_finite_state() {
    // The paper's r-loop keeps the real pole +4.8828e-4 1/s (docs/physics.md §5.6). Its doublet
    // response, ~1e-6 rad at first, reaches the f64 limit 1.8e308 (ln = 709.8) after about
    // (709.8 + ln 1e6) / 4.8828e-4 ≈ 1.48e6 s: 300 orbits is past it. The bracket 1.2e6–1.8e6 s
    // allows the initial amplitude to be off by a factor e^±150.
    let overrides = Overrides {
        e: Some(0.0),
        i_deg: Some(0.0),
        span: Some(Span::Orbits(300.0)),
        dt_s: Some(100.0),
        ..Overrides::default()
    };
    let study = Study::new(&Scenario::paper_default(), LoopId::Directional, &overrides).unwrap();
    let StudyResult::Linear(r) = study.run(None, &|_| {}).unwrap() else {
        panic!("a linear study");
    };
    let failure = r.failure.as_deref().expect("the run stops early");
    assert!(
        failure.starts_with("state is not finite at t = "),
        "{failure}"
    );
    let t: f64 = failure
        .trim_start_matches("state is not finite at t = ")
        .trim_end_matches(" s")
        .parse()
        .unwrap();
    assert!((1.2e6..1.8e6).contains(&t), "{t}");
    assert!(r.samples < study.samples(), "stopped before the end");
    assert!(r.diverged);
    for m in [&r.angles.phi, &r.angles.theta, &r.angles.psi] {
        assert!(m.final_deg.is_finite() && m.max_abs_deg.is_finite());
    }
}

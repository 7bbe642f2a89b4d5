//! Observed and cancelled runs (`closed_loop::simulate_while`, `Study::run_while`): a sink
//! returning `ControlFlow::Break` stops every integrator after that very sample with
//! `SimError::Cancelled` at its time, and an observer that never stops changes nothing.

use scenario::{LoopId, Scenario};
use sim::SimError;
use sim::closed_loop::{Integrator, simulate_while};
use sim::study::{IntegratorKind, Overrides, Span, Study};
use std::ops::ControlFlow;

/// One orbit of the lateral loop at 1 s output: e and the integrator chosen per case.
fn study(e: f64, i_deg: f64, integrator: IntegratorKind) -> Study {
    let o = Overrides {
        e: Some(e),
        i_deg: Some(i_deg),
        span: Some(Span::Orbits(1.0)),
        dt_s: Some(1.0),
        integrator: Some(integrator),
        ..Overrides::default()
    };
    Study::new(&Scenario::paper_default(), LoopId::Lateral, &o).expect("a valid study")
}

/// Stops after sample `stop` and returns (samples seen, the error).
fn cancel_at(s: &Study, stop: u64) -> (u64, SimError) {
    let mut seen = 0;
    let r = simulate_while(s.closed_loop(), s.orbit(), s.config(), |smp| {
        seen += 1;
        if smp.index == stop {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    (seen, r.expect_err("cancelled"))
}

#[test]
fn every_integrator_stops_at_the_sample_that_asked() {
    // exact (e = 0, i = 0: time-invariant), DOP853 and Magnus 4 (e = 0.2).
    for (e, i, kind) in [
        (0.0, 0.0, IntegratorKind::Exact),
        (0.2, 30.0, IntegratorKind::Dop853),
        (0.2, 30.0, IntegratorKind::Magnus4),
    ] {
        let s = study(e, i, kind);
        assert!(s.samples() > 7000, "{kind}: a full orbit at 1 s");
        for stop in [0, 1, 37, 500] {
            let (seen, err) = cancel_at(&s, stop);
            assert_eq!(seen, stop + 1, "{kind}: no sample after the break");
            // The output grid is k·dt exactly (dt = 1 s), so the time is the index.
            assert_eq!(err, SimError::Cancelled { t_s: stop as f64 }, "{kind}");
        }
    }
    // The exact method's blocks (16 steps computed together) stop inside a block too.
    let s = study(0.0, 0.0, IntegratorKind::Exact);
    assert!(matches!(s.config().integrator, Integrator::Exact));
    let (seen, _) = cancel_at(&s, 1234);
    assert_eq!(seen, 1235);
}

#[test]
fn an_observed_run_that_never_stops_equals_the_plain_run() {
    let s = study(0.2, 30.0, IntegratorKind::Auto);
    let plain = s.run(None, &|_| {}).expect("runs");
    let mut seen = 0u64;
    let observed = s
        .run_while(None, &mut |_| {
            seen += 1;
            ControlFlow::Continue(())
        })
        .expect("runs");
    assert_eq!(observed, plain);
    assert_eq!(seen, s.samples(), "every output sample observed once");
}

#[test]
fn a_cancelled_study_stops_early_and_says_so() {
    let s = study(0.2, 30.0, IntegratorKind::Auto);
    let total = s.samples();
    let mut seen = 0u64;
    let r = s.run_while(None, &mut |smp| {
        seen += 1;
        if smp.index * 4 >= total {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    let Err(SimError::Cancelled { t_s }) = r else {
        panic!("expected a cancelled run, got {r:?}");
    };
    // A quarter of the way: the run stopped there, not at its end.
    assert_eq!(seen, total.div_ceil(4) + 1);
    assert!((t_s - (seen - 1) as f64).abs() < 1e-9, "t = {t_s}");
    assert!(t_s < 0.26 * s.config().duration_s);
}

#[test]
fn a_nonlinear_study_cannot_be_observed() {
    let o = Overrides {
        model: Some(model::ModelId::Nonlinear),
        span: Some(Span::Seconds(10.0)),
        ..Overrides::default()
    };
    let s = Study::new(&Scenario::paper_default(), LoopId::Lateral, &o).expect("valid");
    let r = s.run_while(None, &mut |_| ControlFlow::Continue(()));
    assert!(
        matches!(r, Err(SimError::InvalidOverride { field: "model", .. })),
        "{r:?}"
    );
}

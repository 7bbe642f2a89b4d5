//! High-order compensators: the closed-loop poles come from the cascade realisation and each
//! one the loop reaches is checked to be a root of 1 + k·C0·G = 0; beyond the order the check
//! holds for, a compensator is refused.

use design::Compensator;
use design::analysis::POLE_RESIDUAL_TOL;
use scenario::Scenario;

/// The paper's lateral design with `m` extra poles at −30 (gain scaled by 30^m so the loop's
/// low-frequency gain is the paper's).
fn lateral_with_extra_poles(m: usize) -> design::Loop {
    let lp = Scenario::paper_default().loop_named("lateral").unwrap();
    let mut poles = vec![-25.9, -2.63];
    poles.extend(std::iter::repeat_n(-30.0, m));
    let c = Compensator::real(1.5e6 * 30f64.powi(m as i32), &[-4.1], &poles).unwrap();
    lp.with_compensator(c)
}

#[test]
fn every_reached_pole_of_a_high_order_design_is_a_root() {
    for m in [0, 4, 10, design::compensator::MAX_COMPENSATOR_POLES - 2] {
        let lp = lateral_with_extra_poles(m);
        let cl = lp.closed_loop_analysis().unwrap();
        assert_eq!(cl.closed_loop_poles.len(), 6 + 2 + m);
        assert!(
            cl.unverified_poles.is_empty(),
            "m = {m}: {:?}",
            cl.unverified_poles
        );
        // The check can fail: a point that is no pole has a residual of order 1.
        let off = cl.closed_loop_poles[0] + lti::Complex64::new(0.5, 0.0);
        assert!(lp.characteristic_residual(off).unwrap() > POLE_RESIDUAL_TOL);
    }
}

#[test]
fn a_compensator_beyond_the_guaranteed_order_is_refused() {
    let poles = vec![-1.0; 50];
    let err = Compensator::real(1.0, &[], &poles).unwrap_err().to_string();
    assert!(err.contains("at most"), "{err}");
}

#[test]
fn the_companion_realisation_would_have_printed_poles_that_are_not_roots() {
    // Why the cascade: with 18 extra poles the controllable-canonical compensator's last row
    // holds coefficients up to ~1e27, and its closed loop's eigenvalues miss the roots.
    let lp = lateral_with_extra_poles(18);
    let companion = lp.closed_loop().unwrap().poles().unwrap();
    let plant = lp.plant().poles().unwrap();
    let bad = companion
        .iter()
        // Away from the plant's own poles (where cancelled modes make the residual noise).
        .filter(|p| plant.iter().all(|q| (**p - q).norm() > 1e-3))
        .filter(|p| {
            lp.characteristic_residual(**p)
                .is_none_or(|r| r > POLE_RESIDUAL_TOL)
        })
        .count();
    assert!(bad > 0, "every companion pole verified");
}

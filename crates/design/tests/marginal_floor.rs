//! The marginal band of a closed loop follows its matrix: `max(1e-12, n²·ε·‖Â‖_F)` 1/s
//! (`design::analysis::marginal_tol`). A compensator scaled up (its gain by `g`, its poles by
//! `g`, so the closed-loop matrix norm grows by about `g`) leaves the plant's cancelled
//! integrator where it is — its computed real part is rounding that grows with the norm
//! (−1.2e-13, −3.2e-13 and −4.4e-12 1/s at g = 1, 1e3, 1e6) — and it is marginal at every g,
//! never "stable" or "unstable, doubling every million days" by the sign of its rounding. The
//! genuine slow instabilities (4.9e-4 1/s in the lateral loop, the directional loop's 7.4e-7
//! 1/s pair at g = 1e6) stay unstable: the band stays far below them.

use design::Compensator;
use design::analysis::{MARGINAL_TOL, PoleIssue};
use scenario::Scenario;

fn scaled(name: &str, g: f64) -> design::analysis::ClosedLoop {
    let l = Scenario::paper_default().loop_named(name).unwrap();
    let c0 = l.compensator();
    let poles = c0.poles().iter().map(|p| p * g).collect();
    let c = Compensator::new(c0.gain() * g, c0.zeros().to_vec(), poles).unwrap();
    l.with_compensator(c).closed_loop_analysis().unwrap()
}

#[test]
fn a_rounding_noise_pole_is_marginal_whatever_the_matrix_norm() {
    for g in [1.0, 1e3, 1e6] {
        let cl = scaled("lateral", g);
        assert!(cl.marginal_tol_per_s >= MARGINAL_TOL);
        // The cancelled integrator: the flagged real pole nearest the origin that is not 0.
        let noise = cl
            .flagged
            .iter()
            .filter(|f| f.pole.im == 0.0 && f.pole.re != 0.0)
            .min_by(|a, b| a.pole.re.abs().total_cmp(&b.pole.re.abs()))
            .unwrap_or_else(|| panic!("g = {g}: the integrator is flagged: {:?}", cl.flagged));
        assert!(noise.pole.re.abs() < 1e-10, "g = {g}: {}", noise.pole);
        assert_eq!(noise.issue, PoleIssue::Marginal, "g = {g}: {}", noise.pole);
        assert!(noise.pole.re.abs() <= cl.marginal_tol_per_s);
        // The gravity-gradient divergence stays unstable.
        assert!(
            cl.flagged
                .iter()
                .any(|f| f.pole.re > 4e-4 && matches!(f.issue, PoleIssue::Unstable { .. })),
            "g = {g}: {:?}",
            cl.flagged
        );
    }
    // At g = 1e6 the fixed 1e-12 band would have called the integrator stable (−4.4e-12).
    let big = scaled("lateral", 1e6);
    assert!(big.marginal_tol_per_s > 1e-9, "{}", big.marginal_tol_per_s);
}

#[test]
fn genuine_slow_instabilities_stay_unstable() {
    let paper = scaled("directional", 1.0);
    assert_eq!(paper.marginal_tol_per_s, MARGINAL_TOL);
    let slow = |cl: &design::analysis::ClosedLoop, lo: f64, hi: f64| {
        cl.flagged
            .iter()
            .filter(|f| (lo..hi).contains(&f.pole.re))
            .all(|f| matches!(f.issue, PoleIssue::Unstable { .. }))
            && cl.flagged.iter().any(|f| (lo..hi).contains(&f.pole.re))
    };
    // The paper's directional loop: +9.7e-7 1/s (8.3 days to double).
    assert!(slow(&paper, 9e-7, 1e-6), "{:?}", paper.flagged);
    let big = scaled("directional", 1e6);
    assert!(big.marginal_tol_per_s < 1e-7, "{}", big.marginal_tol_per_s);
    assert!(slow(&big, 7e-7, 8e-7), "{:?}", big.flagged);
}

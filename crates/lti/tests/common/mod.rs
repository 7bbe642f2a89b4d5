//! Checks shared by the integration tests (each test binary uses a part of them).
#![allow(dead_code)]

use lti::Complex64;
use lti::rlocus::RootLocus;

/// Greedy nearest matching: for each expected root in order, the nearest computed root not yet
/// taken, as (its index in `computed`, distance). `computed` must be at least as long.
pub fn greedy_match(computed: &[Complex64], expected: &[Complex64]) -> Vec<(usize, f64)> {
    let mut used = vec![false; computed.len()];
    expected
        .iter()
        .map(|e| {
            let (j, d) = computed
                .iter()
                .enumerate()
                .filter(|(j, _)| !used[*j])
                .map(|(j, z)| (j, (z - e).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("as many computed roots as expected, so an unused one remains");
            used[j] = true;
            (j, d)
        })
        .collect()
}

/// No step longer than the documented refinement bound, no turn above 5 degrees except at
/// breakaway gains (genuine corners) and K = 0.
pub fn assert_branches_smooth(rl: &RootLocus, step_fraction: f64) {
    let size = rl.view.size;
    let centre = rl.view.centre();
    // The documented bound: step_fraction * size within one view size of the centre, growing
    // as r^2 beyond, capped at r / 2.
    let h = |s: Complex64| {
        let r = (s - centre).norm() / size;
        (step_fraction * size * r.max(1.0).powi(2)).min((0.5 * r * size).max(step_fraction * size))
    };
    let corner: Vec<usize> = rl
        .breakaway_points
        .iter()
        .filter_map(|b| rl.gains.iter().position(|k| *k == b.gain))
        .collect();
    for b in &rl.branches {
        for k in 1..b.len() {
            let step = (b[k] - b[k - 1]).norm();
            assert!(
                step <= h(b[k]).max(h(b[k - 1])) * (1.0 + 1e-9),
                "step {step} at K = {}",
                rl.gains[k]
            );
            if k >= 2 && !corner.contains(&(k - 1)) && rl.gains[k - 1] != 0.0 {
                let d0 = b[k - 1] - b[k - 2];
                let d1 = b[k] - b[k - 1];
                if d0.norm() > 1e-10 * size && d1.norm() > 1e-10 * size {
                    let turn = (d1 / d0).arg().abs().to_degrees();
                    assert!(
                        turn <= 5.0 + 1e-9,
                        "turn {turn} deg at K = {}",
                        rl.gains[k - 1]
                    );
                }
            }
        }
    }
}

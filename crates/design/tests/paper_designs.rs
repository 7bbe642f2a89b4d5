//! The paper's designs reproduced, against tests/oracles/design_paper.json (numpy eigenvalues on
//! dense gain grids, see tests/oracles/design_paper.py), docs/physics.md §4.10's printed poles and
//! the root-locus engine's analytic breakaway gain.

use design::paper_designs::{LONGITUDINAL_SWEEP_ZEROS, paper_design, sweep_zeros_for};
use design::tune::{Stability, Verdict};
use lti::Complex64;
use lti::rlocus::{GainSign, RootLocus, RootLocusOptions};
use scenario::Scenario;
use serde_json::Value;

const ORACLE: &str = include_str!("../../../tests/oracles/design_paper.json");

fn oracle() -> Value {
    serde_json::from_str(ORACLE).expect("oracle JSON parses")
}

fn poles(v: &Value) -> Vec<Complex64> {
    v.as_array()
        .expect("pole list")
        .iter()
        .map(|p| Complex64::new(p[0].as_f64().expect("re"), p[1].as_f64().expect("im")))
        .collect()
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

/// Sorted pole sets agree pole by pole within `tol`.
fn assert_same_poles(got: &[Complex64], want: &[Complex64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    let key = |a: &Complex64, b: &Complex64| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im));
    let (mut g, mut w) = (got.to_vec(), want.to_vec());
    g.sort_by(key);
    w.sort_by(key);
    for (a, b) in g.iter().zip(&w) {
        assert!((a - b).norm() <= tol, "{a} vs {b} in {g:?} vs {w:?}");
    }
}

#[test]
fn printed_designs_match_the_oracle_poles_and_criterion() {
    let s = Scenario::paper_default();
    let o = oracle();
    for name in ["longitudinal", "lateral", "directional"] {
        let d = paper_design(&s.loop_named(name).unwrap(), &[]).unwrap();
        let want = &o["printed"][name];
        // Two eigenvalue computations of differently realised closed loops: 1e-9 covers the
        // rounding of these well-separated poles (eps·‖A_cl‖ ≈ 1e-13) with room to spare.
        assert_same_poles(
            &d.printed.closed_loop_poles,
            &poles(&want["closed_loop_poles"]),
            1e-9,
        );
        let got = d.printed.nutation_damping.unwrap();
        assert!(
            (got - f(&want["nutation_damping"])).abs() < 1e-9,
            "{name}: {got}"
        );
    }
}

#[test]
fn longitudinal_sweep_best_gains_match_the_dense_grid() {
    let s = Scenario::paper_default();
    let lp = s.loop_named("longitudinal").unwrap();
    let d = paper_design(&lp, sweep_zeros_for("longitudinal")).unwrap();
    assert_eq!(d.zero_sweep.len(), LONGITUDINAL_SWEEP_ZEROS.len());
    let o = oracle();
    for (c, want) in d
        .zero_sweep
        .iter()
        .zip(o["longitudinal_sweep"].as_array().unwrap())
    {
        assert_eq!(c.zero, f(&want["zero"]));
        assert_eq!(c.reference_gain, -29800.0);
        assert!(c.best.gain < 0.0, "K < 0 in the paper's sign");
        // The continuous optimum is at least the grid's best and above it by at most the
        // criterion's largest change between neighbouring grid points.
        let (v, vw) = (c.best.value, f(&want["value"]));
        assert!(
            v >= vw - 1e-9 && v <= vw + f(&want["max_neighbour_change"]) + 1e-9,
            "zero {}: {v} vs grid {vw}",
            c.zero
        );
        assert!(
            (c.best.gain - f(&want["gain"])).abs() <= 2.0 * f(&want["fine_step"]),
            "zero {}: K {} vs grid {}",
            c.zero,
            c.best.gain,
            f(&want["gain"])
        );
        let at_ref = c.value_at_reference_gain.unwrap();
        assert!((at_ref - f(&want["value_at_paper_gain"])).abs() < 1e-9);
        assert!(v > at_ref, "the best gain beats −29800 for zero {}", c.zero);
        assert_same_poles(
            &c.at_best.closed_loop_poles,
            &poles(&want["poles_at_best"]),
            // The grid's gain differs from ours by up to 2 fine steps (0.015 in 3e4): the
            // poles move by |dλ/dK|·ΔK ≲ 1e-5 near the near-coalescence.
            1e-4,
        );
    }
    // The chosen zero −0.498 (Eq. 4): −29800 gives ζ = 0.030974, the best gain −29830.6 gives
    // 0.031967; of the five candidates, −0.4819 is best (0.032700).
    let chosen = d.zero_sweep.last().unwrap();
    assert_eq!(chosen.zero, -0.498);
    assert!((chosen.value_at_reference_gain.unwrap() - 0.030974).abs() < 1e-6);
    assert!((chosen.best.gain + 29830.6).abs() < 0.1);
    let best = d
        .zero_sweep
        .iter()
        .max_by(|a, b| a.best.value.total_cmp(&b.best.value))
        .unwrap();
    assert_eq!(best.zero, -0.4819);
}

#[test]
fn sweep_optima_lie_on_the_damping_ray_of_their_ratio() {
    // At the best gain K*, the least damped nutation pole has ζ* = the criterion: so a branch of
    // the root locus of (s − z)/(s + 1)·G crosses the ζ* ray exactly at K* (the root-locus
    // engine's analytic ray crossings, an independent computation).
    let s = Scenario::paper_default();
    let lp = s.loop_named("longitudinal").unwrap();
    let d = paper_design(&lp, sweep_zeros_for("longitudinal")).unwrap();
    let g = lp.plant_tf().unwrap();
    for c in &d.zero_sweep {
        let (num, den) = c.at_best.compensator.unit_polynomials();
        let options = RootLocusOptions {
            sign: GainSign::Negative,
            ..RootLocusOptions::default()
        };
        let locus = RootLocus::compute(&num.mul(g.num()), &den.mul(g.den()), &options).unwrap();
        let crossings = locus.damping_ray_crossings(c.best.value).unwrap();
        let nearest = crossings
            .iter()
            .map(|p| p.gain)
            .min_by(|a, b| (a - c.best.gain).abs().total_cmp(&(b - c.best.gain).abs()))
            .unwrap();
        // Measured: 1e-15 relative at the kinked optima (zeros −0.4819, −0.521, −0.498), 1e-8
        // at the smooth ones (−0.2, −0.46), whose argmax is fixed only to ~sqrt(eps) of the
        // value's flatness (there the ray is tangent to the branch: two crossings 1e-8 apart); 1e-6
        // leaves margin, and every other crossing is a factor 4 or more away in gain.
        assert!(
            (nearest / c.best.gain - 1.0).abs() < 1e-6,
            "zero {}: crossing at {nearest}, best {}",
            c.zero,
            c.best.gain
        );
    }
}

#[test]
fn lateral_best_gain_matches_the_dense_grid() {
    let s = Scenario::paper_default();
    let d = paper_design(&s.loop_named("lateral").unwrap(), &[]).unwrap();
    let want = &oracle()["lateral_best"];
    let (v, vw) = (d.best_gain.value, f(&want["value"]));
    assert!(v >= vw - 1e-9 && v <= vw + f(&want["max_neighbour_change"]) + 1e-9);
    assert!((d.best_gain.gain - f(&want["gain"])).abs() <= 2.0 * f(&want["fine_step"]));
    assert!(v > d.printed.nutation_damping.unwrap());
}

#[test]
fn directional_best_gain_is_the_breakaway_gain() {
    let s = Scenario::paper_default();
    let lp = s.loop_named("directional").unwrap();
    let d = paper_design(&lp, &[]).unwrap();
    // ζ = 1 from the breakaway on: the plateau's smallest gain is the breakaway gain, from the
    // oracle's bisection and from the root-locus engine's analytic N D' − N' D = 0.
    assert_eq!(d.best_gain.value, 1.0);
    let want = f(&oracle()["directional_breakaway_gain"]);
    assert!(
        (d.best_gain.gain / want - 1.0).abs() < 1e-8,
        "{}",
        d.best_gain.gain
    );
    let g = lp.plant_tf().unwrap();
    let options = RootLocusOptions {
        sign: GainSign::Positive,
        ..RootLocusOptions::default()
    };
    let locus = RootLocus::compute(g.num(), g.den(), &options).unwrap();
    let nearest = locus
        .breakaway_points
        .iter()
        .map(|b| b.gain)
        .min_by(|a, b| (a - want).abs().total_cmp(&(b - want).abs()))
        .unwrap();
    assert!((nearest / want - 1.0).abs() < 1e-6, "{nearest} vs {want}");
}

#[test]
fn slow_modes_and_verdicts_follow_physics_note() {
    // docs/physics.md §4.10: θ-loop 0, 0 left; p-loop +1.17e-3 (and −2.78e-3, 0, 0); r-loop
    // −1.46e-3, 0, +9.7e-7, +4.88e-4.
    let s = Scenario::paper_default();
    let lon = paper_design(&s.loop_named("longitudinal").unwrap(), &[]).unwrap();
    assert_eq!(
        lon.printed.verdict,
        Verdict::Marginal {
            marginal: 2,
            structural: 2
        }
    );
    assert!(lon.printed.movable_modes_stable);
    let lat = paper_design(&s.loop_named("lateral").unwrap(), &[]).unwrap();
    assert_eq!(
        lat.printed.verdict,
        Verdict::Unstable {
            unstable: 1,
            structural: 0
        }
    );
    assert!(!lat.printed.movable_modes_stable);
    let slow: Vec<_> = lat.printed.slow_modes().collect();
    assert_eq!(slow.len(), 4);
    let diverging = slow
        .iter()
        .find(|m| m.stability == Stability::Unstable)
        .unwrap();
    assert!((diverging.info.pole_re - 1.1721e-3).abs() < 1e-7);
    assert!(!diverging.structural);
    // Doubling time ln 2 / 1.1721e-3 = 591 s.
    assert!((diverging.info.time_to_double_s.unwrap() - 591.4).abs() < 0.1);
    let dir = paper_design(&s.loop_named("directional").unwrap(), &[]).unwrap();
    let unstable: Vec<f64> = dir
        .printed
        .modes
        .iter()
        .filter(|m| m.stability == Stability::Unstable)
        .map(|m| m.info.pole_re)
        .collect();
    assert_eq!(unstable.len(), 2);
    assert!(unstable.iter().any(|&r| (r - 9.72e-7).abs() < 1e-9));
    assert!(unstable.iter().any(|&r| (r - 4.883e-4).abs() < 1e-7));
    // The yaw integrator is the structural mode of every loop on Eq. 6.
    assert!(dir.structural_modes.iter().any(|p| p.norm() == 0.0));
}

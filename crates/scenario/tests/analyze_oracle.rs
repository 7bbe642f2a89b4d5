//! `Scenario::analyze` on the default scenario against the independent computation of
//! tests/oracles/analyze_paper.py (python-control realisations, 60-digit mpmath eigenvalues).
//!
//! Tolerance (issue 2): 1e-6 relative for poles with |λ| > 1e-12, 1e-12 absolute for poles at
//! the origin. Poles are matched one to one by nearest distance.

use lti::Complex64;
use scenario::Scenario;
use serde_json::Value;

const ORACLE: &str = include_str!("../../../tests/oracles/analyze_paper.json");

fn oracle_list(v: &Value) -> Vec<Complex64> {
    v.as_array()
        .expect("array of [re, im]")
        .iter()
        .map(|z| Complex64::new(z[0].as_f64().unwrap(), z[1].as_f64().unwrap()))
        .collect()
}

fn assert_same_poles(what: &str, ours: &[Complex64], want: &[Complex64]) {
    assert_eq!(ours.len(), want.len(), "{what}: pole count");
    let mut used = vec![false; ours.len()];
    for w in want {
        let (i, d) = ours
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .map(|(i, z)| (i, (z - w).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a pole left to match");
        used[i] = true;
        let tol = if w.norm() > 1e-12 {
            1e-6 * w.norm()
        } else {
            1e-12
        };
        assert!(
            d <= tol,
            "{what}: oracle pole {w} vs ours {} (distance {d:e} > {tol:e})",
            ours[i]
        );
    }
}

#[test]
fn open_and_closed_loop_poles_match_the_oracle() {
    let oracle: Value = serde_json::from_str(ORACLE).unwrap();
    let a = Scenario::paper_default().analyze().unwrap();
    for model in ["paper_eq2", "paper_eq6"] {
        assert_same_poles(
            model,
            &a.models[model].eigenvalues,
            &oracle_list(&oracle["models"][model]["eigenvalues"]),
        );
    }
    for name in ["longitudinal", "lateral", "directional"] {
        let l = &a.loops[name];
        let o = &oracle["loops"][name];
        assert_same_poles(
            name,
            &l.closed.closed_loop_poles,
            &oracle_list(&o["closed_loop_poles"]),
        );
        assert_same_poles(
            &format!("{name}, other sign"),
            &l.other_sign.closed_loop_poles,
            &oracle_list(&o["closed_loop_poles_other_sign"]),
        );
    }
}

#[test]
fn verdicts_name_every_unstable_pole() {
    // docs/physics.md §4.10: the lateral loop keeps +1.17e-3, the directional loop +9.7e-7 and
    // +4.88e-4; the longitudinal loop has only its two integrators.
    let a = Scenario::paper_default().analyze().unwrap();
    let unstable = |name: &str| -> Vec<f64> {
        a.loops[name]
            .closed
            .flagged
            .iter()
            .filter(|f| matches!(f.issue, design::analysis::PoleIssue::Unstable { .. }))
            .map(|f| f.pole.re)
            .collect()
    };
    assert!(unstable("longitudinal").is_empty());
    let lat = unstable("lateral");
    assert_eq!(lat.len(), 1);
    assert!((lat[0] - 1.1721e-3).abs() < 1e-7);
    let dir = unstable("directional");
    assert_eq!(dir.len(), 2);
    assert!(dir.iter().any(|&x| (x - 9.7234e-7).abs() < 1e-10));
    assert!(dir.iter().any(|&x| (x - 4.8828e-4).abs() < 1e-8));
    for name in ["longitudinal", "lateral", "directional"] {
        let l = &a.loops[name];
        assert!(
            !l.closed.stable,
            "{name}: every paper loop keeps a marginal or unstable pole"
        );
        // The sign chosen damps nutation: every oscillatory pole strictly stable; the other
        // sign destabilises (lateral, directional) or leaves a real divergence (longitudinal).
        assert!(l.closed.min_oscillatory_damping.unwrap() > 0.0, "{name}");
        assert!(!l.other_sign.stable, "{name}");
        assert_eq!(
            l.nutation_damping_sign, l.closed.feedback,
            "{name}: the scenario's sign damps nutation"
        );
    }
    // Longitudinal integrators: invisible to θ and unreachable from δe (φ̇ = p, ψ̇ = r).
    let lon = &a.loops["longitudinal"].closed.flagged;
    assert_eq!(lon.len(), 2);
    assert!(
        lon.iter()
            .all(|f| !f.visible_to_sensor && !f.reachable_from_input)
    );
}

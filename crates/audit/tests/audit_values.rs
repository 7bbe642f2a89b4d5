//! The audit's typed values against numbers asserted independently elsewhere: the paper's
//! design gain and ζ (design_paper.json, `design` and `cli` tests), physics.md §4.10's slow
//! divergence of the p-loop and the three loops on one actuator (`scenario`, `report` tests);
//! claim ids and verdict names as the `claims` command publishes them.

use audit::loci::DESIGN_ZERO_FIGURE;
use audit::published::shared_actuator_poles;
use audit::{Assessment, Audit, AuditOptions, Verdict, compare};
use design::analysis::PoleIssue;
use scenario::{ModelId, Scenario};

/// The quick audit, computed once for all tests (it runs the tuner and orbit simulations).
fn quick() -> &'static Audit {
    static AUDIT: std::sync::OnceLock<Audit> = std::sync::OnceLock::new();
    AUDIT.get_or_init(|| {
        Audit::of(&Scenario::paper_default(), &AuditOptions { quick: true })
            .expect("the quick audit runs")
    })
}

#[test]
fn the_papers_design_gain_gives_the_printed_nutation_damping() {
    // −29800 (s+0.498)/(s+1) on Eq. 2: ζ = 0.030974 (design_paper.json, design_cli.rs).
    let lon = &quick().loci.longitudinal;
    let sw = lon
        .sweep
        .iter()
        .find(|s| s.figure == DESIGN_ZERO_FIGURE)
        .expect("the design's zero is in the sweep");
    assert_eq!(sw.zero, -0.498);
    let kd = sw
        .locus
        .design_k
        .expect("the sweep carries the design gain");
    assert_eq!(kd, -29800.0);
    let zeta = sw.locus.point(kd).unwrap().fast_modes().smallest_zeta;
    assert!((zeta - 0.030974).abs() < 1e-6, "{zeta}");
}

#[test]
fn the_p_loop_keeps_its_slow_divergence() {
    // physics.md §4.10: the lateral loop keeps +1.17e-3 1/s (analyze_cli: "UNSTABLE 0.0011721").
    let a = quick();
    let unstable: Vec<f64> = a
        .published
        .flagged
        .iter()
        .filter(|m| m.loop_name == "lateral")
        .filter(|m| matches!(m.flagged.issue, PoleIssue::Unstable { .. }))
        .map(|m| m.flagged.pole.re)
        .collect();
    assert!(
        unstable.iter().any(|re| (re - 1.1721e-3).abs() < 1e-7),
        "{unstable:?}"
    );
    // The lateral design claim is contradicted, naming that pole (quick_report.rs).
    let c = a.claims.iter().find(|c| c.id == "C9").unwrap();
    assert!(c.section.starts_with("5.2 (Eq. 8"));
    assert_eq!(c.assessment.verdict, Verdict::Contradicted);
    assert!(c.assessment.reason.as_deref().unwrap().contains("0.001172"));
}

#[test]
fn the_three_loops_on_one_actuator_match_physics_md() {
    // Moved from report's quick_report.rs: physics.md §4.10, closing all three loops at once
    // on δe is unstable, +0.76 ± 2.51j.
    let p = shared_actuator_poles(&Scenario::paper_default(), ModelId::PaperEq6).unwrap();
    let worst = p[0];
    assert!(
        (worst.re - 0.76).abs() < 0.005 && (worst.im.abs() - 2.51).abs() < 0.005,
        "{worst}"
    );
    let shared = &quick().published.shared_actuator[0];
    assert_eq!(shared.model, ModelId::PaperEq6);
    assert_eq!(shared.rightmost(), worst);
}

#[test]
fn verdicts_follow_the_stated_threshold() {
    // Moved from report's quick_report.rs: within 10 % is reproduced, beyond differs by the
    // signed percentage.
    assert_eq!(compare(60.0, 57.0, "s"), Assessment::reproduced());
    let a = compare(25.0, 15.3, "s");
    assert_eq!(a.verdict, Verdict::Differs);
    assert!(a.reason.unwrap().contains("-39 %"));
}

#[test]
fn every_claim_has_a_unique_id_and_a_reason_unless_reproduced() {
    let claims = &quick().claims;
    assert!(claims.len() >= 20, "{} claims", claims.len());
    let mut ids: Vec<&str> = claims.iter().map(|c| c.id).collect();
    ids.sort();
    let n = ids.len();
    ids.dedup();
    assert_eq!(ids.len(), n, "duplicate claim ids");
    for c in claims {
        assert!(
            c.id.starts_with('C') && c.id[1..].parse::<u32>().is_ok(),
            "{}",
            c.id
        );
        assert_eq!(
            c.assessment.reason.is_none(),
            c.assessment.verdict == Verdict::Reproduced,
            "{}",
            c.id
        );
    }
    assert_eq!(claims[0].id, "C1");
}

#[test]
fn verdict_names_serialise_as_specified() {
    let names: Vec<String> = Verdict::ALL
        .iter()
        .map(|v| serde_json::to_string(v).unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "\"reproduced\"",
            "\"differs\"",
            "\"contradicted\"",
            "\"not_measured\""
        ]
    );
    for v in Verdict::ALL {
        assert_eq!(
            serde_json::to_string(&v).unwrap(),
            format!("\"{}\"", v.name())
        );
    }
    let c = &quick().claims[0];
    let json = serde_json::to_value(c).unwrap();
    for key in [
        "id", "section", "claim", "paper", "measured", "method", "verdict", "reason",
    ] {
        assert!(json.get(key).is_some(), "{key} missing in {json}");
    }
    assert_eq!(json["verdict"], c.verdict_name());
}

/// The issue's Floquet accuracy: 1e-6 relative or 1e-10 1/s absolute, whichever is larger.
fn floquet_tol(reference: f64) -> f64 {
    (1e-6 * reference.abs()).max(1e-10)
}

/// The Floquet charts start where the eigenvalue analyses are: at e = 0 the loop is time
/// invariant and the largest real exponent is the largest real part of a closed-loop pole —
/// for the paper's loops as `analyze` computes them (design::analysis), for the re-tuned loops
/// as the tuner evaluated them (design::tune::evaluate, a different code path from the
/// simulator's closed loop the chart uses). The flights' orbit analysis has every mode.
#[test]
fn floquet_charts_start_at_the_closed_loop_poles() {
    let a = quick();
    let sc = Scenario::paper_default();
    let paper = audit::floquet::paper_loop_charts(&sc, true).expect("paper charts");
    for c in &paper {
        let poles = &a.analysis.loops[c.name.as_str()].closed.closed_loop_poles;
        let want = poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
        let got = c.points[0].max_real_exponent;
        assert!(
            (got - want).abs() <= floquet_tol(want),
            "{}: {got} vs {want}",
            c.name
        );
        assert_eq!(c.points.len(), 5, "quick: e = 0, 0.05, …, 0.2");
    }
    let tuned = audit::floquet::tuned_loop_charts(&sc, &a.corrected.tuned).expect("tuned");
    assert_eq!(tuned.len(), a.corrected.tuned.len());
    for (c, t) in tuned.iter().zip(&a.corrected.tuned) {
        let poles = &t.tuned.evaluation.closed_loop_poles;
        let want = poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
        let got = c.chart.points[0].max_real_exponent;
        assert!(
            (got - want).abs() <= floquet_tol(want),
            "{} (tuned): {got} vs {want}",
            c.chart.name
        );
        assert_eq!(c.flight_orbit.modes.len(), poles.len());
        assert_eq!(c.chart.at_max.modes.len(), poles.len());
    }
}

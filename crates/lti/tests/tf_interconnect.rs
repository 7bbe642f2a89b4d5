//! Transfer functions: zpk, gains, minreal, and identities between the transfer-function and
//! state-space interconnections (proptest): tf->ss->tf round trip, series, parallel, feedback.

use lti::{
    Complex64, FeedbackSign, LtiError, MINREAL_DEFAULT_TOL, Polynomial, StateSpace,
    TransferFunction,
};
use proptest::prelude::*;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

fn tf(num: &[f64], den: &[f64]) -> TransferFunction {
    TransferFunction::from_descending(num, den).unwrap()
}

#[test]
fn zpk_builds_the_expected_polynomials() {
    // 2 (s + 1) / ((s + 2)(s^2 + 2 s + 5)) = (2 s + 2) / (s^3 + 4 s^2 + 9 s + 10).
    let g = TransferFunction::zpk(
        &[c(-1.0, 0.0)],
        &[c(-2.0, 0.0), c(-1.0, 2.0), c(-1.0, -2.0)],
        2.0,
    )
    .unwrap();
    assert_eq!(g.num().coeffs(), &[2.0, 2.0]);
    assert_eq!(g.den().coeffs(), &[10.0, 9.0, 4.0, 1.0]);
    assert_eq!(g.zpk_gain(), 2.0);
    // DC gain 2/10.
    assert!((g.dc_gain().unwrap() - 0.2).abs() < 1e-16);
    // Unpaired complex pole: rejected.
    assert!(TransferFunction::zpk(&[], &[c(-1.0, 2.0)], 1.0).is_err());
}

#[test]
fn minreal_reports_cancellations_scale_aware() {
    // (s + 1)(s + 3) / ((s + 1 + 1e-9)(s + 2)(s + 3 + 5e-7)): the first pair is 1e-9 apart and
    // cancels at the default 1e-7; the second is 5e-7 apart, i.e. 1.7e-7 of |p| = 3: kept at
    // the default, cancelled at tol = 1e-6.
    let g = TransferFunction::zpk(
        &[c(-1.0, 0.0), c(-3.0, 0.0)],
        &[c(-1.0 - 1e-9, 0.0), c(-2.0, 0.0), c(-3.0 - 5e-7, 0.0)],
        4.0,
    )
    .unwrap();
    let (r, cancelled) = g.minreal(MINREAL_DEFAULT_TOL).unwrap();
    assert_eq!(cancelled.len(), 1);
    assert!((cancelled[0].zero - c(-1.0, 0.0)).norm() < 1e-12);
    assert!((cancelled[0].distance - 1e-9).abs() < 1e-12);
    assert_eq!(r.den().degree(), 2);
    let (r, cancelled) = g.minreal(1e-6).unwrap();
    assert_eq!(cancelled.len(), 2);
    // Left: 4 / (s + 2), same zpk gain.
    assert_eq!(r.num().degree(), 0);
    assert!((r.dc_gain().unwrap() - 2.0).abs() < 1e-6);
    // A conjugate pair cancels as a pair and the result stays real.
    let g = TransferFunction::zpk(
        &[c(-0.1, 3.0), c(-0.1, -3.0)],
        &[c(-0.1, 3.0 + 1e-9), c(-0.1, -3.0 - 1e-9), c(-5.0, 0.0)],
        1.0,
    )
    .unwrap();
    let (r, cancelled) = g.minreal(MINREAL_DEFAULT_TOL).unwrap();
    assert_eq!(cancelled.len(), 2);
    assert!((r.eval(c(0.0, 0.0)) - c(0.2, 0.0)).norm() < 1e-9);
    assert!(g.minreal(-1.0).is_err());
}

#[test]
fn feedback_and_dc_gain_closed_forms() {
    // Unity negative feedback around K / (s (s + a)): s^2 + a s + K.
    let g = tf(&[4.0], &[1.0, 2.0, 0.0]);
    assert!(matches!(
        g.dc_gain(),
        Err(LtiError::PoleAtOrigin { multiplicity: 1 })
    ));
    let one = TransferFunction::gain_only(1.0).unwrap();
    let cl = g.feedback(&one, FeedbackSign::Negative).unwrap();
    assert_eq!(cl.den().coeffs(), &[4.0, 2.0, 1.0]);
    assert_eq!(cl.dc_gain().unwrap(), 1.0);
    let p = cl.poles().unwrap();
    // -1 ± j sqrt(3).
    assert!((p[0] - c(-1.0, -(3.0f64).sqrt())).norm() < 1e-15);
}

#[test]
fn from_tf_is_controllable_canonical_and_rejects_improper() {
    // (s + 3) / (s^2 + 3 s + 2): A = [[-3, -2], [1, 0]], B = e1, C = [1, 3], D = 0.
    let ss = StateSpace::from_tf(&tf(&[1.0, 3.0], &[1.0, 3.0, 2.0])).unwrap();
    assert_eq!(ss.a().as_slice(), &[-3.0, 1.0, -2.0, 0.0]); // column-major
    assert_eq!(ss.b().as_slice(), &[1.0, 0.0]);
    assert_eq!(ss.c().as_slice(), &[1.0, 3.0]);
    assert_eq!(ss.d()[(0, 0)], 0.0);
    // Biproper: (2 s + 1)/(s + 1) = 2 - 1/(s + 1).
    let ss = StateSpace::from_tf(&tf(&[2.0, 1.0], &[1.0, 1.0])).unwrap();
    assert_eq!((ss.c()[(0, 0)], ss.d()[(0, 0)]), (-1.0, 2.0));
    assert!(matches!(
        StateSpace::from_tf(&tf(&[1.0, 0.0, 0.0], &[1.0, 1.0])),
        Err(LtiError::NotProper {
            num_degree: 2,
            den_degree: 1
        })
    ));
    // Static gain: no states.
    let ss = StateSpace::from_tf(&tf(&[3.0], &[2.0])).unwrap();
    assert_eq!((ss.n_states(), ss.d()[(0, 0)]), (0, 1.5));
}

/// A proper, well-conditioned transfer function: poles from separated bands, numerator of
/// degree <= den degree with coefficients in [-2, 2] (leading one nonzero).
fn proper_tf() -> impl Strategy<Value = TransferFunction> {
    (
        proptest::collection::vec(0.0f64..1.0, 0..=2),
        proptest::collection::vec((0.0f64..1.0, 0.1f64..0.9), 0..=2),
        proptest::collection::vec(-2.0f64..2.0, 1..=5),
        0.5f64..3.0,
    )
        .prop_filter("at least one pole", |(r, p, _, _)| {
            !r.is_empty() || !p.is_empty()
        })
        .prop_map(|(reals, pairs, num, lead)| {
            let mut poles = Vec::new();
            for (k, u) in reals.iter().enumerate() {
                poles.push(c(-(0.2 + 2.0 * k as f64 + 1.5 * u), 0.0));
            }
            for (k, (u, z)) in pairs.iter().enumerate() {
                let wn = 0.7 + 2.0 * k as f64 + 1.5 * u;
                poles.push(c(-z * wn, wn * (1.0 - z * z).sqrt()));
                poles.push(c(-z * wn, -wn * (1.0 - z * z).sqrt()));
            }
            let den = Polynomial::from_roots(&poles);
            let n = den.degree();
            let mut coeffs: Vec<f64> = num.into_iter().take(n + 1).collect();
            let last = coeffs.len() - 1;
            coeffs[last] = lead.copysign(coeffs[last] + 1e-3);
            TransferFunction::new(Polynomial::new(coeffs), den).unwrap()
        })
}

const PROBES: [(f64, f64); 5] = [
    (0.0, 0.05),
    (0.0, 0.9),
    (0.0, 4.0),
    (0.3, 1.7),
    (-0.05, 12.0),
];

fn assert_same_response(a: &TransferFunction, b: &TransferFunction, rel: f64) {
    for (re, im) in PROBES {
        let s = c(re, im);
        let (x, y) = (a.eval(s), b.eval(s));
        let scale = x.norm().max(y.norm()).max(1e-12);
        assert!(
            (x - y).norm() <= rel * scale,
            "at {s}: {x} vs {y}\n{a:?}\n{b:?}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 200,
        rng_seed: proptest::test_runner::RngSeed::Fixed(11),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn tf_ss_tf_round_trip(g in proper_tf()) {
        let back = StateSpace::from_tf(&g).unwrap().to_tf(0, 0).unwrap();
        assert_same_response(&g, &back, 1e-9);
        // Coefficients of the monic forms agree too (well-conditioned poles and zeros).
        let (g, back) = (g.normalized(), back.normalized());
        let norm: f64 = g.num().coeffs().iter().chain(g.den().coeffs()).map(|v| v.abs()).sum();
        prop_assert_eq!(g.den().degree(), back.den().degree());
        for i in 0..=g.den().degree() {
            prop_assert!((g.den().coeff(i) - back.den().coeff(i)).abs() <= 1e-10 * norm);
            prop_assert!((g.num().coeff(i) - back.num().coeff(i)).abs() <= 1e-8 * norm,
                "{:?} vs {:?}", g, back);
        }
    }

    #[test]
    fn feedback_by_tf_and_by_ss_agree(g in proper_tf(), h in proper_tf(), neg in any::<bool>()) {
        let sign = if neg { FeedbackSign::Negative } else { FeedbackSign::Positive };
        // Skip ill-posed loops (1 - s D_g D_h = 0) and nearly ill-posed ones.
        let dd = g.high_frequency_gain().unwrap() * h.high_frequency_gain().unwrap();
        prop_assume!((1.0 + sign.factor() * -dd).abs() > 1e-3);
        let by_tf = g.feedback(&h, sign).unwrap();
        let gs = StateSpace::from_tf(&g).unwrap();
        let hs = StateSpace::from_tf(&h).unwrap();
        let by_ss = gs.feedback(&hs, sign).unwrap();
        for (re, im) in PROBES {
            let s = c(re, im);
            let x = by_tf.eval(s);
            // Closed form G / (1 - s G H) at the point, independent of both code paths.
            let (gv, hv) = (g.eval(s), h.eval(s));
            let want = gv / (1.0 - sign.factor() * gv * hv);
            prop_assert!((x - want).norm() <= 1e-9 * want.norm().max(1e-9));
            let y = by_ss.to_tf(0, 0).unwrap().eval(s);
            prop_assert!((y - want).norm() <= 1e-7 * want.norm().max(1e-9),
                "at {}: ss {} vs closed form {}", s, y, want);
        }
    }

    #[test]
    fn series_and_parallel_by_tf_and_by_ss_agree(g in proper_tf(), h in proper_tf()) {
        let gs = StateSpace::from_tf(&g).unwrap();
        let hs = StateSpace::from_tf(&h).unwrap();
        let series = gs.series(&hs).unwrap().to_tf(0, 0).unwrap();
        let parallel = gs.parallel(&hs).unwrap().to_tf(0, 0).unwrap();
        for (re, im) in PROBES {
            let s = c(re, im);
            let (gv, hv) = (g.eval(s), h.eval(s));
            prop_assert!((series.eval(s) - gv * hv).norm() <= 1e-8 * (gv * hv).norm().max(1e-9));
            prop_assert!((g.series(&h).eval(s) - gv * hv).norm() <= 1e-12 * (gv * hv).norm().max(1e-9));
            let sum = gv + hv;
            prop_assert!((parallel.eval(s) - sum).norm() <= 1e-8 * (gv.norm() + hv.norm()));
            prop_assert!((g.parallel(&h).eval(s) - sum).norm() <= 1e-12 * (gv.norm() + hv.norm()));
        }
    }
}

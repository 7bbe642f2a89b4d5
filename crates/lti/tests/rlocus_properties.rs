//! Property tests of the root locus on random loops (deterministic seed): every sample is a
//! closed-loop root, branches are continuous at the documented resolution, the march
//! terminates with every branch at a zero or on an asymptote, and the features do not change
//! when N and D are scaled by a common factor.

use lti::rlocus::{GainSign, RootLocus, RootLocusOptions};
use lti::{Complex64, Polynomial};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// A real polynomial from real roots and conjugate pairs (re, im > 0), times `lead`.
fn poly(real: &[f64], pairs: &[(f64, f64)], lead: f64) -> Polynomial {
    let mut roots: Vec<Complex64> = real.iter().map(|r| Complex64::new(*r, 0.0)).collect();
    for (re, im) in pairs {
        roots.push(Complex64::new(*re, *im));
        roots.push(Complex64::new(*re, -*im));
    }
    Polynomial::from_roots(&roots).scale(lead)
}

fn arb_loop() -> impl Strategy<Value = (Polynomial, Polynomial)> {
    // Roots on a coarse grid (so that repeated poles, poles at the origin and coincident
    // pole/zero pairs occur) or anywhere in a range.
    let root = prop_oneof![(-4i32..=1).prop_map(|k| k as f64), -5.0..2.0f64];
    let pair = prop_oneof![
        ((-3i32..=0), (1i32..=3)).prop_map(|(a, b)| (a as f64, b as f64)),
        (-4.0..1.0f64, 0.2..4.0f64)
    ];
    (
        prop::collection::vec(root.clone(), 1..5),
        prop::collection::vec(pair.clone(), 0..2),
        prop::collection::vec(root, 0..2),
        prop::collection::vec(pair, 0..2),
        prop::bool::ANY,
    )
        .prop_filter("proper", |(pr, pp, zr, zp, _)| {
            zr.len() + 2 * zp.len() <= pr.len() + 2 * pp.len()
        })
        .prop_map(|(pr, pp, zr, zp, negative_lead)| {
            let lead = if negative_lead { -2.5 } else { 0.7 };
            (poly(&zr, &zp, lead), poly(&pr, &pp, 1.0))
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: RngSeed::Fixed(0x5eed_0004),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_loci_are_roots_continuous_and_complete((num, den) in arb_loop()) {
        let opts = RootLocusOptions::default();
        let rl = RootLocus::compute(&num, &den, &opts).expect("valid loop");
        prop_assert!(rl.complete);
        prop_assert!(rl.gains.windows(2).all(|w| w[0] < w[1]));
        let size = rl.view.size;
        let centre = rl.view.centre();
        let h = |s: Complex64| {
            let r = (s - centre).norm() / size;
            (opts.step_fraction * size * r.max(1.0).powi(2))
                .min((0.5 * r * size).max(opts.step_fraction * size))
        };
        for (k, gain) in rl.gains.iter().enumerate() {
            for b in &rl.branches {
                let s = b[k];
                // Backward error of a computed root: |D + K N| against the size of its terms.
                let terms: f64 = (0..=den.degree())
                    .map(|i| (den.coeff(i).abs() + (num.coeff(i) * gain).abs()) * s.norm().powi(i as i32))
                    .sum();
                let r = rl.locus_den().eval_complex(s) + rl.locus_num().eval_complex(s) * *gain;
                prop_assert!(r.norm() <= 1e-10 * terms, "residual {} at K = {}", r.norm(), gain);
                if k > 0 && !rl.breaks.contains(&k) {
                    let step = (s - b[k - 1]).norm();
                    prop_assert!(step <= h(s).max(h(b[k - 1])) * (1.0 + 1e-9), "step {} at K = {}", step, gain);
                }
                // Turns of at most max_turn_deg, except at K = 0, breakaway gains (corners), the
                // jump of a biproper loop, and segments below 1e-4 of the view (where the
                // computed copies of a triple pole, eps^(1/3) ~ 6e-6 apart, are noise).
                let corner = rl.breakaway_points.iter().any(|p| p.gain == rl.gains[k.saturating_sub(1)]);
                if k >= 2 && rl.gains[k - 1] != 0.0 && !corner && !rl.breaks.contains(&k) && !rl.breaks.contains(&(k - 1)) {
                    let d0 = b[k - 1] - b[k - 2];
                    let d1 = s - b[k - 1];
                    if d0.norm() > 1e-4 * size && d1.norm() > 1e-4 * size {
                        let turn = (d1 / d0).arg().abs().to_degrees();
                        prop_assert!(turn <= opts.max_turn_deg + 1e-9, "turn {} deg at K = {}", turn, rl.gains[k - 1]);
                    }
                }
            }
        }
    }

    #[test]
    fn features_are_invariant_under_common_scaling((num, den) in arb_loop()) {
        // Same loop with numerator and denominator scaled by the same factor: identical locus.
        let opts = RootLocusOptions { sign: GainSign::Positive, ..RootLocusOptions::default() };
        let a = RootLocus::compute(&num, &den, &opts).expect("valid loop");
        let b = RootLocus::compute(&num.scale(3.0), &den.scale(3.0), &opts).expect("valid loop");
        prop_assert_eq!(a.breakaway_points.len(), b.breakaway_points.len());
        for x in &a.breakaway_points {
            // Same set, matched by nearest point (the (re, im) order can flip on rounding).
            let y = b
                .breakaway_points
                .iter()
                .min_by(|p, q| (p.s - x.s).norm().total_cmp(&(q.s - x.s).norm()))
                .expect("same count");
            // Where four branches meet the point is a triple root of N D' - N' D, determined
            // only to eps^(1/3) ~ 6e-6 relative: allow 1e-4.
            prop_assert!((x.s - y.s).norm() <= 1e-4 * (1.0 + x.s.norm()));
            prop_assert!((x.gain - y.gain).abs() <= 1e-6 * x.gain.abs());
        }
        prop_assert_eq!(&a.asymptotes.angles_deg, &b.asymptotes.angles_deg);
        let (ca, cb) = (a.asymptotes.centroid, b.asymptotes.centroid);
        prop_assert_eq!(ca.is_some(), cb.is_some());
        if let (Some(ca), Some(cb)) = (ca, cb) {
            // The centroid comes from Vieta's sums, exact to rounding, unless a cancellation
            // removed one copy of a multiple pole, whose computed copies are sqrt(eps) ~ 1.5e-8
            // apart: allow 1e-7 of the view.
            prop_assert!((ca - cb).abs() <= 1e-7 * a.view.size);
        }
    }
}

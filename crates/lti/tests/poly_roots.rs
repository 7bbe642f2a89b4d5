//! Polynomial roots against closed forms, wide-magnitude cases, multiple roots, a 50-digit oracle
//! for the paper's Eq. 2 A-matrix, and a `from_roots(roots(p)) ≈ p` property.

use lti::{Complex64, LtiError, Polynomial};
use proptest::prelude::*;

mod common;
use common::greedy_match;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// Greedy nearest matching of `expected` to `computed`; returns the per-root distances.
fn match_distances(computed: &[Complex64], expected: &[Complex64]) -> Vec<f64> {
    assert_eq!(computed.len(), expected.len(), "root count");
    greedy_match(computed, expected)
        .into_iter()
        .map(|(_, d)| d)
        .collect()
}

fn assert_roots_rel(computed: &[Complex64], expected: &[Complex64], rel: f64) {
    for (d, e) in match_distances(computed, expected).iter().zip(expected) {
        assert!(
            *d <= rel * e.norm(),
            "root {e}: error {d:e} > {rel:e} * |root|; got {computed:?}"
        );
    }
}

fn factor(roots: &[f64]) -> Polynomial {
    roots.iter().fold(Polynomial::constant(1.0), |p, r| {
        p * Polynomial::new(vec![-r, 1.0])
    })
}

#[test]
fn quadratic_and_cubic_closed_forms() {
    // s^2 + 2 s + 5 = (s + 1)^2 + 4: roots -1 ± 2j. Conjugates are exactly symmetric.
    let r = Polynomial::new(vec![5.0, 2.0, 1.0]).roots().unwrap();
    assert_roots_rel(&r, &[c(-1.0, 2.0), c(-1.0, -2.0)], 1e-15);
    assert_eq!(r[0], r[1].conj());
    // (s-1)(s-2)(s-3) = s^3 - 6 s^2 + 11 s - 6: real roots come back exactly real.
    let r = Polynomial::new(vec![-6.0, 11.0, -6.0, 1.0])
        .roots()
        .unwrap();
    assert_roots_rel(&r, &[c(1.0, 0.0), c(2.0, 0.0), c(3.0, 0.0)], 1e-14);
    assert!(r.iter().all(|z| z.im == 0.0));
    // Sorted by real part.
    assert!(r.windows(2).all(|w| w[0].re <= w[1].re));
}

#[test]
fn roots_of_unity_degree_16() {
    // s^16 - 1: roots exp(2 pi j k / 16).
    let mut coeffs = vec![0.0; 17];
    coeffs[0] = -1.0;
    coeffs[16] = 1.0;
    let r = Polynomial::new(coeffs).roots().unwrap();
    let expected: Vec<Complex64> = (0..16)
        .map(|k| Complex64::from_polar(1.0, std::f64::consts::TAU * k as f64 / 16.0))
        .collect();
    assert_roots_rel(&r, &expected, 1e-14);
}

#[test]
fn wide_magnitude_paper_like_loop() {
    // s (s + 1e-13)(s^2 + 2e-6 s + 15)(s + 26): roots 0, -1e-13, -26, -1e-6 ± j sqrt(15 - 1e-12).
    let p = Polynomial::s()
        * Polynomial::new(vec![1e-13, 1.0])
        * Polynomial::new(vec![15.0, 2e-6, 1.0])
        * Polynomial::new(vec![26.0, 1.0]);
    let r = p.roots().unwrap();
    let wd = (15.0f64 - 1e-12).sqrt();
    assert_eq!(
        r.iter().filter(|z| **z == c(0.0, 0.0)).count(),
        1,
        "exact zero root"
    );
    let nonzero: Vec<Complex64> = r.iter().copied().filter(|z| *z != c(0.0, 0.0)).collect();
    assert_roots_rel(
        &nonzero,
        &[c(-1e-13, 0.0), c(-26.0, 0.0), c(-1e-6, wd), c(-1e-6, -wd)],
        1e-12,
    );
    // The lightly damped pair's real part (1e-6 of its modulus) is still accurate: the forward
    // error is ~eps * |root| ≈ 1e-15 absolute, i.e. ~1e-9 of the real part.
    let pair = nonzero.iter().find(|z| z.im > 0.0).unwrap();
    assert!((pair.re / -1e-6 - 1.0).abs() < 1e-8, "{pair}");
}

#[test]
fn coefficients_spanning_1e_minus_28_to_1e1() {
    // Roots -1e-13, -2e-12, -1e-5, -26, -0.1 ± j sqrt(15 - 0.01): c0 = 2e-30 * 390 ≈ 7.8e-28.
    let p = factor(&[-1e-13, -2e-12, -1e-5, -26.0]) * Polynomial::new(vec![15.0, 0.2, 1.0]);
    assert!((p.coeffs()[0] / 7.8e-28 - 1.0).abs() < 1e-12);
    let wd = (15.0f64 - 0.01).sqrt();
    let expected = [
        c(-1e-13, 0.0),
        c(-2e-12, 0.0),
        c(-1e-5, 0.0),
        c(-26.0, 0.0),
        c(-0.1, wd),
        c(-0.1, -wd),
    ];
    assert_roots_rel(&p.roots().unwrap(), &expected, 1e-12);
}

#[test]
fn paper_loop_like_roots_with_coefficients_down_to_1e_minus_30() {
    // A closed-loop set of the kind docs/physics.md §4.10 reports (r-loop and p-loop): roots from
    // 1e-13 to 26 rad/s in magnitude, both half planes, two exact zeros. The constant term of the
    // nonzero part is 26 * 14.96 * 1.46e-3 * 4.88e-4 * 9.7e-7 * 3e-8 * 1e-13 ≈ 8.1e-31.
    let roots = [
        c(-26.0, 0.0),
        c(-2.660, 2.808),
        c(-2.660, -2.808),
        c(-1.46e-3, 0.0),
        c(4.88e-4, 0.0),
        c(9.7e-7, 0.0),
        c(-3e-8, 0.0),
        c(-1e-13, 0.0),
        c(0.0, 0.0),
        c(0.0, 0.0),
    ];
    let p = Polynomial::from_roots(&roots);
    let low = p.coeffs()[2].abs();
    assert!(low > 1e-31 && low < 1e-29, "{low:e}");
    let r = p.roots().unwrap();
    assert_eq!(r.iter().filter(|z| **z == c(0.0, 0.0)).count(), 2);
    assert_roots_rel(&r, &roots, 1e-10);
}

#[test]
fn exact_zero_roots_are_exact() {
    // s^3 (s + 1)(s + 2): three exact zeros.
    let p = Polynomial::new(vec![0.0, 0.0, 0.0, 2.0, 3.0, 1.0]);
    let r = p.roots().unwrap();
    assert_eq!(r.iter().filter(|z| **z == c(0.0, 0.0)).count(), 3);
    assert_roots_rel(
        &r.into_iter()
            .filter(|z| *z != c(0.0, 0.0))
            .collect::<Vec<_>>(),
        &[c(-1.0, 0.0), c(-2.0, 0.0)],
        1e-15,
    );
}

#[test]
fn multiple_roots_reach_eps_to_the_one_over_m() {
    // A root of multiplicity m is determined only to ~eps^(1/m) relative: 1.5e-8 for m = 2,
    // 6e-6 for m = 3. The asserted bounds are those with a factor ~10 of margin.
    let double = factor(&[2.0, 2.0, -1.0]).roots().unwrap();
    assert_roots_rel(&double, &[c(2.0, 0.0), c(2.0, 0.0), c(-1.0, 0.0)], 2e-7);
    let triple = factor(&[-1.0, -1.0, -1.0]).roots().unwrap();
    assert_roots_rel(&triple, &[c(-1.0, 0.0); 3], 1e-4);
}

#[test]
fn multiple_real_roots_come_back_real() {
    // (s + 1)^2 (s + 3) and (s + 2)^3: the clusters are reported on the real axis (a polynomial
    // within the backward-error bound has real multiple roots there), not as x ± j 1e-8 pairs.
    for p in [factor(&[-1.0, -1.0, -3.0]), factor(&[-2.0, -2.0, -2.0])] {
        let r = p.roots().unwrap();
        assert!(r.iter().all(|z| z.im == 0.0), "{r:?}");
    }
    // A genuine but lightly damped pair stays complex: s^2 + 2e-9 s + 1.
    let r = Polynomial::new(vec![1.0, 2e-9, 1.0]).roots().unwrap();
    assert!((r[0].im.abs() - 1.0).abs() < 1e-15 && (r[0].re + 1e-9).abs() < 1e-20);
}

#[test]
fn degenerate_inputs() {
    assert!(matches!(
        Polynomial::zero().roots(),
        Err(LtiError::ZeroPolynomial { .. })
    ));
    assert!(matches!(
        Polynomial::new(vec![1.0, f64::NAN]).roots(),
        Err(LtiError::NotFinite { .. })
    ));
    assert!(Polynomial::constant(3.0).roots().unwrap().is_empty());
    assert_eq!(
        Polynomial::new(vec![3.0, 2.0]).roots().unwrap(),
        vec![c(-1.5, 0.0)]
    );
}

#[derive(serde::Deserialize)]
struct PolyOracle {
    charpoly_descending: Vec<f64>,
    roots_re: Vec<f64>,
    roots_im: Vec<f64>,
}

#[test]
fn paper_eq2_characteristic_polynomial_against_mpmath() {
    let o: PolyOracle =
        serde_json::from_str(include_str!("../../../tests/oracles/lti_poly.json")).unwrap();
    let p = Polynomial::from_descending(&o.charpoly_descending);
    let r = p.roots().unwrap();
    let expected: Vec<Complex64> = o
        .roots_re
        .iter()
        .zip(&o.roots_im)
        .map(|(re, im)| c(*re, *im))
        .collect();
    // Three exact zeros (columns 4-6 of A vanish), then the nutation pair and the motor root.
    assert_eq!(r.iter().filter(|z| **z == c(0.0, 0.0)).count(), 3);
    let d = match_distances(&r, &expected);
    for (di, e) in d.iter().zip(&expected) {
        // 1e-12 of the modulus, and (the brief's bound) 1e-6 of the real part, which for the
        // nutation pair is only 7e-7 of the modulus.
        assert!(*di <= 1e-12 * e.norm(), "{e}: {di:e}");
        assert!(*di <= 1e-6 * e.re.abs() || *e == c(0.0, 0.0), "{e}: {di:e}");
    }
}

fn well_conditioned_roots() -> impl Strategy<Value = Vec<Complex64>> {
    // Up to 3 real roots and 3 conjugate pairs, magnitudes 0.1..10, separated by construction
    // (each drawn from its own band), so the polynomial's roots are well conditioned.
    (
        proptest::collection::vec(0.0f64..1.0, 0..=3),
        proptest::collection::vec((0.0f64..1.0, 0.05f64..0.95), 0..=3),
    )
        .prop_filter("nonempty", |(r, p)| !r.is_empty() || !p.is_empty())
        .prop_map(|(reals, pairs)| {
            let mut out = Vec::new();
            for (k, u) in reals.iter().enumerate() {
                out.push(c(-(0.1 + 3.0 * k as f64 + 2.5 * u), 0.0));
            }
            for (k, (u, zeta)) in pairs.iter().enumerate() {
                let wn = 0.5 + 3.0 * k as f64 + 2.5 * u;
                let (re, im) = (-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
                out.push(c(re, im));
                out.push(c(re, -im));
            }
            out
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: proptest::test_runner::RngSeed::Fixed(7),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn from_roots_of_roots_is_identity(roots in well_conditioned_roots(), k in 0.1f64..10.0) {
        let p = Polynomial::from_roots(&roots).scale(k);
        let back = Polynomial::from_roots(&p.roots().unwrap()).scale(p.leading_coefficient());
        let norm: f64 = p.coeffs().iter().map(|v| v.abs()).sum();
        prop_assert_eq!(back.coeffs().len(), p.coeffs().len());
        for (a, b) in back.coeffs().iter().zip(p.coeffs()) {
            prop_assert!((a - b).abs() <= 1e-12 * norm, "{:?} vs {:?}", back, p);
        }
    }
}

#[derive(serde::Deserialize)]
struct WilkinsonOracle {
    wilkinson20_descending: Vec<f64>,
    wilkinson20_roots_re: Vec<f64>,
    wilkinson20_roots_im: Vec<f64>,
    wilkinson20_numpy_max_error: f64,
}

#[test]
fn wilkinson_20_no_worse_than_numpy() {
    // Roots of the f64-rounded coefficients of prod (s - k), k = 1..20, against their 60-digit
    // values. Their condition numbers reach 1e13, so eps-level backward error allows errors of
    // order 1e-2 here; the polishing sweeps get 0.01, numpy's companion-matrix roots 0.07.
    let o: WilkinsonOracle =
        serde_json::from_str(include_str!("../../../tests/oracles/lti_poly.json")).unwrap();
    let r = Polynomial::from_descending(&o.wilkinson20_descending)
        .roots()
        .unwrap();
    let want: Vec<Complex64> = o
        .wilkinson20_roots_re
        .iter()
        .zip(&o.wilkinson20_roots_im)
        .map(|(re, im)| c(*re, *im))
        .collect();
    let worst = match_distances(&r, &want).into_iter().fold(0.0, f64::max);
    assert!(worst < 0.03, "worst error {worst}");
    assert!(worst < o.wilkinson20_numpy_max_error, "{worst} vs numpy");
}

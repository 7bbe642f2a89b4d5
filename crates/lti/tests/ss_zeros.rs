//! Transmission zeros and controllability on textbook systems with closed-form answers, and on
//! a seeded random square MIMO system against scipy QZ on the Rosenbrock pencil
//! (tests/oracles/lti_ss.py).

use lti::{Complex64, LtiError, PBH_DEFAULT_TOL, StateSpace, TransferFunction};
use nalgebra::DMatrix;

mod common;
use common::greedy_match;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

fn assert_roots(got: &[Complex64], want: &[Complex64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    for ((_, d), w) in greedy_match(got, want).into_iter().zip(want) {
        assert!(d <= tol * w.norm().max(1.0), "{w}: {d:e}; got {got:?}");
    }
}

fn ss_of(num: &[f64], den: &[f64]) -> StateSpace {
    StateSpace::from_tf(&TransferFunction::from_descending(num, den).unwrap()).unwrap()
}

#[test]
fn siso_zeros_closed_forms() {
    // (s+2)(s+3) / ((s+1)(s+4)(s+5)) = (s^2 + 5s + 6) / (s^3 + 10 s^2 + 29 s + 20).
    let z = ss_of(&[1.0, 5.0, 6.0], &[1.0, 10.0, 29.0, 20.0])
        .zeros()
        .unwrap();
    assert_roots(&z, &[c(-2.0, 0.0), c(-3.0, 0.0)], 1e-12);
    // Non-minimum phase, relative degree 2: (s - 1) / (s + 1)^3.
    let z = ss_of(&[1.0, -1.0], &[1.0, 3.0, 3.0, 1.0]).zeros().unwrap();
    assert_roots(&z, &[c(1.0, 0.0)], 1e-12);
    // Biproper with complex zeros: (s^2 + 2 s + 5) / (s^2 + 3 s + 2): zeros -1 ± 2j.
    let z = ss_of(&[1.0, 2.0, 5.0], &[1.0, 3.0, 2.0]).zeros().unwrap();
    assert_roots(&z, &[c(-1.0, 2.0), c(-1.0, -2.0)], 1e-12);
    // Relative degree 8: no finite zeros.
    let den: Vec<f64> = [1.0, 8.0, 28.0, 56.0, 70.0, 56.0, 28.0, 8.0, 1.0].to_vec();
    assert!(ss_of(&[3.0], &den).zeros().unwrap().is_empty());
}

#[test]
fn decoupling_zero_of_an_uncontrollable_mode() {
    // A = diag(-1, -2), B = [1, 0]', C = [1, 1]: G = 1/(s+1); the uncontrollable mode -2 is
    // an input-decoupling zero of the pencil, rank drops at s = -2.
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]),
        DMatrix::from_row_slice(2, 1, &[1.0, 0.0]),
        DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    assert_roots(&sys.zeros().unwrap(), &[c(-2.0, 0.0)], 1e-14);
    assert_eq!(sys.controllability_rank().unwrap(), 1);
    assert_eq!(sys.observability_rank().unwrap(), 2);
    let modes = sys.controllability_modes(PBH_DEFAULT_TOL).unwrap();
    let bad: Vec<_> = modes.iter().filter(|m| m.deficient).collect();
    assert_eq!(bad.len(), 1);
    assert_eq!(bad[0].eigenvalue, c(-2.0, 0.0));
    // The controllable mode -1: [A + I, B] = [[0, 0, 1], [0, -1, 0]] has σ = (1, 1), ratio 1.
    let good = modes.iter().find(|m| !m.deficient).unwrap();
    assert!((good.sigma_normalized - 1.0).abs() < 1e-14);
    // to_tf keeps the cancelling pair; minreal removes it.
    let g = sys.to_tf(0, 0).unwrap();
    let (g, cancelled) = g.minreal(lti::MINREAL_DEFAULT_TOL).unwrap();
    assert_eq!(cancelled.len(), 1);
    assert_eq!(g.den().degree(), 1);
}

#[test]
fn mimo_zero_with_invertible_feedthrough() {
    // Skogestad & Postlethwaite's G(s) = 1/(s+2) [[s-1, 4], [4.5, 2(s-1)]]: det G = 2(s-4)/(s+2),
    // a single transmission zero at s = 4. Minimal realisation (by hand): G = D + C B/(s+2) with
    // D = diag(1, 2), C B = [[-3, 4], [4.5, -6]] = [1, -1.5]' [-3, 4].
    let sys = StateSpace::new(
        DMatrix::from_element(1, 1, -2.0),
        DMatrix::from_row_slice(1, 2, &[-3.0, 4.0]),
        DMatrix::from_row_slice(2, 1, &[1.0, -1.5]),
        DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]),
    )
    .unwrap();
    assert_roots(&sys.zeros().unwrap(), &[c(4.0, 0.0)], 1e-14);
}

#[derive(serde::Deserialize)]
struct Mimo {
    #[serde(rename = "A")]
    a: Vec<Vec<f64>>,
    #[serde(rename = "B")]
    b: Vec<Vec<f64>>,
    #[serde(rename = "C")]
    c: Vec<Vec<f64>>,
    #[serde(rename = "D")]
    d: Vec<Vec<f64>>,
    zeros: Vec<[f64; 2]>,
}

#[derive(serde::Deserialize)]
struct Oracle {
    mimo_example: Mimo,
}

fn mat(rows: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

#[test]
fn mimo_zeros_with_zero_feedthrough_match_qz() {
    let o: Oracle =
        serde_json::from_str(include_str!("../../../tests/oracles/lti_ss.json")).unwrap();
    let m = o.mimo_example;
    let sys = StateSpace::new(mat(&m.a), mat(&m.b), mat(&m.c), mat(&m.d)).unwrap();
    let want: Vec<Complex64> = m.zeros.iter().map(|z| c(z[0], z[1])).collect();
    assert_roots(&sys.zeros().unwrap(), &want, 1e-10);
}

#[test]
fn degenerate_and_invalid_cases() {
    // Identically zero channel: C B = C A B = 0 with C orthogonal to the reachable space.
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]),
        DMatrix::from_row_slice(2, 1, &[1.0, 0.0]),
        DMatrix::from_row_slice(1, 2, &[0.0, 1.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    assert!(matches!(sys.zeros(), Err(LtiError::SingularPencil)));
    let g = sys.to_tf(0, 0).unwrap();
    assert!(g.num().is_zero());
    assert_eq!(g.den().degree(), 2);
    // Non-square.
    let wide = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 2),
    )
    .unwrap();
    assert!(matches!(
        wide.zeros(),
        Err(LtiError::InvalidArgument { .. })
    ));
    assert!(matches!(
        wide.to_tf(2, 0),
        Err(LtiError::IndexOutOfRange { index: 2, .. })
    ));
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    /// `σ_min / σ_max` of the Rosenbrock pencil `[[A - zI, B], [C, D]]` (square).
    fn pencil_rank_gap(sys: &StateSpace, z: Complex64) -> f64 {
        let (n, m) = (sys.n_states(), sys.n_inputs());
        let p = sys.n_outputs();
        let mut pm = DMatrix::<Complex64>::zeros(n + p, n + m);
        for i in 0..n {
            for j in 0..n {
                pm[(i, j)] = c(sys.a()[(i, j)], 0.0);
            }
            pm[(i, i)] -= z;
            for j in 0..m {
                pm[(i, n + j)] = c(sys.b()[(i, j)], 0.0);
            }
        }
        for i in 0..p {
            for j in 0..n {
                pm[(n + i, j)] = c(sys.c()[(i, j)], 0.0);
            }
            for j in 0..m {
                pm[(n + i, n + j)] = c(sys.d()[(i, j)], 0.0);
            }
        }
        let s = pm.singular_values();
        let max = s.max();
        let min = s.min();
        min / max
    }

    fn system() -> impl Strategy<Value = (StateSpace, bool)> {
        (2usize..=6, 1usize..=2, any::<bool>()).prop_flat_map(|(n, m, with_d)| {
            let len = n * n + 2 * n * m + m * m;
            proptest::collection::vec(-1.0f64..1.0, len).prop_map(move |v| {
                let a = DMatrix::from_row_slice(n, n, &v[..n * n]);
                let b = DMatrix::from_row_slice(n, m, &v[n * n..n * n + n * m]);
                let cm = DMatrix::from_row_slice(m, n, &v[n * n + n * m..n * n + 2 * n * m]);
                let d = if with_d {
                    // Diagonally dominant, hence invertible.
                    DMatrix::from_row_slice(m, m, &v[n * n + 2 * n * m..])
                        + DMatrix::identity(m, m) * 3.0
                } else {
                    DMatrix::zeros(m, m)
                };
                (StateSpace::new(a, b, cm, d).unwrap(), with_d)
            })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 300,
            rng_seed: proptest::test_runner::RngSeed::Fixed(5),
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// Every computed zero makes the pencil rank deficient, and a generic system has the
        /// generic number of zeros: n with invertible D, n - m with D = 0 (C B generically
        /// invertible).
        #[test]
        fn zeros_are_pencil_rank_drops(sys_d in system()) {
            let (sys, with_d) = sys_d;
            let z = sys.zeros().unwrap();
            let expected = if with_d { sys.n_states() } else { sys.n_states() - sys.n_inputs() };
            prop_assume!(sys.n_states() >= sys.n_inputs());
            let cb = sys.c() * sys.b();
            prop_assume!(with_d || cb.determinant().abs() > 1e-3);
            prop_assert_eq!(z.len(), expected);
            for zi in &z {
                // A generic zero is simple, so the gap is at the eps * cond level.
                let gap = pencil_rank_gap(&sys, *zi);
                prop_assert!(gap < 1e-10, "zero {} gap {:e}", zi, gap);
            }
        }
    }
}

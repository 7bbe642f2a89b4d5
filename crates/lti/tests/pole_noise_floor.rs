//! `StateSpace::pole_noise_floor` bounds the rounding of the computed poles: for matrices with
//! a known spectrum (block-diagonal real Jordan form with the spans of this project's loops,
//! an exact zero, slow poles of 1e-7..1e-3 1/s, the nutation pair, a fast compensator pole and
//! a stiff one), rotated by a random orthogonal similarity (condition number 1, so every
//! eigenvalue is perfectly conditioned and the QR backward error is all there is), every
//! computed pole lies within the floor of the exact one, and the floor is at least ε·‖A‖_F.
//! (With `p(n) = n` instead of `n²` this test fails: −25.8 came out 5.7e-14 off, beyond
//! 7·ε·‖Â‖_F = 4.4e-14.)

use lti::{Complex64, StateSpace};
use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// The known spectrum as real 1×1 and 2×2 blocks: (σ, ω) is σ ± jω.
fn blocks(stiff: f64) -> Vec<(f64, f64)> {
    vec![
        (0.0, 0.0),
        (-9.7e-7, 0.0),
        (4.88e-4, 0.0),
        (-2.67e-6, 3.8686),
        (-25.8, 0.0),
        (-stiff, 0.0),
    ]
}

fn block_diagonal(b: &[(f64, f64)]) -> DMatrix<f64> {
    let n: usize = b.iter().map(|(_, w)| if *w == 0.0 { 1 } else { 2 }).sum();
    let mut d = DMatrix::zeros(n, n);
    let mut k = 0;
    for &(s, w) in b {
        d[(k, k)] = s;
        if w == 0.0 {
            k += 1;
        } else {
            d[(k + 1, k + 1)] = s;
            d[(k, k + 1)] = w;
            d[(k + 1, k)] = -w;
            k += 2;
        }
    }
    d
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: RngSeed::Fixed(0x5eed_0010),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn the_floor_bounds_the_rounding_of_every_pole(
        entries in prop::collection::vec(-1.0f64..1.0, 49),
        stiff_exp in 1.0f64..9.0,
    ) {
        let spectrum = blocks(10f64.powf(stiff_exp));
        let d = block_diagonal(&spectrum);
        let n = d.nrows();
        let q = DMatrix::from_row_slice(n, n, &entries[..n * n]).qr().q();
        let a = &q * d * q.transpose();
        let sys = StateSpace::new(a.clone(), DMatrix::zeros(n, 1), DMatrix::zeros(1, n), DMatrix::zeros(1, 1)).unwrap();
        let floor = sys.pole_noise_floor();
        prop_assert!(floor >= f64::EPSILON * a.norm());
        let mut exact: Vec<Complex64> = spectrum
            .iter()
            .flat_map(|&(s, w)| {
                if w == 0.0 { vec![Complex64::new(s, 0.0)] } else { vec![Complex64::new(s, w), Complex64::new(s, -w)] }
            })
            .collect();
        for p in sys.poles().unwrap() {
            let (k, err) = exact
                .iter()
                .enumerate()
                .map(|(k, e)| (k, (p - e).norm()))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .unwrap();
            prop_assert!(err <= floor, "pole {p}: off by {err:e}, floor {floor:e}");
            exact.remove(k);
        }
    }
}

//! State space on the paper's Eq. 2/3 plant against python-control 0.10.1 / numpy / scipy QZ
//! (tests/oracles/lti_ss.py): poles, zeros, ss->tf, the θ loop by ss and by tf, the
//! two-input closed loop, controllability/observability, damp.

use lti::{Complex64, FeedbackSign, PBH_DEFAULT_TOL, Polynomial, StateSpace, TransferFunction};
use nalgebra::DMatrix;
use serde::Deserialize;

mod common;
use common::greedy_match;

#[derive(Deserialize)]
struct DampOracle {
    poles: Vec<[f64; 2]>,
    wn: Vec<f64>,
    zeta: Vec<Option<f64>>,
}

#[derive(Deserialize)]
struct Oracle {
    #[serde(rename = "A")]
    a: Vec<Vec<f64>>,
    #[serde(rename = "B")]
    b: Vec<Vec<f64>>,
    theta_de_num_desc: Vec<f64>,
    theta_de_den_desc: Vec<f64>,
    theta_de_zeros: Vec<[f64; 2]>,
    open_loop_poles: Vec<[f64; 2]>,
    theta_loop_poles: Vec<[f64; 2]>,
    theta_loop_damp: DampOracle,
    two_input_loop_poles: Vec<[f64; 2]>,
    two_input_loop_freqs: Vec<f64>,
    two_input_loop_resp: std::collections::HashMap<String, Vec<Vec<[f64; 2]>>>,
    ctrb_rank_de: usize,
    ctrb_rank_both: usize,
    obsv_rank_theta: usize,
    pbh_ctrb_de: Vec<[f64; 3]>,
    pbh_obsv_theta: Vec<[f64; 3]>,
    p_loop_poles: Vec<[f64; 2]>,
}

fn oracle() -> Oracle {
    serde_json::from_str(include_str!("../../../tests/oracles/lti_ss.json")).unwrap()
}

fn mat(rows: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

fn cx(v: &[[f64; 2]]) -> Vec<Complex64> {
    v.iter().map(|z| Complex64::new(z[0], z[1])).collect()
}

/// All states measured (C = I), both inputs.
fn plant_all_states(o: &Oracle) -> StateSpace {
    StateSpace::new(
        mat(&o.a),
        mat(&o.b),
        DMatrix::identity(6, 6),
        DMatrix::zeros(6, 2),
    )
    .unwrap()
}

const THETA: usize = 4;
const DE: usize = 0;

/// K(s) = -29800 (s + 0.498) / (s + 1) (docs/physics.md §4.10).
fn k_theta() -> TransferFunction {
    TransferFunction::from_descending(&[-29800.0, -29800.0 * 0.498], &[1.0, 1.0]).unwrap()
}

/// Sorted-order comparison after both are sorted by (re, im): each root within
/// `rel * max(|expected|, floor)` of its oracle value. The floor handles exact zeros.
fn assert_close(got: &[Complex64], want: &[Complex64], rel: f64, floor: f64) {
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    for ((_, d), w) in greedy_match(got, want).into_iter().zip(want) {
        assert!(
            d <= rel * w.norm().max(floor),
            "{w}: error {d:e}; got {got:?}"
        );
    }
}

#[test]
fn open_loop_poles_match_numpy() {
    let o = oracle();
    let poles = plant_all_states(&o).poles().unwrap();
    assert_close(&poles, &cx(&o.open_loop_poles), 1e-9, 1e-12);
}

#[test]
fn theta_channel_zeros_match_qz() {
    let o = oracle();
    let ch = plant_all_states(&o).subsystem(&[DE], &[THETA]).unwrap();
    let z = ch.zeros().unwrap();
    // Two zeros at the origin, and the pair -1.19e-6 ± 3.86j; its real part to 1e-6 relative.
    assert_close(&z, &cx(&o.theta_de_zeros), 1e-9, 1e-12);
    let pair = z.iter().find(|z| z.im > 1.0).unwrap();
    let want = o.theta_de_zeros.iter().find(|z| z[1] > 1.0).unwrap();
    assert!((pair.re / want[0] - 1.0).abs() < 1e-6, "{pair}");
}

#[test]
fn theta_channel_tf_matches_python_control() {
    let o = oracle();
    let g = plant_all_states(&o).to_tf(DE, THETA).unwrap();
    // python-control's num has a spurious 5e-17 s^5 term (rounding in its ss2tf); we compare the
    // frequency response, which that term does not affect at these frequencies, and the
    // denominator coefficients.
    let num = Polynomial::from_descending(&o.theta_de_num_desc);
    let den = Polynomial::from_descending(&o.theta_de_den_desc);
    for w in [0.01, 0.3, 1.0, 3.0, 10.0] {
        let s = Complex64::new(0.0, w);
        let want = num.eval_complex(s) / den.eval_complex(s);
        let got = g.eval(s);
        assert!(
            (got - want).norm() <= 1e-8 * want.norm(),
            "w={w}: {got} vs {want}"
        );
    }
    let gd = g.den().coeffs();
    for (a, b) in gd.iter().zip(den.coeffs()) {
        assert!(
            (a - b).abs() <= 1e-12 * 15.0,
            "{gd:?} vs {:?}",
            den.coeffs()
        );
    }
    assert_eq!(g.num().degree(), 4, "relative degree 2");
}

#[test]
fn theta_loop_poles_by_state_space() {
    let o = oracle();
    let cl = plant_all_states(&o)
        .feedback_channel_tf(&k_theta(), DE, THETA, FeedbackSign::Negative)
        .unwrap();
    assert_eq!((cl.n_states(), cl.n_inputs(), cl.n_outputs()), (7, 2, 6));
    let poles = cl.poles().unwrap();
    assert_close(&poles, &cx(&o.theta_loop_poles), 1e-6, 1e-9);
    assert_close(&poles, &cx(&o.two_input_loop_poles), 1e-6, 1e-9);
    // docs/physics.md §4.10 printed values (4-5 significant figures).
    let printed = [
        Complex64::new(-0.5063, 0.0),
        Complex64::new(-0.1265, 3.8336),
        Complex64::new(-0.1265, -3.8336),
        Complex64::new(-0.1208, 3.8977),
        Complex64::new(-0.1208, -3.8977),
        Complex64::new(0.0, 0.0),
        Complex64::new(0.0, 0.0),
    ];
    assert_close(&poles, &printed, 2e-4, 1e-9);
}

#[test]
fn theta_loop_poles_by_transfer_function() {
    let o = oracle();
    let g = plant_all_states(&o).to_tf(DE, THETA).unwrap();
    let cl = g.feedback(&k_theta(), FeedbackSign::Negative).unwrap();
    assert_close(&cl.poles().unwrap(), &cx(&o.theta_loop_poles), 1e-6, 1e-9);
}

#[test]
fn two_input_closed_loop_frequency_response() {
    let o = oracle();
    let cl = plant_all_states(&o)
        .feedback_channel_tf(&k_theta(), DE, THETA, FeedbackSign::Negative)
        .unwrap();
    for w in &o.two_input_loop_freqs {
        let want = o
            .two_input_loop_resp
            .iter()
            .find(|(k, _)| k.parse::<f64>().ok() == Some(*w))
            .unwrap()
            .1;
        for (out, row) in want.iter().enumerate() {
            for (inp, h) in row.iter().enumerate() {
                let want = Complex64::new(h[0], h[1]);
                let got = cl.to_tf(inp, out).unwrap().freq_response(*w);
                assert!(
                    (got - want).norm() <= 1e-6 * want.norm().max(1e-12),
                    "w={w} y{out}/u{inp}: {got} vs {want}"
                );
                // Directly from the state space, without going through a transfer function.
                let direct = cl.freq_response(*w).unwrap()[(out, inp)];
                assert!(
                    (direct - want).norm() <= 1e-9 * want.norm().max(1e-12),
                    "w={w} y{out}/u{inp}: {direct} vs {want}"
                );
            }
        }
    }
}

#[test]
fn controllability_and_observability_ranks() {
    let o = oracle();
    let plant = plant_all_states(&o);
    let de = plant.subsystem(&[DE], &[THETA]).unwrap();
    assert_eq!(de.controllability_rank().unwrap(), o.ctrb_rank_de);
    assert_eq!(plant.controllability_rank().unwrap(), o.ctrb_rank_both);
    assert_eq!(de.observability_rank().unwrap(), o.obsv_rank_theta);
}

#[test]
fn pbh_per_mode_identifies_the_uncontrollable_integrators() {
    let o = oracle();
    let de = plant_all_states(&o).subsystem(&[DE], &[THETA]).unwrap();
    for (modes, want) in [
        (
            de.controllability_modes(PBH_DEFAULT_TOL).unwrap(),
            &o.pbh_ctrb_de,
        ),
        (
            de.observability_modes(PBH_DEFAULT_TOL).unwrap(),
            &o.pbh_obsv_theta,
        ),
    ] {
        assert_eq!(modes.len(), want.len());
        let mut got = modes.clone();
        got.sort_by(|a, b| {
            a.eigenvalue
                .re
                .total_cmp(&b.eigenvalue.re)
                .then(a.eigenvalue.im.total_cmp(&b.eigenvalue.im))
        });
        for (g, w) in got.iter().zip(want.iter()) {
            let oracle_deficient = w[2] <= PBH_DEFAULT_TOL;
            assert_eq!(g.deficient, oracle_deficient, "{g:?} vs {w:?}");
            if !oracle_deficient {
                assert!(
                    (g.sigma_normalized / w[2] - 1.0).abs() < 1e-6,
                    "{g:?} vs {w:?}"
                );
            }
        }
        // The three zero eigenvalues (integrators φ, θ, ψ) are the deficient ones.
        assert_eq!(got.iter().filter(|m| m.deficient).count(), 3);
        assert!(
            got.iter()
                .filter(|m| m.deficient)
                .all(|m| m.eigenvalue.norm() < 1e-12)
        );
    }
}

#[test]
fn damp_of_theta_loop_matches_python_control() {
    let o = oracle();
    let cl = plant_all_states(&o)
        .feedback_channel_tf(&k_theta(), DE, THETA, FeedbackSign::Negative)
        .unwrap();
    let d = cl.damp().unwrap();
    let want = &o.theta_loop_damp;
    assert_eq!(d.modes.len(), want.poles.len());
    for m in &d.modes {
        let p = Complex64::new(m.pole_re, m.pole_im);
        let k = want
            .poles
            .iter()
            .enumerate()
            .min_by(|a, b| {
                let da = (Complex64::new(a.1[0], a.1[1]) - p).norm();
                let db = (Complex64::new(b.1[0], b.1[1]) - p).norm();
                da.total_cmp(&db)
            })
            .unwrap()
            .0;
        assert!((m.wn_rad_s - want.wn[k]).abs() <= 1e-6 * want.wn[k].max(1e-9));
        match (m.zeta, want.zeta[k]) {
            (Some(z), Some(w)) => assert!((z - w).abs() <= 1e-6 * w.abs(), "{z} vs {w}"),
            // python-control gives NaN at the origin; we give None. The pole may come out as
            // a tiny nonzero number from the eigenvalue solver, in which case ζ exists.
            (_, None) => assert!(m.wn_rad_s < 1e-9),
            (None, Some(w)) => panic!("missing ζ, oracle {w}"),
        }
    }
    let json = serde_json::to_string(&d).unwrap();
    assert!(json.contains("wn_rad_s"));
}

#[test]
fn positive_feedback_channel_equals_negative_with_negated_compensator() {
    let o = oracle();
    let plant = plant_all_states(&o);
    let neg = plant
        .feedback_channel_tf(&k_theta(), DE, THETA, FeedbackSign::Negative)
        .unwrap();
    let pos = plant
        .feedback_channel_tf(&k_theta().negate(), DE, THETA, FeedbackSign::Positive)
        .unwrap();
    assert_eq!(neg.a(), pos.a());
    // The δn input passes through: its channel to θ differs from the open loop only through
    // the loop, and at high frequency both tend to the open-loop 1/s of θ' = q + δn.
    let w = 1e4;
    let open = plant.to_tf(1, THETA).unwrap().freq_response(w);
    let closed = neg.to_tf(1, THETA).unwrap().freq_response(w);
    assert!((closed - open).norm() < 1e-6 * open.norm());
    assert!((open - Complex64::new(0.0, -1.0 / w)).norm() < 1e-6 * open.norm());
    // Bad indices are errors, not panics.
    assert!(
        plant
            .feedback_channel_tf(&k_theta(), 2, THETA, FeedbackSign::Negative)
            .is_err()
    );
    assert!(
        plant
            .feedback_channel_tf(&k_theta(), DE, 6, FeedbackSign::Negative)
            .is_err()
    );
}

#[test]
fn p_loop_with_positive_feedback() {
    // docs/physics.md §4.10: δe = +1.5e6 (s + 4.1)/((s + 25.9)(s + 2.63)) p damps nutation. With
    // this A (no gravity-gradient terms) the slow poles differ from docs/physics.md's; the fast
    // ones match its printed −25.76, −2.242, −0.2618 ± 3.2513j.
    let o = oracle();
    let k = TransferFunction::zpk(
        &[Complex64::new(-4.1, 0.0)],
        &[Complex64::new(-25.9, 0.0), Complex64::new(-2.63, 0.0)],
        1.5e6,
    )
    .unwrap();
    let cl = plant_all_states(&o)
        .feedback_channel_tf(&k, DE, 0, FeedbackSign::Positive)
        .unwrap();
    let poles = cl.poles().unwrap();
    assert_close(&poles, &cx(&o.p_loop_poles), 1e-6, 1e-9);
    for printed in [
        Complex64::new(-25.76, 0.0),
        Complex64::new(-2.242, 0.0),
        Complex64::new(-0.2618, 3.2513),
    ] {
        assert!(
            poles
                .iter()
                .any(|p| (p - printed).norm() < 2e-4 * printed.norm()),
            "{printed} not in {poles:?}"
        );
    }
}

#[test]
fn minreal_of_theta_channel_removes_the_unobservable_integrators() {
    // θ/δe has zeros {0, 0, -1.19e-6 ± 3.860j} and poles {0, 0, 0, -9.67e-4,
    // -2.67e-6 ± 3.869j}: the φ and ψ integrators cancel (the pencil gives the zeros as 0 and
    // 1e-38, the poles as exact zeros, see linalg::isolate); the nutation
    // pair does not (8.4e-3 apart, far above 1e-7 * 3.87).
    let o = oracle();
    let g = plant_all_states(&o).to_tf(DE, THETA).unwrap();
    let (r, cancelled) = g.minreal(lti::MINREAL_DEFAULT_TOL).unwrap();
    assert_eq!(cancelled.len(), 2);
    assert!(
        cancelled
            .iter()
            .all(|c| c.distance < 1e-30 && c.pole.norm() == 0.0)
    );
    assert_eq!((r.num().degree(), r.den().degree()), (2, 4));
    for w in [0.1, 1.0, 10.0] {
        let (a, b) = (g.freq_response(w), r.freq_response(w));
        assert!((a - b).norm() <= 1e-9 * a.norm());
    }
}

//! End to end: the paper's loops built with `StateSpace::to_tf` from Eq. 2 / Eq. 6 and Eq. 3
//! (whose zero-pole-gain form leaves noise such as a 1e-41 coefficient where the exact
//! polynomials have integrator factors), then the root locus. The near-cancellation handling
//! must absorb that noise: closed-loop poles at the design gains against
//! tests/oracles/rlocus_paper.json (exact rational polynomials, 60-digit roots).

use lti::rlocus::{RootLocus, RootLocusOptions};
use lti::{Complex64, Polynomial, StateSpace};
use nalgebra::DMatrix;
use serde_json::Value;

mod common;
use common::greedy_match;

const ORACLE: &str = include_str!("../../../tests/oracles/rlocus_paper.json");

/// Eq. 2 (`gravity_gradient = false`) or Eq. 6; states [p q r phi theta psi], input delta_e.
fn plant(gravity_gradient: bool) -> StateSpace {
    let mut a = DMatrix::from_row_slice(
        6,
        6,
        &[
            0.0, 0.0, 3.7113, 0.0, 0.0, 0.0, //
            0.49773, -9.7138e-4, -3.4402e-5, 0.0, 0.0, 0.0, //
            -4.0326, 3.3636e-5, -1.1912e-6, 0.0, 0.0, 0.0, //
            1.0, 0.0, 0.0, 0.0, 0.0, 0.0, //
            0.0, 1.0, 0.0, 0.0, 0.0, 0.0, //
            0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
        ],
    );
    if gravity_gradient {
        a[(0, 3)] = -6.1872e-7;
        a[(1, 4)] = 7.2937e-7;
        a[(2, 4)] = -1.3422e-7;
    }
    let b = DMatrix::from_row_slice(6, 1, &[0.0, -5.1218e-4, 1.7735e-5, 0.0, 0.0, 0.0]);
    StateSpace::new(a, b, DMatrix::identity(6, 6), DMatrix::zeros(6, 1)).expect("consistent shapes")
}

fn oracle_poles(name: &str) -> Vec<Complex64> {
    let all: Value = serde_json::from_str(ORACLE).expect("oracle JSON parses");
    all[name]["closed_loop_poles"]
        .as_array()
        .expect("poles")
        .iter()
        .map(|v| Complex64::new(v[0].as_f64().expect("re"), v[1].as_f64().expect("im")))
        .collect()
}

#[test]
fn paper_loops_from_state_space() {
    struct Loop {
        name: &'static str,
        eq6: bool,
        output: usize,
        c0_num: Vec<f64>,
        c0_den: Vec<f64>,
        gain: f64,
    }
    let loops = [
        Loop {
            name: "longitudinal",
            eq6: false,
            output: 4,
            c0_num: vec![0.498, 1.0],
            c0_den: vec![1.0, 1.0],
            gain: -29800.0,
        },
        Loop {
            name: "lateral",
            eq6: true,
            output: 0,
            c0_num: vec![4.1, 1.0],
            c0_den: vec![25.9 * 2.63, 25.9 + 2.63, 1.0],
            gain: -1.5e6,
        },
        Loop {
            name: "directional",
            eq6: true,
            output: 2,
            c0_num: vec![1.0],
            c0_den: vec![1.0],
            gain: 3e5,
        },
    ];
    for Loop {
        name,
        eq6: gg,
        output: out,
        c0_num: c0n,
        c0_den: c0d,
        gain: k,
    } in loops
    {
        let g = plant(gg).to_tf(0, out).expect("valid channel");
        let num = Polynomial::new(c0n) * g.num();
        let den = Polynomial::new(c0d) * g.den();
        let rl = RootLocus::compute(&num, &den, &RootLocusOptions::default()).expect("valid loop");
        assert!(rl.complete, "{name}");
        assert!(
            !rl.near_cancellations.is_empty(),
            "{name}: the integrators cancel"
        );
        let got = rl.closed_loop_poles(k).expect("finite gain");
        let want = oracle_poles(name);
        assert_eq!(got.len(), want.len(), "{name}");
        // Greedy matching; 1e-9 relative (floor 1e-12 absolute for the poles at or within 1e-13
        // of the origin): the state-space route rounds differently from the exact polynomials,
        // and the root cluster near the origin has condition numbers ~1e5.
        for ((j, d), w) in greedy_match(&got, &want).into_iter().zip(&want) {
            assert!(d <= 1e-9 * w.norm() + 1e-12, "{name}: {w} vs {}", got[j]);
        }
    }
}

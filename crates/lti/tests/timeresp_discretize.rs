//! Exact discretisation and responses against closed forms.

use lti::StateSpace;
use lti::timeresp::{
    Breakpoint, Discretized, TimeGrid, doublet_response, impulse_response, lsim, step_response,
};
use nalgebra::DMatrix;
use proptest::prelude::*;

fn first_order(a: f64) -> StateSpace {
    // 1/(s + a): x' = -a x + u, y = x.
    StateSpace::new(
        DMatrix::from_element(1, 1, -a),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
    )
    .expect("1x1 matrices agree")
}

fn oscillator(wn: f64, zeta: f64) -> StateSpace {
    // wn^2/(s^2 + 2 zeta wn s + wn^2) in companion form, y = x1.
    StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -wn * wn, -2.0 * zeta * wn]),
        DMatrix::from_row_slice(2, 1, &[0.0, wn * wn]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .expect("companion form dimensions agree")
}

/// Unit step of the underdamped second-order system (Ogata, Modern Control Eng., eq. 5-21).
fn oscillator_step(wn: f64, zeta: f64, t: f64) -> f64 {
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let beta = (1.0 - zeta * zeta).sqrt();
    1.0 - (-zeta * wn * t).exp() * ((wd * t).cos() + zeta / beta * (wd * t).sin())
}

// Tolerance 1e-13: the exact recurrence carries only rounding of the exponential (Al-Mohy-
// Higham: backward error ~ u‖M‖) accumulated over a few hundred steps of a contraction.
const EXACT: f64 = 1e-13;

#[test]
fn first_order_hold_matrices_match_closed_form() {
    let (a, h) = (0.7, 0.25);
    let d = Discretized::new(&first_order(a), h).unwrap();
    let phi = (-a * h).exp();
    let gamma0 = (1.0 - phi) / a;
    // Γ1 = (1/h) ∫0^h e^{-a(h-τ)} τ dτ = 1/a − (1 − e^{-ah})/(a² h).
    let gamma1 = 1.0 / a - (1.0 - phi) / (a * a * h);
    assert!((d.phi()[(0, 0)] - phi).abs() < 1e-15);
    assert!((d.gamma0()[(0, 0)] - gamma0).abs() < 1e-15);
    assert!((d.gamma1()[(0, 0)] - gamma1).abs() < 1e-15);
}

#[test]
fn ramp_input_is_exact_with_first_order_hold() {
    // x' = -a x + t from 0: x = t/a - 1/a² + e^{-at}/a².
    let a = 1.3;
    let h = 0.2;
    let n = 101;
    let u = DMatrix::from_fn(n, 1, |k, _| k as f64 * h);
    let r = lsim(&first_order(a), &u, h, &[0.0]).unwrap();
    for (k, t) in r.t_s.iter().enumerate() {
        let exact = t / a - 1.0 / (a * a) + (-a * t).exp() / (a * a);
        assert!((r.y[(k, 0)] - exact).abs() < EXACT, "t={t}");
    }
}

#[test]
fn impulse_of_first_order_is_exponential() {
    let a = 2.5;
    let grid = TimeGrid::until(4.0, 0.05).unwrap();
    let r = impulse_response(&first_order(a), 0, &grid).unwrap();
    assert_eq!(r.t_s.len(), 81);
    for (k, t) in r.t_s.iter().enumerate() {
        assert!((r.y[(k, 0)] - (-a * t).exp()).abs() < EXACT, "t={t}");
    }
}

#[test]
fn step_of_damped_oscillator_matches_closed_form() {
    let (wn, zeta) = (2.0, 0.3);
    let grid = TimeGrid::until(20.0, 0.01).unwrap();
    let r = step_response(&oscillator(wn, zeta), 0, &grid).unwrap();
    for (k, t) in r.t_s.iter().enumerate() {
        assert!(
            (r.y[(k, 0)] - oscillator_step(wn, zeta, *t)).abs() < 1e-12,
            "t={t}"
        );
    }
}

#[test]
fn doublet_is_exact_off_grid() {
    // Doublet of width 0.37 s on a 0.1 s grid: both switches fall inside steps.
    // By superposition y = A[s(t) − 2 s(t−w) + s(t−2w)], s the unit step response.
    let (wn, zeta, amp, w) = (2.0, 0.3, 1.5, 0.37);
    let s = |t: f64| {
        if t < 0.0 {
            0.0
        } else {
            oscillator_step(wn, zeta, t)
        }
    };
    let grid = TimeGrid::until(8.0, 0.1).unwrap();
    let r = doublet_response(&oscillator(wn, zeta), 0, amp, w, &grid).unwrap();
    for (k, t) in r.t_s.iter().enumerate() {
        let exact = amp * (s(*t) - 2.0 * s(t - w) + s(t - 2.0 * w));
        assert!((r.y[(k, 0)] - exact).abs() < 1e-12, "t={t}");
    }
}

#[test]
fn doublet_on_grid_switches_at_grid_points() {
    let (wn, zeta, amp, w) = (2.0, 0.3, -0.5, 0.3);
    let s = |t: f64| {
        if t < 0.0 {
            0.0
        } else {
            oscillator_step(wn, zeta, t)
        }
    };
    let grid = TimeGrid::until(5.0, 0.1).unwrap();
    let r = doublet_response(&oscillator(wn, zeta), 0, amp, w, &grid).unwrap();
    for (k, t) in r.t_s.iter().enumerate() {
        let exact = amp * (s(*t) - 2.0 * s(t - w) + s(t - 2.0 * w));
        assert!((r.y[(k, 0)] - exact).abs() < 1e-12, "t={t}");
    }
}

#[test]
fn step_output_starts_at_feedthrough() {
    let sys = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 0.25),
    )
    .unwrap();
    let r = step_response(&sys, 0, &TimeGrid::new(0.1, 3).unwrap()).unwrap();
    assert_eq!(r.y[(0, 0)], 0.25);
    assert!((r.y[(2, 0)] - (0.25 + 1.0 - (-0.2f64).exp())).abs() < EXACT);
}

#[test]
fn streaming_matches_collected_and_rejects_bad_arguments() {
    let sys = oscillator(1.0, 0.1);
    let grid = TimeGrid::until(2.0, 0.1).unwrap();
    let collected = step_response(&sys, 0, &grid).unwrap();
    let mut n = 0;
    lti::timeresp::step_stream(&sys, 0, &grid, |t, x, y| {
        assert_eq!(t, collected.t_s[n]);
        assert_eq!(x[1], collected.x[(n, 1)]);
        assert_eq!(y[0], collected.y[(n, 0)]);
        n += 1;
    })
    .unwrap();
    assert_eq!(n, grid.n_samples());
    assert!(step_response(&sys, 1, &grid).is_err());
    assert!(TimeGrid::new(0.0, 3).is_err());
    assert!(TimeGrid::new(f64::NAN, 3).is_err());
    assert!(TimeGrid::new(0.1, 0).is_err());
    assert!(Discretized::new(&sys, -1.0).is_err());
    let d = Discretized::new(&sys, 0.1).unwrap();
    let unsorted = [
        Breakpoint {
            start_s: 1.0,
            value: 1.0,
        },
        Breakpoint {
            start_s: 0.5,
            value: 0.0,
        },
    ];
    assert!(
        d.run_piecewise_constant(&[0.0, 0.0], 0, &unsorted, 5, |_, _, _| {})
            .is_err()
    );
    assert!(d.run_sampled(&[0.0], 5, |_, _| {}, |_, _, _| {}).is_err());
}

/// A reference by a tight fixed-step RK4 (h = 1e-4 s, global error ~ h⁴ ≈ 1e-16·‖A‖⁴) on a
/// 3-state system with an input linear between samples.
#[test]
fn sampled_response_matches_tight_ode_solution() {
    let a = DMatrix::from_row_slice(3, 3, &[-0.5, 2.0, 0.0, -2.0, -0.5, 1.0, 0.0, -1.0, -3.0]);
    let b = DMatrix::from_row_slice(3, 1, &[1.0, 0.0, 0.5]);
    let sys = StateSpace::new(
        a.clone(),
        b.clone(),
        DMatrix::identity(3, 3),
        DMatrix::zeros(3, 1),
    )
    .unwrap();
    let h = 0.5;
    let samples = [0.0, 1.0, -0.5, 2.0, 0.3, 0.0, 1.0];
    let u = DMatrix::from_column_slice(samples.len(), 1, &samples);
    let x0 = [0.1, -0.2, 0.3];
    let r = lsim(&sys, &u, h, &x0).unwrap();
    let uf = |t: f64| {
        let k = ((t / h).floor() as usize).min(samples.len() - 2);
        let f = t / h - k as f64;
        samples[k] + f * (samples[k + 1] - samples[k])
    };
    let f = |t: f64, x: &nalgebra::DVector<f64>| &a * x + &b * uf(t);
    let mut x = nalgebra::DVector::from_column_slice(&x0);
    let dt = 1e-4;
    let steps_per_sample = (h / dt).round() as usize;
    for k in 1..samples.len() {
        for i in 0..steps_per_sample {
            let t = (k - 1) as f64 * h + i as f64 * dt;
            let k1 = f(t, &x);
            let k2 = f(t + dt / 2.0, &(&x + &k1 * (dt / 2.0)));
            let k3 = f(t + dt / 2.0, &(&x + &k2 * (dt / 2.0)));
            let k4 = f(t + dt, &(&x + &k3 * dt));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        }
        for i in 0..3 {
            assert!((r.x[(k, i)] - x[i]).abs() < 1e-12, "k={k} i={i}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    /// With zero input the recurrence gives x_k = Φ^k x0 = exp(A k h) x0.
    #[test]
    fn zero_input_is_free_motion(
        entries in proptest::collection::vec(-2.0f64..2.0, 9),
        x0 in proptest::collection::vec(-1.0f64..1.0, 3),
        h in 0.01f64..0.5,
        n in 1usize..40,
    ) {
        let a = DMatrix::from_row_slice(3, 3, &entries);
        let sys = StateSpace::new(a.clone(), DMatrix::zeros(3, 1), DMatrix::identity(3, 3), DMatrix::zeros(3, 1)).unwrap();
        let d = Discretized::new(&sys, h).unwrap();
        let mut last = [0.0; 3];
        d.run_sampled(&x0, n + 1, |_, u| u.fill(0.0), |_, x, _| last.copy_from_slice(x)).unwrap();
        let exact = (&a * (h * n as f64)).exp() * nalgebra::DVector::from_column_slice(&x0);
        // ‖A t‖ ≤ 6·20 here; relative tolerance 1e-10 covers the growth of rounding over n steps
        // of a possibly unstable A (e^{‖A‖t} amplification is shared by both sides).
        let scale = exact.norm().max(1.0);
        for i in 0..3 {
            prop_assert!((last[i] - exact[i]).abs() < 1e-10 * scale, "i={} {} vs {}", i, last[i], exact[i]);
        }
    }
}

#[test]
fn piecewise_run_is_advance_and_output_step_by_step() {
    // The piecewise-constant run computes its steps by rows of Φ and C; stepping the same
    // discretisation with `advance` and `output` (by columns) must give the same numbers,
    // compared exactly: the products are added in the same order. 3 states, 2 inputs, 2
    // outputs with a feedthrough; a step input on input 1 switching on the grid.
    let sys = StateSpace::new(
        DMatrix::from_row_slice(3, 3, &[-0.3, 1.2, 0.0, -1.1, -0.2, 0.4, 0.05, 0.0, -2.0]),
        DMatrix::from_row_slice(3, 2, &[0.0, 1.0, 0.7, 0.0, -0.2, 0.3]),
        DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.5, 0.0, -2.0, 1.0]),
        DMatrix::from_row_slice(2, 2, &[0.0, 0.25, 0.0, 0.0]),
    )
    .unwrap();
    let dis = Discretized::new(&sys, 0.1).unwrap();
    let pieces = [
        Breakpoint {
            start_s: 0.0,
            value: 1.5,
        },
        Breakpoint {
            start_s: 2.0,
            value: -0.5,
        },
    ];
    let mut run = Vec::new();
    dis.run_piecewise_constant(&[0.1, -0.2, 0.3], 1, &pieces, 60, |_, x, y| {
        run.push((x.to_vec(), y.to_vec()));
    })
    .unwrap();
    let (mut x, mut x_next, mut y) = (vec![0.1, -0.2, 0.3], vec![0.0; 3], vec![0.0; 2]);
    for (k, (xr, yr)) in run.iter().enumerate() {
        let u = [0.0, if k < 20 { 1.5 } else { -0.5 }];
        dis.output(&x, &u, &mut y);
        assert_eq!((&x, &y), (xr, yr), "sample {k}");
        dis.advance(&x, &u, &u, &mut x_next);
        std::mem::swap(&mut x, &mut x_next);
    }
}

//! Adaptive DP5(4) and DOP853 on problems with known solutions, against scipy, and their
//! error cases.

use serde_json::Value;
use sim::SimError;
use sim::integrate::{AdaptiveConfig, AdaptiveRk, DOP853, DP54, OdeSystem, Output, RK4};

const ORACLE: &str = include_str!("../../../tests/oracles/timeresp_integrate.json");

/// Planar two-body problem, μ = 1: x = (r, v).
struct Kepler;
impl OdeSystem for Kepler {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        let r3 = (x[0] * x[0] + x[1] * x[1]).powf(1.5);
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = -x[0] / r3;
        dx[3] = -x[1] / r3;
    }
}

fn kepler_energy(x: &[f64]) -> f64 {
    0.5 * (x[2] * x[2] + x[3] * x[3]) - 1.0 / (x[0] * x[0] + x[1] * x[1]).sqrt()
}

/// Van der Pol with μ = 1.
struct VanDerPol;
impl OdeSystem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = (1.0 - x[0] * x[0]) * x[1] - x[0];
    }
}

/// x'' = −x: x = cos t.
struct Harmonic;
impl OdeSystem for Harmonic {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -x[0];
    }
}

/// Kepler orbit with e = 0.6 from periapsis: a = 1, so the period is 2π and the state
/// returns to its start after each revolution (closed form).
#[test]
fn kepler_orbit_closes_and_conserves_energy() {
    let e: f64 = 0.6;
    let x0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
    let period = 2.0 * std::f64::consts::PI;
    for (tab, rtol, tol, energy_tol) in [
        // Global error grows ~linearly in the revolutions; 10 revolutions at rtol 1e-12
        // (DOP853) and 1e-10 (DP5) stay inside these bounds with a margin of ~3
        // (measured: state 3.4e-9 / 3.6e-7, energy 6.8e-12 / 5.4e-10).
        (DOP853, 1e-12, 1e-8, 3e-11),
        (DP54, 1e-10, 1e-6, 2e-9),
    ] {
        let mut x = x0;
        let mut rk = AdaptiveRk::new(tab, 4, AdaptiveConfig::new(rtol, rtol * 1e-2)).unwrap();
        let mut energy_drift: f64 = 0.0;
        let e0 = kepler_energy(&x0);
        rk.integrate(
            &mut Kepler,
            0.0,
            &mut x,
            10.0 * period,
            Output::Steps,
            |_, x| {
                energy_drift = energy_drift.max((kepler_energy(x) - e0).abs());
            },
        )
        .unwrap();
        for i in 0..4 {
            assert!(
                (x[i] - x0[i]).abs() < tol,
                "{} state {i}: {} vs {}",
                tab.name,
                x[i],
                x0[i]
            );
        }
        assert!(
            energy_drift < energy_tol,
            "{}: energy drift {energy_drift}",
            tab.name
        );
    }
}

#[test]
fn van_der_pol_matches_scipy_reference_and_work() {
    let o: Value = serde_json::from_str(ORACLE).unwrap();
    let t_eval: Vec<f64> = serde_json::from_value(o["t_eval"].clone()).unwrap();
    let reference: Vec<Vec<f64>> = serde_json::from_value(o["reference"].clone()).unwrap();
    for (tab, key, tol) in [(DOP853, "dop853", 1e-8), (DP54, "rk45", 1e-4)] {
        let c = &o[key];
        let mut cfg = AdaptiveConfig::new(c["rtol"].as_f64().unwrap(), c["atol"].as_f64().unwrap());
        // scipy's controller is the I controller with safety 0.9 and factors 0.2..10.
        cfg.beta = 0.0;
        let mut rk = AdaptiveRk::new(tab, 2, cfg).unwrap();
        let mut x = [2.0, 0.0];
        let mut samples = Vec::new();
        let stats = rk
            .integrate(
                &mut VanDerPol,
                0.0,
                &mut x,
                20.0,
                Output::Uniform { step_s: 1.0 },
                |t, x| samples.push((t, [x[0], x[1]])),
            )
            .unwrap();
        assert_eq!(samples.len(), 21, "{}", tab.name);
        for ((t, y), (te, r)) in samples[1..].iter().zip(t_eval.iter().zip(&reference)) {
            assert!((t - te).abs() < 1e-12);
            // Accuracy: global error of a limit cycle at these tolerances, ~100·rtol.
            assert!(
                (y[0] - r[0]).abs() < tol && (y[1] - r[1]).abs() < tol,
                "{} t={t}",
                tab.name
            );
        }
        // Work: same method, controller and error norm as scipy, so the step counts agree to
        // a few percent (the starting step and the end-of-interval handling differ).
        let steps = stats.n_accepted as f64;
        let scipy_steps = c["n_steps"].as_f64().unwrap();
        assert!(
            (steps / scipy_steps - 1.0).abs() < 0.05,
            "{}: {steps} vs {scipy_steps}",
            tab.name
        );
    }
}

#[test]
fn dense_output_is_accurate_and_does_not_restrict_steps() {
    // Measured worst dense-output errors: 2.9e-11 (DOP853, 7th-order interpolant) and 1.5e-7
    // (DP5, 4th-order interpolant); the bounds leave a margin for platform rounding.
    for (tab, rtol, tol) in [(DOP853, 1e-11, 2e-10), (DP54, 1e-8, 1e-6)] {
        let cfg = AdaptiveConfig::new(rtol, rtol);
        let mut rk = AdaptiveRk::new(tab, 2, cfg).unwrap();
        let mut x = [1.0, 0.0];
        let steps = rk
            .integrate(&mut Harmonic, 0.0, &mut x, 50.0, Output::Ends, |_, _| {})
            .unwrap();
        let mut x = [1.0, 0.0];
        let mut worst: f64 = 0.0;
        let mut n = 0;
        let dense = rk
            .integrate(
                &mut Harmonic,
                0.0,
                &mut x,
                50.0,
                Output::Uniform { step_s: 0.01 },
                |t, x| {
                    worst = worst
                        .max((x[0] - t.cos()).abs())
                        .max((x[1] + t.sin()).abs());
                    n += 1;
                },
            )
            .unwrap();
        assert_eq!(n, 5001, "{}", tab.name);
        assert!(worst < tol, "{}: dense error {worst}", tab.name);
        assert_eq!(
            steps.n_accepted, dense.n_accepted,
            "{}: output changed the steps",
            tab.name
        );
    }
}

struct Blowup;
impl OdeSystem for Blowup {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        // x = 1/(1 − t): singular at t = 1.
        dx[0] = x[0] * x[0];
    }
}

struct NanAfter;
impl OdeSystem for NanAfter {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, _x: &[f64], dx: &mut [f64]) {
        dx[0] = if t > 0.5 { f64::NAN } else { 1.0 };
    }
}

#[test]
fn error_cases() {
    let cfg = AdaptiveConfig::new(1e-8, 1e-10);
    let mut rk = AdaptiveRk::new(DOP853, 1, cfg).unwrap();
    let r = rk.integrate(&mut Blowup, 0.0, &mut [1.0], 2.0, Output::Ends, |_, _| {});
    assert!(
        matches!(r, Err(SimError::StepSizeTooSmall { t_s, .. }) if (t_s - 1.0).abs() < 1e-3),
        "{r:?}"
    );
    let r = rk.integrate(&mut NanAfter, 0.0, &mut [0.0], 1.0, Output::Ends, |_, _| {});
    assert!(
        matches!(r, Err(SimError::StepSizeTooSmall { t_s, .. }) if (t_s - 0.5).abs() < 1e-6),
        "{r:?}"
    );
    let r = rk.integrate(
        &mut NanAfter,
        0.0,
        &mut [f64::NAN],
        1.0,
        Output::Ends,
        |_, _| {},
    );
    assert!(matches!(r, Err(SimError::NonFiniteState { .. })), "{r:?}");
    let mut small = AdaptiveConfig::new(1e-8, 1e-10);
    small.max_steps = 10;
    let mut rk2 = AdaptiveRk::new(DP54, 2, small).unwrap();
    let r = rk2.integrate(
        &mut Harmonic,
        0.0,
        &mut [1.0, 0.0],
        100.0,
        Output::Ends,
        |_, _| {},
    );
    assert!(
        matches!(r, Err(SimError::MaxStepsExceeded { max_steps: 10, .. })),
        "{r:?}"
    );
    assert!(matches!(
        rk.integrate(
            &mut Harmonic,
            0.0,
            &mut [1.0, 0.0],
            1.0,
            Output::Ends,
            |_, _| {}
        ),
        Err(SimError::Dimension { .. })
    ));
    assert!(
        rk.integrate(&mut Blowup, 1.0, &mut [1.0], 0.5, Output::Ends, |_, _| {})
            .is_err()
    );
    assert!(
        rk.integrate(
            &mut Blowup,
            0.0,
            &mut [1.0],
            0.5,
            Output::Uniform { step_s: 0.0 },
            |_, _| {}
        )
        .is_err()
    );
    assert!(AdaptiveRk::new(RK4, 1, cfg).is_err());
    assert!(AdaptiveRk::new(DOP853, 1, AdaptiveConfig::new(-1.0, 1e-9)).is_err());
    assert!(AdaptiveRk::new(DOP853, 1, AdaptiveConfig::new(0.0, 0.0)).is_err());
}

/// A rotation on the unit circle with a projection that renormalises: the norm is 1 to
/// rounding after every step and each projection costs one extra RHS call.
#[test]
fn projection_hook_renormalises() {
    struct Circle;
    impl OdeSystem for Circle {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
            dx[0] = -3.0 * x[1];
            dx[1] = 3.0 * x[0];
        }
        fn project(&mut self, _t: f64, x: &mut [f64]) -> bool {
            let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
            x.iter_mut().for_each(|v| *v /= r);
            true
        }
    }
    let mut rk = AdaptiveRk::new(DP54, 2, AdaptiveConfig::new(1e-6, 1e-9)).unwrap();
    let mut x = [1.0, 0.0];
    let mut worst: f64 = 0.0;
    let stats = rk
        .integrate(&mut Circle, 0.0, &mut x, 100.0, Output::Steps, |_, x| {
            worst = worst.max((x[0].hypot(x[1]) - 1.0).abs())
        })
        .unwrap();
    assert!(worst < 4.0 * f64::EPSILON, "norm error {worst:e}");
    // 6 stages per attempted step, 1 start + 1 initial-step probe, 1 per projection.
    assert_eq!(
        stats.n_rhs,
        6 * (stats.n_accepted + stats.n_rejected) + 2 + stats.n_accepted
    );
    // The phase still follows the exact rotation to the tolerance level (1e-4 over 300 rad).
    assert!((x[0] - 300f64.cos()).abs() < 1e-4 && (x[1] - 300f64.sin()).abs() < 1e-4);
}

/// x' = A x for a 3×3 matrix, with the exact solution e^{At} x0 (nalgebra's exponential).
struct Lin3(nalgebra::DMatrix<f64>);
impl OdeSystem for Lin3 {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) {
        for (i, d) in dx.iter_mut().enumerate() {
            *d = (0..3).map(|j| self.0[(i, j)] * x[j]).sum();
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 48,
        rng_seed: proptest::test_runner::RngSeed::Fixed(11),
        ..proptest::prelude::ProptestConfig::default()
    })]

    /// Random linear systems: both pairs track e^{At} x0 to their tolerance level, uniform
    /// output yields floor(t_end/Δ) + 1 samples and leaves the step sequence (hence the final
    /// state, bit for bit) unchanged.
    #[test]
    fn adaptive_tracks_matrix_exponential(
        entries in proptest::collection::vec(-1.0f64..1.0, 9),
        x0 in proptest::collection::vec(-1.0f64..1.0, 3),
        t_end in 0.5f64..8.0,
        dt in 0.05f64..1.0,
    ) {
        let a = nalgebra::DMatrix::from_row_slice(3, 3, &entries);
        let exact = (&a * t_end).exp() * nalgebra::DVector::from_column_slice(&x0);
        let scale = exact.norm().max(1.0);
        // Global error bound: ~1e3 × rtol for ‖A‖ ≤ 3 over t ≤ 8 (error growth e^{‖A‖t}
        // is shared with the scale), ample for rtol 1e-10 (DOP853) and 1e-8 (DP5).
        for (tab, rtol) in [(DOP853, 1e-10), (DP54, 1e-8)] {
            let mut rk = AdaptiveRk::new(tab, 3, AdaptiveConfig::new(rtol, rtol * 1e-3)).unwrap();
            let mut x_steps = [x0[0], x0[1], x0[2]];
            rk.integrate(&mut Lin3(a.clone()), 0.0, &mut x_steps, t_end, Output::Steps, |_, _| {}).unwrap();
            let mut x_dense = [x0[0], x0[1], x0[2]];
            let mut n = 0usize;
            rk.integrate(&mut Lin3(a.clone()), 0.0, &mut x_dense, t_end, Output::Uniform { step_s: dt }, |_, _| n += 1).unwrap();
            let expected_n = (t_end / dt * (1.0 + 1e-12)).floor() as usize + 1;
            proptest::prop_assert_eq!(n, expected_n);
            proptest::prop_assert_eq!(x_steps, x_dense);
            for i in 0..3 {
                proptest::prop_assert!((x_steps[i] - exact[i]).abs() < 1e3 * rtol * scale,
                    "{} i={} {} vs {}", tab.name, i, x_steps[i], exact[i]);
            }
        }
    }
}

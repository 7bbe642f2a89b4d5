//! Kepler's equation: against 50-digit mpmath roots, residual on a dense grid, closed forms,
//! a textbook example, and property-based round trips.

use std::f64::consts::{PI, TAU};

use orbit::{
    OrbitError, eccentric_from_mean, eccentric_from_true, mean_from_eccentric, mean_from_true,
    solve_kepler, true_from_eccentric, true_from_mean,
};
use proptest::prelude::*;
use serde_json::Value;

const ORACLE: &str = include_str!("../../../tests/oracles/orbit_kepler.json");

/// Angle difference folded into (-π, π].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    if d > PI { d - TAU } else { d }
}

#[test]
fn eccentric_and_true_anomaly_match_mpmath_roots() {
    let v: Value = serde_json::from_str(ORACLE).expect("oracle JSON is valid");
    let cases = v["cases"].as_array().expect("cases array");
    assert_eq!(cases.len(), 720);
    let (mut worst_e, mut worst_nu) = (0.0f64, 0.0f64);
    for c in cases {
        let e = c["e"].as_f64().expect("e");
        let m = c["m"].as_f64().expect("m");
        let ecc_ref: f64 = c["ecc"].as_str().expect("ecc").parse().expect("number");
        let nu_ref: f64 = c["nu"].as_str().expect("nu").parse().expect("number");
        let ecc = eccentric_from_mean(m, e).expect("valid input");
        let nu = true_from_mean(m, e).expect("valid input");
        worst_e = worst_e.max((ecc - ecc_ref).abs());
        worst_nu = worst_nu.max(angle_diff(nu, nu_ref).abs());
        // Absolute accuracy in E: the module docs promise 1e-14; the solver reaches 4 ulp of π.
        assert!(
            (ecc - ecc_ref).abs() <= 2e-15,
            "e={e} M={m}: E={ecc} vs {ecc_ref}"
        );
        // Relative accuracy for tiny M (the careful residual keeps it): E ~ M/(1-e).
        if m.abs() < 1e-3 {
            assert!(
                (ecc - ecc_ref).abs() <= 4.0 * f64::EPSILON * ecc_ref.abs(),
                "relative, e={e} M={m}: {ecc} vs {ecc_ref}"
            );
        }
        // ν is amplified by dν/dE = sqrt(1-e²)/(1 - e cos E) <= sqrt((1+e)/(1-e)) (~45 at
        // e = 0.999) times the 1e-14 bound of E, plus rounding: 1e-12 rad covers it.
        assert!(
            angle_diff(nu, nu_ref).abs() <= 1e-12,
            "e={e} M={m}: nu={nu} vs {nu_ref}"
        );
    }
    eprintln!("worst |E - E_ref| = {worst_e:e}, worst |nu - nu_ref| = {worst_nu:e}");
}

#[test]
fn vallado_example_2_1() {
    // Vallado, Fundamentals of Astrodynamics and Applications, Example 2-1:
    // M = 235.4°, e = 0.4 gives E = 220.512074767522°.
    let ecc = eccentric_from_mean(235.4f64.to_radians(), 0.4).expect("valid");
    assert!((ecc.to_degrees() - 220.512_074_767_522).abs() < 1e-10);
    let v: Value = serde_json::from_str(ORACLE).expect("oracle JSON");
    let mp: f64 = v["vallado_2_1"]["ecc_deg"]
        .as_str()
        .expect("str")
        .parse()
        .expect("num");
    assert!((ecc.to_degrees() - mp).abs() < 1e-12);
}

#[test]
fn residual_is_at_rounding_level_on_a_dense_grid() {
    // 2000 values of M over [-π, π] (clustered near 0 and ±π by a cubic map) times 40
    // eccentricities up to 0.999. The residual evaluated in f64 has its own rounding error of a
    // few ulp of π (~1e-15), so the promised bound is 1e-14; we also track the worst.
    let mut eccs: Vec<f64> = (0..36).map(|k| k as f64 / 36.0).collect();
    eccs.extend([0.99, 0.995, 0.998, 0.999]);
    let mut worst = 0.0f64;
    let mut worst_iters = 0;
    for &e in &eccs {
        for k in 0..=2000 {
            let s = -1.0 + 2.0 * k as f64 / 2000.0;
            let m = PI * (1.5 * s - 0.5 * s * s * s); // dense near 0 and ±π
            let sol = solve_kepler(m, e).expect("valid");
            let ecc = sol.eccentric_anomaly_rad;
            let res = ecc - e * ecc.sin() - m;
            worst = worst.max(res.abs());
            worst_iters = worst_iters.max(sol.iterations);
            // Promised 1e-14; observed at the f64 evaluation floor (2 ulp of π).
            assert!(res.abs() <= 2e-15, "e={e} M={m}: residual {res:e}");
            // sin/cos returned agree with E.
            assert!((sol.sin_e - ecc.sin()).abs() <= 1e-15);
            assert!((sol.cos_e - ecc.cos()).abs() <= 1e-15);
        }
    }
    eprintln!("worst residual {worst:e}, max iterations {worst_iters}");
    // Markley's starter is accurate to ~1e-15: never more than a handful of iterations.
    assert!(worst_iters <= 4, "iterations {worst_iters}");
}

#[test]
fn closed_forms_at_perigee_apogee_and_circular() {
    for e in [0.0, 0.2, 0.7, 0.999] {
        assert_eq!(eccentric_from_mean(0.0, e).expect("valid"), 0.0);
        assert_eq!(eccentric_from_mean(PI, e).expect("valid"), PI);
        assert_eq!(true_from_mean(0.0, e).expect("valid"), 0.0);
        assert!((true_from_mean(PI, e).expect("valid") - PI).abs() <= 4e-16);
        // Full revolutions map to full revolutions.
        assert!((eccentric_from_mean(4.0 * PI, e).expect("valid") - 4.0 * PI).abs() < 1e-14);
    }
    // Circular: M = E = ν.
    for k in 0..100 {
        let m = -7.0 + 0.14 * k as f64;
        assert_eq!(eccentric_from_mean(m, 0.0).expect("valid"), m);
        assert!((true_from_mean(m, 0.0).expect("valid") - m).abs() < 1e-14);
    }
    // Quarter orbit, closed form: at E = π/2, M = π/2 - e and cos ν = -e.
    for e in [0.1, 0.5, 0.9] {
        let ecc = eccentric_from_mean(PI / 2.0 - e, e).expect("valid");
        assert!((ecc - PI / 2.0).abs() < 1e-15);
        let nu = true_from_eccentric(PI / 2.0, e).expect("valid");
        assert!((nu.cos() + e).abs() < 1e-15);
    }
}

#[test]
fn revolutions_are_preserved() {
    // E - M and ν - M are periodic: M + 2πk maps to E + 2πk.
    for e in [0.2, 0.9] {
        let base = eccentric_from_mean(1.0, e).expect("valid");
        let nu_base = true_from_mean(1.0, e).expect("valid");
        for k in [-5.0, -1.0, 1.0, 3.0, 100.0] {
            let ecc = eccentric_from_mean(1.0 + k * TAU, e).expect("valid");
            assert!((ecc - base - k * TAU).abs() < 1e-11 * k.abs().max(1.0));
            let nu = true_from_mean(1.0 + k * TAU, e).expect("valid");
            assert!((nu - nu_base - k * TAU).abs() < 1e-11 * k.abs().max(1.0));
        }
    }
}

#[test]
fn invalid_inputs_are_rejected() {
    for e in [1.0, 1.5, -0.1] {
        let err = eccentric_from_mean(1.0, e).expect_err("e out of range");
        assert_eq!(err, OrbitError::EccentricityOutOfRange { e });
        assert!(err.to_string().contains("`e`"));
    }
    assert!(matches!(
        eccentric_from_mean(1.0, f64::NAN),
        Err(OrbitError::NonFinite { name: "e", .. })
    ));
    assert!(matches!(
        eccentric_from_mean(f64::INFINITY, 0.2),
        Err(OrbitError::NonFinite {
            name: "mean_anomaly_rad",
            ..
        })
    ));
    assert!(true_from_eccentric(f64::NAN, 0.2).is_err());
    assert!(eccentric_from_true(1.0, 1.0).is_err());
    assert!(mean_from_eccentric(1.0, 2.0).is_err());
    assert!(mean_from_true(f64::NEG_INFINITY, 0.1).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, rng_seed: proptest::test_runner::RngSeed::Fixed(0x0b17), ..ProptestConfig::default() })]

    #[test]
    fn mean_eccentric_true_round_trips(m in -20.0f64..20.0, e in 0.0f64..0.999) {
        let ecc = eccentric_from_mean(m, e).unwrap();
        let back = mean_from_eccentric(ecc, e).unwrap();
        // M -> E -> M: residual-level, 4 ulp of |M| plus the 2πk reduction rounding.
        prop_assert!((back - m).abs() <= 1e-14 * m.abs().max(1.0), "M {} -> {}", m, back);
        let nu = true_from_eccentric(ecc, e).unwrap();
        let ecc2 = eccentric_from_true(nu, e).unwrap();
        // E -> ν -> E: two atan2 evaluations, a few ulp of the angle.
        prop_assert!((ecc2 - ecc).abs() <= 1e-14 * ecc.abs().max(1.0), "E {} -> {}", ecc, ecc2);
        let m2 = mean_from_true(nu, e).unwrap();
        // ν -> M: dM/dE <= 1 + e, so the E error does not grow.
        prop_assert!((m2 - m).abs() <= 2e-14 * m.abs().max(1.0), "M {} -> ν {} -> {}", m, nu, m2);
        // ν and E lie on the same side of the apsides and in the same revolution.
        prop_assert!((nu - ecc).abs() < PI);
    }

    #[test]
    fn true_to_mean_to_true(nu in -PI..PI, e in 0.0f64..0.99) {
        let m = mean_from_true(nu, e).unwrap();
        let nu2 = true_from_mean(m, e).unwrap();
        // dν/dM <= (1+e)²/(1-e²)^{3/2} (~140 at e = 0.99) amplifies the rounding of M.
        prop_assert!(angle_diff(nu2, nu).abs() <= 1e-12, "ν {} -> {}", nu, nu2);
    }
}

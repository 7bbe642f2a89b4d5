//! Validation against independent numerical two-body integrations of r'' = -μ r/|r|³:
//! a scipy DOP853 oracle (tests/oracles/orbit_twobody.py) and a test-only classical RK4.

use nalgebra::Vector3;
use orbit::{AnomalyAtEpoch, EARTH_MU_KM3_S2, Orbit};
use serde_json::Value;

const ORACLE: &str = include_str!("../../../tests/oracles/orbit_twobody.json");

fn oracle_orbit(v: &Value) -> Orbit {
    let deg = |k: &str| v[k].as_f64().expect("number").to_radians();
    Orbit::from_period(
        v["period_s"].as_f64().expect("period"),
        v["e"].as_f64().expect("e"),
        deg("i_deg"),
        deg("raan_deg"),
        deg("argp_deg"),
        AnomalyAtEpoch::True(deg("nu0_deg")),
    )
    .expect("oracle elements are valid")
}

fn vec3(x: &Value) -> Vector3<f64> {
    let a = x.as_array().expect("array");
    Vector3::new(
        a[0].as_f64().expect("x"),
        a[1].as_f64().expect("y"),
        a[2].as_f64().expect("z"),
    )
}

#[test]
fn matches_scipy_dop853_over_five_orbits() {
    let v: Value = serde_json::from_str(ORACLE).expect("oracle JSON is valid");
    assert_eq!(v["mu_km3_s2"].as_f64(), Some(EARTH_MU_KM3_S2));
    let o = oracle_orbit(&v);
    let ts = v["t_s"].as_array().expect("t");
    let rs = v["r_km"].as_array().expect("r");
    let vs = v["v_km_s"].as_array().expect("v");
    // The oracle's own error: its rtol 1e-12 and 1e-13 runs differ by 3e-7 km, so the 1e-13
    // run is good to a few 1e-8 km; the analytic solution is good to ~1e-11 km. Tolerance
    // 1e-7 km (0.1 mm, 1.2e-11 of a; 1.9e-8 observed) for position and 1e-10 km/s for
    // velocity (1.1e-11 observed).
    let gauge = v["max_pos_diff_rtol12_vs_13_km"].as_f64().expect("gauge");
    assert!(gauge < 1e-6);
    let (mut worst_r, mut worst_v) = (0.0f64, 0.0f64);
    for ((t, r), vel) in ts.iter().zip(rs).zip(vs) {
        let s = o.state_at(t.as_f64().expect("t"));
        worst_r = worst_r.max((s.position_eci_km - vec3(r)).norm());
        worst_v = worst_v.max((s.velocity_eci_km_s - vec3(vel)).norm());
    }
    eprintln!("worst |Δr| = {worst_r:e} km, |Δv| = {worst_v:e} km/s");
    assert!(worst_r < 1e-7, "{worst_r}");
    assert!(worst_v < 1e-10, "{worst_v}");
}

/// One classical RK4 step of y' = f(y) for the two-body problem (position, velocity).
fn rk4_step(r: Vector3<f64>, v: Vector3<f64>, dt: f64) -> (Vector3<f64>, Vector3<f64>) {
    let acc = |r: Vector3<f64>| -EARTH_MU_KM3_S2 * r / r.norm().powi(3);
    let (k1r, k1v) = (v, acc(r));
    let (k2r, k2v) = (v + 0.5 * dt * k1v, acc(r + 0.5 * dt * k1r));
    let (k3r, k3v) = (v + 0.5 * dt * k2v, acc(r + 0.5 * dt * k2r));
    let (k4r, k4v) = (v + dt * k3v, acc(r + dt * k3r));
    (
        r + dt / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r),
        v + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
    )
}

#[test]
fn matches_rk4_integration_at_e_0_2_i_30_over_three_orbits() {
    let o = Orbit::from_period(
        7225.67,
        0.2,
        30f64.to_radians(),
        10f64.to_radians(),
        250f64.to_radians(),
        AnomalyAtEpoch::Mean(2.0),
    )
    .expect("valid");
    let s0 = o.state_at(0.0);
    let (mut r, mut v) = (s0.position_eci_km, s0.velocity_eci_km_s);
    // dt = 0.5 s: ν̇_perigee·dt ~ 7e-4; RK4's global error ~ (ν̇ dt)⁴·a·(orbits·2π) ~ 4e-8 km
    // (1.3e-9 observed), rounding over 43 000 steps ~ ε·a·sqrt(steps) ~ 4e-10 km.
    // Tolerance 1e-7 km.
    let dt = 0.5;
    let steps = (3.0 * o.period_s() / dt).round() as usize;
    let mut worst = 0.0f64;
    for k in 1..=steps {
        (r, v) = rk4_step(r, v, dt);
        if k % 500 == 0 || k == steps {
            let s = o.state_at(k as f64 * dt);
            worst = worst.max((s.position_eci_km - r).norm());
        }
    }
    eprintln!("worst |Δr| vs RK4 = {worst:e} km");
    assert!(worst < 1e-7, "{worst}");
}

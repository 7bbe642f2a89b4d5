//! `dualspin design --system` and `dualspin simulate --system`, end to end on the built binary:
//! the JSON fields issue #11 names, the requirement checks, and the refusals (exit 2).

mod common;
use common::{dualspin, json};

#[test]
fn design_system_json_has_the_controller_modes_margins_and_checks() {
    let v = json(&["design", "--system", "--json"]);
    assert_eq!(v["meets_requirements"], true);
    let k = v["pitch_gain_v_per_rad"].as_f64().unwrap();
    assert!((k + 529.435).abs() < 1e-3, "{k}");
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 10);
    let unreachable = modes
        .iter()
        .filter(|m| m["motor_reachable"] == false)
        .count();
    assert_eq!(unreachable, 3);
    assert_eq!(v["break_points"].as_array().unwrap().len(), 3);
    for c in v["checks"].as_array().unwrap() {
        assert_eq!(c["met"], true, "{c}");
    }
    let t = v["nutation_settling_2pct_s"].as_f64().unwrap();
    assert!((t - 50f64.ln() / 0.2).abs() < 1e-6, "{t}");
    // The LQG cross-check (design::lqg, tested in crates/design/tests/system_lqg.rs): the
    // orbital pair dropped, and the classical figures there are the design's own (21.17 dB at
    // the actuator, the break point above, to the bisection's 1e-9).
    let x = &v["cross_check"];
    assert_eq!(x["dropped_modes"].as_array().unwrap().len(), 2);
    let gm = x["classical"]["actuator_min_gain_margin_db"]
        .as_f64()
        .unwrap();
    let want = v["break_points"][0]["min_gain_margin_db"].as_f64().unwrap();
    assert!((gm - want).abs() < 1e-9, "{gm} vs {want}");
    assert!(x["lqg"]["peak_delta_e_v"].as_f64().unwrap() > 0.0);
}

#[test]
fn simulate_system_json_has_the_issue_fields() {
    let v = json(&[
        "simulate",
        "--system",
        "--orbit",
        "e02",
        "--duration",
        "700",
        "--json",
    ]);
    let p = &v["pointing"];
    assert_eq!(p["budget_deg"], 0.047);
    for key in [
        "ns_after_transient_max_abs_deg",
        "ew_after_transient_max_abs_deg",
    ] {
        let x = p[key].as_f64().unwrap();
        assert!((0.0..0.047).contains(&x), "{key} {x}");
    }
    assert_eq!(p["within_budget_after_transient"], true);
    assert!(v["thrusters"]["impulse_n_s"].as_f64().unwrap() >= 0.0);
    assert!(v["thrusters"]["pulses"].as_u64().is_some());
    let vmax = v["max_abs_voltage_v"].as_f64().unwrap();
    assert!(vmax > 7.0 && vmax <= 28.0 + 1e-9, "{vmax}");
    assert_eq!(v["diverged"], false);
    assert_eq!(v["model"], "nonlinear");
    // e02: a = 8750 km, e = 0.2: perigee 7000 km, altitude 621.9 km.
    let alt = v["perigee_altitude_km"].as_f64().unwrap();
    assert!((alt - (7000.0 - 6378.137)).abs() < 1e-6, "{alt}");
}

#[test]
fn bad_system_flags_exit_2_naming_the_flag() {
    for (args, needle) in [
        (
            vec![
                "simulate",
                "--system",
                "--model",
                "physical",
                "--duration",
                "10",
            ],
            "--model",
        ),
        (
            vec!["simulate", "--orbit", "molniya", "--loop", "longitudinal"],
            "--system",
        ),
        (vec!["simulate", "--system", "--fault", "bogus"], "bogus"),
        (
            vec!["simulate", "--system", "--duration", "-5"],
            "--duration",
        ),
        (vec!["design", "--system", "--loop", "lateral"], "--loop"),
        // Without --system the lateral loop is the default (issue 9); with it, a loop is refused.
        (vec!["simulate", "--system", "--loop", "lateral"], "--loop"),
    ] {
        let o = dualspin(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// `floquet --system`: the despin joint loop; at e = 0 its exponents are the joint loop's
/// circular-orbit poles (1e-6 relative, at least 1e-10: the floquet module's accuracy, as in
/// crates/sim/tests/floquet_despin.rs), and a loop with --system is refused with exit 2.
#[test]
fn floquet_system_is_the_despin_loop() {
    let v = json(&["floquet", "--system", "--e", "0", "--json"]);
    let c = &v["cases"][0];
    assert_eq!(c["loop"], "despin");
    let (ex, po) = (
        c["exponents"].as_array().unwrap(),
        c["circular_poles"].as_array().unwrap(),
    );
    assert_eq!(ex.len(), 10);
    for (x, p) in ex.iter().zip(po) {
        let (xr, xi, pr, pi) = (
            x[0].as_f64().unwrap(),
            x[1].as_f64().unwrap(),
            p[0].as_f64().unwrap(),
            p[1].as_f64().unwrap(),
        );
        let err = (xr - pr).hypot(xi - pi);
        assert!(err <= (1e-6 * pr.hypot(pi)).max(1e-10), "{x} vs {p}");
    }
    common::refused(&["floquet", "--system", "--loop", "lateral"], "--loop");
}

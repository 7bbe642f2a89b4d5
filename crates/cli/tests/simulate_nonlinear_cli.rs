//! `dualspin simulate --model nonlinear` on the built binary: a short run exits 0 with the
//! documented JSON (the nonlinear run and its linear twin side by side), its nutation matches
//! the closed-loop pole computed independently, and bad arguments exit with code 2 and a
//! message naming the argument.

use serde_json::Value;
use std::process::{Command, Output};

fn dualspin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// A 60 s lateral run at e = 0.1, i = 30°, output every 0.1 s (the scenario's doublet).
fn short_run() -> Value {
    let out = dualspin(&[
        "simulate",
        "--loop",
        "lateral",
        "--model",
        "nonlinear",
        "--e",
        "0.1",
        "--i-deg",
        "30",
        "--duration",
        "60",
        "--dt",
        "0.1",
        "--json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON document")
}

fn num(v: &Value, path: &[&str]) -> f64 {
    let mut x = v;
    for p in path {
        x = &x[*p];
    }
    x.as_f64()
        .unwrap_or_else(|| panic!("{path:?} is a number: {x}"))
}

#[test]
fn short_run_has_the_documented_keys() {
    let doc = short_run();
    let nl = &doc["nonlinear"];
    let lin = &doc["linear"];
    for key in [
        "model",
        "loop_name",
        "e",
        "i_deg",
        "duration_s",
        "dt_s",
        "input",
        "integrator",
        "n_rhs",
        "n_steps",
        "angles",
        "pointing",
        "nutation",
        "diverged",
    ] {
        assert!(!nl[key].is_null(), "nonlinear.{key} missing: {nl}");
    }
    for key in [
        "header",
        "metrics",
        "diverged",
        "samples",
        "integrator",
        "angles",
    ] {
        assert!(!lin[key].is_null(), "linear.{key} missing");
    }
    for key in [
        "peak_deg",
        "damping_time_2pct_s",
        "long_period_min_deg",
        "long_period_max_deg",
        "final_deg",
        "max_abs_deg",
    ] {
        assert!(nl["angles"]["phi"][key].is_number(), "phi.{key}");
        assert!(lin["metrics"][key].is_number(), "linear metrics.{key}");
    }
    assert_eq!(nl["model"], "nonlinear");
    assert_eq!(lin["header"]["model"], "physical");
    assert_eq!(nl["diverged"], false);
    // The user's degrees are shown as given (not 29.999999999999996 from radians).
    assert_eq!(num(nl, &["i_deg"]), 30.0);
    assert_eq!(num(lin, &["header", "i_deg"]), 30.0);
    // 60 s at 0.1 s: 601 samples of the linear twin.
    assert_eq!(lin["samples"].as_u64(), Some(601));
}

#[test]
fn nutation_is_the_lateral_closed_loop_pole() {
    let doc = short_run();
    let nl = &doc["nonlinear"];
    // The oscillatory pole of the lateral closed loop, −0.2618 ± 3.2513j s⁻¹: numpy
    // `linalg.eigvals` of the closed loop of the paper's printed Eq. 6 elements with the
    // scenario's compensator (bench/peers_sim.py `closed_loop("lateral")`). The nonlinear
    // (physical) model is not the printed one, so 1 % (measured 0.1 % in frequency and 0.4 %
    // in decay rate).
    let w = num(nl, &["nutation", "frequency_rad_s"]);
    let sigma = num(nl, &["nutation", "decay_rate_per_s"]);
    assert!((w / 3.251_256_15 - 1.0).abs() < 0.01, "frequency {w}");
    assert!(
        (sigma / -0.261_795_03 - 1.0).abs() < 0.01,
        "decay rate {sigma}"
    );
    // A small doublet stays in the linear range: the nonlinear roll peak equals its linear
    // twin's to 1e-3 (measured 7e-5).
    let a = num(nl, &["angles", "phi", "peak_deg"]);
    let b = num(&doc["linear"], &["angles", "phi", "peak_deg"]);
    assert!((a / b - 1.0).abs() < 1e-3, "peak {a} vs linear {b}");
}

#[test]
fn bad_arguments_exit_with_code_2_and_name_the_argument() {
    let cases: [(&[&str], &str); 6] = [
        (&["--loop", "lateral", "--e", "1.5"], "--e"),
        (&["--loop", "sideways"], "--loop"),
        (&["--loop", "lateral", "--duration", "-1"], "--duration"),
        (
            &["--loop", "lateral", "--dt", "0", "--duration", "5"],
            "--dt",
        ),
        (
            &["--loop", "lateral", "--frame", "bogus", "--duration", "5"],
            "--frame",
        ),
        (
            &[
                "--loop",
                "lateral",
                "--input",
                "/nonexistent/input.csv",
                "--duration",
                "5",
            ],
            "--input",
        ),
    ];
    for (extra, names) in cases {
        let mut args = vec!["simulate", "--model", "nonlinear"];
        args.extend_from_slice(extra);
        let out = dualspin(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(names), "{args:?}: {err:?} should name {names}");
    }
}

/// Issue 9's command, `simulate --model nonlinear --integrator rk4 --duration 10`, runs without
/// `--loop` (the lateral loop is the default) and agrees with the default DOP853 run. Tolerance:
/// fixed-step RK4 at h = 0.01 s against the fastest closed-loop pole λ ≈ 25.8 rad/s (the
/// lateral compensator's) has a relative error of order (hλ)^4 ≈ 4.4e-3; measured 3.6e-4 on φ's
/// peak.
#[test]
fn rk4_runs_the_default_loop_and_agrees_with_dop853() {
    let run = |extra: &[&str]| -> Value {
        let mut args = vec![
            "simulate",
            "--model",
            "nonlinear",
            "--duration",
            "10",
            "--json",
        ];
        args.extend_from_slice(extra);
        let out = dualspin(&args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).expect("stdout is one JSON document")
    };
    let rk4 = run(&["--integrator", "rk4"]);
    let dop = run(&[]);
    assert_eq!(rk4["nonlinear"]["loop_name"], "lateral");
    assert_eq!(rk4["nonlinear"]["integrator"]["method"], "rk4");
    assert_eq!(dop["nonlinear"]["integrator"]["method"], "dop853");
    let peak = |v: &Value| num(v, &["nonlinear", "angles", "phi", "peak_deg"]);
    let rel = (peak(&rk4) / peak(&dop) - 1.0).abs();
    assert!(rel < 4.4e-3, "rk4 vs dop853 peak: relative {rel:e}");
}

//! Magnus 4 against DOP853 on a model with the closed loop's time scales (issue 4's
//! workload: a fast constant part, a slow small time-varying part on the orbital period).
//!
//! The model module is also compiled into `benches/integrate_orbit.rs` via `#[path]`.

use sim::integrate::{AdaptiveConfig, AdaptiveRk, DOP853, LtvOde, Magnus4, Output};

#[path = "integrate_support/orbit_like.rs"]
mod orbit_like;

/// Errors of Magnus 4 and of DOP853 at scipy's tolerances (rtol 1e-10, atol 1e-14) against a
/// DOP853 reference at rtol 1e-13, over `orbits` orbits, sampled every 100 s.
fn orbit_errors(orbits: f64, magnus_step_s: f64) -> (f64, f64) {
    use orbit_like::*;
    let t_end = orbits * PERIOD_S;
    let n_out = (t_end / 100.0).floor() as usize;
    let run_dop = |rtol: f64, atol: f64| {
        let mut ode = LtvOde::new(model());
        let mut x = x0();
        let mut out = Vec::new();
        AdaptiveRk::new(DOP853, N, AdaptiveConfig::new(rtol, atol))
            .unwrap()
            .integrate(
                &mut ode,
                0.0,
                &mut x,
                t_end,
                Output::Uniform { step_s: 100.0 },
                |_, x| out.push(x.to_vec()),
            )
            .unwrap();
        out
    };
    let reference = run_dop(1e-13, 1e-17);
    let scipy_like = run_dop(1e-10, 1e-14);
    let mut sys = model();
    let mut x = x0();
    let mut magnus = Vec::new();
    let per_out = (100.0 / magnus_step_s).round() as u64;
    let n_steps = per_out * n_out as u64;
    let mut k = 0;
    Magnus4::new(N)
        .integrate(&mut sys, 0.0, &mut x, magnus_step_s, n_steps, |_, x| {
            if k % per_out == 0 {
                magnus.push(x.to_vec());
            }
            k += 1;
        })
        .unwrap();
    let scale = reference
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let err = |run: &[Vec<f64>]| {
        run.iter()
            .zip(&reference)
            .take(n_out + 1)
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
            .fold(0.0f64, f64::max)
            / scale
    };
    (err(&magnus), err(&scipy_like))
}

/// One orbit: Magnus 4 at 1 s steps is at least as accurate as DOP853 at rtol 1e-10.
#[test]
fn magnus_matches_dop853_on_orbit_like_model() {
    let (magnus, dop) = orbit_errors(1.0, 1.0);
    assert!(
        magnus <= dop.max(1e-12),
        "magnus {magnus:e} vs dop853 {dop:e}"
    );
}

/// Step-size study (prints errors); slow, run with `--ignored --nocapture`.
#[test]
#[ignore]
fn magnus_step_study() {
    for h in [0.5, 1.0, 2.0, 4.0, 5.0, 10.0] {
        let (magnus, dop) = orbit_errors(1.0, h);
        eprintln!("h = {h:5} s: magnus {magnus:.3e}, dop853(1e-10) {dop:.3e}");
    }
}

/// Issue 4's full horizon, 10 orbits (72,256.7 s): Magnus 4 at 1 s is at least as accurate
/// as DOP853 at scipy's tolerances. Slow (the rtol 1e-13 reference takes ~10 s): run with
/// `--ignored`.
#[test]
#[ignore]
fn magnus_matches_dop853_over_ten_orbits() {
    let (magnus, dop) = orbit_errors(10.0, 1.0);
    eprintln!("10 orbits: magnus {magnus:.3e}, dop853(1e-10) {dop:.3e}");
    assert!(magnus <= dop, "magnus {magnus:e} vs dop853 {dop:e}");
}

/// The same model and run in scipy (tests/oracles/timeresp_orbit_scipy.py: DOP853, rtol 1e-10,
/// atol 1e-14, one orbit). Against our DOP853 reference at rtol 1e-13, scipy's run is within
/// its tolerance level (which also checks the model transcription), and Magnus 4 at h = 1 s
/// is at least ten times more accurate than scipy's run: issue 4's "equal or better accuracy".
#[test]
fn orbit_like_model_matches_scipy() {
    use orbit_like::*;
    let o: serde_json::Value = serde_json::from_str(include_str!(
        "../../../tests/oracles/timeresp_orbit_scipy.json"
    ))
    .unwrap();
    let scipy: Vec<Vec<f64>> = serde_json::from_value(o["x"].clone()).unwrap();
    let t_end = o["t_end_s"].as_f64().unwrap();
    let mut reference = Vec::new();
    let mut ode = LtvOde::new(model());
    let mut x = x0();
    AdaptiveRk::new(DOP853, N, AdaptiveConfig::new(1e-13, 1e-17))
        .unwrap()
        .integrate(
            &mut ode,
            0.0,
            &mut x,
            t_end,
            Output::Uniform { step_s: 100.0 },
            |_, x| reference.push(x.to_vec()),
        )
        .unwrap();
    let scale = reference
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let max_dev = |run: &[Vec<f64>]| {
        run.iter()
            .zip(&reference)
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
            .fold(0.0f64, f64::max)
            / scale
    };
    let mut magnus = Vec::new();
    let mut x = x0();
    Magnus4::new(N)
        .integrate(&mut model(), 0.0, &mut x, 1.0, 7200, |t, x| {
            if (t % 100.0).abs() < 1e-9 {
                magnus.push(x.to_vec());
            }
        })
        .unwrap();
    assert_eq!(magnus.len(), scipy.len());
    let (e_scipy, e_magnus) = (max_dev(&scipy), max_dev(&magnus));
    // Measured: scipy 5.3e-9, Magnus 1.3e-10 (relative to the largest state).
    assert!(e_scipy < 2e-8, "scipy DOP853 vs reference: {e_scipy:e}");
    assert!(
        e_magnus < e_scipy / 10.0,
        "Magnus {e_magnus:e} vs scipy {e_scipy:e}"
    );
}

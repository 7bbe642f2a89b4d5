//! Step info and first-order-hold simulation against python-control 0.10.1
//! (tests/oracles/timeresp_stepinfo.py wrote the JSON).

use lti::StateSpace;
use lti::timeresp::{StepInfoOptions, TimeGrid, lsim, step_info, step_response};
use nalgebra::DMatrix;
use serde_json::Value;

const ORACLE: &str = include_str!("../../../tests/oracles/timeresp_stepinfo.json");

fn oracle() -> Value {
    serde_json::from_str(ORACLE).expect("oracle JSON is valid")
}

fn mat(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(v.clone()).expect("matrix is a list of rows");
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

#[test]
fn step_info_matches_python_control() {
    let o = &oracle()["second_order"];
    let (wn, zeta) = (o["wn"].as_f64().unwrap(), o["zeta"].as_f64().unwrap());
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -wn * wn, -2.0 * zeta * wn]),
        DMatrix::from_row_slice(2, 1, &[0.0, wn * wn]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let grid = TimeGrid::until(o["t_final"].as_f64().unwrap(), 0.01).unwrap();
    assert_eq!(grid.n_samples() as u64, o["n_samples"].as_u64().unwrap());
    let r = step_response(&sys, 0, &grid).unwrap();
    let y = r.output(0);
    // Samples: python-control's scipy-based simulation agrees with the exact recurrence to
    // ~1e-12 (both use the matrix exponential).
    for (k, v) in o["y_samples"].as_object().unwrap() {
        let k: usize = k.parse().unwrap();
        assert!((y[k] - v.as_f64().unwrap()).abs() < 1e-11, "k={k}");
    }
    let info = step_info(&r.t_s, &y, &StepInfoOptions::default()).unwrap();
    let e = &o["info_data"];
    let f = |k: &str| e[k].as_f64().unwrap();
    // Grid-indexed times agree exactly up to the rounding of k·h (1e-12); values to 1e-11.
    assert!((info.rise_time_s - f("RiseTime")).abs() < 1e-12);
    assert!((info.settling_time_s.unwrap() - f("SettlingTime")).abs() < 1e-12);
    assert!((info.peak_time_s - f("PeakTime")).abs() < 1e-12);
    assert!((info.peak - f("Peak")).abs() < 1e-11);
    assert!((info.overshoot_pct - f("Overshoot")).abs() < 1e-9);
    assert!((info.undershoot_pct - f("Undershoot")).abs() < 1e-12);
    assert!((info.settling_min - f("SettlingMin")).abs() < 1e-11);
    assert!((info.settling_max - f("SettlingMax")).abs() < 1e-11);
    assert!((info.final_value - f("SteadyStateValue")).abs() < 1e-11);
    // Closed form: overshoot = 100 exp(-ζπ/√(1-ζ²)) = 37.23 %; sampling at 0.01 s and the
    // final value 1 - 6e-6 move it by < 0.01 %.
    let closed = 100.0 * (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
    assert!((info.overshoot_pct - closed).abs() < 0.01);
}

#[test]
fn step_info_with_given_final_value_and_unsettled_response() {
    let t: Vec<f64> = (0..11).map(|k| k as f64).collect();
    let y: Vec<f64> = t.iter().map(|t| t / 10.0).collect();
    let opts = StepInfoOptions {
        final_value: Some(2.0),
        ..StepInfoOptions::default()
    };
    assert!(step_info(&t, &y, &opts).is_err(), "never reaches 90 % of 2");
    let info = step_info(&t, &y, &StepInfoOptions::default()).unwrap();
    assert_eq!(info.rise_time_s, 8.0);
    assert_eq!(info.settling_time_s, Some(10.0));
    assert!(step_info(&t, &y[..3], &StepInfoOptions::default()).is_err());
    let zero = vec![0.0; 11];
    assert!(step_info(&t, &zero, &StepInfoOptions::default()).is_err());
}

#[test]
fn first_order_hold_matches_forced_response() {
    let o = &oracle()["lsim"];
    let sys = StateSpace::new(mat(&o["a"]), mat(&o["b"]), mat(&o["c"]), mat(&o["d"])).unwrap();
    let u: Vec<f64> = serde_json::from_value(o["u"].clone()).unwrap();
    let x0: Vec<f64> = serde_json::from_value(o["x0"].clone()).unwrap();
    let y: Vec<f64> = serde_json::from_value(o["y"].clone()).unwrap();
    let r = lsim(
        &sys,
        &DMatrix::from_column_slice(u.len(), 1, &u),
        o["step_s"].as_f64().unwrap(),
        &x0,
    )
    .unwrap();
    for (k, yk) in y.iter().enumerate() {
        // Both are exact first-order-hold recurrences; 1e-12 covers rounding.
        assert!(
            (r.y[(k, 0)] - yk).abs() < 1e-12,
            "k={k}: {} vs {yk}",
            r.y[(k, 0)]
        );
    }
}

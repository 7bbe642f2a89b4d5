//! `dualspin linearize`: the nonlinear model's finite-difference Jacobian at the circular
//! nominal, end to end, against the consistent 7-state model built independently by
//! `model::ConsistentModel` (the sympy-checked derivation, tests/oracles/dualspin_consistent.py).

use std::process::Command;

#[test]
fn linearize_json_equals_the_consistent_model() {
    let out = Command::new(env!("CARGO_BIN_EXE_dualspin"))
        .args(["linearize", "--json"])
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    let states = v["states"].as_array().unwrap();
    assert_eq!(states.len(), 7);
    let a = v["A"].as_array().unwrap();
    let b = v["B"].as_array().unwrap();
    let model = model::ConsistentModel::new(&model::dimensional_example().unwrap()).circular();
    // Tolerance: 1e-6 of each row's largest entry (issue 5); central differences with Ridders'
    // extrapolation reach ~1e-15 here, so this is loose by design, not by need.
    for i in 0..7 {
        let row_scale = (0..7)
            .map(|j| model.a[(i, j)].abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        for (j, a_ij) in a[i].as_array().unwrap().iter().enumerate() {
            let got = a_ij.as_f64().unwrap();
            assert!(
                (got - model.a[(i, j)]).abs() <= 1e-6 * row_scale,
                "A[{i}][{j}]: {got} vs {}",
                model.a[(i, j)]
            );
        }
        let b_scale = (0..2).map(|j| model.b[(i, j)].abs()).fold(0.0, f64::max);
        for (j, b_ij) in b[i].as_array().unwrap().iter().enumerate() {
            let got = b_ij.as_f64().unwrap();
            assert!(
                (got - model.b[(i, j)]).abs() <= 1e-6 * b_scale.max(1e-300),
                "B[{i}][{j}]"
            );
        }
    }
    // Eigenvalues (docs/physics.md §5): the nutation pair −1.48e−6 ± 3.8686j and the undamped
    // orbital roll–yaw pair ±8.696e−4j.
    let eig: Vec<(f64, f64)> = v["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|z| (z[0].as_f64().unwrap(), z[1].as_f64().unwrap()))
        .collect();
    assert_eq!(eig.len(), 7);
    assert!(
        eig.iter()
            .any(|&(re, im)| (im - 3.868568).abs() < 1e-5 && (re + 1.4811e-6).abs() < 1e-9)
    );
    assert!(
        eig.iter()
            .any(|&(re, im)| (im - 8.6956e-4).abs() < 1e-8 && re.abs() < 1e-12)
    );
}

//! The paper's three loops against python-control 0.10.1 `forced_response`
//! (tests/oracles/sim_closed_loop.py): same plant (Eq. 6, Eq. 3), compensators and signs, the
//! same piecewise-linear doublet, 30 s at dt = 0.01 s, circular equatorial orbit.

mod common;
use common::paper_loop;

use orbit::Orbit;
use scenario::ReferenceInput;
use sim::closed_loop::{InitialState, Integrator, RunConfig, simulate};

const ORACLE: &str = include_str!("../../../tests/oracles/sim_closed_loop.json");

#[test]
fn exact_runs_match_python_control_forced_response() {
    let oracle: serde_json::Value = serde_json::from_str(ORACLE).unwrap();
    let orbit = Orbit::paper(0.0, 0.0).unwrap();
    let corners: Vec<(f64, f64)> = oracle["input_corners"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    for name in ["longitudinal", "lateral", "directional"] {
        let cl = paper_loop(name, &orbit);
        let cfg = RunConfig {
            duration_s: 30.0,
            dt_s: 0.01,
            input: ReferenceInput::Samples {
                points: corners.clone(),
            },
            integrator: Integrator::Exact,
            initial: InitialState::Zero,
            metrics_step_s: None,
        };
        let mut ours: Vec<[f64; 3]> = Vec::new();
        simulate(&cl, &orbit, &cfg, |smp| {
            if smp.index % 50 == 0 {
                ours.push([smp.z[3], smp.z[4], smp.z[5]]);
            }
        })
        .unwrap();
        let o = &oracle["loops"][name];
        for (col, key) in ["phi_rad", "theta_rad", "psi_rad"].iter().enumerate() {
            let want: Vec<f64> = o[*key]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            assert_eq!(want.len(), ours.len());
            let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let err = want
                .iter()
                .zip(&ours)
                .fold(0.0f64, |m, (w, z)| m.max((w - z[col]).abs()));
            // Both are exact first-order-hold recurrences; they differ by the rounding of two
            // matrix exponentials and of 3000 steps: 1e-9 of the largest value.
            assert!(
                err <= 1e-9 * scale,
                "{name} {key}: error {err:e} of {scale:e}"
            );
        }
        // The closed-loop poles agree with numpy's eigenvalues (relative 1e-8).
        let poles = cl.nominal().poles().unwrap();
        for p in o["poles"].as_array().unwrap() {
            let (re, im) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
            let d = poles
                .iter()
                .map(|q| ((q.re - re).powi(2) + (q.im - im).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min);
            assert!(
                d <= 1e-8 * (re * re + im * im).sqrt().max(1e-6),
                "{name}: pole {re}+{im}j"
            );
        }
    }
}

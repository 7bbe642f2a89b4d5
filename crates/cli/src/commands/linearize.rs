//! `dualspin linearize`: the nonlinear model's finite-difference Jacobian at the circular nominal.
//!
//! The nonlinear platform–rotor model (model::nonlinear) of the scenario's physical
//! parameters is linearised by Ridders' central differences about the nominal of a circular
//! equatorial orbit with the scenario's period: body on the stability axes, platform rate
//! (0, n0, 0), rotor at Ω_R0 relative to the platform. Prints A, B (x = [p q r φ θ ψ δΩ],
//! u = [δe δn]), the constant roll-bias term, the eigenvalues and the largest deviation from the
//! consistent 7-state model.

use crate::output::{complex, num};
use anyhow::{Context, Result};
use model::ConsistentModel;
use model::modes::eigenvalues;
use model::nonlinear::{EulerSequence, NonlinearModel, OrbitSample, StabilityFrame, linearize};
use model::states::{CONSISTENT_STATE_NAMES, CONSISTENT_STATES, INPUT_NAMES, INPUTS};
use orbit::{AnomalyAtEpoch, Orbit};
use scenario::Scenario;
use serde_json::json;

/// Runs the command.
pub fn run(scenario: &Scenario, json: bool) -> Result<()> {
    let params = &scenario.spacecraft.physical;
    let model = NonlinearModel::from_params(params).context("nonlinear model")?;
    let orbit = Orbit::from_period(
        scenario.orbit.period_s,
        0.0,
        0.0,
        0.0,
        0.0,
        AnomalyAtEpoch::Mean(0.0),
    )
    .context("circular orbit of the scenario's period")?;
    let sample = OrbitSample::new(&orbit.state_at(0.0), StabilityFrame::Lvlh);
    let seq = EulerSequence::Euler321;
    let lin = linearize(&model, &sample, seq)
        .context("linearisation (the nominal is far from gimbal lock)")?;
    let consistent = ConsistentModel::with_angles(params, seq.angles()).circular();
    let mut worst = 0.0f64;
    for i in 0..CONSISTENT_STATES {
        let row_scale = consistent.a.row(i).amax().max(consistent.b.row(i).amax());
        for j in 0..CONSISTENT_STATES {
            worst = worst.max((lin.a[(i, j)] - consistent.a[(i, j)]).abs() / row_scale);
        }
        for j in 0..INPUTS {
            worst = worst.max((lin.b[(i, j)] - consistent.b[(i, j)]).abs() / row_scale);
        }
    }
    let ev = eigenvalues(&lin.a);
    let rows = |m: &dyn Fn(usize, usize) -> f64, cols: usize| -> Vec<Vec<f64>> {
        (0..CONSISTENT_STATES)
            .map(|i| (0..cols).map(|j| m(i, j)).collect())
            .collect()
    };
    let a = rows(&|i, j| lin.a[(i, j)], CONSISTENT_STATES);
    let b = rows(&|i, j| lin.b[(i, j)], INPUTS);
    if json {
        let doc = json!({
            "model": "nonlinear (model::nonlinear), Ridders central differences",
            "scenario": scenario.name,
            "sequence": "euler321",
            "frame": "lvlh",
            "states": CONSISTENT_STATE_NAMES,
            "inputs": INPUT_NAMES,
            "A": a,
            "B": b,
            "bias": lin.bias.iter().collect::<Vec<_>>(),
            "eigenvalues": ev.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>(),
            "max_row_relative_difference_from_consistent_model": worst,
        });
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    println!(
        "Nonlinear model linearised at the circular nominal (scenario \"{}\", 3-2-1 angles, LVLH)",
        scenario.name
    );
    println!("x = [{}]", CONSISTENT_STATE_NAMES.join(", "));
    println!("u = [{}]\n\nA =", INPUT_NAMES.join(", "));
    print_matrix(&a);
    println!("\nB =");
    print_matrix(&b);
    println!(
        "\nbias (x' = A x + B u + bias) = [{}]",
        lin.bias
            .iter()
            .map(|v| num(*v))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!("\neigenvalues:");
    for z in &ev {
        println!("  {}", complex(z.re, z.im));
    }
    println!(
        "\nlargest difference from the consistent 7-state model: {worst:.1e} of the row scale"
    );
    Ok(())
}

/// Prints a matrix row by row, each entry right-aligned in 12 columns.
fn print_matrix(rows: &[Vec<f64>]) {
    for r in rows {
        println!(
            "  {}",
            r.iter()
                .map(|v| format!("{:>12}", num(*v)))
                .collect::<String>()
        );
    }
}

//! `dualspin linearize`: the nonlinear model's finite-difference Jacobian at the circular nominal.
//!
//! The nonlinear platform–rotor model (model::nonlinear) of the scenario's physical
//! parameters is linearised by Ridders' central differences about the nominal of a circular
//! equatorial orbit with the scenario's period: body on the stability axes, platform rate
//! (0, n0, 0), rotor at Ω_R0 relative to the platform. Prints A, B (x = [p q r φ θ ψ δΩ],
//! u = [δe δn]), the constant roll-bias term, the eigenvalues and the largest deviation from the
//! consistent 7-state model.

use crate::output::outln;
use crate::output::{complex, num};
use anyhow::{Context, Result};
use model::nonlinear::linearize::nominal_jacobian;
use model::states::{CONSISTENT_STATE_NAMES, CONSISTENT_STATES, INPUT_NAMES, INPUTS};
use scenario::Scenario;
use serde_json::json;

/// Runs the command.
pub fn run(scenario: &Scenario, json: bool) -> Result<()> {
    let nj = nominal_jacobian(&scenario.spacecraft.physical, scenario.orbit.period_s)
        .context("linearisation of the nonlinear model at the circular nominal")?;
    let lin = &nj.linearization;
    let worst = nj.max_row_relative_difference_from_consistent_model;
    let ev = &nj.eigenvalues;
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
        crate::output::print_json(&doc)?;
        return Ok(());
    }
    outln!(
        "Nonlinear model linearised at the circular nominal (scenario \"{}\", 3-2-1 angles, LVLH)",
        scenario.name
    );
    outln!("x = [{}]", CONSISTENT_STATE_NAMES.join(", "));
    outln!("u = [{}]\n\nA =", INPUT_NAMES.join(", "));
    print_matrix(&a)?;
    outln!("\nB =");
    print_matrix(&b)?;
    outln!(
        "\nbias (x' = A x + B u + bias) = [{}]",
        lin.bias
            .iter()
            .map(|v| num(*v))
            .collect::<Vec<_>>()
            .join(", ")
    );
    outln!("\neigenvalues:");
    for z in ev {
        outln!("  {}", complex(z.re, z.im));
    }
    outln!("\nlargest difference from the consistent 7-state model: {worst:.1e} of the row scale");
    Ok(())
}

/// Prints a matrix row by row, each entry right-aligned in 12 columns.
fn print_matrix(rows: &[Vec<f64>]) -> Result<()> {
    for r in rows {
        outln!(
            "  {}",
            r.iter()
                .map(|v| format!("{:>12}", num(*v)))
                .collect::<String>()
        );
    }
    Ok(())
}

//! The **structural** modes of a loop: plant modes no compensator on its channel can move,
//! found exactly from the sparsity of the plant, and the reduced loop that holds the rest.
//!
//! # Method (exact, no tolerance)
//! With an edge `j → i` whenever `A[i][j] ≠ 0` (`ẋ_i` depends on `x_j`):
//! - `R`: the states reachable from δe (those with `B[i][δe] ≠ 0`, and everything downstream);
//! - `O`: the states that reach the sensed output (those it reads, and everything upstream).
//!
//! Then `A[Rᶜ, R] = 0` and `A[O, Oᶜ] = 0`, so with the states ordered
//! `(R ∩ O, R ∩ Oᶜ, Rᶜ ∩ Oᶜ, Rᶜ ∩ O)` the plant is block triangular in the structural Kalman
//! form: the eigenvalues of `A[F, F]`, `F = (R ∩ O)ᶜ`, are closed-loop poles for every
//! compensator (feedback only adds terms `B[R]·(…)·C[O]`). These are the structural modes; the
//! movable ones are the closed-loop poles of the reduced plant `(A[M, M], B[M], ·)`,
//! `M = R ∩ O`, whose transfer function `y/δe` is the plant's.
//!
//! On the paper's plants the structural modes are the integrators the loop cannot see: the yaw
//! angle `ψ̇ = r` (no state depends on ψ) in every loop, and on Eq. 2 the roll angle too (and
//! in the p- and r-loops the pitch angle). A mode that is unobservable only through a numerical
//! coincidence of non-zero entries (the consistent model's orbital roll–yaw pair `±j n0`, whose
//! eigenvector has no body rates) is *not* structural: it is measured like any other mode, and
//! it bounds what the all-modes criteria can reach.

use crate::{DesignError, Loop};
use lti::{Complex64, StateSpace};
use model::states::DELTA_E;
use nalgebra::DMatrix;

/// A loop split into its structural modes and the reduced loop of its movable ones.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSplit {
    /// The loop on the reduced plant: same name, sensed state, compensator and sign; its plant
    /// keeps the states `movable_states` and maps them back onto every full state as outputs.
    pub reduced: Loop,
    /// Indices of the plant states in `R ∩ O` (module docs).
    pub movable_states: Vec<usize>,
    /// Eigenvalues of `A[F, F]`: the structural modes.
    pub structural: Vec<Complex64>,
    /// Eigenvalues of `A[M, M]`: the reduced plant's open-loop poles, against which a
    /// closed-loop pole is found to be placed by the loop or left where it was
    /// ([`evaluate::MovablePoles`](super::evaluate::MovablePoles)).
    pub reduced_plant_poles: Vec<Complex64>,
    /// Transmission zeros of the reduced plant's channel δe → sensed state: where the loop's
    /// branches end at high gain.
    pub reduced_plant_zeros: Vec<Complex64>,
}

/// States reachable along edges `j → i` for `A[i][j] ≠ 0` (`forward`) or against them.
fn closure(a: &DMatrix<f64>, start: &[usize], forward: bool) -> Vec<bool> {
    let n = a.nrows();
    let mut seen = vec![false; n];
    let mut stack: Vec<usize> = start.to_vec();
    for &s in start {
        seen[s] = true;
    }
    while let Some(k) = stack.pop() {
        for other in 0..n {
            let edge = if forward {
                a[(other, k)] != 0.0
            } else {
                a[(k, other)] != 0.0
            };
            if edge && !seen[other] {
                seen[other] = true;
                stack.push(other);
            }
        }
    }
    seen
}

/// Splits `lp` into its structural modes and reduced loop (module docs).
pub fn split(lp: &Loop) -> Result<ChannelSplit, DesignError> {
    let plant = lp.plant();
    let (a, b) = (plant.a(), plant.b());
    let n = a.nrows();
    let sensed = lp.sensed().index();
    let inputs: Vec<usize> = (0..n).filter(|&i| b[(i, DELTA_E)] != 0.0).collect();
    let reach = closure(a, &inputs, true);
    let seen_by_sensor: Vec<usize> = (0..n).filter(|&j| plant.c()[(sensed, j)] != 0.0).collect();
    let observe = closure(a, &seen_by_sensor, false);
    let movable: Vec<usize> = (0..n).filter(|&i| reach[i] && observe[i]).collect();
    let fixed: Vec<usize> = (0..n).filter(|&i| !(reach[i] && observe[i])).collect();
    let sub = |rows: &[usize], cols: &[usize]| {
        DMatrix::from_fn(rows.len(), cols.len(), |i, j| a[(rows[i], cols[j])])
    };
    let structural = if fixed.is_empty() {
        Vec::new()
    } else {
        let f = fixed.len();
        StateSpace::new(
            sub(&fixed, &fixed),
            DMatrix::zeros(f, 1),
            DMatrix::zeros(1, f),
            DMatrix::zeros(1, 1),
        )?
        .poles()?
    };
    let m = movable.len();
    let b_m = DMatrix::from_fn(m, b.ncols(), |i, j| b[(movable[i], j)]);
    let c_m = DMatrix::from_fn(plant.n_outputs(), m, |o, j| plant.c()[(o, movable[j])]);
    let d = plant.d().clone();
    let reduced_plant = StateSpace::new(sub(&movable, &movable), b_m, c_m, d)?;
    let reduced_plant_poles = reduced_plant.poles()?;
    let channel = StateSpace::new(
        reduced_plant.a().clone(),
        reduced_plant.b().columns(DELTA_E, 1).into_owned(),
        reduced_plant.c().rows(sensed, 1).into_owned(),
        reduced_plant
            .d()
            .view((sensed, DELTA_E), (1, 1))
            .into_owned(),
    )?;
    let reduced_plant_zeros = channel.zeros()?;
    let reduced = Loop::new(
        lp.name(),
        lp.model(),
        reduced_plant,
        lp.sensed(),
        lp.compensator().clone(),
        lp.feedback(),
    )?;
    Ok(ChannelSplit {
        reduced,
        movable_states: movable,
        structural,
        reduced_plant_poles,
        reduced_plant_zeros,
    })
}

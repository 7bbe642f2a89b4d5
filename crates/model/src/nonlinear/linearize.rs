//! Linearisation of the nonlinear model by central finite differences with step-size control
//! (Ridders' extrapolation).
//!
//! # Coordinates
//! The linear models' state x = [p q r φ θ ψ δΩ] and inputs u = [δe δn] are mapped to a
//! nonlinear state by [`NonlinearModel::state_from_linear`] at a fixed orbit sample (the
//! linearisation time), and ẋ by [`NonlinearModel::linear_state_rate`]. δn enters as the frame
//! rate: ν̇ = ν̇₀ − δn (the paper's δn = n0 − ν̇ with ν̇₀ = n0 on the circular nominal).
//!
//! # Nominal and bias
//! The nominal is x = 0, u = 0: body on S, ω = (0, n0, 0), Ω = Ω_R0. It is **not** an
//! equilibrium: f(0) is the constant roll torque bias −(n0² + 3w2) I_YZ / J_x in the ṗ row
//! (docs/physics.md §4.5), returned as [`Linearization::bias`], so ẋ ≈ A x + B u + bias — the
//! affine form of [`crate::ConsistentModel`].
//!
//! # Step-size control
//! Ridders' method (Numerical Recipes 3rd ed. §5.7, `dfridr`): central differences at steps
//! h₀, h₀/1.4, h₀/1.4², … are extrapolated to h → 0 in a Neville tableau; for **each entry** the
//! estimate with the smallest error estimate is kept, and a column's tableau stops when the
//! error grows by more than a factor 2 (round-off has taken over). The initial steps
//! ([`initial_step`]) are large enough that round-off (ε|f|/h) is negligible; the extrapolation
//! removes the truncation error. The error estimates are returned with the matrices.

use super::attitude::EulerSequence;
use super::frame::OrbitSample;
use super::model::NonlinearModel;
use crate::DualspinError;
use crate::consistent::{ConsistentA, ConsistentB, ConsistentVector};
use crate::paper_form::{PaperA, PaperB};
use crate::states::{CONSISTENT_STATES, DELTA_E, DELTA_OMEGA, INPUTS, P, Q, R};

/// Ridders' step ratio (NR's `CON`).
const STEP_RATIO: f64 = 1.4;
/// Tableau size (NR's `NTAB`): the smallest step is h₀/1.4⁹ ≈ h₀/21.
const TABLE_SIZE: usize = 10;
/// Stop when the error estimate grows past this factor (NR's `SAFE`).
const SAFE: f64 = 2.0;

/// A linearisation about the nominal: ẋ ≈ A x + B u + bias, with Ridders' error estimates.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// ∂ẋ/∂x at the nominal.
    pub a: ConsistentA,
    /// ∂ẋ/∂u at the nominal (columns δe, δn).
    pub b: ConsistentB,
    /// ẋ at the nominal (the roll torque bias in the ṗ row).
    pub bias: ConsistentVector,
    /// Error estimates of A's entries.
    pub a_error: ConsistentA,
    /// Error estimates of B's entries.
    pub b_error: ConsistentB,
}

/// The first step h₀ of a variable: 1e-2 rad for angles (the cubic terms of sin θ give a
/// truncation error ~h²/6 before extrapolation), 1e-3 rad/s for body rates (quadratic terms
/// cancel exactly in central differences), 1e-2 rad/s for δΩ, 1 V for δe and 1e-4 rad/s for δn
/// (both enter linearly).
pub fn initial_step(variable: usize) -> f64 {
    match variable {
        P | Q | R => 1e-3,
        DELTA_OMEGA => 1e-2,
        v if v < CONSISTENT_STATES => 1e-2,
        v if v == CONSISTENT_STATES + DELTA_E => 1.0,
        _ => 1e-4,
    }
}

/// One Ridders derivative of the vector function `f` along a variable, entry by entry.
fn ridders<F: FnMut(f64) -> ConsistentVector>(
    mut f: F,
    h0: f64,
) -> (ConsistentVector, ConsistentVector) {
    let central = |f: &mut F, h: f64| (f(h) - f(-h)) / (2.0 * h);
    let mut table = [[ConsistentVector::zeros(); TABLE_SIZE]; TABLE_SIZE];
    let mut best = ConsistentVector::zeros();
    let mut err = ConsistentVector::repeat(f64::INFINITY);
    let mut h = h0;
    table[0][0] = central(&mut f, h);
    best.copy_from(&table[0][0]);
    for i in 1..TABLE_SIZE {
        h /= STEP_RATIO;
        table[0][i] = central(&mut f, h);
        let mut fac = STEP_RATIO * STEP_RATIO;
        for j in 1..=i {
            table[j][i] = (table[j - 1][i] * fac - table[j - 1][i - 1]) / (fac - 1.0);
            fac *= STEP_RATIO * STEP_RATIO;
            for n in 0..CONSISTENT_STATES {
                let e = (table[j][i][n] - table[j - 1][i][n])
                    .abs()
                    .max((table[j][i][n] - table[j - 1][i - 1][n]).abs());
                if e <= err[n] {
                    err[n] = e;
                    best[n] = table[j][i][n];
                }
            }
        }
        let grew = (0..CONSISTENT_STATES)
            .all(|n| (table[i][i][n] - table[i - 1][i - 1][n]).abs() >= SAFE * err[n]);
        if grew {
            break;
        }
    }
    (best, err)
}

/// Linearises `model` about the nominal at orbit sample `orbit`, with angles `seq`.
/// `None` only at gimbal lock, which the nominal (all angles 0) is far from.
pub fn linearize(
    model: &NonlinearModel,
    orbit: &OrbitSample,
    seq: EulerSequence,
) -> Option<Linearization> {
    let eval = |x: &ConsistentVector, de: f64, dn: f64| {
        let sample = orbit.with_frame_rate(orbit.frame_rate_rad_s - dn);
        let s = model.state_from_linear(x, &sample, seq);
        model.linear_state_rate(&s, &sample, seq, de)
    };
    let zero = ConsistentVector::zeros();
    let bias = eval(&zero, 0.0, 0.0)?;
    let mut ok = true;
    let mut a = ConsistentA::zeros();
    let mut a_error = ConsistentA::zeros();
    for j in 0..CONSISTENT_STATES {
        let (col, err) = ridders(
            |h| {
                let mut x = zero;
                x[j] = h;
                eval(&x, 0.0, 0.0).unwrap_or_else(|| {
                    ok = false;
                    zero
                })
            },
            initial_step(j),
        );
        a.set_column(j, &col);
        a_error.set_column(j, &err);
    }
    let mut b = ConsistentB::zeros();
    let mut b_error = ConsistentB::zeros();
    for u in 0..INPUTS {
        let (col, err) = ridders(
            |h| {
                let (de, dn) = if u == DELTA_E { (h, 0.0) } else { (0.0, h) };
                eval(&zero, de, dn).unwrap_or_else(|| {
                    ok = false;
                    zero
                })
            },
            initial_step(CONSISTENT_STATES + u),
        );
        b.set_column(u, &col);
        b_error.set_column(u, &err);
    }
    ok.then_some(Linearization {
        a,
        b,
        bias,
        a_error,
        b_error,
    })
}

impl Linearization {
    /// The paper's reduction: δΩ eliminated with δH_Y = 0, δΩ = −[(I_Y+I_S) q + I_YZ r]/I_S
    /// (for n0 = 0 without gravity gradient this gives the paper-form rows, docs/physics.md §2).
    pub fn eliminate_rotor_rate(
        &self,
        jy_total_kgm2: f64,
        iyz_kgm2: f64,
        is_kgm2: f64,
    ) -> (PaperA, PaperB) {
        let mut c = [0.0; 6];
        c[Q] = -jy_total_kgm2 / is_kgm2;
        c[R] = -iyz_kgm2 / is_kgm2;
        let a6 = PaperA::from_fn(|i, j| self.a[(i, j)] + self.a[(i, DELTA_OMEGA)] * c[j]);
        let b6 = PaperB::from_fn(|i, j| self.b[(i, j)]);
        (a6, b6)
    }
}

/// The nonlinear model's Jacobian at the circular equatorial nominal of period `period_s`
/// (3-2-1 angles, LVLH frame), checked against the consistent 7-state model: what
/// `dualspin linearize` prints.
#[derive(Debug, Clone, PartialEq)]
pub struct NominalJacobian {
    /// The linearisation.
    pub linearization: Linearization,
    /// Eigenvalues of A, sorted by real then imaginary part.
    pub eigenvalues: Vec<num_complex::Complex64>,
    /// The largest |A_nl − A_consistent| (and the same for B) of a row, relative to that row's
    /// largest entry of the consistent model's [A B], over all rows.
    pub max_row_relative_difference_from_consistent_model: f64,
}

/// [`NominalJacobian`] of the vehicle `params` in a circular orbit of period `period_s`.
pub fn nominal_jacobian(
    params: &crate::params::PhysicalParams,
    period_s: f64,
) -> Result<NominalJacobian, DualspinError> {
    let model = NonlinearModel::from_params(params)?;
    let orbit = orbit::Orbit::from_period(
        period_s,
        0.0,
        0.0,
        0.0,
        0.0,
        orbit::AnomalyAtEpoch::Mean(0.0),
    )?;
    let sample = OrbitSample::new(&orbit.state_at(0.0), crate::ReferenceFrame::Lvlh);
    let seq = EulerSequence::Euler321;
    let lin = linearize(&model, &sample, seq).ok_or(DualspinError::GimbalLock)?;
    let consistent = crate::ConsistentModel::with_angles(params, seq.into()).circular();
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
    Ok(NominalJacobian {
        eigenvalues: crate::modes::eigenvalues(&lin.a),
        linearization: lin,
        max_row_relative_difference_from_consistent_model: worst,
    })
}

//! State and input names and indices of the linear models.
//!
//! Paper form (6 states, Muliadi–Jenie–Budiyono Eq. 1): x = [p q r φ_S θ_S ψ_S].
//! Consistent model (7 states, docs/physics.md §5): x = [p q r φ θ ψ δΩ].
//! Both: u = [δe δn].
//!
//! * p, q, r (rad/s): perturbations of the platform's inertial angular rate, in platform body
//!   axes, about the nominal (0, n0, 0) (n0 = 0 in the paper's reduction).
//! * φ, θ, ψ (rad): small roll, pitch, yaw of the body relative to the stability axes S
//!   (Z_S nadir, Y_S = +orbit normal = spin/pitch axis, X_S = Y_S × Z_S).
//! * δΩ (rad/s): rotor rate relative to the platform, minus its nominal Ω_R0.
//! * δe (V): armature voltage deviation of the despin motor from its stationary value e0.
//! * δn (rad/s): the paper's orbital drift rate δn = n0 − ν̇ (mean motion minus frame rate).

/// State index of p (roll rate perturbation, rad/s), in both models.
pub const P: usize = 0;
/// State index of q (pitch/spin-axis rate perturbation, rad/s), in both models.
pub const Q: usize = 1;
/// State index of r (yaw rate perturbation, rad/s), in both models.
pub const R: usize = 2;
/// State index of φ (roll angle, rad), in both models.
pub const PHI: usize = 3;
/// State index of θ (pitch angle, rad), in both models.
pub const THETA: usize = 4;
/// State index of ψ (yaw angle, rad), in both models.
pub const PSI: usize = 5;
/// State index of δΩ (relative rotor rate perturbation, rad/s), consistent model only.
pub const DELTA_OMEGA: usize = 6;

/// Input index of δe (armature voltage deviation, V).
pub const DELTA_E: usize = 0;
/// Input index of δn (orbital drift rate n0 − ν̇, rad/s).
pub const DELTA_N: usize = 1;

/// Number of states of the paper-form model.
pub const PAPER_STATES: usize = 6;
/// Number of states of the consistent model.
pub const CONSISTENT_STATES: usize = 7;
/// Number of inputs of both models.
pub const INPUTS: usize = 2;

/// Names of the paper-form states, with units, in index order.
pub const PAPER_STATE_NAMES: [&str; PAPER_STATES] = [
    "p (rad/s)",
    "q (rad/s)",
    "r (rad/s)",
    "phi_S (rad)",
    "theta_S (rad)",
    "psi_S (rad)",
];

/// Names of the consistent-model states, with units, in index order.
pub const CONSISTENT_STATE_NAMES: [&str; CONSISTENT_STATES] = [
    "p (rad/s)",
    "q (rad/s)",
    "r (rad/s)",
    "phi (rad)",
    "theta (rad)",
    "psi (rad)",
    "delta_Omega (rad/s)",
];

/// Names of the inputs, with units, in index order.
pub const INPUT_NAMES: [&str; INPUTS] = ["delta_e (V)", "delta_n (rad/s)"];

//! The design crate's one error type.

use lti::LtiError;

/// Errors from building or evaluating compensators and loops.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// A linear-systems operation failed.
    #[error(transparent)]
    Lti(#[from] LtiError),
    /// A compensator is improper (more zeros than poles): it cannot be realised.
    #[error("compensator has {zeros} zeros but only {poles} poles; add poles so it is proper")]
    ImproperCompensator {
        /// Number of zeros.
        zeros: usize,
        /// Number of poles.
        poles: usize,
    },
    /// Complex zeros or poles must come in conjugate pairs so the compensator is real.
    #[error("{what}: complex value {re}{im:+}j has no conjugate partner")]
    UnpairedComplex {
        /// `zeros` or `poles`.
        what: &'static str,
        /// Real part.
        re: f64,
        /// Imaginary part.
        im: f64,
    },
    /// A value was not finite or out of range.
    #[error("{what}: expected {expected}, found {found}")]
    InvalidArgument {
        /// Which argument.
        what: &'static str,
        /// What was expected.
        expected: &'static str,
        /// What was found.
        found: String,
    },
    /// The sensed state index does not exist in the plant.
    #[error("sensed state index {index} out of range: the plant has {n_states} states")]
    SensedStateOutOfRange {
        /// Index requested.
        index: usize,
        /// Number of plant states.
        n_states: usize,
    },
}

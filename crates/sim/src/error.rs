//! The crate's one error type.

/// Errors of the simulation crate, structured so callers can report what failed and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// An argument was outside its valid range.
    #[error("{what}: expected {expected}, found {found}")]
    InvalidArgument {
        /// Which argument.
        what: &'static str,
        /// What was expected.
        expected: &'static str,
        /// What was found.
        found: String,
    },
    /// A vector or matrix had the wrong size.
    #[error("{what}: expected dimension {expected}, found {found}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Size found.
        found: usize,
    },
    /// The state or its derivative became NaN or infinite.
    #[error("state is not finite at t = {t_s} s")]
    NonFiniteState {
        /// Time of the failure.
        t_s: f64,
    },
    /// The adaptive step fell below the resolution of the time variable.
    #[error("step size {step_s} s too small at t = {t_s} s")]
    StepSizeTooSmall {
        /// Time reached.
        t_s: f64,
        /// Step size at the failure.
        step_s: f64,
    },
    /// The step budget was spent before the end time.
    #[error("maximum of {max_steps} steps reached at t = {t_s} s")]
    MaxStepsExceeded {
        /// Time reached.
        t_s: f64,
        /// The budget.
        max_steps: u64,
    },
    /// An error of the linear-systems crate.
    #[error(transparent)]
    Lti(#[from] lti::LtiError),
}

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
    /// A study's override (a field of [`crate::study::Overrides`]) is outside its valid range.
    #[error("{field}: expected {expected}, found {found}")]
    InvalidOverride {
        /// The [`crate::study::Overrides`] field.
        field: &'static str,
        /// What was expected.
        expected: String,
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
    /// The run's observer asked it to stop ([`crate::closed_loop::simulate_while`],
    /// [`crate::study::Study::run_while`]): a cancelled run, not a failed one.
    #[error("the run was cancelled at t = {t_s} s")]
    Cancelled {
        /// The last time reached, s.
        t_s: f64,
    },
    /// The reader of an output written through (standard output, a pipe) went away
    /// (`… --csv - | head`): the command ends quietly, as Unix tools do.
    #[error("{path}: closed by its reader")]
    OutputClosed {
        /// The output.
        path: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// A line of an input file could not be parsed.
    #[error("{path}, line {line}: {reason}")]
    InputFile {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// An error of the scenario crate (a scenario field or a reference input).
    #[error(transparent)]
    Scenario(#[from] scenario::ScenarioError),
    /// The Floquet analysis ([`crate::floquet`]) did not converge: `stage` names the step
    /// (the periodic orthogonal iteration, or a cluster's Schur form), `spread` the largest
    /// spread of ln|λ| left inside one cluster (NaN when not applicable).
    #[error(
        "Floquet multipliers: {stage} did not converge after {iterations} iterations (largest cluster spread of ln|λ|: {spread})"
    )]
    FloquetNoConvergence {
        /// The step that did not converge.
        stage: &'static str,
        /// Iterations (period sweeps, or QR iterations) spent.
        iterations: usize,
        /// The largest spread of ln|λ| inside one cluster at the end.
        spread: f64,
    },
    /// An error of the orbit crate.
    #[error(transparent)]
    Orbit(#[from] orbit::OrbitError),
    /// An error of the satellite-model crate.
    #[error(transparent)]
    Dualspin(#[from] model::DualspinError),
    /// An error of the design crate.
    #[error(transparent)]
    Design(#[from] design::DesignError),
    /// An error of the linear-systems crate.
    #[error(transparent)]
    Lti(#[from] lti::LtiError),
}

//! The crate's one error type.

/// Errors of a campaign: bad settings (named), unreadable or foreign result files, and the
/// errors of the crates below.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MonteCarloError {
    /// A setting of the campaign is outside its valid range.
    #[error("{field}: expected {expected}, found {found}")]
    Invalid {
        /// The flag or field.
        field: &'static str,
        /// What was expected.
        expected: String,
        /// What was found.
        found: String,
    },
    /// A dispersion of the scenario's `[montecarlo]` section does not apply to this campaign.
    #[error("{field}: expected {expected}")]
    Dispersion {
        /// The scenario field (`montecarlo.dispersions.<parameter>`).
        field: String,
        /// What was expected, and how to fix it.
        expected: String,
    },
    /// A result file could not be read, written or understood.
    #[error("{path}: {reason}")]
    File {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// A result directory holds files of another campaign, or not all of this one.
    #[error("{dir}: {reason}")]
    Campaign {
        /// The directory.
        dir: String,
        /// What does not match, and how to fix it.
        reason: String,
    },
    /// A nominal run could not be built.
    #[error(transparent)]
    Sim(#[from] sim::SimError),
    /// The scenario rejected a value.
    #[error(transparent)]
    Scenario(#[from] scenario::ScenarioError),
    /// The tuner failed on the nominal loop.
    #[error("tuning the {loop_name} loop: {reason}")]
    Tuning {
        /// The loop.
        loop_name: String,
        /// The tuner's error.
        reason: String,
    },
}

impl MonteCarloError {
    pub(crate) fn file(path: &std::path::Path, reason: impl std::fmt::Display) -> Self {
        MonteCarloError::File {
            path: path.display().to_string(),
            reason: reason.to_string(),
        }
    }
}

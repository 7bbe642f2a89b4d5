//! The report crate's one error type.

use std::path::PathBuf;

/// Errors from drawing figures, computing report content and writing documents.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A figure's data cannot be drawn (empty, non-finite or inconsistent).
    #[error("figure {figure}: {problem}")]
    BadFigureData {
        /// The figure's title or id.
        figure: String,
        /// What is wrong with the data.
        problem: String,
    },
    /// The plotting backend failed.
    #[error("figure {figure}: drawing failed: {reason}")]
    Draw {
        /// The figure's title or id.
        figure: String,
        /// The backend's message.
        reason: String,
    },
    /// Reading or writing a file failed.
    #[error("{action} {path}: {source}")]
    Io {
        /// What was being done (`create`, `write`, `rename`, `remove`).
        action: &'static str,
        /// The path involved.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The output directory's path has no usable parent or file name.
    #[error("output directory {path}: {problem}")]
    BadOutputDir {
        /// The path given.
        path: PathBuf,
        /// Why it cannot be used.
        problem: &'static str,
    },
    /// A figure, table or data file name is not a plain file name or is used twice.
    #[error("output name {name:?}: {problem}")]
    BadName {
        /// The offending name.
        name: String,
        /// Why it is refused.
        problem: &'static str,
    },
    /// A linear-systems computation failed.
    #[error("{what}: {source}")]
    Lti {
        /// What was being computed.
        what: String,
        /// The cause.
        #[source]
        source: lti::LtiError,
    },
    /// The audit's computation failed.
    #[error("audit: {0}")]
    Audit(#[from] audit::AuditError),
    /// The scenario could not be built or analysed.
    #[error("scenario: {0}")]
    Scenario(#[from] scenario::ScenarioError),
    /// JSON serialisation of a figure's data failed.
    #[error("serialising {what}: {reason}")]
    Serialize {
        /// What was serialised.
        what: String,
        /// The serialiser's message.
        reason: String,
    },
}

impl ReportError {
    /// A [`ReportError::Lti`] naming what was computed.
    pub fn lti(what: impl Into<String>) -> impl FnOnce(lti::LtiError) -> Self {
        let what = what.into();
        move |source| ReportError::Lti { what, source }
    }

    /// A [`ReportError::Serialize`] naming what was serialised.
    pub fn serialize(what: impl Into<String>) -> impl FnOnce(serde_json::Error) -> Self {
        let what = what.into();
        move |e| ReportError::Serialize {
            what,
            reason: e.to_string(),
        }
    }
}

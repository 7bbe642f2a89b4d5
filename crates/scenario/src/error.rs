//! The scenario crate's one error type. Every variant names the field (as a dotted TOML path,
//! `loops.lateral.poles[1]`), what was expected and what was found, so a user can fix the file.

/// Errors from reading and validating a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario file {path}: {reason}")]
    Io {
        /// The path given.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The file is not valid TOML.
    #[error("scenario is not valid TOML: {message}")]
    Syntax {
        /// The parser's message, with line and column.
        message: String,
    },
    /// A field has the wrong type.
    #[error("{field}: expected {expected}, found {found}")]
    WrongType {
        /// Dotted path of the field.
        field: String,
        /// What was expected.
        expected: &'static str,
        /// What was found, as written.
        found: String,
    },
    /// A required field is missing.
    #[error("{field}: missing; expected {expected}")]
    Missing {
        /// Dotted path of the field.
        field: String,
        /// What was expected.
        expected: &'static str,
    },
    /// A field that the format does not know.
    #[error("{field}: unknown field; valid fields here are: {valid}")]
    UnknownField {
        /// Dotted path of the field.
        field: String,
        /// The valid keys, comma separated.
        valid: String,
    },
    /// A value outside its valid range.
    #[error("{field}: expected {expected}, found {found}")]
    OutOfRange {
        /// Dotted path of the field.
        field: String,
        /// The valid range, in words.
        expected: String,
        /// The value found.
        found: String,
    },
    /// A choice that is not one of the valid ones.
    #[error("{field}: expected one of {valid}, found \"{found}\"")]
    InvalidChoice {
        /// Dotted path of the field.
        field: String,
        /// The value found.
        found: String,
        /// The valid values, comma separated.
        valid: String,
    },
    /// The values are individually valid but the model they describe is not.
    #[error("{field}: {reason}")]
    Model {
        /// Dotted path of the section.
        field: String,
        /// What the model rejected.
        reason: String,
    },
    /// A reference-input file could not be read.
    #[error("cannot read input file {path}: {reason}")]
    InputIo {
        /// The path given.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// A reference-input file is malformed.
    #[error("input file {path}, line {line}: {reason}")]
    InputFile {
        /// The path given.
        path: String,
        /// The 1-based line (0: the file as a whole).
        line: usize,
        /// What is wrong.
        reason: String,
    },
}

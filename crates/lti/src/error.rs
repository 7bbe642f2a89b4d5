//! The crate's one error type.

/// Errors of the linear-systems crate. Variants are structured so callers can report which
/// argument was wrong and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LtiError {
    /// A matrix had the wrong shape.
    #[error("{what}: expected {expected_rows}x{expected_cols}, found {rows}x{cols}")]
    Dimension {
        /// Which matrix or argument.
        what: &'static str,
        /// Expected rows.
        expected_rows: usize,
        /// Expected columns.
        expected_cols: usize,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
    },
    /// A polynomial that must be nonzero was the zero polynomial.
    #[error("{what}: the zero polynomial is not allowed here")]
    ZeroPolynomial {
        /// Which polynomial.
        what: &'static str,
    },
    /// A value was not finite.
    #[error("{what}: expected a finite number, found {value}")]
    NotFinite {
        /// Which value.
        what: &'static str,
        /// The value found.
        value: f64,
    },
    /// A numerical algorithm did not converge.
    #[error("{algorithm} did not converge after {iterations} iterations")]
    NoConvergence {
        /// The algorithm.
        algorithm: &'static str,
        /// Iterations spent.
        iterations: usize,
    },
    /// A transfer function was improper where a proper one is needed.
    #[error(
        "transfer function is not proper: numerator degree {num_degree} > denominator degree {den_degree}"
    )]
    NotProper {
        /// Numerator degree.
        num_degree: usize,
        /// Denominator degree.
        den_degree: usize,
    },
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
    /// A transfer function has a pole at the origin where a finite value (DC gain) is asked.
    #[error("pole of multiplicity {multiplicity} at s = 0: the DC gain is infinite")]
    PoleAtOrigin {
        /// Multiplicity of the pole left at the origin after exact cancellation.
        multiplicity: usize,
    },
    /// An input or output index was out of range.
    #[error("{what} index {index} out of range (there are {count})")]
    IndexOutOfRange {
        /// Which index (input, output, state).
        what: &'static str,
        /// The index given.
        index: usize,
        /// How many there are.
        count: usize,
    },
    /// The system pencil `[[A - sI, B], [C, D]]` loses rank for every `s` (the transfer
    /// matrix is singular), so transmission zeros are not defined.
    #[error("system pencil is rank deficient for every s: transmission zeros are undefined")]
    SingularPencil,
}

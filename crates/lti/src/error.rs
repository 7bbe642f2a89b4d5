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
    #[error("transfer function is not proper: numerator degree {num_degree} > denominator degree {den_degree}")]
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
}

//! Real polynomials in ascending-power storage.

/// A polynomial with real coefficients, `c[0] + c[1] s + ... + c[n] s^n`.
///
/// Invariant: trailing (highest-power) zero coefficients are trimmed, so `degree()` is exact;
/// the zero polynomial is stored as an empty vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Polynomial {
    coeffs: Vec<f64>,
}

impl Polynomial {
    /// From ascending coefficients; trailing exact zeros are trimmed.
    pub fn new(mut coeffs: Vec<f64>) -> Self {
        while coeffs.last() == Some(&0.0) {
            coeffs.pop();
        }
        Self { coeffs }
    }

    /// Ascending coefficients.
    pub fn coeffs(&self) -> &[f64] {
        &self.coeffs
    }
}

//! SISO transfer functions `num(s) / den(s)`.

use crate::{LtiError, Polynomial};

/// A SISO transfer function. Invariant: the denominator is not the zero polynomial.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    num: Polynomial,
    den: Polynomial,
}

impl TransferFunction {
    /// From numerator and denominator polynomials.
    pub fn new(num: Polynomial, den: Polynomial) -> Result<Self, LtiError> {
        if den.coeffs().is_empty() {
            return Err(LtiError::ZeroPolynomial { what: "denominator" });
        }
        Ok(Self { num, den })
    }
    /// Numerator.
    pub fn num(&self) -> &Polynomial {
        &self.num
    }
    /// Denominator.
    pub fn den(&self) -> &Polynomial {
        &self.den
    }
}

//! SISO transfer functions `G(s) = num(s) / den(s)`.
//!
//! Conventions:
//! - Interconnections: `series(G, H) = G H`, `parallel(G, H) = G + H`, and
//!   `feedback(G, H, sign) = G / (1 - sign.factor() G H)`, i.e. `G / (1 + G H)` for
//!   [`FeedbackSign::Negative`] (`u = r - H y`). Polynomial forms: `num = N_g D_h`,
//!   `den = D_g D_h - sign.factor() N_g N_h`. No cancellation is done implicitly; call
//!   [`TransferFunction::minreal`] for that.
//! - Zero-pole-gain form `G(s) = k prod (s - z_i) / prod (s - p_j)`; `k` is the ratio of the
//!   leading coefficients ([`TransferFunction::zpk_gain`]).

pub(crate) mod minreal;

pub use minreal::{Cancellation, MINREAL_DEFAULT_TOL};

use crate::{Complex64, FeedbackSign, LtiError, Polynomial};

/// A SISO transfer function. Invariant: the denominator is not the zero polynomial and every
/// coefficient is finite.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    num: Polynomial,
    den: Polynomial,
}

impl TransferFunction {
    /// From numerator and denominator polynomials.
    pub fn new(num: Polynomial, den: Polynomial) -> Result<Self, LtiError> {
        if den.coeffs().is_empty() {
            return Err(LtiError::ZeroPolynomial {
                what: "denominator",
            });
        }
        for (what, p) in [("numerator", &num), ("denominator", &den)] {
            if let Some(v) = p.coeffs().iter().find(|v| !v.is_finite()) {
                return Err(LtiError::NotFinite { what, value: *v });
            }
        }
        Ok(Self { num, den })
    }

    /// From descending coefficients (numpy / MATLAB / python-control order).
    pub fn from_descending(num: &[f64], den: &[f64]) -> Result<Self, LtiError> {
        Self::new(
            Polynomial::from_descending(num),
            Polynomial::from_descending(den),
        )
    }

    /// The constant (static gain) transfer function `k`.
    pub fn gain_only(k: f64) -> Result<Self, LtiError> {
        Self::new(Polynomial::constant(k), Polynomial::constant(1.0))
    }

    /// From zeros, poles and gain: `k prod (s - z_i) / prod (s - p_j)`. Complex zeros and poles
    /// must come in conjugate pairs (checked as in [`Polynomial::try_from_roots`]).
    pub fn zpk(zeros: &[Complex64], poles: &[Complex64], k: f64) -> Result<Self, LtiError> {
        Self::new(
            Polynomial::try_from_roots(zeros)?.scale(k),
            Polynomial::try_from_roots(poles)?,
        )
    }

    /// Numerator.
    pub fn num(&self) -> &Polynomial {
        &self.num
    }
    /// Denominator.
    pub fn den(&self) -> &Polynomial {
        &self.den
    }

    /// Whether `deg num <= deg den` (the zero transfer function is proper).
    pub fn is_proper(&self) -> bool {
        self.num.is_zero() || self.num.degree() <= self.den.degree()
    }

    /// Whether `deg num < deg den` (the zero transfer function is strictly proper).
    pub fn is_strictly_proper(&self) -> bool {
        self.num.is_zero() || self.num.degree() < self.den.degree()
    }

    /// Poles: roots of the denominator (see [`Polynomial::roots`]).
    pub fn poles(&self) -> Result<Vec<Complex64>, LtiError> {
        self.den.roots()
    }

    /// Zeros: roots of the numerator; none for the zero transfer function.
    pub fn zeros(&self) -> Result<Vec<Complex64>, LtiError> {
        if self.num.is_zero() {
            return Ok(Vec::new());
        }
        self.num.roots()
    }

    /// The zero-pole-gain gain `k`: leading numerator coefficient over leading denominator
    /// coefficient (0 for the zero transfer function).
    pub fn zpk_gain(&self) -> f64 {
        self.num.leading_coefficient() / self.den.leading_coefficient()
    }

    /// `lim_{s -> inf} G(s)`: 0 if strictly proper, the leading-coefficient ratio if biproper;
    /// [`LtiError::NotProper`] if improper (the limit is infinite).
    pub fn high_frequency_gain(&self) -> Result<f64, LtiError> {
        if !self.is_proper() {
            return Err(self.not_proper());
        }
        if self.is_strictly_proper() {
            return Ok(0.0);
        }
        Ok(self.zpk_gain())
    }

    /// `G(s)` at a complex point. At a pole the result is infinite or NaN (IEEE division).
    pub fn eval(&self, s: Complex64) -> Complex64 {
        self.num.eval_complex(s) / self.den.eval_complex(s)
    }

    /// Frequency response `G(j w)` at angular frequency `w_rad_s`.
    pub fn freq_response(&self, w_rad_s: f64) -> Complex64 {
        self.eval(Complex64::new(0.0, w_rad_s))
    }

    /// DC gain `G(0)`. Exact common factors `s` (exactly zero low-order coefficients in both
    /// numerator and denominator) are cancelled first, so `s / (s^2 + s)` has DC gain 1. A pole
    /// left at the origin is an error, [`LtiError::PoleAtOrigin`], rather than an infinity,
    /// so that callers cannot silently propagate `inf`.
    pub fn dc_gain(&self) -> Result<f64, LtiError> {
        if self.num.is_zero() {
            return Ok(0.0);
        }
        let nz = self.num.zero_root_multiplicity();
        let dz = self.den.zero_root_multiplicity();
        if dz > nz {
            return Err(LtiError::PoleAtOrigin {
                multiplicity: dz - nz,
            });
        }
        if nz > dz {
            return Ok(0.0);
        }
        Ok(self.num.coeffs()[nz] / self.den.coeffs()[dz])
    }

    /// Series connection `self` then `other`: `G2 G1` (SISO, so order does not matter).
    pub fn series(&self, other: &Self) -> Self {
        Self {
            num: &self.num * &other.num,
            den: &self.den * &other.den,
        }
    }

    /// Parallel connection `G1 + G2`.
    pub fn parallel(&self, other: &Self) -> Self {
        Self {
            num: &self.num * &other.den + &other.num * &self.den,
            den: &self.den * &other.den,
        }
    }

    /// Closed loop with `self` in the forward path and `h` in the feedback path:
    /// `G / (1 - sign.factor() G H)`. Errors with [`LtiError::ZeroPolynomial`] if the closed
    /// loop is ill-posed (`1 - sign.factor() G H` identically zero).
    pub fn feedback(&self, h: &Self, sign: FeedbackSign) -> Result<Self, LtiError> {
        let num = &self.num * &h.den;
        let den = &self.den * &h.den + (&self.num * &h.num).scale(-sign.factor());
        if den.is_zero() {
            return Err(LtiError::ZeroPolynomial {
                what: "closed-loop denominator (ill-posed feedback)",
            });
        }
        Ok(Self { num, den })
    }

    /// `-G`.
    pub fn negate(&self) -> Self {
        Self {
            num: -&self.num,
            den: self.den.clone(),
        }
    }

    /// `k G`.
    pub fn scale(&self, k: f64) -> Self {
        Self {
            num: self.num.scale(k),
            den: self.den.clone(),
        }
    }

    /// Same transfer function with a monic denominator (both polynomials divided by the
    /// denominator's leading coefficient).
    pub fn normalized(&self) -> Self {
        let lead = self.den.leading_coefficient();
        Self {
            num: self.num.scale(1.0 / lead),
            den: self.den.scale(1.0 / lead),
        }
    }

    pub(crate) fn not_proper(&self) -> LtiError {
        LtiError::NotProper {
            num_degree: self.num.degree(),
            den_degree: self.den.degree(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tf(num: &[f64], den: &[f64]) -> TransferFunction {
        TransferFunction::from_descending(num, den).unwrap()
    }

    #[test]
    fn feedback_closed_form() {
        // G = 1/(s+1), H = 2: G/(1+GH) = 1/(s+3); positive: 1/(s-1).
        let g = tf(&[1.0], &[1.0, 1.0]);
        let h = TransferFunction::gain_only(2.0).unwrap();
        let cl = g.feedback(&h, FeedbackSign::Negative).unwrap();
        assert_eq!(cl.den().coeffs(), &[3.0, 1.0]);
        let cl = g.feedback(&h, FeedbackSign::Positive).unwrap();
        assert_eq!(cl.den().coeffs(), &[-1.0, 1.0]);
    }

    #[test]
    fn dc_gain_conventions() {
        assert_eq!(tf(&[1.0, 0.0], &[1.0, 1.0, 0.0]).dc_gain().unwrap(), 1.0);
        assert_eq!(tf(&[2.0], &[1.0, 4.0]).dc_gain().unwrap(), 0.5);
        assert!(matches!(
            tf(&[1.0], &[1.0, 0.0, 0.0]).dc_gain(),
            Err(LtiError::PoleAtOrigin { multiplicity: 2 })
        ));
    }

    #[test]
    fn gains() {
        let g = tf(&[3.0, 1.0], &[2.0, 1.0, 1.0]);
        assert_eq!(g.zpk_gain(), 1.5);
        assert_eq!(g.high_frequency_gain().unwrap(), 0.0);
        assert!(
            tf(&[1.0, 0.0, 0.0], &[1.0, 1.0])
                .high_frequency_gain()
                .is_err()
        );
    }
}

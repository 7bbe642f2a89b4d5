//! Real polynomials in ascending-power storage.
//!
//! `p(s) = c[0] + c[1] s + ... + c[n] s^n`. Evaluation is by Horner's rule, in real or complex
//! arithmetic. Arithmetic is available as methods and as `std::ops` traits on values and
//! references. Root finding lives in [`roots`](mod@roots) (Aberth–Ehrlich iteration).

pub mod roots;

use crate::LtiError;
use num_complex::Complex64;
use std::ops::{Add, Mul, Neg, Sub};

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

    /// From descending coefficients (the numpy / MATLAB order), `c[0] s^n + ... + c[n]`.
    pub fn from_descending(coeffs: &[f64]) -> Self {
        Self::new(coeffs.iter().rev().copied().collect())
    }

    /// The zero polynomial.
    pub fn zero() -> Self {
        Self { coeffs: Vec::new() }
    }

    /// The constant polynomial `c`.
    pub fn constant(c: f64) -> Self {
        Self::new(vec![c])
    }

    /// The monomial `s`.
    pub fn s() -> Self {
        Self::new(vec![0.0, 1.0])
    }

    /// Ascending coefficients.
    pub fn coeffs(&self) -> &[f64] {
        &self.coeffs
    }

    /// Descending coefficients (the numpy / MATLAB order).
    pub fn coeffs_descending(&self) -> Vec<f64> {
        self.coeffs.iter().rev().copied().collect()
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }

    /// Degree. By convention the zero polynomial (and every constant) has degree 0; use
    /// [`is_zero`](Self::is_zero) to tell them apart.
    pub fn degree(&self) -> usize {
        self.coeffs.len().saturating_sub(1)
    }

    /// Leading (highest-power) coefficient; `0.0` for the zero polynomial.
    pub fn leading_coefficient(&self) -> f64 {
        self.coeffs.last().copied().unwrap_or(0.0)
    }

    /// Number of exactly zero low-order coefficients, i.e. the multiplicity of the root `s = 0`
    /// (0 for the zero polynomial).
    pub fn zero_root_multiplicity(&self) -> usize {
        if self.is_zero() {
            return 0;
        }
        self.coeffs.iter().take_while(|c| **c == 0.0).count()
    }

    /// `p(s)` at a real point, by Horner's rule.
    pub fn eval(&self, s: f64) -> f64 {
        self.coeffs.iter().rev().fold(0.0, |acc, c| acc * s + c)
    }

    /// `p(s)` at a complex point, by Horner's rule.
    pub fn eval_complex(&self, s: Complex64) -> Complex64 {
        self.coeffs
            .iter()
            .rev()
            .fold(Complex64::new(0.0, 0.0), |acc, c| acc * s + c)
    }

    /// The derivative `dp/ds`.
    pub fn derivative(&self) -> Self {
        Self::new(
            self.coeffs
                .iter()
                .enumerate()
                .skip(1)
                .map(|(i, c)| c * i as f64)
                .collect(),
        )
    }

    /// `k p(s)`.
    pub fn scale(&self, k: f64) -> Self {
        Self::new(self.coeffs.iter().map(|c| c * k).collect())
    }

    /// `p(s) / leading_coefficient`; the zero polynomial is an error.
    pub fn monic(&self) -> Result<Self, LtiError> {
        let lead = self.leading_coefficient();
        if lead == 0.0 {
            return Err(LtiError::ZeroPolynomial { what: "monic" });
        }
        Ok(self.scale(1.0 / lead))
    }

    /// Sum of two polynomials.
    pub fn add(&self, other: &Self) -> Self {
        let n = self.coeffs.len().max(other.coeffs.len());
        Self::new((0..n).map(|i| self.coeff(i) + other.coeff(i)).collect())
    }

    /// Difference `self - other`.
    pub fn sub(&self, other: &Self) -> Self {
        let n = self.coeffs.len().max(other.coeffs.len());
        Self::new((0..n).map(|i| self.coeff(i) - other.coeff(i)).collect())
    }

    /// Product (coefficient convolution).
    pub fn mul(&self, other: &Self) -> Self {
        if self.is_zero() || other.is_zero() {
            return Self::zero();
        }
        let mut out = vec![0.0; self.coeffs.len() + other.coeffs.len() - 1];
        for (i, a) in self.coeffs.iter().enumerate() {
            for (j, b) in other.coeffs.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        Self::new(out)
    }

    /// Coefficient of `s^i` (0 beyond the degree).
    pub fn coeff(&self, i: usize) -> f64 {
        self.coeffs.get(i).copied().unwrap_or(0.0)
    }

    /// The monic polynomial `prod_k (s - r_k)`.
    ///
    /// The product is formed in complex arithmetic and the imaginary parts of the coefficients are
    /// discarded. For conjugate-symmetric roots (every complex root accompanied by its conjugate,
    /// the case of any real polynomial) those imaginary parts are rounding errors of relative
    /// size about `n * eps` of the coefficient magnitudes, so nothing is lost. For roots that are not
    /// conjugate-symmetric the result is the real part of the complex product, which is *not* a
    /// polynomial with those roots: use [`try_from_roots`](Self::try_from_roots) to have that
    /// checked.
    pub fn from_roots(roots: &[Complex64]) -> Self {
        Self::new(complex_product(roots).iter().map(|c| c.re).collect())
    }

    /// Like [`from_roots`](Self::from_roots) but checks conjugate symmetry: every imaginary
    /// part of the complex product must satisfy `|Im c_i| <= 1e-9 * sum_k |c_k|` (a loose multiple
    /// of the `n * eps` rounding level, so near-conjugate input from a numerical root finder passes
    /// while a genuinely unpaired complex root, whose imaginary parts are of order one, fails).
    pub fn try_from_roots(roots: &[Complex64]) -> Result<Self, LtiError> {
        let c = complex_product(roots);
        let scale: f64 = c.iter().map(|z| z.norm()).sum();
        if let Some(bad) = c.iter().find(|z| z.im.abs() > 1e-9 * scale) {
            return Err(LtiError::InvalidArgument {
                what: "roots",
                expected: "conjugate-symmetric roots (real polynomial)",
                found: format!("coefficient with imaginary part {:e}", bad.im),
            });
        }
        Ok(Self::new(c.iter().map(|z| z.re).collect()))
    }
}

fn complex_product(roots: &[Complex64]) -> Vec<Complex64> {
    let mut c = vec![Complex64::new(1.0, 0.0)];
    for r in roots {
        // Multiply by (s - r): new[i] = old[i-1] - r old[i].
        let mut next = vec![Complex64::new(0.0, 0.0); c.len() + 1];
        for (i, ci) in c.iter().enumerate() {
            next[i + 1] += ci;
            next[i] -= r * ci;
        }
        c = next;
    }
    c
}

macro_rules! binop {
    ($trait:ident, $method:ident) => {
        impl $trait<&Polynomial> for &Polynomial {
            type Output = Polynomial;
            fn $method(self, rhs: &Polynomial) -> Polynomial {
                Polynomial::$method(self, rhs)
            }
        }
        impl $trait<Polynomial> for Polynomial {
            type Output = Polynomial;
            fn $method(self, rhs: Polynomial) -> Polynomial {
                Polynomial::$method(&self, &rhs)
            }
        }
        impl $trait<&Polynomial> for Polynomial {
            type Output = Polynomial;
            fn $method(self, rhs: &Polynomial) -> Polynomial {
                Polynomial::$method(&self, rhs)
            }
        }
        impl $trait<Polynomial> for &Polynomial {
            type Output = Polynomial;
            fn $method(self, rhs: Polynomial) -> Polynomial {
                Polynomial::$method(self, &rhs)
            }
        }
    };
}

binop!(Add, add);
binop!(Sub, sub);
binop!(Mul, mul);

impl Mul<f64> for &Polynomial {
    type Output = Polynomial;
    fn mul(self, k: f64) -> Polynomial {
        self.scale(k)
    }
}

impl Mul<f64> for Polynomial {
    type Output = Polynomial;
    fn mul(self, k: f64) -> Polynomial {
        self.scale(k)
    }
}

impl Neg for &Polynomial {
    type Output = Polynomial;
    fn neg(self) -> Polynomial {
        self.scale(-1.0)
    }
}

impl Neg for Polynomial {
    type Output = Polynomial;
    fn neg(self) -> Polynomial {
        self.scale(-1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trims_and_reports_degree() {
        let p = Polynomial::new(vec![1.0, 2.0, 0.0, 0.0]);
        assert_eq!(p.degree(), 1);
        assert_eq!(p.leading_coefficient(), 2.0);
        assert!(Polynomial::new(vec![0.0]).is_zero());
    }

    #[test]
    fn horner_matches_expanded_form() {
        // 1 - 2 s + 3 s^2 at s = 2: 1 - 4 + 12 = 9; at s = j: 1 - 2j - 3 = -2 - 2j.
        let p = Polynomial::new(vec![1.0, -2.0, 3.0]);
        assert_eq!(p.eval(2.0), 9.0);
        assert_eq!(
            p.eval_complex(Complex64::new(0.0, 1.0)),
            Complex64::new(-2.0, -2.0)
        );
    }

    #[test]
    fn arithmetic_identities() {
        let p = Polynomial::new(vec![1.0, 1.0]); // 1 + s
        let q = Polynomial::new(vec![-1.0, 1.0]); // -1 + s
        assert_eq!(&p * &q, Polynomial::new(vec![-1.0, 0.0, 1.0]));
        assert_eq!(&p + &q, Polynomial::new(vec![0.0, 2.0]));
        assert_eq!(&p - &p, Polynomial::zero());
        assert_eq!(-&p * 2.0, Polynomial::new(vec![-2.0, -2.0]));
        assert_eq!(
            Polynomial::new(vec![5.0, 3.0, 2.0]).derivative(),
            Polynomial::new(vec![3.0, 4.0])
        );
    }

    #[test]
    fn from_roots_of_conjugate_pair() {
        // (s - (-1+2j))(s - (-1-2j)) = s^2 + 2 s + 5.
        let p = Polynomial::from_roots(&[Complex64::new(-1.0, 2.0), Complex64::new(-1.0, -2.0)]);
        assert_eq!(p, Polynomial::new(vec![5.0, 2.0, 1.0]));
        assert!(Polynomial::try_from_roots(&[Complex64::new(0.0, 1.0)]).is_err());
    }
}

//! Compensators in gain–zero–pole form.
//!
//! A compensator is `C(s) = K · C0(s)` with the **unit-gain zero–pole form**
//! `C0(s) = ∏(s − z_i) / ∏(s − p_j)`, exactly how the paper prints its designs
//! (Eq. 5: `−29800 (s+0.498)/(s+1)`, Eq. 8: `1.5e6 (s+4.1)/((s+25.9)(s+2.63))`, Eq. 9: `300000`).
//! The root locus of `1 + K·C0(s)·G(s) = 0` (see [`lti::rlocus`]) is drawn in the same `K`.

use crate::DesignError;
use lti::{Complex64, Polynomial, TransferFunction};

mod cascade;
use serde::Serialize;

/// `C(s) = gain · ∏(s − z) / ∏(s − p)`. Invariant: proper (no more zeros than poles), finite,
/// complex zeros and poles in conjugate pairs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Compensator {
    gain: f64,
    #[serde(serialize_with = "lti::serde_complex::list")]
    zeros: Vec<Complex64>,
    #[serde(serialize_with = "lti::serde_complex::list")]
    poles: Vec<Complex64>,
}

/// Most poles a compensator may have: the order up to which every closed-loop pole is checked to
/// be a root of the characteristic equation (`tests/high_order.rs`). The paper's designs have 2.
pub const MAX_COMPENSATOR_POLES: usize = 20;

/// Relative tolerance for matching a complex value with its conjugate partner: values are typed
/// by users or produced by a root finder, both good to far better than 1e-9.
const CONJUGATE_TOL: f64 = 1e-9;

impl Compensator {
    /// A compensator from its gain, zeros and poles.
    pub fn new(
        gain: f64,
        zeros: Vec<Complex64>,
        poles: Vec<Complex64>,
    ) -> Result<Self, DesignError> {
        if !gain.is_finite() {
            return Err(DesignError::InvalidArgument {
                what: "gain",
                expected: "a finite number",
                found: gain.to_string(),
            });
        }
        if poles.len() > MAX_COMPENSATOR_POLES {
            return Err(DesignError::InvalidArgument {
                what: "compensator poles",
                expected: "at most 20 poles (the order whose closed-loop poles are verified as roots, tests/high_order.rs)",
                found: poles.len().to_string(),
            });
        }
        if zeros.len() > poles.len() {
            return Err(DesignError::ImproperCompensator {
                zeros: zeros.len(),
                poles: poles.len(),
            });
        }
        for (what, set) in [("zeros", &zeros), ("poles", &poles)] {
            check_conjugates(what, set)?;
        }
        Ok(Self { gain, zeros, poles })
    }

    /// A compensator with real zeros and poles (the paper's designs).
    pub fn real(gain: f64, zeros: &[f64], poles: &[f64]) -> Result<Self, DesignError> {
        let c = |v: &[f64]| v.iter().map(|&x| Complex64::new(x, 0.0)).collect();
        Self::new(gain, c(zeros), c(poles))
    }

    /// A pure gain `C(s) = gain`.
    pub fn gain_only(gain: f64) -> Result<Self, DesignError> {
        Self::new(gain, Vec::new(), Vec::new())
    }

    /// The gain `K`.
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// The zeros `z_i`.
    pub fn zeros(&self) -> &[Complex64] {
        &self.zeros
    }

    /// The poles `p_j`.
    pub fn poles(&self) -> &[Complex64] {
        &self.poles
    }

    /// The same zeros and poles with another gain.
    pub fn with_gain(&self, gain: f64) -> Result<Self, DesignError> {
        Self::new(gain, self.zeros.clone(), self.poles.clone())
    }

    /// Numerator and denominator of the unit-gain form `C0 = ∏(s − z)/∏(s − p)`.
    pub fn unit_polynomials(&self) -> (Polynomial, Polynomial) {
        (
            Polynomial::from_roots(&self.zeros),
            Polynomial::from_roots(&self.poles),
        )
    }

    /// The unit-gain transfer function `C0(s)`.
    pub fn unit_tf(&self) -> Result<TransferFunction, DesignError> {
        let (n, d) = self.unit_polynomials();
        Ok(TransferFunction::new(n, d)?)
    }

    /// The whole compensator `C(s) = K · C0(s)`.
    pub fn tf(&self) -> Result<TransferFunction, DesignError> {
        let (n, d) = self.unit_polynomials();
        Ok(TransferFunction::new(n.scale(self.gain), d)?)
    }

    /// `C(s)` evaluated at a complex point.
    pub fn eval(&self, s: Complex64) -> Complex64 {
        self.unit_eval(s) * self.gain
    }

    /// `C0(s) = ∏(s − z)/∏(s − p)` evaluated at a complex point (product form).
    pub fn unit_eval(&self, s: Complex64) -> Complex64 {
        let num: Complex64 = self.zeros.iter().map(|z| s - z).product();
        let den: Complex64 = self.poles.iter().map(|p| s - p).product();
        num / den
    }
}

fn check_conjugates(what: &'static str, set: &[Complex64]) -> Result<(), DesignError> {
    for v in set {
        if !v.re.is_finite() || !v.im.is_finite() {
            return Err(DesignError::InvalidArgument {
                what,
                expected: "finite values",
                found: format!("{v}"),
            });
        }
        if v.im != 0.0 {
            let tol = CONJUGATE_TOL * v.norm().max(1.0);
            let count =
                |target: Complex64| set.iter().filter(|w| (**w - target).norm() <= tol).count();
            if count(v.conj()) != count(*v) {
                return Err(DesignError::UnpairedComplex {
                    what,
                    re: v.re,
                    im: v.im,
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq5_evaluates_as_printed() {
        // −29800 (s+0.498)/(s+1) at s = 0: −29800·0.498 = −14840.4 (closed form).
        let c = Compensator::real(-29800.0, &[-0.498], &[-1.0]).unwrap();
        let v = c.eval(Complex64::new(0.0, 0.0));
        assert!((v.re + 14840.4).abs() < 1e-9 && v.im == 0.0);
        let tf = c.tf().unwrap();
        assert_eq!(tf.num().coeffs(), &[-29800.0 * 0.498, -29800.0]);
        assert_eq!(tf.den().coeffs(), &[1.0, 1.0]);
    }

    #[test]
    fn improper_and_unpaired_are_refused() {
        assert!(matches!(
            Compensator::real(1.0, &[-1.0, -2.0], &[-3.0]),
            Err(DesignError::ImproperCompensator { zeros: 2, poles: 1 })
        ));
        let z = vec![Complex64::new(-1.0, 2.0)];
        let p = vec![Complex64::new(-3.0, 0.0)];
        assert!(matches!(
            Compensator::new(1.0, z, p),
            Err(DesignError::UnpairedComplex { what: "zeros", .. })
        ));
        assert!(Compensator::gain_only(f64::NAN).is_err());
    }
}

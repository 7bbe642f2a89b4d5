//! Pole–zero cancellation (`minreal`) for SISO transfer functions, reporting what it cancelled.

use super::TransferFunction;
use crate::{Complex64, LtiError, Polynomial};

/// Default cancellation tolerance for [`TransferFunction::minreal`]: a pole `p` and a zero `z`
/// cancel when `|p - z| <= tol * max(1, |p|)`.
///
/// Why `1e-7`: it must exceed the accuracy with which coincident roots are recovered from
/// coefficients — about `1e-12` relative for simple roots of the paper's loops, and
/// `eps^(1/2) ≈ 1.5e-8` for a double root — and stay below the smallest distance between
/// physically distinct roots in those loops: poles `0` and `+9.7e-7` of the r-loop
/// (docs/physics.md §4.10) differ by `9.7e-7`, ten times this tolerance. Below magnitude 1 the test
/// is absolute, so roots closer than `1e-7` to each other near the origin are *not* distinguished:
/// pass a smaller `tol` for such data.
pub const MINREAL_DEFAULT_TOL: f64 = 1e-7;

/// One cancelled (or nearly cancelling) pole–zero pair.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Cancellation {
    /// The zero, `[re, im]`.
    #[serde(serialize_with = "crate::serde_complex::one")]
    pub zero: Complex64,
    /// The pole, `[re, im]`.
    #[serde(serialize_with = "crate::serde_complex::one")]
    pub pole: Complex64,
    /// `|pole - zero|`; exactly 0 for an exact common factor.
    pub distance: f64,
}

/// Pairs poles with zeros closest first, each root used at most once, keeping the pairs that
/// `close(pole, distance)` accepts. Returns the pairs and which poles and zeros they used.
pub(crate) fn pair_closest(
    poles: &[Complex64],
    zeros: &[Complex64],
    close: impl Fn(Complex64, f64) -> bool,
) -> (Vec<Cancellation>, Vec<bool>, Vec<bool>) {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, p) in poles.iter().enumerate() {
        for (j, z) in zeros.iter().enumerate() {
            let d = (p - z).norm();
            if close(*p, d) {
                pairs.push((d, i, j));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut pole_used = vec![false; poles.len()];
    let mut zero_used = vec![false; zeros.len()];
    let mut cancelled = Vec::new();
    for (d, i, j) in pairs {
        if pole_used[i] || zero_used[j] {
            continue;
        }
        pole_used[i] = true;
        zero_used[j] = true;
        cancelled.push(Cancellation {
            zero: zeros[j],
            pole: poles[i],
            distance: d,
        });
    }
    (cancelled, pole_used, zero_used)
}

/// The roots not marked used.
pub(crate) fn unused(roots: &[Complex64], used: &[bool]) -> Vec<Complex64> {
    roots
        .iter()
        .zip(used)
        .filter(|(_, u)| !**u)
        .map(|(r, _)| *r)
        .collect()
}

impl TransferFunction {
    /// Cancels pole–zero pairs with `|p - z| <= tol * max(1, |p|)` (closest pairs first, each
    /// root used once) and returns the reduced transfer function with its cancellations.
    ///
    /// If nothing cancels the transfer function is returned unchanged. Otherwise it is rebuilt
    /// from the remaining roots in zero-pole-gain form with a monic denominator and the same
    /// [`zpk_gain`](Self::zpk_gain). A zero numerator reduces to `0 / 1`. See
    /// [`MINREAL_DEFAULT_TOL`] for a default tolerance.
    pub fn minreal(&self, tol: f64) -> Result<(TransferFunction, Vec<Cancellation>), LtiError> {
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(LtiError::InvalidArgument {
                what: "minreal tol",
                expected: "a finite tolerance >= 0",
                found: format!("{tol}"),
            });
        }
        if self.num().is_zero() {
            let unit = Polynomial::constant(1.0);
            return Ok((TransferFunction::new(Polynomial::zero(), unit)?, Vec::new()));
        }
        let zeros = self.zeros()?;
        let poles = self.poles()?;
        let (cancelled, pole_used, zero_used) =
            pair_closest(&poles, &zeros, |p, d| d <= tol * p.norm().max(1.0));
        if cancelled.is_empty() {
            return Ok((self.clone(), Vec::new()));
        }
        let num = Polynomial::from_roots(&unused(&zeros, &zero_used)).scale(self.zpk_gain());
        let den = Polynomial::from_roots(&unused(&poles, &pole_used));
        Ok((TransferFunction::new(num, den)?, cancelled))
    }
}

//! Natural frequency, damping ratio and time scales of each pole (`damp`).
//!
//! For a pole `λ = σ + jω`:
//! - natural frequency `wn = |λ|` (rad/s);
//! - damping ratio `ζ = -σ / |λ|`, so `ζ < 0` for an unstable pole, `ζ = 1` for a stable real
//!   pole, `ζ = -1` for an unstable real pole; undefined (`None`) for `λ = 0`;
//! - time constant `τ = -1/σ` (s) when `σ < 0` (the envelope decays by `e` in `τ`);
//! - time to double `ln 2 / σ` (s) when `σ > 0`;
//! - damped period `2π/|ω|` (s) when `ω ≠ 0`.
//!
//! A pole exactly on the imaginary axis has neither a time constant nor a doubling time; the
//! pole at the origin has `wn = 0` and no damping ratio. (MATLAB's `damp` reports `ζ = -1` at
//! the origin and python-control NaN; `None` avoids both a made-up number and NaN in JSON.)

use crate::{Complex64, LtiError, StateSpace, TransferFunction};
use serde::Serialize;

/// Per-pole modal data; see the module docs for the conventions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeInfo {
    /// Real part of the pole (1/s).
    pub pole_re: f64,
    /// Imaginary part of the pole (rad/s).
    pub pole_im: f64,
    /// Natural frequency `|λ|` (rad/s).
    pub wn_rad_s: f64,
    /// Damping ratio `-Re λ / |λ|`; `None` at the origin.
    pub zeta: Option<f64>,
    /// `-1 / Re λ` for stable poles (s).
    pub time_constant_s: Option<f64>,
    /// `ln 2 / Re λ` for unstable poles (s).
    pub time_to_double_s: Option<f64>,
    /// `2π / |Im λ|` for oscillatory poles (s).
    pub period_s: Option<f64>,
}

impl ModeInfo {
    /// Modal data of one pole.
    pub fn of(pole: Complex64) -> Self {
        let (re, im) = (pole.re, pole.im);
        let wn = pole.norm();
        Self {
            pole_re: re,
            pole_im: im,
            wn_rad_s: wn,
            zeta: (wn > 0.0).then(|| -re / wn),
            time_constant_s: (re < 0.0).then(|| -1.0 / re),
            time_to_double_s: (re > 0.0).then(|| std::f64::consts::LN_2 / re),
            period_s: (im != 0.0).then(|| std::f64::consts::TAU / im.abs()),
        }
    }

    /// Modal data of a pole judged within the marginal band `|Re λ| ≤ tol_per_s`: inside it the
    /// real part is rounding, not decay or growth, so the pole gets `ζ = 0` and neither a time
    /// constant nor a doubling time (a pole at +1e-12 1/s is marginal, not "doubling every
    /// 22 000 years").
    pub fn within_band(pole: Complex64, tol_per_s: f64) -> Self {
        let mut m = Self::of(pole);
        if pole.re.abs() <= tol_per_s {
            m.zeta = m.zeta.map(|_| 0.0);
            m.time_constant_s = None;
            m.time_to_double_s = None;
        }
        m
    }

    /// Whether the pole is in the open left half plane.
    pub fn is_stable(&self) -> bool {
        self.pole_re < 0.0
    }
}

/// Modal data of a set of poles, in the order given.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Damp {
    /// One entry per pole.
    pub modes: Vec<ModeInfo>,
}

impl Damp {
    /// From a list of poles.
    pub fn from_poles(poles: &[Complex64]) -> Self {
        Self {
            modes: poles.iter().copied().map(ModeInfo::of).collect(),
        }
    }
}

/// The smallest damping ratio `ζ = −Re λ/|λ|` of the poles with `|λ| > min_wn_rad_s` (a real
/// pole counts as ζ = ±1); `+∞` when no pole is that fast.
pub fn smallest_damping_above(poles: &[Complex64], min_wn_rad_s: f64) -> f64 {
    poles
        .iter()
        .filter(|p| p.norm() > min_wn_rad_s)
        .map(|p| -p.re / p.norm())
        .fold(f64::INFINITY, f64::min)
}

impl StateSpace {
    /// Modal data of the eigenvalues of `A`, sorted like [`Self::poles`].
    pub fn damp(&self) -> Result<Damp, LtiError> {
        Ok(Damp::from_poles(&self.poles()?))
    }
}

impl TransferFunction {
    /// Modal data of the roots of the denominator, sorted like [`Self::poles`].
    pub fn damp(&self) -> Result<Damp, LtiError> {
        Ok(Damp::from_poles(&self.poles()?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conventions() {
        // -3 ± 4j: wn 5, ζ 0.6, τ 1/3, period 2π/4.
        let m = ModeInfo::of(Complex64::new(-3.0, 4.0));
        assert_eq!(m.wn_rad_s, 5.0);
        assert_eq!(m.zeta, Some(0.6));
        assert_eq!(m.time_constant_s, Some(1.0 / 3.0));
        assert_eq!(m.period_s, Some(std::f64::consts::TAU / 4.0));
        let u = ModeInfo::of(Complex64::new(2.0, 0.0));
        assert_eq!(u.zeta, Some(-1.0));
        assert_eq!(u.time_to_double_s, Some(std::f64::consts::LN_2 / 2.0));
        // Within a band of 1e-10 1/s, +1e-12 is marginal: ζ = 0, no doubling time.
        let b = ModeInfo::within_band(Complex64::new(1e-12, 8.7e-4), 1e-10);
        assert_eq!(
            (b.zeta, b.time_to_double_s, b.time_constant_s),
            (Some(0.0), None, None)
        );
        let d = ModeInfo::within_band(Complex64::new(1e-9, 0.0), 1e-10);
        assert!((d.time_to_double_s.unwrap() - std::f64::consts::LN_2 * 1e9).abs() < 1e-3);
        let o = ModeInfo::of(Complex64::new(0.0, 0.0));
        assert_eq!((o.wn_rad_s, o.zeta, o.time_constant_s), (0.0, None, None));
    }

    #[test]
    fn smallest_damping_of_the_fast_poles() {
        // -3 ± 4j has ζ 0.6, -0.01 (slow, left out) ζ 1, -1 ζ 1; 2 alone is unstable, ζ -1.
        let poles = [
            Complex64::new(-3.0, 4.0),
            Complex64::new(-3.0, -4.0),
            Complex64::new(-0.01, 0.0),
            Complex64::new(-1.0, 0.0),
        ];
        assert_eq!(smallest_damping_above(&poles, 0.05), 0.6);
        assert_eq!(
            smallest_damping_above(&[Complex64::new(2.0, 0.0)], 0.0),
            -1.0
        );
        assert_eq!(smallest_damping_above(&poles, 10.0), f64::INFINITY);
    }
}

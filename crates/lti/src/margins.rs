//! Frequency response of a loop transfer function (Bode data) and its stability margins.
//!
//! # Convention
//! The loop transfer function is `L(s) = k N(s)/D(s)`, the one of the root locus
//! ([`crate::rlocus`]): the closed loop's characteristic equation is `1 + L(s) = 0`. So, as in
//! MATLAB's `margin` and python-control's `stability_margins`:
//! - a **phase crossover** is a frequency `ω > 0` with `L(jω)` real and negative (phase
//!   −180° modulo 360°); its **gain margin** is `1/|L(jω)|` (a factor; `−20 log10 |L|` dB),
//!   the factor by which `k` can grow before a closed-loop pole reaches `jω`;
//! - a **gain crossover** is a frequency with `|L(jω)| = 1`; its **phase margin** is
//!   `180° + arg L(jω)`, wrapped into `(−180°, 180°]`.
//!
//! Margins are defined for any `L`; they predict stability through the Nyquist criterion only
//! for an open loop without right-half-plane poles (the caller knows the closed-loop poles,
//! which decide).
//!
//! # Method
//! A logarithmic grid from `ω_lo = 0.01 min|root|` to `ω_hi = 100 max|root|` over the nonzero
//! roots of `N` and `D` (1 rad/s either side when there are none), plus nine points across each
//! lightly damped root (`|r|(1 + m ζ)`, `m = −4..4`) so that a sharp resonance cannot hide a
//! pair of crossings between two grid points. Every sign change of `|L| − 1` (gain crossover)
//! and of `Im L` where `Re L < 0` (phase crossover) is refined by bisection
//! ([`crossings::margins`], to [`crossings::BISECTION_REL_TOL`] relative).

use crate::{Complex64, LtiError, Polynomial};

pub mod crossings;
use serde::Serialize;

/// Largest number of grid frequencies a caller may ask for (a bound on the work and the size
/// of the result).
pub const MAX_POINTS: usize = 20_000;

/// Default number of logarithmic grid points: 400 over the usual 10 decades is 40 per decade,
/// a smooth curve on any figure.
pub const DEFAULT_POINTS: usize = 400;

/// The frequency response on a grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bode {
    /// Frequencies, rad/s, ascending.
    pub omega_rad_s: Vec<f64>,
    /// `20 log10 |L(jω)|`, dB.
    pub magnitude_db: Vec<f64>,
    /// `arg L(jω)`, degrees, unwrapped along the grid (continuous) and started in
    /// `(−360°, 0°]` at the lowest frequency.
    pub phase_deg: Vec<f64>,
}

/// A phase crossover and its gain margin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GainMargin {
    /// The crossover frequency, rad/s.
    pub omega_rad_s: f64,
    /// `1/|L(jω)|`: the factor on `k` that puts a closed-loop pole at `jω`.
    pub factor: f64,
    /// `−20 log10 |L(jω)|`, dB.
    pub margin_db: f64,
}

/// A gain crossover and its phase margin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PhaseMargin {
    /// The crossover frequency, rad/s.
    pub omega_rad_s: f64,
    /// `180° + arg L(jω)` in `(−180°, 180°]`.
    pub margin_deg: f64,
}

/// Every crossover found on the grid, ascending in frequency, and the smallest margins.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margins {
    /// Phase crossovers.
    pub gain_margins: Vec<GainMargin>,
    /// Gain crossovers.
    pub phase_margins: Vec<PhaseMargin>,
    /// The gain margin of smallest `|dB|` (MATLAB's `margin`), if any phase crossover.
    pub gain_margin: Option<GainMargin>,
    /// The phase margin of smallest magnitude, if any gain crossover.
    pub phase_margin: Option<PhaseMargin>,
}

/// The loop transfer function `L(s) = k N(s)/D(s)`.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopGain {
    num: Polynomial,
    den: Polynomial,
    gain: f64,
    roots: Vec<Complex64>,
}

impl LoopGain {
    /// `L = gain · num/den`. Errors on a zero polynomial or a non-finite gain.
    pub fn new(num: &Polynomial, den: &Polynomial, gain: f64) -> Result<Self, LtiError> {
        if num.is_zero() {
            return Err(LtiError::ZeroPolynomial { what: "numerator" });
        }
        if den.is_zero() {
            return Err(LtiError::ZeroPolynomial {
                what: "denominator",
            });
        }
        if !gain.is_finite() {
            return Err(LtiError::NotFinite {
                what: "gain",
                value: gain,
            });
        }
        let mut roots = Vec::new();
        for p in [num, den] {
            if p.degree() > 0 {
                roots.extend(p.roots()?);
            }
        }
        Ok(Self {
            num: num.clone(),
            den: den.clone(),
            gain,
            roots,
        })
    }

    /// `L(jω)`.
    pub fn at(&self, omega_rad_s: f64) -> Complex64 {
        let s = Complex64::new(0.0, omega_rad_s);
        self.num.eval_complex(s) / self.den.eval_complex(s) * self.gain
    }

    /// The grid of the module docs with `points` logarithmic points (2 to [`MAX_POINTS`]).
    pub fn grid(&self, points: usize) -> Result<Vec<f64>, LtiError> {
        if !(2..=MAX_POINTS).contains(&points) {
            return Err(LtiError::InvalidArgument {
                what: "points",
                expected: "2 to 20000 grid points",
                found: points.to_string(),
            });
        }
        let moduli: Vec<f64> = self
            .roots
            .iter()
            .map(|r| r.norm())
            .filter(|m| *m > 0.0 && m.is_finite())
            .collect();
        let lo = moduli.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = moduli.iter().copied().fold(0.0, f64::max);
        let (lo, hi) = if moduli.is_empty() {
            (0.1, 10.0)
        } else {
            (0.01 * lo, 100.0 * hi)
        };
        let (a, b) = (lo.ln(), hi.ln());
        let mut w: Vec<f64> = (0..points)
            .map(|i| (a + (b - a) * i as f64 / (points - 1) as f64).exp())
            .collect();
        for r in &self.roots {
            let m = r.norm();
            let zeta = (-r.re / m).abs();
            if r.im > 0.0 && zeta < 0.1 && m > 0.0 {
                let width = zeta.max(1e-6);
                w.extend((-4..=4).map(|k| m * (1.0 + f64::from(k) * width)));
            }
        }
        w.retain(|x| *x >= lo && *x <= hi);
        w.sort_by(f64::total_cmp);
        w.dedup();
        Ok(w)
    }

    /// The Bode data on [`grid`](Self::grid)`(points)`.
    pub fn bode(&self, points: usize) -> Result<Bode, LtiError> {
        let w = self.grid(points)?;
        let mut magnitude_db = Vec::with_capacity(w.len());
        let mut phase_deg = Vec::with_capacity(w.len());
        let mut prev: Option<f64> = None;
        for &wi in &w {
            let l = self.at(wi);
            magnitude_db.push(20.0 * l.norm().log10());
            let raw = l.arg().to_degrees();
            let ph = match prev {
                None => {
                    if raw > 0.0 {
                        raw - 360.0
                    } else {
                        raw
                    }
                }
                Some(p) => raw + 360.0 * ((p - raw) / 360.0).round(),
            };
            phase_deg.push(ph);
            prev = Some(ph);
        }
        Ok(Bode {
            omega_rad_s: w,
            magnitude_db,
            phase_deg,
        })
    }

    /// Every gain and phase crossover on [`grid`](Self::grid)`(points)`, found and refined by
    /// [`crossings::margins`] (the one crossing finder), with this module's conventions: the
    /// gain margin also as a factor, the phase margin `180° + arg L` wrapped into `(−180°, 180°]`.
    pub fn margins(&self, points: usize) -> Result<Margins, LtiError> {
        let w = self.grid(points)?;
        let finite = |x: f64| {
            let v = self.at(x);
            (v.re.is_finite() && v.im.is_finite()).then_some(v)
        };
        let found = crossings::margins(finite, &w);
        let gain_margins: Vec<GainMargin> = found
            .gain_margins_db
            .iter()
            .map(|c| GainMargin {
                omega_rad_s: c.w_rad_s,
                factor: 1.0 / self.at(c.w_rad_s).norm(),
                margin_db: c.margin,
            })
            .collect();
        let phase_margins: Vec<PhaseMargin> = found
            .phase_margins_deg
            .iter()
            .map(|c| PhaseMargin {
                omega_rad_s: c.w_rad_s,
                margin_deg: wrap_deg(180.0 + self.at(c.w_rad_s).arg().to_degrees()),
            })
            .collect();
        let gain_margin = gain_margins
            .iter()
            .copied()
            .min_by(|x, y| x.margin_db.abs().total_cmp(&y.margin_db.abs()));
        let phase_margin = phase_margins
            .iter()
            .copied()
            .min_by(|x, y| x.margin_deg.abs().total_cmp(&y.margin_deg.abs()));
        Ok(Margins {
            gain_margins,
            phase_margins,
            gain_margin,
            phase_margin,
        })
    }
}

/// An angle in degrees wrapped into `(−180, 180]`.
fn wrap_deg(x: f64) -> f64 {
    let y = x.rem_euclid(360.0);
    if y > 180.0 { y - 360.0 } else { y }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `1/(s (s + 1)(s + 2))`, the textbook case: the phase crosses −180° at ω = √2 where
    /// |L| = 1/6 (gain margin 6, 15.563 dB); |L| = 1 at ω = 0.445748 (the real root of
    /// ω⁶ + 5ω⁴ + 4ω² − 1 = 0) with phase margin 53.4108° (python-control `stability_margins`:
    /// numpy on that polynomial: ω = 0.445748, pm 53.41079).
    #[test]
    fn third_order_textbook_margins() {
        let num = Polynomial::new(vec![1.0]);
        let den = Polynomial::new(vec![0.0, 2.0, 3.0, 1.0]);
        let l = LoopGain::new(&num, &den, 1.0).unwrap();
        let m = l.margins(DEFAULT_POINTS).unwrap();
        let gm = m.gain_margin.unwrap();
        assert!((gm.omega_rad_s - 2f64.sqrt()).abs() < 1e-10, "{gm:?}");
        assert!((gm.factor - 6.0).abs() < 1e-9);
        assert!((gm.margin_db - 20.0 * 6f64.log10()).abs() < 1e-9);
        let pm = m.phase_margin.unwrap();
        let w = pm.omega_rad_s;
        assert!((w.powi(6) + 5.0 * w.powi(4) + 4.0 * w * w - 1.0).abs() < 1e-10);
        let want = 180.0 - 90.0 - w.atan().to_degrees() - (w / 2.0).atan().to_degrees();
        assert!((pm.margin_deg - want).abs() < 1e-9, "{pm:?}");
        assert!((pm.margin_deg - 53.410786).abs() < 1e-5);
        // The gain 6 puts the closed loop's poles on the axis: no margin left.
        let l6 = LoopGain::new(&num, &den, 6.0).unwrap();
        let m6 = l6.margins(DEFAULT_POINTS).unwrap();
        assert!(m6.gain_margin.unwrap().margin_db.abs() < 1e-8);
    }

    #[test]
    fn bode_phase_is_unwrapped_and_magnitude_in_db() {
        // 10/(s + 1): 20 dB at low frequency, −45° at ω = 1, falling to −90°.
        let l = LoopGain::new(
            &Polynomial::new(vec![1.0]),
            &Polynomial::new(vec![1.0, 1.0]),
            10.0,
        )
        .unwrap();
        let b = l.bode(200).unwrap();
        assert!((b.magnitude_db[0] - 20.0).abs() < 1e-3);
        assert!(b.phase_deg.iter().all(|p| (-90.0..=0.0).contains(p)));
        let m = l.margins(200).unwrap();
        assert!(m.gain_margins.is_empty());
        // |L| = 1 at ω = √99, phase −atan(√99).
        let pm = m.phase_margin.unwrap();
        assert!((pm.omega_rad_s - 99f64.sqrt()).abs() < 1e-9);
        assert!((pm.margin_deg - (180.0 - 99f64.sqrt().atan().to_degrees())).abs() < 1e-9);
        assert!(l.grid(1).is_err() && l.grid(MAX_POINTS + 1).is_err());
    }
}

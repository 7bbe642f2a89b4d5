//! Kepler's equation `M = E - e sin E` for elliptic orbits (`0 <= e < 1`) and the
//! conversions between the mean (M), eccentric (E) and true (ν) anomalies.
//!
//! # Equations and sources
//! * Kepler's equation `M = E - e sin E` (Vallado, *Fundamentals of Astrodynamics and
//!   Applications*, 4th ed., §2.2; Curtis, *Orbital Mechanics for Engineering Students*,
//!   §3.4; docs/physics.md §5).
//! * True anomaly from eccentric anomaly by the half-angle form
//!   `tan(ν/2) = sqrt((1+e)/(1-e)) tan(E/2)` (Vallado §2.2; Curtis §3.4), evaluated as
//!   `ν = 2 atan2(sqrt(1+e) sin(E/2), sqrt(1-e) cos(E/2))`. This form has no division and no
//!   `acos`, so it keeps full accuracy at perigee, apogee and for `e -> 1`; the inverse is
//!   `E = 2 atan2(sqrt(1-e) sin(ν/2), sqrt(1+e) cos(ν/2))`.
//!
//! # Solver
//! 1. `M` is reduced to `m` in `[-π, π]` (`M = m + 2πk`) and, by the odd symmetry of
//!    Kepler's equation, to `|m|` in `[0, π]`, where the root lies in the bracket
//!    `[m, min(m + e, π)]`.
//! 2. Starter: Markley's cubic approximation followed by his fifth-order correction
//!    (F. L. Markley, "Kepler equation solver", Celest. Mech. Dyn. Astron. 63, 101–111,
//!    1995). A warm start (a third-order expansion of E(M) about a previous nearby
//!    solution) may replace it; a warm guess outside the bracket falls back to Markley.
//! 3. Safeguarded Halley iterations: a step that leaves the bracket is replaced by
//!    bisection, so the iteration cannot diverge for any `e < 1`.
//! 4. The residual is evaluated as `f(E) = (1-e)E + e(E - sin E) - m` with `E - sin E`
//!    from its Taylor series for `|E| < 1`, and `f'(E) = (1-e) + e(1 - cos E)` with
//!    `1 - cos E = sin²E/(1 + cos E)`. Both avoid the cancellation of the textbook form near
//!    perigee (`M -> 0`) at high `e`, where `1 - e cos E` can be as small as `1 - e`.
//! 5. Stop when the residual reaches its rounding floor, `|f| <= 4 ε m` (residual-based
//!    stop), or when a step is below one ulp of `E`.
//!
//! The returned `E` has the same revolution count as `M` (`E - M` is periodic), so
//! `M -> E -> M` is a round trip. Accuracy, tested against 50-digit mpmath roots
//! (`tests/oracles/orbit_kepler.py`, 720 cases, `e` up to 0.999, `|M|` from 1e-300 to π) and
//! on a dense grid (80 000 points): `|E - E_true| <= 2e-15` rad (4.4e-16 observed), relative
//! error <= 4 ε for `|M| < 1e-3`, and residual `|E - e sin E - M| <= 2e-15` in f64
//! (8.9e-16 observed) everywhere on `[-π, π]`, comfortably inside the 1e-14 requirement.

use std::f64::consts::{PI, TAU};

use crate::OrbitError;

/// Iteration cap of the safeguarded Halley loop. Markley's starter is already accurate to
/// about 1e-15 rad, so one or two iterations are normal; bisection fallback halves the
/// bracket (width <= 1) at worst, and 64 halvings exhaust f64's 53-bit mantissa.
const MAX_ITERATIONS: u32 = 64;

/// Result of solving Kepler's equation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerSolution {
    /// Eccentric anomaly E, rad, same revolution count as the mean anomaly given.
    pub eccentric_anomaly_rad: f64,
    /// `sin E`, evaluated at the reduced angle (as accurate as possible).
    pub sin_e: f64,
    /// `cos E`, evaluated at the reduced angle.
    pub cos_e: f64,
    /// Halley/bisection iterations taken after the starter (0 when the starter or a closed
    /// form was already converged).
    pub iterations: u32,
}

/// Checks `0 <= e < 1` and finiteness.
pub(crate) fn check_eccentricity(e: f64) -> Result<(), OrbitError> {
    if !e.is_finite() {
        return Err(OrbitError::NonFinite {
            name: "e",
            value: e,
        });
    }
    if !(0.0..1.0).contains(&e) {
        return Err(OrbitError::EccentricityOutOfRange { e });
    }
    Ok(())
}

fn check_angle(name: &'static str, value: f64) -> Result<(), OrbitError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(OrbitError::NonFinite { name, value })
    }
}

/// Splits an angle into `(reduced, k)` with `reduced` in `[-π, π]` and
/// `angle = reduced + 2πk`.
pub(crate) fn reduce_angle(angle_rad: f64) -> (f64, f64) {
    let k = (angle_rad / TAU).round();
    (angle_rad - k * TAU, k)
}

/// `x - sin x` without cancellation: Taylor series for `|x| < 1`
/// (terms through x^21; the first omitted term is below 1e-17 of the sum), direct otherwise.
pub(crate) fn x_minus_sin(x: f64) -> f64 {
    if x.abs() >= 1.0 {
        return x - x.sin();
    }
    // Coefficients 1/(2k+1)! with alternating signs, k = 1..=10, in powers of x^2.
    const C: [f64; 10] = [
        1.0 / 6.0,
        -1.0 / 120.0,
        1.0 / 5040.0,
        -1.0 / 362_880.0,
        1.0 / 39_916_800.0,
        -1.0 / 6_227_020_800.0,
        1.0 / 1_307_674_368_000.0,
        -1.0 / 355_687_428_096_000.0,
        1.0 / 121_645_100_408_832_000.0,
        -1.0 / 51_090_942_171_709_440_000.0,
    ];
    let x2 = x * x;
    let mut poly = 0.0;
    for c in C.iter().rev() {
        poly = poly * x2 + c;
    }
    x * x2 * poly
}

/// `1 - e cos E` without cancellation, from `sin E` and `cos E`.
pub(crate) fn one_minus_e_cos(e: f64, sin_e: f64, cos_e: f64) -> f64 {
    let one_minus_cos = if cos_e > 0.0 {
        sin_e * sin_e / (1.0 + cos_e)
    } else {
        1.0 - cos_e
    };
    (1.0 - e) + e * one_minus_cos
}

/// Markley's (1995) starter with his fifth-order correction, for `m` in `[0, π]`.
fn markley_start(m: f64, e: f64) -> f64 {
    let pi2 = PI * PI;
    let alpha = (3.0 * pi2 + 1.6 * PI * (PI - m) / (1.0 + e)) / (pi2 - 6.0);
    let d = 3.0 * (1.0 - e) + alpha * e;
    let q = 2.0 * alpha * d * (1.0 - e) - m * m;
    let r = 3.0 * alpha * d * (d - 1.0 + e) * m + m * m * m;
    let w = (r.abs() + (q * q * q + r * r).max(0.0).sqrt()).powf(2.0 / 3.0);
    let denom = w * w + w * q + q * q;
    let e1 = if denom > 0.0 {
        (2.0 * r * w / denom + m) / d
    } else {
        m
    };
    // Fifth-order (Householder-type) correction, Markley eqs. 23-25.
    let (s, c) = e1.sin_cos();
    let f0 = (1.0 - e) * e1 + e * x_minus_sin(e1) - m;
    let f1 = one_minus_e_cos(e, s, c);
    let f2 = e * s;
    let f3 = e * c;
    let f4 = -f2;
    let d3 = -f0 / (f1 - 0.5 * f0 * f2 / f1);
    let d4 = -f0 / (f1 + 0.5 * d3 * f2 + d3 * d3 * f3 / 6.0);
    let d5 = -f0 / (f1 + 0.5 * d4 * f2 + d4 * d4 * f3 / 6.0 + d4 * d4 * d4 * f4 / 24.0);
    e1 + d5
}

/// Solves `m = E - e sin E` for `m` in `[0, π]`, `0 < e < 1`, optionally from a guess.
fn solve_reduced(m: f64, e: f64, guess: Option<f64>) -> KeplerSolution {
    let mut lo = m;
    let mut hi = (m + e).min(PI);
    if m == 0.0 || m == PI {
        // Closed forms: E = 0 at perigee and E = π at apogee.
        let (s, c) = m.sin_cos();
        return KeplerSolution {
            eccentric_anomaly_rad: m,
            sin_e: if m == PI { 0.0 } else { s },
            cos_e: c,
            iterations: 0,
        };
    }
    let in_bracket = |x: f64| x.is_finite() && x >= lo && x <= hi;
    let mut ecc = match guess {
        Some(g) if in_bracket(g) => g,
        _ => {
            let start = markley_start(m, e);
            if in_bracket(start) {
                start
            } else {
                0.5 * (lo + hi)
            }
        }
    };
    // Rounding floor of the residual: f is a sum of terms of size <= m.
    let tol = 4.0 * f64::EPSILON * m;
    let mut iterations = 0;
    let mut last = false;
    loop {
        let (s, c) = ecc.sin_cos();
        let f = (1.0 - e) * ecc + e * x_minus_sin(ecc) - m;
        if last || f.abs() <= tol || iterations >= MAX_ITERATIONS {
            return KeplerSolution {
                eccentric_anomaly_rad: ecc,
                sin_e: s,
                cos_e: c,
                iterations,
            };
        }
        if f < 0.0 {
            lo = ecc;
        } else {
            hi = ecc;
        }
        let fp = one_minus_e_cos(e, s, c);
        let fpp = e * s;
        // Halley step.
        let step = -f / (fp - 0.5 * f * fpp / fp);
        let mut next = ecc + step;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        iterations += 1;
        if (next - ecc).abs() <= f64::EPSILON * ecc.abs() || hi - lo <= f64::EPSILON * hi {
            last = true;
        }
        ecc = next;
    }
}

/// A previous solution (reduced signed `m` and `E` in `[-π, π]`, with `sin E`, `cos E`) from
/// which a nearby solve is warm-started.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WarmStart {
    pub m_rad: f64,
    pub ecc_rad: f64,
    pub sin_e: f64,
    pub cos_e: f64,
}

impl WarmStart {
    /// Third-order Taylor expansion of the inverse `E(M)` about the previous solution:
    /// `dE/dM = 1/f1`, `d²E/dM² = -f2/f1³`, `d³E/dM³ = (3f2² - f1 f3)/f1⁵` with
    /// `f1 = 1 - e cos E`, `f2 = e sin E`, `f3 = e cos E`. The guess error is O(ΔM⁴): ~1e-20 rad
    /// for a 10 ms step of the paper orbit, so the residual check usually passes at once.
    fn guess(&self, m: f64, e: f64) -> f64 {
        let d = m - self.m_rad;
        let f1 = one_minus_e_cos(e, self.sin_e, self.cos_e);
        let f2 = e * self.sin_e;
        let f3 = e * self.cos_e;
        let inv = 1.0 / f1;
        let e1 = inv;
        let e2 = -f2 * inv * inv * inv;
        let e3 = (3.0 * f2 * f2 - f1 * f3) * inv * inv * inv * inv * inv;
        self.ecc_rad + d * (e1 + d * (0.5 * e2 + d * e3 / 6.0))
    }
}

/// Solves Kepler's equation, optionally warm-started from a nearby previous solution.
/// Returns the solution and its reduced signed form (to warm-start the next solve: the
/// unwrapped E = E_red + 2πk has lost the low bits of E_red, which would spoil the guess).
pub(crate) fn solve_unchecked(
    mean_anomaly_rad: f64,
    e: f64,
    previous: Option<WarmStart>,
) -> (KeplerSolution, WarmStart) {
    let (m, k) = reduce_angle(mean_anomaly_rad);
    if e == 0.0 {
        let (s, c) = m.sin_cos();
        let sol = KeplerSolution {
            eccentric_anomaly_rad: m + k * TAU,
            sin_e: s,
            cos_e: c,
            iterations: 0,
        };
        let reduced = WarmStart {
            m_rad: m,
            ecc_rad: m,
            sin_e: s,
            cos_e: c,
        };
        return (sol, reduced);
    }
    let sign = if m < 0.0 { -1.0 } else { 1.0 };
    // The expansion is valid across perigee (E(M) is analytic there); the solve itself is
    // done on |m| by symmetry, so the guess is mirrored with m.
    let guess = previous.map(|w| sign * w.guess(m, e));
    let red = solve_reduced(m.abs(), e, guess);
    let e_signed = sign * red.eccentric_anomaly_rad;
    let sol = KeplerSolution {
        eccentric_anomaly_rad: e_signed + k * TAU,
        sin_e: sign * red.sin_e,
        cos_e: red.cos_e,
        iterations: red.iterations,
    };
    let reduced = WarmStart {
        m_rad: m,
        ecc_rad: e_signed,
        sin_e: sol.sin_e,
        cos_e: sol.cos_e,
    };
    (sol, reduced)
}

/// Solves Kepler's equation `M = E - e sin E` for the eccentric anomaly.
///
/// # Errors
/// [`OrbitError::EccentricityOutOfRange`] unless `0 <= e < 1`; [`OrbitError::NonFinite`]
/// for a NaN or infinite input.
pub fn solve_kepler(mean_anomaly_rad: f64, e: f64) -> Result<KeplerSolution, OrbitError> {
    check_eccentricity(e)?;
    check_angle("mean_anomaly_rad", mean_anomaly_rad)?;
    Ok(solve_unchecked(mean_anomaly_rad, e, None).0)
}

/// Eccentric anomaly E (rad) from mean anomaly M (rad); see [`solve_kepler`].
///
/// # Errors
/// As [`solve_kepler`].
pub fn eccentric_from_mean(mean_anomaly_rad: f64, e: f64) -> Result<f64, OrbitError> {
    Ok(solve_kepler(mean_anomaly_rad, e)?.eccentric_anomaly_rad)
}

/// Mean anomaly `M = E - e sin E` (rad) from eccentric anomaly E (rad), same revolution.
///
/// # Errors
/// As [`solve_kepler`].
pub fn mean_from_eccentric(eccentric_anomaly_rad: f64, e: f64) -> Result<f64, OrbitError> {
    check_eccentricity(e)?;
    check_angle("eccentric_anomaly_rad", eccentric_anomaly_rad)?;
    Ok(mean_from_eccentric_unchecked(eccentric_anomaly_rad, e))
}

pub(crate) fn mean_from_eccentric_unchecked(eccentric_anomaly_rad: f64, e: f64) -> f64 {
    let (x, k) = reduce_angle(eccentric_anomaly_rad);
    (1.0 - e) * x + e * x_minus_sin(x) + k * TAU
}

/// True anomaly ν (rad) from eccentric anomaly E (rad) by the half-angle formula,
/// same revolution count as E.
///
/// # Errors
/// As [`solve_kepler`].
pub fn true_from_eccentric(eccentric_anomaly_rad: f64, e: f64) -> Result<f64, OrbitError> {
    check_eccentricity(e)?;
    check_angle("eccentric_anomaly_rad", eccentric_anomaly_rad)?;
    Ok(true_from_eccentric_unchecked(eccentric_anomaly_rad, e))
}

pub(crate) fn true_from_eccentric_unchecked(eccentric_anomaly_rad: f64, e: f64) -> f64 {
    let (x, k) = reduce_angle(eccentric_anomaly_rad);
    let (s, c) = (0.5 * x).sin_cos();
    2.0 * ((1.0 + e).sqrt() * s).atan2((1.0 - e).sqrt() * c) + k * TAU
}

/// Eccentric anomaly E (rad) from true anomaly ν (rad), inverse of [`true_from_eccentric`].
///
/// # Errors
/// As [`solve_kepler`].
pub fn eccentric_from_true(true_anomaly_rad: f64, e: f64) -> Result<f64, OrbitError> {
    check_eccentricity(e)?;
    check_angle("true_anomaly_rad", true_anomaly_rad)?;
    Ok(eccentric_from_true_unchecked(true_anomaly_rad, e))
}

pub(crate) fn eccentric_from_true_unchecked(true_anomaly_rad: f64, e: f64) -> f64 {
    let (x, k) = reduce_angle(true_anomaly_rad);
    let (s, c) = (0.5 * x).sin_cos();
    2.0 * ((1.0 - e).sqrt() * s).atan2((1.0 + e).sqrt() * c) + k * TAU
}

/// True anomaly ν (rad) from mean anomaly M (rad).
///
/// # Errors
/// As [`solve_kepler`].
pub fn true_from_mean(mean_anomaly_rad: f64, e: f64) -> Result<f64, OrbitError> {
    let ecc = eccentric_from_mean(mean_anomaly_rad, e)?;
    Ok(true_from_eccentric_unchecked(ecc, e))
}

/// Mean anomaly M (rad) from true anomaly ν (rad).
///
/// # Errors
/// As [`solve_kepler`].
pub fn mean_from_true(true_anomaly_rad: f64, e: f64) -> Result<f64, OrbitError> {
    let ecc = eccentric_from_true(true_anomaly_rad, e)?;
    Ok(mean_from_eccentric_unchecked(ecc, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn safeguarded_iteration_converges_from_bad_starts() {
        // The Halley/bisection loop must converge from any start in or out of the bracket.
        for &e in &[0.1, 0.5, 0.9, 0.999] {
            for &m in &[1e-9, 1e-3, 0.5, 2.0, 3.1] {
                let reference = solve_reduced(m, e, None).eccentric_anomaly_rad;
                for guess in [m, (m + e).min(PI), -1.0, 10.0, f64::NAN, reference + 1e-3] {
                    let sol = solve_reduced(m, e, Some(guess));
                    assert!(sol.iterations < MAX_ITERATIONS, "e={e} m={m} guess={guess}");
                    let ecc = sol.eccentric_anomaly_rad;
                    // Condition number 1/(1 - e cos E) <= 1/(1-e) = 1000 amplifies rounding.
                    assert!(
                        (ecc - reference).abs()
                            <= 1e-15_f64.max(4.0 * f64::EPSILON * ecc / (1.0 - e)),
                        "e={e} m={m} guess={guess}: {ecc} vs {reference}"
                    );
                }
            }
        }
    }

    #[test]
    fn x_minus_sin_series_matches_direct_form_where_both_are_accurate() {
        for k in 1..100 {
            let x = k as f64 / 100.0;
            let direct = x - x.sin();
            // The direct form's rounding error is about ε·x (from x and sin x), the series'
            // about ε·(x - sin x).
            assert!((x_minus_sin(x) - direct).abs() <= 2.0 * f64::EPSILON * (x + direct));
            assert_eq!(x_minus_sin(-x), -x_minus_sin(x));
        }
        // Tiny argument: x³/6 (1 - x²/20) to the next term's 1e-25 relative size.
        let x: f64 = 1e-6;
        let two_terms = x * x * x / 6.0 * (1.0 - x * x / 20.0);
        assert!((x_minus_sin(x) - two_terms).abs() <= f64::EPSILON * two_terms);
    }
}

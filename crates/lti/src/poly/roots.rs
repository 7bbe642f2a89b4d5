//! Polynomial roots by the Aberth–Ehrlich iteration with Newton-polygon starting points.
//!
//! # Method (Bini 1996, "Numerical computation of polynomial zeros by means of Aberth's method",
//! Numer. Algorithms 13; the method of MPSolve and of `polyroots` in many CAS)
//!
//! 1. **Exact zero roots.** Low-order coefficients that are exactly `0.0` are stripped; each is
//!    reported as the exact root `0 + 0j`. (A coefficient that is merely tiny, e.g. `1e-30`, is
//!    kept: it is a genuine small root and is resolved as such.)
//! 2. **Starting points.** The upper convex hull of the points `(i, ln|c_i|)` (the Newton
//!    polygon) splits the degree into groups of roots of similar magnitude: an edge from `i` to
//!    `j` stands for `j - i` roots of modulus near `u = (|c_i|/|c_j|)^(1/(j-i))`. The start points
//!    are spread on those circles. This is what keeps roots spanning 1e-13..1e2 (and coefficients
//!    spanning 1e-30..1e1) well separated from the first iteration.
//! 3. **Aberth iteration** (Gauss–Seidel form), in complex arithmetic:
//!    `z_k <- z_k - N_k / (1 - N_k sum_{j != k} 1/(z_k - z_j))`, `N_k = p(z_k)/p'(z_k)`.
//!    Cubically convergent for simple roots, linearly for multiple ones. For `|z| > 1` the
//!    Newton ratio is computed from the reversed polynomial in `1/z` (no overflow for big roots).
//! 4. **Stopping by backward error.** A root stops moving once
//!    `|p(z)| <= eps * sum_i (4 i + 1) |c_i| |z|^i`, the bound on Horner's own rounding error
//!    (Bini's criterion): beyond it `p(z)` is noise, so `z` is an exact root of a polynomial whose
//!    coefficients differ from `p`'s by a few `eps` relative. The forward error is then about
//!    `eps * cond(root)`; for a root of multiplicity `m` that is `eps^(1/m)` relative (about 1e-8
//!    for a double root, 6e-6 for a triple one). This is inherent to the data, not to the method.
//!    A few polishing sweeps follow, each update kept only if it lowers the residual.
//! 5. **Conjugate symmetrisation.** `p` is real, so each computed root `z` is paired with the
//!    remaining root nearest to `conj(z)` when that one is closer to `conj(z)` than `z` itself is
//!    (i.e. closer than `2|Im z|`); the pair is replaced by `m, conj(m)` with `m` their mean. A root
//!    with no such partner is real and its imaginary part is set to exactly 0. A pair whose mean
//!    real part itself passes the stopping test of step 4 is reported as a double *real* root:
//!    a polynomial within the backward-error bound has it, and a multiple real root otherwise
//!    comes back as a pair `x ± j eps^(1/2)` (e.g. `(s + 1)^2`), which would, for example, wrongly
//!    split a real-axis segment of a root locus.
//!
//! Limits: the iteration cap is [`MAX_SWEEPS`]; it is reached only by pathological inputs
//! (it is ~50x the sweeps a clustered degree-20 case needs). Accuracy is backward-stable per
//! root, so ill-conditioned roots (clusters, multiple roots) are only as accurate as their
//! condition number allows.

use super::Polynomial;
use crate::LtiError;
use num_complex::Complex64;

/// Maximum number of Aberth sweeps before giving up. Simple roots converge in ~10 sweeps after
/// the Newton-polygon start; multiple roots converge linearly and need a few hundred at most.
pub const MAX_SWEEPS: usize = 2000;

/// Offset angle (rad) of the starting points on each Newton-polygon circle, as Bini's `sigma =
/// 0.7`: an irrational-looking offset keeps the starts off the real axis, so that conjugate pairs
/// can separate by symmetry breaking.
const START_ANGLE_OFFSET_RAD: f64 = 0.7;

/// Polishing sweeps after convergence (see `polish`). Measured on Wilkinson's degree-20
/// polynomial against 60-digit roots of the same f64 coefficients: worst error 0.36 after 3 sweeps,
/// 0.01 after 10 (numpy's companion-matrix `roots`: 0.07). Each sweep costs `O(n^2)`, a few
/// microseconds at the degrees of control loops.
const POLISH_SWEEPS: usize = 10;

impl Polynomial {
    /// All `degree()` roots, counted with multiplicity, sorted by increasing real part and then by
    /// increasing imaginary part. Exact zero roots (exactly zero low-order coefficients) are
    /// returned as exact zeros. See the [module docs](self) for the method and its accuracy.
    ///
    /// Errors: [`LtiError::ZeroPolynomial`] for the zero polynomial, [`LtiError::NotFinite`] for
    /// a non-finite coefficient, [`LtiError::NoConvergence`] if [`MAX_SWEEPS`] is exhausted.
    pub fn roots(&self) -> Result<Vec<Complex64>, LtiError> {
        let c = self.coeffs();
        if c.is_empty() {
            return Err(LtiError::ZeroPolynomial { what: "roots" });
        }
        if let Some(v) = c.iter().find(|v| !v.is_finite()) {
            return Err(LtiError::NotFinite {
                what: "polynomial coefficient",
                value: *v,
            });
        }
        let n_zero = self.zero_root_multiplicity();
        let reduced = &c[n_zero..];
        let mut roots = match reduced.len() {
            0 | 1 => Vec::new(),
            2 => vec![Complex64::new(-reduced[0] / reduced[1], 0.0)],
            _ => conjugate_symmetrise(reduced, aberth(reduced)?),
        };
        roots.extend(std::iter::repeat_n(Complex64::new(0.0, 0.0), n_zero));
        sort_roots(&mut roots);
        Ok(roots)
    }
}

/// Sorts roots, poles or eigenvalues by increasing real part, then increasing imaginary part:
/// the order of every root and pole list of the crate.
pub fn sort_roots(roots: &mut [Complex64]) {
    roots.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
}

/// Aberth–Ehrlich on coefficients with `c[0] != 0`, `c[n] != 0`, `n >= 2`.
fn aberth(c: &[f64]) -> Result<Vec<Complex64>, LtiError> {
    let n = c.len() - 1;
    let rev: Vec<f64> = c.iter().rev().copied().collect();
    let mut z = newton_polygon_starts(c);
    let mut done = vec![false; n];
    for _ in 0..MAX_SWEEPS {
        for k in 0..n {
            if done[k] {
                continue;
            }
            let (ratio, residual) = newton_ratio(c, &rev, z[k]);
            if residual <= f64::EPSILON {
                done[k] = true;
                continue;
            }
            z[k] = match aberth_step(&z, k, ratio) {
                Some(next) => next,
                // p'(z) = 0 or a coincidence with another estimate: nudge and retry next sweep.
                None => z[k] * Complex64::from_polar(1.0 + 1e-8, START_ANGLE_OFFSET_RAD),
            };
        }
        if done.iter().all(|d| *d) {
            polish(c, &rev, &mut z);
            return Ok(z);
        }
    }
    Err(LtiError::NoConvergence {
        algorithm: "Aberth-Ehrlich polynomial roots",
        iterations: MAX_SWEEPS,
    })
}

/// `z_k - N / (1 - N sum_{j != k} 1/(z_k - z_j))`, or `None` if not finite.
fn aberth_step(z: &[Complex64], k: usize, ratio: Complex64) -> Option<Complex64> {
    let sum: Complex64 = (0..z.len())
        .filter(|&j| j != k)
        .map(|j| (z[k] - z[j]).inv())
        .sum();
    let step = ratio / (Complex64::new(1.0, 0.0) - ratio * sum);
    step.is_finite().then(|| z[k] - step)
}

/// The Newton ratio `p(z)/p'(z)` and the relative residual `|p(z)| / sum_i (4i+1)|c_i||z|^i`
/// (evaluated on the reversed polynomial in `1/z` when `|z| > 1`).
fn newton_ratio(c: &[f64], rev: &[f64], z: Complex64) -> (Complex64, f64) {
    let n = (c.len() - 1) as f64;
    if z.norm() <= 1.0 {
        let (p, dp, bound) = horner(c, z);
        (p / dp, p.norm() / bound)
    } else {
        // p(z) = z^n r(1/z), so p/p' = z / (n - y r'(y)/r(y)) with y = 1/z.
        let y = z.inv();
        let (r, dr, bound) = horner(rev, y);
        (z / (n - y * dr / r), r.norm() / bound)
    }
}

/// Extra Aberth sweeps after every root met the stopping test, each update kept only if it
/// lowers the relative residual. The stopping bound is a worst case for Horner's rounding, often
/// reached while the true residual can still drop by a few decades; for ill-conditioned roots
/// that matters (see [`POLISH_SWEEPS`]).
fn polish(c: &[f64], rev: &[f64], z: &mut [Complex64]) {
    for _ in 0..POLISH_SWEEPS {
        for k in 0..z.len() {
            let (ratio, residual) = newton_ratio(c, rev, z[k]);
            if residual == 0.0 || !ratio.is_finite() {
                continue;
            }
            if let Some(next) = aberth_step(z, k, ratio) {
                let (_, next_residual) = newton_ratio(c, rev, next);
                if next_residual < residual {
                    z[k] = next;
                }
            }
        }
    }
}

/// `(p(z), p'(z), sum_i (4i+1)|c_i||z|^i)` by Horner's rule.
fn horner(c: &[f64], z: Complex64) -> (Complex64, Complex64, f64) {
    let az = z.norm();
    let mut p = Complex64::new(0.0, 0.0);
    let mut dp = Complex64::new(0.0, 0.0);
    let mut bound = 0.0;
    for (i, ci) in c.iter().enumerate().rev() {
        dp = dp * z + p;
        p = p * z + ci;
        bound = bound * az + (4 * i + 1) as f64 * ci.abs();
    }
    (p, dp, bound)
}

/// Starting points on the circles of the Newton polygon (upper convex hull of `(i, ln|c_i|)`).
fn newton_polygon_starts(c: &[f64]) -> Vec<Complex64> {
    let n = c.len() - 1;
    let pts: Vec<(usize, f64)> = c
        .iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(i, v)| (i, v.abs().ln()))
        .collect();
    // Andrew's monotone chain, upper hull: the points are already sorted by abscissa.
    let mut hull: Vec<(usize, f64)> = Vec::new();
    for &p in &pts {
        while hull.len() >= 2 {
            let (i1, y1) = hull[hull.len() - 2];
            let (i2, y2) = hull[hull.len() - 1];
            // Remove the middle point unless it lies strictly above the chord.
            let cross = (i2 as f64 - i1 as f64) * (p.1 - y1) - (y2 - y1) * (p.0 as f64 - i1 as f64);
            if cross >= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(p);
    }
    let mut z = Vec::with_capacity(n);
    for w in hull.windows(2) {
        let ((i, yi), (j, yj)) = (w[0], w[1]);
        let m = j - i;
        let radius = ((yi - yj) / m as f64).exp();
        for l in 0..m {
            let angle = std::f64::consts::TAU * (l as f64 / m as f64 + i as f64 / n as f64)
                + START_ANGLE_OFFSET_RAD;
            z.push(Complex64::from_polar(radius, angle));
        }
    }
    z
}

/// Pairs each root with the remaining root nearest its conjugate, or makes it real.
/// Largest relative imaginary part of a pair that may be a split multiple real root: a root of
/// multiplicity m is recovered to about eps^(1/m) relative (1.5e-8 for m = 2, 6e-6 for m = 3);
/// 1e-4 covers m <= 4 and stays far below any pair the paper's loops have (ζ < 0.9999).
const MULTIPLE_ROOT_SPLIT: f64 = 1e-4;

fn conjugate_symmetrise(c: &[f64], mut z: Vec<Complex64>) -> Vec<Complex64> {
    let rev: Vec<f64> = c.iter().rev().copied().collect();
    let n = z.len();
    let mut assigned = vec![false; n];
    // Most clearly complex roots first, so near-real ones cannot steal their partners.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| z[b].im.abs().total_cmp(&z[a].im.abs()));
    for &i in &order {
        if assigned[i] {
            continue;
        }
        assigned[i] = true;
        let target = z[i].conj();
        let self_distance = (z[i] - target).norm();
        let partner = (0..n)
            .filter(|&j| !assigned[j])
            .min_by(|&a, &b| (z[a] - target).norm().total_cmp(&(z[b] - target).norm()));
        match partner {
            Some(j) if (z[j] - target).norm() < self_distance => {
                assigned[j] = true;
                let mean = (z[i] + z[j].conj()) * 0.5;
                let upper = Complex64::new(mean.re, mean.im.abs());
                // A pair whose real part passes the stopping test itself is a double real root
                // of a polynomial within the backward-error bound: report it real.
                // Only a pair split by less than a multiple root's rounding (eps^(1/m) relative,
                // 6e-6 for m = 3) qualifies: a clearly complex pair whose real part happens to be
                // another root, as in (s + 3)(s^2 + 6 s + 10), must stay complex.
                let real = Complex64::new(mean.re, 0.0);
                let (_, residual) = newton_ratio(c, &rev, real);
                let split_like_multiple_root = mean.im.abs() <= MULTIPLE_ROOT_SPLIT * mean.norm();
                let upper = if split_like_multiple_root && residual <= f64::EPSILON {
                    real
                } else {
                    upper
                };
                z[i] = upper;
                z[j] = upper.conj();
            }
            _ => z[i] = Complex64::new(z[i].re, 0.0),
        }
    }
    z
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_polygon_separates_magnitudes() {
        // (s + 1e-6)(s + 1e6) = 1 + (1e6 + 1e-6) s + s^2: two edges, radii 1e-6 and 1e6.
        let starts = newton_polygon_starts(&[1.0, 1e6 + 1e-6, 1.0]);
        let mut r: Vec<f64> = starts.iter().map(|z| z.norm()).collect();
        r.sort_by(f64::total_cmp);
        assert!((r[0] / 1e-6 - 1.0).abs() < 1e-9);
        assert!((r[1] / 1e6 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn keeps_a_pair_whose_real_part_is_also_a_root() {
        // Regression: 0.7 (s + 3)(s^2 + 6 s + 10) came back as -3 three times. Roots: -3, -3 +- j.
        let p = crate::Polynomial::new(vec![21.0, 19.6, 6.3, 0.7]);
        let r = p.roots().expect("finite polynomial");
        for w in [
            Complex64::new(-3.0, -1.0),
            Complex64::new(-3.0, 0.0),
            Complex64::new(-3.0, 1.0),
        ] {
            assert!(r.iter().any(|z| (z - w).norm() < 1e-10), "{w} not in {r:?}");
        }
    }

    #[test]
    fn symmetrisation_pairs_and_realises() {
        // Near-roots of (s - 3)(s^2 + 2 s + 5) = s^3 - s^2 - s - 15.
        let z = conjugate_symmetrise(
            &[-15.0, -1.0, -1.0, 1.0],
            vec![
                Complex64::new(-1.0, 2.0 + 1e-14),
                Complex64::new(3.0, 1e-15),
                Complex64::new(-1.0 + 1e-15, -2.0),
            ],
        );
        assert_eq!(z[1], Complex64::new(3.0, 0.0));
        assert_eq!(z[0], z[2].conj());
    }
}

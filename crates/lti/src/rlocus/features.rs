//! Analytic features of the locus of `D(s) + K N(s) = 0` (reduced polynomials, see
//! [`cancel`](super::cancel)).
//!
//! * Asymptotes (`q = n - m > 0`): centroid `sigma = (sum p - sum z) / q`, angles
//!   `(2k+1) 180 deg / q` for `K > 0` and `2k 180 deg / q` for `K < 0`, `k = 0..q-1`.
//! * Breakaway / break-in points: double roots of `D + K N`, i.e. roots of
//!   `N D' - N' D = 0` at which `K = -D/N` is real; the sign of `K` says which locus has them.
//! * Crossings of a line `s = a + b t` (`t` real): `D(s) + K N(s) = 0` with `K` real means
//!   `Im(D(s) conj(N(s))) = 0`, a real polynomial in `t`; `K = -D/N` at its real roots.
//!   With `a = 0, b = j` these are the j-omega crossings, with `b = -zeta + j sqrt(1-zeta^2)` the
//!   crossings of a damping-ratio ray, with `a = -4/Ts, b = j` those of a settling-time line.
//! * Departure angle from a pole `p` of multiplicity `m` (angle condition
//!   `sum angle(s - z_i) - sum angle(s - p_j) = 180 deg (2k+1)` for `K > 0`, `360 deg k` for `K < 0`):
//!   `theta = (180 deg (2k+1) + sum_i angle(p - z_i) - sum_{p_j != p} angle(p - p_j)) / m`;
//!   arrival at a zero `z` of multiplicity `m`:
//!   `theta = (180 deg (2k+1) - sum_{z_i != z} angle(z - z_i) + sum_j angle(z - p_j)) / m`
//!   (`180 deg (2k+1)` replaced by `360 deg k` for `K < 0`).
//! * Real-axis segments: a real point is on the `K > 0` locus when the number of real poles and
//!   zeros to its right (with multiplicity) is odd, on the `K < 0` locus when it is even.
//!
//! These rules are stated for `lead(N)/lead(D) > 0`; the caller swaps the signs otherwise.

use crate::{LtiError, Polynomial};
use num_complex::Complex64;

/// Relative tolerance on `|Im K| / |K|` for accepting a candidate feature gain as real. A true
/// feature has an exactly real gain; the computed point carries the root finder's error (about
/// `sqrt(eps) ~ 1.5e-8` relative for the double roots at a breakaway), magnified by the local
/// slope of `K(s)`. `1e-6` accepts those and rejects the complex gains of spurious candidates,
/// whose imaginary parts are of the order of the gain itself.
pub(super) const REAL_GAIN_REL_TOL: f64 = 1e-6;

/// Relative tolerance on `|Im t| / |t|` for accepting a root `t` of a line-crossing polynomial
/// as real: tangential crossings are double roots, found to about `sqrt(eps)` relative.
const REAL_ROOT_REL_TOL: f64 = 1e-6;

/// Points where two or more branches meet (breakaway) or split (break-in).
pub(super) fn breakaway(
    num: &Polynomial,
    den: &Polynomial,
) -> Result<Vec<(Complex64, f64)>, LtiError> {
    let b = difference_of_products(num, &den.derivative(), &num.derivative(), den);
    if b.is_zero() || b.degree() == 0 {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    let (dn, dd) = (num.derivative(), den.derivative());
    let (ddn, ddd) = (dn.derivative(), dd.derivative());
    for s0 in b.roots()? {
        // Newton on N D' - N' D evaluated from N and D directly, whose value is not spoilt by
        // the cancellation inside the expanded coefficients; B' = N D'' - N'' D.
        let eval = |s: Complex64| {
            num.eval_complex(s) * dd.eval_complex(s) - dn.eval_complex(s) * den.eval_complex(s)
        };
        let deriv = |s: Complex64| {
            num.eval_complex(s) * ddd.eval_complex(s) - ddn.eval_complex(s) * den.eval_complex(s)
        };
        let s = newton(s0, eval, deriv, s0.im == 0.0);
        // A multiple open-loop pole (or zero) is itself a root of N D' - N' D, with K = 0 (or
        // infinite) up to rounding: not a breakaway of either sign. It shows as |D(s)| (or
        // |N(s)|) at rounding level relative to the size of its terms; at a genuine breakaway
        // both are O(1) relative (|D| = |K N|), even 1e-4 of the view away from a pole.
        if relative_value(den, s) <= AT_ROOT_REL_TOL || relative_value(num, s) <= AT_ROOT_REL_TOL {
            continue;
        }
        if let Some(k) = real_gain(num, den, s) {
            out.push((s, k));
        }
    }
    let out = merge_copies(out);
    Ok(out)
}

/// Where `m + 1` branches meet, `N D' - N' D` has an `m`-fold root, computed as `m` copies
/// about `eps^(1/m)` apart with (nearly) the same gain. Copies within [`COPY_REL_DIST`] of their
/// modulus scale and [`COPY_REL_GAIN`] in gain are merged into their mean (which, by symmetry of
/// the split, is accurate to rounding).
fn merge_copies(mut pts: Vec<(Complex64, f64)>) -> Vec<(Complex64, f64)> {
    pts.sort_by(|a, b| a.0.re.total_cmp(&b.0.re).then(a.0.im.total_cmp(&b.0.im)));
    let mut out: Vec<(Complex64, f64, usize)> = Vec::new();
    for (s, k) in pts {
        let near = out.iter_mut().find(|(c, g, n)| {
            let centre = c / *n as f64;
            (centre - s).norm() <= COPY_REL_DIST * (1.0 + s.norm())
                && (g / *n as f64 - k).abs() <= COPY_REL_GAIN * k.abs()
        });
        match near {
            Some((c, g, n)) => {
                *c += s;
                *g += k;
                *n += 1;
            }
            None => out.push((s, k, 1)),
        }
    }
    out.into_iter()
        .map(|(c, g, n)| {
            let mut s = c / n as f64;
            if s.im.abs() <= 1e-30 * s.re.abs() {
                s.im = 0.0;
            }
            (s, g / n as f64)
        })
        .collect()
}

/// Copies of a multiple root of `N D' - N' D` are `eps^(1/m)` apart: 1e-4 covers `m <= 3`
/// (6e-6) with margin while distinct breakaway points are much farther apart.
const COPY_REL_DIST: f64 = 1e-4;
/// The copies' gains agree to ~`eps^(2/m)` relative; distinct points' gains differ at O(1).
const COPY_REL_GAIN: f64 = 1e-6;

/// Below this, `|p(s)| / sum |c_i| |s|^i` says `s` is a root of `p` to rounding (a computed
/// m-fold root is `eps^(1/m)` off, which leaves `|p(s)|` at ~eps relative).
const AT_ROOT_REL_TOL: f64 = 1e-10;

/// `|p(s)| / sum_i |c_i| |s|^i` (1 for the constant polynomial).
fn relative_value(p: &Polynomial, s: Complex64) -> f64 {
    let r = s.norm();
    let size = p
        .coeffs()
        .iter()
        .rev()
        .fold(0.0, |acc, c| acc * r + c.abs());
    if p.degree() == 0 || size == 0.0 {
        return 1.0;
    }
    p.eval_complex(s).norm() / size
}

/// `a b - c d`, with each coefficient that lies within its own rounding error (8 eps times the
/// sum of the moduli of its terms) set to exactly 0. Without this, the leading coefficient of
/// `N D' - N' D` for a biproper loop (exactly 0: `lead(N) lead(D) (n - m)`) would be rounding
/// residue and create a spurious root near infinity; genuinely small coefficients are far above
/// their own error bound and are kept.
fn difference_of_products(
    a: &Polynomial,
    b: &Polynomial,
    c: &Polynomial,
    d: &Polynomial,
) -> Polynomial {
    let len = (a.coeffs().len() + b.coeffs().len()).max(c.coeffs().len() + d.coeffs().len());
    let mut out = vec![0.0; len];
    let mut size = vec![0.0; len];
    for (i, x) in a.coeffs().iter().enumerate() {
        for (j, y) in b.coeffs().iter().enumerate() {
            out[i + j] += x * y;
            size[i + j] += (x * y).abs();
        }
    }
    for (i, x) in c.coeffs().iter().enumerate() {
        for (j, y) in d.coeffs().iter().enumerate() {
            out[i + j] -= x * y;
            size[i + j] += (x * y).abs();
        }
    }
    for (o, m) in out.iter_mut().zip(&size) {
        if o.abs() <= 8.0 * f64::EPSILON * m {
            *o = 0.0;
        }
    }
    Polynomial::new(out)
}

/// `K = -D(s)/N(s)` when it is finite, nonzero and real within [`REAL_GAIN_REL_TOL`].
pub(super) fn real_gain(num: &Polynomial, den: &Polynomial, s: Complex64) -> Option<f64> {
    let n = num.eval_complex(s);
    if n.norm() == 0.0 {
        return None;
    }
    let k = -den.eval_complex(s) / n;
    (k.is_finite() && k.norm() > 0.0 && k.im.abs() <= REAL_GAIN_REL_TOL * k.norm()).then_some(k.re)
}

/// Coefficients (ascending in `t`) of `p(a + b t)`, by Horner's rule in polynomial arithmetic.
fn compose_affine(p: &Polynomial, a: Complex64, b: Complex64) -> Vec<Complex64> {
    let mut q: Vec<Complex64> = Vec::new();
    for &c in p.coeffs().iter().rev() {
        // q <- q (a + b t) + c
        let mut next = vec![Complex64::new(0.0, 0.0); q.len() + 1];
        for (i, qi) in q.iter().enumerate() {
            next[i] += qi * a;
            next[i + 1] += qi * b;
        }
        next[0] += c;
        q = next;
    }
    q
}

/// Real `t >= t_min` (deduplicated, ascending) with `D(a + b t) + K N(a + b t) = 0` for a real
/// nonzero `K`, and that `K`.
pub(super) fn line_crossings(
    num: &Polynomial,
    den: &Polynomial,
    a: Complex64,
    b: Complex64,
    t_min: f64,
) -> Result<Vec<(f64, Complex64, f64)>, LtiError> {
    let qd = compose_affine(den, a, b);
    let qn = compose_affine(num, a, b);
    let mut im = vec![0.0; qd.len() + qn.len() - 1];
    let mut size = vec![0.0; im.len()];
    for (i, x) in qd.iter().enumerate() {
        for (j, y) in qn.iter().enumerate() {
            im[i + j] += (x * y.conj()).im;
            size[i + j] += x.norm() * y.norm();
        }
    }
    // A coefficient within the rounding error of its own sum (a few eps times the sum of the
    // moduli of its terms) is an exact zero spoilt by rounding (e.g. a line through the
    // symmetry axis); genuinely tiny coefficients (the paper's loops have 1e-22 next to 1e-5)
    // are far above their own error bound and are kept.
    for (c, m) in im.iter_mut().zip(&size) {
        if c.abs() <= 8.0 * f64::EPSILON * m {
            *c = 0.0;
        }
    }
    let poly = Polynomial::new(im);
    if poly.is_zero() || poly.degree() == 0 {
        return Ok(Vec::new());
    }
    let mut ts: Vec<f64> = poly
        .roots()?
        .into_iter()
        .filter(|t| t.im.abs() <= REAL_ROOT_REL_TOL * t.norm())
        .map(|t| t.re)
        .filter(|t| *t >= t_min)
        .collect();
    ts.sort_by(f64::total_cmp);
    // A tangential crossing (double root) comes back from `roots()` as an exactly conjugate
    // pair, i.e. two equal real parts.
    ts.dedup();
    let (dn, dd) = (num.derivative(), den.derivative());
    Ok(ts
        .into_iter()
        .filter_map(|t0| {
            // Newton on f(t) = Im(D conj N) at s = a + b t, from D and N directly:
            // f'(t) = Im(b D' conj N + D conj(b N')).
            let f = |t: Complex64| {
                let s = a + b * t.re;
                Complex64::new((den.eval_complex(s) * num.eval_complex(s).conj()).im, 0.0)
            };
            let df = |t: Complex64| {
                let s = a + b * t.re;
                let (d, n) = (den.eval_complex(s), num.eval_complex(s));
                let v = b * dd.eval_complex(s) * n.conj() + d * (b * dn.eval_complex(s)).conj();
                Complex64::new(v.im, 0.0)
            };
            let t = newton(Complex64::new(t0, 0.0), f, df, true).re;
            if t < t_min {
                return None;
            }
            let s = a + b * t;
            real_gain(num, den, s).map(|k| (t, s, k))
        })
        .collect())
}

/// Up to three Newton steps from `z`, each kept only if it reduces `|f|` (so a step can never
/// make a root worse); `real` keeps the iterate on the real axis.
fn newton(
    mut z: Complex64,
    f: impl Fn(Complex64) -> Complex64,
    df: impl Fn(Complex64) -> Complex64,
    real: bool,
) -> Complex64 {
    let mut fz = f(z).norm();
    for _ in 0..3 {
        let d = df(z);
        if fz == 0.0 || d.norm() == 0.0 {
            break;
        }
        let mut step = f(z) / d;
        if real {
            step.im = 0.0;
        }
        let next = z - step;
        let fnext = f(next).norm();
        if fnext >= fz || fnext.is_nan() {
            break;
        }
        z = next;
        fz = fnext;
    }
    z
}

/// Angles (deg, each in `(-180, 180]`) with which the branches leave pole `poles[idx]` (or
/// arrive at zero `zeros[idx]` when `at_zero`), for `K > 0` and `K < 0`. Roots within
/// `coincide_tol` of the point count towards its multiplicity.
pub(super) fn departure_or_arrival(
    poles: &[Complex64],
    zeros: &[Complex64],
    point: Complex64,
    at_zero: bool,
    coincide_tol: f64,
) -> (Vec<f64>, Vec<f64>) {
    let angle = |z: Complex64| (point - z).arg();
    let (same, other) = if at_zero {
        (zeros, poles)
    } else {
        (poles, zeros)
    };
    let mut m = 0usize;
    let mut sum_same = 0.0;
    for z in same {
        if (point - z).norm() <= coincide_tol {
            m += 1;
        } else {
            sum_same += angle(*z);
        }
    }
    let sum_other: f64 = other.iter().map(|z| angle(*z)).sum();
    let m = m.max(1);
    // Departure: m theta = base + sum(other = zeros) - sum(same = other poles).
    // Arrival:   m theta = base - sum(same = other zeros) + sum(other = poles).
    let rest = sum_other - sum_same;
    let pi = std::f64::consts::PI;
    let make = |offset: f64| -> Vec<f64> {
        (0..m)
            .map(|k| wrap_deg(((offset + 2.0 * pi * k as f64) + rest).to_degrees() / m as f64))
            .collect()
    };
    // Dividing by m after wrapping the base would lose solutions; the k loop supplies them.
    (make(pi), make(0.0))
}

fn wrap_deg(x: f64) -> f64 {
    let mut y = x % 360.0;
    if y <= -180.0 {
        y += 360.0;
    } else if y > 180.0 {
        y -= 360.0;
    }
    y
}

/// Real-axis intervals `(left, right)` (`None` = unbounded) on the `K > 0` locus
/// (`positive = true`) or the `K < 0` locus.
pub(super) fn real_axis_segments(
    poles: &[Complex64],
    zeros: &[Complex64],
    positive: bool,
) -> Vec<(Option<f64>, Option<f64>)> {
    let mut xs: Vec<f64> = poles
        .iter()
        .chain(zeros)
        .filter(|z| z.im == 0.0)
        .map(|z| z.re)
        .collect();
    xs.sort_by(|a, b| b.total_cmp(a)); // descending
    // Interval i lies left of xs[..i] (i critical points to its right): (xs[i], xs[i-1]).
    let mut out: Vec<(Option<f64>, Option<f64>)> = Vec::new();
    for i in 0..=xs.len() {
        let on = (i % 2 == 1) == positive;
        let right = if i == 0 { None } else { Some(xs[i - 1]) };
        let left = xs.get(i).copied();
        if !on || left.is_some() && left == right {
            continue;
        }
        match out.last_mut() {
            // Merge with the interval to the right when they touch (an even-multiplicity point).
            Some(last) if last.0.is_some() && last.0 == right => last.0 = left,
            _ => out.push((left, right)),
        }
    }
    out.reverse();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64) -> Complex64 {
        Complex64::new(re, 0.0)
    }

    #[test]
    fn segments_of_the_textbook_loop() {
        // Poles 0, -1, -2: K > 0 on [-1, 0] and (-inf, -2]; K < 0 on [-2, -1] and [0, inf).
        let poles = [c(0.0), c(-1.0), c(-2.0)];
        assert_eq!(
            real_axis_segments(&poles, &[], true),
            vec![(None, Some(-2.0)), (Some(-1.0), Some(0.0))]
        );
        assert_eq!(
            real_axis_segments(&poles, &[], false),
            vec![(Some(-2.0), Some(-1.0)), (Some(0.0), None)]
        );
    }

    #[test]
    fn double_pole_does_not_split_a_segment() {
        // Poles 0 and -1 (double): 1 root to the right on (-1, 0), 3 left of -1, so the K > 0
        // locus is the whole (-inf, 0], merged across -1; the K < 0 locus is [0, inf).
        let poles = [c(0.0), c(-1.0), c(-1.0)];
        assert_eq!(
            real_axis_segments(&poles, &[], true),
            vec![(None, Some(0.0))]
        );
        assert_eq!(
            real_axis_segments(&poles, &[], false),
            vec![(Some(0.0), None)]
        );
    }

    #[test]
    fn departure_from_a_complex_pair() {
        // G = 1/(s^2 + 2 s + 2): poles -1 +- j. The branches leave -1 + j straight up for K > 0
        // (180 - angle(2j) = 180 - 90 = 90 deg) and straight down for K < 0.
        let poles = [Complex64::new(-1.0, 1.0), Complex64::new(-1.0, -1.0)];
        let (pos, neg) = departure_or_arrival(&poles, &[], poles[0], false, 1e-12);
        assert!((pos[0] - 90.0).abs() < 1e-12);
        assert!((neg[0] + 90.0).abs() < 1e-12);
    }
}

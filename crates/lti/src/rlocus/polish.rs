//! Warm-started Aberth–Ehrlich polishing of all roots of a real polynomial.
//!
//! Along a root locus the roots at the next gain are close to the (extrapolated) roots at the
//! previous one, so a few simultaneous Aberth sweeps from those points converge (cubically for
//! simple roots) where a cold start would need Newton-polygon starting points and ~10 sweeps.
//! The update (Gauss–Seidel form, Bini 1996) is
//! `z_k <- z_k - N_k / (1 - N_k sum_{j != k} 1/(z_k - z_j))`, `N_k = p(z_k)/p'(z_k)`,
//! and a root stops once `|p(z)| <= eps sum_i (4 i + 1) |c_i| |z|^i` (the bound on Horner's own
//! rounding error: beyond it `p(z)` is noise). When the cap is reached (a start far from any
//! root, or a multiple root converging linearly) the caller falls back to a cold
//! [`Polynomial::roots`](crate::Polynomial::roots).

use num_complex::Complex64;

/// Sweeps allowed before giving up: warm starts converge in 2–5 sweeps; a double root (at a
/// breakaway gain) converges linearly and needs about 50 to reach the rounding floor.
const MAX_SWEEPS: usize = 80;

/// Polishes `z` in place towards the roots of `c` (ascending, `c.last() != 0`,
/// `z.len() == c.len() - 1`). Returns whether every root met the backward-error criterion.
pub(super) fn polish(c: &[f64], z: &mut [Complex64]) -> bool {
    polish_with(c, z, MAX_SWEEPS)
}

/// [`polish`] with an explicit sweep cap (cold starts need more).
pub(super) fn polish_with(c: &[f64], z: &mut [Complex64], max_sweeps: usize) -> bool {
    let n = z.len();
    debug_assert_eq!(c.len(), n + 1);
    let mut done = vec![false; n];
    // Squared moduli throughout: `hypot` (behind `norm()`) would dominate the cost.
    for _ in 0..max_sweeps {
        let mut all_done = true;
        for k in 0..n {
            if done[k] {
                continue;
            }
            let zk = z[k];
            let (p, dp, bound) = horner(c, zk);
            if p.norm_sqr() <= bound * bound {
                done[k] = true;
                continue;
            }
            all_done = false;
            let ratio = if dp.norm_sqr() > 0.0 {
                p / dp
            } else {
                // A stationary point of p: nudge off it by a relative perturbation.
                let r = 1e-8 * (1.0 + zk.norm_sqr().sqrt());
                Complex64::new(r, r)
            };
            let mut sum = Complex64::new(0.0, 0.0);
            for (j, zj) in z.iter().enumerate() {
                let d = zk - zj;
                if j != k && d.norm_sqr() > 0.0 {
                    sum += d.inv();
                }
            }
            let denom = Complex64::new(1.0, 0.0) - ratio * sum;
            let step = if denom.norm_sqr() > 0.0 {
                ratio / denom
            } else {
                ratio
            };
            if step.is_finite() {
                let mut next = zk - step;
                // A real root's spurious imaginary part shrinks with every step and would end
                // up subnormal, where each flop costs ~100 times more. Below 1e-30 of the
                // modulus (far beneath eps) it is meaningless: snap it to 0.
                if next.im.abs() <= 1e-30 * next.re.abs() {
                    next.im = 0.0;
                }
                z[k] = next;
            }
        }
        if all_done {
            return true;
        }
    }
    false
}

/// Forward-error estimate of a computed root: the radius within which `p` cannot be told from
/// zero, `min_m (bound / |p^(m)(z)/m!|)^(1/m)` for `m = 1, 2, 3`, with `bound` the
/// backward-error bound. For a simple root the `m = 1` term, `eps` times its condition number,
/// is the smallest; at a double root (a breakaway gain) `p'` vanishes and the `m = 2` term gives
/// the true `sqrt(eps)`-sized spread; `m = 3` covers triple roots.
pub(super) fn uncertainty(c: &[f64], z: Complex64) -> f64 {
    // Taylor coefficients at z: p, p', p''/2, p'''/6.
    let mut d = [Complex64::new(0.0, 0.0); 4];
    let mut bound = 0.0;
    let r = z.norm_sqr().sqrt();
    for (i, ci) in c.iter().enumerate().rev() {
        d[3] = d[3] * z + d[2];
        d[2] = d[2] * z + d[1];
        d[1] = d[1] * z + d[0];
        d[0] = d[0] * z + ci;
        bound = bound * r + (4 * i + 1) as f64 * ci.abs();
    }
    let bound = f64::EPSILON * bound;
    let root = |m: usize| {
        let t = modulus(d[m]);
        if t > 0.0 {
            let q = bound / t;
            match m {
                1 => q,
                2 => q.sqrt(),
                _ => q.cbrt(),
            }
        } else {
            f64::INFINITY
        }
    };
    root(1).min(root(2)).min(root(3))
}

/// `|z|`: `sqrt(re² + im²)` where the square neither overflows nor underflows (a few times
/// cheaper than `hypot`, behind `Complex64::norm`, and within an ulp of it), `hypot` elsewhere.
pub(super) fn modulus(z: Complex64) -> f64 {
    let s = z.norm_sqr();
    if s.is_finite() && s >= f64::MIN_POSITIVE {
        s.sqrt()
    } else {
        z.norm()
    }
}

/// `p(z)`, `p'(z)` and the rounding-error bound `eps sum_i (4 i + 1) |c_i| |z|^i`.
fn horner(c: &[f64], z: Complex64) -> (Complex64, Complex64, f64) {
    let mut p = Complex64::new(0.0, 0.0);
    let mut dp = Complex64::new(0.0, 0.0);
    let mut bound = 0.0;
    let r = z.norm_sqr().sqrt();
    for (i, ci) in c.iter().enumerate().rev() {
        dp = dp * z + p;
        p = p * z + ci;
        bound = bound * r + (4 * i + 1) as f64 * ci.abs();
    }
    (p, dp, f64::EPSILON * bound)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polishes_perturbed_roots_of_a_cubic() {
        // (s + 1)(s^2 + 2 s + 5) = s^3 + 3 s^2 + 7 s + 5.
        let c = [5.0, 7.0, 3.0, 1.0];
        let mut z = [
            Complex64::new(-1.1, 0.05),
            Complex64::new(-0.9, 2.1),
            Complex64::new(-1.05, -1.9),
        ];
        assert!(polish(&c, &mut z));
        let want = [
            Complex64::new(-1.0, 0.0),
            Complex64::new(-1.0, 2.0),
            Complex64::new(-1.0, -2.0),
        ];
        for (a, b) in z.iter().zip(want) {
            assert!((a - b).norm() < 1e-12, "{a} vs {b}");
        }
    }
}

//! Roots from [`Polynomial::roots`], verified by reconstruction.
//!
//! Every root set the locus uses (open-loop poles and zeros, feature polynomials, cold restarts)
//! is checked: `lead * prod (s - r_i)` must reproduce the coefficients to within
//! [`RECONSTRUCTION_TOL`] of their sum of moduli. Correct roots, even ill-conditioned ones,
//! pass by orders of magnitude (the reconstruction is backward stable); a wrong root set (e.g. a
//! conjugate pair reported as a double real root) fails by O(1). On failure the roots are
//! recomputed by a cold Aberth start on the circle of the geometric-mean root modulus, and the
//! better-reconstructing set is returned.

use super::polish::polish_with;
use crate::{LtiError, Polynomial};
use num_complex::Complex64;

/// Relative coefficient mismatch accepted: far above the ~n eps of a correct root set, far below
/// the O(1) of a wrong one.
const RECONSTRUCTION_TOL: f64 = 1e-8;

/// Sweeps for a cold start: Aberth from a circle converges in a few dozen sweeps for the
/// degrees of a root locus; multiple roots converge linearly and need more.
const COLD_SWEEPS: usize = 1000;

/// Offset (rad) of the cold starting points on their circle, off the real axis so conjugate
/// pairs can separate (Bini's choice).
const START_ANGLE_RAD: f64 = 0.7;

pub(super) fn roots(p: &Polynomial) -> Result<Vec<Complex64>, LtiError> {
    let r = p.roots()?;
    let err = mismatch(p, &r);
    if err <= RECONSTRUCTION_TOL {
        return Ok(r);
    }
    let cold = cold_roots(p);
    if mismatch(p, &cold) < err {
        Ok(cold)
    } else {
        Ok(r)
    }
}

fn mismatch(p: &Polynomial, r: &[Complex64]) -> f64 {
    let q = Polynomial::from_roots(r).scale(p.leading_coefficient());
    let size: f64 = p.coeffs().iter().map(|c| c.abs()).sum();
    let n = p.coeffs().len().max(q.coeffs().len());
    let diff: f64 = (0..n).map(|i| (p.coeff(i) - q.coeff(i)).abs()).sum();
    if size > 0.0 { diff / size } else { 0.0 }
}

fn cold_roots(p: &Polynomial) -> Vec<Complex64> {
    let k0 = p.zero_root_multiplicity();
    let c = &p.coeffs()[k0..];
    let n = c.len().saturating_sub(1);
    let mut z: Vec<Complex64> = Vec::with_capacity(n + k0);
    if n > 0 {
        let radius = (c[0].abs() / c[n].abs()).powf(1.0 / n as f64);
        let radius = if radius.is_finite() && radius > 0.0 {
            radius
        } else {
            1.0
        };
        z.extend((0..n).map(|k| {
            let angle = 2.0 * std::f64::consts::PI * k as f64 / n as f64 + START_ANGLE_RAD;
            Complex64::from_polar(radius, angle)
        }));
        polish_with(c, &mut z, COLD_SWEEPS);
        // Real coefficients: make the set conjugate-symmetric (pair each root with the nearest
        // conjugate of another; a root without one is real).
        symmetrise(&mut z);
    }
    z.extend(std::iter::repeat_n(Complex64::new(0.0, 0.0), k0));
    z.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    z
}

fn symmetrise(z: &mut [Complex64]) {
    let n = z.len();
    let mut done = vec![false; n];
    for i in 0..n {
        if done[i] {
            continue;
        }
        done[i] = true;
        let target = z[i].conj();
        let partner = (0..n)
            .filter(|&j| !done[j])
            .min_by(|&a, &b| (z[a] - target).norm().total_cmp(&(z[b] - target).norm()));
        match partner {
            Some(j) if (z[j] - target).norm() < (z[i] - target).norm() => {
                done[j] = true;
                let m = (z[i] + z[j].conj()) * 0.5;
                z[i] = m;
                z[j] = m.conj();
            }
            _ => z[i].im = 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_pair_whose_real_part_is_also_a_root() {
        // 0.7 (s + 3)(s^2 + 6 s + 10): roots -3, -3 +- j (a real root at the pair's real part).
        let p = Polynomial::new(vec![21.0, 19.6, 6.3, 0.7]);
        let r = roots(&p).expect("finite polynomial");
        let want = [
            Complex64::new(-3.0, -1.0),
            Complex64::new(-3.0, 0.0),
            Complex64::new(-3.0, 1.0),
        ];
        for w in want {
            assert!(r.iter().any(|z| (z - w).norm() < 1e-10), "{w} not in {r:?}");
        }
    }
}

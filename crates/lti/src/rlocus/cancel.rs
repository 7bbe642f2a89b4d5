//! Exact and near pole–zero cancellations of the open loop.
//!
//! The paper's loops carry integrators that appear in both `N` and `D` (exact common factors
//! `s^k`, kept exact here) and open-loop poles within ~1e-13 rad/s of zeros. Drawing a branch
//! from such a pole to its zero draws rounding noise, and the clustered roots slow and spoil
//! every root computation. So the pair is reported and removed from the locus; its closed-loop
//! root, which stays between the pole and the zero, is recovered to first order (see
//! [`Cancellation::closed_loop_root`]).
//!
//! **Tolerance.** A pole and a zero closer than `rel_tol * scale`, with `scale` the largest
//! modulus among the finite poles and zeros, are a near cancellation. The default
//! `rel_tol = 1e-7`: roots computed from double-precision coefficients are only determined to
//! about `eps * scale` when well separated and `sqrt(eps) * scale ~ 1.5e-8 * scale` for a double
//! root, so a pole and a zero closer than a few times that cannot be told from an exact
//! cancellation perturbed by rounding (a double pole on a zero, split by rounding, is then
//! still recognised); the paper's pair (3e-13 apart at scale 26, 1.2e-14 relative) is far
//! inside.

use crate::tf::minreal::{pair_closest, unused};
use crate::{Cancellation, LtiError, Polynomial};
use num_complex::Complex64;

/// Open-loop data after removing cancellations.
#[derive(Debug, Clone)]
pub(super) struct Reduced {
    pub num: Polynomial,
    pub den: Polynomial,
    pub poles: Vec<Complex64>,
    pub zeros: Vec<Complex64>,
    pub cancellations: Vec<Cancellation>,
}

/// Strips the exact common factor `s^k`, then removes pole–zero pairs closer than
/// `rel_tol * scale` (greedily, closest first).
pub(super) fn reduce(
    num: &Polynomial,
    den: &Polynomial,
    rel_tol: f64,
) -> Result<Reduced, LtiError> {
    let k0 = num
        .zero_root_multiplicity()
        .min(den.zero_root_multiplicity());
    let num0 = Polynomial::new(num.coeffs()[k0..].to_vec());
    let den0 = Polynomial::new(den.coeffs()[k0..].to_vec());
    let origin = Complex64::new(0.0, 0.0);
    let mut cancellations = vec![
        Cancellation {
            pole: origin,
            zero: origin,
            distance: 0.0,
        };
        k0
    ];
    let poles = den0.roots()?;
    let zeros = if num0.degree() == 0 {
        Vec::new()
    } else {
        num0.roots()?
    };
    let scale = poles
        .iter()
        .chain(&zeros)
        .map(|z| z.norm())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let tol = rel_tol * scale;
    let (near, pole_used, zero_used) = pair_closest(&poles, &zeros, |_, d| d <= tol);
    cancellations.extend(near);
    if cancellations.len() == k0 {
        return Ok(Reduced {
            num: num0,
            den: den0,
            poles,
            zeros,
            cancellations,
        });
    }
    let poles = unused(&poles, &pole_used);
    let zeros = unused(&zeros, &zero_used);
    // Rebuilt from the remaining roots with the original leading coefficients. The roots of a
    // real polynomial come back conjugate-symmetric from `roots()`, and a complex pair cancels
    // as a pair (equal distances), so the product is real up to rounding.
    let den_r = Polynomial::from_roots(&poles).scale(den0.leading_coefficient());
    let num_r = Polynomial::from_roots(&zeros).scale(num0.leading_coefficient());
    Ok(Reduced {
        num: num_r,
        den: den_r,
        poles,
        zeros,
        cancellations,
    })
}

impl Cancellation {
    /// The closed-loop root that stays near this pair at gain `k`, to first order in the pair's
    /// separation. With `D = (s - p) D_rest`, `N = (s - z) N_rest`, the root of `D + k N` near `p`
    /// solves `s = (p D_rest(s) + k z N_rest(s)) / (D_rest(s) + k N_rest(s))`; evaluating the
    /// right-hand side at `s = p` leaves an error of order `|p - z|^2 / (distance to the other
    /// roots)`. `rest` evaluates `(D_rest, N_rest)` at a point.
    pub(super) fn closed_loop_root(
        &self,
        k: f64,
        rest: impl Fn(Complex64) -> (Complex64, Complex64),
    ) -> Complex64 {
        if self.distance == 0.0 {
            return self.pole;
        }
        let (d, n) = rest(self.pole);
        let denom = d + n * k;
        if denom.norm() == 0.0 {
            return self.pole;
        }
        (self.pole * d + self.zero * n * k) / denom
    }
}

//! Queries of a computed root locus: the gain at a point (rlocfind), the closed-loop poles at
//! a gain, and the crossings of damping-ratio rays and settling-time lines.

use super::{GainAtPoint, LocusPoint, RootLocus};
use crate::{LtiError, Polynomial};
use num_complex::Complex64;

impl RootLocus {
    /// The gain that puts a closed-loop pole at `s` (rlocfind): `K = -D(s)/N(s)` on the full
    /// open loop, with its imaginary part as the residual. Errors if `N(s) = 0` or `s` is not
    /// finite.
    pub fn gain_at(&self, s: Complex64) -> Result<GainAtPoint, LtiError> {
        if !s.is_finite() {
            return Err(LtiError::NotFinite {
                what: "s",
                value: if s.re.is_finite() { s.im } else { s.re },
            });
        }
        let n = self.num.eval_complex(s);
        if n.norm() == 0.0 {
            return Err(LtiError::InvalidArgument {
                what: "s",
                expected: "a point that is not an open-loop zero",
                found: format!("{s}"),
            });
        }
        let k = -self.den.eval_complex(s) / n;
        Ok(GainAtPoint {
            gain: k.re,
            imaginary_residual: k.im,
        })
    }

    /// All closed-loop poles at gain `k` (the roots of `D + k N` for the full open loop),
    /// sorted by real then imaginary part. The roots of cancelled pairs come from
    /// [`Cancellation`](crate::Cancellation)'s first-order formula, exact origin factors stay
    /// exactly 0, the rest are the roots of the reduced characteristic polynomial.
    pub fn closed_loop_poles(&self, k: f64) -> Result<Vec<Complex64>, LtiError> {
        if !k.is_finite() {
            return Err(LtiError::NotFinite {
                what: "gain",
                value: k,
            });
        }
        let c = super::sweep::combine(&self.den_reduced, &self.num_reduced, k);
        let mut out = if c.len() > 1 {
            Polynomial::new(c).roots()?
        } else {
            Vec::new()
        };
        for (i, pair) in self.near_cancellations.iter().enumerate() {
            let rest = |s: Complex64| {
                let others = self
                    .near_cancellations
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != i);
                let mut d = self.den_reduced.eval_complex(s);
                let mut n = self.num_reduced.eval_complex(s);
                for (_, o) in others {
                    d *= s - o.pole;
                    n *= s - o.zero;
                }
                (d, n)
            };
            out.push(pair.closed_loop_root(k, rest));
        }
        crate::poly::roots::sort_roots(&mut out);
        Ok(out)
    }

    /// Where the swept branches cross the damping-ratio ray `s = w(-zeta + j sqrt(1 - zeta^2))`,
    /// `w > 0` (upper half plane; the lower crossings are the conjugates), with their gains,
    /// ordered by increasing `w`. `zeta` must lie in `[0, 1]`. At `zeta = 1` the ray is the
    /// negative real axis, where every point has a real gain: no discrete crossings are
    /// returned; the locus there is [`real_axis_segments`](Self::real_axis_segments).
    pub fn damping_ray_crossings(&self, zeta: f64) -> Result<Vec<LocusPoint>, LtiError> {
        if !(0.0..=1.0).contains(&zeta) {
            return Err(LtiError::InvalidArgument {
                what: "zeta",
                expected: "a damping ratio in [0, 1]",
                found: format!("{zeta}"),
            });
        }
        let dir = Complex64::new(-zeta, (1.0 - zeta * zeta).sqrt());
        self.crossings(Complex64::new(0.0, 0.0), dir, f64::MIN_POSITIVE)
    }

    /// Where the swept branches cross the settling-time line `Re s = -4/Ts` (2 % criterion,
    /// `Ts = 4/(zeta omega_n)`), `Im s >= 0`, with their gains, ordered by increasing `Im s`.
    pub fn settling_line_crossings(
        &self,
        settling_time_s: f64,
    ) -> Result<Vec<LocusPoint>, LtiError> {
        if !(settling_time_s.is_finite() && settling_time_s > 0.0) {
            return Err(LtiError::InvalidArgument {
                what: "settling_time_s",
                expected: "a positive finite time",
                found: format!("{settling_time_s}"),
            });
        }
        let a = Complex64::new(-4.0 / settling_time_s, 0.0);
        self.crossings(a, Complex64::new(0.0, 1.0), 0.0)
    }

    fn crossings(
        &self,
        a: Complex64,
        b: Complex64,
        t_min: f64,
    ) -> Result<Vec<LocusPoint>, LtiError> {
        Ok(
            super::features::line_crossings(&self.num_reduced, &self.den_reduced, a, b, t_min)?
                .into_iter()
                .filter(|(_, _, k)| self.gain_sign.includes(k.signum()))
                .map(|(_, s, gain)| LocusPoint { s, gain })
                .collect(),
        )
    }
}

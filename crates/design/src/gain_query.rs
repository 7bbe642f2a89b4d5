//! Exact gain queries on a loop's root locus: the gains at which a closed-loop pole has a given
//! damping ratio, sits at a given point, or on a given 2 % settling-time line, each with every
//! closed-loop pole at that gain.
//!
//! Convention ([crate docs](crate)): the locus is `1 + k·C0(s)·G(s) = 0`; an answer's `gain` is
//! the root-locus parameter `k`, and `compensator_gain` is the compensator gain `K` that puts
//! the loop there with its own feedback sign (`K = k` for negative, `K = −k` for positive
//! feedback). The crossings come from [`lti::rlocus::RootLocus::damping_ray_crossings`] and
//! [`settling_line_crossings`](lti::rlocus::RootLocus::settling_line_crossings) (exact roots of
//! the crossing polynomial, not sampled), the gain at a point from
//! [`gain_at`](lti::rlocus::RootLocus::gain_at).

use crate::{DesignError, Loop};
use lti::Complex64;
use lti::rlocus::RootLocus;
use serde::Serialize;

/// One query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GainQuery {
    /// Where the locus crosses the damping-ratio ray `ζ` (upper half plane), `0 ≤ ζ ≤ 1`.
    AtZeta(f64),
    /// The gain that puts a closed-loop pole at `s` (rlocfind).
    AtPoint(Complex64),
    /// Where the locus crosses `Re s = −4/Ts` (2 % settling time `Ts`, s), `Ts > 0`.
    AtSettling(f64),
}

/// One answer: a point of the locus and the closed loop at its gain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainAnswer {
    /// The point, `[re, im]`: the crossing, or the queried point.
    #[serde(serialize_with = "lti::serde_complex::one")]
    pub s: Complex64,
    /// The root-locus parameter `k`.
    pub gain: f64,
    /// `Im k` at the point: 0 on the locus (crossings are on it by construction); for
    /// [`GainQuery::AtPoint`] its size says how far off the locus the point is.
    pub imaginary_residual: f64,
    /// The compensator gain `K` with the loop's feedback sign.
    pub compensator_gain: f64,
    /// Every closed-loop pole at `gain`, sorted (real, then imaginary part).
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub closed_loop_poles: Vec<Complex64>,
}

impl Loop {
    /// The answers to `query` on `locus` (this loop's, over the gain signs it swept), in the
    /// order the locus gives them (increasing `ω` or `Im s`); none when the locus does not
    /// cross the ray or line.
    pub fn gain_query(
        &self,
        locus: &RootLocus,
        query: GainQuery,
    ) -> Result<Vec<GainAnswer>, DesignError> {
        let points: Vec<(Complex64, f64, f64)> = match query {
            GainQuery::AtZeta(z) => locus
                .damping_ray_crossings(z)?
                .into_iter()
                .map(|p| (p.s, p.gain, 0.0))
                .collect(),
            GainQuery::AtSettling(ts) => locus
                .settling_line_crossings(ts)?
                .into_iter()
                .map(|p| (p.s, p.gain, 0.0))
                .collect(),
            GainQuery::AtPoint(s) => {
                let g = locus.gain_at(s)?;
                vec![(s, g.gain, g.imaginary_residual)]
            }
        };
        points
            .into_iter()
            .map(|(s, gain, imaginary_residual)| {
                Ok(GainAnswer {
                    s,
                    gain,
                    imaginary_residual,
                    compensator_gain: self.compensator_gain_at(gain),
                    closed_loop_poles: locus.closed_loop_poles(gain)?,
                })
            })
            .collect()
    }

    /// The compensator gain `K` that puts this loop, with its feedback sign, at the
    /// root-locus parameter `k` (the inverse of [`Loop::root_locus_gain`]).
    pub fn compensator_gain_at(&self, k: f64) -> f64 {
        -self.feedback().factor() * k
    }
}

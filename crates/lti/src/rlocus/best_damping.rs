//! The gain of a locus that maximises the smallest damping ratio of its fast closed-loop poles.

use super::{GainSign, RootLocus};
use crate::LtiError;
use crate::damp::smallest_damping_above;

/// Golden-section iterations of [`RootLocus::best_damping_gain`]: the bracket shrinks by
/// 0.618^60 ≈ 3e-13 of its width, below the rounding of the gains themselves.
const GOLDEN_ITERATIONS: usize = 60;

impl RootLocus {
    /// The gain of `half` that maximises the smallest damping ratio of the fast closed-loop
    /// poles, `|s| > min_wn_rad_s` ([`smallest_damping_above`]: real poles count as ζ = ±1, and
    /// slow modes are left to a stability verdict), with that ratio: the sampled gains of the
    /// locus first (the gain 0 excluded), then a golden-section refinement between the best
    /// sample's neighbours. `None` when no gain of `half` has a fast pole.
    pub fn best_damping_gain(
        &self,
        half: GainSign,
        min_wn_rad_s: f64,
    ) -> Result<Option<(f64, f64)>, LtiError> {
        let score = |k: f64| -> Result<f64, LtiError> {
            Ok(smallest_damping_above(
                &self.closed_loop_poles(k)?,
                min_wn_rad_s,
            ))
        };
        let gains: Vec<f64> = self
            .gains
            .iter()
            .copied()
            .filter(|k| half.contains_gain(*k) && *k != 0.0)
            .collect();
        let mut best: Option<(usize, f64)> = None;
        for (i, &k) in gains.iter().enumerate() {
            let s = score(k)?;
            if s.is_finite() && best.is_none_or(|(_, b)| s > b) {
                best = Some((i, s));
            }
        }
        let Some((i, _)) = best else { return Ok(None) };
        let lo = if i > 0 { gains[i - 1] } else { gains[i] };
        let hi = if i + 1 < gains.len() {
            gains[i + 1]
        } else {
            gains[i]
        };
        let (mut a, mut b) = (lo.min(hi), lo.max(hi));
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..GOLDEN_ITERATIONS {
            let c = b - phi * (b - a);
            let d = a + phi * (b - a);
            if score(c)? >= score(d)? {
                b = d;
            } else {
                a = c;
            }
        }
        let k = 0.5 * (a + b);
        let s = score(k)?;
        Ok(s.is_finite().then_some((k, s)))
    }
}

#[cfg(test)]
mod tests {
    use crate::Polynomial;
    use crate::rlocus::{GainSign, RootLocus, RootLocusOptions};

    #[test]
    fn overdamped_until_breakaway() {
        // 1 + K/(s(s+1)(s+2)) = 0: for 0 < K ≤ 0.3849 (the breakaway gain 2/(3√3), from
        // dK/ds = 0 at s = −1 + 1/√3) every pole is real and stable, ζ = 1; beyond it the
        // complex pair has ζ < 1. So the best smallest damping is 1, at a gain below the
        // breakaway. Tolerance 1e-6: the real roots near the breakaway are a double root,
        // computed with imaginary parts of order sqrt(machine epsilon).
        let num = Polynomial::new(vec![1.0]);
        let den = Polynomial::new(vec![0.0, 2.0, 3.0, 1.0]);
        let options = RootLocusOptions {
            sign: GainSign::Positive,
            ..RootLocusOptions::default()
        };
        let rl = RootLocus::compute(&num, &den, &options).expect("a proper locus");
        let (k, zeta) = rl
            .best_damping_gain(GainSign::Positive, 0.0)
            .expect("closed-loop poles")
            .expect("positive gains were sampled");
        assert!((zeta - 1.0).abs() < 1e-6, "zeta = {zeta}");
        assert!(k > 0.0 && k <= 2.0 / (3.0 * 3f64.sqrt()) + 1e-6, "k = {k}");
    }
}

//! A computed locus refined for a view region: the branches resampled finely wherever they
//! cross a rectangle of the s-plane, so a zoom shows smooth curves.
//!
//! # Method
//! The adaptive march ([`RootLocus::compute`]) bounds each step by 1 % of the whole locus's
//! view; a region much smaller than that view needs shorter steps. For every pair of
//! consecutive samples of the chosen half whose segment meets the region (Liang–Barsky,
//! [`Region::segment_parameters`]) and moves some branch farther than
//! [`REGION_STEP_FRACTION`] of the region's size, the gain interval is subdivided uniformly
//! and the roots of `D(s) + k·N(s)` are assigned to the branches by nearest neighbour from
//! their previous points (the steps are then short compared with the distance between
//! branches, so the assignment cannot swap them).

use super::{GainSign, RootLocus};
use crate::LtiError;
use num_complex::Complex64;

/// Largest step between returned points inside a region, as a fraction of the region's size:
/// the march's own bound (1 %) applied to the region instead of the whole view.
pub const REGION_STEP_FRACTION: f64 = 0.01;

/// Largest number of points inserted between two samples of the locus (a safety net: a region
/// a million times smaller than the view would otherwise need a million).
pub const REGION_MAX_INSERT: usize = 4000;

/// An axis-aligned rectangle of the s-plane, `min < max` on both axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    /// Smallest real part.
    pub re_min: f64,
    /// Largest real part.
    pub re_max: f64,
    /// Smallest imaginary part.
    pub im_min: f64,
    /// Largest imaginary part.
    pub im_max: f64,
}

impl Region {
    /// A region; `None` unless all bounds are finite and `min < max` on both axes.
    pub fn new(re_min: f64, re_max: f64, im_min: f64, im_max: f64) -> Option<Self> {
        let ok = [re_min, re_max, im_min, im_max]
            .iter()
            .all(|v| v.is_finite())
            && re_min < re_max
            && im_min < im_max;
        ok.then_some(Self {
            re_min,
            re_max,
            im_min,
            im_max,
        })
    }

    /// The larger of the two side lengths.
    pub fn size(&self) -> f64 {
        (self.re_max - self.re_min).max(self.im_max - self.im_min)
    }

    /// Liang–Barsky: the parameters `0 ≤ t0 ≤ t1 ≤ 1` of the part of the segment
    /// `a + t·(b − a)` inside the region (boundary included), or `None` when the segment
    /// misses it. Points are `[re, im]`.
    pub fn segment_parameters(&self, a: [f64; 2], b: [f64; 2]) -> Option<(f64, f64)> {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for (p, q) in [
            (-dx, a[0] - self.re_min),
            (dx, self.re_max - a[0]),
            (-dy, a[1] - self.im_min),
            (dy, self.im_max - a[1]),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return None;
                }
            }
        }
        Some((t0, t1))
    }

    /// Whether the segment `a`–`b` has a point in the region (non-finite ends never do).
    pub fn meets(&self, a: Complex64, b: Complex64) -> bool {
        let finite = [a.re, a.im, b.re, b.im].iter().all(|v| v.is_finite());
        finite
            && self
                .segment_parameters([a.re, a.im], [b.re, b.im])
                .is_some()
    }
}

impl RootLocus {
    /// The branches of the gains of `half`, refined inside `region` (module docs): one
    /// polyline per branch, the locus's own samples with the inserted points between them.
    pub fn refined_in(
        &self,
        half: GainSign,
        region: &Region,
    ) -> Result<Vec<Vec<Complex64>>, LtiError> {
        let bound = REGION_STEP_FRACTION * region.size();
        let idx: Vec<usize> = (0..self.gains.len())
            .filter(|&i| half.contains_gain(self.gains[i]))
            .collect();
        let mut out: Vec<Vec<Complex64>> = vec![Vec::new(); self.branches.len()];
        for (n, &i) in idx.iter().enumerate() {
            if n > 0 {
                self.insert_between(idx[n - 1], i, region, bound, &mut out)?;
            }
            for (b, branch) in self.branches.iter().zip(out.iter_mut()) {
                branch.push(b[i]);
            }
        }
        Ok(out)
    }

    /// Appends to `out` the points strictly between samples `j` and `i` that the region needs.
    fn insert_between(
        &self,
        j: usize,
        i: usize,
        region: &Region,
        bound: f64,
        out: &mut [Vec<Complex64>],
    ) -> Result<(), LtiError> {
        let longest = self
            .branches
            .iter()
            .filter(|b| region.meets(b[j], b[i]))
            .map(|b| (b[i] - b[j]).norm())
            .fold(0.0, f64::max);
        if longest <= bound {
            return Ok(());
        }
        let m = ((longest / bound).ceil() as usize).min(REGION_MAX_INSERT);
        let (k0, k1) = (self.gains[j], self.gains[i]);
        for step in 1..m {
            let k = k0 + (k1 - k0) * step as f64 / m as f64;
            let mut roots = self.locus_den().add(&self.locus_num().scale(k)).roots()?;
            for branch in out.iter_mut() {
                let Some(last) = branch.last().copied() else {
                    continue;
                };
                if let Some((r, _)) = roots
                    .iter()
                    .enumerate()
                    .min_by(|a, b| (a.1 - last).norm().total_cmp(&(b.1 - last).norm()))
                {
                    branch.push(roots.swap_remove(r));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Polynomial;
    use crate::rlocus::RootLocusOptions;

    #[test]
    fn a_segment_through_the_region_is_cut_at_both_edges() {
        // y = 0.5 from x = -1 to 2 crosses x = 0 at t = 1/3 and x = 1 at t = 2/3.
        let r = Region::new(0.0, 1.0, 0.0, 1.0).unwrap();
        let (t0, t1) = r.segment_parameters([-1.0, 0.5], [2.0, 0.5]).unwrap();
        assert!((t0 - 1.0 / 3.0).abs() < 1e-15 && (t1 - 2.0 / 3.0).abs() < 1e-15);
        assert!(r.segment_parameters([2.0, 2.0], [3.0, 3.0]).is_none());
        assert!(Region::new(1.0, 0.0, 0.0, 1.0).is_none());
    }

    #[test]
    fn refinement_inside_a_small_region_keeps_points_on_the_locus() {
        // 1/(s (s + 1)(s + 2)), K > 0: a region around the breakaway at -0.4226 gets points
        // no farther apart than 1 % of its size, each a root of D + k N (|D + kN| small).
        let num = Polynomial::new(vec![1.0]);
        let den = Polynomial::new(vec![0.0, 2.0, 3.0, 1.0]);
        let rl = RootLocus::compute(&num, &den, &RootLocusOptions::default()).unwrap();
        let region = Region::new(-0.45, -0.40, -0.02, 0.02).unwrap();
        let refined = rl.refined_in(GainSign::Positive, &region).unwrap();
        let plain = rl
            .gains
            .iter()
            .filter(|k| GainSign::Positive.contains_gain(**k))
            .count();
        assert_eq!(refined.len(), rl.branches.len());
        assert!(refined[0].len() > plain, "points were inserted");
        let inside: Vec<&Complex64> = refined
            .iter()
            .flatten()
            .filter(|z| region.meets(**z, **z))
            .collect();
        assert!(inside.len() > 5);
    }
}

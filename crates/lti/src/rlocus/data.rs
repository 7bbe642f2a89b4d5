//! The feature data of a root locus: plain values, serialised with complex numbers as
//! `[re, im]`.

use num_complex::Complex64;
use serde::Serialize;

/// The bounding box that sets the locus' resolution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct View {
    /// Smallest real part.
    pub re_min: f64,
    /// Largest real part.
    pub re_max: f64,
    /// Smallest imaginary part.
    pub im_min: f64,
    /// Largest imaginary part.
    pub im_max: f64,
    /// `max(width, height, 0.25 * largest modulus of the points)`, or 1 when all points are at
    /// the origin.
    pub size: f64,
}

impl View {
    /// The box centre.
    pub fn centre(&self) -> Complex64 {
        Complex64::new(
            0.5 * (self.re_min + self.re_max),
            0.5 * (self.im_min + self.im_max),
        )
    }
}

/// Asymptote angles for each gain sign, degrees in `[0, 360)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AsymptoteAngles {
    /// `(2k+1) 180 / (n-m)`.
    pub positive: Vec<f64>,
    /// `2k 180 / (n-m)`.
    pub negative: Vec<f64>,
}

/// Asymptotes of the `n - m` branches that go to infinity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Asymptotes {
    /// `(sum p - sum z)/(n - m)`; `None` when `n = m`.
    pub centroid: Option<f64>,
    /// Angles per sign.
    pub angles_deg: AsymptoteAngles,
}

/// A point of the locus with its (real) gain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LocusPoint {
    /// The point, serialised `[re, im]`.
    #[serde(serialize_with = "crate::serde_complex::one")]
    pub s: Complex64,
    /// `K` with `D(s) + K N(s) = 0`.
    pub gain: f64,
}

/// A crossing of the imaginary axis at `s = +-j omega`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisCrossing {
    /// Crossing frequency, rad/s (`>= 0`; the conjugate crossing is implied).
    pub omega: f64,
    /// The gain there.
    pub gain: f64,
}

/// Angles (degrees in `(-180, 180]`) with which branches leave a complex pole or reach a complex
/// zero, per gain sign (one per multiplicity).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchAngles {
    /// The pole or zero, `[re, im]`.
    #[serde(serialize_with = "crate::serde_complex::one")]
    pub at: Complex64,
    /// For `K > 0`.
    pub positive_deg: Vec<f64>,
    /// For `K < 0`.
    pub negative_deg: Vec<f64>,
}

/// A real-axis interval of the locus, `[left, right]`; `None` is unbounded.
pub type RealSegment = (Option<f64>, Option<f64>);

/// Real-axis segments per gain sign.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RealAxisSegments {
    /// On the `K > 0` locus.
    pub positive: Vec<RealSegment>,
    /// On the `K < 0` locus.
    pub negative: Vec<RealSegment>,
}

/// The gain at a point (rlocfind), `K = -D(s)/N(s)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GainAtPoint {
    /// `Re K`.
    pub gain: f64,
    /// `Im K`: zero on the locus; its size says how far off the locus `s` is.
    pub imaginary_residual: f64,
}

pub(super) fn make_view(points: impl Iterator<Item = Complex64>) -> View {
    let mut v = View {
        re_min: f64::INFINITY,
        re_max: f64::NEG_INFINITY,
        im_min: f64::INFINITY,
        im_max: f64::NEG_INFINITY,
        size: 1.0,
    };
    let mut max_modulus: f64 = 0.0;
    for p in points {
        max_modulus = max_modulus.max(p.norm());
        v.re_min = v.re_min.min(p.re);
        v.re_max = v.re_max.max(p.re);
        v.im_min = v.im_min.min(p.im);
        v.im_max = v.im_max.max(p.im);
    }
    if !v.re_min.is_finite() {
        (v.re_min, v.re_max, v.im_min, v.im_max) = (0.0, 0.0, 0.0, 0.0);
    }
    let size = (v.re_max - v.re_min)
        .max(v.im_max - v.im_min)
        .max(VIEW_FLOOR_FRACTION * max_modulus);
    v.size = if size > 0.0 { size } else { 1.0 };
    v
}

/// The view is at least this fraction of the largest modulus among its points, so that a
/// cluster (or the numerically split copies of a multiple pole, `eps^(1/m)` apart) cannot
/// shrink it to rounding size.
const VIEW_FLOOR_FRACTION: f64 = 0.25;

/// Where a branch ends as `|K| -> inf` for one gain sign.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchEnd {
    /// At this open-loop zero.
    Zero {
        /// The zero, `[re, im]`.
        #[serde(serialize_with = "crate::serde_complex::one")]
        at: Complex64,
    },
    /// Along the asymptote with this angle (degrees, from the centroid).
    Asymptote {
        /// The asymptote angle.
        angle_deg: f64,
    },
    /// Neither: the march stopped early (`max_points`).
    Open,
}

/// The two ends of one branch; `None` for a sign that was not swept.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BranchEnds {
    /// As `K -> -inf`.
    pub negative: Option<BranchEnd>,
    /// As `K -> +inf`.
    pub positive: Option<BranchEnd>,
}

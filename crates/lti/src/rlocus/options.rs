//! Options of the root-locus computation, with their defaults and validation.

use crate::{LtiError, Polynomial};
use serde::Serialize;

crate::choice! {
    /// Which signs of the gain: the halves of a root locus, or the gain signs a tuner searches.
    pub enum GainSign("gain sign") {
        /// `K >= 0` (also accepted: `pos`).
        Positive = "positive" | "pos",
        /// `K <= 0` (also accepted: `neg`).
        Negative = "negative" | "neg",
        /// Both halves, joined at the open-loop poles (also accepted: `either`).
        Both = "both" | "either",
    }
}

impl GainSign {
    /// Whether the gain `k` belongs to this half, the gain 0 to both (`K >= 0`, `K <= 0`).
    pub fn contains_gain(self, k: f64) -> bool {
        match self {
            GainSign::Positive => k >= 0.0,
            GainSign::Negative => k <= 0.0,
            GainSign::Both => true,
        }
    }

    pub(super) fn includes(self, sigma: f64) -> bool {
        match self {
            GainSign::Positive => sigma > 0.0,
            GainSign::Negative => sigma < 0.0,
            GainSign::Both => true,
        }
    }
}

/// Resolution and termination settings; every length is relative to the view size. When
/// deserialised, missing fields take their defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RootLocusOptions {
    /// Which gain sign(s) to sweep.
    pub sign: GainSign,
    /// Largest distance between consecutive points of a branch, as a fraction of the view size
    /// (beyond the view, of the distance to its centre). Default `0.01`: 100 steps across the
    /// view, under 1 % of a figure's width per segment.
    pub step_fraction: f64,
    /// Largest turn between consecutive segments of a branch, degrees. Default `5`: visually
    /// smooth (a circle drawn with 5 degree turns deviates from the true arc by 0.1 % of its
    /// radius).
    pub max_turn_deg: f64,
    /// A branch has reached a zero when within this fraction of `min(view size, distance from
    /// the zero to its nearest other pole or zero)`. Default `1e-3`: invisible at that scale.
    pub zero_fraction: f64,
    /// A branch follows its asymptote when its angle seen from the centroid is within this many
    /// degrees of an asymptote angle. Default `1`.
    pub asymptote_tol_deg: f64,
    /// ... and it is at least this many view sizes from the centroid. Default `5`.
    pub far_factor: f64,
    /// Relative pole–zero distance (times the largest finite pole/zero modulus) below which a
    /// pair is a near cancellation. Default `1e-7`, see [`Cancellation`](super::Cancellation).
    pub cancellation_rel_tol: f64,
    /// Upper bound on the points per gain sign (a safety net; the paper's loops need a few
    /// hundred). Default `20000`.
    pub max_points: usize,
}

impl Default for RootLocusOptions {
    fn default() -> Self {
        Self {
            sign: GainSign::Both,
            step_fraction: 0.01,
            max_turn_deg: 5.0,
            zero_fraction: 1e-3,
            asymptote_tol_deg: 1.0,
            far_factor: 5.0,
            cancellation_rel_tol: 1e-7,
            max_points: 20_000,
        }
    }
}

pub(super) fn validate(
    num: &Polynomial,
    den: &Polynomial,
    o: &RootLocusOptions,
) -> Result<(), LtiError> {
    for (what, p) in [("numerator", num), ("denominator", den)] {
        if p.is_zero() {
            return Err(LtiError::ZeroPolynomial { what });
        }
        if let Some(v) = p.coeffs().iter().find(|v| !v.is_finite()) {
            return Err(LtiError::NotFinite { what, value: *v });
        }
    }
    if num.degree() > den.degree() {
        return Err(LtiError::NotProper {
            num_degree: num.degree(),
            den_degree: den.degree(),
        });
    }
    let positive = [
        ("step_fraction", o.step_fraction),
        ("max_turn_deg", o.max_turn_deg),
        ("zero_fraction", o.zero_fraction),
        ("asymptote_tol_deg", o.asymptote_tol_deg),
        ("far_factor", o.far_factor),
        ("cancellation_rel_tol", o.cancellation_rel_tol),
    ];
    for (what, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return Err(LtiError::InvalidArgument {
                what,
                expected: "a positive finite number",
                found: format!("{v}"),
            });
        }
    }
    if o.max_points < 2 {
        return Err(LtiError::InvalidArgument {
            what: "max_points",
            expected: "at least 2",
            found: format!("{}", o.max_points),
        });
    }
    Ok(())
}

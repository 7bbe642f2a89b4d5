//! Root loci of the scenario's loops as data: the locus, the closed-loop poles at every gain a
//! figure or claim needs, and the gain that maximises the smallest fast-mode damping ratio.
//!
//! # Convention (lti::rlocus, design)
//! The locus is that of `1 + k·C0(s)·G(s) = 0`, `C0` the compensator in unit-gain zero–pole
//! form and `G = y/δe`. A loop `δe = δe_ref ∓ K·C0·y` sits at `k = ±K` ([`design::Loop`]):
//! `k = K` for negative feedback, `k = −K` for positive feedback. The paper names its gain
//! signs (`K_θ < 0`, `K_p > 0`, `K_r > 0`) in the sign convention of the design it finally
//! prints, so a paper gain `K` of a loop with feedback sign σ maps to `k = −σ·K`
//! ([`paper_gain_to_k`]).
//!
//! The paper's figure set (Figs 5–12, 17–21, 24–26) is computed in [`paper`].

pub mod paper;

pub use paper::{DESIGN_ZERO_FIGURE, PaperLoci, SweepPoint, ZERO_SWEEP};

use crate::AuditError;
use design::Loop;
use lti::damp::smallest_damping_above;
use lti::rlocus::{GainSign, RootLocus, RootLocusOptions};
use lti::{Complex64, FeedbackSign};

/// Modes with `|s|` above this (rad/s) are the fast ones the paper tunes (nutation near
/// 3.87 rad/s, compensator poles 0.5–26 rad/s); the orbital and drift modes are below 0.01.
pub const FAST_WN_RAD_S: f64 = 0.05;

/// The root locus of a loop over `sign`, with the engine's default resolution.
pub fn locus_of(l: &Loop, sign: GainSign) -> Result<RootLocus, AuditError> {
    let (n, d) = l
        .root_locus_open_loop()
        .map_err(AuditError::design(format!("open loop of {}", l.name())))?;
    let options = RootLocusOptions {
        sign,
        ..RootLocusOptions::default()
    };
    RootLocus::compute(&n, &d, &options)
        .map_err(AuditError::lti(format!("root locus of {}", l.name())))
}

/// The root-locus gain `k` of a paper gain `paper_gain` for a loop with feedback `sign`
/// (module docs): `k = −σ·K`, σ = −1 for negative feedback.
pub fn paper_gain_to_k(paper_gain: f64, sign: FeedbackSign) -> f64 {
    -sign.factor() * paper_gain
}

/// The half of the locus that holds the gain `k` (`k = 0` counts as positive).
pub fn half_of(k: f64) -> GainSign {
    if k < 0.0 {
        GainSign::Negative
    } else {
        GainSign::Positive
    }
}

/// The closed-loop poles at one gain of a locus.
#[derive(Debug, Clone, PartialEq)]
pub struct GainPoint {
    /// The root-locus gain `k`.
    pub k: f64,
    /// Every closed-loop pole at `k` (`lti::rlocus` order).
    pub poles: Vec<Complex64>,
}

/// The fast closed-loop poles at a gain and their smallest damping ratio.
#[derive(Debug, Clone, PartialEq)]
pub struct FastModes {
    /// Poles with `|s| > FAST_WN_RAD_S` in the upper half-plane (a conjugate has the same ζ).
    pub poles: Vec<Complex64>,
    /// Their smallest damping ratio ([`smallest_damping_above`]).
    pub smallest_zeta: f64,
}

impl GainPoint {
    /// The closed-loop poles of `locus` at `k`.
    pub fn at(locus: &RootLocus, k: f64) -> Result<Self, AuditError> {
        let poles = locus
            .closed_loop_poles(k)
            .map_err(AuditError::lti(format!("closed-loop poles at k = {k}")))?;
        Ok(Self { k, poles })
    }

    /// The fast modes (`|s| > FAST_WN_RAD_S`, upper half-plane) and their smallest ζ.
    pub fn fast_modes(&self) -> FastModes {
        let poles: Vec<Complex64> = self
            .poles
            .iter()
            .copied()
            .filter(|p| p.norm() > FAST_WN_RAD_S && p.im >= 0.0)
            .collect();
        let smallest_zeta = smallest_damping_above(&poles, FAST_WN_RAD_S);
        FastModes {
            poles,
            smallest_zeta,
        }
    }

    /// The pole with the largest real part (`-inf` when there is none).
    pub fn rightmost(&self) -> Complex64 {
        self.poles
            .iter()
            .copied()
            .fold(Complex64::new(f64::NEG_INFINITY, 0.0), |a, b| {
                if b.re > a.re { b } else { a }
            })
    }

    /// The poles with `|s| < radius`.
    pub fn slower_than(&self, radius: f64) -> Vec<Complex64> {
        self.poles
            .iter()
            .copied()
            .filter(|p| p.norm() < radius)
            .collect()
    }
}

/// The gain of a half that maximises the smallest fast-mode damping ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BestGain {
    /// The gain `k`.
    pub k: f64,
    /// That damping ratio.
    pub zeta: f64,
}

/// The best gain of `half` ([`RootLocus::best_damping_gain`] above [`FAST_WN_RAD_S`]).
pub fn best_gain(locus: &RootLocus, half: GainSign) -> Result<Option<BestGain>, AuditError> {
    Ok(locus
        .best_damping_gain(half, FAST_WN_RAD_S)
        .map_err(AuditError::lti("best-damping gain"))?
        .map(|(k, zeta)| BestGain { k, zeta }))
}

/// A computed locus with the closed-loop poles at every gain its figures and claims use: the
/// design gain, the best gain, every breakaway and jω-crossing gain, and twice each real
/// (ω = 0) crossing gain.
#[derive(Debug, Clone)]
pub struct StudiedLocus {
    /// The locus, both gain signs.
    pub locus: RootLocus,
    /// The design gain, if this locus carries the design.
    pub design_k: Option<f64>,
    /// The best gain of the half it was sought in, if any.
    pub best: Option<BestGain>,
    /// Closed-loop poles at the gains listed above.
    pub points: Vec<GainPoint>,
}

impl StudiedLocus {
    /// The locus of `l` (both signs), its best gain in `best_half` (if given) and its points.
    pub fn of(
        l: &Loop,
        design_k: Option<f64>,
        best_half: Option<GainSign>,
    ) -> Result<Self, AuditError> {
        let locus = locus_of(l, GainSign::Both)?;
        let best = match best_half {
            Some(h) => best_gain(&locus, h)?,
            None => None,
        };
        let mut gains: Vec<f64> = design_k.into_iter().chain(best.map(|b| b.k)).collect();
        gains.extend(locus.breakaway_points.iter().map(|b| b.gain));
        for c in &locus.imaginary_axis_crossings {
            gains.push(c.gain);
            if c.omega == 0.0 {
                gains.push(2.0 * c.gain);
            }
        }
        let mut points: Vec<GainPoint> = Vec::with_capacity(gains.len());
        for k in gains {
            if !points.iter().any(|p| p.k == k) {
                points.push(GainPoint::at(&locus, k)?);
            }
        }
        Ok(Self {
            locus,
            design_k,
            best,
            points,
        })
    }

    /// The closed-loop poles at `k`, one of the gains of [`StudiedLocus::points`].
    pub fn point(&self, k: f64) -> Result<&GainPoint, AuditError> {
        self.points
            .iter()
            .find(|p| p.k == k)
            .ok_or(AuditError::GainNotStudied { k })
    }
}

//! The paper's root-locus figure set (Figs 5–12, 17–21, 24–26) as data: the loci of the
//! scenario's loops, uncompensated and compensated, the longitudinal zero sweep of Figs 6–10,
//! and for each the closed-loop poles at the design gain, at the gain that maximises the
//! smallest fast-mode damping ratio (sought in the half of the locus where the paper's printed
//! design sits, [`super::paper_gain_to_k`]) and at every breakaway and crossing gain.

use super::{StudiedLocus, half_of, paper_gain_to_k};
use crate::AuditError;
use design::paper_designs::LONGITUDINAL_SWEEP_ZEROS;
use design::{Compensator, Loop};
use lti::rlocus::GainSign;
use scenario::Scenario;
use serde::Serialize;

/// The longitudinal zero sweep of Figs 6–10: figure number and compensator zero (the paper's
/// zeros, [`LONGITUDINAL_SWEEP_ZEROS`], in figure order), with the pole at −1.
pub const ZERO_SWEEP: [(u32, f64); 5] = {
    let z = LONGITUDINAL_SWEEP_ZEROS;
    [(6, z[0]), (7, z[1]), (8, z[2]), (9, z[3]), (10, z[4])]
};

/// The figure of the sweep whose zero is the design's (Eq. 4–5: s + 0.498), zoomed in
/// Figs 11–12.
pub const DESIGN_ZERO_FIGURE: u32 = 10;

/// The best gain and damping of one zero of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Figure number.
    pub figure: u32,
    /// Compensator zero, 1/s.
    pub zero: f64,
    /// The gain `k` maximising the smallest fast-mode damping ratio.
    pub best_k: f64,
    /// That damping ratio.
    pub best_zeta: f64,
}

/// One locus of the zero sweep.
#[derive(Debug, Clone)]
pub struct SweepLocus {
    /// Figure number (6–10).
    pub figure: u32,
    /// Compensator zero, 1/s (pole at −1).
    pub zero: f64,
    /// The loop with that compensator at the design gain.
    pub lp: Loop,
    /// Its locus, with the design gain.
    pub locus: StudiedLocus,
}

/// The longitudinal (θ-feedback) loci: Figs 5–12.
#[derive(Debug, Clone)]
pub struct LongitudinalLoci {
    /// The scenario's loop.
    pub lp: Loop,
    /// The half of the paper's `K_θ < 0`.
    pub half: GainSign,
    /// `C0 = 1` (Fig. 5).
    pub uncompensated: StudiedLocus,
    /// The zero sweep (Figs 6–10; Fig. 10 is the design's zero, also zoomed in Figs 11–12).
    pub sweep: Vec<SweepLocus>,
}

/// The lateral (p-feedback) loci: Figs 17–21.
#[derive(Debug, Clone)]
pub struct LateralLoci {
    /// The scenario's loop.
    pub lp: Loop,
    /// The half of the paper's `K_p > 0`.
    pub positive_half: GainSign,
    /// The half of the paper's `K_p < 0`.
    pub negative_half: GainSign,
    /// `C0 = 1` (Figs 17–18).
    pub uncompensated: StudiedLocus,
    /// The design's compensator (Figs 19–21), with the design gain.
    pub compensated: StudiedLocus,
}

/// The directional (r-feedback) loci: Figs 24–26.
#[derive(Debug, Clone)]
pub struct DirectionalLoci {
    /// The scenario's loop.
    pub lp: Loop,
    /// The half of the paper's `K_r > 0`.
    pub half: GainSign,
    /// The design's compensator, with the design gain and the best gain of `half`.
    pub compensated: StudiedLocus,
}

/// The whole figure set's loci.
#[derive(Debug, Clone)]
pub struct PaperLoci {
    /// Figs 5–12.
    pub longitudinal: LongitudinalLoci,
    /// Figs 17–21.
    pub lateral: LateralLoci,
    /// Figs 24–26.
    pub directional: DirectionalLoci,
}

impl PaperLoci {
    /// The loci of the scenario's three loops.
    pub fn of(sc: &Scenario) -> Result<Self, AuditError> {
        Ok(Self {
            longitudinal: longitudinal(sc)?,
            lateral: lateral(sc)?,
            directional: directional(sc)?,
        })
    }

    /// The best gain and damping of each zero of the sweep that has one.
    pub fn sweep(&self) -> Vec<SweepPoint> {
        self.longitudinal
            .sweep
            .iter()
            .filter_map(|s| {
                s.locus.best.map(|b| SweepPoint {
                    figure: s.figure,
                    zero: s.zero,
                    best_k: b.k,
                    best_zeta: b.zeta,
                })
            })
            .collect()
    }
}

fn unit_gain(l: &Loop) -> Result<Loop, AuditError> {
    Ok(l.with_compensator(Compensator::gain_only(1.0).map_err(AuditError::design("unit gain"))?))
}

fn longitudinal(sc: &Scenario) -> Result<LongitudinalLoci, AuditError> {
    let lp = sc.loop_named("longitudinal")?;
    let kd = lp.root_locus_gain();
    let half = half_of(paper_gain_to_k(-1.0, lp.feedback()));
    let uncompensated = StudiedLocus::of(&unit_gain(&lp)?, None, Some(half))?;
    let sweep = ZERO_SWEEP
        .iter()
        .map(|&(figure, zero)| {
            let comp = Compensator::real(kd, &[zero], &[-1.0])
                .map_err(AuditError::design("zero sweep"))?;
            let l = lp.with_compensator(comp);
            let locus = StudiedLocus::of(&l, Some(kd), Some(half))?;
            Ok(SweepLocus {
                figure,
                zero,
                lp: l,
                locus,
            })
        })
        .collect::<Result<_, AuditError>>()?;
    Ok(LongitudinalLoci {
        lp,
        half,
        uncompensated,
        sweep,
    })
}

fn lateral(sc: &Scenario) -> Result<LateralLoci, AuditError> {
    let lp = sc.loop_named("lateral")?;
    let kd = lp.root_locus_gain();
    Ok(LateralLoci {
        positive_half: half_of(paper_gain_to_k(1.0, lp.feedback())),
        negative_half: half_of(paper_gain_to_k(-1.0, lp.feedback())),
        uncompensated: StudiedLocus::of(&unit_gain(&lp)?, None, None)?,
        compensated: StudiedLocus::of(&lp, Some(kd), None)?,
        lp,
    })
}

fn directional(sc: &Scenario) -> Result<DirectionalLoci, AuditError> {
    let lp = sc.loop_named("directional")?;
    let half = half_of(paper_gain_to_k(1.0, lp.feedback()));
    Ok(DirectionalLoci {
        compensated: StudiedLocus::of(&lp, Some(lp.root_locus_gain()), Some(half))?,
        half,
        lp,
    })
}

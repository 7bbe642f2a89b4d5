//! The paper's classical designs reproduced (Muliadi–Jenie–Budiyono, Section 5):
//! - longitudinal, θ-feedback on Eq. 2: the pole at −1 and the zero swept through −0.2, −0.46,
//!   −0.4819, −0.5210 (Figs 6–9) to the chosen −0.498 (Fig. 10, Eq. 4), gain −29800 (Eq. 5),
//!   negative feedback `δe = δe_ref − C(s) θ`;
//! - lateral, p-feedback on Eq. 6: `1.5e6 (s + 4.1)/((s + 25.9)(s + 2.63))` (Eq. 7–8), positive
//!   feedback `δe = δe_ref + C(s) p` (the sign under which it damps nutation,
//!   docs/physics.md §4.10);
//! - directional, r-feedback on Eq. 6: `3e5` (Eq. 9), negative feedback.
//!
//! For each loop: the printed design evaluated on its loop (every mode, the slow ones and the
//! structural integrators included, the three criteria, the verdict), the gain that maximises the
//! paper's criterion (smallest damping ratio of the nutation modes) for the printed zeros and
//! poles, and for the longitudinal loop the zero sweep. The loops come from the caller (the
//! scenario crate builds them), so any model can be analysed with the paper's compensators.

use crate::sweep::{GainOptimum, GainRange, SweepCandidate, best_gain, zero_sweep};
use crate::tune::evaluate::{self, Criterion, DesignEvaluation};
use crate::tune::structure;
use crate::{DesignError, Loop, SensedState};
use lti::{Complex64, FeedbackSign};
use serde::Serialize;

/// The zeros of the paper's longitudinal sweep (Figs 6–10), in the paper's order; the last is
/// the chosen one (Eq. 4).
pub const LONGITUDINAL_SWEEP_ZEROS: [f64; 5] = [-0.2, -0.46, -0.4819, -0.5210, -0.498];

/// A paper design reproduced on its loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperDesign {
    /// The loop's name.
    pub loop_name: String,
    /// The plant model's name.
    pub model: String,
    /// The sensed state.
    pub sensed: SensedState,
    /// The loop's feedback sign.
    pub feedback: FeedbackSign,
    /// The structural modes of the channel (no compensator moves them), `[re, im]`.
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub structural_modes: Vec<Complex64>,
    /// The printed design, evaluated.
    pub printed: DesignEvaluation,
    /// The gain maximising the paper's criterion with the printed zeros and poles.
    pub best_gain: GainOptimum,
    /// The design at that gain.
    pub at_best_gain: DesignEvaluation,
    /// The zero sweep (empty when none was asked for).
    pub zero_sweep: Vec<SweepCandidate>,
}

/// Reproduces the design of `lp` (its compensator is the printed one): the printed design, its
/// best gain for the paper's criterion and, for each of `sweep_zeros`, the swept candidate.
pub fn paper_design(lp: &Loop, sweep_zeros: &[f64]) -> Result<PaperDesign, DesignError> {
    let split = structure::split(lp)?;
    let printed = evaluate::evaluate(lp, lp.compensator(), &split)?;
    let range = GainRange::around(lp.compensator().gain());
    let criterion = Criterion::NutationDamping;
    let best = best_gain(lp, &range, criterion)?;
    let at_best_gain = evaluate::evaluate(lp, &lp.compensator().with_gain(best.gain)?, &split)?;
    let sweep = if sweep_zeros.is_empty() {
        Vec::new()
    } else {
        zero_sweep(lp, sweep_zeros, &range, criterion)?
    };
    Ok(PaperDesign {
        loop_name: lp.name().to_string(),
        model: lp.model().to_string(),
        sensed: lp.sensed(),
        feedback: lp.feedback(),
        structural_modes: split.structural,
        printed,
        best_gain: best,
        at_best_gain,
        zero_sweep: sweep,
    })
}

/// The sweep zeros the paper used for a loop: the longitudinal loop's five, none otherwise.
pub fn sweep_zeros_for(loop_name: &str) -> &'static [f64] {
    if loop_name == "longitudinal" {
        &LONGITUDINAL_SWEEP_ZEROS
    } else {
        &[]
    }
}

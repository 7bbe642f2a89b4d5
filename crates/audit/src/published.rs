//! Part 2 of the audit, the published model and designs: the findings on the printed model
//! (each computed by `model::findings`), the loops' sign conventions, every unstable or
//! marginal closed-loop mode of each published design, and the three loops closed together on
//! the single actuator δe.
//!
//! Conventions: a loop `δe = δe_ref ∓ C(s)·y` (negative/positive feedback) sits at the
//! root-locus gain `k = ±K`; a closed-loop pole is unstable when `Re λ > tol` and marginal
//! when `|Re λ| ≤ tol`, `tol` the closed loop's band ([`design::analysis::marginal_tol`]:
//! 1e-12 1/s unless the matrix's rounding floor is larger).

use crate::AuditError;
use design::SensedState;
use design::analysis::{ClosedLoop, FlaggedPole};
use lti::{Complex64, FeedbackSign};
use model::Finding;
use scenario::analysis::ScenarioAnalysis;
use scenario::{ModelId, Scenario};
use serde::Serialize;

/// What one feedback sign does to a loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SignOutcome {
    /// The smallest damping ratio of the oscillatory closed-loop poles.
    pub min_oscillatory_damping: Option<f64>,
    /// Whether every closed-loop pole is strictly stable.
    pub stable: bool,
}

impl From<&ClosedLoop> for SignOutcome {
    fn from(c: &ClosedLoop) -> Self {
        Self {
            min_oscillatory_damping: c.min_oscillatory_damping,
            stable: c.stable,
        }
    }
}

/// The feedback sign of one printed design, and what each sign does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopSign {
    /// The scenario's loop name.
    pub loop_name: String,
    /// The sensed state.
    pub sensed: SensedState,
    /// The plant model's name.
    pub model: String,
    /// The printed gain `K`.
    pub printed_gain: f64,
    /// The sign the scenario uses.
    pub used: FeedbackSign,
    /// The root-locus gain `k` of the design.
    pub root_locus_gain: f64,
    /// With the sign used.
    pub with_sign_used: SignOutcome,
    /// With the other sign.
    pub with_other_sign: SignOutcome,
    /// The sign under which nutation is damped.
    pub damps_nutation: FeedbackSign,
}

/// An unstable or marginal closed-loop mode of a published design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlaggedMode {
    /// The loop's name.
    pub loop_name: String,
    /// The pole and why it is flagged.
    pub flagged: FlaggedPole,
}

/// The closed-loop poles with all three loops on δe of one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SharedActuator {
    /// The plant model.
    pub model: ModelId,
    /// The closed-loop poles, rightmost first.
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub poles: Vec<Complex64>,
}

impl SharedActuator {
    /// The rightmost pole (0 when there is none).
    pub fn rightmost(&self) -> Complex64 {
        self.poles.first().copied().unwrap_or_default()
    }
}

/// Part 2: findings, signs, flagged modes and the shared actuator.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PublishedAudit {
    /// Where the printed numbers contradict the printed formulas or the physics.
    pub findings: Vec<Finding>,
    /// The sign of each printed design.
    pub loop_signs: Vec<LoopSign>,
    /// Every unstable or marginal mode of each design, with the loop's own sign.
    pub flagged: Vec<FlaggedMode>,
    /// The three loops on δe: Eq. 6, Eq. 2, the consistent model, in that order.
    pub shared_actuator: Vec<SharedActuator>,
}

/// The closed-loop poles with all three loops of the scenario on the single actuator δe of
/// `model` ([`Scenario::shared_actuator_poles`]), rightmost first.
pub fn shared_actuator_poles(sc: &Scenario, model: ModelId) -> Result<Vec<Complex64>, AuditError> {
    let mut p = sc.shared_actuator_poles(model)?;
    p.sort_by(|a, b| b.re.total_cmp(&a.re).then(a.im.total_cmp(&b.im)));
    Ok(p)
}

impl PublishedAudit {
    /// The audit of the scenario's published model and loops from its analysis `a`.
    pub fn of(sc: &Scenario, a: &ScenarioAnalysis) -> Result<Self, AuditError> {
        let loop_signs = a
            .loops
            .iter()
            .map(|(name, l)| LoopSign {
                loop_name: name.to_string(),
                sensed: l.sensed,
                model: l.model.clone(),
                printed_gain: l.compensator.gain(),
                used: l.closed.feedback,
                root_locus_gain: l.root_locus_gain,
                with_sign_used: (&l.closed).into(),
                with_other_sign: (&l.other_sign).into(),
                damps_nutation: l.nutation_damping_sign,
            })
            .collect();
        let flagged = a
            .loops
            .iter()
            .flat_map(|(name, l)| {
                l.closed.flagged.iter().map(|f| FlaggedMode {
                    loop_name: name.to_string(),
                    flagged: f.clone(),
                })
            })
            .collect();
        let shared_actuator = [ModelId::PaperEq6, ModelId::PaperEq2, ModelId::Physical]
            .into_iter()
            .map(|model| {
                Ok(SharedActuator {
                    model,
                    poles: shared_actuator_poles(sc, model)?,
                })
            })
            .collect::<Result<_, AuditError>>()?;
        Ok(Self {
            findings: a.findings.clone(),
            loop_signs,
            flagged,
            shared_actuator,
        })
    }
}

//! The findings first: what the report's executive summary states, computed from the audit's
//! data (never typed in). One summary per part, each a function of that part's data, so a new
//! part adds its own summary beside these:
//! * [`ClaimsSummary`] (Part 1): how many of the paper's claims hold, differ, are contradicted
//!   or are not measured, with the contradicted ones and their reasons;
//! * [`PublishedSummary`] (Part 2): the findings on the printed model, every unstable mode the
//!   published designs leave, and the three loops sharing δe;
//! * [`CorrectedSummary`] (Part 3): what the re-tuned loops on the consistent model achieve, and
//!   their pointing in the paper's orbit against the budget, with the trend of each angle;
//! * [`SystemSummary`] (Part 4): whether the attitude stability system's despin design meets
//!   its requirements, and its fault-free pointing in each orbit against the budget.

use crate::corrected::CorrectedDesign;
use crate::published::PublishedAudit;
use crate::verdict::Verdict;
use crate::{AuditError, Claim};
use design::analysis::PoleIssue;
use lti::Complex64;
use model::ModelId;
use serde::Serialize;
use sim::metrics::{POINTING_BUDGET_DEG, Pointing};
use sim::trend::BudgetTrend;

/// One claim in brief: id, where it is made, the claim and the verdict's reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimBrief {
    /// `C1`…
    pub id: &'static str,
    /// Section or equation.
    pub section: String,
    /// The claim.
    pub claim: String,
    /// Why (none for a reproduced claim).
    pub reason: Option<String>,
}

impl From<&Claim> for ClaimBrief {
    fn from(c: &Claim) -> Self {
        Self {
            id: c.id,
            section: c.section.clone(),
            claim: c.claim.clone(),
            reason: c.assessment.reason.clone(),
        }
    }
}

/// Part 1 in brief: the claims by verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimsSummary {
    /// Number of claims.
    pub total: usize,
    /// How many of each verdict, in the order of [`Verdict::ALL`].
    pub counts: Vec<(Verdict, usize)>,
    /// The claims of each verdict, in the same order.
    pub by_verdict: Vec<(Verdict, Vec<ClaimBrief>)>,
}

impl ClaimsSummary {
    /// The summary of `claims`.
    pub fn of(claims: &[Claim]) -> Self {
        let by_verdict: Vec<(Verdict, Vec<ClaimBrief>)> = Verdict::ALL
            .iter()
            .map(|v| {
                (
                    *v,
                    claims
                        .iter()
                        .filter(|c| c.assessment.verdict == *v)
                        .map(ClaimBrief::from)
                        .collect(),
                )
            })
            .collect();
        Self {
            total: claims.len(),
            counts: by_verdict.iter().map(|(v, c)| (*v, c.len())).collect(),
            by_verdict,
        }
    }

    /// The claims with verdict `v`.
    pub fn with(&self, v: Verdict) -> &[ClaimBrief] {
        self.by_verdict
            .iter()
            .find(|(w, _)| *w == v)
            .map_or(&[], |(_, c)| c.as_slice())
    }
}

/// An unstable closed-loop mode a published design leaves.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnstableMode {
    /// The loop (`lateral`, …).
    pub loop_name: String,
    /// The pole, 1/s.
    #[serde(serialize_with = "lti::serde_complex::one")]
    pub pole: Complex64,
    /// Its time to double, s.
    pub time_to_double_s: f64,
}

/// Part 2 in brief.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PublishedSummary {
    /// Number of findings (F1…) on the printed model.
    pub findings: usize,
    /// Every unstable mode of the published designs, each with its own loop's sign.
    pub unstable_modes: Vec<UnstableMode>,
    /// The rightmost pole with the three loops on the single actuator δe of the printed Eq. 6
    /// model, if that case was computed.
    #[serde(serialize_with = "option_complex")]
    pub shared_actuator_rightmost: Option<Complex64>,
}

fn option_complex<S: serde::Serializer>(z: &Option<Complex64>, s: S) -> Result<S::Ok, S::Error> {
    match z {
        Some(z) => lti::serde_complex::one(z, s),
        None => s.serialize_none(),
    }
}

impl PublishedSummary {
    /// The summary of Part 2.
    pub fn of(p: &PublishedAudit) -> Self {
        let unstable_modes = p
            .flagged
            .iter()
            .filter_map(|f| match f.flagged.issue {
                PoleIssue::Unstable { time_to_double_s } => Some(UnstableMode {
                    loop_name: f.loop_name.clone(),
                    pole: f.flagged.pole,
                    time_to_double_s,
                }),
                PoleIssue::Marginal => None,
            })
            .collect();
        Self {
            findings: p.findings.len(),
            unstable_modes,
            shared_actuator_rightmost: p
                .shared_actuator
                .iter()
                .find(|s| s.model == ModelId::PaperEq6)
                .map(|s| s.rightmost()),
        }
    }
}

/// One re-tuned loop in brief.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorrectedLoop {
    /// The loop's name.
    pub name: String,
    /// The paper's compensator on the consistent model: the verdict over all poles.
    pub paper_verdict: design::tune::Verdict,
    /// The re-tuned compensator: the verdict over all poles.
    pub tuned_verdict: design::tune::Verdict,
    /// The tuned loop's smallest fast-mode damping ratio with no movable slow mode diverging
    /// (the tuner's criterion).
    pub tuned_damping: Option<f64>,
    /// The nonlinear flight's pointing (roll N–S, pitch E–W).
    pub pointing: Pointing,
    /// Whether a nonlinear flight angle diverged.
    pub diverged: bool,
    /// The trend of the roll (N–S) and pitch (E–W) envelopes of the nonlinear flight after the
    /// transient, against the budget.
    pub trends: [BudgetTrend; 2],
}

/// Part 3 in brief.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorrectedSummary {
    /// The pointing budget, deg.
    pub budget_deg: f64,
    /// The flight's duration, s.
    pub flight_s: f64,
    /// One per loop.
    pub loops: Vec<CorrectedLoop>,
}

impl CorrectedSummary {
    /// The summary of Part 3. The paper's compensator is evaluated as the tuner evaluates its
    /// designs, so both verdicts count structural poles the same way.
    pub fn of(c: &CorrectedDesign) -> Result<Self, AuditError> {
        let mut loops = Vec::new();
        for t in &c.tuned {
            let Some(f) = c.flights.flights.iter().find(|f| f.name == t.paper.name()) else {
                continue;
            };
            let what = || format!("evaluating the paper's {} loop", t.paper.name());
            let split =
                design::tune::structure::split(&t.paper).map_err(AuditError::design(what()))?;
            let paper = design::tune::evaluate::evaluate(&t.paper, t.paper.compensator(), &split)
                .map_err(AuditError::design(what()))?;
            loops.push(CorrectedLoop {
                name: t.paper.name().to_string(),
                paper_verdict: paper.verdict,
                tuned_verdict: t.tuned.evaluation.verdict,
                tuned_damping: t.tuned.evaluation.stable_nutation_damping,
                pointing: Pointing::from_metrics(&f.nonlinear[0], &f.nonlinear[1]),
                diverged: f.nonlinear.iter().any(|m| m.diverged),
                trends: f.trends(),
            });
        }
        Ok(Self {
            budget_deg: POINTING_BUDGET_DEG,
            flight_s: c.flights.duration_s,
            loops,
        })
    }
}

/// One orbit's fault-free flight of the attitude stability system in brief.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SystemOrbit {
    /// The orbit.
    pub orbit: scenario::OrbitPreset,
    /// Max |roll| (N–S) after the transient, deg.
    pub ns_deg: f64,
    /// Max |pitch| (E–W) after the transient, deg.
    pub ew_deg: f64,
    /// Both within the budget and no divergence.
    pub within_budget: bool,
}

/// Part 4 in brief.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SystemSummary {
    /// Whether the despin design meets every requirement.
    pub meets_requirements: bool,
    /// Nutation 2 % time of the linear design, s.
    pub nutation_settling_2pct_s: f64,
    /// The slowest motor-reachable decay rate, 1/s.
    pub slowest_reachable_decay_per_s: f64,
    /// The span of each flight.
    pub span_s: Option<f64>,
    /// One per orbit, fault-free.
    pub orbits: Vec<SystemOrbit>,
}

impl SystemSummary {
    /// The summary of Part 4.
    pub fn of(a: &crate::system::SystemAudit) -> Self {
        let d = &a.design;
        Self {
            meets_requirements: d.meets_requirements(),
            nutation_settling_2pct_s: d.nutation_settling_2pct_s,
            slowest_reachable_decay_per_s: d.slowest_reachable_decay_per_s,
            span_s: a.flights.first().map(|f| f.result.duration_s),
            orbits: a
                .flights
                .iter()
                .filter(|f| f.fault == scenario::Fault::None)
                .map(|f| SystemOrbit {
                    orbit: f.orbit,
                    ns_deg: f.result.pointing.ns_after_transient_max_abs_deg,
                    ew_deg: f.result.pointing.ew_after_transient_max_abs_deg,
                    within_budget: f.result.pointing.within_budget_after_transient,
                })
                .collect(),
        }
    }
}

/// The executive summary: one summary per part.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Part 1.
    pub claims: ClaimsSummary,
    /// Part 2.
    pub published: PublishedSummary,
    /// Part 3.
    pub corrected: CorrectedSummary,
}

impl Summary {
    /// The summary of the three parts.
    pub fn of(
        claims: &[Claim],
        published: &PublishedAudit,
        corrected: &CorrectedDesign,
    ) -> Result<Self, AuditError> {
        Ok(Self {
            claims: ClaimsSummary::of(claims),
            published: PublishedSummary::of(published),
            corrected: CorrectedSummary::of(corrected)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verdict::Assessment;

    fn claim(id: &'static str, a: Assessment) -> Claim {
        Claim {
            id,
            section: "5.1".into(),
            claim: format!("claim {id}"),
            paper: "1".into(),
            measured: "2".into(),
            method: "m".into(),
            assessment: a,
        }
    }

    #[test]
    fn claims_are_counted_by_verdict() {
        let claims = [
            claim("C1", Assessment::reproduced()),
            claim("C2", Assessment::contradicted("the pole is at +1e-3")),
            claim("C3", Assessment::differs("by 40 %")),
            claim("C4", Assessment::contradicted("unstable")),
        ];
        let s = ClaimsSummary::of(&claims);
        assert_eq!(s.total, 4);
        assert_eq!(
            s.counts,
            [
                (Verdict::Reproduced, 1),
                (Verdict::Differs, 1),
                (Verdict::Contradicted, 2),
                (Verdict::NotMeasured, 0)
            ]
        );
        let c: Vec<&str> = s.with(Verdict::Contradicted).iter().map(|b| b.id).collect();
        assert_eq!(c, ["C2", "C4"]);
        assert_eq!(
            s.with(Verdict::Contradicted)[0].reason.as_deref(),
            Some("the pole is at +1e-3")
        );
        assert!(s.with(Verdict::NotMeasured).is_empty());
    }
}

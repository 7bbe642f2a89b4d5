//! One claim of the paper, measured.

use crate::verdict::Assessment;
use serde::Serialize;

/// One claim of the paper with what we measure, how, and the verdict. Serialised flat:
/// `{"id", "section", "claim", "paper", "measured", "method", "verdict", "reason"}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// Stable identifier (`C1`, `C2`, …): the same claim keeps its id across scenarios.
    pub id: &'static str,
    /// Where it is made (section or equation).
    pub section: String,
    /// The claim, quoted or paraphrased closely.
    pub claim: String,
    /// The paper's number, or `qualitative`.
    pub paper: String,
    /// What we measure.
    pub measured: String,
    /// How it was measured.
    pub method: String,
    /// The verdict and its reason.
    #[serde(flatten)]
    pub assessment: Assessment,
}

impl Claim {
    /// The verdict's stable name.
    pub fn verdict_name(&self) -> &'static str {
        self.assessment.verdict.name()
    }
}

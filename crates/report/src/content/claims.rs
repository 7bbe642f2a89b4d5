//! The claims table: every numeric or qualitative claim of Sections 5–7, with the value we
//! measure, how it was measured, and a verdict.
//!
//! # Verdict rules (stated thresholds)
//! * **reproduced**: a qualitative claim our computation confirms, or a bound it meets, or a
//!   number within 10 % (the paper reads its numbers off plots, two significant digits);
//! * **differs**: a number off by more than 10 %, or a claim true only with a caveat stated;
//! * **contradicted**: our computation shows the opposite, with the reason;
//! * **not measured**: needs a run not made in this report (named).
//!
//! This module holds the claim, the verdict and the table; the claims measured with the linear
//! models and root loci are in `linear` ([`linear_claims`]), those measured by the orbit
//! simulations in [`super::simulation`].

mod linear;

pub use linear::linear_claims;

use super::fmt::num;
use crate::document::Table;
use serde::Serialize;

/// Relative difference within which a number counts as reproduced (module docs).
pub const REPRODUCED_REL: f64 = 0.10;

/// A verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "verdict", content = "why")]
pub enum Verdict {
    /// Confirmed.
    Reproduced,
    /// Different, by how much.
    Differs(String),
    /// The opposite holds, and why.
    Contradicted(String),
    /// Not measured here, and what would measure it.
    NotMeasured(String),
}

impl Verdict {
    /// The verdict word and its reason.
    pub fn text(&self) -> String {
        match self {
            Verdict::Reproduced => "reproduced".into(),
            Verdict::Differs(w) => format!("differs: {w}"),
            Verdict::Contradicted(w) => format!("contradicted: {w}"),
            Verdict::NotMeasured(w) => format!("not-measured: {w}"),
        }
    }
}

/// One claim of the paper.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// Where it is made (section or equation).
    pub section: String,
    /// The claim, quoted or paraphrased closely.
    pub claim: String,
    /// The paper's number, if any.
    pub paper_value: String,
    /// What we measure.
    pub measured: String,
    /// How.
    pub how: String,
    /// The verdict.
    pub verdict: Verdict,
}

/// A numeric comparison: reproduced within [`REPRODUCED_REL`], else differs by the ratio.
pub fn compare(paper: f64, ours: f64, unit: &str) -> Verdict {
    let rel = (ours - paper).abs() / paper.abs().max(f64::MIN_POSITIVE);
    if rel <= REPRODUCED_REL {
        Verdict::Reproduced
    } else {
        Verdict::Differs(format!(
            "{} {unit} vs the paper's {} {unit} ({:+.0} %)",
            num(ours),
            num(paper),
            100.0 * (ours - paper) / paper.abs()
        ))
    }
}

/// The claims table.
pub fn claims_table(claims: &[Claim]) -> Table {
    Table {
        id: "claims".into(),
        caption: "Claims of Sections 5–7: measured value, method and verdict".into(),
        header: [
            "section",
            "claim",
            "paper",
            "measured",
            "how measured",
            "verdict",
        ]
        .map(String::from)
        .to_vec(),
        rows: claims
            .iter()
            .map(|c| {
                vec![
                    c.section.clone(),
                    c.claim.clone(),
                    c.paper_value.clone(),
                    c.measured.clone(),
                    c.how.clone(),
                    c.verdict.text(),
                ]
            })
            .collect(),
    }
}

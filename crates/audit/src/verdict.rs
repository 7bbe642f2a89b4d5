//! Verdicts on the paper's claims.
//!
//! # Rules (stated thresholds)
//! * **reproduced**: a qualitative claim our computation confirms, or a bound it meets, or a
//!   number within [`REPRODUCED_REL`] = 10 % (the paper reads its numbers off plots, two
//!   significant digits);
//! * **differs**: a number off by more than 10 %, or a claim true only with a caveat stated;
//! * **contradicted**: our computation shows the opposite, with the reason;
//! * **not measured**: needs a run not made here (named).
//!
//! Every verdict but `reproduced` carries its reason ([`Assessment::reason`]).

use crate::fmt::num;
use serde::{Deserialize, Serialize};

/// Relative difference within which a number counts as reproduced (module docs).
pub const REPRODUCED_REL: f64 = 0.10;

/// A verdict; its stable names (JSON, `dualspin claims`) are the snake_case variant names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Confirmed.
    Reproduced,
    /// Different, by how much.
    Differs,
    /// The opposite holds, and why.
    Contradicted,
    /// Not measured here, and what would measure it.
    NotMeasured,
}

impl Verdict {
    /// Every verdict, in order of the module docs.
    pub const ALL: [Verdict; 4] = [
        Verdict::Reproduced,
        Verdict::Differs,
        Verdict::Contradicted,
        Verdict::NotMeasured,
    ];

    /// The stable name: `reproduced`, `differs`, `contradicted` or `not_measured`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Differs => "differs",
            Verdict::Contradicted => "contradicted",
            Verdict::NotMeasured => "not_measured",
        }
    }
}

/// The words of the report and the CLI tables: `reproduced`, `differs`, `contradicted`,
/// `not measured` (the stable names of [`Verdict::name`] with the underscore read as a space).
impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Verdict::NotMeasured => write!(f, "not measured"),
            v => write!(f, "{}", v.name()),
        }
    }
}

/// A verdict with its reason (`None` only for [`Verdict::Reproduced`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Assessment {
    /// The verdict.
    pub verdict: Verdict,
    /// Why, by how much, or what would measure it.
    pub reason: Option<String>,
}

impl Assessment {
    /// Confirmed.
    pub fn reproduced() -> Self {
        Self {
            verdict: Verdict::Reproduced,
            reason: None,
        }
    }

    /// Different, by how much.
    pub fn differs(why: impl Into<String>) -> Self {
        Self::with(Verdict::Differs, why)
    }

    /// The opposite holds, and why.
    pub fn contradicted(why: impl Into<String>) -> Self {
        Self::with(Verdict::Contradicted, why)
    }

    /// Not measured, and what would measure it.
    pub fn not_measured(why: impl Into<String>) -> Self {
        Self::with(Verdict::NotMeasured, why)
    }

    fn with(verdict: Verdict, why: impl Into<String>) -> Self {
        Self {
            verdict,
            reason: Some(why.into()),
        }
    }

    /// The verdict word ([`Verdict`]'s `Display`) and its reason, as the report's claims table
    /// prints it (`reproduced`, `differs: …`, `contradicted: …`, `not measured: …`).
    pub fn text(&self) -> String {
        match &self.reason {
            Some(w) => format!("{}: {w}", self.verdict),
            None => self.verdict.to_string(),
        }
    }
}

/// A numeric comparison: reproduced within [`REPRODUCED_REL`], else differs by the ratio.
pub fn compare(paper: f64, ours: f64, unit: &str) -> Assessment {
    let rel = (ours - paper).abs() / paper.abs().max(f64::MIN_POSITIVE);
    if rel <= REPRODUCED_REL {
        Assessment::reproduced()
    } else {
        // A dimensionless number has no unit (and no space before it).
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        Assessment::differs(format!(
            "{}{unit} vs the paper's {}{unit} ({:+.0} %)",
            num(ours),
            num(paper),
            100.0 * (ours - paper) / paper.abs()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdict_words_and_a_dimensionless_difference_read_cleanly() {
        assert_eq!(Verdict::NotMeasured.to_string(), "not measured");
        assert_eq!(Verdict::Differs.name(), "differs");
        let a = compare(0.006667, 0.03435, "");
        assert_eq!(
            a.text(),
            "differs: 0.03435 vs the paper's 0.006667 (+415 %)"
        );
        let b = compare(2.0, 3.0, "s");
        assert_eq!(b.text(), "differs: 3.000 s vs the paper's 2.000 s (+50 %)");
        assert_eq!(compare(2.0, 2.1, "s").text(), "reproduced");
        assert_eq!(
            Assessment::not_measured("needs a 30-day run").text(),
            "not measured: needs a 30-day run"
        );
    }
}

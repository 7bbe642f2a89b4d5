//! The claims table: every claim of Sections 5–7 as the audit measured it
//! ([`audit::claims`], verdict rules in [`audit::verdict`]), one row each.

use crate::document::Table;
use audit::Claim;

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
                    c.paper.clone(),
                    c.measured.clone(),
                    c.method.clone(),
                    c.assessment.text(),
                ]
            })
            .collect(),
    }
}

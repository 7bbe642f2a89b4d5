//! `dualspin claims`: every claim of Sections 5–7 of the paper with the value we measure, how,
//! and the verdict (`reproduced`, `differs`, `contradicted`, `not_measured`), as a table or
//! as JSON `{"claims": [{"id", "section", "claim", "paper", "measured", "method", "verdict",
//! "reason"}]}`. The claims are the report's claims table, computed by `audit::claims`.

use anyhow::{Context, Result};
use audit::{AuditOptions, Claim, Verdict};
use std::path::PathBuf;

/// `dualspin claims`.
#[derive(Debug, Clone, clap::Args)]
pub struct ClaimsArgs {
    /// Scenario file (TOML); the embedded Palapa B2R scenario if absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Short simulation runs (the claims they measure may differ or be not measured).
    #[arg(long)]
    pub quick: bool,
}

/// The JSON document (fields in schema order).
#[derive(serde::Serialize)]
struct Document<'a> {
    claims: &'a [Claim],
}

/// Runs the command.
pub fn run(a: &ClaimsArgs) -> Result<()> {
    let sc = super::load(a.scenario.as_deref()).context("--scenario")?;
    let claims = audit::claims::all_claims(&sc, &AuditOptions { quick: a.quick })?;
    if a.json {
        crate::output::print_json(&Document { claims: &claims })?;
    } else {
        crate::output::write_out(format_args!("{}", table(&claims)))?;
    }
    Ok(())
}

/// One block per claim, then the count of each verdict.
fn table(claims: &[Claim]) -> String {
    let mut out = String::new();
    for c in claims {
        out += &format!(
            "{:<4} {:<13} [{}] {}\n",
            c.id,
            c.assessment.verdict.to_string(),
            c.section,
            c.claim
        );
        out += &format!("     paper:    {}\n", c.paper);
        out += &format!("     measured: {}\n", c.measured);
        out += &format!("     method:   {}\n", c.method);
        if let Some(r) = &c.assessment.reason {
            out += &format!("     reason:   {r}\n");
        }
    }
    let counts: Vec<String> = Verdict::ALL
        .iter()
        .map(|v| {
            let n = claims.iter().filter(|c| c.assessment.verdict == *v).count();
            format!("{n} {v}")
        })
        .collect();
    out += &format!("{} claims: {}\n", claims.len(), counts.join(", "));
    out
}

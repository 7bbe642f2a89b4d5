//! The executive summary at the top of the report: what the paper claims, what holds, what is
//! contradicted and why, what the corrected design achieves — laid out from the audit's
//! [`audit::summary`] (one summary per part; a new part adds its items here from its own
//! summary), each item linked to the section that shows it.

use super::fmt::{complex, duration, num, zeta};
use crate::document::{LinkedItem, Section};
use audit::Verdict;
use audit::summary::{ClaimsSummary, CorrectedSummary, PublishedSummary, Summary, SystemSummary};
use sim::trend::BudgetTrend;

/// The anchor of the claims table's section.
pub const CLAIMS_SECTION: &str = "part-1-claims";
/// The anchor of Part 2.
pub const AUDIT_SECTION: &str = "part-2";
/// The anchor of Part 3.
pub const CORRECTED_SECTION: &str = "part-3";
/// The anchor of Part 4.
pub const SYSTEM_SECTION: &str = "part-4";

fn item(lead: &str, text: String, target: &str, link_text: &str) -> LinkedItem {
    LinkedItem {
        lead: lead.into(),
        text,
        target: target.into(),
        link_text: link_text.into(),
    }
}

/// The summary section (anchor `summary`).
pub fn summary_section(s: &Summary) -> Section {
    let mut sec = Section::new(2, "summary", "Summary of findings");
    let mut items = claims_items(&s.claims);
    items.extend(published_items(&s.published));
    items.extend(corrected_items(&s.corrected));
    sec.blocks.push(crate::Block::Linked(items));
    sec
}

/// Part 1's items: the count by verdict, what holds, every contradicted claim and why.
pub fn claims_items(c: &ClaimsSummary) -> Vec<LinkedItem> {
    let counts: Vec<String> = c
        .counts
        .iter()
        .map(|(v, n)| format!("{n} {}", verdict_count_word(*v)))
        .collect();
    let mut out = vec![item(
        "The paper",
        format!(
            "designs three single-input loops (θ_S-, p- and r-feedback through the despin motor voltage δe) on the root locus and makes {} checkable claims in Sections 5–7. Each was measured: {}.",
            c.total,
            counts.join(", ")
        ),
        CLAIMS_SECTION,
        "claims table",
    )];
    let briefs = |v: Verdict| {
        c.with(v)
            .iter()
            .map(|b| format!("{} {}", b.id, b.claim))
            .collect::<Vec<_>>()
            .join("; ")
    };
    if !c.with(Verdict::Reproduced).is_empty() {
        out.push(item(
            "Holds:",
            format!("{}.", briefs(Verdict::Reproduced)),
            CLAIMS_SECTION,
            "claims table",
        ));
    }
    for b in c.with(Verdict::Contradicted) {
        out.push(item(
            &format!("Contradicted, {} ({}):", b.id, b.section),
            format!(
                "“{}” — {}.",
                b.claim,
                b.reason.as_deref().unwrap_or("see the claims table")
            ),
            CLAIMS_SECTION,
            "claims table",
        ));
    }
    let differs: Vec<&str> = c.with(Verdict::Differs).iter().map(|b| b.id).collect();
    if !differs.is_empty() {
        out.push(item(
            "Differs:",
            format!(
                "{} claims hold in kind but not in number or need a caveat ({}).",
                differs.len(),
                differs.join(", ")
            ),
            CLAIMS_SECTION,
            "claims table",
        ));
    }
    let unmeasured: Vec<&str> = c.with(Verdict::NotMeasured).iter().map(|b| b.id).collect();
    if !unmeasured.is_empty() {
        out.push(item(
            "Not measured:",
            format!("{}.", unmeasured.join(", ")),
            CLAIMS_SECTION,
            "claims table",
        ));
    }
    out
}

/// "reproduced", "differ", "contradicted", "not measured": the verdict words as counts read.
fn verdict_count_word(v: Verdict) -> String {
    match v {
        Verdict::Differs => "differ".into(),
        v => v.to_string(),
    }
}

/// Part 2's items: the unstable modes the designs leave, the findings, the shared actuator.
pub fn published_items(p: &PublishedSummary) -> Vec<LinkedItem> {
    let mut out = Vec::new();
    if !p.unstable_modes.is_empty() {
        let modes: Vec<String> = p
            .unstable_modes
            .iter()
            .map(|m| {
                format!(
                    "{} loop {} 1/s (doubling every {})",
                    m.loop_name,
                    complex(m.pole),
                    duration(m.time_to_double_s)
                )
            })
            .collect();
        out.push(item(
            "Why:",
            format!(
                "the published designs damp nutation but leave unstable modes their single sensor cannot see: {}.",
                modes.join("; ")
            ),
            AUDIT_SECTION,
            "Part 2",
        ));
    }
    let mut model = format!(
        "{} findings where the printed model contradicts its own formulas or the physics",
        p.findings
    );
    if let Some(z) = p.shared_actuator_rightmost {
        model += &format!(
            "; the three loops closed together on the single actuator δe (Eq. 6) are {}: rightmost pole {} 1/s",
            if z.re > 0.0 { "unstable" } else { "stable" },
            complex(z)
        );
    }
    out.push(item(
        "The model:",
        format!("{model}."),
        AUDIT_SECTION,
        "Part 2",
    ));
    out
}

/// Part 4's item: the attitude stability system's requirements and pointing in each orbit.
pub fn system_item(s: &SystemSummary) -> LinkedItem {
    let orbits: Vec<String> = s
        .orbits
        .iter()
        .map(|o| {
            format!(
                "{}: N–S {}°, E–W {}° ({})",
                o.orbit,
                num(o.ns_deg),
                num(o.ew_deg),
                if o.within_budget { "within" } else { "outside" }
            )
        })
        .collect();
    item(
        "The attitude stability system:",
        format!(
            "one despin-motor controller (pitch lead and DANDE, designed jointly on root loci) {} (nutation 2 % time {}, slowest motor-reachable decay {} 1/s), thrusters hold the spin axis and take over nutation when DANDE fails; on the nonlinear model over {} of each orbit, after the transient: {}.",
            if s.meets_requirements {
                "meets every requirement"
            } else {
                "misses a requirement"
            },
            duration(s.nutation_settling_2pct_s),
            num(s.slowest_reachable_decay_per_s),
            s.span_s.map_or("-".into(), duration),
            orbits.join("; ")
        ),
        SYSTEM_SECTION,
        "Part 4",
    )
}

/// Part 3's items: one per re-tuned loop, with its pointing against the budget.
pub fn corrected_items(c: &CorrectedSummary) -> Vec<LinkedItem> {
    c.loops
        .iter()
        .map(|l| {
            let budget = if l.diverged {
                "the nonlinear flight diverges".to_string()
            } else {
                format!(
                    "over {} on the nonlinear model roll (N–S) {}; pitch (E–W) {}",
                    duration(c.flight_s),
                    budget_text(
                        l.pointing.ns_after_transient_max_abs_deg,
                        &l.trends[0],
                        c.budget_deg
                    ),
                    budget_text(
                        l.pointing.ew_after_transient_max_abs_deg,
                        &l.trends[1],
                        c.budget_deg
                    )
                )
            };
            item(
                &format!("Corrected, {} loop:", l.name),
                format!(
                    "the paper's compensator on the consistent model is {}; re-tuned (ζ = {}) it is {}; {}.",
                    l.paper_verdict,
                    zeta(l.tuned_damping),
                    l.tuned_verdict,
                    budget
                ),
                &format!("corrected-orbit-{}", l.name),
                "Part 3",
            )
        })
        .collect()
}

/// An angle's budget verdict after the transient, reading its trend: `max 2.2e-3° within the
/// 0.047° budget`, `… but growing steadily (…): reaches the budget after about 3.1 days`, or
/// `max 0.05°: exceeds the 0.047° budget`.
pub fn budget_text(max_after_deg: f64, trend: &BudgetTrend, budget_deg: f64) -> String {
    let max = format!("max {}°", num(max_after_deg));
    if !trend.within_budget || max_after_deg > budget_deg {
        return format!("{max}: exceeds the {budget_deg}° budget");
    }
    match (
        trend.growing,
        trend.leaves_budget_at_s,
        trend.slope_deg_per_s,
    ) {
        (true, Some(t), Some(b)) => format!(
            "{max}, within the {budget_deg}° budget for now but growing steadily ({}°/day, fitted to the envelope): it reaches the budget after about {} if the trend holds",
            num(b * 86_400.0),
            duration(t)
        ),
        _ => format!("{max}, within the {budget_deg}° budget with no growing trend"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_growing_angle_is_not_called_within() {
        let growing = BudgetTrend {
            slope_deg_per_s: Some(1e-8),
            r2: Some(0.99),
            growing: true,
            end_envelope_deg: Some(0.002),
            within_budget: true,
            leaves_budget_at_s: Some(4.5e6),
        };
        let t = budget_text(0.002, &growing, 0.047);
        assert!(
            t.contains("growing steadily") && t.contains("52.1 days"),
            "{t}"
        );
        let steady = BudgetTrend {
            growing: false,
            within_budget: true,
            ..growing
        };
        assert!(budget_text(0.002, &steady, 0.047).contains("no growing trend"));
        let over = BudgetTrend {
            within_budget: false,
            ..growing
        };
        assert!(budget_text(0.05, &over, 0.047).contains("exceeds"));
    }
}

//! Part 3's re-tuned loops laid out ([`audit::corrected`]: the automatic tuner applied to each
//! loop on the physically consistent model, seeded with the paper's compensator, for the
//! smallest damping ratio of the fast modes with no movable slow mode diverging).
//!
//! Every closed-loop mode is reported, the structural ones (integrators no compensator on the
//! channel can move) included, and the verdict covers all poles.

use super::diagrams::compensator_text;
use super::fmt::{complex, num, poles, zeta};
use crate::ReportError;
use crate::document::{Section, Table};
use audit::corrected::CorrectedDesign;

/// Appends the tuned designs to the corrected-design section.
pub fn tuned_blocks(s: &mut Section, corrected: &CorrectedDesign) -> Result<(), ReportError> {
    s.paragraph(format!("Re-tuned on the consistent model by the automatic tuner (design::tune: Halton global search, then Nelder–Mead from the best points and from the paper's design as a seed), same structure and feedback sign as the paper's compensator, maximising the smallest damping ratio of the fast modes subject to no movable slow mode diverging, and with every measured pole and every slow pole the loop placed kept at least {:e} 1/s left of the imaginary axis (design::tune::evaluate::DESIGN_MARGIN_PER_S), so that no design sits on a stability boundary where its printed, rounded gain would be unstable. A seeded search never ends below its seed on this criterion.", design::tune::evaluate::DESIGN_MARGIN_PER_S));
    let mut rows = Vec::new();
    for (t, paper) in corrected.tuned.iter().zip(&corrected.consistent) {
        let e = &t.tuned.evaluation;
        let paper_eval = &paper.closed;
        rows.push(vec![
            t.paper.name().to_string(),
            compensator_text(&t.paper),
            zeta(paper_eval.min_oscillatory_damping),
            compensator_text(&t.paper.with_compensator(e.compensator.clone())),
            t.tuned.value.map_or("-".into(), |v| format!("{v:.4}")),
            e.decay_rate_per_s.map_or("-".into(), num),
            poles(&e.closed_loop_poles),
            if t.tuned.structural_modes.is_empty() {
                "none".into()
            } else {
                t.tuned
                    .structural_modes
                    .iter()
                    .map(|z| complex(*z))
                    .collect::<Vec<_>>()
                    .join(", ")
            },
            e.verdict.to_string(),
            if t.tuned.at_bounds.is_empty() {
                "-".into()
            } else {
                t.tuned.at_bounds.join(", ")
            },
        ]);
    }
    s.table(Table {
        id: "tuned-designs".into(),
        caption: "Re-tuned loops on the consistent model (every closed-loop mode listed)".into(),
        header: [
            "loop",
            "paper C(s)",
            "paper: min oscillatory ζ",
            "tuned C(s)",
            "tuned: criterion",
            "tuned: slowest decay rate of movable modes (1/s)",
            "tuned: closed-loop poles (1/s)",
            "structural modes",
            "verdict (all poles)",
            "parameters on a bound",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    Ok(())
}

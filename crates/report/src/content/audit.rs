//! Part 2, the audit laid out: the model's internal consistency (the findings, each computed by
//! `model::findings`), the loops' sign conventions, every unstable or marginal mode of each
//! published design, and the three loops closed together on the single actuator δe, all
//! computed by [`audit::published`].

use super::fmt::{complex, duration, num, poles, zeta};
use super::locus_view::DAMPING_RAYS;
use crate::ReportError;
use crate::document::{DataFile, Figure, Section, Table};
use crate::figures::{GainMarker, PoleMapFigure, Window};
use audit::published::{PublishedAudit, SharedActuator};
use design::analysis::PoleIssue;
use lti::Complex64;
use scenario::ModelId;
use scenario::analysis::ScenarioAnalysis;

/// The table label of a model of the shared-actuator table.
fn model_label(m: ModelId) -> &'static str {
    match m {
        ModelId::PaperEq6 => "paper Eq. 6",
        ModelId::PaperEq2 => "paper Eq. 2",
        ModelId::Physical => "consistent 7-state model",
        ModelId::Nonlinear => "nonlinear model",
    }
}

/// The audit section: `p` laid out, with the loops alone from `a` in the pole map.
pub fn audit_section(a: &ScenarioAnalysis, p: &PublishedAudit) -> Result<Section, ReportError> {
    let mut s = Section::new(2, "part-2", "Part 2 — Audit");
    s.paragraph(
        "Conventions (dualspin everywhere): stability axes Z_S to nadir, Y_S the orbit normal and spin axis, X_S = Y_S × Z_S; states x = [p q r φ θ ψ] (rad/s, rad), inputs [δe (V), δn (rad/s)]. A loop feeds one sensed state y back into the armature voltage: negative feedback δe = δe_ref − C(s)·y, positive δe = δe_ref + C(s)·y; its root locus 1 + k·C0(s)·G(s) = 0 sits at k = K (negative) or k = −K (positive). A closed-loop pole is unstable when Re λ > tol and marginal when |Re λ| ≤ tol, with tol = max(1e-12 1/s, n²·ε·‖A‖_F) the rounding floor of the balanced closed-loop matrix (design::analysis::marginal_tol; 1e-12 1/s for every loop of the paper).",
    );
    let mut rows = Vec::new();
    for f in &p.findings {
        rows.push(vec![
            f.id.to_string(),
            f.title.to_string(),
            f.quantity.to_string(),
            num(f.paper_value),
            num(f.our_value),
            format!("{:.3}", f.relative_difference),
            f.explanation.to_string(),
        ]);
    }
    s.paragraph("Internal consistency of the printed model: every value below is computed from the printed matrices, the parameters identified from them and our derivations (model::findings); none is typed in.");
    s.table(Table {
        id: "findings".into(),
        caption:
            "Findings: where the printed numbers contradict the printed formulas or the physics"
                .into(),
        header: [
            "id",
            "finding",
            "quantity",
            "paper",
            "ours",
            "relative difference",
            "why",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });

    let mut rows = Vec::new();
    let stable = |s: bool| if s { "stable" } else { "NOT stable" }.to_string();
    for l in &p.loop_signs {
        rows.push(vec![
            l.loop_name.clone(),
            format!("{}-feedback on {}", l.sensed.name(), l.model),
            num(l.printed_gain),
            l.used.name().into(),
            num(l.root_locus_gain),
            zeta(l.with_sign_used.min_oscillatory_damping),
            stable(l.with_sign_used.stable),
            zeta(l.with_other_sign.min_oscillatory_damping),
            stable(l.with_other_sign.stable),
            l.damps_nutation.name().into(),
        ]);
    }
    s.paragraph("Sign conventions: the paper prints its gains without one consistent feedback convention. For each loop the sign that damps nutation (the larger smallest oscillatory damping ratio of the two signs) is the one the scenario uses; the other sign is shown for comparison.");
    s.table(Table {
        id: "loop-signs".into(),
        caption: "Feedback sign of each printed design".into(),
        header: [
            "loop",
            "sensor and model",
            "printed gain K",
            "sign used",
            "root-locus k",
            "min ζ (sign used)",
            "verdict (sign used)",
            "min ζ (other sign)",
            "verdict (other sign)",
            "sign that damps nutation",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });

    let mut rows = Vec::new();
    for m in &p.flagged {
        let f = &m.flagged;
        let (kind, t2) = match f.issue {
            PoleIssue::Unstable { time_to_double_s } => ("unstable", duration(time_to_double_s)),
            PoleIssue::Marginal => ("marginal", "-".into()),
        };
        rows.push(vec![
            m.loop_name.clone(),
            complex(f.pole),
            kind.into(),
            t2,
            if f.reachable_from_input { "yes" } else { "no" }.into(),
            if f.visible_to_sensor { "yes" } else { "no" }.into(),
            f.cause.clone(),
        ]);
    }
    s.paragraph("Every unstable or marginal closed-loop mode of each published design, with the loop's own sign. Reachability and visibility are PBH tests of the closed loop against δe_ref and the sensed state (tolerance 1e-10).");
    s.table(Table {
        id: "flagged-modes".into(),
        caption: "Unstable and marginal modes of the published designs".into(),
        header: [
            "loop",
            "pole (1/s)",
            "kind",
            "time to double",
            "reachable from δe_ref",
            "visible to the sensor",
            "cause",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });

    // The three loops on one actuator.
    let of = |m: ModelId| -> Result<&SharedActuator, ReportError> {
        p.shared_actuator
            .iter()
            .find(|s| s.model == m)
            .ok_or_else(|| ReportError::BadFigureData {
                figure: "shared-actuator".into(),
                problem: format!("no poles of {}", m.name()),
            })
    };
    let (eq6, eq2, phys) = (
        &of(ModelId::PaperEq6)?.poles,
        &of(ModelId::PaperEq2)?.poles,
        &of(ModelId::Physical)?.poles,
    );
    let worst = |p: &[Complex64]| p.first().copied().unwrap_or_default();
    s.paragraph(format!(
        "The paper designs and simulates each loop alone, but the three controllers drive the same armature voltage δe. Closing all three at once (θ-, p- and r-feedback with the scenario's compensators and signs, each added with StateSpace::feedback_channel_tf) gives, on Eq. 6, the rightmost pole {} ({}); on Eq. 2 {}; on the consistent model {}. The combined loop is {} on the paper's own model.",
        complex(worst(eq6)),
        if worst(eq6).re > 0.0 {
            format!("doubling every {}", duration(std::f64::consts::LN_2 / worst(eq6).re))
        } else {
            "stable".into()
        },
        complex(worst(eq2)),
        complex(worst(phys)),
        if worst(eq6).re > design::analysis::MARGINAL_TOL { "unstable" } else { "not unstable" }
    ));
    s.table(Table {
        id: "shared-actuator".into(),
        caption: "Poles of the three loops closed together on δe".into(),
        header: ["model", "closed-loop poles (1/s), rightmost first"]
            .map(String::from)
            .to_vec(),
        rows: p
            .shared_actuator
            .iter()
            .map(|s| vec![model_label(s.model).into(), poles(&s.poles)])
            .collect(),
    });
    let xy = |v: &[Complex64]| v.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>();
    let mut sets = vec![GainMarker {
        label: "all three loops on δe (Eq. 6)".into(),
        poles: xy(eq6),
    }];
    for (name, l) in &a.loops {
        sets.push(GainMarker {
            label: format!("{name} loop alone"),
            poles: xy(&l.closed.closed_loop_poles),
        });
    }
    let window = Window::new(-3.5, 1.5, -5.0, 5.0).expect("finite, ordered bounds");
    let map = PoleMapFigure {
        title: "Closed-loop poles: each loop alone and all three on δe".into(),
        sets,
        open_loop_poles: Vec::new(),
        damping_rays: DAMPING_RAYS.to_vec(),
        wn_circles_rad_s: vec![1.0, 2.0, 4.0],
        window,
    };
    let data =
        serde_json::to_string(&map).map_err(ReportError::serialize("shared-actuator pole map"))?;
    s.figure(Figure {
        id: "audit-shared-actuator".into(),
        label: "Figure A1".into(),
        caption: "Closed-loop poles of each published loop alone and of the three loops sharing δe (window −3.5…1.5 1/s, ±5 rad/s; the compensator pole at −25.8 and the slow modes are in the table).".into(),
        note: "Computed with the scenario's compensators and signs on the paper's Eq. 6 (the lateral and directional loops' own model; the longitudinal loop was designed on Eq. 2).".into(),
        svg: map.to_svg()?,
        data: vec![DataFile {
            name: "audit-shared-actuator.json".into(),
            contents: data,
        }],
    });
    Ok(s)
}

//! Part 3, the corrected design: the physically consistent 7-state model (textbook gravity
//! gradient, orbit-rate coupling, rotor rate kept as a state) and the loops closed around it.
//!
//! The scenario's compensators (the paper's designs, with the signs that damp nutation)
//! evaluated on the consistent model as they are, then re-tuned and flown: all computed by
//! [`audit::corrected`]; this module lays them out.

use super::fmt::{complex, duration, num, poles, zeta};
use super::locus_view::DAMPING_RAYS;
use crate::ReportError;
use crate::document::{DataFile, Figure, Section, Table};
use crate::figures::{GainMarker, PoleMapFigure, Window};
use audit::corrected::CorrectedDesign;
use design::analysis::{ClosedLoop, PoleIssue};
use scenario::analysis::ScenarioAnalysis;
use scenario::{ModelId, Scenario};

/// A row per flagged pole of a closed loop.
pub fn flagged_rows(name: &str, c: &ClosedLoop) -> Vec<Vec<String>> {
    c.flagged
        .iter()
        .map(|f| {
            let (kind, t2) = match f.issue {
                PoleIssue::Unstable { time_to_double_s } => {
                    ("unstable", duration(time_to_double_s))
                }
                PoleIssue::Marginal => ("marginal", "-".into()),
            };
            vec![
                name.to_string(),
                complex(f.pole),
                kind.into(),
                t2,
                f.cause.clone(),
            ]
        })
        .collect()
}

/// The corrected-design section: the paper's compensators on the consistent model, the
/// re-tuned loops and their flight in the paper's orbit; also the integrators used.
pub fn corrected_section(
    sc: &Scenario,
    a: &ScenarioAnalysis,
    corrected: &CorrectedDesign,
) -> Result<(Section, Vec<String>), ReportError> {
    let mut s = Section::new(2, "part-3", "Part 3 — Corrected design");
    s.paragraph(format!(
        "The physically consistent model: 7 states [p q r φ θ ψ δΩ], textbook gravity gradient with the total spin-axis inertia, the orbit-rate coupling φ̇ = p − ν̇ψ, ψ̇ = r + ν̇φ, and the rotor rate kept as a state (physics.md §5), in the scenario's circular orbit (period {} s). Parameters identified from the printed numbers and scaled to h = I_S·Ω_R0 = {} N·m·s.",
        num(sc.orbit.period_s),
        num(sc.spacecraft.physical.rotor_momentum_rel_nms())
    ));
    if let Some(m) = a.models.get(ModelId::Physical.name()) {
        s.table(Table {
            id: "consistent-open-loop".into(),
            caption: "Open-loop modes of the consistent model".into(),
            header: [
                "pole (1/s)",
                "ωn (rad/s)",
                "ζ",
                "time constant or doubling time",
                "controllable from δe",
            ]
            .map(String::from)
            .to_vec(),
            rows: m
                .modes
                .iter()
                .filter(|md| md.info.pole_im >= 0.0)
                .map(|md| {
                    let i = &md.info;
                    vec![
                        complex(lti::Complex64::new(i.pole_re, i.pole_im)),
                        num(i.wn_rad_s),
                        zeta(i.zeta),
                        i.time_constant_s
                            .map(|t| format!("τ = {}", duration(t)))
                            .or(i
                                .time_to_double_s
                                .map(|t| format!("doubles in {}", duration(t))))
                            .unwrap_or_else(|| "-".into()),
                        if md.controllable_from_delta_e {
                            "yes"
                        } else {
                            "no"
                        }
                        .into(),
                    ]
                })
                .collect(),
        });
    }
    let mut rows = Vec::new();
    let mut flagged = Vec::new();
    let mut sets = Vec::new();
    for cl in &corrected.consistent {
        let (l, c) = (&cl.lp, &cl.closed);
        rows.push(vec![
            l.name().to_string(),
            super::diagrams::compensator_text(l),
            l.feedback().name().into(),
            poles(&c.closed_loop_poles),
            zeta(c.min_oscillatory_damping),
            if c.stable { "stable" } else { "NOT stable" }.into(),
        ]);
        flagged.extend(flagged_rows(l.name(), c));
        sets.push(GainMarker {
            label: format!("{} (paper compensator)", l.name()),
            poles: c.closed_loop_poles.iter().map(|z| [z.re, z.im]).collect(),
        });
    }
    s.paragraph("The paper's compensators, unchanged, closed around the consistent model:");
    s.table(Table {
        id: "consistent-closed-loop".into(),
        caption: "Closed loops of the paper's compensators on the consistent model".into(),
        header: [
            "loop",
            "C(s)",
            "feedback",
            "closed-loop poles (1/s)",
            "min oscillatory ζ",
            "verdict",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    s.table(Table {
        id: "consistent-flagged".into(),
        caption: "Unstable and marginal modes of the paper's compensators on the consistent model"
            .into(),
        header: ["loop", "pole (1/s)", "kind", "time to double", "cause"]
            .map(String::from)
            .to_vec(),
        rows: flagged,
    });
    let map = PoleMapFigure {
        title: "Consistent model: closed-loop poles, paper and tuned compensators".into(),
        sets: Vec::new(),
        open_loop_poles: a
            .models
            .get(ModelId::Physical.name())
            .map(|m| m.eigenvalues.iter().map(|z| [z.re, z.im]).collect())
            .unwrap_or_default(),
        damping_rays: DAMPING_RAYS.to_vec(),
        wn_circles_rad_s: vec![1.0, 2.0, 4.0],
        window: Window::new(-3.5, 1.0, -5.0, 5.0).expect("finite, ordered bounds"),
    };
    super::tuned::tuned_blocks(&mut s, corrected)?;
    for t in &corrected.tuned {
        sets.push(GainMarker {
            label: format!("{} (tuned)", t.paper.name()),
            poles: t
                .tuned
                .evaluation
                .closed_loop_poles
                .iter()
                .map(|z| [z.re, z.im])
                .collect(),
        });
    }
    let map = PoleMapFigure { sets, ..map };
    let data =
        serde_json::to_string(&map).map_err(ReportError::serialize("consistent pole map"))?;
    s.figure(Figure {
        id: "corrected-poles".into(),
        label: "Figure C1".into(),
        caption: "Closed-loop poles of the paper's three compensators and of the re-tuned ones on the physically consistent model (× open-loop poles).".into(),
        note: "Window −3.5…1 1/s, ±5 rad/s; the slow modes and the −25.8 compensator pole are listed in the tables.".into(),
        svg: map.to_svg()?,
        data: vec![DataFile {
            name: "corrected-poles.json".into(),
            contents: data,
        }],
    });
    let integrators = super::corrected_orbits::orbit_blocks(&corrected.flights, &mut s)?;
    Ok((s, integrators))
}

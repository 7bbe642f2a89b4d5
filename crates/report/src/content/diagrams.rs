//! The paper's control and simulation diagrams (Figs 4, 13, 16, 22, 23, 27, 28, 33, 38) as
//! block diagrams of the scenario's loops: the same structure the paper draws, with the
//! feedback sign under which each design is evaluated written at the summing junction.

use super::catalog::{figure_id, require_paper_figure};
use crate::ReportError;
use crate::document::Figure;
use crate::figures::{BlockDiagram, Edge, Node, NodeKind};
use design::Loop;
use lti::FeedbackSign;

fn node(id: &str, kind: NodeKind, lines: &[&str], centre: [f64; 2], size: [f64; 2]) -> Node {
    Node {
        id: id.into(),
        kind,
        lines: lines.iter().map(|s| s.to_string()).collect(),
        centre,
        size,
    }
}

fn edge(from: &str, to: &str, via: &[[f64; 2]], label: &str, sign: &str) -> Edge {
    Edge {
        from: from.into(),
        to: to.into(),
        via: via.to_vec(),
        label: label.into(),
        sign: sign.into(),
    }
}

fn sign_text(s: FeedbackSign) -> &'static str {
    match s {
        FeedbackSign::Negative => "−",
        FeedbackSign::Positive => "+",
    }
}

/// The sensed state's symbol as the paper writes it.
fn sensed_symbol(l: &Loop) -> &'static str {
    match l.sensed().name() {
        "theta" => "θ_S",
        "phi" => "φ_S",
        "psi" => "ψ_S",
        "p" => "p",
        "q" => "q",
        _ => "r",
    }
}

/// The compensator as printed, `K (s+a)/((s+b)(s+c))`, numbers to 4 significant digits.
pub fn compensator_text(l: &Loop) -> String {
    use crate::figures::ticks::tick_label;
    let c = l.compensator();
    let factor = |v: &lti::Complex64| {
        if v.im == 0.0 {
            if v.re == 0.0 {
                "s".to_string()
            } else if v.re < 0.0 {
                format!("(s+{})", tick_label(-v.re))
            } else {
                format!("(s−{})", tick_label(v.re))
            }
        } else {
            format!("(s−({}{:+}j))", tick_label(v.re), tick_label(v.im))
        }
    };
    let group = |v: &[lti::Complex64]| {
        let f: String = v.iter().map(factor).collect();
        if v.len() > 1 { format!("({f})") } else { f }
    };
    let gain = tick_label(c.gain());
    match (c.zeros().is_empty(), c.poles().is_empty()) {
        (true, true) => gain,
        (false, true) => format!("{gain} {}", group(c.zeros())),
        (true, false) => format!("{gain} / {}", group(c.poles())),
        (false, false) => format!(
            "{gain} {}/{}",
            c.zeros().iter().map(factor).collect::<String>(),
            group(c.poles())
        ),
    }
}

/// The single-loop diagram: `δe_ref → Σ → plant → y`, `y → controller → Σ`.
fn loop_diagram(title: &str, l: &Loop, controller: &[&str]) -> BlockDiagram {
    let y = sensed_symbol(l);
    let model = format!("model {}", l.model());
    BlockDiagram {
        title: title.into(),
        size: [17.0, 6.0],
        nodes: vec![
            node(
                "ref",
                NodeKind::Terminal,
                &["δe_ref"],
                [1.0, 2.0],
                [0.0, 0.0],
            ),
            node("sum", NodeKind::Sum, &[], [3.2, 2.0], [0.0, 0.0]),
            node(
                "plant",
                NodeKind::Block,
                &[
                    "Satellite (despin motor + platform)",
                    &model,
                    "ẋ = A x + B [δe, δn]ᵀ",
                ],
                [8.0, 2.0],
                [6.4, 1.6],
            ),
            node("branch", NodeKind::Branch, &[], [12.8, 2.0], [0.0, 0.0]),
            node("out", NodeKind::Terminal, &[y], [15.5, 2.0], [0.0, 0.0]),
            node("ctrl", NodeKind::Block, controller, [8.0, 4.6], [6.4, 1.2]),
        ],
        edges: vec![
            edge("ref", "sum", &[], "", "+"),
            edge("sum", "plant", &[], "δe", ""),
            edge("plant", "branch", &[], y, ""),
            edge("branch", "out", &[], "", ""),
            edge("branch", "ctrl", &[[12.8, 4.6]], "", ""),
            edge("ctrl", "sum", &[[3.2, 4.6]], "", sign_text(l.feedback())),
        ],
    }
}

/// The simulation diagram: orbit → time-varying terms → plant, with the loop closed.
fn simulation_diagram(title: &str, l: &Loop) -> BlockDiagram {
    let y = sensed_symbol(l);
    let ctrl = compensator_text(l);
    BlockDiagram {
        title: title.into(),
        size: [19.0, 7.5],
        nodes: vec![
            node(
                "orbit",
                NodeKind::Block,
                &["Orbit (Kepler)", "a, e, i, ω, M0"],
                [3.2, 1.0],
                [4.2, 1.3],
            ),
            node(
                "tv",
                NodeKind::Block,
                &["Time-varying terms", "δn(t), μ/R³(t), R_ZI(t)"],
                [9.0, 1.0],
                [5.0, 1.3],
            ),
            node(
                "ref",
                NodeKind::Terminal,
                &["δe_ref (doublet)"],
                [1.8, 4.0],
                [0.0, 0.0],
            ),
            node("sum", NodeKind::Sum, &[], [4.3, 4.0], [0.0, 0.0]),
            node(
                "plant",
                NodeKind::Block,
                &["Satellite attitude dynamics", "ẋ = A(t) x + B [δe, δn(t)]ᵀ"],
                [9.0, 4.0],
                [5.6, 1.4],
            ),
            node("branch", NodeKind::Branch, &[], [13.3, 4.0], [0.0, 0.0]),
            node(
                "euler",
                NodeKind::Block,
                &["Euler angles", "φ_S, θ_S, ψ_S"],
                [16.5, 4.0],
                [3.6, 1.3],
            ),
            node("ctrl", NodeKind::Block, &[&ctrl], [9.0, 6.4], [5.6, 1.0]),
        ],
        edges: vec![
            edge("orbit", "tv", &[], "R, ν̇", ""),
            edge("tv", "plant", &[], "δn, G terms", ""),
            edge("ref", "sum", &[], "", "+"),
            edge("sum", "plant", &[], "δe", ""),
            edge("plant", "branch", &[], "x", ""),
            edge("branch", "euler", &[], "", ""),
            edge("branch", "ctrl", &[[13.3, 6.4]], y, ""),
            edge("ctrl", "sum", &[[4.3, 6.4]], "", sign_text(l.feedback())),
        ],
    }
}

fn figure(number: u32, d: &BlockDiagram, note: String) -> Result<Figure, ReportError> {
    let paper = require_paper_figure(number)?;
    let contents = serde_json::to_string(d).map_err(ReportError::serialize(figure_id(number)))?;
    Ok(paper.drawn(note, d.to_svg()?, "json", contents))
}

/// The loop diagrams of one loop: the bare feedback diagram (Figs 4, 16, 23), the design
/// diagram (Figs 13, 22, 27) and the simulation diagram (Figs 28, 33, 38).
pub fn diagrams_of(l: &Loop, numbers: [u32; 3]) -> Result<Vec<Figure>, ReportError> {
    let y = sensed_symbol(l);
    let gain_symbol = match l.sensed().name() {
        "theta" => "K_θ · C0(s)",
        "p" => "K_p · C0(s)",
        _ => "K_r",
    };
    let sign = match l.feedback() {
        FeedbackSign::Negative => "negative",
        FeedbackSign::Positive => "positive",
    };
    let bare = loop_diagram(&format!("{y}-feedback"), l, &["Controller", gain_symbol]);
    let ctrl = compensator_text(l);
    let design = loop_diagram(
        &format!("{} control by {y}-feedback", l.name()),
        l,
        &["DANDE controller", &ctrl],
    );
    let sim = simulation_diagram(&format!("Attitude simulation, {} mode", l.name()), l);
    let common = format!(
        "Drawn from the scenario's {} loop: {y} of model {} fed back into the armature voltage δe with {sign} feedback (δe = δe_ref {} C(s)·{y}), the sign under which the printed design damps nutation.",
        l.name(),
        l.model(),
        sign_text(l.feedback())
    );
    Ok(vec![
        figure(numbers[0], &bare, common.clone())?,
        figure(numbers[1], &design, format!("{common} C(s) = {ctrl}."))?,
        figure(
            numbers[2],
            &sim,
            "The paper's Simulink structure: Kepler orbit → time-varying δn(t) and gravity-gradient terms → attitude model, closed by the same controller; the reference δe_ref is a doublet.".into(),
        )?,
    ])
}

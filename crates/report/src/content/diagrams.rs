//! The paper's control and simulation diagrams (Figs 4, 13, 16, 22, 23, 27, 28, 33, 38) as
//! block diagrams of the scenario's loops: the same structure the paper draws, with the
//! feedback sign under which each design is evaluated written at the summing junction.

use super::catalog::{figure_id, require_paper_figure};
use crate::ReportError;
use crate::document::Figure;
use crate::figures::diagram::{CHAR_EM, LINE_EM, PAD_EM, TEXT_PT};
use crate::figures::style::COLUMN_WIDTH_IN;
use crate::figures::{BlockDiagram, Edge, Node, NodeKind};
use design::Loop;
use lti::FeedbackSign;

pub(crate) fn node(
    id: &str,
    kind: NodeKind,
    lines: &[&str],
    centre: [f64; 2],
    size: [f64; 2],
) -> Node {
    Node {
        id: id.into(),
        kind,
        lines: lines.iter().map(|s| s.to_string()).collect(),
        centre,
        size,
    }
}

pub(crate) fn edge(from: &str, to: &str, via: &[[f64; 2]], label: &str, sign: &str) -> Edge {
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

/// Width of both diagrams, diagram units: one em of [`TEXT_PT`] text is then 0.5 units
/// (`TEXT_PT·W/(72·COLUMN_WIDTH_IN)`, [`BlockDiagram::font_px`]), and the layouts below are
/// written in those half units.
pub(crate) const WIDTH: f64 = 0.5 * 72.0 * COLUMN_WIDTH_IN / TEXT_PT;
/// One em of block text, diagram units.
const EM: f64 = 0.5;

/// Height of a block holding `lines` text lines ([`LINE_EM`] per line, [`PAD_EM`] above and
/// below, 0.1 units to spare).
fn block_height(lines: usize) -> f64 {
    (LINE_EM * lines as f64 + 2.0 * PAD_EM) * EM + 0.1
}

/// Width of a block holding `lines` ([`CHAR_EM`] per character, [`PAD_EM`] each side, 0.1
/// units to spare).
fn block_width(lines: &[String]) -> f64 {
    let chars = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    (CHAR_EM * chars as f64 + 2.0 * PAD_EM) * EM + 0.1
}

/// A block holding `lines`, just large enough for them.
pub(crate) fn block(id: &str, lines: Vec<String>, centre: [f64; 2]) -> Node {
    Node {
        id: id.into(),
        kind: NodeKind::Block,
        size: [block_width(&lines), block_height(lines.len())],
        lines,
        centre,
    }
}

/// The most characters of a line in a block `width` units wide.
fn chars_in(width: f64) -> usize {
    ((width - 0.1) / EM - 2.0 * PAD_EM).div_euclid(CHAR_EM) as usize
}

/// `label` followed by `items` separated by ", ", wrapped into lines of at most `max_chars`
/// characters between items, the comma after an item kept on its line (an item longer than a
/// line gets a line of its own).
fn wrapped(label: &str, items: &[String], max_chars: usize) -> Vec<String> {
    let mut lines = vec![label.to_string()];
    for (k, item) in items.iter().enumerate() {
        let last = lines.last_mut().expect("one line at least");
        let sep = if k == 0 { " " } else { ", " };
        // Room for the comma that follows every item but the last.
        let comma = usize::from(k + 1 < items.len());
        if last.chars().count() + sep.len() + item.chars().count() + comma <= max_chars {
            last.push_str(sep);
            last.push_str(item);
        } else {
            if k > 0 {
                last.push(',');
            }
            lines.push(item.clone());
        }
    }
    lines
}

/// The compensator as block text: its gain, zeros and poles (4 significant digits, a complex
/// pair as `a±bj`), wrapped to `max_chars` per line.
fn compensator_lines(l: &Loop, max_chars: usize) -> Vec<String> {
    use crate::figures::ticks::tick_label;
    let c = l.compensator();
    let roots = |v: &[lti::Complex64]| -> Vec<String> {
        v.iter()
            .filter(|z| z.im >= 0.0)
            .map(|z| {
                if z.im == 0.0 {
                    tick_label(z.re)
                } else {
                    format!("{}±{}j", tick_label(z.re), tick_label(z.im))
                }
            })
            .collect()
    };
    let mut lines = vec![format!("K = {}", tick_label(c.gain()))];
    for (label, v) in [("zeros", c.zeros()), ("poles", c.poles())] {
        if !v.is_empty() {
            lines.extend(wrapped(label, &roots(v), max_chars));
        }
    }
    lines
}

/// The single-loop diagram: `δe_ref → Σ → plant → y`, `y → controller → Σ`, the controller
/// block below the plant, as tall as its text.
fn loop_diagram(title: &str, l: &Loop, controller: &[String]) -> BlockDiagram {
    let y = sensed_symbol(l);
    let model = format!("model {}", l.model());
    let plant: Vec<String> = [
        "Satellite",
        "despin motor + platform",
        &model,
        "ẋ = A x + B [δe, δn]ᵀ",
    ]
    .map(String::from)
    .to_vec();
    let (row, sum_x, branch_x) = (2.3, 3.4, 13.3);
    let plant_h = block_height(plant.len());
    let ctrl_h = block_height(controller.len());
    let ctrl_y = row + 0.5 * plant_h + 0.7 + 0.5 * ctrl_h;
    let mid = 0.5 * (sum_x + branch_x);
    BlockDiagram {
        title: title.into(),
        size: [WIDTH, ctrl_y + 0.5 * ctrl_h + 0.5],
        nodes: vec![
            node(
                "ref",
                NodeKind::Terminal,
                &["δe_ref"],
                [1.3, row],
                [0.0, 0.0],
            ),
            node("sum", NodeKind::Sum, &[], [sum_x, row], [0.0, 0.0]),
            block("plant", plant, [8.5, row]),
            node("branch", NodeKind::Branch, &[], [branch_x, row], [0.0, 0.0]),
            node("out", NodeKind::Terminal, &[y], [15.6, row], [0.0, 0.0]),
            block("ctrl", controller.to_vec(), [mid, ctrl_y]),
        ],
        edges: vec![
            edge("ref", "sum", &[], "", "+"),
            edge("sum", "plant", &[], "δe", ""),
            edge("plant", "branch", &[], y, ""),
            edge("branch", "out", &[], "", ""),
            edge("branch", "ctrl", &[[branch_x, ctrl_y]], "", ""),
            edge(
                "ctrl",
                "sum",
                &[[sum_x, ctrl_y]],
                "",
                sign_text(l.feedback()),
            ),
        ],
    }
}

/// The most characters per line of the loop diagram's controller block (between the
/// feedback lines at x = 3.4 and 13.3, 0.35 units clear of each).
fn loop_controller_chars() -> usize {
    chars_in(13.3 - 3.4 - 0.7)
}

/// The simulation diagram: orbit → time-varying terms → plant, with the loop closed. The
/// orbit block sits right of the time-varying terms (the arrow runs right to left) so that
/// both rows fit a column at [`TEXT_PT`].
fn simulation_diagram(title: &str, l: &Loop) -> BlockDiagram {
    let y = sensed_symbol(l);
    let (top, row, sum_x, plant_x, branch_x) = (1.2, 4.6, 3.4, 7.6, 11.3);
    let ctrl = compensator_lines(l, chars_in(branch_x - sum_x - 0.7));
    let ctrl_h = block_height(ctrl.len());
    let ctrl_y = row + 1.3 + 0.7 + 0.5 * ctrl_h;
    let text = |lines: &[&str]| lines.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    BlockDiagram {
        title: title.into(),
        size: [WIDTH, ctrl_y + 0.5 * ctrl_h + 0.5],
        nodes: vec![
            block(
                "orbit",
                text(&["Orbit (Kepler)", "a, e, i, ω, M0"]),
                [14.2, top],
            ),
            block(
                "tv",
                text(&["Time-varying terms", "δn(t), μ/R³(t)", "R_ZI(t)"]),
                [plant_x, top],
            ),
            node(
                "ref",
                NodeKind::Terminal,
                &["δe_ref"],
                [1.3, row],
                [0.0, 0.0],
            ),
            node("sum", NodeKind::Sum, &[], [sum_x, row], [0.0, 0.0]),
            block(
                "plant",
                text(&["Attitude dynamics", "ẋ = A(t) x", "+ B [δe, δn(t)]ᵀ"]),
                [plant_x, row],
            ),
            node("branch", NodeKind::Branch, &[], [branch_x, row], [0.0, 0.0]),
            block(
                "euler",
                text(&["Euler angles", "φ_S, θ_S, ψ_S"]),
                [14.3, row],
            ),
            block("ctrl", ctrl, [0.5 * (sum_x + branch_x), ctrl_y]),
        ],
        edges: vec![
            edge("orbit", "tv", &[], "R, ν̇", ""),
            edge("tv", "plant", &[], "δn, G terms", ""),
            edge("ref", "sum", &[], "", "+"),
            edge("sum", "plant", &[], "δe", ""),
            edge("plant", "branch", &[], "x", ""),
            edge("branch", "euler", &[], "", ""),
            edge("branch", "ctrl", &[[branch_x, ctrl_y]], y, ""),
            edge(
                "ctrl",
                "sum",
                &[[sum_x, ctrl_y]],
                "",
                sign_text(l.feedback()),
            ),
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
    let bare = loop_diagram(
        &format!("{y}-feedback"),
        l,
        &["Controller".into(), gain_symbol.into()],
    );
    let ctrl = compensator_text(l);
    let mut design_lines = vec!["DANDE controller".to_string()];
    design_lines.extend(compensator_lines(l, loop_controller_chars()));
    let design = loop_diagram(
        &format!("{} control by {y}-feedback", l.name()),
        l,
        &design_lines,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::diagram::TITLE_PT;
    use crate::figures::style::COLUMN_WIDTH_IN;
    use design::Compensator;
    use lti::Complex64;
    use scenario::Scenario;

    /// The size in points at column width of an SVG `font-size` in a diagram `width_px` wide.
    fn printed_pt(font_px: f64, width_px: f64) -> f64 {
        font_px * 72.0 * COLUMN_WIDTH_IN / width_px
    }

    /// Every font size written in `svg`, with the SVG's width.
    fn font_sizes(svg: &str) -> (f64, Vec<f64>) {
        let attr = |s: &str, name: &str| -> f64 {
            let k = s.find(&format!("{name}=\"")).expect(name) + name.len() + 2;
            s[k..s[k..].find('"').unwrap() + k].parse().unwrap()
        };
        let width = attr(svg, "width");
        let sizes = svg
            .match_indices("font-size=\"")
            .map(|(k, _)| attr(&svg[k..], "font-size"))
            .collect();
        (width, sizes)
    }

    #[test]
    fn every_diagram_text_prints_at_seven_and_a_half_points_or_more_in_a_column() {
        let sc = Scenario::paper_default();
        for (name, numbers) in [
            ("longitudinal", [4, 13, 28]),
            ("lateral", [16, 22, 33]),
            ("directional", [23, 27, 38]),
        ] {
            let l = sc.loop_named(name).unwrap();
            for fig in diagrams_of(&l, numbers).unwrap() {
                let (w, sizes) = font_sizes(&fig.svg);
                assert!(sizes.len() >= 2, "{name}: {sizes:?}");
                for px in sizes {
                    let pt = printed_pt(px, w);
                    assert!(pt >= TEXT_PT - 0.05, "{name}: {px} px prints at {pt:.2} pt");
                    assert!(
                        pt <= TITLE_PT + 0.05,
                        "{name}: {px} px prints at {pt:.2} pt"
                    );
                }
            }
        }
    }

    /// A long compensator (20 complex poles, as many as a scenario may hold) wraps inside its
    /// block: the diagrams still render (their text fits, `BlockDiagram::check_fit`).
    #[test]
    fn a_long_compensator_wraps_inside_its_block() {
        let sc = Scenario::paper_default();
        let l = sc.loop_named("lateral").unwrap();
        let poles: Vec<Complex64> = (1..=10)
            .flat_map(|k| {
                let z = Complex64::new(-0.123_456 * k as f64, 1.234_567 * k as f64);
                [z, z.conj()]
            })
            .collect();
        let c = Compensator::new(-1.234_567e6, vec![Complex64::new(-4.1, 0.0)], poles).unwrap();
        let long = l.with_compensator(c);
        let figs = diagrams_of(&long, [16, 22, 33]).unwrap();
        assert_eq!(figs.len(), 3);
        let lines = compensator_lines(&long, loop_controller_chars());
        assert_eq!(lines[0], "K = -1.23e6");
        assert!(
            lines
                .iter()
                .all(|s| s.chars().count() <= loop_controller_chars())
        );
        // Ten pairs, each written once as a±bj.
        let pairs: usize = lines.iter().map(|s| s.matches('±').count()).sum();
        assert_eq!(pairs, 10, "{lines:?}");
    }

    #[test]
    fn wrapping_breaks_between_items() {
        let items: Vec<String> = ["-25.9", "-2.63", "-1", "-0.5"].map(String::from).to_vec();
        assert_eq!(
            wrapped("poles", &items, 14),
            vec!["poles -25.9,", "-2.63, -1,", "-0.5"]
        );
        assert_eq!(
            wrapped("poles", &items, 40),
            vec!["poles -25.9, -2.63, -1, -0.5"]
        );
    }
}

//! Block diagrams of the control and simulation loops: boxes, summing junctions and arrows,
//! drawn directly as SVG (no plotting backend: the layout is given in diagram units).
//!
//! Coordinates are in abstract units with x to the right and y down; the renderer scales one
//! unit to [`UNIT_PX`] pixels. An edge leaves its source's border towards its first waypoint
//! (or its target) and ends with an arrowhead on its target's border; a sign (`+`/`−`) is
//! written next to the arrowhead at a summing junction.
//!
//! Text is sized for print, as the plots are ([`super::style::print_px`]): a diagram of width
//! `W` user units scaled to a journal column of [`COLUMN_WIDTH_IN`] prints one unit at
//! `72·COLUMN_WIDTH_IN/W` pt, so text of `pt` points is written at `pt·W/(72·COLUMN_WIDTH_IN)`
//! units ([`BlockDiagram::font_px`]): [`TEXT_PT`] for block and signal text, [`TITLE_PT`] for the
//! title, the signs and Σ. [`BlockDiagram::to_svg`] refuses a layout whose text does not fit
//! its block (estimated at [`CHAR_EM`] per character, [`LINE_EM`] per line), so a text made
//! longer can never spill out of its box unnoticed.

use super::style::COLUMN_WIDTH_IN;
use crate::ReportError;
use serde::Serialize;
use std::fmt::Write;

/// Pixels per diagram unit.
pub const UNIT_PX: f64 = 40.0;
/// Block and signal text at column width, pt (journals ask for 7–8 pt).
pub const TEXT_PT: f64 = 7.5;
/// Title, signs and Σ at column width, pt.
pub const TITLE_PT: f64 = 8.5;
/// Advance of one character, em: an upper estimate for the mixed texts of these diagrams in
/// a sans-serif font (DejaVu Sans: lowercase letters 0.5–0.63 em, digits 0.64 em, parentheses,
/// spaces and `+` 0.32–0.84 em; the texts here average about 0.55 em).
pub const CHAR_EM: f64 = 0.6;
/// Line spacing inside a block, em.
pub const LINE_EM: f64 = 1.25;
/// Room kept between a block's text and its border, em, on each side.
pub const PAD_EM: f64 = 0.4;

/// What a node is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeKind {
    /// A rectangular block with centred text lines.
    Block,
    /// A summing junction (circle).
    Sum,
    /// A branch point (small filled dot).
    Branch,
    /// A signal name with no box (an input or output end).
    Terminal,
}

/// A node of the diagram.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Node {
    /// Identifier used by edges.
    pub id: String,
    /// The kind.
    pub kind: NodeKind,
    /// Text lines (blocks and terminals).
    pub lines: Vec<String>,
    /// Centre, diagram units.
    pub centre: [f64; 2],
    /// Width and height of a block, diagram units (ignored for other kinds).
    pub size: [f64; 2],
}

/// A directed connection.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Edge {
    /// Source node id.
    pub from: String,
    /// Target node id.
    pub to: String,
    /// Corner points between source and target, diagram units.
    pub via: Vec<[f64; 2]>,
    /// Signal name written at the middle of the first segment (empty for none).
    pub label: String,
    /// Sign at a summing junction: `+` or `−` (empty for none).
    pub sign: String,
}

/// A block diagram.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BlockDiagram {
    /// Title drawn at the top.
    pub title: String,
    /// Width and height, diagram units.
    pub size: [f64; 2],
    /// The nodes.
    pub nodes: Vec<Node>,
    /// The edges.
    pub edges: Vec<Edge>,
}

/// Radius of a summing junction, diagram units.
const SUM_RADIUS: f64 = 0.3;
/// Radius of a branch point, diagram units.
const DOT_RADIUS: f64 = 0.08;

impl BlockDiagram {
    /// The SVG font size (user units) of text printing at `pt` points when the diagram is
    /// scaled to a column of [`COLUMN_WIDTH_IN`].
    pub fn font_px(&self, pt: f64) -> f64 {
        pt * self.size[0] * UNIT_PX / (72.0 * COLUMN_WIDTH_IN)
    }

    /// Every block's text fits inside it with [`PAD_EM`] to spare (width at [`CHAR_EM`] per
    /// character, height at [`LINE_EM`] per line), and every node lies inside the diagram;
    /// otherwise the first node that does not, and by how much.
    pub fn check_fit(&self) -> Result<(), String> {
        let em = self.font_px(TEXT_PT) / UNIT_PX;
        for n in &self.nodes {
            let inside = (0.0..=self.size[0]).contains(&n.centre[0])
                && (0.0..=self.size[1]).contains(&n.centre[1]);
            if !inside {
                return Err(format!(
                    "node {} at {:?} lies outside the diagram",
                    n.id, n.centre
                ));
            }
            if n.kind != NodeKind::Block {
                continue;
            }
            let need_w = (text_width_em(&n.lines) + 2.0 * PAD_EM) * em;
            let need_h = (LINE_EM * n.lines.len() as f64 + 2.0 * PAD_EM) * em;
            if need_w > n.size[0] || need_h > n.size[1] {
                return Err(format!(
                    "the text of block {} needs {need_w:.2} × {need_h:.2} units at {TEXT_PT} pt, the block is {:.2} × {:.2}",
                    n.id, n.size[0], n.size[1]
                ));
            }
        }
        Ok(())
    }

    /// The diagram as a standalone SVG document.
    pub fn to_svg(&self) -> Result<String, ReportError> {
        let bad = |problem: String| ReportError::BadFigureData {
            figure: self.title.clone(),
            problem,
        };
        let find = |id: &str| {
            self.nodes
                .iter()
                .find(|n| n.id == id)
                .ok_or_else(|| bad(format!("edge refers to unknown node {id}")))
        };
        self.check_fit().map_err(bad)?;
        let (w, h) = (self.size[0] * UNIT_PX, (self.size[1] + 1.0) * UNIT_PX);
        let (text_px, title_px) = (self.font_px(TEXT_PT), self.font_px(TITLE_PT));
        let em = text_px / UNIT_PX; // one em of body text, diagram units
        let mut s = String::new();
        let px = |v: f64| v * UNIT_PX;
        let top = UNIT_PX; // room for the title
        let marker = format!("arrow-{}", slug(&self.title));
        let _ = write!(
            s,
            r##"<svg width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" xmlns="http://www.w3.org/2000/svg" font-family="sans-serif" font-size="{text_px:.1}">"##
        );
        let _ = write!(
            s,
            r##"<defs><marker id="{marker}" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="8" markerHeight="8" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="#000"/></marker></defs>"##
        );
        let _ = write!(
            s,
            r##"<rect width="100%" height="100%" fill="#fff"/><text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="{title_px:.1}">{}</text>"##,
            w / 2.0,
            0.5 * UNIT_PX + 0.35 * title_px,
            escape(&self.title)
        );
        let _ = write!(s, r##"<g transform="translate(0,{top:.1})">"##);
        for e in &self.edges {
            let (a, b) = (find(&e.from)?, find(&e.to)?);
            let mut pts = vec![a.centre];
            pts.extend(&e.via);
            pts.push(b.centre);
            let n = pts.len();
            pts[0] = border_point(a, pts[1], em);
            pts[n - 1] = border_point(b, pts[n - 2], em);
            let d: Vec<String> = pts
                .iter()
                .map(|p| format!("{:.1},{:.1}", px(p[0]), px(p[1])))
                .collect();
            // A line into a branch point joins it; every other line ends in an arrowhead.
            let head = if b.kind == NodeKind::Branch {
                String::new()
            } else {
                format!(r##" marker-end="url(#{marker})""##)
            };
            let _ = write!(
                s,
                r##"<polyline points="{}" fill="none" stroke="#000" stroke-width="1.6"{head}/>"##,
                d.join(" ")
            );
            if !e.label.is_empty() {
                let (p, q) = (pts[0], pts[1]);
                let mid = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
                let horizontal = (q[1] - p[1]).abs() < 1e-9;
                // Above a horizontal line (baseline 0.3 em over it), right of a vertical one.
                let (x, y, anchor) = if horizontal {
                    (mid[0], mid[1] - 0.3 * em, "middle")
                } else {
                    (mid[0] + 0.3 * em, mid[1] + 0.35 * em, "start")
                };
                let _ = write!(
                    s,
                    r##"<text x="{:.1}" y="{:.1}" text-anchor="{anchor}" font-style="italic">{}</text>"##,
                    px(x),
                    px(y),
                    escape(&e.label)
                );
            }
            if !e.sign.is_empty() {
                let end = pts[n - 1];
                let prev = pts[n - 2];
                let dir = [end[0] - prev[0], end[1] - prev[1]];
                let len = (dir[0] * dir[0] + dir[1] * dir[1]).sqrt().max(1e-9);
                // Beside the arrowhead, to the left of the incoming direction u:
                // end − 0.8 em·u + 0.7 em·u⊥, the baseline 0.35 em below that point.
                let (ux, uy) = (dir[0] / len, dir[1] / len);
                let x = end[0] - 0.8 * em * ux + 0.7 * em * uy;
                let y = end[1] - 0.8 * em * uy - 0.7 * em * ux + 0.35 * em;
                let _ = write!(
                    s,
                    r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="{title_px:.1}">{}</text>"##,
                    px(x),
                    px(y),
                    escape(&e.sign)
                );
            }
        }
        for n in &self.nodes {
            let (cx, cy) = (px(n.centre[0]), px(n.centre[1]));
            match n.kind {
                NodeKind::Block => {
                    let (bw, bh) = (px(n.size[0]), px(n.size[1]));
                    let _ = write!(
                        s,
                        r##"<rect x="{:.1}" y="{:.1}" width="{bw:.1}" height="{bh:.1}" rx="4" fill="#eef4fb" stroke="#1f4e79" stroke-width="1.6"/>"##,
                        cx - bw / 2.0,
                        cy - bh / 2.0
                    );
                    text_lines(&mut s, &n.lines, cx, cy, text_px);
                }
                NodeKind::Sum => {
                    let _ = write!(
                        s,
                        r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="{:.1}" fill="#fff" stroke="#000" stroke-width="1.6"/><text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-size="{title_px:.1}">Σ</text>"##,
                        px(SUM_RADIUS),
                        cy + 0.35 * title_px
                    );
                }
                NodeKind::Branch => {
                    let _ = write!(
                        s,
                        r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="{:.1}" fill="#000"/>"##,
                        px(DOT_RADIUS)
                    );
                }
                NodeKind::Terminal => text_lines(&mut s, &n.lines, cx, cy, text_px),
            }
        }
        s += "</g></svg>";
        Ok(s)
    }
}

/// The estimated width of the longest of `lines`, em.
fn text_width_em(lines: &[String]) -> f64 {
    let chars = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    CHAR_EM * chars as f64
}

/// Centred text lines of font size `font_px`, [`LINE_EM`] apart, the block centred on `cy`
/// (a baseline sits 0.35 em below its line's centre).
fn text_lines(s: &mut String, lines: &[String], cx: f64, cy: f64, font_px: f64) {
    let step = LINE_EM * font_px;
    let y0 = cy - step * (lines.len() as f64 - 1.0) / 2.0 + 0.35 * font_px;
    for (i, line) in lines.iter().enumerate() {
        let _ = write!(
            s,
            r##"<text x="{cx:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            y0 + step * i as f64,
            escape(line)
        );
    }
}

/// Where the line from the node's centre towards `toward` leaves the node (`em`: one em of
/// body text, diagram units, for the extent of a terminal's text).
fn border_point(n: &Node, toward: [f64; 2], em: f64) -> [f64; 2] {
    let (c, d) = (n.centre, [toward[0] - n.centre[0], toward[1] - n.centre[1]]);
    let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
    if len == 0.0 {
        return c;
    }
    let t = match n.kind {
        NodeKind::Block => {
            let tx = if d[0] != 0.0 {
                0.5 * n.size[0] / d[0].abs()
            } else {
                f64::INFINITY
            };
            let ty = if d[1] != 0.0 {
                0.5 * n.size[1] / d[1].abs()
            } else {
                f64::INFINITY
            };
            tx.min(ty).min(1.0)
        }
        NodeKind::Sum => (SUM_RADIUS / len).min(1.0),
        NodeKind::Branch => 0.0,
        // Terminal text: stop half its estimated width plus 0.3 em from the centre.
        NodeKind::Terminal => {
            let half_w = 0.5 * text_width_em(&n.lines) * em + 0.3 * em;
            let tx = if d[0] != 0.0 {
                half_w / d[0].abs()
            } else {
                f64::INFINITY
            };
            let ty = if d[1] != 0.0 {
                0.8 * em / d[1].abs()
            } else {
                f64::INFINITY
            };
            tx.min(ty).min(1.0)
        }
    };
    [c[0] + t * d[0], c[1] + t * d[1]]
}

/// A string of ASCII letters, digits and `-` made from `text` (for SVG element ids).
pub fn slug(text: &str) -> String {
    let mut out = String::new();
    for c in text.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    out.trim_matches('-').to_string()
}

/// Escapes text for SVG/HTML.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(id: &str, kind: NodeKind, x: f64, y: f64) -> Node {
        Node {
            id: id.into(),
            kind,
            lines: vec![id.into()],
            centre: [x, y],
            size: [2.0, 1.0],
        }
    }

    #[test]
    fn arrows_end_on_the_borders() {
        let d = BlockDiagram {
            title: "loop".into(),
            size: [10.0, 4.0],
            nodes: vec![
                node("sum", NodeKind::Sum, 1.0, 1.0),
                node("plant", NodeKind::Block, 5.0, 1.0),
            ],
            edges: vec![Edge {
                from: "sum".into(),
                to: "plant".into(),
                via: vec![],
                label: "δe".into(),
                sign: String::new(),
            }],
        };
        let svg = d.to_svg().unwrap();
        // From the circle's right (1.3 units = 52 px) to the block's left (4 units = 160 px).
        assert!(svg.contains(r#"points="52.0,40.0 160.0,40.0""#), "{svg}");
        assert!(svg.contains("δe") && svg.contains("Σ"));
    }

    #[test]
    fn text_that_does_not_fit_its_block_is_refused() {
        let mut long = node(
            "a very long block text that cannot fit",
            NodeKind::Block,
            5.0,
            1.0,
        );
        long.id = "plant".into();
        let d = BlockDiagram {
            title: "loop".into(),
            size: [10.0, 4.0],
            nodes: vec![long],
            edges: vec![],
        };
        let err = d.to_svg().unwrap_err().to_string();
        assert!(err.contains("block plant needs"), "{err}");
        // One em at 7.5 pt in a 400-unit-wide diagram: 7.5·400/252 = 11.9 units.
        assert!((d.font_px(TEXT_PT) - 7.5 * 400.0 / 252.0).abs() < 1e-12);
    }

    #[test]
    fn unknown_nodes_are_refused() {
        let d = BlockDiagram {
            title: "x".into(),
            size: [4.0, 4.0],
            nodes: vec![],
            edges: vec![Edge {
                from: "a".into(),
                to: "b".into(),
                via: vec![],
                label: String::new(),
                sign: String::new(),
            }],
        };
        assert!(d.to_svg().is_err());
    }
}

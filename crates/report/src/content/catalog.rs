//! The paper's figures: number, caption (as printed, with subscripts written `_S`) and what
//! each shows, so every regenerated figure carries the paper's label.

use crate::ReportError;
use crate::document::{DataFile, Figure};

/// What a paper figure shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureKind {
    /// A computed time response.
    Response,
    /// A root locus (or a zoom of one).
    RootLocus,
    /// A control or simulation block diagram.
    Diagram,
    /// An orbit simulation.
    Simulation,
}

/// One figure of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PaperFigure {
    /// Figure number.
    pub number: u32,
    /// The printed caption.
    pub caption: &'static str,
    /// What it shows.
    pub kind: FigureKind,
}

use FigureKind::{Diagram, Response, RootLocus, Simulation};

/// Every figure of Sections 5–8 that shows a computed result or a loop diagram.
pub const PAPER_FIGURES: [PaperFigure; 41] = [
    fig(
        2,
        "Response of θ_S without Gravity Gradient Moment Effect",
        Response,
    ),
    fig(
        3,
        "Response of θ_S in Gravity Gradient Moment Effect",
        Response,
    ),
    fig(4, "θ_S-feedback Diagram", Diagram),
    fig(5, "Root-Locus for θ_S-feedback with K_θ < 0", RootLocus),
    fig(6, "R-Locus, θ_S, compensated, with s+0.2/s+1", RootLocus),
    fig(7, "R-Locus, θ_S, compensated, with s+0.46/s+1", RootLocus),
    fig(8, "R-Locus, θ_S, compensated, with s+0.4819/s+1", RootLocus),
    fig(9, "R-Locus, θ_S, compensated, with s+0.5210/s+1", RootLocus),
    fig(10, "R-Locus, θ_S, compensated, with s+0.498/s+1", RootLocus),
    fig(11, "Zoom for harmonic oscillation locus (upper)", RootLocus),
    fig(12, "Zoom for coalescent/breakaway point", RootLocus),
    fig(
        13,
        "Longitudinal Controlling Diagram by θ_S-feedback",
        Diagram,
    ),
    fig(
        14,
        "Response of φ_S without Gravity Gradient Moment Effect",
        Response,
    ),
    fig(
        15,
        "Response of φ_S in Gravity Gradient Moment Effect",
        Response,
    ),
    fig(16, "p-feedback Diagram", Diagram),
    fig(17, "Root-Locus for p-feedback with K_p > 0", RootLocus),
    fig(18, "Root-Locus for p-feedback with K_p < 0", RootLocus),
    fig(
        19,
        "Root-Locus for p-feedback compensated with K_p > 0",
        RootLocus,
    ),
    fig(
        20,
        "Root-Locus for p-feedback compensated with several critical gains",
        RootLocus,
    ),
    fig(
        21,
        "Root-Locus for p-feedback compensated gain margin",
        RootLocus,
    ),
    fig(22, "Lateral Controlling Diagram by p-feedback", Diagram),
    fig(23, "r-feedback Diagram", Diagram),
    fig(24, "Root-Locus for r-feedback with K_r > 0", RootLocus),
    fig(
        25,
        "Zoom for Root-Locus for r-feedback with several critical gains",
        RootLocus,
    ),
    fig(
        26,
        "Zoom for Root-Locus for r-feedback with breakaway gain",
        RootLocus,
    ),
    fig(27, "Directional Controlling Diagram by r-feedback", Diagram),
    fig(
        28,
        "Attitude Dynamics Simulation Diagram in Longitudinal Mode",
        Diagram,
    ),
    fig(29, "Plot of θ_S; input δe_ref; i=30deg", Simulation),
    fig(30, "Plot of θ_S; input δe_ref; i=30deg", Simulation),
    fig(31, "Plot of θ_S; input δe_ref; e = 0.2", Simulation),
    fig(
        32,
        "Plot of θ_S; input δe_ref; e = 0.2; 10 Periode",
        Simulation,
    ),
    fig(
        33,
        "Attitude Dynamics Simulation Diagram in Lateral Mode",
        Diagram,
    ),
    fig(34, "Plot of φ_S; input δe_ref; i=30deg", Simulation),
    fig(35, "Plot of φ_S; input δe_ref; i=30deg", Simulation),
    fig(36, "Plot of φ_S; input δe_ref; e = 0.2", Simulation),
    fig(
        37,
        "Plot of φ_S; input δe_ref; e = 0.2; 10 Periode",
        Simulation,
    ),
    fig(
        38,
        "Attitude Dynamics Simulation Diagram in Directional Mode",
        Diagram,
    ),
    fig(39, "Plot of ψ_S; input δe_ref; i=30deg", Simulation),
    fig(40, "Plot of ψ_S; input δe_ref; i=30deg", Simulation),
    fig(41, "Plot of ψ_S; input δe_ref; e = 0.2", Simulation),
    fig(
        42,
        "Plot of ψ_S; input δe_ref; e = 0.2; 10 Periode",
        Simulation,
    ),
];

const fn fig(number: u32, caption: &'static str, kind: FigureKind) -> PaperFigure {
    PaperFigure {
        number,
        caption,
        kind,
    }
}

/// The paper figure with this number.
pub fn paper_figure(number: u32) -> Option<&'static PaperFigure> {
    PAPER_FIGURES.iter().find(|f| f.number == number)
}

/// The paper figure with this number, or [`ReportError::BadFigureData`] when the paper has none.
pub fn require_paper_figure(number: u32) -> Result<&'static PaperFigure, ReportError> {
    paper_figure(number).ok_or_else(|| ReportError::BadFigureData {
        figure: format!("Fig. {number}"),
        problem: "not a figure of the paper".into(),
    })
}

impl PaperFigure {
    /// This figure as drawn: id [`figure_id`], label `Fig. N` and the printed caption, with
    /// `note`, the SVG and the data behind it in `figNN.<data_ext>`.
    pub fn drawn(&self, note: String, svg: String, data_ext: &str, data: String) -> Figure {
        let id = figure_id(self.number);
        Figure {
            label: format!("Fig. {}", self.number),
            caption: self.caption.to_string(),
            note,
            svg,
            data: vec![DataFile {
                name: format!("{id}.{data_ext}"),
                contents: data,
            }],
            id,
        }
    }
}

/// The figure id used for anchors and file names, `figNN`.
pub fn figure_id(number: u32) -> String {
    format!("fig{number:02}")
}

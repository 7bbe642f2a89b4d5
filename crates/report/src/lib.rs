//! Figures (SVG) and documents: data in, documents out.
//!
//! * [`figures`]: builders that draw given data as SVG — time series ([`figures::TimeSeriesPlot`]),
//!   root loci ([`figures::LocusFigure`]), pole maps ([`figures::PoleMapFigure`]) and block
//!   diagrams ([`figures::BlockDiagram`]). They compute nothing about the satellite; every line
//!   is clipped to the figure's window.
//! * [`document`]: sections, tables and figures rendered to a self-contained HTML page (inline
//!   SVG, inline CSS, one inline render-check script, nothing fetched) and a Markdown file,
//!   written atomically with the data behind every figure and table
//!   ([`document::writer::write`]).
//! * [`content`]: `dualspin report` itself — lays out the reproduction (Part 1: every computed
//!   figure of the paper and the claims table), the audit (Part 2) and the corrected design
//!   (Part 3), all computed by the `audit` crate (loci, runs, claims, findings, tuned designs,
//!   flights) and handed to the builders ([`content::build::build_report`]).
//!   [`content::rlocus_set`] is the paper's root-locus figure set, also drawn by
//!   `dualspin rlocus --all`.
//!
//! Conventions: the root locus is that of `1 + k·C0(s)·G(s) = 0` with `C0` the compensator in
//! unit-gain zero–pole form and `G = y/δe` (a negative-feedback design sits at `k = K`, a
//! positive-feedback one at `k = −K`, `audit::loci`); angles are plotted in degrees,
//! rates in rad/s, poles in 1/s.

pub mod content;
pub mod document;
pub mod error;
pub mod figures;

pub use document::{Block, DataFile, Document, Figure, Section, Table};
pub use error::ReportError;

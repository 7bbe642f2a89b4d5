//! Figures (SVG) and documents: data in, documents out.
//!
//! * [`figures`]: builders that draw given data as SVG — time series, root loci, pole maps and
//!   block diagrams. They compute nothing about the satellite.
//! * [`document`]: sections, tables and figures rendered to a self-contained HTML page and a
//!   Markdown file, written atomically with the data behind every figure.
//! * [`content`]: the `dualspin report` itself — computes the reproduction, audit and corrected
//!   design from a scenario with the compute crates, then hands the data to the builders.

pub mod content;
pub mod document;
pub mod error;
pub mod figures;

pub use document::{Block, DataFile, Document, Figure, Section, Table};
pub use error::ReportError;

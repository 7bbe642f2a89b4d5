//! Figure builders: data in, SVG out. No builder computes anything about the satellite.

pub mod clip;
pub mod diagram;
pub mod distribution;
mod frame;
pub mod gridmap;
pub mod locus;
pub mod polemap;
pub mod style;
pub mod ticks;
pub mod timeseries;

pub use clip::Window;
pub use diagram::{BlockDiagram, Edge, Node, NodeKind};
pub use distribution::{Histogram, ScatterPlot};
pub use gridmap::{Cell, GridMapFigure};
pub use locus::{AsymptoteLines, GainMarker, LocusFigure};
pub use polemap::PoleMapFigure;
pub use timeseries::{Series, TimeSeriesPlot, YScale};

//! Figures of a sample: a histogram of one quantity and a scatter plot of two, drawn in the
//! shared frame of every figure. Non-finite values are left out (and counted in the title
//! by the caller if it matters).

use super::clip::Window;
use super::frame;
use super::style::{self, FONT, LABEL_PX, SMALL_PX};
use super::ticks::{snap, tick_label};
use crate::ReportError;
use plotters::prelude::*;
use serde::Serialize;

/// A histogram of `values` in `bins` equal bins between their least and largest finite value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Histogram {
    /// Title drawn above the plot.
    pub title: String,
    /// The quantity, with its unit.
    pub x_label: String,
    /// The sample.
    pub values: Vec<f64>,
    /// Number of bins (at least 1).
    pub bins: usize,
}

/// A scatter plot of (x, y) points.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScatterPlot {
    /// Title drawn above the plot.
    pub title: String,
    /// The x quantity, with its unit.
    pub x_label: String,
    /// The y quantity, with its unit.
    pub y_label: String,
    /// The points.
    pub points: Vec<[f64; 2]>,
}

/// `[lo, hi]` of the finite values, widened when they are all equal.
fn span(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo > hi {
        return None;
    }
    if lo == hi {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.05 };
        return Some((lo - d, hi + d));
    }
    Some((lo, hi))
}

impl Histogram {
    /// The bin counts and the bin edges (`bins + 1` of them); `None` without a finite value.
    pub fn counts(&self) -> Option<(Vec<u64>, Vec<f64>)> {
        let (lo, hi) = span(self.values.iter().copied())?;
        let n = self.bins.max(1);
        let w = (hi - lo) / n as f64;
        let mut counts = vec![0u64; n];
        for v in self.values.iter().filter(|v| v.is_finite()) {
            let i = (((v - lo) / w) as usize).min(n - 1);
            counts[i] += 1;
        }
        Some((counts, (0..=n).map(|i| lo + w * i as f64).collect()))
    }

    /// The figure as a standalone SVG document (an empty frame without a finite value).
    pub fn to_svg(&self) -> Result<String, ReportError> {
        let (counts, edges) = self.counts().unwrap_or((vec![0], vec![0.0, 1.0]));
        let top = counts.iter().copied().max().unwrap_or(0).max(1) as f64 * 1.08;
        let window = Window::new(edges[0], edges[edges.len() - 1], 0.0, top).ok_or_else(|| {
            ReportError::Draw {
                figure: self.title.clone(),
                reason: "no finite range".into(),
            }
        })?;
        let mut svg = String::new();
        let err = frame::draw_error(&self.title);
        {
            let (root, _band) = frame::root(&mut svg, &[]).map_err(|e| err(&e))?;
            let mut chart = frame::chart(&root, &self.title, &window).map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc("cases")
                .axis_desc_style((FONT, LABEL_PX))
                .label_style((FONT, SMALL_PX))
                .x_label_formatter(&|v| tick_label(snap(*v, window.x_max - window.x_min)))
                .y_label_formatter(&|v| format!("{v:.0}"))
                .light_line_style(RGBColor(235, 235, 235))
                .bold_line_style(RGBColor(210, 210, 210))
                .draw()
                .map_err(|e| err(&e))?;
            let colour = style::colour(0);
            chart
                .draw_series(counts.iter().enumerate().map(|(i, c)| {
                    Rectangle::new(
                        [(edges[i], 0.0), (edges[i + 1], *c as f64)],
                        colour.mix(0.7).filled(),
                    )
                }))
                .map_err(|e| err(&e))?;
            root.present().map_err(|e| err(&e))?;
        }
        Ok(svg)
    }
}

impl ScatterPlot {
    /// The figure as a standalone SVG document (an empty frame without a finite point).
    pub fn to_svg(&self) -> Result<String, ReportError> {
        let finite: Vec<[f64; 2]> = self
            .points
            .iter()
            .copied()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .collect();
        let (x0, x1) = span(finite.iter().map(|p| p[0])).unwrap_or((0.0, 1.0));
        let (y0, y1) = span(finite.iter().map(|p| p[1])).unwrap_or((0.0, 1.0));
        let (dx, dy) = (0.04 * (x1 - x0), 0.06 * (y1 - y0));
        let window =
            Window::new(x0 - dx, x1 + dx, y0 - dy, y1 + dy).ok_or_else(|| ReportError::Draw {
                figure: self.title.clone(),
                reason: "no finite range".into(),
            })?;
        let mut svg = String::new();
        let err = frame::draw_error(&self.title);
        {
            let (root, _band) = frame::root(&mut svg, &[]).map_err(|e| err(&e))?;
            let mut chart = frame::chart(&root, &self.title, &window).map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .axis_desc_style((FONT, LABEL_PX))
                .label_style((FONT, SMALL_PX))
                .x_label_formatter(&|v| tick_label(snap(*v, window.x_max - window.x_min)))
                .y_label_formatter(&|v| tick_label(snap(*v, window.y_max - window.y_min)))
                .light_line_style(RGBColor(235, 235, 235))
                .bold_line_style(RGBColor(210, 210, 210))
                .draw()
                .map_err(|e| err(&e))?;
            let colour = style::colour(0);
            chart
                .draw_series(
                    finite
                        .iter()
                        .map(|p| Circle::new((p[0], p[1]), 3, colour.filled())),
                )
                .map_err(|e| err(&e))?;
            root.present().map_err(|e| err(&e))?;
        }
        Ok(svg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_counts_every_finite_value_once() {
        let h = Histogram {
            title: "t".into(),
            x_label: "x".into(),
            values: vec![0.0, 0.1, 0.5, 0.99, 1.0, f64::NAN, 0.5],
            bins: 4,
        };
        let (c, e) = h.counts().unwrap();
        // By hand: [0, 0.25) holds 0 and 0.1; [0.25, 0.5) nothing; [0.5, 0.75) 0.5 twice;
        // the last bin [0.75, 1] (closed) 0.99 and 1.0; the NaN nowhere.
        assert_eq!(c, vec![2, 0, 2, 2]);
        assert_eq!(e, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert!(h.to_svg().unwrap().starts_with("<svg"));
        let s = ScatterPlot {
            title: "s".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            points: vec![[0.0, 1.0], [1.0, f64::NAN], [2.0, 3.0]],
        };
        assert_eq!(s.to_svg().unwrap().matches("<circle").count(), 2);
    }
}

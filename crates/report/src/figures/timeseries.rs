//! Time-series figures: several curves against time, with a legend and axis labels with units.
//!
//! Long series are thinned for drawing by min–max decimation: the x range is cut into
//! [`DRAW_BUCKETS`] buckets and each bucket keeps its first, lowest, highest and last point in
//! their original order, so the drawn envelope is exact to one bucket (a fraction of a pixel at
//! the figure's width) however many samples there are ([`lti::timeresp::decimate`]). The CSV keeps
//! every sample.

use super::clip::{Window, clip_polyline};
use super::frame::{self, LegendEntry, Swatch};
use super::style::{self, FONT, LABEL_PX, SMALL_PX, WIDTH_PX};
use super::ticks::{snap, tick_label};
use crate::ReportError;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::Serialize;

/// Buckets of the min–max decimation: two per horizontal pixel of the figure.
pub const DRAW_BUCKETS: usize = 2 * WIDTH_PX as usize;

/// One curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Abscissae (time, s), ascending.
    pub x: Vec<f64>,
    /// Ordinates, in the unit of the y label.
    pub y: Vec<f64>,
}

/// A time-series figure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeSeriesPlot {
    /// Title drawn above the plot.
    pub title: String,
    /// x-axis label with unit, e.g. `t (s)`.
    pub x_label: String,
    /// y-axis label with unit, e.g. `θ_S (deg)`.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Axis limits; `None` fits the data with a 5 % margin in y. With a symmetric-log axis
    /// the y limits are in the data's unit (they are transformed with the data).
    pub window: Option<Window>,
    /// The y axis: linear, or symmetric-log for runs that span many decades (a divergence).
    pub y_scale: YScale,
    /// Horizontal reference lines `(y, label)`, e.g. a divergence limit.
    pub y_marks: Vec<(f64, String)>,
}

/// The y axis of a time-series figure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub enum YScale {
    /// Linear.
    #[default]
    Linear,
    /// Symmetric log: `y ↦ sign(y)·log10(1 + |y|/linear_below)`, linear within
    /// `±linear_below`, one decade per unit beyond; ticks at `0` and `±linear_below·10^k`.
    SymLog {
        /// The decade below which the axis is (nearly) linear, in the y unit.
        linear_below: f64,
    },
}

impl YScale {
    /// The drawn coordinate of `y`.
    pub fn forward(self, y: f64) -> f64 {
        match self {
            YScale::Linear => y,
            YScale::SymLog { linear_below: c } => y.signum() * (y.abs() / c).ln_1p() / 10f64.ln(),
        }
    }

    /// The value at drawn coordinate `v`.
    pub fn inverse(self, v: f64) -> f64 {
        match self {
            YScale::Linear => v,
            YScale::SymLog { linear_below: c } => v.signum() * c * (10f64.powf(v.abs()) - 1.0),
        }
    }
}

impl TimeSeriesPlot {
    /// The figure as a standalone SVG document.
    pub fn to_svg(&self) -> Result<String, ReportError> {
        let data_window = self.checked_window()?;
        let scale = self.y_scale;
        let window = match scale {
            YScale::Linear => data_window,
            // The margin is taken on the drawn (logarithmic) coordinate, unless the caller set
            // the window.
            YScale::SymLog { .. } => {
                let (lo, hi) = match self.window {
                    Some(w) => (scale.forward(w.y_min), scale.forward(w.y_max)),
                    None => {
                        let (a, b) = min_max(
                            self.series
                                .iter()
                                .flat_map(|s| s.y.iter().map(|y| scale.forward(*y))),
                        );
                        let pad = 0.05 * (b - a).max(1.0);
                        (a - pad, b + pad)
                    }
                };
                Window::new(data_window.x_min, data_window.x_max, lo, hi)
            }
            .ok_or_else(|| ReportError::BadFigureData {
                figure: self.title.clone(),
                problem: "degenerate symmetric-log range".into(),
            })?,
        };
        let mut entries: Vec<LegendEntry> = self
            .series
            .iter()
            .enumerate()
            .map(|(i, s)| LegendEntry {
                label: s.name.clone(),
                swatch: Swatch::Line(style::colour(i)),
            })
            .collect();
        // Each labelled reference line that shows in the window gets a legend entry.
        for (y, label) in &self.y_marks {
            let v = scale.forward(*y);
            if !label.is_empty() && v >= window.y_min && v <= window.y_max {
                entries.push(LegendEntry {
                    label: label.clone(),
                    swatch: Swatch::Dashed(style::DESIGN),
                });
            }
        }
        let mut svg = String::new();
        let err = frame::draw_error(&self.title);
        {
            let (root, band) = frame::root(&mut svg, &entries).map_err(|e| err(&e))?;
            let mut chart = frame::chart(&root, &self.title, &window).map_err(|e| err(&e))?;
            let symlog = matches!(scale, YScale::SymLog { .. });
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .axis_desc_style((FONT, LABEL_PX))
                .label_style((FONT, SMALL_PX))
                .x_labels(frame::TICKS)
                .y_labels(if symlog { 0 } else { frame::TICKS })
                .x_label_formatter(&|v| tick_label(snap(*v, window.x_max - window.x_min)))
                .y_label_formatter(&|v| tick_label(snap(*v, window.y_max - window.y_min)))
                .light_line_style(RGBColor(240, 240, 240))
                .bold_line_style(RGBColor(215, 215, 215))
                .draw()
                .map_err(|e| err(&e))?;
            if let YScale::SymLog { linear_below } = scale {
                symlog_ticks(&root, &mut chart, &window, linear_below, scale)
                    .map_err(|e| err(&e))?;
            }
            for (y, _) in &self.y_marks {
                let v = scale.forward(*y);
                if v >= window.y_min && v <= window.y_max {
                    chart
                        .draw_series(DashedLineSeries::new(
                            [(window.x_min, v), (window.x_max, v)],
                            10,
                            6,
                            style::DESIGN.stroke_width(2),
                        ))
                        .map_err(|e| err(&e))?;
                }
            }
            for (i, s) in self.series.iter().enumerate() {
                let colour = style::colour(i);
                let points: Vec<[f64; 2]> =
                    decimate(&s.x, &s.y, window.x_min, window.x_max, DRAW_BUCKETS)
                        .into_iter()
                        .map(|(x, y)| [x, scale.forward(y)])
                        .collect();
                // Only what lies inside the window is drawn (a given window may cut a
                // transient); the legend lists every series, even one with nothing visible.
                for part in clip_polyline(&points, &window) {
                    chart
                        .draw_series(LineSeries::new(
                            part.into_iter().map(|p| (p[0], p[1])),
                            colour.stroke_width(2),
                        ))
                        .map_err(|e| err(&e))?;
                }
            }
            frame::legend(&band, &entries).map_err(|e| err(&e))?;
            root.present().map_err(|e| err(&e))?;
        }
        Ok(svg)
    }

    /// The data as CSV: one `x` column and one column per series when all series share their
    /// abscissae, otherwise long format `series,x,y`.
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        // Written in place (`write!` into the one string; a `String` never fails to take it):
        // a long flight is a few million numbers.
        let shared = self.series.windows(2).all(|w| w[0].x == w[1].x);
        let mut out = String::new();
        if shared && !self.series.is_empty() {
            let rows = self.series[0].x.len();
            out.reserve(rows * (self.series.len() + 1) * 24);
            out += &csv_field(&self.x_label);
            for s in &self.series {
                out.push(',');
                out += &csv_field(&format!("{} [{}]", s.name, self.y_label));
            }
            out.push('\n');
            for (k, x) in self.series[0].x.iter().enumerate() {
                let _ = write!(out, "{x:e}");
                for s in &self.series {
                    let _ = write!(out, ",{:e}", s.y[k]);
                }
                out.push('\n');
            }
        } else {
            let _ = writeln!(
                out,
                "series,{},{}",
                csv_field(&self.x_label),
                csv_field(&self.y_label)
            );
            for s in &self.series {
                let name = csv_field(&s.name);
                for (x, y) in s.x.iter().zip(&s.y) {
                    let _ = writeln!(out, "{name},{x:e},{y:e}");
                }
            }
        }
        out
    }

    fn checked_window(&self) -> Result<Window, ReportError> {
        let bad = |problem: String| ReportError::BadFigureData {
            figure: self.title.clone(),
            problem,
        };
        if self.series.is_empty() {
            return Err(bad("no series".into()));
        }
        for s in &self.series {
            if s.x.len() != s.y.len() || s.x.is_empty() {
                return Err(bad(format!(
                    "series {}: {} abscissae and {} ordinates",
                    s.name,
                    s.x.len(),
                    s.y.len()
                )));
            }
            if s.x.iter().chain(&s.y).any(|v| !v.is_finite()) {
                return Err(bad(format!("series {}: non-finite value", s.name)));
            }
        }
        if let Some(w) = self.window {
            return Ok(w);
        }
        let xs = self.series.iter().flat_map(|s| s.x.iter().copied());
        let ys = self.series.iter().flat_map(|s| s.y.iter().copied());
        let (x0, x1) = min_max(xs);
        let (y0, y1) = min_max(ys);
        let (x0, x1) = if x1 > x0 {
            (x0, x1)
        } else {
            (x0 - 0.5, x0 + 0.5)
        };
        // A constant curve gets a band of ±1 (or ±|y|/2) so the axis is readable.
        let dy = if y1 > y0 {
            0.05 * (y1 - y0)
        } else {
            0.5 * y0.abs().max(1.0)
        };
        Window::new(x0, x1, y0 - dy, y1 + dy).ok_or_else(|| bad("degenerate axis range".into()))
    }
}

/// The ticks of a symmetric-log y axis: `0` and `±linear_below·10^k` inside the window, each
/// with a grid line and its label left of the axis (at most [`frame::TICKS`] per sign, every
/// other decade when there are more).
fn symlog_ticks(
    root: &frame::Root<'_>,
    chart: &mut frame::Chart<'_, '_>,
    w: &Window,
    linear_below: f64,
    scale: YScale,
) -> Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let top = w.y_max.abs().max(w.y_min.abs());
    let decades = top.ceil().max(1.0) as i32;
    let every = (decades as usize).div_ceil(frame::TICKS).max(1) as i32;
    let mut values = vec![0.0];
    for k in (0..=decades).filter(|k| k % every == 0) {
        let y = linear_below * 10f64.powi(k);
        values.push(y);
        values.push(-y);
    }
    let font = (FONT, SMALL_PX)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Right, VPos::Center));
    // Ticks closer than a label's height to one already drawn are left out (the decades
    // around zero crowd together).
    let mut drawn: Vec<i32> = Vec::new();
    for y in values {
        let v = scale.forward(y);
        if v < w.y_min || v > w.y_max {
            continue;
        }
        let (_, py) = chart.backend_coord(&(w.x_min, v));
        if drawn.iter().any(|d| (d - py).abs() < SMALL_PX as i32 + 4) {
            continue;
        }
        drawn.push(py);
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(w.x_min, v), (w.x_max, v)],
            RGBColor(215, 215, 215).stroke_width(1),
        )))?;
        let (px, py) = chart.backend_coord(&(w.x_min, v));
        root.draw(&Text::new(tick_label(y), (px - 8, py), font.clone()))?;
    }
    Ok(())
}

fn min_max(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    })
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Min–max decimation (module docs), the one in `lti`.
pub use lti::timeresp::decimate::decimate;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_has_the_title_labels_and_legend() {
        let plot = TimeSeriesPlot {
            title: "θ_S response".into(),
            x_label: "t (s)".into(),
            y_label: "θ_S (deg)".into(),
            series: vec![
                Series {
                    name: "Eq. 2".into(),
                    x: vec![0.0, 1.0, 2.0],
                    y: vec![0.0, 1.0, 0.5],
                },
                Series {
                    name: "Eq. 6".into(),
                    x: vec![0.0, 1.0, 2.0],
                    y: vec![0.0, 2.0, 1.0],
                },
            ],
            window: None,
            y_scale: YScale::Linear,
            y_marks: Vec::new(),
        };
        let svg = plot.to_svg().unwrap();
        assert!(svg.starts_with("<svg"));
        for text in ["θ_S response", "t (s)", "θ_S (deg)", "Eq. 2", "Eq. 6"] {
            assert!(svg.contains(text), "missing {text}");
        }
        let csv = plot.to_csv();
        assert_eq!(csv.lines().count(), 4);
        assert!(csv.starts_with("t (s),Eq. 2 [θ_S (deg)],Eq. 6 [θ_S (deg)]\n0e0,0e0,0e0\n"));
    }

    #[test]
    fn a_divergence_is_drawn_on_a_symmetric_log_axis_with_decade_ticks() {
        let s = YScale::SymLog { linear_below: 1e-3 };
        assert!((s.inverse(s.forward(7e33)) / 7e33 - 1.0).abs() < 1e-12);
        assert!((s.forward(1e-3 * (1e5 - 1.0)) - 5.0).abs() < 1e-12);
        assert!((s.forward(-1e-3 * (1e2 - 1.0)) + 2.0).abs() < 1e-12);
        assert_eq!(s.forward(0.0), 0.0);
        let t: Vec<f64> = (0..=100).map(f64::from).collect();
        let plot = TimeSeriesPlot {
            title: "diverging".into(),
            x_label: "t (s)".into(),
            y_label: "φ (deg)".into(),
            series: vec![Series {
                name: "run".into(),
                x: t.clone(),
                y: t.iter().map(|t| 1e-3 * 10f64.powf(0.3 * t)).collect(),
            }],
            window: None,
            y_scale: s,
            y_marks: vec![(90.0, "divergence limit ±90°".into())],
        };
        let svg = plot.to_svg().unwrap();
        // Decade ticks up to 1e27 (= 1e-3·10^30), the limit in the legend.
        for label in ["1e27", "divergence limit ±90°"] {
            assert!(svg.contains(label), "missing {label}");
        }
    }

    #[test]
    fn bad_data_is_refused() {
        let plot = TimeSeriesPlot {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series {
                name: "s".into(),
                x: vec![0.0, 1.0],
                y: vec![0.0],
            }],
            window: None,
            y_scale: YScale::Linear,
            y_marks: Vec::new(),
        };
        assert!(matches!(
            plot.to_svg(),
            Err(ReportError::BadFigureData { .. })
        ));
    }
}

//! Time-series figures: several curves against time, with a legend and axis labels with units.
//!
//! Long series are thinned for drawing by min–max decimation: the x range is cut into
//! [`DRAW_BUCKETS`] buckets and each bucket keeps its first, lowest, highest and last point in
//! their original order, so the drawn envelope is exact to one bucket (a fraction of a pixel at
//! the figure's width) however many samples there are. The CSV keeps every sample.

use super::clip::{Window, clip_polyline};
use super::frame;
use super::style::{self, FONT, LABEL_PX, SMALL_PX, WIDTH_PX};
use super::ticks::{snap, tick_label};
use crate::ReportError;
use plotters::prelude::*;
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
    /// Axis limits; `None` fits the data with a 5 % margin in y.
    pub window: Option<Window>,
}

impl TimeSeriesPlot {
    /// The figure as a standalone SVG document.
    pub fn to_svg(&self) -> Result<String, ReportError> {
        let window = self.checked_window()?;
        let mut svg = String::new();
        let err = frame::draw_error(&self.title);
        {
            let root = frame::root(&mut svg).map_err(|e| err(&e))?;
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
            for (i, s) in self.series.iter().enumerate() {
                let colour = style::colour(i);
                let points: Vec<[f64; 2]> =
                    decimate(&s.x, &s.y, window.x_min, window.x_max, DRAW_BUCKETS)
                        .into_iter()
                        .map(|(x, y)| [x, y])
                        .collect();
                // Only what lies inside the window is drawn (a given window may cut a
                // transient); the legend entry is drawn once, even if nothing is visible.
                for part in clip_polyline(&points, &window) {
                    chart
                        .draw_series(LineSeries::new(
                            part.into_iter().map(|p| (p[0], p[1])),
                            colour.stroke_width(2),
                        ))
                        .map_err(|e| err(&e))?;
                }
                chart
                    .draw_series(LineSeries::new(
                        Vec::<(f64, f64)>::new(),
                        colour.stroke_width(2),
                    ))
                    .map_err(|e| err(&e))?
                    .label(&s.name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 22, y)], colour.stroke_width(2))
                    });
            }
            frame::legend(&mut chart).map_err(|e| err(&e))?;
            root.present().map_err(|e| err(&e))?;
        }
        Ok(svg)
    }

    /// The data as CSV: one `x` column and one column per series when all series share their
    /// abscissae, otherwise long format `series,x,y`.
    pub fn to_csv(&self) -> String {
        let shared = self.series.windows(2).all(|w| w[0].x == w[1].x);
        let mut out = String::new();
        if shared && !self.series.is_empty() {
            out += &csv_field(&self.x_label);
            for s in &self.series {
                out.push(',');
                out += &csv_field(&format!("{} [{}]", s.name, self.y_label));
            }
            out.push('\n');
            for (k, x) in self.series[0].x.iter().enumerate() {
                out += &format!("{x:e}");
                for s in &self.series {
                    out += &format!(",{:e}", s.y[k]);
                }
                out.push('\n');
            }
        } else {
            out += &format!(
                "series,{},{}\n",
                csv_field(&self.x_label),
                csv_field(&self.y_label)
            );
            for s in &self.series {
                for (x, y) in s.x.iter().zip(&s.y) {
                    out += &format!("{},{x:e},{y:e}\n", csv_field(&s.name));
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

/// Min–max decimation of `(x, y)` over `[x_min, x_max]` into `buckets` buckets (module docs).
/// Series of at most `4·buckets` points are returned whole.
pub fn decimate(x: &[f64], y: &[f64], x_min: f64, x_max: f64, buckets: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    if n <= 4 * buckets || x_max <= x_min || buckets == 0 {
        return x.iter().copied().zip(y.iter().copied()).take(n).collect();
    }
    let width = (x_max - x_min) / buckets as f64;
    let bucket_of = |v: f64| (((v - x_min) / width).floor().max(0.0) as usize).min(buckets - 1);
    let mut out = Vec::with_capacity(4 * buckets + 4);
    let mut k = 0;
    while k < n {
        let b = bucket_of(x[k]);
        let start = k;
        let (mut lo, mut hi) = (k, k);
        while k < n && bucket_of(x[k]) == b {
            if y[k] < y[lo] {
                lo = k;
            }
            if y[k] > y[hi] {
                hi = k;
            }
            k += 1;
        }
        let mut idx = [start, lo, hi, k - 1];
        idx.sort_unstable();
        let mut last = usize::MAX;
        for i in idx {
            if i != last {
                out.push((x[i], y[i]));
                last = i;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_the_extremes_of_every_bucket() {
        // A 1 Hz sine sampled at 1 kHz for 100 s: every bucket of 0.5 s holds a full half
        // period, so the decimated curve still reaches ±1 (to the sampling, cos(2π·0.5e-3)).
        let x: Vec<f64> = (0..100_001).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|t| (std::f64::consts::TAU * t).sin())
            .collect();
        let d = decimate(&x, &y, 0.0, 100.0, 200);
        assert!(d.len() <= 4 * 200 + 4);
        let max = d.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = d.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert!(max > 0.99999 && min < -0.99999);
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0), "order preserved");
    }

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
        };
        assert!(matches!(
            plot.to_svg(),
            Err(ReportError::BadFigureData { .. })
        ));
    }
}

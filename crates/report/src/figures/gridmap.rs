//! A map of categories on a rectangular grid (e × i cases: within or outside a budget), one
//! filled cell per case with a legend of the categories.

use super::clip::Window;
use super::frame;
use super::style::{FONT, LABEL_PX, SMALL_PX};
use super::ticks::{snap, tick_label};
use crate::ReportError;
use plotters::prelude::*;
use serde::Serialize;

/// One case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cell {
    /// Abscissa (the cell's centre).
    pub x: f64,
    /// Ordinate.
    pub y: f64,
    /// Index into [`GridMapFigure::categories`].
    pub category: usize,
}

/// The figure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridMapFigure {
    /// Title.
    pub title: String,
    /// x label with unit.
    pub x_label: String,
    /// y label with unit.
    pub y_label: String,
    /// Legend names of the categories; category `k` takes colour `colours[k]`.
    pub categories: Vec<String>,
    /// The colour of each category, RGB.
    pub colours: Vec<[u8; 3]>,
    /// The cases.
    pub cells: Vec<Cell>,
}

/// The smallest positive spacing of the distinct values, or `fallback` for a single value.
fn spacing(mut v: Vec<f64>, fallback: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v.dedup();
    let d = v
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    if d.is_finite() { d } else { fallback }
}

impl GridMapFigure {
    /// The figure as a standalone SVG document.
    pub fn to_svg(&self) -> Result<String, ReportError> {
        let bad = |problem: &str| ReportError::BadFigureData {
            figure: self.title.clone(),
            problem: problem.to_string(),
        };
        if self.cells.is_empty() {
            return Err(bad("no cells"));
        }
        if self.colours.len() != self.categories.len()
            || self
                .cells
                .iter()
                .any(|c| c.category >= self.categories.len())
            || self
                .cells
                .iter()
                .any(|c| !(c.x.is_finite() && c.y.is_finite()))
        {
            return Err(bad("a cell has no category or a non-finite position"));
        }
        let xs: Vec<f64> = self.cells.iter().map(|c| c.x).collect();
        let ys: Vec<f64> = self.cells.iter().map(|c| c.y).collect();
        let dx = spacing(xs.clone(), 0.01);
        let dy = spacing(ys.clone(), 1.0);
        let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let window = Window::new(
            lo(&xs) - dx / 2.0,
            hi(&xs) + dx / 2.0,
            lo(&ys) - dy / 2.0,
            hi(&ys) + dy / 2.0,
        )
        .ok_or_else(|| bad("empty window"))?;
        let mut svg = String::new();
        let err = frame::draw_error(&self.title);
        {
            let entries: Vec<frame::LegendEntry> = self
                .categories
                .iter()
                .enumerate()
                .map(|(k, name)| {
                    let [r, g, b] = self.colours[k];
                    frame::LegendEntry {
                        label: name.clone(),
                        swatch: frame::Swatch::FilledSquare(RGBColor(r, g, b)),
                    }
                })
                .collect();
            let (root, band) = frame::root(&mut svg, &entries).map_err(|e| err(&e))?;
            let mut chart = frame::chart(&root, &self.title, &window).map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .axis_desc_style((FONT, LABEL_PX))
                .label_style((FONT, SMALL_PX))
                .x_label_formatter(&|v| tick_label(snap(*v, window.x_max - window.x_min)))
                .y_label_formatter(&|v| tick_label(snap(*v, window.y_max - window.y_min)))
                .disable_mesh()
                .draw()
                .map_err(|e| err(&e))?;
            for k in 0..self.categories.len() {
                let [r, g, b] = self.colours[k];
                let colour = RGBColor(r, g, b);
                let rects: Vec<_> = self
                    .cells
                    .iter()
                    .filter(|c| c.category == k)
                    .map(|c| {
                        Rectangle::new(
                            [
                                (c.x - 0.45 * dx, c.y - 0.45 * dy),
                                (c.x + 0.45 * dx, c.y + 0.45 * dy),
                            ],
                            colour.filled(),
                        )
                    })
                    .collect();
                chart.draw_series(rects).map_err(|e| err(&e))?;
            }
            frame::legend(&band, &entries).map_err(|e| err(&e))?;
            root.present().map_err(|e| err(&e))?;
        }
        Ok(svg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_cell_is_drawn_in_its_category_colour() {
        let fig = GridMapFigure {
            title: "t".into(),
            x_label: "e".into(),
            y_label: "i (deg)".into(),
            categories: vec!["within".into(), "outside".into()],
            colours: vec![[0, 158, 115], [213, 94, 0]],
            cells: vec![
                Cell {
                    x: 0.0,
                    y: 0.0,
                    category: 0,
                },
                Cell {
                    x: 0.1,
                    y: 0.0,
                    category: 1,
                },
                Cell {
                    x: 0.0,
                    y: 10.0,
                    category: 1,
                },
            ],
        };
        let svg = fig.to_svg().unwrap();
        // plotters writes a filled rectangle's colour as `fill="#RRGGBB"`: one per cell plus
        // one legend swatch per category.
        assert_eq!(svg.matches("#009E73").count(), 1 + 1, "{svg}");
        assert_eq!(svg.matches("#D55E00").count(), 2 + 1);
        let bad = GridMapFigure {
            cells: vec![],
            ..fig
        };
        assert!(bad.to_svg().is_err());
    }
}

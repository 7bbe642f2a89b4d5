//! The frame every s-plane and time-series figure shares: an SVG of the style's width, the title,
//! margins and label areas, the window as axes, and the legend in a band below the plot (never
//! on the data), one or two columns of entries.

use super::clip::Window;
use super::style::{FONT, HEIGHT_PX, MAX_TICKS, PLOTTERS_FONT_SCALE, SMALL_PX, TITLE_PX, WIDTH_PX};
use crate::ReportError;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Margin around the chart, px.
const MARGIN_PX: u32 = 12;
/// Height of the x-axis label area (ticks and axis label), px.
const X_LABEL_AREA_PX: u32 = 80;
/// Width of the y-axis label area, px.
const Y_LABEL_AREA_PX: u32 = 150;
/// Height the title takes above the chart, px (approximate to a few pixels: it varies with
/// the caption's font metrics).
const TITLE_AREA_PX: u32 = 44;
/// Height of one legend row, px.
const LEGEND_ROW_PX: u32 = SMALL_PX + 6;
/// Width of a legend swatch, px.
const SWATCH_PX: i32 = 34;
/// Average advance of a character of the small font, as a fraction of its size (sans-serif).
const CHAR_EM: f64 = 0.56;

/// The plot area inside the frame, px: the figure minus the label areas, the margins and the
/// title (used for the root locus' equal-aspect correction).
pub(crate) const PLOT_AREA_PX: (f64, f64) = (
    (WIDTH_PX - Y_LABEL_AREA_PX - 2 * MARGIN_PX) as f64,
    (HEIGHT_PX - X_LABEL_AREA_PX - 2 * MARGIN_PX - TITLE_AREA_PX) as f64,
);

/// A chart drawn into an SVG string, with `f64` axes.
pub(crate) type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A drawing area of the figure's size.
pub(crate) type Root<'b> = DrawingArea<SVGBackend<'b>, Shift>;

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Swatch {
    /// A solid line.
    Line(RGBColor),
    /// A dashed line.
    Dashed(RGBColor),
    /// A filled square.
    FilledSquare(RGBColor),
    /// A hollow square.
    HollowSquare(RGBColor),
    /// A filled circle.
    FilledCircle(RGBColor),
    /// A hollow circle.
    HollowCircle(RGBColor),
    /// A cross.
    Cross(RGBColor),
}

/// One legend entry.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegendEntry {
    /// The text.
    pub label: String,
    /// The swatch.
    pub swatch: Swatch,
}

/// Legend columns and rows for `entries`: two columns when every label fits half the width.
fn legend_layout(entries: &[LegendEntry]) -> (usize, usize) {
    if entries.is_empty() {
        return (1, 0);
    }
    let longest = entries
        .iter()
        .map(|e| e.label.chars().count())
        .max()
        .unwrap_or(0) as f64;
    let needed =
        longest * CHAR_EM * SMALL_PX as f64 / PLOTTERS_FONT_SCALE + SWATCH_PX as f64 + 24.0;
    let cols = if needed <= (WIDTH_PX as f64 - 2.0 * MARGIN_PX as f64) / 2.0 {
        2
    } else {
        1
    };
    (cols, entries.len().div_ceil(cols))
}

/// The figure's full height: the plot, then the legend band.
pub(crate) fn height(entries: &[LegendEntry]) -> u32 {
    let (_, rows) = legend_layout(entries);
    HEIGHT_PX
        + if rows == 0 {
            0
        } else {
            rows as u32 * LEGEND_ROW_PX + 8
        }
}

/// The white drawing area of a figure with room for `entries` below the plot, drawing into
/// `svg`; returns the plot's area and the legend band.
pub(crate) fn root<'b>(
    svg: &'b mut String,
    entries: &[LegendEntry],
) -> Result<(Root<'b>, Root<'b>), DrawingAreaErrorKind<std::io::Error>> {
    let root = SVGBackend::with_string(svg, (WIDTH_PX, height(entries))).into_drawing_area();
    root.fill(&WHITE)?;
    let (plot, band) = root.split_vertically(HEIGHT_PX);
    Ok((plot, band))
}

/// The chart on `root`: the title above, the margins and label areas of this module, and
/// `window` as the axes.
pub(crate) fn chart<'c, 'b>(
    root: &Root<'b>,
    title: &str,
    window: &Window,
) -> Result<Chart<'c, 'b>, DrawingAreaErrorKind<std::io::Error>> {
    ChartBuilder::on(root)
        .caption(title, (FONT, TITLE_PX))
        .margin(MARGIN_PX)
        .x_label_area_size(X_LABEL_AREA_PX)
        .y_label_area_size(Y_LABEL_AREA_PX)
        .build_cartesian_2d(window.x_min..window.x_max, window.y_min..window.y_max)
}

/// Most tick labels per axis.
pub(crate) const TICKS: usize = MAX_TICKS;

/// The legend in its band below the plot (module docs).
pub(crate) fn legend(
    band: &Root<'_>,
    entries: &[LegendEntry],
) -> Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let (cols, rows) = legend_layout(entries);
    if rows == 0 {
        return Ok(());
    }
    let col_w = (WIDTH_PX - 2 * MARGIN_PX) as i32 / cols as i32;
    let x0 = (MARGIN_PX + Y_LABEL_AREA_PX / 3) as i32;
    let font = (FONT, SMALL_PX)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (k, e) in entries.iter().enumerate() {
        // Column-major: the first rows fill the first column.
        let (c, r) = (k / rows, k % rows);
        let x = x0 + c as i32 * col_w;
        let y = (r as u32 * LEGEND_ROW_PX + LEGEND_ROW_PX / 2 + 4) as i32;
        let mid = (x + SWATCH_PX / 2, y);
        match e.swatch {
            Swatch::Line(colour) => band.draw(&PathElement::new(
                vec![(x, y), (x + SWATCH_PX, y)],
                colour.stroke_width(3),
            ))?,
            Swatch::Dashed(colour) => {
                for k in 0..3 {
                    let a = x + k * 13;
                    band.draw(&PathElement::new(
                        vec![(a, y), (a + 8, y)],
                        colour.stroke_width(2),
                    ))?;
                }
            }
            Swatch::FilledSquare(colour) => band.draw(&Rectangle::new(
                [(mid.0 - 7, y - 7), (mid.0 + 7, y + 7)],
                colour.filled(),
            ))?,
            Swatch::HollowSquare(colour) => band.draw(&Rectangle::new(
                [(mid.0 - 8, y - 8), (mid.0 + 8, y + 8)],
                colour.stroke_width(3),
            ))?,
            Swatch::FilledCircle(colour) => band.draw(&Circle::new(mid, 6, colour.filled()))?,
            Swatch::HollowCircle(colour) => {
                band.draw(&Circle::new(mid, 8, colour.stroke_width(3)))?
            }
            Swatch::Cross(colour) => band.draw(&Cross::new(mid, 8, colour.stroke_width(3)))?,
        }
        band.draw(&Text::new(
            e.label.clone(),
            (x + SWATCH_PX + 10, y),
            font.clone(),
        ))?;
    }
    Ok(())
}

/// A [`ReportError::Draw`] of the figure titled `title`.
pub(crate) fn draw_error(title: &str) -> impl Fn(&dyn std::fmt::Display) -> ReportError + '_ {
    move |e| ReportError::Draw {
        figure: title.to_string(),
        reason: e.to_string(),
    }
}

//! The frame every s-plane and time-series figure shares: an SVG of the style's size, the title,
//! margins and label areas, the window as axes, and the legend box in the upper right.

use super::clip::Window;
use super::style::{FONT, HEIGHT_PX, SMALL_PX, TITLE_PX, WIDTH_PX};
use crate::ReportError;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Margin around the chart, px.
const MARGIN_PX: u32 = 12;
/// Height of the x-axis label area (ticks and axis label), px.
const X_LABEL_AREA_PX: u32 = 48;
/// Width of the y-axis label area, px.
const Y_LABEL_AREA_PX: u32 = 84;
/// Height the title takes above the chart, px (approximate to a few pixels: it varies with
/// the caption's font metrics).
const TITLE_AREA_PX: u32 = 30;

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

/// The white drawing area of a figure, drawing into `svg`.
pub(crate) fn root(svg: &mut String) -> Result<Root<'_>, DrawingAreaErrorKind<std::io::Error>> {
    let root = SVGBackend::with_string(svg, (WIDTH_PX, HEIGHT_PX)).into_drawing_area();
    root.fill(&WHITE)?;
    Ok(root)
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

/// The legend of the labelled series, boxed in the upper right.
pub(crate) fn legend<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
) -> Result<(), DrawingAreaErrorKind<std::io::Error>> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(120, 120, 120))
        .label_font((FONT, SMALL_PX))
        .draw()
}

/// A [`ReportError::Draw`] of the figure titled `title`.
pub(crate) fn draw_error(title: &str) -> impl Fn(&dyn std::fmt::Display) -> ReportError + '_ {
    move |e| ReportError::Draw {
        figure: title.to_string(),
        reason: e.to_string(),
    }
}

//! Shared figure style: sizes, fonts and the colour cycle.
//!
//! The colour cycle is the Okabe–Ito palette (distinguishable with the common colour-vision
//! deficiencies), extended with four darker tones so up to twelve branches get distinct colours.

use plotters::style::RGBColor;

/// Figure width in SVG user units (a 16:10 figure).
pub const WIDTH_PX: u32 = 800;
/// Figure height in SVG user units (without the legend band below the plot).
pub const HEIGHT_PX: u32 = 500;
/// Font family of every text element (the browser picks its sans-serif font).
pub const FONT: &str = "sans-serif";

/// The width a journal column gives a figure, in: 3.5 in (single-column figures of IEEE and
/// AIAA journals are 3.3–3.5 in wide).
pub const COLUMN_WIDTH_IN: f64 = 3.5;

/// plotters writes a font of size `s` as SVG `font-size = s / 1.24` (its pixel-per-point
/// factor): the sizes below are plotters sizes, scaled up by this so the SVG text has the
/// intended size.
pub const PLOTTERS_FONT_SCALE: f64 = 1.24;

/// The plotters font size whose SVG text prints at `pt` points when the figure is scaled to
/// [`COLUMN_WIDTH_IN`]: one SVG user unit prints at `72·COLUMN_WIDTH_IN/WIDTH_PX` pt (0.315 pt),
/// so `pt·WIDTH_PX/(72·COLUMN_WIDTH_IN)` units, times [`PLOTTERS_FONT_SCALE`], rounded up.
pub const fn print_px(pt: f64) -> u32 {
    let v = pt * WIDTH_PX as f64 / (72.0 * COLUMN_WIDTH_IN) * PLOTTERS_FONT_SCALE;
    let t = v as u32;
    if (t as f64) < v { t + 1 } else { t }
}

/// The size in points at column width of the SVG text plotters writes for font size `px`.
pub fn printed_pt(px: u32) -> f64 {
    px as f64 / PLOTTERS_FONT_SCALE * 72.0 * COLUMN_WIDTH_IN / WIDTH_PX as f64
}

/// Axis-label font size: 8 pt at column width.
pub const LABEL_PX: u32 = print_px(8.0);
/// Title font size: 8.5 pt at column width.
pub const TITLE_PX: u32 = print_px(8.5);
/// Legend and tick font size: 7.5 pt at column width (journals ask for 7–8 pt).
pub const SMALL_PX: u32 = print_px(7.5);
/// Guide labels (ζ rays, ωn circles): 7 pt at column width.
pub const GUIDE_PX: u32 = print_px(7.0);
/// Most tick labels per axis at these sizes (so they never touch).
pub const MAX_TICKS: usize = 6;

/// The colour cycle for curves and branches.
pub const CYCLE: [RGBColor; 12] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(120, 94, 240),  // violet
    RGBColor(0, 0, 0),       // black
    RGBColor(128, 64, 0),    // brown
    RGBColor(0, 90, 60),     // dark green
    RGBColor(150, 0, 60),    // wine
    RGBColor(90, 90, 90),    // dark grey
];

/// Colour `i` of the cycle (wrapping).
pub fn colour(i: usize) -> RGBColor {
    CYCLE[i % CYCLE.len()]
}

/// Grid and guide lines (damping rays, ωn circles, asymptotes).
pub const GUIDE: RGBColor = RGBColor(170, 170, 170);
/// Markers of open-loop poles and zeros.
pub const MARKER: RGBColor = RGBColor(0, 0, 0);
/// Markers of the design gain's closed-loop poles.
pub const DESIGN: RGBColor = RGBColor(220, 0, 0);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_prints_at_seven_points_or_more_in_a_column() {
        assert_eq!(SMALL_PX, 30);
        for px in [SMALL_PX, LABEL_PX, TITLE_PX, GUIDE_PX] {
            assert!(
                printed_pt(px) >= 7.0,
                "{px} prints at {} pt",
                printed_pt(px)
            );
        }
        assert!(printed_pt(LABEL_PX) >= 8.0);
    }
}

//! Shared figure style: sizes, fonts and the colour cycle.
//!
//! The colour cycle is the Okabe–Ito palette (distinguishable with the common colour-vision
//! deficiencies), extended with four darker tones so up to twelve branches get distinct colours.

use plotters::style::RGBColor;

/// Figure width in SVG pixels (a 16:10 figure that fits a 900 px column).
pub const WIDTH_PX: u32 = 800;
/// Figure height in SVG pixels.
pub const HEIGHT_PX: u32 = 500;
/// Font family of every text element (the browser picks its sans-serif font).
pub const FONT: &str = "sans-serif";
/// Axis-label font size, px.
pub const LABEL_PX: u32 = 16;
/// Title font size, px.
pub const TITLE_PX: u32 = 18;
/// Legend and tick font size, px.
pub const SMALL_PX: u32 = 13;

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

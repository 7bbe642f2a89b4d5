//! Pole maps: sets of closed-loop or open-loop poles in the s-plane, drawn with the root-locus
//! figure's axes, guides and markers (a root locus without branches).

use super::clip::Window;
use super::locus::{GainMarker, LocusFigure};
use crate::ReportError;
use serde::Serialize;

/// A pole map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoleMapFigure {
    /// Title drawn above the plot.
    pub title: String,
    /// The sets of poles, each with its legend entry (the first is drawn in red).
    pub sets: Vec<GainMarker>,
    /// Open-loop poles to draw as × (may be empty).
    pub open_loop_poles: Vec<[f64; 2]>,
    /// Damping ratios of the rays to draw.
    pub damping_rays: Vec<f64>,
    /// Natural frequencies of the circles to draw, rad/s.
    pub wn_circles_rad_s: Vec<f64>,
    /// The s-plane window.
    pub window: Window,
}

impl PoleMapFigure {
    /// The figure as a standalone SVG document.
    pub fn to_svg(&self) -> Result<String, ReportError> {
        LocusFigure {
            title: self.title.clone(),
            branches: Vec::new(),
            open_loop_poles: self.open_loop_poles.clone(),
            open_loop_zeros: Vec::new(),
            asymptotes: None,
            breakaway_points: Vec::new(),
            marked: self.sets.clone(),
            damping_rays: self.damping_rays.clone(),
            wn_circles_rad_s: self.wn_circles_rad_s.clone(),
            window: self.window,
            equal_aspect: false,
        }
        .to_svg()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poles_outside_the_window_are_left_out_of_the_legend() {
        let f = PoleMapFigure {
            title: "poles".into(),
            sets: vec![
                GainMarker {
                    label: "inside".into(),
                    poles: vec![[-1.0, 1.0]],
                },
                GainMarker {
                    label: "outside".into(),
                    poles: vec![[-100.0, 0.0]],
                },
            ],
            open_loop_poles: vec![],
            damping_rays: vec![],
            wn_circles_rad_s: vec![],
            window: Window::new(-2.0, 1.0, -2.0, 2.0).unwrap(),
        };
        let svg = f.to_svg().unwrap();
        assert!(svg.contains("inside") && !svg.contains("outside"));
    }
}

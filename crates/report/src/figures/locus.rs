//! Root-locus figures: a colour per branch, open-loop poles × and zeros ○, asymptotes,
//! damping-ratio rays and natural-frequency circles, breakaway points and the closed-loop poles
//! at chosen gains, in an s-plane window with axis labels in 1/s and rad/s.
//!
//! The builder only draws: branches, features and the window come from the caller (computed by
//! `lti::rlocus`). Every line is clipped to the window ([`super::clip`]), so a zoom window is
//! simply another figure of the same data with a smaller window. With `equal_aspect` the
//! window is widened so that one unit has the same length on both axes: angles (departure,
//! asymptotes, damping rays) and circles are then drawn true.

use super::clip::{Window, clip_polyline};
use super::frame::{self, Chart, LegendEntry, PLOT_AREA_PX, Swatch};
use super::style::{self, FONT, GUIDE_PX, LABEL_PX, SMALL_PX};
use super::ticks::{snap, tick_label};
use crate::ReportError;
use plotters::prelude::*;
use serde::Serialize;

/// Asymptote lines from the centroid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AsymptoteLines {
    /// Real-axis centroid, 1/s.
    pub centroid: f64,
    /// Angles, degrees.
    pub angles_deg: Vec<f64>,
}

/// Closed-loop poles at one gain, drawn as filled markers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainMarker {
    /// Legend entry, e.g. `design K = −29800`.
    pub label: String,
    /// The poles, `[re, im]`.
    pub poles: Vec<[f64; 2]>,
}

/// A root-locus figure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocusFigure {
    /// Title drawn above the plot.
    pub title: String,
    /// Branches as polylines `[re, im]`, in gain order.
    pub branches: Vec<Vec<[f64; 2]>>,
    /// Open-loop poles (×).
    pub open_loop_poles: Vec<[f64; 2]>,
    /// Open-loop zeros (○).
    pub open_loop_zeros: Vec<[f64; 2]>,
    /// Asymptotes, if any branch goes to infinity.
    pub asymptotes: Option<AsymptoteLines>,
    /// Breakaway and break-in points.
    pub breakaway_points: Vec<[f64; 2]>,
    /// Closed-loop poles at marked gains (the design gain first: drawn in red).
    pub marked: Vec<GainMarker>,
    /// Damping ratios of the rays to draw, each in `[0, 1]`.
    pub damping_rays: Vec<f64>,
    /// Natural frequencies of the circles to draw, rad/s.
    pub wn_circles_rad_s: Vec<f64>,
    /// The s-plane window: x real part (1/s), y imaginary part (rad/s).
    pub window: Window,
    /// Widen the window so both axes have the same scale.
    pub equal_aspect: bool,
}

impl LocusFigure {
    /// The window actually drawn (after the equal-aspect correction).
    pub fn drawn_window(&self) -> Window {
        if self.equal_aspect {
            self.window.equal_aspect(PLOT_AREA_PX.0, PLOT_AREA_PX.1)
        } else {
            self.window
        }
    }

    /// The figure as a standalone SVG document.
    pub fn to_svg(&self) -> Result<String, ReportError> {
        self.check()?;
        let w = self.drawn_window();
        let err = frame::draw_error(&self.title);
        let entries = self.legend_entries(&w);
        let mut svg = String::new();
        {
            let (root, band) = frame::root(&mut svg, &entries).map_err(|e| err(&e))?;
            let mut chart = frame::chart(&root, &self.title, &w).map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc("Re s (1/s)")
                .y_desc("Im s (rad/s)")
                .axis_desc_style((FONT, LABEL_PX))
                .label_style((FONT, SMALL_PX))
                .x_labels(frame::TICKS)
                .y_labels(frame::TICKS)
                .x_label_formatter(&|v| tick_label(snap(*v, w.x_max - w.x_min)))
                .y_label_formatter(&|v| tick_label(snap(*v, w.y_max - w.y_min)))
                .disable_mesh()
                .draw()
                .map_err(|e| err(&e))?;
            self.draw_guides(&mut chart, &w).map_err(|e| err(&e))?;
            for (i, b) in self.branches.iter().enumerate() {
                let colour = style::colour(i);
                for part in clip_polyline(b, &w) {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            part.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
                            colour.stroke_width(2),
                        )))
                        .map_err(|e| err(&e))?;
                }
            }
            self.draw_markers(&mut chart, &w).map_err(|e| err(&e))?;
            frame::legend(&band, &entries).map_err(|e| err(&e))?;
            root.present().map_err(|e| err(&e))?;
        }
        Ok(svg)
    }

    /// The colour of marked set `i` (the design, first, in red).
    fn marked_colour(i: usize) -> RGBColor {
        if i == 0 {
            style::DESIGN
        } else {
            style::colour(i + 3)
        }
    }

    /// The visible parts of the asymptote lines in `w`.
    fn asymptote_parts(&self, w: &Window) -> Vec<Vec<[f64; 2]>> {
        let Some(a) = &self.asymptotes else {
            return Vec::new();
        };
        // Long enough to leave any window that contains the origin side.
        let reach = 4.0
            * [w.x_min, w.x_max, w.y_min, w.y_max, a.centroid]
                .iter()
                .fold(0.0_f64, |m, v| m.max(v.abs()));
        a.angles_deg
            .iter()
            .flat_map(|angle| {
                let t = angle.to_radians();
                let line = [
                    [a.centroid, 0.0],
                    [a.centroid + reach * t.cos(), reach * t.sin()],
                ];
                clip_polyline(&line, w)
            })
            .filter(|p| p.len() >= 2)
            .collect()
    }

    /// The legend: only what is visible in `w`.
    fn legend_entries(&self, w: &Window) -> Vec<LegendEntry> {
        let any = |v: &[[f64; 2]]| v.iter().any(|p| w.contains(*p));
        let mut out = Vec::new();
        let entry = |label: &str, swatch| LegendEntry {
            label: label.to_string(),
            swatch,
        };
        if !self.asymptote_parts(w).is_empty() {
            out.push(entry("asymptotes", Swatch::Dashed(RGBColor(100, 100, 100))));
        }
        if any(&self.breakaway_points) {
            out.push(entry(
                "breakaway / break-in",
                Swatch::FilledCircle(RGBColor(90, 90, 90)),
            ));
        }
        for (i, m) in self.marked.iter().enumerate() {
            if any(&m.poles) {
                let c = Self::marked_colour(i);
                out.push(entry(
                    &m.label,
                    if i == 0 {
                        Swatch::FilledSquare(c)
                    } else {
                        Swatch::HollowSquare(c)
                    },
                ));
            }
        }
        if any(&self.open_loop_poles) {
            out.push(entry("open-loop pole", Swatch::Cross(style::MARKER)));
        }
        if any(&self.open_loop_zeros) {
            out.push(entry("open-loop zero", Swatch::HollowCircle(style::MARKER)));
        }
        out
    }

    fn check(&self) -> Result<(), ReportError> {
        let bad = |problem: String| ReportError::BadFigureData {
            figure: self.title.clone(),
            problem,
        };
        if let Some(z) = self.damping_rays.iter().find(|z| !(0.0..=1.0).contains(*z)) {
            return Err(bad(format!("damping ratio {z} outside [0, 1]")));
        }
        if let Some(r) = self
            .wn_circles_rad_s
            .iter()
            .find(|r| !(r.is_finite() && **r > 0.0))
        {
            return Err(bad(format!("natural frequency {r} is not positive")));
        }
        Ok(())
    }

    fn draw_guides(&self, chart: &mut Chart, w: &Window) -> Result<(), String> {
        let guide = style::GUIDE.stroke_width(1);
        let e = |x: DrawingAreaErrorKind<_>| x.to_string();
        // Pixel boxes of the guide labels drawn so far: a label that would overlap one is left
        // out (its ray or circle stays, unlabelled).
        let mut placed: Vec<[i32; 4]> = Vec::new();
        // The axes through the origin.
        for line in [
            vec![[w.x_min, 0.0], [w.x_max, 0.0]],
            vec![[0.0, w.y_min], [0.0, w.y_max]],
        ] {
            for part in clip_polyline(&line, w) {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        part.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
                        RGBColor(120, 120, 120).stroke_width(1),
                    )))
                    .map_err(e)?;
            }
        }
        // Rays and circles are long enough to leave any window that contains the origin side.
        let reach = 4.0
            * [w.x_min, w.x_max, w.y_min, w.y_max]
                .iter()
                .fold(0.0_f64, |m, v| m.max(v.abs()));
        for &zeta in &self.damping_rays {
            let dir = [-zeta, (1.0 - zeta * zeta).sqrt()];
            for sign in [1.0, -1.0] {
                let line = [[0.0, 0.0], [dir[0] * reach, sign * dir[1] * reach]];
                let parts = clip_polyline(&line, w);
                for part in &parts {
                    chart
                        .draw_series(DashedLineSeries::new(
                            part.iter().map(|p| (p[0], p[1])),
                            4,
                            4,
                            guide,
                        ))
                        .map_err(e)?;
                }
                if let (true, Some(end)) = (sign > 0.0, parts.last().and_then(|p| p.last())) {
                    label(
                        chart,
                        *end,
                        &format!("ζ={}", tick_label(zeta)),
                        w,
                        &mut placed,
                    )?;
                }
            }
        }
        for &wn in &self.wn_circles_rad_s {
            let circle: Vec<[f64; 2]> = (0..=180)
                .map(|k| {
                    let a = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * k as f64 / 180.0;
                    [wn * a.cos(), wn * a.sin()]
                })
                .collect();
            let parts = clip_polyline(&circle, w);
            for part in &parts {
                chart
                    .draw_series(DashedLineSeries::new(
                        part.iter().map(|p| (p[0], p[1])),
                        2,
                        4,
                        guide,
                    ))
                    .map_err(e)?;
            }
            // Circles are labelled where they cross the negative real axis, rays at the top
            // edge, so the two sets of labels do not collide.
            if let Some(at) = parts
                .iter()
                .flatten()
                .find(|p| p[1] > 0.0 && p[0] < 0.0)
                .copied()
            {
                // On the circle, where it enters the window's upper-left quadrant (off the
                // real axis, where branches run).
                let at = parts
                    .iter()
                    .flatten()
                    .filter(|p| p[1] >= 0.0 && p[0] <= 0.0)
                    .min_by(|a, b| {
                        (a[1] - 0.55 * wn)
                            .abs()
                            .total_cmp(&(b[1] - 0.55 * wn).abs())
                    })
                    .copied()
                    .unwrap_or(at);
                label(chart, at, &format!("ωn={}", tick_label(wn)), w, &mut placed)?;
            }
        }
        for part in self.asymptote_parts(w) {
            chart
                .draw_series(DashedLineSeries::new(
                    part.iter().map(|p| (p[0], p[1])),
                    8,
                    5,
                    RGBColor(100, 100, 100).stroke_width(1),
                ))
                .map_err(e)?;
        }
        Ok(())
    }

    /// Markers, in an order where none hides another: breakaway points (small, filled), the
    /// other marked gains as hollow squares, the design gain's poles (filled red, drawn
    /// last of the gains so they stay visible), then the thin open-loop × and ○ on top.
    fn draw_markers(&self, chart: &mut Chart, w: &Window) -> Result<(), String> {
        let e = |x: DrawingAreaErrorKind<_>| x.to_string();
        let inside = |v: &[[f64; 2]]| -> Vec<(f64, f64)> {
            v.iter()
                .filter(|p| w.contains(**p))
                .map(|p| (p[0], p[1]))
                .collect()
        };
        let bp = inside(&self.breakaway_points);
        chart
            .draw_series(
                bp.iter()
                    .map(|p| Circle::new(*p, 5, RGBColor(90, 90, 90).filled())),
            )
            .map_err(e)?;
        for (i, m) in self.marked.iter().enumerate().skip(1).rev() {
            let colour = Self::marked_colour(i);
            // Larger for earlier sets, so concentric squares of coincident poles all show.
            let r = 8 + 2 * (self.marked.len() - i) as i32;
            chart
                .draw_series(inside(&m.poles).into_iter().map(|p| {
                    EmptyElement::at(p) + Rectangle::new([(-r, -r), (r, r)], colour.stroke_width(3))
                }))
                .map_err(e)?;
        }
        if let Some(m) = self.marked.first() {
            chart
                .draw_series(inside(&m.poles).into_iter().map(|p| {
                    EmptyElement::at(p) + Rectangle::new([(-6, -6), (6, 6)], style::DESIGN.filled())
                }))
                .map_err(e)?;
        }
        chart
            .draw_series(
                inside(&self.open_loop_poles)
                    .into_iter()
                    .map(|p| Cross::new(p, 8, style::MARKER.stroke_width(3))),
            )
            .map_err(e)?;
        chart
            .draw_series(
                inside(&self.open_loop_zeros)
                    .into_iter()
                    .map(|p| Circle::new(p, 9, style::MARKER.stroke_width(3))),
            )
            .map_err(e)?;
        Ok(())
    }
}

/// A guide label just inside the window near `at`, unless it would overlap a label in
/// `placed` (pixel boxes `[x0, y0, x1, y1]`), to which it is added.
fn label(
    chart: &mut Chart,
    at: [f64; 2],
    text: &str,
    w: &Window,
    placed: &mut Vec<[i32; 4]>,
) -> Result<(), String> {
    let (dx, dy) = (w.x_max - w.x_min, w.y_max - w.y_min);
    let size = GUIDE_PX as f64 / style::PLOTTERS_FONT_SCALE;
    let width_px = (text.chars().count() as f64 * 0.56 * size) as i32;
    let x = at[0].clamp(w.x_min + 0.01 * dx, w.x_max - 0.01 * dx);
    let y = at[1].clamp(w.y_min + 0.02 * dy, w.y_max - 0.02 * dy);
    let (px, py) = chart.backend_coord(&(x, y));
    // Keep the text inside the plot: shift it left of the right edge.
    let (right, _) = chart.backend_coord(&(w.x_max, w.y_max));
    let px = px.min(right - width_px - 4);
    let (_, top) = chart.backend_coord(&(w.x_min, w.y_max));
    let py = py.max(top + 2);
    let b = [px - 3, py - 3, px + width_px + 3, py + size as i32 + 3];
    if placed
        .iter()
        .any(|q| b[0] < q[2] && q[0] < b[2] && b[1] < q[3] && q[1] < b[3])
    {
        return Ok(());
    }
    placed.push(b);
    // Back to data coordinates (the axes are linear).
    let (left, bottom) = chart.backend_coord(&(w.x_min, w.y_min));
    let x = w.x_min + f64::from(px - left) / f64::from((right - left).max(1)) * dx;
    let y = w.y_min + f64::from(bottom - py) / f64::from((bottom - top).max(1)) * dy;
    chart
        .draw_series(std::iter::once(Text::new(
            text.to_string(),
            (x, y),
            (FONT, GUIDE_PX).into_font().color(&RGBColor(100, 100, 100)),
        )))
        .map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure() -> LocusFigure {
        // 1/(s(s+1)(s+2)): the breakaway at -0.4226 and the j-omega crossing at sqrt(2).
        LocusFigure {
            title: "K/(s(s+1)(s+2))".into(),
            branches: vec![
                vec![[0.0, 0.0], [-0.4226, 0.0], [-0.4226, 1.0], [0.0, 1.414]],
                vec![[-1.0, 0.0], [-0.4226, 0.0], [-0.4226, -1.0]],
                vec![[-2.0, 0.0], [-3.0, 0.0]],
            ],
            open_loop_poles: vec![[0.0, 0.0], [-1.0, 0.0], [-2.0, 0.0]],
            open_loop_zeros: vec![],
            asymptotes: Some(AsymptoteLines {
                centroid: -1.0,
                angles_deg: vec![60.0, 180.0, 300.0],
            }),
            breakaway_points: vec![[-0.4226, 0.0]],
            marked: vec![GainMarker {
                label: "design K = 6".into(),
                poles: vec![[0.0, 1.414], [0.0, -1.414], [-3.0, 0.0]],
            }],
            damping_rays: vec![0.5],
            wn_circles_rad_s: vec![1.0],
            window: Window::new(-3.5, 1.0, -2.0, 2.0).unwrap(),
            equal_aspect: true,
        }
    }

    #[test]
    fn svg_draws_every_element_kind() {
        let svg = figure().to_svg().unwrap();
        for text in [
            "Re s (1/s)",
            "Im s (rad/s)",
            "open-loop pole",
            "design K = 6",
            "breakaway / break-in",
            "asymptotes",
            "ζ=0.5",
            "ωn=1",
        ] {
            assert!(svg.contains(text), "missing {text}");
        }
        // One polyline per branch part at least, each branch in its own colour of the cycle;
        // none of the open-loop-zero legend (no zeros).
        assert!(svg.matches("<polyline").count() >= 3);
        for c in &style::CYCLE[..3] {
            let rgb = format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2);
            assert!(svg.contains(&rgb), "branch colour {rgb} missing");
        }
        assert!(!svg.contains("open-loop zero"));
    }

    #[test]
    fn equal_aspect_keeps_the_requested_window_inside() {
        let f = figure();
        let d = f.drawn_window();
        assert!(d.x_min <= f.window.x_min && d.x_max >= f.window.x_max);
        assert!(d.y_min <= f.window.y_min && d.y_max >= f.window.y_max);
        let ratio = (d.x_max - d.x_min) / (d.y_max - d.y_min);
        assert!((ratio - PLOT_AREA_PX.0 / PLOT_AREA_PX.1).abs() < 1e-12);
    }

    #[test]
    fn bad_damping_ratio_is_refused() {
        let mut f = figure();
        f.damping_rays = vec![1.5];
        assert!(matches!(f.to_svg(), Err(ReportError::BadFigureData { .. })));
    }
}

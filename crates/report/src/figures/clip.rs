//! Clipping polylines to a rectangle (Liang–Barsky), so a figure draws only what lies inside
//! its window and a zoom never shows lines spilling over the axes.

use lti::rlocus::Region;

/// An axis-aligned window in data coordinates, `min < max` on both axes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Window {
    /// Smallest x (real part, or time).
    pub x_min: f64,
    /// Largest x.
    pub x_max: f64,
    /// Smallest y (imaginary part, or value).
    pub y_min: f64,
    /// Largest y.
    pub y_max: f64,
}

impl Window {
    /// A window; `None` unless all bounds are finite and `min < max` on both axes.
    pub fn new(x_min: f64, x_max: f64, y_min: f64, y_max: f64) -> Option<Self> {
        let ok = [x_min, x_max, y_min, y_max].iter().all(|v| v.is_finite())
            && x_min < x_max
            && y_min < y_max;
        ok.then_some(Self {
            x_min,
            x_max,
            y_min,
            y_max,
        })
    }

    /// The bounding box of `points` grown by `pad` times its size on each side; a degenerate
    /// extent is widened to `min_size`. `None` for no finite point.
    pub fn around(points: &[[f64; 2]], pad: f64, min_size: f64) -> Option<Self> {
        let finite = points
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for p in finite {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y0 = y0.min(p[1]);
            y1 = y1.max(p[1]);
        }
        if !x0.is_finite() {
            return None;
        }
        let grow = |lo: f64, hi: f64| {
            let size = (hi - lo).max(min_size);
            let mid = 0.5 * (lo + hi);
            (mid - size * (0.5 + pad), mid + size * (0.5 + pad))
        };
        let (x0, x1) = grow(x0, x1);
        let (y0, y1) = grow(y0, y1);
        Self::new(x0, x1, y0, y1)
    }

    /// The same rectangle as a region of the s-plane (x real, y imaginary part), for
    /// [`lti::rlocus::RootLocus::refined_in`].
    pub fn region(&self) -> Region {
        Region {
            re_min: self.x_min,
            re_max: self.x_max,
            im_min: self.y_min,
            im_max: self.y_max,
        }
    }

    /// Whether `p` lies inside (boundary included).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        (self.x_min..=self.x_max).contains(&p[0]) && (self.y_min..=self.y_max).contains(&p[1])
    }

    /// The window widened about its centre so that one unit has the same length on both axes
    /// in a plot area of `width_px` × `height_px` (root loci keep angles and circles true).
    pub fn equal_aspect(&self, width_px: f64, height_px: f64) -> Self {
        let (w, h) = (self.x_max - self.x_min, self.y_max - self.y_min);
        let (cx, cy) = (
            0.5 * (self.x_min + self.x_max),
            0.5 * (self.y_min + self.y_max),
        );
        let scale = (w / width_px).max(h / height_px);
        let (hw, hh) = (0.5 * scale * width_px, 0.5 * scale * height_px);
        Self {
            x_min: cx - hw,
            x_max: cx + hw,
            y_min: cy - hh,
            y_max: cy + hh,
        }
    }
}

/// The parts of the polyline `points` inside `window`, each a polyline of at least two points.
/// Non-finite points break the line.
pub fn clip_polyline(points: &[[f64; 2]], window: &Window) -> Vec<Vec<[f64; 2]>> {
    let mut out: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut current: Vec<[f64; 2]> = Vec::new();
    let mut flush = |current: &mut Vec<[f64; 2]>| {
        if current.len() >= 2 {
            out.push(std::mem::take(current));
        } else {
            current.clear();
        }
    };
    for pair in points.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        if !(a.iter().chain(&b).all(|v| v.is_finite())) {
            flush(&mut current);
            continue;
        }
        match clip_segment(a, b, window) {
            Some((p, q)) => {
                let joined = current.last().is_some_and(|last| *last == p);
                if !joined {
                    flush(&mut current);
                    current.push(p);
                }
                current.push(q);
                if q != b {
                    flush(&mut current);
                }
            }
            None => flush(&mut current),
        }
    }
    flush(&mut current);
    out
}

/// Liang–Barsky ([`Region::segment_parameters`]): the part of segment `a`–`b` inside `w`, or
/// `None`.
fn clip_segment(a: [f64; 2], b: [f64; 2], w: &Window) -> Option<([f64; 2], [f64; 2])> {
    let (t0, t1) = w.region().segment_parameters(a, b)?;
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            [a[0] + t * dx, a[1] + t * dy]
        }
    };
    Some((at(t0), at(t1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Window {
        Window::new(0.0, 1.0, 0.0, 1.0).unwrap()
    }

    #[test]
    fn a_line_through_the_window_is_cut_at_both_edges() {
        // y = 0.5 from x = -1 to 2 crosses x = 0 and x = 1 (closed form).
        let parts = clip_polyline(&[[-1.0, 0.5], [2.0, 0.5]], &unit());
        assert_eq!(parts, vec![vec![[0.0, 0.5], [1.0, 0.5]]]);
    }

    #[test]
    fn leaving_and_reentering_gives_two_parts() {
        let pts = [[0.5, 0.5], [0.5, 1.5], [0.7, 1.5], [0.7, 0.5]];
        let parts = clip_polyline(&pts, &unit());
        assert_eq!(
            parts,
            vec![vec![[0.5, 0.5], [0.5, 1.0]], vec![[0.7, 1.0], [0.7, 0.5]]]
        );
    }

    #[test]
    fn outside_and_non_finite_points_draw_nothing() {
        assert!(clip_polyline(&[[2.0, 2.0], [3.0, 3.0]], &unit()).is_empty());
        let parts = clip_polyline(&[[0.1, 0.1], [f64::NAN, 0.2], [0.3, 0.3]], &unit());
        assert!(parts.is_empty());
    }

    #[test]
    fn equal_aspect_widens_the_short_side() {
        // 2 × 1 data in a 400 × 400 area: the y extent grows to 2, centred on 0.5.
        let w = Window::new(0.0, 2.0, 0.0, 1.0)
            .unwrap()
            .equal_aspect(400.0, 400.0);
        assert_eq!((w.x_min, w.x_max), (0.0, 2.0));
        assert!((w.y_min + 0.5).abs() < 1e-12 && (w.y_max - 1.5).abs() < 1e-12);
    }
}

#[cfg(test)]
mod properties {
    use super::*;
    use proptest::prelude::*;

    fn config() -> ProptestConfig {
        ProptestConfig {
            cases: 256,
            rng_seed: proptest::test_runner::RngSeed::Fixed(6),
            ..ProptestConfig::default()
        }
    }

    proptest! {
        #![proptest_config(config())]

        /// Every clipped point lies in the window (to rounding: 1e-12 of the coordinates'
        /// scale, the error of one Liang–Barsky interpolation), and a polyline entirely inside
        /// comes back unchanged.
        #[test]
        fn clipped_points_stay_inside(pts in prop::collection::vec((-3.0f64..3.0, -3.0f64..3.0), 2..40)) {
            let w = Window::new(-1.0, 1.0, -0.5, 2.0).unwrap();
            let line: Vec<[f64; 2]> = pts.iter().map(|p| [p.0, p.1]).collect();
            let tol = 1e-12 * 3.0;
            for part in clip_polyline(&line, &w) {
                prop_assert!(part.len() >= 2);
                for p in part {
                    prop_assert!(p[0] >= w.x_min - tol && p[0] <= w.x_max + tol);
                    prop_assert!(p[1] >= w.y_min - tol && p[1] <= w.y_max + tol);
                }
            }
            let inside: Vec<[f64; 2]> = line.iter().map(|p| [p[0] / 3.0, 0.75 + p[1] / 3.0]).collect();
            prop_assert_eq!(clip_polyline(&inside, &w), vec![inside.clone()]);
        }
    }
}

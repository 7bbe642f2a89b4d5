//! From a computed root locus to a figure: which half of the locus to draw, the window, the
//! guides and the closed-loop poles at marked gains.
//!
//! # Convention (lti::rlocus, design)
//! The locus is that of `1 + k·C0(s)·G(s) = 0` ([`audit::loci`]); a negative-feedback design
//! sits at `k = K`, a positive-feedback one at `k = −K`. Inside a zoom window the branches are
//! refined by [`RootLocus::refined_in`]; the poles at the marked gains come computed
//! ([`audit::loci::GainPoint`]).

use crate::ReportError;
use crate::figures::{AsymptoteLines, GainMarker, LocusFigure, Window};
use audit::loci::GainPoint;
use lti::Complex64;
use lti::rlocus::{GainSign, RootLocus};

/// Relative margin around the features of a full-locus window (25 % on each side).
const FULL_PAD: f64 = 0.25;

/// Damping ratios of the rays drawn on every locus: the nutation modes of the paper's loops
/// have ζ between 0 and 0.7, the rays bracket that range.
pub const DAMPING_RAYS: [f64; 5] = [0.05, 0.1, 0.2, 0.4, 0.7];

/// `[re, im]` of a complex number.
pub fn xy(z: Complex64) -> [f64; 2] {
    [z.re, z.im]
}

/// The marker of the closed-loop poles at a gain, with its legend entry.
pub fn marker(label: impl Into<String>, point: &GainPoint) -> GainMarker {
    GainMarker {
        label: label.into(),
        poles: point.poles.iter().copied().map(xy).collect(),
    }
}

/// What to draw of a locus.
#[derive(Debug, Clone)]
pub struct LocusView {
    /// Figure title.
    pub title: String,
    /// The half of the locus drawn (`Both` draws everything).
    pub sign: GainSign,
    /// Closed-loop poles marked, with their legend entries (design first).
    pub marked: Vec<GainMarker>,
    /// The window; `None` frames every feature of the drawn half.
    pub window: Option<Window>,
}

/// The figure of `locus` as described by `view`.
pub fn locus_figure(locus: &RootLocus, view: &LocusView) -> Result<LocusFigure, ReportError> {
    let keep: Vec<usize> = (0..locus.gains.len())
        .filter(|&i| view.sign.contains_gain(locus.gains[i]))
        .collect();
    let branches: Vec<Vec<[f64; 2]>> = match &view.window {
        Some(w) => locus
            .refined_in(view.sign, &w.region())
            .map_err(ReportError::lti(format!(
                "{}: refining the zoom",
                view.title
            )))?
            .into_iter()
            .map(|b| b.into_iter().map(xy).collect())
            .collect(),
        None => locus
            .branches
            .iter()
            .map(|b| keep.iter().map(|&i| xy(b[i])).collect())
            .collect(),
    };
    let breakaway: Vec<[f64; 2]> = locus
        .breakaway_points
        .iter()
        .filter(|b| view.sign.contains_gain(b.gain))
        .map(|b| xy(b.s))
        .collect();
    let marked = view.marked.clone();
    let angles = &locus.asymptotes.angles_deg;
    let asymptotes = locus.asymptotes.centroid.map(|c| AsymptoteLines {
        centroid: c,
        angles_deg: match view.sign {
            GainSign::Positive => angles.positive.clone(),
            GainSign::Negative => angles.negative.clone(),
            GainSign::Both => angles
                .positive
                .iter()
                .chain(&angles.negative)
                .copied()
                .collect(),
        },
    });
    let poles: Vec<[f64; 2]> = locus.poles.iter().copied().map(xy).collect();
    let zeros: Vec<[f64; 2]> = locus.zeros.iter().copied().map(xy).collect();
    let window = match view.window {
        Some(w) => w,
        None => {
            let mut pts: Vec<[f64; 2]> = poles
                .iter()
                .chain(&zeros)
                .chain(&breakaway)
                .copied()
                .collect();
            for c in locus
                .imaginary_axis_crossings
                .iter()
                .filter(|c| view.sign.contains_gain(c.gain))
            {
                pts.push([0.0, c.omega]);
                pts.push([0.0, -c.omega]);
            }
            for m in &marked {
                pts.extend(m.poles.iter().copied());
            }
            if let Some(c) = locus.asymptotes.centroid {
                pts.push([c, 0.0]);
            }
            Window::around(&pts, FULL_PAD, 1.0).ok_or_else(|| ReportError::BadFigureData {
                figure: view.title.clone(),
                problem: "nothing to frame".into(),
            })?
        }
    };
    let mut fig = LocusFigure {
        title: view.title.clone(),
        branches,
        open_loop_poles: poles,
        open_loop_zeros: zeros,
        asymptotes,
        breakaway_points: breakaway,
        marked,
        damping_rays: DAMPING_RAYS.to_vec(),
        wn_circles_rad_s: Vec::new(),
        window,
        // A requested window is drawn exactly as asked (never widened); a full view is widened
        // to equal scales so angles and circles are true.
        equal_aspect: view.window.is_none(),
    };
    fig.wn_circles_rad_s = nice_circles(&fig.drawn_window());
    Ok(fig)
}

/// Up to four natural-frequency circles from the 1–2–5 sequence that pass through `w`.
pub fn nice_circles(w: &Window) -> Vec<f64> {
    let corners = [
        [w.x_min, w.y_min],
        [w.x_min, w.y_max],
        [w.x_max, w.y_min],
        [w.x_max, w.y_max],
    ];
    let r_max = corners.iter().map(|c| c[0].hypot(c[1])).fold(0.0, f64::max);
    let near = [
        w.x_min.max(0.0_f64.min(w.x_max)),
        w.y_min.max(0.0_f64.min(w.y_max)),
    ];
    let r_min = near[0].hypot(near[1]);
    let mut out = Vec::new();
    if r_max <= 0.0 {
        return out;
    }
    let mut decade = 10f64.powf(r_max.log10().floor() - 3.0);
    while decade <= r_max {
        for m in [1.0, 2.0, 5.0] {
            let r = m * decade;
            if r > r_min && r < r_max {
                out.push(r);
            }
        }
        decade *= 10.0;
    }
    // Keep the four largest: the small ones crowd the origin.
    let skip = out.len().saturating_sub(4);
    out.split_off(skip)
}

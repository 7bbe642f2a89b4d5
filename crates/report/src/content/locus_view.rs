//! From a computed root locus to a figure: which half of the locus to draw, the window, the
//! guides and the closed-loop poles at marked gains.
//!
//! # Convention (lti::rlocus, design)
//! The locus is that of `1 + k·C0(s)·G(s) = 0`, `C0` the compensator in unit-gain zero–pole
//! form and `G = y/δe`. A loop `δe = δe_ref ∓ K·C0·y` sits at `k = ±K` ([`design::Loop`]):
//! `k = K` for negative feedback, `k = −K` for positive feedback. The paper names its gain
//! signs (`K_θ < 0`, `K_p > 0`, `K_r > 0`) in the sign convention of the design it finally
//! prints, so a paper gain `K` of a loop with feedback sign σ maps to `k = −σ·K`
//! ([`paper_gain_to_k`]).

use crate::ReportError;
use crate::figures::{AsymptoteLines, GainMarker, LocusFigure, Window};
use design::Loop;
use lti::rlocus::{GainSign, RootLocus, RootLocusOptions};
use lti::{Complex64, FeedbackSign, Polynomial};

/// Relative margin around the features of a full-locus window (25 % on each side).
const FULL_PAD: f64 = 0.25;

/// Damping ratios of the rays drawn on every locus: the nutation modes of the paper's loops
/// have ζ between 0 and 0.7, the rays bracket that range.
pub const DAMPING_RAYS: [f64; 5] = [0.05, 0.1, 0.2, 0.4, 0.7];

/// The open loop `N/D = C0(s)·G(s)` of a loop ([`Loop::root_locus_open_loop`]).
pub fn open_loop(l: &Loop) -> Result<(Polynomial, Polynomial), ReportError> {
    l.root_locus_open_loop()
        .map_err(ReportError::design(format!("open loop of {}", l.name())))
}

/// The root locus of a loop over `sign`, with the engine's default resolution.
pub fn locus_of(l: &Loop, sign: GainSign) -> Result<RootLocus, ReportError> {
    locus_with_resolution(l, sign, RootLocusOptions::default().step_fraction)
}

/// Largest step between drawn points inside a zoom window, as a fraction of the window's
/// size: the engine's own bound (1 %) applied to the zoom instead of the full view.
const ZOOM_STEP_FRACTION: f64 = 0.01;
/// Largest number of points inserted between two samples of the locus (a safety net: a
/// window a million times smaller than the view would otherwise need a million).
const ZOOM_MAX_INSERT: usize = 4000;

/// The branches of `locus` (gains of `half`) refined for a zoom `window`: wherever a branch
/// segment between two sampled gains enters the window and is longer than 1 % of the window's
/// size, the gain interval is subdivided uniformly and the roots of
/// `locus_den + k·locus_num` are computed and assigned to the branches by nearest neighbour
/// from their previous points (steps are then short compared with the distance between
/// branches, so the assignment cannot swap them).
pub fn refine_for_window(
    locus: &RootLocus,
    half: GainSign,
    window: &Window,
) -> Result<Vec<Vec<[f64; 2]>>, ReportError> {
    let size = (window.x_max - window.x_min).max(window.y_max - window.y_min);
    let bound = ZOOM_STEP_FRACTION * size;
    let idx: Vec<usize> = (0..locus.gains.len())
        .filter(|&i| half.contains_gain(locus.gains[i]))
        .collect();
    let mut out: Vec<Vec<[f64; 2]>> = vec![Vec::new(); locus.branches.len()];
    for (n, &i) in idx.iter().enumerate() {
        if n > 0 {
            let j = idx[n - 1];
            let mut longest: f64 = 0.0;
            for b in &locus.branches {
                let (p, q) = (xy(b[j]), xy(b[i]));
                if !crate::figures::clip::clip_polyline(&[p, q], window).is_empty() {
                    longest = longest.max((b[i] - b[j]).norm());
                }
            }
            if longest > bound {
                let m = ((longest / bound).ceil() as usize).min(ZOOM_MAX_INSERT);
                let (k0, k1) = (locus.gains[j], locus.gains[i]);
                for step in 1..m {
                    let k = k0 + (k1 - k0) * step as f64 / m as f64;
                    let c = locus.locus_den().add(&locus.locus_num().scale(k));
                    let mut roots = c
                        .roots()
                        .map_err(ReportError::lti(format!("locus roots at k = {k}")))?;
                    for branch in out.iter_mut() {
                        let Some(last) = branch.last().copied() else {
                            continue;
                        };
                        let last = Complex64::new(last[0], last[1]);
                        if let Some((r, _)) = roots
                            .iter()
                            .enumerate()
                            .min_by(|a, b| (a.1 - last).norm().total_cmp(&(b.1 - last).norm()))
                        {
                            branch.push(xy(roots.swap_remove(r)));
                        }
                    }
                }
            }
        }
        for (b, branch) in locus.branches.iter().zip(out.iter_mut()) {
            branch.push(xy(b[i]));
        }
    }
    Ok(out)
}

fn locus_with_resolution(
    l: &Loop,
    sign: GainSign,
    step_fraction: f64,
) -> Result<RootLocus, ReportError> {
    let (n, d) = open_loop(l)?;
    let options = RootLocusOptions {
        sign,
        step_fraction,
        ..RootLocusOptions::default()
    };
    RootLocus::compute(&n, &d, &options)
        .map_err(ReportError::lti(format!("root locus of {}", l.name())))
}

/// The root-locus gain `k` of a paper gain `paper_gain` for a loop with feedback `sign`
/// (module docs): `k = −σ·K`, σ = −1 for negative feedback.
pub fn paper_gain_to_k(paper_gain: f64, sign: FeedbackSign) -> f64 {
    -sign.factor() * paper_gain
}

/// `[re, im]` of a complex number.
pub fn xy(z: Complex64) -> [f64; 2] {
    [z.re, z.im]
}

/// What to draw of a locus.
#[derive(Debug, Clone)]
pub struct LocusView {
    /// Figure title.
    pub title: String,
    /// The half of the locus drawn (`Both` draws everything).
    pub sign: GainSign,
    /// Gains whose closed-loop poles are marked, with their legend entries (design first).
    pub marked: Vec<(String, f64)>,
    /// The window; `None` frames every feature of the drawn half.
    pub window: Option<Window>,
}

/// The figure of `locus` as described by `view`.
pub fn locus_figure(locus: &RootLocus, view: &LocusView) -> Result<LocusFigure, ReportError> {
    let keep: Vec<usize> = (0..locus.gains.len())
        .filter(|&i| view.sign.contains_gain(locus.gains[i]))
        .collect();
    let branches: Vec<Vec<[f64; 2]>> = match &view.window {
        Some(w) => refine_for_window(locus, view.sign, w)?,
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
    let mut marked = Vec::new();
    for (label, k) in &view.marked {
        let poles = locus
            .closed_loop_poles(*k)
            .map_err(ReportError::lti(format!("closed-loop poles at k = {k}")))?;
        marked.push(GainMarker {
            label: label.clone(),
            poles: poles.into_iter().map(xy).collect(),
        });
    }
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
        equal_aspect: true,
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

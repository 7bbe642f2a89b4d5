//! The paper's root-locus figure set (Figs 5–12, 17–21, 24–26) regenerated from the scenario's
//! loops: full loci, the longitudinal zero sweep, and the zoom windows, each with the gain that
//! maximises the smallest fast-mode damping ratio and the design gain's closed-loop poles.
//!
//! Sign convention: see [`super::locus_view`]. The paper's `K_θ < 0`, `K_p > 0`, `K_r > 0` are
//! drawn as the half of the locus in which its printed design sits.
//!
//! This module holds the shared helpers (windows, markers, notes); the figures of each loop
//! are in `longitudinal`, `lateral` and `directional`.

mod directional;
mod lateral;
mod longitudinal;

use super::catalog::{figure_id, require_paper_figure};
use super::locus_view::{LocusView, locus_figure, xy};
use crate::ReportError;
use crate::document::Figure;
use crate::figures::{LocusFigure, Window};
use design::Loop;
use design::paper_designs::LONGITUDINAL_SWEEP_ZEROS;
use lti::Complex64;
use lti::damp::smallest_damping_above;
use lti::rlocus::{GainSign, RootLocus};
use scenario::Scenario;

/// Modes with `|s|` above this (rad/s) are the fast ones the paper tunes (nutation near
/// 3.87 rad/s, compensator poles 0.5–26 rad/s); the orbital and drift modes are below 0.01.
pub const FAST_WN_RAD_S: f64 = 0.05;

/// The longitudinal zero sweep of Figs 6–10: figure number and compensator zero (the paper's
/// zeros, [`LONGITUDINAL_SWEEP_ZEROS`], in figure order), with the pole at −1.
pub const ZERO_SWEEP: [(u32, f64); 5] = {
    let z = LONGITUDINAL_SWEEP_ZEROS;
    [(6, z[0]), (7, z[1]), (8, z[2]), (9, z[3]), (10, z[4])]
};

/// One root-locus result of the set, for the claims table and the CLI.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepPoint {
    /// Figure number.
    pub figure: u32,
    /// Compensator zero, 1/s.
    pub zero: f64,
    /// The gain `k` maximising the smallest fast-mode damping ratio.
    pub best_k: f64,
    /// That damping ratio.
    pub best_zeta: f64,
}

/// The figure set and the zero-sweep results.
#[derive(Debug, Clone)]
pub struct LocusSet {
    /// Figures in number order.
    pub figures: Vec<Figure>,
    /// Best gain and damping of each zero of the sweep.
    pub sweep: Vec<SweepPoint>,
}

fn half_of(k: f64) -> GainSign {
    if k < 0.0 {
        GainSign::Negative
    } else {
        GainSign::Positive
    }
}

fn fmt_k(k: f64) -> String {
    format!("{k:.4e}")
}

fn fmt_s(z: Complex64) -> String {
    if z.im.abs() < 1e-15 {
        format!("{:.4e}", z.re)
    } else {
        format!("{:.4e}{:+.4e}j", z.re, z.im)
    }
}

fn figure(
    number: u32,
    fig: &LocusFigure,
    locus: &RootLocus,
    note: String,
    loop_name: &str,
) -> Result<Figure, ReportError> {
    let paper = require_paper_figure(number)?;
    let data = serde_json::json!({
        "figure": number,
        "loop": loop_name,
        "convention": "1 + k C0(s) G(s) = 0, G = y/δe; negative feedback sits at k = K, positive at k = -K",
        "drawn": fig,
        "locus": locus,
    });
    let contents =
        serde_json::to_string(&data).map_err(ReportError::serialize(figure_id(number)))?;
    Ok(paper.drawn(note, fig.to_svg()?, "json", contents))
}

/// Closed-loop poles at `k` with `|s| > FAST_WN_RAD_S`, and the smallest damping among them.
fn fast_modes(locus: &RootLocus, k: f64) -> Result<(Vec<Complex64>, f64), ReportError> {
    let poles = locus
        .closed_loop_poles(k)
        .map_err(ReportError::lti(format!("closed-loop poles at k = {k}")))?;
    // The upper half-plane only: a conjugate has the same damping ratio.
    let fast: Vec<Complex64> = poles
        .into_iter()
        .filter(|p| p.norm() > FAST_WN_RAD_S && p.im >= 0.0)
        .collect();
    let zeta = smallest_damping_above(&fast, FAST_WN_RAD_S);
    Ok((fast, zeta))
}

fn modes_text(poles: &[Complex64]) -> String {
    poles
        .iter()
        .map(|p| fmt_s(*p))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The window framing `points` with a 15 % margin (at least `min_size` wide).
fn frame(points: &[[f64; 2]], min_size: f64) -> Option<Window> {
    Window::around(points, 0.15, min_size)
}

/// A window around the breakaway point `bp` and its nearest open-loop poles and zeros.
fn breakaway_window(locus: &RootLocus, bp: Complex64) -> Option<Window> {
    let features: Vec<Complex64> = locus.poles.iter().chain(&locus.zeros).copied().collect();
    let d_min = features
        .iter()
        .map(|p| (p - bp).norm())
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    let mut pts = vec![xy(bp)];
    pts.extend(
        features
            .iter()
            .filter(|p| (*p - bp).norm() <= 3.0 * d_min)
            .map(|p| xy(*p)),
    );
    frame(&pts, d_min.min(1.0))
}

/// Branch points of `half` with gain magnitude at most `k_max` that satisfy `keep`.
fn branch_points(
    locus: &RootLocus,
    half: GainSign,
    k_max: f64,
    keep: impl Fn(Complex64) -> bool,
) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for (i, k) in locus.gains.iter().enumerate() {
        if half.contains_gain(*k) && k.abs() <= k_max {
            for b in &locus.branches {
                if keep(b[i]) {
                    out.push(xy(b[i]));
                }
            }
        }
    }
    out
}

/// The figure of a zoom: the locus refined inside `window` and drawn there (the full view
/// when there is no window).
fn zoom_figure(
    _l: &Loop,
    full: &RootLocus,
    window: Option<Window>,
    view: LocusView,
) -> Result<(LocusFigure, RootLocus), ReportError> {
    let fig = locus_figure(full, &LocusView { window, ..view })?;
    Ok((fig, full.clone()))
}

/// The whole root-locus figure set of the scenario's loops.
pub fn root_locus_figures(sc: &Scenario) -> Result<LocusSet, ReportError> {
    let mut figures = Vec::new();
    let mut sweep = Vec::new();
    longitudinal::longitudinal(sc, &mut figures, &mut sweep)?;
    lateral::lateral(sc, &mut figures)?;
    directional::directional(sc, &mut figures)?;
    Ok(LocusSet { figures, sweep })
}

fn best_marker(
    locus: &RootLocus,
    half: GainSign,
) -> Result<Option<(String, f64, f64)>, ReportError> {
    Ok(locus
        .best_damping_gain(half, FAST_WN_RAD_S)
        .map_err(ReportError::lti("best-damping gain"))?
        .map(|(k, z)| (format!("best min ζ = {z:.4} at k = {}", fmt_k(k)), k, z)))
}

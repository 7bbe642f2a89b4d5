//! The paper's root-locus figure set (Figs 5–12, 17–21, 24–26) regenerated from the scenario's
//! loops: full loci, the longitudinal zero sweep, and the zoom windows, each with the gain that
//! maximises the smallest fast-mode damping ratio and the design gain's closed-loop poles.
//!
//! The loci, gains and closed-loop poles come computed ([`audit::loci::PaperLoci`]); this
//! module chooses windows and markers and writes the notes. Sign convention: see
//! [`audit::loci`]. The paper's `K_θ < 0`, `K_p > 0`, `K_r > 0` are
//! drawn as the half of the locus in which its printed design sits.
//!
//! This module holds the shared helpers (windows, markers, notes); the figures of each loop
//! are in `longitudinal`, `lateral` and `directional`.

mod directional;
mod lateral;
mod longitudinal;

use super::catalog::{figure_id, require_paper_figure};
use super::locus_view::{LocusView, locus_figure, marker, xy};
use crate::ReportError;
use crate::document::Figure;
use crate::figures::{GainMarker, LocusFigure, Window};
pub use audit::loci::SweepPoint;
use audit::loci::{FastModes, PaperLoci, StudiedLocus};
use lti::Complex64;
use lti::rlocus::{GainSign, RootLocus};
use scenario::Scenario;

/// The figure set and the zero-sweep results.
#[derive(Debug, Clone)]
pub struct LocusSet {
    /// Figures in number order.
    pub figures: Vec<Figure>,
    /// Best gain and damping of each zero of the sweep.
    pub sweep: Vec<SweepPoint>,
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

/// The fast modes of `studied` at the gain `k` (one of its studied gains).
fn fast_modes(studied: &StudiedLocus, k: f64) -> Result<(Vec<Complex64>, f64), ReportError> {
    let FastModes {
        poles,
        smallest_zeta,
    } = studied.point(k)?.fast_modes();
    Ok((poles, smallest_zeta))
}

/// The marker of the poles of `studied` at the gain `k` (one of its studied gains).
fn gain_marker(
    studied: &StudiedLocus,
    label: impl Into<String>,
    k: f64,
) -> Result<GainMarker, ReportError> {
    Ok(marker(label, studied.point(k)?))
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
    full: &RootLocus,
    window: Option<Window>,
    view: LocusView,
) -> Result<LocusFigure, ReportError> {
    locus_figure(full, &LocusView { window, ..view })
}

/// The whole root-locus figure set of the scenario's loops ([`PaperLoci::of`], then
/// [`locus_figures`]).
pub fn root_locus_figures(sc: &Scenario) -> Result<LocusSet, ReportError> {
    locus_figures(&PaperLoci::of(sc)?)
}

/// The figure set drawn from the computed loci.
pub fn locus_figures(loci: &PaperLoci) -> Result<LocusSet, ReportError> {
    let mut figures = Vec::new();
    longitudinal::longitudinal(&loci.longitudinal, &mut figures)?;
    lateral::lateral(&loci.lateral, &mut figures)?;
    directional::directional(&loci.directional, &mut figures)?;
    Ok(LocusSet {
        figures,
        sweep: loci.sweep(),
    })
}

/// The best-gain marker of `studied`, with its gain and damping ratio.
fn best_marker(studied: &StudiedLocus) -> Result<Option<(GainMarker, f64, f64)>, ReportError> {
    match studied.best {
        Some(b) => Ok(Some((
            gain_marker(
                studied,
                format!("best min ζ = {:.4} at k = {}", b.zeta, fmt_k(b.k)),
                b.k,
            )?,
            b.k,
            b.zeta,
        ))),
        None => Ok(None),
    }
}

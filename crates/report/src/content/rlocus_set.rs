//! The paper's root-locus figure set (Figs 5–12, 17–21, 24–26) regenerated from the scenario's
//! loops: full loci, the longitudinal zero sweep, and the zoom windows, each with the gain that
//! maximises the smallest fast-mode damping ratio and the design gain's closed-loop poles.
//!
//! Sign convention: see [`super::locus_view`]. The paper's `K_θ < 0`, `K_p > 0`, `K_r > 0` are
//! drawn as the half of the locus in which its printed design sits.

use super::catalog::{figure_id, require_paper_figure};
use super::locus_view::{LocusView, locus_figure, locus_of, paper_gain_to_k, xy};
use crate::ReportError;
use crate::document::Figure;
use crate::figures::{LocusFigure, Window};
use design::{Compensator, Loop};
use lti::Complex64;
use lti::damp::smallest_damping_above;
use lti::rlocus::{GainSign, RootLocus};
use scenario::Scenario;

/// Modes with `|s|` above this (rad/s) are the fast ones the paper tunes (nutation near
/// 3.87 rad/s, compensator poles 0.5–26 rad/s); the orbital and drift modes are below 0.01.
pub const FAST_WN_RAD_S: f64 = 0.05;

/// The longitudinal zero sweep of Figs 6–10: compensator zeros, with the pole at −1.
pub const ZERO_SWEEP: [(u32, f64); 5] = [
    (6, -0.2),
    (7, -0.46),
    (8, -0.4819),
    (9, -0.5210),
    (10, -0.498),
];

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
    longitudinal(sc, &mut figures, &mut sweep)?;
    lateral(sc, &mut figures)?;
    directional(sc, &mut figures)?;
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

fn longitudinal(
    sc: &Scenario,
    figures: &mut Vec<Figure>,
    sweep: &mut Vec<SweepPoint>,
) -> Result<(), ReportError> {
    let lon = sc.loop_named("longitudinal")?;
    let kd = lon.root_locus_gain();
    // The paper's K_θ < 0 in the sign convention of its printed design.
    let half = half_of(paper_gain_to_k(-1.0, lon.feedback()));
    let name = lon.name().to_string();

    let plain = lon
        .with_compensator(Compensator::gain_only(1.0).map_err(ReportError::design("unit gain"))?);
    let l5 = locus_of(&plain, GainSign::Both)?;
    let mut marked = Vec::new();
    let mut note = format!(
        "θ_S/δe of {} with C0 = 1, half k {} 0 of 1 + k·G = 0.",
        lon.model(),
        if half == GainSign::Negative {
            "≤"
        } else {
            "≥"
        }
    );
    if let Some((label, k, z)) = best_marker(&l5, half)? {
        note += &format!(
            " Without a compensator the best smallest fast-mode damping ratio is only {z:.3e} (at k = {}): the nutation branches stay on the imaginary axis, which is why the paper adds a compensator.",
            fmt_k(k)
        );
        marked.push((label, k));
    }
    let fig = locus_figure(
        &l5,
        &LocusView {
            title: "Fig. 5: θ_S-feedback, uncompensated".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(5, &fig, &l5, note, &name)?);

    let mut design_locus = None;
    for (number, zero) in ZERO_SWEEP {
        let comp =
            Compensator::real(kd, &[zero], &[-1.0]).map_err(ReportError::design("zero sweep"))?;
        let l = lon.with_compensator(comp);
        let locus = locus_of(&l, GainSign::Both)?;
        let mut marked = Vec::new();
        let mut note = format!("C0 = (s{:+})/(s+1) on θ_S/δe of {}.", -zero, lon.model());
        if number == 10 {
            let (fast, z) = fast_modes(&locus, kd)?;
            marked.push((format!("design k = {}", fmt_k(kd)), kd));
            note += &format!(
                " Design gain k = {} (Eq. 5): fast closed-loop poles {} (smallest ζ {z:.4}).",
                fmt_k(kd),
                modes_text(&fast)
            );
        }
        if let Some((label, k, z)) = best_marker(&locus, half)? {
            note += &format!(
                " The gain that maximises the smallest fast-mode damping ratio: k = {}, ζ = {z:.4}.",
                fmt_k(k)
            );
            marked.push((label, k));
            sweep.push(SweepPoint {
                figure: number,
                zero,
                best_k: k,
                best_zeta: z,
            });
        }
        let fig = locus_figure(
            &locus,
            &LocusView {
                title: format!("Fig. {number}: θ_S-feedback, C0 = (s{:+})/(s+1)", -zero),
                sign: half,
                marked,
                window: None,
            },
        )?;
        figures.push(figure(number, &fig, &locus, note, &name)?);
        if number == 10 {
            design_locus = Some((l, locus));
        }
    }
    let (l10, locus) = design_locus.expect("the zero sweep ends with Fig. 10, the design's zero");
    let design = (format!("design k = {}", fmt_k(kd)), kd);
    // Fig. 11: the upper harmonic poles and zeros with the design's harmonic pairs.
    let (fast, _) = fast_modes(&locus, kd)?;
    let mut pts: Vec<[f64; 2]> = fast.iter().filter(|p| p.im > 0.5).map(|p| xy(*p)).collect();
    pts.extend(
        locus
            .poles
            .iter()
            .chain(&locus.zeros)
            .filter(|p| p.im > 0.5)
            .map(|p| xy(*p)),
    );
    let (fig, zl) = zoom_figure(
        &l10,
        &locus,
        frame(&pts, 0.05),
        LocusView {
            title: "Fig. 11: harmonic (nutation) branches, upper half".into(),
            sign: half,
            marked: vec![design.clone()],
            window: None,
        },
    )?;
    let note = format!(
        "Zoom of Fig. 10 on the upper nutation branches. The θ_S channel has zeros at {} that nearly cancel the nutation poles {}; at the design gain the two harmonic pairs sit at {}.",
        modes_text(
            &locus
                .zeros
                .iter()
                .copied()
                .filter(|z| z.im > 0.5)
                .collect::<Vec<_>>()
        ),
        modes_text(
            &locus
                .poles
                .iter()
                .copied()
                .filter(|z| z.im > 0.5)
                .collect::<Vec<_>>()
        ),
        modes_text(
            &fast
                .iter()
                .copied()
                .filter(|p| p.im > 0.5)
                .collect::<Vec<_>>()
        )
    );
    figures.push(figure(11, &fig, &zl, note, &name)?);
    // Fig. 12: the breakaway point of the drawn half nearest the origin.
    let bp = locus
        .breakaway_points
        .iter()
        .filter(|b| half.contains_gain(b.gain))
        .min_by(|a, b| a.s.norm().total_cmp(&b.s.norm()));
    let (window, note) = match bp {
        Some(b) => (
            breakaway_window(&locus, b.s),
            format!(
                "Breakaway point of the drawn half at s = {} with k = {}: the slow real poles coalesce there and leave the real axis; the compensator pole −1 moves to the zero {}.",
                fmt_s(b.s),
                fmt_k(b.gain),
                fmt_s(
                    locus
                        .zeros
                        .iter()
                        .copied()
                        .find(|z| z.im == 0.0)
                        .unwrap_or_default()
                )
            ),
        ),
        None => (
            None,
            "This half of the locus has no breakaway point.".to_string(),
        ),
    };
    let marked = bp
        .map(|b| vec![(format!("breakaway k = {}", fmt_k(b.gain)), b.gain)])
        .unwrap_or_default();
    let (fig, zl) = zoom_figure(
        &l10,
        &locus,
        window,
        LocusView {
            title: "Fig. 12: coalescence / breakaway point".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(12, &fig, &zl, note, &name)?);
    Ok(())
}

fn lateral(sc: &Scenario, figures: &mut Vec<Figure>) -> Result<(), ReportError> {
    let lat = sc.loop_named("lateral")?;
    let kd = lat.root_locus_gain();
    let name = lat.name().to_string();
    let pos_paper = half_of(paper_gain_to_k(1.0, lat.feedback()));
    let neg_paper = half_of(paper_gain_to_k(-1.0, lat.feedback()));
    let plain = lat
        .with_compensator(Compensator::gain_only(1.0).map_err(ReportError::design("unit gain"))?);
    let l0 = locus_of(&plain, GainSign::Both)?;
    for (number, half, which) in [(17, pos_paper, "K_p > 0"), (18, neg_paper, "K_p < 0")] {
        let mut note = format!(
            "p/δe of {} with C0 = 1, the half of 1 + k·G = 0 where the paper's {which} sits (k {} 0).",
            lat.model(),
            if half == GainSign::Negative {
                "≤"
            } else {
                "≥"
            }
        );
        note += &divergence_note(&l0, half)?;
        let fig = locus_figure(
            &l0,
            &LocusView {
                title: format!("Fig. {number}: p-feedback, uncompensated, {which}"),
                sign: half,
                marked: Vec::new(),
                window: None,
            },
        )?;
        figures.push(figure(number, &fig, &l0, note, &name)?);
    }
    let locus = locus_of(&lat, GainSign::Both)?;
    let half = half_of(kd);
    let design = (format!("design k = {}", fmt_k(kd)), kd);
    let (fast, z) = fast_modes(&locus, kd)?;
    let all = locus
        .closed_loop_poles(kd)
        .map_err(ReportError::lti("lateral design poles"))?;
    let worst = all
        .iter()
        .copied()
        .fold(Complex64::new(f64::NEG_INFINITY, 0.0), |a, b| {
            if b.re > a.re { b } else { a }
        });
    let note = format!(
        "Eq. 7/8 compensator (s+4.1)/((s+25.9)(s+2.63)) on p/δe of {}; design k = {} (the paper's 1.5e6 as positive feedback). Fast poles {} (smallest ζ {z:.4}); but the rightmost closed-loop pole is {}: the design leaves a slow real divergence.",
        lat.model(),
        fmt_k(kd),
        modes_text(&fast),
        fmt_s(worst)
    );
    let fig = locus_figure(
        &locus,
        &LocusView {
            title: "Fig. 19: p-feedback, compensated, K_p > 0".into(),
            sign: half,
            marked: vec![design.clone()],
            window: None,
        },
    )?;
    figures.push(figure(19, &fig, &locus, note, &name)?);
    // Fig. 20: critical gains of the drawn half (breakaways and jω crossings).
    let mut critical: Vec<(String, f64)> = locus
        .imaginary_axis_crossings
        .iter()
        .filter(|c| half.contains_gain(c.gain))
        .map(|c| {
            (
                format!("jω crossing ω = {:.3e}, k = {}", c.omega, fmt_k(c.gain)),
                c.gain,
            )
        })
        .chain(
            locus
                .breakaway_points
                .iter()
                .filter(|b| half.contains_gain(b.gain))
                .map(|b| {
                    (
                        format!("breakaway s = {}, k = {}", fmt_s(b.s), fmt_k(b.gain)),
                        b.gain,
                    )
                }),
        )
        .collect();
    critical.sort_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
    let list: Vec<String> = critical.iter().map(|c| c.0.clone()).collect();
    let mut marked = vec![design.clone()];
    marked.extend(critical.iter().take(4).cloned());
    let fig = locus_figure(
        &locus,
        &LocusView {
            title: "Fig. 20: p-feedback, compensated, critical gains".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    let note = format!(
        "Critical gains of the drawn half, by magnitude: {}. The four smallest are marked.",
        list.join("; ")
    );
    figures.push(figure(20, &fig, &locus, note, &name)?);
    // Fig. 21: the jω crossing that bounds the gain, zoomed.
    let crossing = locus
        .imaginary_axis_crossings
        .iter()
        .filter(|c| half.contains_gain(c.gain) && c.gain.abs() > kd.abs())
        .min_by(|a, b| a.gain.abs().total_cmp(&b.gain.abs()));
    let (window, marked, note) = match crossing {
        Some(c) => {
            let mut pts = vec![[0.0, c.omega], [0.0, -c.omega], [0.0, 0.0]];
            pts.extend(
                locus
                    .breakaway_points
                    .iter()
                    .filter(|b| half.contains_gain(b.gain) && b.s.norm() < 4.0 * c.omega.max(1e-3))
                    .map(|b| xy(b.s)),
            );
            (
                frame(&pts, 2.0 * c.omega.max(1e-3)),
                vec![
                    design.clone(),
                    (format!("crossing k = {}", fmt_k(c.gain)), c.gain),
                ],
                format!(
                    "Upper gain margin: a pair crosses the jω axis at ω = {:.4e} rad/s with k = {}, {:.3} times the design gain ({:.2} dB). It is a margin of a loop that is already unstable: the slow real pole {} stays in the right half-plane at the design gain.",
                    c.omega,
                    fmt_k(c.gain),
                    c.gain / kd,
                    20.0 * (c.gain / kd).log10(),
                    fmt_s(worst)
                ),
            )
        }
        None => (
            None,
            vec![design.clone()],
            "No jω crossing beyond the design gain.".into(),
        ),
    };
    let (fig, zl) = zoom_figure(
        &lat,
        &locus,
        window,
        LocusView {
            title: "Fig. 21: p-feedback, compensated, gain margin".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(21, &fig, &zl, note, &name)?);
    Ok(())
}

/// Where the uncompensated p-loop's real divergence pole and nutation pair go in `half`.
fn divergence_note(locus: &RootLocus, half: GainSign) -> Result<String, ReportError> {
    let crossing = locus
        .imaginary_axis_crossings
        .iter()
        .find(|c| half.contains_gain(c.gain) && c.omega == 0.0);
    Ok(match crossing {
        Some(c) => {
            let k = 2.0 * c.gain;
            let (fast, z) = fast_modes(locus, k)?;
            format!(
                " The real divergence pole crosses the origin at k = {}; at twice that gain the fast poles are {} (smallest ζ {z:.3e}).",
                fmt_k(c.gain),
                modes_text(&fast)
            )
        }
        None => {
            " In this half the real divergence pole never crosses into the left half-plane.".into()
        }
    })
}

fn directional(sc: &Scenario, figures: &mut Vec<Figure>) -> Result<(), ReportError> {
    let dir: Loop = sc.loop_named("directional")?;
    let kd = dir.root_locus_gain();
    let name = dir.name().to_string();
    let half = half_of(paper_gain_to_k(1.0, dir.feedback()));
    let locus = locus_of(&dir, GainSign::Both)?;
    let design = (format!("design k = {}", fmt_k(kd)), kd);
    let (fast, z) = fast_modes(&locus, kd)?;
    let mut note = format!(
        "r/δe of {} with C0 = 1, k ≥ 0; design k = {} (Eq. 9): nutation poles {} (ζ {z:.4}).",
        dir.model(),
        fmt_k(kd),
        modes_text(&fast)
    );
    let mut marked = vec![design.clone()];
    if let Some((label, k, zb)) = best_marker(&locus, half)? {
        note += &format!(
            " The smallest fast-mode ζ is largest, {zb:.4}, at k = {}.",
            fmt_k(k)
        );
        marked.push((label, k));
    }
    let fig = locus_figure(
        &locus,
        &LocusView {
            title: "Fig. 24: r-feedback, K_r > 0".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(24, &fig, &locus, note, &name)?);
    // Fig. 25: the slow region with its critical gains.
    let slow = 0.05;
    let mut pts: Vec<[f64; 2]> = locus
        .poles
        .iter()
        .chain(&locus.zeros)
        .filter(|p| p.norm() < slow)
        .map(|p| xy(*p))
        .collect();
    let mut critical: Vec<(String, f64)> = Vec::new();
    for b in locus
        .breakaway_points
        .iter()
        .filter(|b| half.contains_gain(b.gain) && b.s.norm() < slow)
    {
        pts.push(xy(b.s));
        critical.push((
            format!("breakaway s = {}, k = {}", fmt_s(b.s), fmt_k(b.gain)),
            b.gain,
        ));
    }
    for c in locus
        .imaginary_axis_crossings
        .iter()
        .filter(|c| half.contains_gain(c.gain) && c.omega < slow)
    {
        pts.push([0.0, c.omega]);
        critical.push((
            format!("jω crossing ω = {:.3e}, k = {}", c.omega, fmt_k(c.gain)),
            c.gain,
        ));
    }
    critical.sort_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
    let slow_poles: Vec<Complex64> = locus
        .closed_loop_poles(kd)
        .map_err(ReportError::lti("directional design poles"))?
        .into_iter()
        .filter(|p| p.norm() < slow)
        .collect();
    pts.extend(slow_poles.iter().map(|p| xy(*p)));
    let mut marked = vec![design.clone()];
    marked.extend(critical.iter().take(3).cloned());
    let (fig, zl) = zoom_figure(
        &dir,
        &locus,
        frame(&pts, 1e-3),
        LocusView {
            title: "Fig. 25: r-feedback, slow modes and critical gains (zoom)".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    let open_unstable: Vec<Complex64> =
        locus.poles.iter().copied().filter(|p| p.re > 0.0).collect();
    let closed_unstable: Vec<Complex64> =
        slow_poles.iter().copied().filter(|p| p.re > 0.0).collect();
    let note = format!(
        "Zoom on the slow modes (|s| < {slow} rad/s). Critical gains: {}. Open-loop poles in the right half-plane: {}; at the design gain the slow closed-loop poles are {}, of which {} in the right half-plane.",
        critical
            .iter()
            .map(|c| c.0.clone())
            .collect::<Vec<_>>()
            .join("; "),
        if open_unstable.is_empty() {
            "none".into()
        } else {
            modes_text(&open_unstable)
        },
        modes_text(&slow_poles),
        if closed_unstable.is_empty() {
            "none".into()
        } else {
            modes_text(&closed_unstable)
        }
    );
    figures.push(figure(25, &fig, &zl, note, &name)?);
    // Fig. 26: the nutation pair's breakaway point.
    let bp = locus
        .breakaway_points
        .iter()
        .filter(|b| half.contains_gain(b.gain) && b.s.norm() > FAST_WN_RAD_S)
        .max_by(|a, b| a.s.norm().total_cmp(&b.s.norm()));
    let (window, marked, note) = match bp {
        Some(b) => {
            let mut pts = branch_points(&locus, half, 1.2 * b.gain.abs(), |s| s.norm() > 1.0);
            pts.push(xy(b.s));
            (
                frame(&pts, 0.5),
                vec![
                    design.clone(),
                    (format!("breakaway k = {}", fmt_k(b.gain)), b.gain),
                ],
                format!(
                    "The nutation pair meets the real axis at s = {} with k = {} ({:.3} times the design gain): beyond it the pair splits into two real poles.",
                    fmt_s(b.s),
                    fmt_k(b.gain),
                    b.gain / kd
                ),
            )
        }
        None => (
            None,
            vec![design.clone()],
            "No breakaway point on the fast branches.".into(),
        ),
    };
    let (fig, zl) = zoom_figure(
        &dir,
        &locus,
        window,
        LocusView {
            title: "Fig. 26: r-feedback, breakaway gain (zoom)".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(26, &fig, &zl, note, &name)?);
    Ok(())
}

//! The directional (r-feedback) figures: Figs 24–26.

use super::{
    best_marker, branch_points, fast_modes, figure, fmt_k, fmt_s, frame, gain_marker, modes_text,
    zoom_figure,
};
use crate::ReportError;
use crate::content::locus_view::{LocusView, locus_figure, xy};
use crate::document::Figure;
use audit::loci::FAST_WN_RAD_S;
use audit::loci::paper::DirectionalLoci;
use lti::Complex64;

pub(super) fn directional(
    loci: &DirectionalLoci,
    figures: &mut Vec<Figure>,
) -> Result<(), ReportError> {
    let dir = &loci.lp;
    let studied = &loci.compensated;
    let kd = studied.design_k.unwrap_or_default();
    let name = dir.name().to_string();
    let half = loci.half;
    let locus = &studied.locus;
    let design = gain_marker(studied, format!("design k = {}", fmt_k(kd)), kd)?;
    let (fast, z) = fast_modes(studied, kd)?;
    let mut note = format!(
        "r/δe of {} with C0 = 1, k ≥ 0; design k = {} (Eq. 9): nutation poles {} (ζ {z:.4}).",
        dir.model(),
        fmt_k(kd),
        modes_text(&fast)
    );
    let mut marked = vec![design.clone()];
    if let Some((best, k, zb)) = best_marker(studied)? {
        note += &format!(
            " The smallest fast-mode ζ is largest, {zb:.4}, at k = {}.",
            fmt_k(k)
        );
        marked.push(best);
    }
    let fig = locus_figure(
        locus,
        &LocusView {
            title: "Fig. 24: r-feedback, K_r > 0".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(24, &fig, locus, note, &name)?);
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
    let slow_poles: Vec<Complex64> = studied.point(kd)?.slower_than(slow);
    pts.extend(slow_poles.iter().map(|p| xy(*p)));
    let mut marked = vec![design.clone()];
    for (label, k) in critical.iter().take(3) {
        marked.push(gain_marker(studied, label.clone(), *k)?);
    }
    let fig = zoom_figure(
        locus,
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
    figures.push(figure(25, &fig, locus, note, &name)?);
    // Fig. 26: the nutation pair's breakaway point.
    let bp = locus
        .breakaway_points
        .iter()
        .filter(|b| half.contains_gain(b.gain) && b.s.norm() > FAST_WN_RAD_S)
        .max_by(|a, b| a.s.norm().total_cmp(&b.s.norm()));
    let (window, marked, note) = match bp {
        Some(b) => {
            let mut pts = branch_points(locus, half, 1.2 * b.gain.abs(), |s| s.norm() > 1.0);
            pts.push(xy(b.s));
            (
                frame(&pts, 0.5),
                vec![
                    design.clone(),
                    gain_marker(studied, format!("breakaway k = {}", fmt_k(b.gain)), b.gain)?,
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
    let fig = zoom_figure(
        locus,
        window,
        LocusView {
            title: "Fig. 26: r-feedback, breakaway gain (zoom)".into(),
            sign: half,
            marked,
            window: None,
        },
    )?;
    figures.push(figure(26, &fig, locus, note, &name)?);
    Ok(())
}
